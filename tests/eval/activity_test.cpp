// Activity classification on the labelled recordings, with the shipped models
// (models/*.kam; no retraining), scored row by row as `kinema eval activity`
// and ../shared/tools/score_activity.py do. The shipped models were trained on
// all of ../shared, so these figures are on their training subjects: they
// guard against regressions; the generalisation figures are the subject-wise
// cross-validation of `kinema train activity` (models/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "apps/kinema/activity_models.hpp"
#include "apps/kinema/activity_score.hpp"
#include "apps/kinema/attitude_score.hpp"
#include "classifiers/activity_classifier.hpp"
#include "classifiers/activity_model.hpp"
#include "classifiers/training/activity_model_file.hpp"
#include "features/activity_features.hpp"

namespace kinema::eval {
namespace {

// Regression floors: just below the figures measured (models/README.md).
// Measured: HAPT 1.0000 / 1.0000 with session 11's four staggered MLP
// members on the turn features, latency 1.88 s; 0.9978 / 0.9980 with act14's four staggered MLP members
// (training subjects; 1 033 sitting rows read as standing), latency 1.80 s
// (a change reaches the mean of the members' latest outputs one member a
// window); 0.9998 / 0.9998 with the single MLP of act12 (training subjects;
// the boosted trees before it 0.9995 / 0.9996, 225 of 472 111 rows wrong
// with the rise feature, 16 before it, 0.9999 / 0.9999 before the
// step-shape features), latency 1.36 s (the MLP's probabilities move more
// gradually through a change than the trees' votes: 1.12 s with the boosted
// trees, 1.14 s before the rise, 1.24 s without the sway features; the
// forward filter waits for evidence; it was 0.94 s with confirm 2 alone);
// spsw phone 0.9799 / F1 0.9765, latency 0.50 s; watch 0.9776 / F1 0.9749,
// 0.49 s, with the lead-ins of act18 (the same trees: a recording that opens
// in standing_up is seated up to the first window's centre; before them
// 0.9730 / 0.9636 and 0.9710 / 0.9618).
constexpr double kHaptMinAccuracy = 0.997;
constexpr double kHaptMinMacroF1 = 0.997;
constexpr double kSpswPhoneMinMacroF1 = 0.976;
constexpr double kSpswWatchMinMacroF1 = 0.974;
constexpr double kSpswMinAccuracy = 0.977;
constexpr double kMaxMedianLatency_s = 1.9;
constexpr double kSpswMaxMedianLatency_s = 0.6;
constexpr double kHaptSettle_s = 2.0;   // the settling times
constexpr double kSpswSettle_s = 0.25;

ActivityScore score_dir(const std::string& data, const std::string& model_name, const std::string& device,
                        double settle_s, const cli::ReplayOptions& replay = {}) {
  const std::string dir = std::string(KINEMA_DATA_DIR) + "/" + data;
  std::string error;
  auto model = training::load_activity_model(std::string(KINEMA_SOURCE_DIR) + "/models/" + model_name + ".kam", error);
  EXPECT_TRUE(model) << error;
  ActivityScore score(model ? model->labels : std::vector<std::string>{});
  if (!model) return score;
  ActivityClassifierSettings cs;
  cs.model = &model->view();
  for (const std::string& path : list_recordings(dir)) {
    TruthRows truth;
    EXPECT_TRUE(read_truth_rows(path, truth, error)) << error;
    if (!device.empty() && truth.device != device) continue;
    std::vector<ActivityMark> events;
    EXPECT_TRUE(run_activity(path, cs, events, error, replay)) << error;
    score.add_file(truth, std::move(events), settle_s);
  }
  return score;
}

bool have(const std::string& data) {
  return !list_recordings(std::string(KINEMA_DATA_DIR) + "/" + data).empty();
}

// The budget: the classifier's whole state (features, decision)
// under 8 KiB, each shipped model under 256 KiB. Measured (sizeof on the host,
// -O3): 7 888 B with the MLP members' stagger (act14: 544 B, a member's
// latest output per member and class), 7 344 B before it, 7 280 B before the
// rise feature; 26 239 / 219 076 / 243 444 B
// (hapt-waist / spsw-phone / spsw-watch; hapt-waist 29 231 B before the
// rise feature); since act18 (a pointer more in ActivityModel, the spsw
// models' 5 lead-in bytes) 118 817 / 219 097 / 243 465 B, hapt-waist's four
// MLPs since act14 (121 993 B with the turn features' three inputs more,
// session 11, and the classifier 7 960 B); spsw-phone-accel (session 11) 223 829 B with 20 trees
// (25 trees were 277-286 KB by seed: over the budget).
TEST(ActivityEval, StateAndShippedModelsFitTheBudget) {
  EXPECT_LT(sizeof(ActivityClassifier), 8u * 1024u);
  for (const char* name : {"hapt-waist", "spsw-phone", "spsw-watch", "spsw-phone-accel"}) {
    std::string error;
    auto model = training::load_activity_model(std::string(KINEMA_SOURCE_DIR) + "/models/" + name + ".kam", error);
    ASSERT_TRUE(model) << name << ": " << error;
    EXPECT_LT(activity_model_bytes(model->view()), 256u * 1024u) << name;
  }
}

TEST(ActivityEval, HaptWaist) {
  if (!have("hapt")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/hapt";
  const ActivityScore s = score_dir("hapt", "hapt-waist", "", kHaptSettle_s);
  std::printf("%s", format_activity_report(s).c_str());
  EXPECT_GE(s.accuracy(), kHaptMinAccuracy);
  EXPECT_GE(s.macro_f1(), kHaptMinMacroF1);
  EXPECT_LE(s.median_latency_s(), kMaxMedianLatency_s);
}

TEST(ActivityEval, SpswPhone) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const ActivityScore s = score_dir("spsw", "spsw-phone", "phone", kSpswSettle_s);
  std::printf("%s", format_activity_report(s).c_str());
  EXPECT_GE(s.accuracy(), kSpswMinAccuracy);
  EXPECT_GE(s.macro_f1(), kSpswPhoneMinMacroF1);
  EXPECT_LE(s.median_latency_s(), kSpswMaxMedianLatency_s);
}

// The default model for input without a gyroscope (spsw-phone-accel,
// trained with the gyroscope columns left out) on the spsw phone files read
// that way: 0.9663 / 0.9653 on its training subjects, latency 0.54 s (the
// subject-wise CV: 0.8536 / 0.8475). spsw-phone on the same input: 0.6421 /
// 0.5413, every rate it reads 0 (models/README.md, "Input without a
// gyroscope").
constexpr double kSpswPhoneAccelMinAccuracy = 0.965;
constexpr double kSpswPhoneAccelMinMacroF1 = 0.964;

TEST(ActivityEval, SpswPhoneWithoutItsGyroscope) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  cli::ReplayOptions accel_only;
  accel_only.drop_gyro = true;
  const ActivityScore s = score_dir("spsw", "spsw-phone-accel", "phone", kSpswSettle_s, accel_only);
  std::printf("%s", format_activity_report(s).c_str());
  EXPECT_GE(s.accuracy(), kSpswPhoneAccelMinAccuracy);
  EXPECT_GE(s.macro_f1(), kSpswPhoneAccelMinMacroF1);
  EXPECT_LE(s.median_latency_s(), kSpswMaxMedianLatency_s);
}

TEST(ActivityEval, SpswWatch) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const ActivityScore s = score_dir("spsw", "spsw-watch", "watch", kSpswSettle_s);
  std::printf("%s", format_activity_report(s).c_str());
  EXPECT_GE(s.accuracy(), kSpswMinAccuracy);
  EXPECT_GE(s.macro_f1(), kSpswWatchMinMacroF1);
  EXPECT_LE(s.median_latency_s(), kSpswMaxMedianLatency_s);
}

