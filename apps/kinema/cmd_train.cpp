// `kinema train activity DIR --out FILE`: trains an activity model on the
// labelled logs in DIR with OpenCV, cross-validated by subject.
//
// Windows come from the core's own features (features/activity_features), so
// training sees exactly what the firmware computes; a window's label is the
// row's label at its centre. Subjects (`# subject:`) are dealt into K folds;
// each model type is trained on K-1 folds and scored on the held-out one both
// per window (OpenCV's prediction) and, for the exportable types, row by row
// through the core classifier with its hysteresis, exactly as `kinema eval
// activity` scores (the classifier's decision replayed on the core model's
// probabilities for the windows it classifies: the events a full run gives).
// Optionally the decision's class weights or minimum durations are chosen
// nested (fold k's on the other folds' out-of-fold rows). The (type,
// decoding) with the best row-by-row macro F1 (accuracy on ties) is trained
// on everything and written.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "apps/kinema/activity_score.hpp"
#include "apps/kinema/attitude_score.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/decision_tuning.hpp"
#include "classifiers/training/activity_trainer.hpp"
#include "drivers/log/labelled_log.hpp"

namespace kinema::cli {
namespace {

/// --mlp-iterations' ceiling, against a slip of the keyboard: 1 000 RPROP
/// epochs already score lower on held-out subjects than 300 (models/README.md).
constexpr int kMaxMlpIterations = 100000;

constexpr const char* kHelp =
    "usage: kinema train activity DIR --out FILE [--device NAME] [--classes A,B,...]\n"
    "         [--types rtrees,boost,mlp,svm] [--folds K] [--window S] [--hop S]\n"
    "         [--rate HZ] [--spectrum-decimation N] [--settle S] [--trees N] [--weak N]\n"
    "         [--depth N] [--stride N]\n"
    "         [--evidence LIST] [--class-weights] [--min-windows]\n"
    "         [--fully-nested] [--no-lead-in] [--no-gyro] [--confirm N] [--smooth N]\n"
    "         [--hidden N[,N]] [--mlp-iterations N] [--mlp-method rprop|backprop]\n"
    "         [--mlp-members K] [--seed N]\n"
    "         [--drop-features NAMES] [--max-files N]\n"
    "\n"
    "Trains an activity model (OpenCV ml) on the labelled logs in DIR (rows'\n"
    "`label`), reports subject-wise K-fold cross-validation (`# subject:`) for\n"
    "each model type, and writes the best exportable one (by row-by-row CV\n"
    "macro F1) to FILE, with its label set and feature configuration.\n"
    "\n"
    "  --device NAME     only files whose `# device:` is NAME (phone, watch)\n"
    "  --classes LIST    classes to learn (default: every label in the data)\n"
    "  --types LIST      model types to cross-validate (default rtrees,boost,mlp,svm)\n"
    "  --folds K         folds (default 5; subjects dealt round-robin)\n"
    "  --window S        window length, s (default 2.56; at most 16 hops and 128 ticks:\n"
    "                    2.56 s at 50 Hz)\n"
    "  --hop S           hop, s (default 0.32)\n"
    "  --rate HZ         internal feature rate, Hz (default 50)\n"
    "  --spectrum-decimation N  ticks averaged into one point of the spectra, 1-4\n"
    "                    (default 1): the FFT spans N times as long, bins N times\n"
    "                    finer; the hop is rounded to whole N ticks. The model\n"
    "                    records it\n"
    "  --settle S        scoring: seconds left out after a true change (default 2)\n"
    "  --trees N         random trees: forest size (default 40)\n"
    "  --weak N          boosting: trees per class (default 60)\n"
    "  --depth N         boosting: depth of each tree (default 3)\n"
    "  --hidden N[,N]    MLP: widths of its 1-3 hidden layers, input side first,\n"
    "                    each 1-128 (default 48)\n"
    "  --mlp-iterations N  MLP: most training epochs, 1-100000 (default 300; fewer\n"
    "                    once an epoch changes the error by less than 1e-5)\n"
    "  --mlp-method M    MLP: rprop or backprop (default rprop)\n"
    "  --mlp-members K   MLP: an ensemble of K nets, 1-8 (default 1), each its own\n"
    "                    initialisation (seeds N..N+K-1), their normalised outputs\n"
    "                    averaged, one net evaluated per window in turn (the core\n"
    "                    classifier's stagger: the mean of each net's latest output);\n"
    "                    the CV also prints each member alone and the mean of the\n"
    "                    first 2..K, plain and staggered (the same fits), for comparison\n"
    "  --seed N          MLP: which initial weights and back-propagation sample\n"
    "                    order, 1-10000 (default 1: OpenCV's own; the CV of a seed\n"
    "                    reproduces to the last digit)\n"
    "  --confirm N, --smooth N  classifier hysteresis in the CV (defaults: the classifier's);\n"
    "                    the model file records the confirm count it was scored with\n"
    "  --stride N        the classifier evaluates a window every N hops (default 1):\n"
    "                    trained on the windows of every hop, scored and recorded\n"
    "                    with the stride (1/N of the per-window cost)\n"
    "  --evidence LIST   temporal decoding in the CV, each scored (default off): a number\n"
    "                    E decodes with a forward filter over the transition matrix\n"
    "                    learned from the training labels, E the exponent on each\n"
    "                    window's evidence; `off` decides on the windows alone. The\n"
    "                    model gets the best (type, decoding) pair\n"
    "  --class-weights   also score each (type, decoding) with per-class weights on\n"
    "                    the window probabilities chosen to maximise row-by-row\n"
    "                    macro F1, nested: fold k's weights are chosen on the other\n"
    "                    folds' out-of-fold rows only, and that is the figure\n"
    "                    reported and compared; the model gets the weights chosen\n"
    "                    on every fold's out-of-fold rows\n"
    "  --min-windows     the same for a minimum duration per class, in classified\n"
    "                    windows (0-10): once a class is reported no other is before\n"
    "                    it has been in force that long (reported late, dated as before)\n"
    "  --fully-nested    with those: fold k's choice is made on out-of-fold rows of\n"
    "                    models trained without fold k too (K-1 more models per fold)\n"
    "  --no-lead-in      derive no lead-in classes (ActivityModel::lead_in): by default\n"
    "                    a class that no training recording starts in and whose\n"
    "                    segments follow one other class's (at least 95 % of those\n"
    "                    that follow another class's) gets that class as its lead-in,\n"
    "                    derived from the training folds' labels in the CV and from\n"
    "                    all of them for the model; the classifier then reports a\n"
    "                    stream that opens in the class as the lead-in up to the\n"
    "                    first window's centre\n"
    "  --no-gyro         leave every file's gyroscope columns out, as an\n"
    "                    accelerometer-only device would have recorded the motion:\n"
    "                    a model for such devices (the model file's comments say so;\n"
    "                    score it with `kinema eval activity --no-gyro`)\n"
    "  --drop-features NAMES  features (names as in the core, e.g.\n"
    "                    sway.yaw_rate_log_std) the model leaves out: trained on the\n"
    "                    others, it never reads them (features of another\n"
    "                    placement); the model file's comments list them\n"
    "  --max-files N     use only the first N files (quick runs, tests)\n";

struct FileData {
  std::string path;
  std::string subject;
  int fold = 0;
  eval::TruthRows truth;
  training::TrainingSet windows;  ///< labelled windows only
  std::vector<int> sequence;      ///< class index of every window in time order, -1: none
  std::vector<int> rows;          ///< class index of every row in time order, -1: none
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    size_t end = s.find(',', start);
    if (end == std::string::npos) end = s.size();
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

bool parse_float(const std::string& s, float& out) {
  char* end = nullptr;
  out = std::strtof(s.c_str(), &end);
  return !s.empty() && end != nullptr && *end == '\0' && out > 0.0f;
}

/// A whole number in [lo, hi] and nothing else.
bool parse_int(const std::string& s, int lo, int hi, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || end == nullptr || *end != '\0' || v < lo || v > hi) return false;
  out = static_cast<int>(v);
  return true;
}

/// --hidden, --mlp-iterations, --mlp-method into `p`; empty, or why not.
std::string parse_mlp_options(Args& args, training::TrainParams& p) {
  std::string value;
  char why[160];
  if (args.value("hidden", value)) {
    p.mlp_hidden.clear();
    for (const std::string& w : split_list(value)) {
      int n = 0;
      if (!parse_int(w, 1, kMaxMlpWidth, n)) {
        std::snprintf(why, sizeof why, "--hidden %s: each width a whole number 1-%d", value.c_str(), kMaxMlpWidth);
        return why;
      }
      p.mlp_hidden.push_back(n);
    }
    if (p.mlp_hidden.empty() || p.mlp_hidden.size() > static_cast<size_t>(kMaxMlpLayers - 1)) {
      std::snprintf(why, sizeof why, "--hidden %s: 1-%d hidden layers (the core evaluates %d weight layers)",
                    value.c_str(), kMaxMlpLayers - 1, kMaxMlpLayers);
      return why;
    }
  }
  if (!args.number("mlp-iterations", {1, kMaxMlpIterations, "", true}, p.mlp_iterations)) return args.error();
  if (args.value("mlp-method", value) && !training::parse_mlp_method(value, p.mlp_method)) {
    return "--mlp-method " + value + ": rprop or backprop";
  }
  if (!args.number("mlp-members", {1, kMaxMlpMembers, "", true}, p.mlp_members)) return args.error();
  if (!args.number("seed", {1, static_cast<double>(training::kMaxMlpSeed), "", true}, p.seed)) return args.error();
  if (p.seed + static_cast<uint64_t>(p.mlp_members) - 1 > training::kMaxMlpSeed) {
    std::snprintf(why, sizeof why, "--seed %llu with --mlp-members %d: the members' seeds pass %llu",
                  static_cast<unsigned long long>(p.seed), p.mlp_members,
                  static_cast<unsigned long long>(training::kMaxMlpSeed));
    return why;
  }
  return "";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct CvResult;
std::string candidate_name(const CvResult& r);

/// A temporal decoding the CV scores: evidence exponent, 0 = no filter.
std::string decoding_name(float evidence) {
  if (evidence <= 0.0f) return "windows";
  char buf[32];
  std::snprintf(buf, sizeof buf, "filter %g", static_cast<double>(evidence));
  return buf;
}

std::string labels_text(const std::vector<std::string>& labels) {
  std::string out;
  for (const std::string& l : labels) out += (out.empty() ? "" : " ") + l;
  return out;
}

struct CvResult {
  training::ModelType type;
  /// kMlp: nets averaged (TrainParams::mlp_members); `seed` > 0: one net of
  /// that seed scored alone (a member of the ensemble, for its spread).
  int members = 1;
  /// members > 1: one member per classified window, in turn (MlpMemberStagger,
  /// what the core classifier does), instead of all of them.
  bool staggered = false;
  uint64_t seed = 0;
  float evidence = 0.0f;  ///< the decoding (decoding_name)
  const char* tuned = nullptr;  ///< scored with this TuningSearch's choice, nested; nullptr = none
  Tuning tuning;               ///< tuned: chosen on every fold's out-of-fold rows
  double in_sample_f1 = 0.0;   ///< tuned: macro F1 with that choice (optimistic)
  double window_accuracy = 0.0;
  bool rows_scored = false;
  double accuracy = 0.0, macro_f1 = 0.0, latency_s = 0.0;
  double train_s = 0.0;
  uint32_t model_bytes = 0;  ///< of the last fold's model
};

/// The type, and for an MLP ensemble or one of its members alone which.
std::string candidate_name(const CvResult& r) {
  std::string name = training::model_type_name(r.type);
  if (r.seed > 0) return name + " seed " + std::to_string(r.seed);
  if (r.members > 1) name += " x" + std::to_string(r.members) + (r.staggered ? " staggered" : "");
  return name;
}

/// What the command line asks for, checked.
struct TrainOptions {
  std::string dir;       ///< DIR: the labelled logs
  std::string out_path;  ///< --out
  std::string device;    ///< --device; empty: every file
  std::string classes_arg;  ///< --classes as given; empty: every label seen
  std::string drop_arg;     ///< --drop-features as given (the model file's comment)
  std::vector<training::ModelType> types;  ///< --types, cross-validated in this order
  std::vector<float> decodings;            ///< --evidence: exponents, 0 = off
  std::vector<std::string> dropped;        ///< --drop-features, split
  bool class_weights = false, min_windows = false, fully_nested = false;
  bool lead_in = true;  ///< derive lead-in classes (not --no-lead-in)
  cli::ReplayOptions replay;  ///< how every file is read (--no-gyro: drop_gyro)
  const char* nesting = " (nested)";  ///< how the tuned figures are labelled
  int folds = 5;
  size_t max_files = 0;  ///< 0: every file
  double settle_s = 2.0;
  ActivityFeatureSettings fs;
  training::TrainParams params;
  ActivityClassifierSettings decision;  ///< hysteresis used in the row-by-row CV
  ActivityFeatureConfig config;         ///< the window the features compute
};

/// Reads and checks the options into `o`; kExitOk, or the exit code after
/// printing why not.
int parse_options(Args& args, TrainOptions& o) {
  std::string types_arg = "rtrees,boost,mlp,svm", evidence_arg = "off";
  args.value("drop-features", o.drop_arg);
  o.class_weights = args.flag("class-weights");
  o.min_windows = args.flag("min-windows");
  o.fully_nested = args.flag("fully-nested");
  o.lead_in = !args.flag("no-lead-in");
  o.replay.drop_gyro = args.flag("no-gyro");
  o.nesting = o.fully_nested ? " (fully nested)" : " (nested)";
  args.value("evidence", evidence_arg);
  args.value("out", o.out_path);
  args.value("device", o.device);
  args.value("classes", o.classes_arg);
  args.value("types", types_arg);
  args.number("folds", {2, 100, "", true}, o.folds);
  args.number("max-files", {1, 1e6, "", true}, o.max_files);
  args.number("settle", {0.0, 60.0, "s"}, o.settle_s);
  args.number("trees", {1, 1000, "", true}, o.params.rtrees_trees);
  args.number("weak", {1, 1000, "", true}, o.params.boost_weak_count);
  args.number("depth", {1, 30, "", true}, o.params.boost_max_depth);
  if (const std::string why = parse_mlp_options(args, o.params); !why.empty()) {
    std::fprintf(stderr, "kinema train activity: %s\n%s", why.c_str(), kHelp);
    return kExitUsage;
  }
  // The CV scores with the classifier's default unless --confirm is given;
  // either way the model records the value it was scored with.
  o.decision.confirm_windows = ActivityClassifier::kDefaultConfirmWindows;
  args.number("confirm", {1, 255, "", true}, o.decision.confirm_windows);
  args.number("smooth", {1, ActivityClassifier::kMaxSmoothingWindows, "", true}, o.decision.smoothing_windows);
  o.decision.window_stride_hops = 1;
  args.number("stride", {1, 255, "", true}, o.decision.window_stride_hops);
  args.number("window", {0.02, 60.0, "s"}, o.fs.window_s);
  args.number("hop", {0.02, 60.0, "s"}, o.fs.hop_s);
  args.number("rate", {1.0, 1000.0, "Hz"}, o.fs.rate_hz);
  args.number("spectrum-decimation", {1, ActivityFeatures::kMaxSpectrumDecimation, "", true},
              o.fs.spectrum_decimation);
  std::string why;
  for (const std::string& e : split_list(evidence_arg)) {
    float v = 0.0f;
    if (e == "off") o.decodings.push_back(0.0f);
    else if (parse_float(e, v)) o.decodings.push_back(v);
    else why = "--evidence: '" + e + "' is neither off nor a positive number";
  }
  if (why.empty() && o.decodings.empty()) why = "--evidence needs off or a positive number";
  // Fully nested: fold k's inner models leave out k and the fold they predict.
  if (why.empty() && o.fully_nested && (o.folds < 3 || !(o.class_weights || o.min_windows))) {
    why = "--fully-nested needs --folds 3 or more and --class-weights or --min-windows";
  }
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty()) why = args.error();
  if (why.empty() && (pos.size() != 1 || o.out_path.empty())) why = "give DIR and --out FILE";
  if (!why.empty()) {
    std::fprintf(stderr, "kinema train activity: %s\n%s", why.c_str(), kHelp);
    return kExitUsage;
  }
  o.dir = pos[0];
  for (const std::string& t : split_list(types_arg)) {
    training::ModelType mt;
    if (!training::parse_model_type(t, mt)) {
      std::fprintf(stderr, "kinema train activity: unknown model type '%s'\n", t.c_str());
      return kExitUsage;
    }
    o.types.push_back(mt);
  }
  o.dropped = split_list(o.drop_arg);
  for (const std::string& name : o.dropped) {
    const int index = ActivityFeatures::feature_index(name.c_str());
    if (index < 0) {
      std::fprintf(stderr, "kinema train activity: --drop-features: no feature named '%s'\n", name.c_str());
      return kExitUsage;
    }
    o.params.dropped_features.push_back(index);
  }
  // The window the features compute: --window rounded to whole hops, and at
  // most kMaxBlocks hops and kMaxWindowTicks ticks. A longer one is cut there;
  // say so, rather than train and report on a window other than the one asked.
  ActivityFeatures probe(o.fs);
  o.config.version = kActivityFeatureVersion;
  o.config.feature_count = ActivityFeatures::kFeatureCount;
  o.config.rate_hz = probe.settings().rate_hz;
  o.config.hop_s = probe.hop_ticks() * probe.tick_period_s();
  o.config.window_s = probe.window_ticks() * probe.tick_period_s();
  o.config.spectrum_decimation = static_cast<uint8_t>(probe.settings().spectrum_decimation);
  if (o.config.window_s < o.fs.window_s - 0.5f * o.config.hop_s) {
    std::fprintf(stderr,
                 "kinema train activity: --window %g s is longer than the features hold (%d hops, %d ticks at "
                 "%g Hz): trained on %.2f s windows\n",
                 static_cast<double>(o.fs.window_s), ActivityFeatures::kMaxBlocks, ActivityFeatures::kMaxWindowTicks,
                 static_cast<double>(o.config.rate_hz), static_cast<double>(o.config.window_s));
  }
  return kExitOk;
}

/// The recordings, their labelled windows and their folds.
struct TrainingData {
  std::vector<FileData> files;
  std::vector<std::string> labels;  ///< the classes, in model order
  size_t subject_count = 0;
  /// Per file, the windows the classifier evaluates (every stride-th hop) with
  /// what its decision needs.
  std::vector<std::vector<eval::RecordedWindow>> classified;

