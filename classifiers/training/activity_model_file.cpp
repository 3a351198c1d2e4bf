#include "classifiers/training/activity_model_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>

#include "features/activity_features.hpp"

namespace kinema::training {
namespace {

constexpr const char* kMagic = "kinema-activity-model";
constexpr int kFormatVersion = 1;
constexpr int kFloatDigits = 9;  ///< round-trips every float

/// Nets an MLP model holds (its `members` record; 1 without one).
size_t members_of(const HostActivityModel& m) { return m.mlp_members > 1 ? m.mlp_members : 1u; }

const char* kind_name(ActivityModelKind k) {
  switch (k) {
    case ActivityModelKind::kForest: return "forest";
    case ActivityModelKind::kBoost: return "boost";
    case ActivityModelKind::kMlp: return "mlp";
  }
  return "?";
}

std::string fmt(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", kFloatDigits, static_cast<double>(v));
  return buf;
}

/// A float literal for C++ source: "50" would be an int, "50f" no literal at all.
std::string cfloat(float v) {
  std::string s = fmt(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s + "f";
}

/// One number of the record as a T: an integer within T's range (a fraction
/// stops the integer at its '.', which the next read or the end-of-record
/// check refuses), a float finite once narrowed to T.
template <typename T>
bool read_one(std::istringstream& in, T& out) {
  if constexpr (std::is_integral_v<T>) {
    long long v = 0;
    if (!(in >> v) || v < static_cast<long long>(std::numeric_limits<T>::min()) ||
        v > static_cast<long long>(std::numeric_limits<T>::max())) {
      return false;
    }
    out = static_cast<T>(v);
  } else {
    double v = 0.0;
    if (!(in >> v) || !std::isfinite(static_cast<T>(v))) return false;
    out = static_cast<T>(v);
  }
  return true;
}

/// n numbers as T; the vector grows only with what the line holds, so a
/// count that claims billions fails on the line's end, not on an allocation.
template <typename T>
bool read_n(std::istringstream& in, size_t n, std::vector<T>& out) {
  out.clear();
  for (size_t i = 0; i < n; ++i) {
    T v{};
    if (!read_one(in, v)) return false;
    out.push_back(v);
  }
  return true;
}

/// Whether a record's line has nothing more (an optional last field absent).
bool at_end(std::istringstream& in) {
  in >> std::ws;
  return in.eof();
}

/// What is left on a record's line after its fields ("" when nothing is).
std::string rest_of(std::istringstream& in) {
  in.clear();
  std::string token;
  in >> token;
  return token;
}

}  // namespace

const ActivityModel& HostActivityModel::view() {
  label_ptrs_.clear();
  for (const std::string& l : labels) label_ptrs_.push_back(l.c_str());
  view_ = ActivityModel{};
  view_.kind = kind;
  view_.features = features;
  view_.class_count = static_cast<uint16_t>(labels.size());
  view_.labels = label_ptrs_.data();
  view_.tree_count = static_cast<uint16_t>(tree_offsets.size());
  view_.tree_offsets = tree_offsets.data();
  view_.nodes = nodes.data();
  view_.node_count = static_cast<uint32_t>(nodes.size());
  view_.tree_class = tree_class.empty() ? nullptr : tree_class.data();
  view_.layer_count = layer_sizes.empty() ? 0 : static_cast<uint8_t>(layer_sizes.size() - 1);
  view_.layer_sizes = layer_sizes.empty() ? nullptr : layer_sizes.data();
  view_.weights = weights.data();
  view_.weight_count = static_cast<uint32_t>(weights.size());
  view_.input_scale = input_scale.data();
  view_.output_scale = output_scale.data();
  view_.activation_alpha = activation_alpha;
  view_.activation_beta = activation_beta;
  view_.confirm_windows = confirm_windows;
  view_.window_stride_hops = window_stride_hops;
  view_.class_prior = class_prior.empty() ? nullptr : class_prior.data();
  view_.transitions = transitions.empty() ? nullptr : transitions.data();
  view_.evidence_exponent = evidence_exponent;
  view_.class_weights = class_weights.empty() ? nullptr : class_weights.data();
  view_.min_windows = min_windows.empty() ? nullptr : min_windows.data();
  view_.mlp_members = mlp_members;
  view_.lead_in = lead_in.empty() ? nullptr : lead_in.data();
  return view_;
}

std::unique_ptr<HostActivityModel> load_activity_model(const std::string& path, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot open";
    return nullptr;
  }
  return load_activity_model(f, path, error);
}

std::unique_ptr<HostActivityModel> load_activity_model(std::istream& f, const std::string& path, std::string& error) {
  auto m = std::make_unique<HostActivityModel>();
  std::string line;
  int line_no = 0;
  bool magic = false, ended = false;
  size_t pending_nodes = 0;
  const auto fail = [&](const std::string& why) {
    error = path + ":" + std::to_string(line_no) + ": " + why;
    return nullptr;
  };
  // A record given twice would leave the first half-overwritten (the trees'
  // nodes, say): refused, as is anything after a record's fields.
  std::set<std::string> seen;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      m->comments.push_back(line);
      continue;
    }
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (!magic) {
      int version = 0;
      if (key != kMagic || !(in >> version) || version != kFormatVersion || !rest_of(in).empty()) {
        return fail("not a kinema activity model (version 1)");
      }
      magic = true;
      continue;
    }
    if (key != "node" && !seen.insert(key).second) return fail("second '" + key + "' record");
    if (key == "node") {
      ActivityTreeNode n{};
      if (pending_nodes == 0 || !read_one(in, n.feature) || !read_one(in, n.right) || !read_one(in, n.value)) {
        return fail("bad or surplus 'node F R V'");
      }
      m->nodes.push_back(n);
      --pending_nodes;
    } else if (key == "kind") {
      std::string k;
      in >> k;
      if (k == "forest") m->kind = ActivityModelKind::kForest;
      else if (k == "boost") m->kind = ActivityModelKind::kBoost;
      else if (k == "mlp") m->kind = ActivityModelKind::kMlp;
      else return fail("unknown kind '" + k + "'");
    } else if (key == "features") {
      ActivityFeatureConfig& c = m->features;
      if (!read_one(in, c.version) || !read_one(in, c.feature_count) || !read_one(in, c.rate_hz) ||
          !read_one(in, c.window_s) || !read_one(in, c.hop_s)) {
        return fail("bad features line");
      }
      // Optional sixth field: the spectrum decimation (files before it: 1).
      // (What follows a field is refused after the record, below.)
      if (!at_end(in)) {
        int decimation = 0;
        if (!read_one(in, decimation) || decimation < 1 || decimation > ActivityFeatures::kMaxSpectrumDecimation) {
          return fail("bad features line (spectrum decimation 1.." +
                      std::to_string(ActivityFeatures::kMaxSpectrumDecimation) + ")");
        }
        c.spectrum_decimation = static_cast<uint8_t>(decimation);
      }
    } else if (key == "labels") {
      size_t n = 0;
      if (!(in >> n) || n == 0 || n > static_cast<size_t>(kMaxActivityClasses)) return fail("bad label count");
      m->labels.resize(n);
      for (std::string& l : m->labels) {
        if (!(in >> l)) return fail("too few labels");
      }
    } else if (key == "decision") {
      if (!read_one(in, m->confirm_windows)) return fail("bad decision line");
      // Optional second field: the window stride (files before it: 1).
      if (!at_end(in) && (!read_one(in, m->window_stride_hops) || m->window_stride_hops < 1)) {
        return fail("bad decision line");
      }
    } else if (key == "prior") {
      if (m->labels.empty() || !read_n(in, m->labels.size(), m->class_prior)) return fail("bad prior (after labels)");
    } else if (key == "transitions") {
      if (m->labels.empty() || !read_n(in, m->labels.size() * m->labels.size(), m->transitions)) {
        return fail("bad transitions (after labels)");
      }
    } else if (key == "evidence") {
      if (!read_one(in, m->evidence_exponent) || !(m->evidence_exponent > 0.0f)) return fail("bad evidence exponent");
    } else if (key == "class_weights") {
      if (m->labels.empty() || !read_n(in, m->labels.size(), m->class_weights)) {
        return fail("bad class_weights (after labels)");
      }
    } else if (key == "min_windows") {
      if (m->labels.empty() || !read_n(in, m->labels.size(), m->min_windows)) {
        return fail("bad min_windows (after labels; 0.." + std::to_string(UINT8_MAX) + " windows)");
      }
    } else if (key == "lead_in") {
      if (m->labels.empty() || !read_n(in, m->labels.size(), m->lead_in)) return fail("bad lead_in (after labels)");
      for (int8_t p : m->lead_in) {
        if (p < ActivityModel::kNoLeadIn || p >= static_cast<int>(m->labels.size())) {
          return fail("bad lead_in (a label index or -1)");
        }
      }
    } else if (key == "trees") {
      size_t trees = 0;
      // ActivityModel counts trees in 16 bits and nodes in 32.
      if (!(in >> trees >> pending_nodes) || trees == 0 || trees > UINT16_MAX || pending_nodes == 0 ||
          pending_nodes > UINT32_MAX) {
        return fail("bad trees line");
      }
      m->tree_offsets.resize(trees);
    } else if (key == "offsets") {
      if (!read_n(in, m->tree_offsets.size(), m->tree_offsets)) return fail("bad offsets");
    } else if (key == "classes") {
      if (!read_n(in, m->tree_offsets.size(), m->tree_class)) return fail("bad tree classes");
    } else if (key == "mlp") {
      size_t layers = 0;
      if (!(in >> layers) || layers == 0 || layers > static_cast<size_t>(kMaxMlpLayers)) return fail("bad mlp line");
      if (!read_n(in, layers + 1, m->layer_sizes)) return fail("bad layer sizes");
    } else if (key == "activation") {
      if (!read_one(in, m->activation_alpha) || !read_one(in, m->activation_beta)) return fail("bad activation");
    } else if (key == "members") {
      int k = 0;
      if (!read_one(in, k) || k < 1 || k > kMaxMlpMembers || !m->input_scale.empty()) {
        return fail("bad members (1.." + std::to_string(kMaxMlpMembers) + ", before input_scale)");
      }
      m->mlp_members = static_cast<uint8_t>(k);
    } else if (key == "input_scale") {
      if (m->layer_sizes.empty() || !read_n(in, 2u * m->layer_sizes.front() * members_of(*m), m->input_scale)) {
        return fail("bad input_scale");
      }
    } else if (key == "output_scale") {
      if (m->layer_sizes.empty() || !read_n(in, 2u * m->layer_sizes.back() * members_of(*m), m->output_scale)) {
        return fail("bad output_scale");
      }
    } else if (key == "weights") {
      size_t n = 0;
      for (size_t l = 0; l + 1 < m->layer_sizes.size(); ++l) n += (m->layer_sizes[l] + 1u) * m->layer_sizes[l + 1];
      if (!read_n(in, n * members_of(*m), m->weights)) return fail("bad weights");
    } else if (key == "end") {
      ended = true;
    } else {
      return fail("unknown record '" + key + "'");
    }
    if (const std::string extra = rest_of(in); !extra.empty()) {
      return fail("'" + extra + "' after the '" + key + "' record's fields");
    }
    if (ended) break;
  }
  // A directory opens as a stream and reads nothing; say what it is.
  if (f.bad()) return fail(std::string("read error (") + std::strerror(errno) + ")");
  if (!magic) return fail("empty file");
  if (!ended || pending_nodes > 0) return fail("truncated (no 'end')");
  if (m->features.version != kActivityFeatureVersion) {
    return fail("features version " + std::to_string(m->features.version) + ", this build computes " +
                std::to_string(kActivityFeatureVersion));
  }
  if (!activity_model_valid(m->view(), ActivityFeatures::kFeatureCount)) return fail("inconsistent model (indexes, sizes)");
  if (!ActivityFeatures::fits(m->features.rate_hz, m->features.window_s, m->features.hop_s,
                             activity_spectrum_decimation(m->features))) {
    return fail("features at " + std::to_string(m->features.rate_hz) + " Hz, window " +
                std::to_string(m->features.window_s) + " s, hop " + std::to_string(m->features.hop_s) +
                " s, spectrum decimation " + std::to_string(activity_spectrum_decimation(m->features)) +
                ": not what the features compute");
  }
  return m;
}