/// Share of the rows of the recordings in `data` whose path contains `part`
/// during which `model` reports "walking" (rows before its first event: not).
double walking_share(const std::string& data, const std::string& part, const ActivityModel& model) {
  ActivityClassifierSettings cs;
  cs.model = &model;
  std::string error;
  uint64_t rows = 0, walking = 0;
  for (const std::string& path : list_recordings(std::string(KINEMA_DATA_DIR) + "/" + data)) {
    if (path.find(part) == std::string::npos) continue;
    TruthRows truth;
    std::vector<ActivityMark> events;
    EXPECT_TRUE(read_truth_rows(path, truth, error)) << error;
    EXPECT_TRUE(run_activity(path, cs, events, error)) << error;
    size_t next = 0;
    const char* in_force = "";
    for (double t_s : truth.t_s) {
      while (next < events.size() && static_cast<double>(events[next].t_us) * 1e-6 <= t_s) {
        in_force = events[next++].label.c_str();
      }
      walking += std::string(in_force) == "walking";
      ++rows;
    }
  }
  return rows > 0 ? static_cast<double>(walking) / static_cast<double>(rows) : 0.0;
}

// The default model of `kinema events` must know a walking phone in a
// trouser pocket, whatever its orientation there (oxford-steps: other
// people, phones and pockets than any model was trained on; every recording
// is a walk; no gyroscope, so the default is the one for input without one,
// spsw-phone-accel since session 11). Measured: spsw-phone-accel 0.9019
// (seeds 2 and 3 of its command 0.9174, 0.9053); before it spsw-phone, whose
// gyroscope-fed features all read 0 here, 0.9384 with act11's trees, a draw
// (0.67 when it decoded with the spsw transition filter; forests the
// spsw-phone command writes today 0.64-0.93 by seed: models/README.md, "The
// default model's draw"); hapt-waist 0 (its device-frame posture features,
// fitted to one waist mount, read "lying").
constexpr double kDefaultModelMinPocketWalkingShare = 0.90;

