#include "apps/kinema/activity_score.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "apps/kinema/json_writer.hpp"
#include "apps/kinema/replay.hpp"
#include "drivers/log/labelled_log.hpp"
#include "engine/pipeline.hpp"

namespace kinema::eval {
namespace {

constexpr double kUsPerS = 1e6;
constexpr int kLineBytes = 1 << 16;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t end = s.find(sep, start);
    out.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

/// Collects the events of a Pipeline (a host-side sink for replay's queue).
class WindowTap final : public Detector {
 public:
  WindowTap(const ActivityFeatureSettings& s, std::vector<RecordedWindow>& out) : features_(s), out_(out) {}
  void on_imu(const ImuFrame& frame, EventSink&) override {
    if (!features_.on_imu(frame)) return;
    RecordedWindow w;
    w.t_centre_us = features_.window().t_centre_us;
    w.t_emit_us = frame.sample->t_us;
    w.stream_start_us = features_.stream_start_us();
    std::copy(features_.window().features, features_.window().features + ActivityFeatures::kFeatureCount,
              w.features);
    out_.push_back(w);
  }
  void on_baro(const BaroSample& s, float altitude_m, EventSink&) override { features_.on_baro(s.t_us, altitude_m); }
  void on_gap(int64_t) override {}  // as ActivityClassifier: the features bridge short holes
  void reset() override { features_.reset(); }