  size_t class_count() const { return labels.size(); }

  /// The training windows of every fold but `skip` and `also_skip` (-1: none).
  training::TrainingSet gather(int skip, int also_skip) const {
    training::TrainingSet set;
    set.feature_count = ActivityFeatures::kFeatureCount;
    for (const FileData& f : files) {
      if (f.fold == skip || f.fold == also_skip) continue;
      set.x.insert(set.x.end(), f.windows.x.begin(), f.windows.x.end());
      set.y.insert(set.y.end(), f.windows.y.begin(), f.windows.y.end());
    }
    return set;
  }

  /// The temporal model learned from the labels of every fold but `fold`.
  training::TemporalModel temporal_of(int fold, int stride_hops) const {
    std::vector<const std::vector<int>*> seqs;
    for (const FileData& f : files) {
      if (f.fold != fold) seqs.push_back(&f.sequence);
    }
    return training::estimate_temporal_model(seqs, static_cast<int>(labels.size()), stride_hops);
  }

  /// The lead-in classes the labels of every fold but `fold` give.
  training::LeadIns lead_ins_of(int fold) const {
    std::vector<const std::vector<int>*> rows;
    for (const FileData& f : files) {
      if (f.fold != fold) rows.push_back(&f.rows);
    }
    return training::derive_lead_ins(rows, static_cast<int>(labels.size()));
  }
  /// lead_ins_of(fold) for every fold, derived once (load_windows) for every
  /// model type's fold models; empty with --no-lead-in.
  std::vector<training::LeadIns> fold_lead_ins;
};

/// What derive_lead_ins found, one line: each class with a lead-in, with its
/// counts, and the classes without.
std::string lead_ins_text(const training::LeadIns& l, const std::vector<std::string>& labels) {
  std::string with, without;
  char buf[200];
  for (size_t c = 0; c < labels.size(); ++c) {
    if (l.lead_in[c] == ActivityModel::kNoLeadIn) {
      without += (without.empty() ? "" : " ") + labels[c];
      continue;
    }
    std::snprintf(buf, sizeof buf, "%s%s after %s (%d of %d segments that follow a recording's first)", with.empty() ? "" : "; ",
                  labels[c].c_str(), labels[static_cast<size_t>(l.lead_in[c])].c_str(), l.from_predecessor[c],
                  l.followers[c]);
    with += buf;
  }
  return (with.empty() ? std::string("none") : with) + (without.empty() ? "" : "; none for " + without);
}

/// Step 1: the windows of every file, from the core's features, labelled and
/// dealt into folds by subject; prints the data summary. kExitOk or the exit
/// code after printing why not.
int load_windows(const TrainOptions& o, TrainingData& d) {
  std::string why_none;
  std::vector<std::string> paths = eval::list_recordings(o.dir, &why_none);
  if (paths.empty()) {
    std::fprintf(stderr, "kinema train activity: %s\n", why_none.c_str());
    return kExitBadInput;
  }
  std::vector<std::vector<eval::RecordedWindow>> raw;
  std::set<std::string> seen_labels;
  for (const std::string& p : paths) {
    if (o.max_files > 0 && d.files.size() >= o.max_files) break;
    FileData fd;
    fd.path = p;
    std::string error;
    if (!eval::read_truth_rows(p, fd.truth, error)) {
      std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
      return kExitBadInput;
    }
    if (!o.device.empty() && fd.truth.device != o.device) continue;
    fd.subject = fd.truth.subject.empty() ? p : fd.truth.subject;
    std::vector<eval::RecordedWindow> w;
    if (!eval::record_windows(p, o.fs, w, error, o.replay)) {
      std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
      return kExitBadInput;
    }
    for (const auto& x : w) {
      if (!x.label.empty()) seen_labels.insert(x.label);
    }
    raw.push_back(std::move(w));
    d.files.push_back(std::move(fd));
  }
  if (d.files.empty()) {
    std::fprintf(stderr, "kinema train activity: no recordings%s in %s\n",
                 o.device.empty() ? "" : (" of device " + o.device).c_str(), o.dir.c_str());
    return kExitBadInput;
  }
  d.labels = o.classes_arg.empty() ? std::vector<std::string>(seen_labels.begin(), seen_labels.end())
                                   : split_list(o.classes_arg);
  if (d.labels.size() < 2 || d.labels.size() > static_cast<size_t>(kMaxActivityClasses)) {
    std::fprintf(stderr, "kinema train activity: need 2..%d classes, have %zu\n", kMaxActivityClasses,
                 d.labels.size());
    return kExitBadInput;
  }
  std::map<std::string, int> label_index;
  for (size_t i = 0; i < d.labels.size(); ++i) label_index[d.labels[i]] = static_cast<int>(i);
  // A label's class index, -1 for one outside the classes (or none).
  const auto class_of = [&label_index](const std::string& label) {
    const auto it = label_index.find(label);
    return it == label_index.end() ? -1 : it->second;
  };
  std::set<std::string> subjects;
  for (const FileData& f : d.files) subjects.insert(f.subject);
  d.subject_count = subjects.size();
  std::map<std::string, int> subject_fold;
  int k = 0;
  for (const std::string& s : subjects) subject_fold[s] = k++ % o.folds;
  size_t total_windows = 0;
  for (size_t i = 0; i < d.files.size(); ++i) {
    FileData& f = d.files[i];
    f.fold = subject_fold[f.subject];
    f.windows.feature_count = ActivityFeatures::kFeatureCount;
    for (const std::string& label : f.truth.label) f.rows.push_back(class_of(label));
    for (const auto& w : raw[i]) {
      const int c = class_of(w.label);
      f.sequence.push_back(c);
      if (c < 0) continue;
      f.windows.x.insert(f.windows.x.end(), w.features, w.features + ActivityFeatures::kFeatureCount);
      f.windows.y.push_back(c);
    }
    total_windows += f.windows.rows();
  }
  std::printf("# %zu files, %zu subjects, %zu labelled windows (%.2f s every %.2f s at %g Hz), %zu classes, "
              "%d folds by subject; settle %.2f s%s\n",
              d.files.size(), d.subject_count, total_windows, o.config.window_s, o.config.hop_s, o.config.rate_hz,
              d.labels.size(), o.folds, o.settle_s, o.replay.drop_gyro ? "; the gyroscope left out (--no-gyro)" : "");
  if (o.lead_in) {
    for (int fold = 0; fold < o.folds; ++fold) {
      d.fold_lead_ins.push_back(d.lead_ins_of(fold));
      std::printf("# fold %d lead-ins: %s\n", fold, lead_ins_text(d.fold_lead_ins.back(), d.labels).c_str());
    }
  }
  if (o.config.spectrum_decimation > 1) {
    const ActivityFeatures probe(o.fs);
    std::printf("# spectra on means of %d ticks: %d points (%.2f s), bins %.3f Hz\n",
                static_cast<int>(o.config.spectrum_decimation), probe.fft_span_points(),
                probe.fft_span_points() * o.config.spectrum_decimation * probe.tick_period_s(),
                static_cast<double>(probe.bin_hz()));
  }
  std::fflush(stdout);
  return kExitOk;
}

/// Step 1b: the windows the classifier evaluates, so that each fold's model is
/// scored row by row by replaying the decision (ActivityClassifier::decide)
/// on its probabilities for them — the events run_activity gives, without
/// computing the features again for every fold, decoding and tuning candidate.
int load_classified_windows(const TrainOptions& o, TrainingData& d) {
  ActivityFeatureSettings run_fs = o.fs;
  run_fs.window_stride_hops = o.decision.window_stride_hops;
  d.classified.assign(d.files.size(), {});
  for (size_t i = 0; i < d.files.size(); ++i) {
    std::string error;
    if (!eval::record_windows(d.files[i].path, run_fs, d.classified[i], error, o.replay)) {
      std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
      return kExitBadInput;
    }
  }
  return kExitOk;
}

using Probabilities = std::vector<std::vector<float>>;  ///< per file, per classified window, per class

/// One model type's fold models and out-of-fold probabilities.
struct TypeFolds {
  CvResult base;  ///< type, window accuracy, model size, training time
  std::chrono::steady_clock::time_point t_start;
  /// Every file's out-of-fold model probabilities for its classified windows.
  Probabilities oof;
  /// An MLP ensemble (--mlp-members K > 1): each member's out-of-fold
  /// probabilities (oof is member 0's), and its core probabilities for every
  /// held-out labelled window (window_truth: their classes), so that the mean
  /// of any first k members is scored from the same fits.
  std::vector<Probabilities> member_oof;
  std::vector<std::vector<float>> member_windows;
  std::vector<int> window_truth;
  uint32_t member_bytes = 0;  ///< what each member beyond the first adds to the model
  /// Each fold's core model (the decision replays need its settings); null: none.
  std::vector<std::unique_ptr<training::HostActivityModel>> fold_models;
  /// --fully-nested: inner[k][i], file i's probabilities from a model trained
  /// on neither its fold nor fold k (what fold k's choice is made on).
  std::vector<Probabilities> inner;
};

/// The classified windows' probabilities of fold `fold`'s files under `view`.
void predict_fold(const TrainingData& d, const ActivityModel& view, int fold, Probabilities& out) {
  const size_t class_count = d.class_count();
  for (size_t i = 0; i < d.files.size(); ++i) {
    if (d.files[i].fold != fold) continue;
    out[i].resize(d.classified[i].size() * class_count);
    for (size_t w = 0; w < d.classified[i].size(); ++w) {
      activity_model_predict(view, d.classified[i][w].features, out[i].data() + w * class_count);
    }
  }
}

/// Step 2a: trains `type` on each fold's complement, scores it per window and,
/// if exportable, predicts the held-out fold's classified windows.
TypeFolds train_folds(const TrainOptions& o, const TrainingData& d, training::ModelType type) {
  const size_t class_count = d.class_count();
  const int folds = o.folds;
  TypeFolds t;
  uint64_t win_correct = 0, win_total = 0;
  uint32_t model_bytes = 0;
  bool rows_scored = false;
  t.t_start = std::chrono::steady_clock::now();
  t.oof.resize(d.files.size());
  t.fold_models.resize(static_cast<size_t>(folds));
  // An ensemble's members are trained one by one (one net each, seed + m),
  // so that every first k of them can be scored.
  const int members = type == training::ModelType::kMlp ? o.params.mlp_members : 1;
  if (members > 1) {
    t.member_oof.assign(static_cast<size_t>(members), Probabilities(d.files.size()));
    t.member_windows.resize(static_cast<size_t>(members));
  }
  for (int fold = 0; fold < folds; ++fold) {
    const training::TrainingSet train = d.gather(fold, -1);
    if (train.rows() == 0) continue;
    for (int m = 0; m < members; ++m) {
      training::TrainParams p = o.params;
      p.mlp_members = 1;
      p.seed = o.params.seed + static_cast<uint64_t>(m);
      auto model = training::train_model(type, train, static_cast<int>(class_count), p);
      if (m == 0) {
        for (const FileData& f : d.files) {
          if (f.fold != fold) continue;
          for (size_t i = 0; i < f.windows.rows(); ++i) {
            win_correct += model->predict(f.windows.row(i)) == f.windows.y[i];
            ++win_total;
          }
        }
      }
      if (!model->exportable()) break;
      auto core = model->export_model(d.labels, o.config);
      const ActivityModel& view = core->view();
      if (members > 1) {
        predict_fold(d, view, fold, t.member_oof[static_cast<size_t>(m)]);
        std::vector<float>& w = t.member_windows[static_cast<size_t>(m)];
        for (const FileData& f : d.files) {
          if (f.fold != fold) continue;
          for (size_t i = 0; i < f.windows.rows(); ++i) {
            w.resize(w.size() + class_count);
            activity_model_predict(view, f.windows.row(i), w.data() + w.size() - class_count);
            if (m == 0) t.window_truth.push_back(f.windows.y[i]);
          }
        }
      }
      if (m > 0) continue;
      model_bytes = activity_model_bytes(view);
      // A member more: its weights and input and output scales.
      t.member_bytes = (view.weight_count + 2u * (view.layer_sizes != nullptr
                                                      ? view.layer_sizes[0] + view.layer_sizes[view.layer_count]
                                                      : 0u)) *
                       static_cast<uint32_t>(sizeof(float));
      predict_fold(d, view, fold, t.oof);
      if (o.lead_in) {
        // From the training folds' labels, as the model's own from all of them.
        const training::LeadIns& lead_ins = d.fold_lead_ins[static_cast<size_t>(fold)];
        if (lead_ins.any()) core->lead_in = lead_ins.lead_in;
      }
      t.fold_models[static_cast<size_t>(fold)] = std::move(core);
      rows_scored = true;
    }
  }
  if (rows_scored && o.fully_nested) {
    t.inner.assign(static_cast<size_t>(folds), Probabilities(d.files.size()));
    for (int k = 0; k < folds; ++k) {
      for (int j = 0; j < folds; ++j) {
        if (j == k) continue;
        const training::TrainingSet train = d.gather(k, j);
        if (train.rows() == 0) continue;
        auto core = training::train_model(type, train, static_cast<int>(class_count), o.params)
                        ->export_model(d.labels, o.config);
        predict_fold(d, core->view(), j, t.inner[static_cast<size_t>(k)]);
      }
    }
  }
  t.base.type = type;
  t.base.train_s = seconds_since(t.t_start);
  t.base.model_bytes = model_bytes;
  t.base.rows_scored = rows_scored;
  t.base.window_accuracy = win_total ? static_cast<double>(win_correct) / win_total : 0.0;
  return t;
}

/// Step 2b: one (type, decoding) candidate scored row by row through the
/// core classifier, plain and with each asked tuning search (nested).
class DecodingCv {
 public:
  using Take = std::function<bool(const FileData&)>;