bool save_activity_model(HostActivityModel& m, const std::string& path, std::string& error) {
  std::ostringstream out;
  out << kMagic << ' ' << kFormatVersion << '\n';
  for (const std::string& c : m.comments) out << c << '\n';
  out << "kind " << kind_name(m.kind) << '\n';
  const ActivityFeatureConfig& c = m.features;
  out << "features " << c.version << ' ' << c.feature_count << ' ' << fmt(c.rate_hz) << ' ' << fmt(c.window_s)
      << ' ' << fmt(c.hop_s);
  if (c.spectrum_decimation > 1) out << ' ' << static_cast<int>(c.spectrum_decimation);
  out << '\n';
  out << "labels " << m.labels.size();
  for (const std::string& l : m.labels) out << ' ' << l;
  out << '\n';
  if (m.confirm_windows > 0) {
    out << "decision " << static_cast<int>(m.confirm_windows);
    if (m.window_stride_hops > 1) out << ' ' << static_cast<int>(m.window_stride_hops);
    out << '\n';
  }
  const auto floats = [&](const char* key, const std::vector<float>& values) {
    out << key;
    for (float v : values) out << ' ' << fmt(v);
    out << '\n';
  };
  if (!m.transitions.empty()) {
    floats("prior", m.class_prior);
    floats("transitions", m.transitions);
  }
  if (m.evidence_exponent > 0.0f) out << "evidence " << fmt(m.evidence_exponent) << '\n';
  if (!m.class_weights.empty()) floats("class_weights", m.class_weights);
  if (!m.min_windows.empty()) {
    out << "min_windows";
    for (uint8_t h : m.min_windows) out << ' ' << static_cast<int>(h);
    out << '\n';
  }
  if (!m.lead_in.empty()) {
    out << "lead_in";
    for (int8_t p : m.lead_in) out << ' ' << static_cast<int>(p);
    out << '\n';
  }
  if (m.kind == ActivityModelKind::kMlp) {
    out << "mlp " << (m.layer_sizes.size() - 1);
    for (uint16_t s : m.layer_sizes) out << ' ' << s;
    out << "\nactivation " << fmt(m.activation_alpha) << ' ' << fmt(m.activation_beta);
    if (m.mlp_members > 1) out << "\nmembers " << static_cast<int>(m.mlp_members);
    out << "\ninput_scale";
    for (float v : m.input_scale) out << ' ' << fmt(v);
    out << "\noutput_scale";
    for (float v : m.output_scale) out << ' ' << fmt(v);
    out << "\nweights";
    for (float v : m.weights) out << ' ' << fmt(v);
    out << '\n';
  } else {
    out << "trees " << m.tree_offsets.size() << ' ' << m.nodes.size() << "\noffsets";
    for (uint32_t o : m.tree_offsets) out << ' ' << o;
    out << '\n';
    if (m.kind == ActivityModelKind::kBoost) {
      out << "classes";
      for (uint16_t t : m.tree_class) out << ' ' << t;
      out << '\n';
    }
    for (const ActivityTreeNode& n : m.nodes) out << "node " << n.feature << ' ' << n.right << ' ' << fmt(n.value) << '\n';
  }
  out << "end\n";
  std::ofstream f(path);
  if (!f || !(f << out.str()) || !f.flush()) {
    error = path + ": cannot write";
    return false;
  }
  return true;
}