TEST(ActivityEval, DefaultModelCallsAPocketPhoneWalking) {
  if (!have("oxford-steps")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/oxford-steps";
  const double share = walking_share("oxford-steps", "Pocket", cli::default_activity_model(/*has_gyro=*/false));
  std::printf("default model: walking in %.4f of the pocket rows\n", share);
  EXPECT_GE(share, kDefaultModelMinPocketWalkingShare);
}

// The same share for model files that are not shipped (models/README.md,
// "The default model's draw": a retrained forest's share is a draw of its
// seed, so each candidate is measured, not assumed): KINEMA_POCKET_MODELS,
// a comma-separated list of .kam files, each loaded and measured as the
// default model is above. Skipped when the variable is not set.
TEST(ActivityEval, PocketWalkingShareOfModelFiles) {
  const char* list = std::getenv("KINEMA_POCKET_MODELS");
  if (list == nullptr || *list == '\0') GTEST_SKIP() << "KINEMA_POCKET_MODELS not set";
  if (!have("oxford-steps")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/oxford-steps";
  const std::string files(list);
  for (size_t begin = 0; begin <= files.size();) {
    size_t end = files.find(',', begin);
    if (end == std::string::npos) end = files.size();
    const std::string path = files.substr(begin, end - begin);
    begin = end + 1;
    if (path.empty()) continue;
    std::string error;
    auto model = training::load_activity_model(path, error);
    ASSERT_TRUE(model) << path << ": " << error;
    std::printf("%s: walking in %.4f of the pocket rows\n", path.c_str(),
                walking_share("oxford-steps", "Pocket", model->view()));
  }
}

/// A quick `kinema train activity` run on 8 spsw phone files (`folds` folds,
/// `types`, by default a forest of 5; the spsw models' windows, stride and
/// confirm count) with `options`, written to `out`; the model read back, or
/// nullptr (a failure already reported).
std::unique_ptr<training::HostActivityModel> train_quick_spsw_phone_model(
    const std::string& options, const std::string& out, int folds = 2,
    const std::string& types = "--types rtrees --trees 5") {
  const std::string cmd = std::string("'") + KINEMA_BINARY + "' train activity '" + KINEMA_DATA_DIR +
                          "/spsw' --device phone --max-files 8 --folds " + std::to_string(folds) +
                          " --window 0.8 --hop 0.1 --settle 0.25 " + types + " --confirm 1 --stride 2 " +
                          options + " --out '" + out + "' >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::string error;
  auto model = training::load_activity_model(out, error);
  EXPECT_TRUE(model) << error;
  return model;
}

// `kinema train` learns the temporal model from the training labels and
// writes it with a filter decoding: the prior and transitions of the spsw
// classes, which follow the recordings' order (seated is left for
// standing_up more often than for any other class). A quick run: 8 files, 2
// folds, a small forest.
TEST(ActivityTrain, WritesTheTransitionsItLearntWithAFilterDecoding) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const std::string out = testing::TempDir() + "/train_filter.kam";
  auto model = train_quick_spsw_phone_model("--evidence 2", out);
  ASSERT_TRUE(model);
  const size_t k = model->labels.size();
  ASSERT_EQ(model->class_prior.size(), k);
  ASSERT_EQ(model->transitions.size(), k * k);
  EXPECT_EQ(model->evidence_exponent, 2.0f);
  const auto index = [&](const std::string& label) {
    for (size_t i = 0; i < k; ++i) {
      if (model->labels[i] == label) return i;
    }
    ADD_FAILURE() << "no label " << label;
    return size_t{0};
  };
  const size_t seated = index("seated"), standing_up = index("standing_up"), walking = index("walking");
  for (size_t j = 0; j < k; ++j) {
    if (j == seated || j == standing_up) continue;
    EXPECT_GT(model->transitions[seated * k + standing_up], model->transitions[seated * k + j]) << model->labels[j];
  }
  EXPECT_GT(model->transitions[walking * k + walking], 0.5f);  // walks last several classified windows
  // The classifier decodes with it.
  ActivityClassifierSettings cs;
  cs.model = &model->view();
  EXPECT_TRUE(ActivityClassifier(cs).filtering());
  std::remove(out.c_str());
}

// `kinema train` derives the lead-ins from the labels of the files it trains
// on and writes them: every spsw recording opens seated and stands up, so
// standing_up's lead-in is seated; `--no-lead-in` writes none.
TEST(ActivityTrain, WritesTheLeadInsTheLabelsGive) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const std::string out = testing::TempDir() + "/train_lead_in.kam";
  auto model = train_quick_spsw_phone_model("", out);
  ASSERT_TRUE(model);
  const auto index = [&](const std::string& label) {
    return static_cast<int>(std::find(model->labels.begin(), model->labels.end(), label) - model->labels.begin());
  };
  ASSERT_EQ(model->lead_in.size(), model->labels.size());
  EXPECT_EQ(model->lead_in[static_cast<size_t>(index("standing_up"))], index("seated"));
  EXPECT_EQ(model->lead_in[static_cast<size_t>(index("seated"))], ActivityModel::kNoLeadIn);
  EXPECT_EQ(model->lead_in[static_cast<size_t>(index("walking"))], ActivityModel::kNoLeadIn);
  model = train_quick_spsw_phone_model("--no-lead-in", out);
  ASSERT_TRUE(model);
  EXPECT_TRUE(model->lead_in.empty());
  std::remove(out.c_str());
}