  DecodingCv(const TrainOptions& o, const TrainingData& d, TypeFolds& t, float evidence,
             std::vector<CvResult>& results)
      : o_(o), d_(d), t_(t), evidence_(evidence), results_(results),
        fold_views_(static_cast<size_t>(o.folds), nullptr) {
    // The decoding's temporal model, per fold from its training folds' labels.
    for (int fold = 0; fold < o.folds; ++fold) {
      training::HostActivityModel* m = t.fold_models[static_cast<size_t>(fold)].get();
      if (m == nullptr) continue;
      const training::TemporalModel temporal = d.temporal_of(fold, o.decision.window_stride_hops);
      m->class_prior = evidence > 0.0f ? temporal.class_prior : std::vector<float>{};
      m->transitions = evidence > 0.0f ? temporal.transitions : std::vector<float>{};
      m->evidence_exponent = evidence;
      fold_views_[static_cast<size_t>(fold)] = &m->view();
    }
  }

  /// Scores and reports the candidate without tuning, then with each search.
  void run() {
    const Take every = [](const FileData&) { return true; };
    eval::ActivityScore plain(d_.labels);
    score(every, {}, plain);
    report(t_.base, plain);
    std::vector<const TuningSearch*> searches;
    if (o_.class_weights) searches.push_back(&kWeightSearch);
    if (o_.min_windows) searches.push_back(&kHoldSearch);
    for (const TuningSearch* search : searches) tune(*search);
  }

