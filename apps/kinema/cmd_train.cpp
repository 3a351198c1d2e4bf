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
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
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

constexpr const char* kHelp =
    "usage: kinema train activity DIR --out FILE [--device NAME] [--classes A,B,...]\n"
    "         [--types rtrees,boost,mlp,svm] [--folds K] [--window S] [--hop S]\n"
    "         [--rate HZ] [--settle S] [--trees N] [--weak N] [--depth N] [--stride N]\n"
    "         [--evidence LIST] [--class-weights] [--min-windows]\n"
    "         [--fully-nested]\n"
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
    "  --settle S        scoring: seconds left out after a true change (default 2)\n"
    "  --trees N         random trees: forest size (default 40)\n"
    "  --weak N          boosting: trees per class (default 60)\n"
    "  --depth N         boosting: depth of each tree (default 3)\n"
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

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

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

int train_activity(Args& args) {
  std::string out_path, device, classes_arg, types_arg = "rtrees,boost,mlp,svm", evidence_arg = "off", value;
  std::string drop_arg;
  args.value("drop-features", drop_arg);
  const bool class_weights = args.flag("class-weights");
  const bool min_windows = args.flag("min-windows");
  const bool fully_nested = args.flag("fully-nested");
  const char* const nesting = fully_nested ? " (fully nested)" : " (nested)";
  args.value("evidence", evidence_arg);
  args.value("out", out_path);
  args.value("device", device);
  args.value("classes", classes_arg);
  args.value("types", types_arg);
  int folds = 5;
  size_t max_files = 0;
  double settle_s = 2.0;
  ActivityFeatureSettings fs;
  training::TrainParams params;
  if (args.value("folds", value)) folds = std::atoi(value.c_str());
  if (args.value("max-files", value)) max_files = static_cast<size_t>(std::atol(value.c_str()));
  if (args.value("settle", value)) settle_s = std::atof(value.c_str());
  if (args.value("trees", value)) params.rtrees_trees = std::atoi(value.c_str());
  if (args.value("weak", value)) params.boost_weak_count = std::atoi(value.c_str());
  if (args.value("depth", value)) params.boost_max_depth = std::atoi(value.c_str());
  ActivityClassifierSettings decision;  // hysteresis used in the row-by-row CV
  // The CV scores with the classifier's default unless --confirm is given;
  // either way the model records the value it was scored with.
  decision.confirm_windows = ActivityClassifier::kDefaultConfirmWindows;
  if (args.value("confirm", value)) decision.confirm_windows = std::atoi(value.c_str());
  if (args.value("smooth", value)) decision.smoothing_windows = std::atoi(value.c_str());
  decision.window_stride_hops = 1;
  if (args.value("stride", value)) decision.window_stride_hops = std::atoi(value.c_str());
  bool bad = false;
  if (args.value("window", value)) bad |= !parse_float(value, fs.window_s);
  if (args.value("hop", value)) bad |= !parse_float(value, fs.hop_s);
  if (args.value("rate", value)) bad |= !parse_float(value, fs.rate_hz);
  bad |= params.boost_weak_count < 1 || params.boost_max_depth < 1;
  bad |= decision.confirm_windows < 1 || decision.confirm_windows > 255;
  bad |= decision.window_stride_hops < 1 || decision.window_stride_hops > 255;
  std::vector<float> decodings;
  for (const std::string& e : split_list(evidence_arg)) {
    float v = 0.0f;
    if (e == "off") decodings.push_back(0.0f);
    else if (parse_float(e, v)) decodings.push_back(v);
    else bad = true;
  }
  bad |= decodings.empty();
  // Fully nested: fold k's inner models leave out k and the fold they predict.
  bad |= fully_nested && (folds < 3 || !(class_weights || min_windows));
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty() || pos.size() != 1 || out_path.empty() || bad || folds < 2 ||
      params.rtrees_trees < 1) {
    std::fprintf(stderr, "kinema train activity: %s\n%s",
                 !args.error().empty() ? args.error().c_str()
                 : bad || folds < 2   ? "bad option value"
                                      : "give DIR and --out FILE",
                 kHelp);
    return kExitUsage;
  }
  std::vector<training::ModelType> types;
  for (const std::string& t : split_list(types_arg)) {
    training::ModelType mt;
    if (!training::parse_model_type(t, mt)) {
      std::fprintf(stderr, "kinema train activity: unknown model type '%s'\n", t.c_str());
      return kExitUsage;
    }
    types.push_back(mt);
  }
  const std::vector<std::string> dropped = split_list(drop_arg);
  for (const std::string& name : dropped) {
    const int index = ActivityFeatures::feature_index(name.c_str());
    if (index < 0) {
      std::fprintf(stderr, "kinema train activity: --drop-features: no feature named '%s'\n", name.c_str());
      return kExitUsage;
    }
    params.dropped_features.push_back(index);
  }
  // The window the features compute: --window rounded to whole hops, and at
  // most kMaxBlocks hops and kMaxWindowTicks ticks. A longer one is cut there;
  // say so, rather than train and report on a window other than the one asked.
  ActivityFeatures probe(fs);
  ActivityFeatureConfig config;
  config.version = kActivityFeatureVersion;
  config.feature_count = ActivityFeatures::kFeatureCount;
  config.rate_hz = probe.settings().rate_hz;
  config.hop_s = probe.hop_ticks() * probe.tick_period_s();
  config.window_s = probe.window_ticks() * probe.tick_period_s();
  if (config.window_s < fs.window_s - 0.5f * config.hop_s) {
    std::fprintf(stderr,
                 "kinema train activity: --window %g s is longer than the features hold (%d hops, %d ticks at "
                 "%g Hz): trained on %.2f s windows\n",
                 static_cast<double>(fs.window_s), ActivityFeatures::kMaxBlocks, ActivityFeatures::kMaxWindowTicks,
                 static_cast<double>(config.rate_hz), static_cast<double>(config.window_s));
  }
  const auto t0 = std::chrono::steady_clock::now();

  // 1. Windows of every file, from the core's features.
  std::vector<std::string> paths = eval::list_recordings(pos[0]);
  std::vector<FileData> files;
  std::vector<std::vector<eval::RecordedWindow>> raw;
  std::set<std::string> seen_labels;
  for (const std::string& p : paths) {
    if (max_files > 0 && files.size() >= max_files) break;
    FileData fd;
    fd.path = p;
    std::string error;
    if (!eval::read_truth_rows(p, fd.truth, error)) {
      std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
      return kExitBadInput;
    }
    if (!device.empty() && fd.truth.device != device) continue;
    fd.subject = fd.truth.subject.empty() ? p : fd.truth.subject;
    std::vector<eval::RecordedWindow> w;
    if (!eval::record_windows(p, fs, w, error)) {
      std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
      return kExitBadInput;
    }
    for (const auto& x : w) {
      if (!x.label.empty()) seen_labels.insert(x.label);
    }
    raw.push_back(std::move(w));
    files.push_back(std::move(fd));
  }
  if (files.empty()) {
    std::fprintf(stderr, "kinema train activity: no recordings%s in %s\n",
                 device.empty() ? "" : (" of device " + device).c_str(), pos[0].c_str());
    return kExitBadInput;
  }
  std::vector<std::string> labels =
      classes_arg.empty() ? std::vector<std::string>(seen_labels.begin(), seen_labels.end()) : split_list(classes_arg);
  if (labels.size() < 2 || labels.size() > static_cast<size_t>(kMaxActivityClasses)) {
    std::fprintf(stderr, "kinema train activity: need 2..%d classes, have %zu\n", kMaxActivityClasses, labels.size());
    return kExitBadInput;
  }
  std::map<std::string, int> label_index;
  for (size_t i = 0; i < labels.size(); ++i) label_index[labels[i]] = static_cast<int>(i);
  std::set<std::string> subjects;
  for (const FileData& f : files) subjects.insert(f.subject);
  std::map<std::string, int> subject_fold;
  int k = 0;
  for (const std::string& s : subjects) subject_fold[s] = k++ % folds;
  size_t total_windows = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    files[i].fold = subject_fold[files[i].subject];
    files[i].windows.feature_count = ActivityFeatures::kFeatureCount;
    for (const auto& w : raw[i]) {
      const auto it = label_index.find(w.label);
      files[i].sequence.push_back(it == label_index.end() ? -1 : it->second);
      if (it == label_index.end()) continue;
      files[i].windows.x.insert(files[i].windows.x.end(), w.features, w.features + ActivityFeatures::kFeatureCount);
      files[i].windows.y.push_back(it->second);
    }
    total_windows += files[i].windows.rows();
  }
  raw.clear();
  std::printf("# %zu files, %zu subjects, %zu labelled windows (%.2f s every %.2f s at %g Hz), %zu classes, "
              "%d folds by subject; settle %.2f s\n",
              files.size(), subjects.size(), total_windows, config.window_s, config.hop_s, config.rate_hz,
              labels.size(), folds, settle_s);
  std::fflush(stdout);

  // 2. Cross-validation per type.
  // The training windows of every fold but `skip` and `also_skip` (-1: none).
  const auto gather = [&](int skip, int also_skip) {
    training::TrainingSet set;
    set.feature_count = ActivityFeatures::kFeatureCount;
    for (const FileData& f : files) {
      if (f.fold == skip || f.fold == also_skip) continue;
      set.x.insert(set.x.end(), f.windows.x.begin(), f.windows.x.end());
      set.y.insert(set.y.end(), f.windows.y.begin(), f.windows.y.end());
    }
    return set;
  };
  const auto temporal_of = [&](int fold) {
    std::vector<const std::vector<int>*> seqs;
    for (const FileData& f : files) {
      if (f.fold != fold) seqs.push_back(&f.sequence);
    }
    return training::estimate_temporal_model(seqs, static_cast<int>(labels.size()), decision.window_stride_hops);
  };
  // The windows the classifier evaluates (every stride-th hop) with what its
  // decision needs: each fold's model is scored row by row by replaying the
  // decision (ActivityClassifier::decide) on its probabilities for them — the
  // events run_activity gives, without computing the features again for every
  // fold, decoding and class-weight candidate.
  ActivityFeatureSettings run_fs = fs;
  run_fs.window_stride_hops = decision.window_stride_hops;
  std::vector<std::vector<eval::RecordedWindow>> classified(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    std::string error;
    if (!eval::record_windows(files[i].path, run_fs, classified[i], error)) {
      std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
      return kExitBadInput;
    }
  }
  const size_t class_count = labels.size();
  std::vector<CvResult> results;
  for (training::ModelType type : types) {
    uint64_t win_correct = 0, win_total = 0;
    uint32_t model_bytes = 0;
    bool rows_scored = false;
    const auto t_type = std::chrono::steady_clock::now();
    // Every file's out-of-fold model probabilities for its classified windows,
    // and each fold's core model (the decision replays need its settings).
    std::vector<std::vector<float>> oof(files.size());
    std::vector<std::unique_ptr<training::HostActivityModel>> fold_models(static_cast<size_t>(folds));
    // The classified windows' probabilities of fold `fold`'s files under `view`.
    const auto predict_fold = [&](const ActivityModel& view, int fold, std::vector<std::vector<float>>& out) {
      for (size_t i = 0; i < files.size(); ++i) {
        if (files[i].fold != fold) continue;
        out[i].resize(classified[i].size() * class_count);
        for (size_t w = 0; w < classified[i].size(); ++w) {
          activity_model_predict(view, classified[i][w].features, out[i].data() + w * class_count);
        }
      }
    };
    // --fully-nested: inner[k][i], file i's probabilities from a model trained
    // on neither its fold nor fold k (what fold k's choice is made on).
    std::vector<std::vector<std::vector<float>>> inner;
    for (int fold = 0; fold < folds; ++fold) {
      const training::TrainingSet train = gather(fold, -1);
      if (train.rows() == 0) continue;
      auto model = training::train_model(type, train, static_cast<int>(class_count), params);
      for (const FileData& f : files) {
        if (f.fold != fold) continue;
        for (size_t i = 0; i < f.windows.rows(); ++i) {
          win_correct += model->predict(f.windows.row(i)) == f.windows.y[i];
          ++win_total;
        }
      }
      if (!model->exportable()) continue;
      auto core = model->export_model(labels, config);
      const ActivityModel& view = core->view();
      model_bytes = activity_model_bytes(view);
      predict_fold(view, fold, oof);
      fold_models[static_cast<size_t>(fold)] = std::move(core);
      rows_scored = true;
    }
    if (rows_scored && fully_nested) {
      inner.assign(static_cast<size_t>(folds), std::vector<std::vector<float>>(files.size()));
      for (int k = 0; k < folds; ++k) {
        for (int j = 0; j < folds; ++j) {
          if (j == k) continue;
          const training::TrainingSet train = gather(k, j);
          if (train.rows() == 0) continue;
          auto core = training::train_model(type, train, static_cast<int>(class_count), params)
                          ->export_model(labels, config);
          predict_fold(core->view(), j, inner[static_cast<size_t>(k)]);
        }
      }
    }
    const double train_s = seconds_since(t_type);
    CvResult base;
    base.type = type;
    base.train_s = train_s;
    base.model_bytes = model_bytes;
    base.rows_scored = rows_scored;
    base.window_accuracy = win_total ? static_cast<double>(win_correct) / win_total : 0.0;
    if (!rows_scored) {
      std::printf("# cv %-6s windows %.4f | not exportable to the core | %.0f s\n", training::model_type_name(type),
                  base.window_accuracy, base.train_s);
      std::fflush(stdout);
      results.push_back(base);
      continue;
    }
    for (float evidence : decodings) {
      // The decoding's temporal model, per fold from its training folds' labels.
      std::vector<const ActivityModel*> fold_views(static_cast<size_t>(folds), nullptr);
      for (int fold = 0; fold < folds; ++fold) {
        training::HostActivityModel* m = fold_models[static_cast<size_t>(fold)].get();
        if (m == nullptr) continue;
        const training::TemporalModel temporal = temporal_of(fold);
        m->class_prior = evidence > 0.0f ? temporal.class_prior : std::vector<float>{};
        m->transitions = evidence > 0.0f ? temporal.transitions : std::vector<float>{};
        m->evidence_exponent = evidence;
        fold_views[static_cast<size_t>(fold)] = &m->view();
      }
      using Take = std::function<bool(const FileData&)>;
      // Row-by-row score of the files `take` accepts, with `probs` (out-of-fold
      // by default) and `tuning` (empty: none).
      const auto score = [&](const Take& take, const Tuning& tuning, eval::ActivityScore& out,
                             const std::vector<std::vector<float>>* probs = nullptr) {
        const std::vector<std::vector<float>>& p = probs != nullptr ? *probs : oof;
        for (size_t i = 0; i < files.size(); ++i) {
          const ActivityModel* m = fold_views[static_cast<size_t>(files[i].fold)];
          if (m == nullptr || !take(files[i]) || p[i].size() != classified[i].size() * class_count) continue;
          ActivityClassifierSettings cs = decision;
          cs.model = m;
          cs.class_weights = tuning.class_weights.empty() ? nullptr : tuning.class_weights.data();
          cs.min_windows = tuning.min_windows.empty() ? nullptr : tuning.min_windows.data();
          out.add_file(files[i].truth, eval::replay_decisions(cs, classified[i], p[i].data()), settle_s);
        }
      };
      const auto report = [&](CvResult r, const eval::ActivityScore& s) {
        r.evidence = evidence;
        r.accuracy = s.accuracy();
        r.macro_f1 = s.macro_f1();
        r.latency_s = s.median_latency_s();
        std::printf(
            "# cv %-6s %s%s%s%s: windows %.4f | rows accuracy %.4f macro F1 %.4f latency %.2f s | model %u bytes | "
            "%.0f s\n",
            training::model_type_name(type), decoding_name(evidence).c_str(), r.tuned ? ", " : "",
            r.tuned ? r.tuned : "", r.tuned ? nesting : "", r.window_accuracy, r.accuracy, r.macro_f1,
            r.latency_s, r.model_bytes, seconds_since(t_type));
        std::printf("%s", eval::format_activity_report(s).c_str());
        std::fflush(stdout);
        results.push_back(std::move(r));
      };
      const Take every = [](const FileData&) { return true; };
      eval::ActivityScore plain(labels);
      score(every, {}, plain);
      report(base, plain);
      std::vector<const TuningSearch*> searches;
      if (class_weights) searches.push_back(&kWeightSearch);
      if (min_windows) searches.push_back(&kHoldSearch);
      for (const TuningSearch* search : searches) {
        const auto f1_on = [&](const Take& take, const std::vector<std::vector<float>>* probs) {
          return [&, take, probs](const Tuning& t) {
            eval::ActivityScore s(labels);
            score(take, t, s, probs);
            return s.macro_f1();
          };
        };
        // Nested: fold k's choice is made on the other folds' out-of-fold
        // rows only (fully nested: from models that never saw fold k), then
        // fold k is scored with it.
        eval::ActivityScore nested(labels);
        std::string per_fold;
        for (int fold = 0; fold < folds; ++fold) {
          if (fold_views[static_cast<size_t>(fold)] == nullptr) continue;
          const Tuning t = choose_tuning(
              *search, class_count,
              f1_on([fold](const FileData& f) { return f.fold != fold; },
                    fully_nested ? &inner[static_cast<size_t>(fold)] : nullptr));
          score([fold](const FileData& f) { return f.fold == fold; }, t, nested);
          per_fold += "\n#   fold " + std::to_string(fold) + ":" + search->text(t);
        }
        CvResult tuned = base;
        tuned.tuned = search->name;
        tuned.tuning = choose_tuning(*search, class_count, f1_on(every, nullptr));
        eval::ActivityScore in_sample(labels);
        score(every, tuned.tuning, in_sample);
        tuned.in_sample_f1 = in_sample.macro_f1();
        std::printf("# %s (%s) chosen on the other folds' rows:%s\n# on every fold's rows:%s (in-sample macro F1 "
                    "%.4f, optimistic)\n",
                    search->name, labels_text(labels).c_str(), per_fold.c_str(), search->text(tuned.tuning).c_str(),
                    tuned.in_sample_f1);
        report(std::move(tuned), nested);
      }
    }
  }
  // 3. The best exportable type, trained on everything.
  const CvResult* best = nullptr;
  for (const CvResult& r : results) {
    if (!r.rows_scored) continue;
    if (best == nullptr || r.macro_f1 > best->macro_f1 ||
        (r.macro_f1 == best->macro_f1 && r.accuracy > best->accuracy)) {
      best = &r;
    }
  }
  if (best == nullptr) {
    std::fprintf(stderr, "kinema train activity: no exportable model type among --types\n");
    return kExitUsage;
  }
  training::TrainingSet all = gather(-1, -1);
  auto final_model = training::train_model(best->type, all, static_cast<int>(labels.size()), params);
  auto core = final_model->export_model(labels, config);
  // The hysteresis the CV scored with travels with the model.
  core->confirm_windows = static_cast<uint8_t>(decision.confirm_windows);
  core->window_stride_hops = static_cast<uint8_t>(decision.window_stride_hops);
  if (best->evidence > 0.0f) {
    training::TemporalModel temporal = temporal_of(-1);
    core->class_prior = std::move(temporal.class_prior);
    core->transitions = std::move(temporal.transitions);
    core->evidence_exponent = best->evidence;
  }
  core->class_weights = best->tuning.class_weights;
  core->min_windows = best->tuning.min_windows;
  char line[256];
  std::snprintf(line, sizeof line, "# trained on: %s%s%s, %zu files, %zu subjects, %zu windows", pos[0].c_str(),
                device.empty() ? "" : ", device ", device.c_str(), files.size(), subjects.size(), all.rows());
  core->comments.push_back(line);
  if (!dropped.empty()) core->comments.push_back("# dropped features (not used by the model): " + drop_arg);
  for (const CvResult& r : results) {
    if (r.rows_scored) {
      std::snprintf(line, sizeof line,
                    "# cv %s, %s%s%s%s (%d folds by subject, settle %.2f s): rows accuracy %.4f, macro F1 %.4f; "
                    "windows %.4f",
                    training::model_type_name(r.type), decoding_name(r.evidence).c_str(), r.tuned ? ", " : "",
                    r.tuned ? r.tuned : "", r.tuned ? nesting : "", folds, settle_s, r.accuracy, r.macro_f1,
                    r.window_accuracy);
    } else {
      std::snprintf(line, sizeof line, "# cv %s (%d folds by subject): windows %.4f; not exportable",
                    training::model_type_name(r.type), folds, r.window_accuracy);
    }
    core->comments.push_back(line);
  }
  std::snprintf(line, sizeof line, "# chosen: %s, %s%s%s (best row-by-row CV macro F1)",
                training::model_type_name(best->type), decoding_name(best->evidence).c_str(),
                best->tuned ? ", " : "", best->tuned ? best->tuned : "");
  core->comments.push_back(line);
  if (best->tuned) {
    std::snprintf(line, sizeof line, "# %s chosen on every fold's out-of-fold rows (in-sample macro F1 %.4f)",
                  best->tuned, best->in_sample_f1);
    core->comments.push_back(line);
  }
  std::string error;
  if (!training::save_activity_model(*core, out_path, error)) {
    std::fprintf(stderr, "kinema train activity: %s\n", error.c_str());
    return kExitBadInput;
  }
  std::printf("# wrote %s: %s, %zu classes, %u bytes; %.0f s in all\n", out_path.c_str(),
              training::model_type_name(best->type), labels.size(), activity_model_bytes(core->view()),
              seconds_since(t0));
  return kExitOk;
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