// `--class-weights`: the CV also scores per-class weights chosen nested (each
// fold's on the other folds' rows), and a model chosen with them carries the
// weights chosen on every fold's rows (a quick run as above; with 8 files,
// 2 folds and 5 trees the weighted figure may or may not win, so the model
// file is checked against what its comments say was chosen).
TEST(ActivityTrain, ClassWeightsAreChosenNestedAndTravelWithTheModel) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const std::string out = testing::TempDir() + "/train_weights.kam";
  // Fully nested needs a third fold (fold k's inner models train on neither
  // k nor the fold they predict): refused with two.
  const std::string two_folds = std::string("'") + KINEMA_BINARY + "' train activity '" + KINEMA_DATA_DIR +
                                "/spsw' --folds 2 --class-weights --fully-nested --out '" + out + "' >/dev/null 2>&1";
  EXPECT_NE(std::system(two_folds.c_str()), 0) << two_folds;
  auto model = train_quick_spsw_phone_model("--class-weights --fully-nested", out, 3);
  ASSERT_TRUE(model);
  bool scored_nested = false, chosen_weighted = false, chosen_plain = false;
  for (const std::string& c : model->comments) {
    scored_nested |= c.rfind("# cv rtrees, windows, class weights (fully nested) (3 folds by subject", 0) == 0;
    chosen_weighted |= c == "# chosen: rtrees, windows, class weights (best row-by-row CV macro F1)";
    chosen_plain |= c == "# chosen: rtrees, windows (best row-by-row CV macro F1)";
  }
  EXPECT_TRUE(scored_nested);
  ASSERT_NE(chosen_weighted, chosen_plain);
  if (chosen_plain) {
    EXPECT_TRUE(model->class_weights.empty());
  } else {
    ASSERT_EQ(model->class_weights.size(), model->labels.size());
    for (float w : model->class_weights) EXPECT_GT(w, 0.0f);
  }
  std::remove(out.c_str());
}