 private:
  /// Row-by-row score of the files `take` accepts, with `probs` (out-of-fold
  /// by default) and `tuning` (empty: none).
  void score(const Take& take, const Tuning& tuning, eval::ActivityScore& out,
             const Probabilities* probs = nullptr) const {
    const Probabilities& p = probs != nullptr ? *probs : t_.oof;
    const size_t class_count = d_.class_count();
    for (size_t i = 0; i < d_.files.size(); ++i) {
      const ActivityModel* m = fold_views_[static_cast<size_t>(d_.files[i].fold)];
      if (m == nullptr || !take(d_.files[i]) || p[i].size() != d_.classified[i].size() * class_count) continue;
      ActivityClassifierSettings cs = o_.decision;
      cs.model = m;
      cs.class_weights = tuning.class_weights.empty() ? nullptr : tuning.class_weights.data();
      cs.min_windows = tuning.min_windows.empty() ? nullptr : tuning.min_windows.data();
      out.add_file(d_.files[i].truth, eval::replay_decisions(cs, d_.classified[i], p[i].data()), o_.settle_s);
    }
  }

  /// The macro F1 a tuning gives on the files `take` accepts.
  std::function<double(const Tuning&)> f1_on(const Take& take, const Probabilities* probs) const {
    return [this, take, probs](const Tuning& t) {
      eval::ActivityScore s(d_.labels);
      score(take, t, s, probs);
      return s.macro_f1();
    };
  }