std::string activity_model_source(HostActivityModel& m, const std::string& ns, const std::string& origin) {
  const ActivityModel& v = m.view();
  std::ostringstream o;
  o << "// Generated by `kinema export-model` from " << origin << "; do not edit.\n"
    << "// " << kind_name(m.kind) << ", " << m.labels.size() << " classes, " << activity_model_bytes(v)
    << " bytes of model data.\n";
  for (const std::string& c : m.comments) o << "//" << c.substr(1) << '\n';
  o << "#pragma once\n#include \"classifiers/activity_model.hpp\"\n\nnamespace " << ns << " {\n\n";
  o << "inline constexpr const char* kLabels[] = {";
  for (size_t i = 0; i < m.labels.size(); ++i) o << (i ? ", " : "") << '"' << m.labels[i] << '"';
  o << "};\n";
  const auto array = [&](const char* type, const char* name, const auto& values, auto write) {
    o << "inline constexpr " << type << ' ' << name << "[] = {";
    for (size_t i = 0; i < values.size(); ++i) {
      o << (i % 8 == 0 ? "\n    " : " ");
      write(values[i]);
      o << ',';
    }
    o << "\n};\n";
  };
  const auto num = [&](auto x) { o << x; };
  const auto flt = [&](float x) { o << cfloat(x); };
  std::string trees = "nullptr", offsets = "nullptr", classes = "nullptr", sizes = "nullptr", weights = "nullptr",
              in_scale = "nullptr", out_scale = "nullptr", prior = "nullptr", transitions = "nullptr";
  if (!m.transitions.empty()) {
    array("float", "kClassPrior", m.class_prior, flt);
    array("float", "kTransitions", m.transitions, flt);
    prior = "kClassPrior";
    transitions = "kTransitions";
  }
  // The fields after the temporal model, in ActivityModel's order, each its
  // value or its default: only those up to the last one a model has are
  // written, so that the source of a model without them stays as it was
  // before they existed.
  std::vector<std::pair<std::string, bool>> optional = {
      {"nullptr", false}, {"nullptr", false}, {"0", false}, {"nullptr", false}};
  const auto small_ints = [&](const char* type, const char* name, const auto& values) {
    o << "inline constexpr " << type << ' ' << name << "[] = {";
    for (size_t i = 0; i < values.size(); ++i) o << (i ? ", " : "") << static_cast<int>(values[i]);
    o << "};\n";
  };
  if (!m.class_weights.empty()) {
    array("float", "kClassWeights", m.class_weights, flt);
    optional[0] = {"kClassWeights", true};
  }
  if (!m.min_windows.empty()) {
    small_ints("uint8_t", "kMinWindows", m.min_windows);
    optional[1] = {"kMinWindows", true};
  }
  if (m.mlp_members > 1) optional[2] = {std::to_string(m.mlp_members), true};
  if (!m.lead_in.empty()) {
    small_ints("int8_t", "kLeadIn", m.lead_in);
    optional[3] = {"kLeadIn", true};
  }
  while (!optional.empty() && !optional.back().second) optional.pop_back();
  std::string optional_fields;
  for (const auto& field : optional) optional_fields += "    " + field.first + ",\n";
  if (m.kind == ActivityModelKind::kMlp) {
    array("uint16_t", "kLayerSizes", m.layer_sizes, num);
    array("float", "kWeights", m.weights, flt);
    array("float", "kInputScale", m.input_scale, flt);
    array("float", "kOutputScale", m.output_scale, flt);
    sizes = "kLayerSizes";
    weights = "kWeights";
    in_scale = "kInputScale";
    out_scale = "kOutputScale";
  } else {
    array("uint32_t", "kTreeOffsets", m.tree_offsets, num);
    array("kinema::ActivityTreeNode", "kNodes", m.nodes, [&](const ActivityTreeNode& n) {
      o << '{' << n.feature << ", " << n.right << ", " << cfloat(n.value) << '}';
    });
    trees = "kNodes";
    offsets = "kTreeOffsets";
    if (m.kind == ActivityModelKind::kBoost) {
      array("uint16_t", "kTreeClass", m.tree_class, num);
      classes = "kTreeClass";
    }
  }
  static const char* const kKindNames[] = {"kForest", "kBoost", "kMlp"};
  o << "\ninline constexpr kinema::ActivityModel kModel = {\n"
    << "    kinema::ActivityModelKind::" << kKindNames[static_cast<int>(m.kind)] << ",\n"
    << "    {" << v.features.version << ", " << v.features.feature_count << ", " << cfloat(v.features.rate_hz) << ", "
    << cfloat(v.features.window_s) << ", " << cfloat(v.features.hop_s)
    << (v.features.spectrum_decimation > 1 ? ", " + std::to_string(v.features.spectrum_decimation) : std::string())
    << "},\n"
    << "    " << v.class_count << ", kLabels,\n"
    << "    " << v.tree_count << ", " << offsets << ", " << trees << ", " << v.node_count << ", " << classes << ",\n"
    << "    " << static_cast<int>(v.layer_count) << ", " << sizes << ", " << weights << ", " << v.weight_count << ", "
    << in_scale << ", " << out_scale << ", " << cfloat(v.activation_alpha) << ", " << cfloat(v.activation_beta) << ",\n"
    << "    " << static_cast<int>(v.confirm_windows) << ", " << static_cast<int>(v.window_stride_hops) << ",\n"
    << "    " << transitions << ", " << prior << ", " << cfloat(v.evidence_exponent) << ",\n"
    << optional_fields << "};\n\n}  // namespace " << ns << '\n';
  return o.str();
}

}  // namespace kinema::training