// `--drop-features`: the named features are left out of the model (a quick
// run as above), the model file says which, and an unknown name is refused.
TEST(ActivityTrain, DroppedFeaturesAreNeverReadAndListed) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const std::string out = testing::TempDir() + "/train_drop.kam";
  const std::string base = std::string("'") + KINEMA_BINARY + "' train activity '" + KINEMA_DATA_DIR +
                           "/spsw' --device phone --max-files 8 --folds 2 --window 0.8 --hop 0.1 --settle 0.25 "
                           "--types rtrees,boost --trees 5 --weak 5 --confirm 1 --out '" + out + "' --drop-features ";
  const std::string cmd = base + "sway.yaw_rate_log_std,sway.yaw_wander_log_std >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::string error;
  auto model = training::load_activity_model(out, error);
  ASSERT_TRUE(model) << error;
  const int level = ActivityFeatures::feature_index("sway.yaw_rate_log_std");
  const int wander = ActivityFeatures::feature_index("sway.yaw_wander_log_std");
  ASSERT_GE(level, 0);
  ASSERT_GE(wander, 0);
  ASSERT_FALSE(model->nodes.empty());
  for (const ActivityTreeNode& n : model->nodes) {
    EXPECT_NE(n.feature, level);
    EXPECT_NE(n.feature, wander);
  }
  bool listed = false;
  for (const std::string& c : model->comments) {
    listed |= c == "# dropped features (not used by the model): sway.yaw_rate_log_std,sway.yaw_wander_log_std";
  }
  EXPECT_TRUE(listed);
  std::remove(out.c_str());
  const std::string unknown = base + "sway.no_such_feature >/dev/null 2>&1";
  EXPECT_NE(std::system(unknown.c_str()), 0) << unknown;
}

// `--types mlp --hidden 12,6 --mlp-method backprop --mlp-iterations 20`: the
// model written has the two hidden layers asked for (on the full feature
// vector, the dropped input at zero weight) and its file says how it was
// trained; the iteration count changes the weights (a quick run as above).
TEST(ActivityTrain, MlpOptionsShapeTheModelWritten) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const std::string out = testing::TempDir() + "/train_mlp.kam";
  const auto train = [&](const std::string& iterations) {
    return train_quick_spsw_phone_model(
        "--hidden 12,6 --mlp-method backprop --mlp-iterations " + iterations + " --drop-features sway.yaw_rate_log_std",
        out, 2, "--types mlp");
  };
  auto model = train("20");
  ASSERT_TRUE(model);
  EXPECT_EQ(model->kind, ActivityModelKind::kMlp);
  const auto classes = static_cast<uint16_t>(model->labels.size());
  EXPECT_EQ(model->layer_sizes,
            (std::vector<uint16_t>{static_cast<uint16_t>(ActivityFeatures::kFeatureCount), 12, 6, classes}));
  const int dropped = ActivityFeatures::feature_index("sway.yaw_rate_log_std");
  ASSERT_GE(dropped, 0);
  ASSERT_GE(model->weights.size(), static_cast<size_t>(ActivityFeatures::kFeatureCount) * 12);
  for (size_t k = 0; k < 12; ++k) EXPECT_EQ(model->weights[static_cast<size_t>(dropped) * 12 + k], 0.0f);
  bool described = false;
  for (const std::string& c : model->comments) described |= c == "# mlp: hidden 12,6, backprop, at most 20 iterations";
  EXPECT_TRUE(described);
  auto shorter = train("2");
  ASSERT_TRUE(shorter);
  EXPECT_NE(shorter->weights, model->weights);
  std::remove(out.c_str());
}