 private:
  ActivityFeatures features_;
  std::vector<RecordedWindow>& out_;
};

bool open_reader(const std::string& path, log::LabelledLogReader& reader, std::string& error) {
  reader.set_diagnostic_sink([](const std::string&) {});  // counted; scoring reads every row itself
  if (!reader.open(path)) {
    error = reader.error();
    return false;
  }
  return true;
}

}  // namespace

bool read_truth_rows(const std::string& path, TruthRows& out, std::string& error) {
  out = TruthRows{};
  gzFile f = gzopen(path.c_str(), "rb");  // reads plain files too
  if (f == nullptr) {
    error = path + ": cannot open";
    return false;
  }
  std::unique_ptr<char[]> buf(new char[kLineBytes]);
  bool header = false;
  int it = -1, il = -1;
  std::string line;
  while (gzgets(f, buf.get(), kLineBytes) != nullptr) {
    line = buf.get();
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (!header) {
      if (!line.empty() && line[0] == '#') {
        const std::string body = trim(line.substr(1));
        const size_t colon = body.find(':');
        if (colon != std::string::npos) {
          const std::string key = trim(body.substr(0, colon)), value = trim(body.substr(colon + 1));
          if (key == "subject") out.subject = value;
          if (key == "device") out.device = value;
        }
        continue;
      }
      if (trim(line).empty()) continue;
      const std::vector<std::string> cols = split(line, ',');
      for (size_t i = 0; i < cols.size(); ++i) {
        if (cols[i] == "t") it = static_cast<int>(i);
        if (cols[i] == "label") il = static_cast<int>(i);
      }
      if (it < 0) {
        gzclose(f);
        error = path + ": no 't' column";
        return false;
      }
      header = true;
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line, ',');
    if (it >= static_cast<int>(cells.size())) continue;
    const std::string tc = trim(cells[it]);
    char* end = nullptr;
    const double t = std::strtod(tc.c_str(), &end);
    if (tc.empty() || end == nullptr || *end != '\0') continue;
    out.t_s.push_back(t);
    out.label.push_back(il >= 0 && il < static_cast<int>(cells.size()) ? trim(cells[il]) : std::string());
  }
  gzclose(f);
  return true;
}

namespace {

/// An ACTIVITY event as the scorer's mark, its label the classifier's string;
/// other events are not marks.
void add_activity_mark(const ActivityClassifier& classifier, const Event& e, std::vector<ActivityMark>& marks) {
  if (e.cls != EventClass::kActivity) return;
  const char* label = classifier.label(e.activity.label);
  marks.push_back(ActivityMark{e.t_us, e.t_emit_us, label != nullptr ? label : "", e.activity.confidence});
}

}  // namespace

bool run_activity(const std::string& path, const ActivityClassifierSettings& settings,
                  std::vector<ActivityMark>& events, std::string& error, const cli::ReplayOptions& replay) {
  events.clear();
  log::LabelledLogReader reader;
  if (!open_reader(path, reader, error)) return false;
  Pipeline pipeline(cli::settings_for(reader, {}));
  auto classifier = std::make_unique<ActivityClassifier>(settings);
  pipeline.add_detector(classifier.get());
  cli::ReplayHooks hooks;
  hooks.on_event = [&](const Event& e) {
    add_activity_mark(*classifier, e, events);
  };
  cli::replay(reader, pipeline, hooks, replay);
  cli::report_skipped_rows(reader);
  error = reader.error();
  return error.empty();
}

bool record_windows(const std::string& path, const ActivityFeatureSettings& settings,
                    std::vector<RecordedWindow>& windows, std::string& error, const cli::ReplayOptions& replay) {
  windows.clear();
  log::LabelledLogReader reader;
  if (!open_reader(path, reader, error)) return false;
  Pipeline pipeline(cli::settings_for(reader, {}));
  auto tap = std::make_unique<WindowTap>(settings, windows);
  pipeline.add_detector(tap.get());
  std::vector<int64_t> row_t_us;
  std::vector<std::string> row_label;
  cli::ReplayHooks hooks;
  hooks.on_row = [&](const log::LogRow& row, bool) {
    row_t_us.push_back(row.t_us);
    row_label.emplace_back(row.label);
  };
  cli::replay(reader, pipeline, hooks, replay);
  if (!reader.error().empty()) {
    error = reader.error();
    return false;
  }
  for (RecordedWindow& w : windows) {
    const auto at = std::upper_bound(row_t_us.begin(), row_t_us.end(), w.t_centre_us);
    w.label = at == row_t_us.begin() ? std::string() : row_label[static_cast<size_t>(at - row_t_us.begin()) - 1];
  }
  return true;
}

std::vector<ActivityMark> replay_decisions(const ActivityClassifierSettings& settings,
                                           const std::vector<RecordedWindow>& windows, const float* probs) {
  struct Sink final : EventSink {
    const ActivityClassifier* classifier = nullptr;
    std::vector<ActivityMark> events;
    void emit(const Event& e) override { add_activity_mark(*classifier, e, events); }
  } sink;
  auto classifier = std::make_unique<ActivityClassifier>(settings);
  sink.classifier = classifier.get();
  if (!classifier->enabled()) return {};
  const size_t k = classifier->model()->class_count;
  for (size_t i = 0; i < windows.size(); ++i) {
    const RecordedWindow& w = windows[i];
    classifier->decide(probs + i * k, w.t_centre_us, w.t_emit_us, w.stream_start_us, sink);
  }
  return std::move(sink.events);
}

void stagger_members(const std::vector<RecordedWindow>& windows, const std::vector<const float*>& member_probs,
                     size_t class_count, float* out) {
  MlpMemberStagger stagger;
  stagger.configure(static_cast<int>(member_probs.size()), static_cast<int>(class_count));
  for (size_t w = 0; w < windows.size(); ++w) {
    // A new stream restarts the turns, as it restarts the classifier's decision.
    if (w == 0 || windows[w].stream_start_us != windows[w - 1].stream_start_us) stagger.reset();
    const float* member = member_probs[static_cast<size_t>(stagger.next_member())];
    stagger.put(member + w * class_count, out + w * class_count);
  }
}

int ActivityScore::class_index(const std::string& label) const {
  const auto it = std::find(classes_.begin(), classes_.end(), label);
  return it == classes_.end() ? -1 : static_cast<int>(it - classes_.begin());
}

int ActivityScore::column_index(const std::string& label) {
  const int c = class_index(label);
  if (c >= 0) return c;
  auto it = std::find(extra_columns_.begin(), extra_columns_.end(), label);
  if (it == extra_columns_.end()) {
    extra_columns_.push_back(label);
    for (auto& row : counts_) row.push_back(0);
    it = extra_columns_.end() - 1;
  }
  return static_cast<int>(classes_.size() + static_cast<size_t>(it - extra_columns_.begin()));
}

void ActivityScore::add_file(const TruthRows& truth, std::vector<ActivityMark> events, double settle_s) {
  if (counts_.empty()) counts_.assign(classes_.size(), std::vector<uint64_t>(classes_.size(), 0));
  for (auto& row : counts_) row.resize(classes_.size() + extra_columns_.size(), 0);
  std::stable_sort(events.begin(), events.end(),
                   [](const ActivityMark& a, const ActivityMark& b) { return a.t_us < b.t_us; });
  const size_t n = truth.t_s.size();
  size_t next_event = 0;
  const std::string* predicted = nullptr;
  bool have_change = false;
  double last_change_s = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double t = truth.t_s[i];
    const int64_t t_us = std::llround(t * kUsPerS);
    while (next_event < events.size() && events[next_event].t_us <= t_us) predicted = &events[next_event++].label;
    const std::string& lab = truth.label[i];
    if (i > 0 && lab != truth.label[i - 1]) {
      have_change = true;
      last_change_s = t;
      // Decision latency: the first event after the change reporting the new
      // label, before the label changes again.
      if (class_index(lab) >= 0) {
        ++changes_;
        size_t seg_end = i + 1;
        while (seg_end < n && truth.label[seg_end] == lab) ++seg_end;
        const int64_t seg_end_us = seg_end < n ? std::llround(truth.t_s[seg_end] * kUsPerS) : INT64_MAX;
        for (const ActivityMark& e : events) {
          if (e.t_emit_us >= t_us && e.t_emit_us < seg_end_us && e.label == lab) {
            latencies_s_.push_back(static_cast<double>(e.t_emit_us - t_us) / kUsPerS);
            break;
          }
        }
      }
    }
    if (have_change && settle_s > 0.0 && t < last_change_s + settle_s) continue;
    if (lab.empty()) continue;
    const int ti = class_index(lab);
    if (ti < 0) continue;
    const int col = column_index(predicted != nullptr ? *predicted : std::string(kNone));
    ++counts_[static_cast<size_t>(ti)][static_cast<size_t>(col)];
    ++rows_;
    if (predicted != nullptr && *predicted == lab) ++correct_;
  }
}