  void report(CvResult r, const eval::ActivityScore& s) {
    r.evidence = evidence_;
    r.accuracy = s.accuracy();
    r.macro_f1 = s.macro_f1();
    r.latency_s = s.median_latency_s();
    std::printf(
        "# cv %-6s %s%s%s%s: windows %.4f | rows accuracy %.4f macro F1 %.4f latency %.2f s | model %u bytes | "
        "%.0f s\n",
        candidate_name(r).c_str(), decoding_name(evidence_).c_str(), r.tuned ? ", " : "",
        r.tuned ? r.tuned : "", r.tuned ? o_.nesting : "", r.window_accuracy, r.accuracy, r.macro_f1,
        r.latency_s, r.model_bytes, seconds_since(t_.t_start));
    std::printf("%s", eval::format_activity_report(s).c_str());
    std::fflush(stdout);
    results_.push_back(std::move(r));
  }

  /// Nested: fold k's choice is made on the other folds' out-of-fold rows
  /// only (fully nested: from models that never saw fold k), then fold k is
  /// scored with it. The model's own choice is made on every fold's rows.
  void tune(const TuningSearch& search) {
    const size_t class_count = d_.class_count();
    eval::ActivityScore nested(d_.labels);
    std::string per_fold;
    for (int fold = 0; fold < o_.folds; ++fold) {
      if (fold_views_[static_cast<size_t>(fold)] == nullptr) continue;
      const Tuning t = choose_tuning(
          search, class_count,
          f1_on([fold](const FileData& f) { return f.fold != fold; },
                o_.fully_nested ? &t_.inner[static_cast<size_t>(fold)] : nullptr));
      score([fold](const FileData& f) { return f.fold == fold; }, t, nested);
      per_fold += "\n#   fold " + std::to_string(fold) + ":" + search.text(t);
    }
    const Take every = [](const FileData&) { return true; };
    CvResult tuned = t_.base;
    tuned.tuned = search.name;
    tuned.tuning = choose_tuning(search, class_count, f1_on(every, nullptr));
    eval::ActivityScore in_sample(d_.labels);
    score(every, tuned.tuning, in_sample);
    tuned.in_sample_f1 = in_sample.macro_f1();
    std::printf("# %s (%s) chosen on the other folds' rows:%s\n# on every fold's rows:%s (in-sample macro F1 "
                "%.4f, optimistic)\n",
                search.name, labels_text(d_.labels).c_str(), per_fold.c_str(), search.text(tuned.tuning).c_str(),
                tuned.in_sample_f1);
    report(std::move(tuned), nested);
  }