// `--mlp-members 2 --seed 3`: the model written averages two nets (seeds 3
// and 4), its file says so, and its first net is the model of seed 3 alone
// (a quick run as above).
TEST(ActivityTrain, MlpMembersMakeAnEnsembleFromTheSeed) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const std::string out = testing::TempDir() + "/train_ensemble.kam";
  const auto train = [&](const std::string& options) {
    return train_quick_spsw_phone_model("--hidden 8 --mlp-iterations 10 " + options, out, 2, "--types mlp");
  };
  auto ensemble = train("--mlp-members 2 --seed 3");
  ASSERT_TRUE(ensemble);
  EXPECT_EQ(ensemble->mlp_members, 2);
  bool described = false;
  for (const std::string& c : ensemble->comments) {
    described |= c == "# mlp: hidden 8, rprop, at most 10 iterations, 2 nets averaged, seed 3 + member (one per window in "
                 "turn: staggered)";
  }
  EXPECT_TRUE(described);
  // Its first net is the single model of seed 3.
  auto single = train("--seed 3");
  ASSERT_TRUE(single);
  EXPECT_EQ(single->mlp_members, 0);
  ASSERT_EQ(ensemble->weights.size(), 2 * single->weights.size());
  EXPECT_TRUE(std::equal(single->weights.begin(), single->weights.end(), ensemble->weights.begin()));
  std::remove(out.c_str());
}

// A `--window` longer than the features hold (kMaxBlocks hops, kMaxWindowTicks
// ticks) is not trained on silently: the trainer says which window it used,
// and the model file records that one. 3 s at a 0.1 s hop is 30 hops: cut to
// 16, 1.6 s.
TEST(ActivityTrain, SaysWhenTheWindowAskedForIsLongerThanTheFeaturesHold) {
  if (!have("spsw")) GTEST_SKIP() << "no recordings in " << KINEMA_DATA_DIR << "/spsw";
  const std::string out = testing::TempDir() + "/train_long_window.kam";
  const std::string err = testing::TempDir() + "/train_long_window.txt";
  const std::string cmd = std::string("'") + KINEMA_BINARY + "' train activity '" + KINEMA_DATA_DIR +
                          "/spsw' --device phone --max-files 8 --folds 2 --window 3 --hop 0.1 --settle 0.25 "
                          "--types rtrees --trees 5 --confirm 1 --out '" + out + "' >/dev/null 2>'" + err + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::string message;
  if (std::FILE* f = std::fopen(err.c_str(), "r")) {
    char buf[512];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) message.append(buf, n);
    std::fclose(f);
  }
  EXPECT_NE(message.find("--window 3 s is longer than the features hold (16 hops, 128 ticks at 50 Hz): "
                         "trained on 1.60 s windows"),
            std::string::npos)
      << message;
  std::string error;
  auto model = training::load_activity_model(out, error);
  ASSERT_TRUE(model) << error;
  EXPECT_NEAR(model->features.window_s, 1.6f, 1e-4f);
  std::remove(out.c_str());
  std::remove(err.c_str());
}

}  // namespace
}  // namespace kinema::eval