double ActivityScore::accuracy() const { return rows_ > 0 ? static_cast<double>(correct_) / rows_ : 0.0; }

std::vector<ActivityScore::ClassFigures> ActivityScore::per_class() const {
  std::vector<ClassFigures> out;
  for (size_t c = 0; c < counts_.size(); ++c) {
    uint64_t support = 0, fp = 0;
    for (uint64_t v : counts_[c]) support += v;
    if (support == 0) continue;  // not present in the scored rows
    const uint64_t tp = counts_[c][c];
    for (size_t a = 0; a < counts_.size(); ++a) {
      if (a != c) fp += counts_[a][c];
    }
    ClassFigures f;
    f.name = classes_[c];
    f.support = support;
    f.precision = tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0;
    f.recall = static_cast<double>(tp) / static_cast<double>(support);
    f.f1 = f.precision + f.recall > 0 ? 2 * f.precision * f.recall / (f.precision + f.recall) : 0.0;
    out.push_back(f);
  }
  return out;
}

double ActivityScore::macro_f1() const {
  const std::vector<ClassFigures> pc = per_class();
  double sum = 0.0;
  for (const ClassFigures& f : pc) sum += f.f1;
  return pc.empty() ? 0.0 : sum / static_cast<double>(pc.size());
}

std::vector<std::string> ActivityScore::columns() const {
  std::vector<std::string> cols = classes_;
  std::vector<std::string> extra;
  bool none = false;
  for (const std::string& e : extra_columns_) {
    if (e == kNone) none = true; else extra.push_back(e);
  }
  std::sort(extra.begin(), extra.end());
  cols.insert(cols.end(), extra.begin(), extra.end());
  if (none) cols.push_back(kNone);
  return cols;
}

uint64_t ActivityScore::count(const std::string& truth, const std::string& predicted) const {
  const int t = class_index(truth);
  if (t < 0 || counts_.empty()) return 0;
  int col = class_index(predicted);
  if (col < 0) {
    const auto it = std::find(extra_columns_.begin(), extra_columns_.end(), predicted);
    if (it == extra_columns_.end()) return 0;
    col = static_cast<int>(classes_.size() + static_cast<size_t>(it - extra_columns_.begin()));
  }
  const auto& row = counts_[static_cast<size_t>(t)];
  return static_cast<size_t>(col) < row.size() ? row[static_cast<size_t>(col)] : 0;
}