  const TrainOptions& o_;
  const TrainingData& d_;
  TypeFolds& t_;
  const float evidence_;
  std::vector<CvResult>& results_;
  std::vector<const ActivityModel*> fold_views_;  ///< per fold, with this decoding; null: none
};

/// Mean of the first `k` members' probabilities (per file, or one flat array).
std::vector<float> mean_of(const std::vector<const std::vector<float>*>& members) {
  std::vector<float> mean(members[0]->size(), 0.0f);
  for (const std::vector<float>* m : members) {
    for (size_t i = 0; i < mean.size(); ++i) mean[i] += (*m)[i];
  }
  for (float& v : mean) v /= static_cast<float>(members.size());
  return mean;
}

/// The first `k` members' out-of-fold probabilities staggered as the core
/// classifier evaluates an ensemble (eval::stagger_members).
Probabilities staggered_of(const TrainingData& d, const std::vector<Probabilities>& member_oof, size_t k) {
  Probabilities out(d.files.size());
  for (size_t f = 0; f < d.files.size(); ++f) {
    if (member_oof[0][f].empty()) continue;
    std::vector<const float*> members;
    for (size_t m = 0; m < k; ++m) members.push_back(member_oof[m][f].data());
    out[f].resize(member_oof[0][f].size());
    eval::stagger_members(d.classified[f], members, d.class_count(), out[f].data());
  }
  return out;
}

/// What staggering does to the classified windows (labelled with a class):
/// the argmax accuracy of the plain mean and of the staggered one, over all
/// of them and over the first k - 1 of each stream (fewer than k members
/// seen; also how often the two pick the same class there, labelled or not);
/// returns the staggered one's over all.
double print_stagger_windows(const TrainingData& d, const Probabilities& plain, const Probabilities& staggered,
                           size_t k) {
  const size_t class_count = d.class_count();
  size_t n[2] = {0, 0}, plain_ok[2] = {0, 0}, staggered_ok[2] = {0, 0}, early_windows = 0, early_agree = 0;
  const auto argmax = [class_count](const float* p) {
    return static_cast<size_t>(std::max_element(p, p + class_count) - p);
  };
  for (size_t f = 0; f < d.files.size(); ++f) {
    if (plain[f].empty()) continue;
    size_t in_stream = 0;
    for (size_t w = 0; w < d.classified[f].size(); ++w) {
      if (w > 0 && d.classified[f][w].stream_start_us != d.classified[f][w - 1].stream_start_us) in_stream = 0;
      const bool early = in_stream++ + 1 < k;
      if (early) {
        ++early_windows;
        early_agree += argmax(plain[f].data() + w * class_count) == argmax(staggered[f].data() + w * class_count);
      }
      const auto c = std::find(d.labels.begin(), d.labels.end(), d.classified[f][w].label);
      if (c == d.labels.end()) continue;
      const size_t truth = static_cast<size_t>(c - d.labels.begin());
      for (int part = 0; part < (early ? 2 : 1); ++part) {
        ++n[part];
        plain_ok[part] += argmax(plain[f].data() + w * class_count) == truth;
        staggered_ok[part] += argmax(staggered[f].data() + w * class_count) == truth;
      }
    }
  }
  const auto share = [](size_t a, size_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; };
  std::printf("# mlp x%zu staggered: classified windows %zu, accuracy mean %.4f staggered %.4f; the first %zu of "
              "each stream %zu (%zu labelled), the same class %.4f, mean %.4f staggered %.4f\n",
              k, n[0], share(plain_ok[0], n[0]), share(staggered_ok[0], n[0]), k - 1, early_windows, n[1],
              share(early_agree, early_windows), share(plain_ok[1], n[1]), share(staggered_ok[1], n[1]));
  std::fflush(stdout);
  return share(staggered_ok[0], n[0]);
}

/// Step 2, an MLP ensemble of K: member 0 alone (the plain row, as without
/// --mlp-members), each other member alone (seed + m: the spread of one fit),
/// the mean of the first 2..K (printed only), and the same first 2..K
/// staggered (one member per classified window, as the core classifier
/// evaluates an ensemble: all K staggered is the candidate). Windows for
/// another member or a plain mean: the argmax of the (mean) core
/// probabilities; for a staggered mean: of its classified windows.
void score_ensemble(const TrainOptions& o, const TrainingData& d, TypeFolds& t, std::vector<CvResult>& results) {
  const size_t members = t.member_oof.size(), class_count = d.class_count();
  std::vector<CvResult> printed_only;
  const CvResult base = t.base;
  const auto run = [&](std::vector<CvResult>& into) {
    for (float evidence : o.decodings) DecodingCv(o, d, t, evidence, into).run();
  };
  // Windows: the argmax of the given probabilities of the held-out labelled windows.
  const auto window_accuracy = [&](const std::vector<float>& probs) {
    size_t correct = 0;
    for (size_t i = 0; i < t.window_truth.size(); ++i) {
      const float* p = probs.data() + i * class_count;
      correct += static_cast<int>(std::max_element(p, p + class_count) - p) == t.window_truth[i];
    }
    return t.window_truth.empty() ? 0.0 : static_cast<double>(correct) / static_cast<double>(t.window_truth.size());
  };
  run(printed_only);  // member 0, the plain row
  for (size_t m = 1; m < members; ++m) {
    t.oof = t.member_oof[m];
    t.base = base;
    t.base.seed = o.params.seed + m;
    t.base.window_accuracy = window_accuracy(t.member_windows[m]);
    run(printed_only);
  }
  for (size_t k = 2; k <= members; ++k) {
    std::vector<const std::vector<float>*> windows;
    for (size_t m = 0; m < k; ++m) windows.push_back(&t.member_windows[m]);
    for (size_t f = 0; f < d.files.size(); ++f) {
      std::vector<const std::vector<float>*> file;
      for (size_t m = 0; m < k; ++m) file.push_back(&t.member_oof[m][f]);
      t.oof[f] = file[0]->empty() ? std::vector<float>{} : mean_of(file);
    }
    t.base = base;
    t.base.members = static_cast<int>(k);
    t.base.model_bytes = base.model_bytes + static_cast<uint32_t>(k - 1) * t.member_bytes;
    t.base.window_accuracy = window_accuracy(mean_of(windows));
    run(printed_only);
    const Probabilities plain = t.oof;
    t.oof = staggered_of(d, t.member_oof, k);
    t.base.window_accuracy = print_stagger_windows(d, plain, t.oof, k);
    t.base.staggered = true;
    run(k == members ? results : printed_only);
  }
}

/// Step 2: every (type, decoding) candidate's cross-validated results, in the
/// order they are printed.
std::vector<CvResult> cross_validate(const TrainOptions& o, const TrainingData& d) {
  std::vector<CvResult> results;
  for (training::ModelType type : o.types) {
    TypeFolds t = train_folds(o, d, type);
    if (!t.base.rows_scored) {
      std::printf("# cv %-6s windows %.4f | not exportable to the core | %.0f s\n", training::model_type_name(type),
                  t.base.window_accuracy, t.base.train_s);
      std::fflush(stdout);
      results.push_back(t.base);
      continue;
    }
    if (t.member_oof.empty()) {
      for (float evidence : o.decodings) DecodingCv(o, d, t, evidence, results).run();
      continue;
    }
    score_ensemble(o, d, t, results);
  }
  return results;
}

/// Step 3: the best exportable candidate: highest row-by-row macro F1,
/// accuracy on ties, the first on a full tie; null: none exportable.
const CvResult* choose_best(const std::vector<CvResult>& results) {
  const CvResult* best = nullptr;
  for (const CvResult& r : results) {
    if (!r.rows_scored) continue;
    if (best == nullptr || r.macro_f1 > best->macro_f1 ||
        (r.macro_f1 == best->macro_f1 && r.accuracy > best->accuracy)) {
      best = &r;
    }
  }
  return best;
}

/// The model file's comments: the data, every candidate's CV figures and the choice.
void add_comments(const TrainOptions& o, const TrainingData& d, const std::vector<CvResult>& results,
                  const CvResult& best, size_t window_count, training::HostActivityModel& core) {
  char line[256];
  std::snprintf(line, sizeof line, "# trained on: %s%s%s, %zu files, %zu subjects, %zu windows", o.dir.c_str(),
                o.device.empty() ? "" : ", device ", o.device.c_str(), d.files.size(), d.subject_count,
                window_count);
  core.comments.push_back(line);
  if (o.replay.drop_gyro) {
    core.comments.push_back("# inputs: the accelerometer alone (--no-gyro: the gyroscope columns left out), for devices without one");
  }
  if (!o.dropped.empty()) core.comments.push_back("# dropped features (not used by the model): " + o.drop_arg);
  if (best.type == training::ModelType::kMlp) {
    std::string hidden;
    for (int w : o.params.mlp_hidden) hidden += (hidden.empty() ? "" : ",") + std::to_string(w);
    std::snprintf(line, sizeof line, "# mlp: hidden %s, %s, at most %d iterations", hidden.c_str(),
                  training::mlp_method_name(o.params.mlp_method), o.params.mlp_iterations);
    std::string text = line;
    if (o.params.mlp_members > 1 || o.params.seed != 1) {
      std::snprintf(line, sizeof line, ", %d net%s averaged, seed %llu%s", o.params.mlp_members,
                    o.params.mlp_members == 1 ? "" : "s", static_cast<unsigned long long>(o.params.seed),
                    o.params.mlp_members == 1 ? "" : " + member (one per window in turn: staggered)");
      text += line;
    }
    core.comments.push_back(text);
  }
  for (const CvResult& r : results) {
    if (r.rows_scored) {
      std::snprintf(line, sizeof line,
                    "# cv %s, %s%s%s%s (%d folds by subject, settle %.2f s): rows accuracy %.4f, macro F1 %.4f; "
                    "windows %.4f",
                    candidate_name(r).c_str(), decoding_name(r.evidence).c_str(), r.tuned ? ", " : "",
                    r.tuned ? r.tuned : "", r.tuned ? o.nesting : "", o.folds, o.settle_s, r.accuracy, r.macro_f1,
                    r.window_accuracy);
    } else {
      std::snprintf(line, sizeof line, "# cv %s (%d folds by subject): windows %.4f; not exportable",
                    training::model_type_name(r.type), o.folds, r.window_accuracy);
    }
    core.comments.push_back(line);
  }
  std::snprintf(line, sizeof line, "# chosen: %s, %s%s%s (best row-by-row CV macro F1)",
                candidate_name(best).c_str(), decoding_name(best.evidence).c_str(), best.tuned ? ", " : "",
                best.tuned ? best.tuned : "");
  core.comments.push_back(line);
  if (best.tuned) {
    std::snprintf(line, sizeof line, "# %s chosen on every fold's out-of-fold rows (in-sample macro F1 %.4f)",
                  best.tuned, best.in_sample_f1);
    core.comments.push_back(line);
  }
}

/// Step 4: `best` trained on every window, with the decision it was scored
/// with, written to --out. Exit code.
int train_and_write(const TrainOptions& o, const TrainingData& d, const std::vector<CvResult>& results,
                    const CvResult& best, std::chrono::steady_clock::time_point t0) {
  training::TrainingSet all = d.gather(-1, -1);
  auto final_model = training::train_model(best.type, all, static_cast<int>(d.labels.size()), o.params);  // K members
  auto core = final_model->export_model(d.labels, o.config);
  // The hysteresis the CV scored with travels with the model.
  core->confirm_windows = static_cast<uint8_t>(o.decision.confirm_windows);
  core->window_stride_hops = static_cast<uint8_t>(o.decision.window_stride_hops);
  if (best.evidence > 0.0f) {
    training::TemporalModel temporal = d.temporal_of(-1, o.decision.window_stride_hops);
    core->class_prior = std::move(temporal.class_prior);
    core->transitions = std::move(temporal.transitions);
    core->evidence_exponent = best.evidence;
  }
  core->class_weights = best.tuning.class_weights;
  core->min_windows = best.tuning.min_windows;
  add_comments(o, d, results, best, all.rows(), *core);
  if (o.lead_in) {
    const training::LeadIns lead_ins = d.lead_ins_of(-1);
    if (lead_ins.any()) core->lead_in = lead_ins.lead_in;
    const std::string text = lead_ins_text(lead_ins, d.labels);
    std::printf("# lead-ins (every file's labels): %s\n", text.c_str());
    core->comments.push_back("# lead-ins (every file's labels): " + text);
  } else {
    core->comments.push_back("# lead-ins: not derived (--no-lead-in)");
  }
  std::string error;
  if (!training::save_activity_model(*core, o.out_path, error)) {
    std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
    return kExitBadInput;
  }
  std::printf("# wrote %s: %s, %zu classes, %u bytes; %.0f s in all\n", o.out_path.c_str(),
              training::model_type_name(best.type), d.labels.size(), activity_model_bytes(core->view()),
              seconds_since(t0));
  return kExitOk;
}

int train_activity(Args& args) {
  if (args.help()) return print_help(kHelp);
  TrainOptions o;
  if (const int rc = parse_options(args, o); rc != kExitOk) return rc;
  const auto t0 = std::chrono::steady_clock::now();
  TrainingData d;
  if (const int rc = load_windows(o, d); rc != kExitOk) return rc;
  if (const int rc = load_classified_windows(o, d); rc != kExitOk) return rc;
  const std::vector<CvResult> results = cross_validate(o, d);
  const CvResult* best = choose_best(results);
  if (best == nullptr) {
    std::fprintf(stderr, "kinema train activity: no exportable model type among --types\n");
    return kExitUsage;
  }
  return train_and_write(o, d, results, *best, t0);
}

}  // namespace

int cmd_train(int argc, char** argv) {
  return run_kind_command(argc, argv, kHelp, [&](const std::string& kind, Args& args) {
    if (kind == "activity") return train_activity(args);
    std::fprintf(stderr, "kinema train: unknown kind '%s'\n%s", kind.c_str(), kHelp);
    return kExitUsage;
  });
}

}  // namespace kinema::cli