double ActivityScore::median_latency_s() const {
  if (latencies_s_.empty()) return std::nan("");
  std::vector<double> v = latencies_s_;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string format_activity_report(const ActivityScore& s) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "rows scored: %llu\naccuracy:    %.4f\nmacro F1:    %.4f  (over %zu classes)\n",
                static_cast<unsigned long long>(s.rows()), s.accuracy(), s.macro_f1(), s.per_class().size());
  out += buf;
  out += "per class:   ";
  bool first = true;
  for (const auto& f : s.per_class()) {
    std::snprintf(buf, sizeof buf, "%s%s %.3f (n=%llu)", first ? "" : ", ", f.name.c_str(), f.f1,
                  static_cast<unsigned long long>(f.support));
    out += buf;
    first = false;
  }
  out += "\n";
  const std::vector<std::string> cols = s.columns();
  size_t w = 6;
  for (const std::string& c : cols) w = std::max(w, c.size());
  const int wi = static_cast<int>(w);
  out += "confusion (rows: truth, columns: predicted):\n";
  out += std::string(w + 1, ' ');
  for (size_t i = 0; i < cols.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%*.*s", i ? " " : "", wi, wi, cols[i].c_str());
    out += buf;
  }
  out += "\n";
  for (const std::string& r : s.classes()) {
    uint64_t total = 0;
    for (const std::string& c : cols) total += s.count(r, c);
    if (total == 0) continue;
    std::snprintf(buf, sizeof buf, "%*s ", wi, r.c_str());
    out += buf;
    for (size_t i = 0; i < cols.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%s%*llu", i ? " " : "", wi, static_cast<unsigned long long>(s.count(r, cols[i])));
      out += buf;
    }
    out += "\n";
  }
  std::snprintf(buf, sizeof buf, "decision latency: median %.3f s over %zu of %llu true changes reported\n",
                s.median_latency_s(), s.latencies_s().size(), static_cast<unsigned long long>(s.changes()));
  out += buf;
  return out;
}

std::string activity_score_json(const ActivityScore& s) {
  using cli::json_quote;
  std::string out;
  char buf[128];
  std::snprintf(buf, sizeof buf, "{\"rows\":%llu,\"accuracy\":%.6f,\"macro_f1\":%.6f,",
                static_cast<unsigned long long>(s.rows()), s.accuracy(), s.macro_f1());
  out += buf;
  out += "\"classes\":[";
  const auto pc = s.per_class();
  for (size_t i = 0; i < pc.size(); ++i) out += (i ? "," : "") + json_quote(pc[i].name);
  out += "],\"per_class\":{";
  for (size_t i = 0; i < pc.size(); ++i) {
    std::snprintf(buf, sizeof buf, ":{\"precision\":%.6f,\"recall\":%.6f,\"f1\":%.6f,\"support\":%llu}",
                  pc[i].precision, pc[i].recall, pc[i].f1, static_cast<unsigned long long>(pc[i].support));
    out += (i ? "," : "") + json_quote(pc[i].name) + buf;
  }
  out += "},\"confusion\":{\"rows\":[";
  const auto cols = s.columns();
  for (size_t i = 0; i < s.classes().size(); ++i) out += (i ? "," : "") + json_quote(s.classes()[i]);
  out += "],\"columns\":[";
  for (size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + json_quote(cols[i]);
  out += "],\"counts\":[";
  for (size_t r = 0; r < s.classes().size(); ++r) {
    out += r ? ",[" : "[";
    for (size_t c = 0; c < cols.size(); ++c) {
      out += (c ? "," : "") + std::to_string(s.count(s.classes()[r], cols[c]));
    }
    out += "]";
  }
  std::snprintf(buf, sizeof buf, "]},\"latency_median_s\":%.6f,\"changes\":%llu,\"changes_reported\":%zu}",
                std::isnan(s.median_latency_s()) ? -1.0 : s.median_latency_s(),
                static_cast<unsigned long long>(s.changes()), s.latencies_s().size());
  out += buf;
  return out;
}

}  // namespace kinema::eval
