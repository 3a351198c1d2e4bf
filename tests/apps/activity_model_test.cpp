// The core's model evaluation against OpenCV on the same feature vectors, for
// every exportable model type; the model file and C++ export round trips.
// (Here in tests/apps because it needs OpenCV, which only the host links.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "apps/kinema/activity_score.hpp"
#include "classifiers/activity_classifier.hpp"
#include "classifiers/activity_model.hpp"
#include "classifiers/training/activity_trainer.hpp"
#include "features/activity_features.hpp"

namespace kinema::training {
namespace {

constexpr int kClasses = 4;
constexpr int kF = ActivityFeatures::kFeatureCount;

/// Overlapping Gaussian classes in kF dimensions, so that models have work to do.
TrainingSet make_set(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  TrainingSet s;
  s.feature_count = kF;
  for (size_t i = 0; i < n; ++i) {
    const int c = static_cast<int>(i % kClasses);
    for (int j = 0; j < kF; ++j) s.x.push_back(noise(rng) + (j % (kClasses + 1) == c ? 1.5f : 0.0f) + 0.1f * j);
    s.y.push_back(c);
  }
  return s;
}

ActivityFeatureConfig config() {
  return {kActivityFeatureVersion, static_cast<uint16_t>(kF), 50.0f, 2.56f, 0.32f};
}

const std::vector<std::string> kLabelText = {"a", "b_c", "d", "e"};

/// Small models: enough to learn make_set's classes, quick to train.
TrainParams quick_params() {
  TrainParams p;
  p.rtrees_trees = 15;
  p.boost_weak_count = 20;
  p.mlp_iterations = 60;
  return p;
}

/// A scratch file of this test and process: ctest runs these tests side by
/// side, and a name they shared let one test load the model another had just
/// written (a CI run's MlpTwoHiddenLayersByBackprop read the ensemble's).
std::string temp_path(const std::string& name) {
  return testing::TempDir() + "/" + testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
         std::to_string(getpid()) + "_" + name;
}

void expect_same_predictions(ModelType type, const TrainParams& p = quick_params()) {
  const TrainingSet train = make_set(1200, 1), test = make_set(600, 2);
  auto model = train_model(type, train, kClasses, p);
  ASSERT_TRUE(model->exportable());
  auto core = model->export_model(kLabelText, config());
  const ActivityModel& m = core->view();
  ASSERT_TRUE(activity_model_valid(m, kF));
  int agree = 0, correct = 0;
  float probs[kMaxActivityClasses];
  std::vector<double> theirs_p;
  for (size_t i = 0; i < test.rows(); ++i) {
    const int ours = activity_model_predict(m, test.row(i), probs);
    const int theirs = model->predict(test.row(i));
    agree += ours == theirs;
    correct += ours == test.y[i];
    float sum = 0.0f;
    for (int c = 0; c < kClasses; ++c) sum += probs[c];
    EXPECT_NEAR(sum, 1.0f, 1e-4f);
    // The MLP's probabilities themselves (an ensemble's: the mean over its
    // nets), in float against OpenCV's double.
    theirs_p.clear();
    if (model->probabilities(test.row(i), theirs_p)) {
      ASSERT_EQ(theirs_p.size(), static_cast<size_t>(kClasses));
      for (int c = 0; c < kClasses; ++c) ASSERT_NEAR(probs[c], theirs_p[static_cast<size_t>(c)], 2e-5) << i;
    }
  }
  EXPECT_EQ(agree, static_cast<int>(test.rows())) << model_type_name(type);
  EXPECT_GT(correct, static_cast<int>(test.rows()) / 2) << model_type_name(type) << " learnt nothing";

  // File round trip: the same model, the same predictions.
  const std::string path = temp_path(std::string("model_") + model_type_name(type) + ".kam");
  std::string error;
  core->comments.push_back("# test model");
  core->confirm_windows = 3;  // the decision settings travel with the model
  core->window_stride_hops = 2;
  core->class_prior = {0.1f, 0.2f, 0.3f, 0.4f};
  core->transitions = {0.7f, 0.1f, 0.1f, 0.1f, 0.25f, 0.25f, 0.25f, 0.25f, 0.0f, 0.0f, 1.0f, 0.0f, 0.1f, 0.2f, 0.3f, 0.4f};
  core->evidence_exponent = 0.5f;
  ASSERT_TRUE(save_activity_model(*core, path, error)) << error;
  auto loaded = load_activity_model(path, error);
  ASSERT_TRUE(loaded) << error;
  EXPECT_EQ(loaded->labels, kLabelText);
  EXPECT_EQ(loaded->features.window_s, 2.56f);
  EXPECT_EQ(loaded->view().confirm_windows, 3);
  EXPECT_EQ(loaded->view().window_stride_hops, 2);
  EXPECT_EQ(loaded->class_prior, core->class_prior);
  EXPECT_EQ(loaded->transitions, core->transitions);
  EXPECT_EQ(loaded->view().evidence_exponent, 0.5f);
  EXPECT_EQ(loaded->mlp_members, core->mlp_members);
  float p2[kMaxActivityClasses];
  for (size_t i = 0; i < test.rows(); ++i) {
    ASSERT_EQ(activity_model_predict(loaded->view(), test.row(i), p2), activity_model_predict(m, test.row(i), probs));
    for (int c = 0; c < kClasses; ++c) ASSERT_EQ(p2[c], probs[c]);
  }
  const std::string src = activity_model_source(*loaded, "test_ns", "x.kam");
  EXPECT_NE(src.find("inline constexpr kinema::ActivityModel kModel"), std::string::npos);
  EXPECT_NE(src.find("\"b_c\""), std::string::npos);
  // confirm_windows, window_stride_hops, then the temporal model: the last
  // fields, but for an ensemble's member count (after the weights and holds).
  const std::string members_tail =
      core->mlp_members > 1 ? "    nullptr,\n    nullptr,\n    " + std::to_string(core->mlp_members) + ",\n" : "";
  EXPECT_NE(src.find("    3, 2,\n    kTransitions, kClassPrior, 0.5f,\n" + members_tail + "};"), std::string::npos);
  EXPECT_NE(src.find("kTransitions[] = {\n    0.699999988f, 0.100000001f,"), std::string::npos);
  EXPECT_EQ(src.find("kClassWeights"), std::string::npos);  // a model without them: the source as before

  // Class weights travel with the model (file and source), after the
  // temporal model, and weigh the probabilities the classifier decides on.
  loaded->class_weights = {2.0f, 1.0f, 0.5f, 1.25f};
  ASSERT_TRUE(save_activity_model(*loaded, path, error)) << error;
  auto weighted = load_activity_model(path, error);
  ASSERT_TRUE(weighted) << error;
  EXPECT_EQ(weighted->class_weights, loaded->class_weights);
  ASSERT_NE(weighted->view().class_weights, nullptr);
  // The model's own probabilities are OpenCV's still: the weights act in the
  // classifier's decision, not in the trees.
  for (size_t i = 0; i < test.rows(); ++i) {
    ASSERT_EQ(activity_model_predict(weighted->view(), test.row(i), p2), model->predict(test.row(i)));
  }
  EXPECT_EQ(activity_model_bytes(weighted->view()), activity_model_bytes(m) + kClasses * sizeof(float) +
                                                        (kClasses + 1) * kClasses * sizeof(float));
  const std::string weighted_src = activity_model_source(*weighted, "test_ns", "x.kam");
  const std::string members_only = core->mlp_members > 1 ? "    " + std::to_string(core->mlp_members) + ",\n" : "";
  EXPECT_NE(weighted_src.find("kTransitions, kClassPrior, 0.5f,\n    kClassWeights,\n" +
                              (members_only.empty() ? "" : "    nullptr,\n" + members_only) + "};"),
            std::string::npos);
  EXPECT_NE(weighted_src.find("kClassWeights[] = {\n    2.0f, 1.0f, 0.5f, 1.25f,\n};"), std::string::npos);
  // Minimum durations likewise, after the weights (nullptr when there are none).
  weighted->min_windows = {0, 3, 10, 255};
  ASSERT_TRUE(save_activity_model(*weighted, path, error)) << error;
  auto held = load_activity_model(path, error);
  ASSERT_TRUE(held) << error;
  EXPECT_EQ(held->min_windows, weighted->min_windows);
  EXPECT_EQ(activity_model_bytes(held->view()), activity_model_bytes(loaded->view()) + kClasses);
  EXPECT_NE(activity_model_source(*held, "test_ns", "x.kam").find("    kClassWeights,\n    kMinWindows,\n" + members_only + "};"),
            std::string::npos);
  held->class_weights.clear();
  const std::string held_src = activity_model_source(*held, "test_ns", "x.kam");
  EXPECT_NE(held_src.find("    nullptr,\n    kMinWindows,\n" + members_only + "};"), std::string::npos);
  EXPECT_NE(held_src.find("inline constexpr uint8_t kMinWindows[] = {0, 3, 10, 255};"), std::string::npos);
  // Lead-ins likewise, last (the fields before them at their defaults when
  // the model has none); a file without the record reads none.
  EXPECT_TRUE(held->lead_in.empty());
  EXPECT_EQ(held->view().lead_in, nullptr);
  held->lead_in = {ActivityModel::kNoLeadIn, 0, ActivityModel::kNoLeadIn, 1};
  ASSERT_TRUE(save_activity_model(*held, path, error)) << error;
  auto led = load_activity_model(path, error);
  ASSERT_TRUE(led) << error;
  EXPECT_EQ(led->lead_in, held->lead_in);
  ASSERT_NE(led->view().lead_in, nullptr);
  EXPECT_EQ(led->view().lead_in[3], 1);
  held->lead_in.clear();
  EXPECT_EQ(activity_model_bytes(led->view()), activity_model_bytes(held->view()) + kClasses);
  const std::string led_src = activity_model_source(*led, "test_ns", "x.kam");
  EXPECT_NE(led_src.find("    nullptr,\n    kMinWindows,\n" + (members_only.empty() ? "    0,\n" : members_only) +
                         "    kLeadIn,\n};"),
            std::string::npos);
  EXPECT_NE(led_src.find("inline constexpr int8_t kLeadIn[] = {-1, 0, -1, 1};"), std::string::npos);
  led->lead_in[1] = 1;  // a class cannot lead into itself
  EXPECT_FALSE(activity_model_valid(led->view(), kF));
  // Features the core cannot compute as the model says (pipeline_fuzz: a
  // rate of 1e9 Hz hung the features) are refused with the reason.
  held->features.rate_hz = 1e9f;
  ASSERT_TRUE(save_activity_model(*held, path, error)) << error;
  EXPECT_FALSE(load_activity_model(path, error));
  EXPECT_NE(error.find("not what the features compute"), std::string::npos) << error;
  std::remove(path.c_str());
}

// Transitions counted between the windows the classifier evaluates (every
// stride-th), over windows of no class, plus one in every cell.
TEST(TemporalModel, CountsTransitionsBetweenEvaluatedWindows) {
  const std::vector<int> a = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1}, b = {1, 1, 1, 1};
  TemporalModel t = estimate_temporal_model({&a, &b}, 2, 1);
  // From 0: 3 x 0->0, 1 x 0->1; from 1: 3 in a, 3 in b.
  ASSERT_EQ(t.transitions.size(), 4u);
  EXPECT_FLOAT_EQ(t.transitions[0], 4.0f / 6.0f);
  EXPECT_FLOAT_EQ(t.transitions[1], 2.0f / 6.0f);
  EXPECT_FLOAT_EQ(t.transitions[2], 1.0f / 8.0f);
  EXPECT_FLOAT_EQ(t.transitions[3], 7.0f / 8.0f);
  EXPECT_FLOAT_EQ(t.class_prior[0], 5.0f / 14.0f);  // 4 + 1 of 12 + 2 windows
  t = estimate_temporal_model({&a}, 2, 2);  // windows 0, 2, 4, 6, 8: 0 0 1 - 1
  EXPECT_FLOAT_EQ(t.transitions[0], 2.0f / 4.0f);
  EXPECT_FLOAT_EQ(t.transitions[3], 2.0f / 3.0f);
}

TEST(ActivityModelVsOpenCV, RandomTrees) { expect_same_predictions(ModelType::kRTrees); }
TEST(ActivityModelVsOpenCV, BoostOneVsRest) { expect_same_predictions(ModelType::kBoost); }
TEST(ActivityModelVsOpenCV, Mlp) { expect_same_predictions(ModelType::kMlp); }

// `kinema train activity --hidden 16,8 --mlp-method backprop`: two hidden
// layers fitted by plain back-propagation; the core evaluates them as OpenCV
// does, and the exported layers are the ones asked for.
TEST(ActivityModelVsOpenCV, MlpTwoHiddenLayersByBackprop) {
  TrainParams p = quick_params();
  p.mlp_hidden = {16, 8};
  p.mlp_method = MlpMethod::kBackprop;
  expect_same_predictions(ModelType::kMlp, p);
  auto core = train_model(ModelType::kMlp, make_set(1200, 1), kClasses, p)->export_model(kLabelText, config());
  EXPECT_EQ(core->layer_sizes, (std::vector<uint16_t>{static_cast<uint16_t>(kF), 16, 8, kClasses}));
}

// `--mlp-members 3 --mlp-method backprop`: three nets from seeds 1-3, whose
// normalised outputs the core averages as the trainer does (the probabilities
// above); the first is the plain model of seed 1, and each is its own fit.
TEST(ActivityModelVsOpenCV, MlpEnsembleAveragesItsNets) {
  TrainParams p = quick_params();
  p.mlp_method = MlpMethod::kBackprop;
  p.mlp_members = 3;
  expect_same_predictions(ModelType::kMlp, p);
  const TrainingSet train = make_set(1200, 1);
  auto ensemble = train_model(ModelType::kMlp, train, kClasses, p)->export_model(kLabelText, config());
  p.mlp_members = 1;
  auto single = train_model(ModelType::kMlp, train, kClasses, p)->export_model(kLabelText, config());
  ASSERT_EQ(ensemble->mlp_members, 3);
  ASSERT_EQ(ensemble->weights.size(), 3 * single->weights.size());
  ASSERT_EQ(ensemble->input_scale.size(), 3 * single->input_scale.size());
  ASSERT_EQ(ensemble->output_scale.size(), 3 * single->output_scale.size());
  const size_t n = single->weights.size();
  EXPECT_TRUE(std::equal(single->weights.begin(), single->weights.end(), ensemble->weights.begin()));
  EXPECT_FALSE(std::equal(single->weights.begin(), single->weights.end(), ensemble->weights.begin() + n));
  EXPECT_FALSE(std::equal(ensemble->weights.begin() + n, ensemble->weights.begin() + 2 * n,
                          ensemble->weights.begin() + 2 * n));
  // Each member adds its weights and scales to the model's size.
  const ActivityModel& e = ensemble->view();
  const uint32_t one = activity_model_bytes(single->view());
  EXPECT_EQ(activity_model_bytes(e), one + 2 * (n + 2 * (kF + kClasses)) * sizeof(float));
  // Its view is checked whole: a member count the weights do not fill fails.
  EXPECT_TRUE(activity_model_valid(e, kF));
  ensemble->mlp_members = 4;
  EXPECT_FALSE(activity_model_valid(ensemble->view(), kF));
  ensemble->mlp_members = kMaxMlpMembers + 1;
  EXPECT_FALSE(activity_model_valid(ensemble->view(), kF));
  ensemble->mlp_members = 3;
  EXPECT_TRUE(activity_model_valid(ensemble->view(), kF));
  // Each member alone (what the classifier's stagger evaluates) is the net
  // of its seed, as OpenCV gives it.
  const TrainingSet test = make_set(200, 2);
  const ActivityModel& view = ensemble->view();
  for (uint32_t member = 0; member < 3; ++member) {
    p.seed = 1 + member;
    auto net = train_model(ModelType::kMlp, train, kClasses, p);
    std::vector<double> theirs;
    float ours[kMaxActivityClasses];
    for (size_t i = 0; i < test.rows(); ++i) {
      theirs.clear();
      ASSERT_TRUE(net->probabilities(test.row(i), theirs));
      activity_mlp_member_predict(view, member, test.row(i), ours);
      for (int c = 0; c < kClasses; ++c) {
        ASSERT_NEAR(ours[c], theirs[static_cast<size_t>(c)], 2e-5) << member << " " << i;
      }
    }
  }
}

// The classifier on a recording, its ensemble staggered (one member per
// window), decides on what the trainer's cross-validation replays for the
// same windows: eval::stagger_members over each member's probabilities,
// then the decision replay. A report at every window carries that window's
// probability of the reported class, so every window is compared; the plain
// mean of the members gives other figures (the stagger is in effect).
TEST(ActivityModelStagger, TheClassifierOnARecordingIsTheTrainersReplay) {
  const std::string path = std::string(KINEMA_SOURCE_DIR) + "/tests/data/sample_walk_pocket.csv.gz";
  ActivityFeatureSettings fs;
  fs.rate_hz = 50.0f;
  fs.window_s = 2.56f;
  fs.hop_s = 0.32f;
  std::vector<eval::RecordedWindow> windows;
  std::string error;
  ASSERT_TRUE(eval::record_windows(path, fs, windows, error)) << error;
  // Three small nets trained on the recording's own windows: still / walking.
  const std::vector<std::string> labels = {"still", "walking"};
  TrainingSet set;
  set.feature_count = kF;
  for (const eval::RecordedWindow& w : windows) {
    const auto c = std::find(labels.begin(), labels.end(), w.label);
    if (c == labels.end()) continue;
    set.x.insert(set.x.end(), w.features, w.features + kF);
    set.y.push_back(static_cast<int>(c - labels.begin()));
  }
  ASSERT_GT(set.rows(), 50u);
  TrainParams p = quick_params();
  p.mlp_hidden = {8};
  p.mlp_method = MlpMethod::kBackprop;
  p.mlp_members = 3;
  auto core = train_model(ModelType::kMlp, set, 2, p)->export_model(labels, config());
  const ActivityModel& m = core->view();
  ASSERT_TRUE(activity_model_valid(m, kF));

  const size_t k = 2;
  std::vector<std::vector<float>> member(3, std::vector<float>(windows.size() * k));
  std::vector<float> plain(windows.size() * k), staggered(windows.size() * k);
  for (size_t w = 0; w < windows.size(); ++w) {
    for (uint32_t e = 0; e < 3; ++e) activity_mlp_member_predict(m, e, windows[w].features, member[e].data() + w * k);
    activity_model_predict(m, windows[w].features, plain.data() + w * k);
  }
  eval::stagger_members(windows, {member[0].data(), member[1].data(), member[2].data()}, k, staggered.data());

  ActivityClassifierSettings cs;
  cs.model = &m;
  cs.confirm_windows = 1;
  cs.report_interval_s = 0.01f;  // with confirm 1: an event at every window
  std::vector<eval::ActivityMark> live;
  ASSERT_TRUE(eval::run_activity(path, cs, live, error)) << error;
  const std::vector<eval::ActivityMark> replay = eval::replay_decisions(cs, windows, staggered.data());
  const std::vector<eval::ActivityMark> unstaggered = eval::replay_decisions(cs, windows, plain.data());
  ASSERT_EQ(live.size(), windows.size());
  ASSERT_EQ(replay.size(), live.size());
  size_t differ = 0;
  for (size_t i = 0; i < live.size(); ++i) {
    EXPECT_EQ(replay[i].t_us, live[i].t_us) << i;
    EXPECT_EQ(replay[i].t_emit_us, live[i].t_emit_us) << i;
    EXPECT_EQ(replay[i].label, live[i].label) << i;
    EXPECT_EQ(replay[i].confidence, live[i].confidence) << i;
    differ += i < unstaggered.size() && unstaggered[i].confidence != live[i].confidence;
  }
  EXPECT_GT(differ, live.size() / 2);
}

/// The whole text of a file ("" if it cannot be read).
std::string read_text(const std::string& path) {
  std::string text;
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return text;
  char buf[4096];
  for (size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, got);
  std::fclose(f);
  return text;
}

// The spectrum decimation is part of the feature configuration: a model of
// decimation 1 writes the features line as before it existed (and such a
// file reads as 1), one of 2 records it in the file and the C++ source, and
// the classifier computes its features with it; a decimation the features
// cannot compute as recorded (out of range, or a hop of an odd number of
// ticks for 2) is refused with the line.
TEST(ActivityModelFile, SpectrumDecimationRoundTripsAndOldFilesReadOne) {
  const std::string path = temp_path("decimation.kam");
  std::string error;
  auto core = train_model(ModelType::kRTrees, make_set(400, 1), kClasses, quick_params())
                  ->export_model(kLabelText, config());
  ASSERT_TRUE(save_activity_model(*core, path, error)) << error;
  // The version and count this build computes.
  const std::string vc = std::to_string(kActivityFeatureVersion) + " " + std::to_string(ActivityFeatures::kFeatureCount);
  const std::string vc_source = "{" + std::to_string(kActivityFeatureVersion) + ", " +
                                std::to_string(ActivityFeatures::kFeatureCount) + ", ";
  EXPECT_NE(read_text(path).find("\nfeatures " + vc + " 50 2.55999994 0.319999993\n"), std::string::npos);
  auto old = load_activity_model(path, error);
  ASSERT_TRUE(old) << error;
  EXPECT_EQ(activity_spectrum_decimation(old->features), 1);
  ActivityClassifierSettings cs;
  cs.model = &old->view();
  EXPECT_EQ(ActivityClassifier(cs).features().settings().spectrum_decimation, 1);
  EXPECT_NE(activity_model_source(*old, "test_ns", "x.kam").find(vc_source + "50.0f, 2.55999994f, 0.319999993f},"),
            std::string::npos);

  core->features.spectrum_decimation = 2;
  ASSERT_TRUE(save_activity_model(*core, path, error)) << error;
  EXPECT_NE(read_text(path).find("\nfeatures " + vc + " 50 2.55999994 0.319999993 2\n"), std::string::npos);
  auto loaded = load_activity_model(path, error);
  ASSERT_TRUE(loaded) << error;
  EXPECT_EQ(activity_spectrum_decimation(loaded->features), 2);
  EXPECT_NE(activity_model_source(*loaded, "test_ns", "x.kam").find(vc_source + "50.0f, 2.55999994f, 0.319999993f, 2},"),
            std::string::npos);
  cs.model = &loaded->view();
  const ActivityClassifier classifier(cs);
  ASSERT_TRUE(classifier.enabled());
  EXPECT_EQ(classifier.features().settings().spectrum_decimation, 2);
  EXPECT_EQ(classifier.features().fft_span_points(), ActivityFeatures::kFftSize);
  EXPECT_FLOAT_EQ(classifier.features().bin_hz(), 25.0f / ActivityFeatures::kFftSize);

  core->features.hop_s = 0.3f;  // 15 ticks: not whole pairs
  ASSERT_TRUE(save_activity_model(*core, path, error)) << error;
  EXPECT_FALSE(load_activity_model(path, error));
  EXPECT_NE(error.find("spectrum decimation 2: not what the features compute"), std::string::npos) << error;
  core->features.hop_s = 0.32f;
  core->features.spectrum_decimation = ActivityFeatures::kMaxSpectrumDecimation + 1;
  ASSERT_TRUE(save_activity_model(*core, path, error)) << error;
  EXPECT_FALSE(load_activity_model(path, error));
  EXPECT_NE(error.find(":3: bad features line (spectrum decimation 1..4)"), std::string::npos) << error;
  std::remove(path.c_str());
}

// A file of one net has no `members` record and loads as one (the files
// written before ensembles); an ensemble's carries its count.
// The lead-in rule on label rows (classes 0-2, -1 a label outside them or
// none): a class no recording starts in, whose segments nearly always begin
// right where one other class's end, gets that class.
TEST(LeadIns, AClassEnteredOnlyFromOneOtherGetsIt) {
  // 0 -> 2 -> 1 in every recording, 2 always straight after 0, 1 after 2 or 0;
  // b opens on rows of another label, which do not make a first segment.
  const std::vector<int> a = {0, 0, 2, 2, 1, 1, 0, 2, 1}, b = {-1, 0, 0, 2, 1, 1, 0, 1};
  LeadIns l = derive_lead_ins({&a, &b}, 3);
  ASSERT_EQ(l.lead_in.size(), 3u);
  EXPECT_EQ(l.lead_in[0], ActivityModel::kNoLeadIn);  // (a): recordings start in it
  EXPECT_EQ(l.first_segments[0], 2);
  EXPECT_EQ(l.lead_in[1], ActivityModel::kNoLeadIn);  // (b): after 2 three times, after 0 once
  EXPECT_EQ(l.followers[1], 4);
  EXPECT_EQ(l.lead_in[2], 0);  // after 0 all three times
  EXPECT_EQ(l.from_predecessor[2], 3);
  EXPECT_TRUE(l.any());
  // A segment entered across rows of another label (a gap, a transition the
  // model leaves out) was not seen entered from 0: it counts against it.
  const std::vector<int> gap = {0, -1, -1, 2, 1};
  LeadIns across = derive_lead_ins({&a, &b, &gap}, 3);
  EXPECT_EQ(across.followers[2], 4);
  EXPECT_EQ(across.from_predecessor[2], 3);
  EXPECT_EQ(across.lead_in[2], ActivityModel::kNoLeadIn);
  // The same class again after a gap is a new segment, entered from no class.
  const std::vector<int> again = {0, 2, -1, 2, 1};
  EXPECT_EQ(derive_lead_ins({&again}, 3).followers[2], 2);
  // (a) alone: a recording that opens in class 2 takes its lead-in away.
  const std::vector<int> c = {2, 1};
  EXPECT_EQ(derive_lead_ins({&a, &b, &c}, 3).lead_in[2], ActivityModel::kNoLeadIn);
  // (b)'s edge: 19 of 20 segments after class 0 is 95 %, 18 of 20 is not.
  std::vector<int> many;
  for (int i = 0; i < 20; ++i) many.insert(many.end(), {1, i == 0 ? 1 : 0, 2});
  // Each repeat: 1, then 0 (or 1 again, merged, in the first), then 2: 2 follows 0 19 times, 1 once.
  EXPECT_EQ(derive_lead_ins({&many}, 3).lead_in[2], 0);
  many[3 * 1 + 1] = 1;  // the second repeat's 2 now follows 1 as well
  LeadIns edge = derive_lead_ins({&many}, 3);
  EXPECT_EQ(edge.from_predecessor[2], 18);
  EXPECT_EQ(edge.followers[2], 20);
  EXPECT_EQ(edge.lead_in[2], ActivityModel::kNoLeadIn);
  EXPECT_EQ(derive_lead_ins({&many}, 3, 0.9).lead_in[2], 0);
  // A class never seen after another (or not at all) gets none.
  const std::vector<int> only = {0, 0, 0};
  EXPECT_FALSE(derive_lead_ins({&only}, 3).any());
}

TEST(ActivityModelFile, MlpMembersRecordOnlyForAnEnsemble) {
  TrainParams p = quick_params();
  const std::string path = temp_path("model_members.kam");
  std::string error;
  for (int members : {1, 2}) {
    p.mlp_members = members;
    auto core = train_model(ModelType::kMlp, make_set(400, 1), kClasses, p)->export_model(kLabelText, config());
    ASSERT_TRUE(save_activity_model(*core, path, error)) << error;
    const std::string text = read_text(path);
    EXPECT_EQ(text.find("\nmembers "), members == 1 ? std::string::npos : text.find("\nmembers 2\ninput_scale"));
    auto loaded = load_activity_model(path, error);
    ASSERT_TRUE(loaded) << error;
    EXPECT_EQ(activity_mlp_members(loaded->view()), static_cast<uint32_t>(members));
    EXPECT_EQ(loaded->weights, core->weights);
  }
  std::remove(path.c_str());
}

// The method and the iteration count reach OpenCV: each changes the weights.
TEST(ActivityModelTraining, MlpMethodIterationsAndSeedTakeEffect) {
  const TrainingSet train = make_set(1200, 1);
  uint64_t seed = 1;
  const auto weights = [&](MlpMethod method, int iterations) {
    TrainParams p = quick_params();
    p.seed = seed;
    p.mlp_method = method;
    p.mlp_iterations = iterations;
    return train_model(ModelType::kMlp, train, kClasses, p)->export_model(kLabelText, config())->weights;
  };
  const std::vector<float> rprop = weights(MlpMethod::kRprop, 60);
  EXPECT_EQ(weights(MlpMethod::kRprop, 60), rprop);  // seeded: a difference below is the setting's
  EXPECT_NE(weights(MlpMethod::kBackprop, 60), rprop);
  EXPECT_NE(weights(MlpMethod::kRprop, 2), rprop);
  // So does the seed (OpenCV's own generator, advanced: TrainParams::seed),
  // and the same seed gives the same weights.
  seed = 2;
  const std::vector<float> seed2 = weights(MlpMethod::kRprop, 60);
  EXPECT_NE(seed2, rprop);
  EXPECT_EQ(weights(MlpMethod::kRprop, 60), seed2);
}

// A dropped feature (`--drop-features`) changes nothing in the core's
// predictions whatever value the core computes for it, and the core agrees
// with OpenCV on the full vector. Features 0 and 5 carry class 0 (make_set),
// so a model that used them would move when they are scrambled.
void expect_dropped_feature_ignored(ModelType type, int mlp_members = 1) {
  const TrainingSet train = make_set(1200, 1), test = make_set(600, 2);
  TrainParams p = quick_params();
  p.mlp_members = mlp_members;
  p.dropped_features = {0, 5};
  auto model = train_model(type, train, kClasses, p);
  auto core = model->export_model(kLabelText, config());
  const ActivityModel& m = core->view();
  ASSERT_TRUE(activity_model_valid(m, kF));
  std::mt19937 rng(7);
  std::normal_distribution<float> wild(0.0f, 20.0f);
  float probs[kMaxActivityClasses], scrambled_probs[kMaxActivityClasses];
  for (size_t i = 0; i < test.rows(); ++i) {
    std::vector<float> zeroed(test.row(i), test.row(i) + kF), scrambled = zeroed;
    zeroed[0] = zeroed[5] = 0.0f;
    scrambled[0] = wild(rng);
    scrambled[5] = wild(rng);
    const int ours = activity_model_predict(m, scrambled.data(), scrambled_probs);
    ASSERT_EQ(ours, activity_model_predict(m, zeroed.data(), probs)) << model_type_name(type) << " row " << i;
    ASSERT_EQ(ours, model->predict(scrambled.data())) << model_type_name(type) << " row " << i;
    for (int c = 0; c < kClasses; ++c) ASSERT_EQ(scrambled_probs[c], probs[c]) << model_type_name(type);
  }
}

TEST(ActivityModelDroppedFeatures, RandomTreesIgnoreThem) { expect_dropped_feature_ignored(ModelType::kRTrees); }
TEST(ActivityModelDroppedFeatures, BoostIgnoresThem) { expect_dropped_feature_ignored(ModelType::kBoost); }
TEST(ActivityModelDroppedFeatures, MlpIgnoresThem) { expect_dropped_feature_ignored(ModelType::kMlp); }
// Every member's first layer is widened to the full feature vector.
TEST(ActivityModelDroppedFeatures, MlpEnsembleIgnoresThem) { expect_dropped_feature_ignored(ModelType::kMlp, 2); }

TEST(ActivityModelFile, RejectsBrokenFiles) {
  const std::string path = temp_path("broken.kam");
  // The error for `text` written as the model file ("" when it loads).
  const auto error_for = [&path](const char* text) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
    std::string error;
    return load_activity_model(path, error) ? std::string() : error;
  };
  const std::string head = "kinema-activity-model 1\nkind forest\nlabels 2 a b\n";
  EXPECT_NE(error_for((head + "trees 1 3\noffsets 0\nnode 0 9 1\n").c_str()).find("broken.kam"), std::string::npos);
  // One class weight for two labels.
  EXPECT_NE(error_for((head + "class_weights 1.5\n").c_str()).find("broken.kam:4: bad class_weights"), std::string::npos);
  // A hold past what a byte holds.
  EXPECT_NE(error_for((head + "min_windows 3 256\n").c_str()).find("broken.kam:4: bad min_windows"), std::string::npos);
  // A lead-in past the labels, and one that is no integer.
  EXPECT_NE(error_for((head + "lead_in -1 2\n").c_str()).find("broken.kam:4: bad lead_in"), std::string::npos);
  EXPECT_NE(error_for((head + "lead_in -1 0.7\n").c_str()).find("broken.kam:4: '.7' after the 'lead_in'"),
            std::string::npos);
  // Anything after a record's fields is refused, not skipped: a sixth
  // features field that is no decimation, a third decision field, a label
  // count that says fewer labels than the line has.
  EXPECT_NE(error_for("kinema-activity-model 1\nfeatures 6 105 50 2.56 0.08 x\n").find("broken.kam:2: bad features line"),
            std::string::npos);
  EXPECT_NE(error_for("kinema-activity-model 1\nfeatures 6 105 50 2.56 0.08 2 1\n")
                .find("broken.kam:2: '1' after the 'features' record's fields"),
            std::string::npos);
  EXPECT_NE(error_for((head + "decision 1 2 3\n").c_str()).find("broken.kam:4: '3' after the 'decision'"),
            std::string::npos);
  EXPECT_NE(error_for("kinema-activity-model 1\nlabels 2 a b c\n").find("broken.kam:2: 'c' after the 'labels'"),
            std::string::npos);
  EXPECT_NE(error_for("kinema-activity-model 1 extra\n").find("broken.kam:1: not a kinema activity model"),
            std::string::npos);
  // A node whose feature index does not fit the node's 16 bits.
  EXPECT_NE(error_for((head + "trees 1 1\noffsets 0\nnode 40000 0 1\n").c_str()).find("broken.kam:6: bad or surplus"),
            std::string::npos);
  // A record given twice.
  EXPECT_NE(error_for((head + "labels 2 c d\n").c_str()).find("broken.kam:4: second 'labels' record"), std::string::npos);
  // Counts that claim more than the line holds fail on the line, without
  // allocating what they claim (64k x 64k weights per layer).
  EXPECT_NE(error_for("kinema-activity-model 1\nkind mlp\nlabels 2 a b\nmlp 2 65535 65535 2\nweights 1 2 3\n")
                .find("broken.kam:5: bad weights"),
            std::string::npos);
  EXPECT_NE(error_for((head + "trees 70000 3\n").c_str()).find("broken.kam:4: bad trees line"), std::string::npos);
  std::string error;
  EXPECT_FALSE(load_activity_model(path + ".missing", error));
  // A directory opens but reads nothing: the reason, not "empty file".
  EXPECT_FALSE(load_activity_model(testing::TempDir(), error));
  EXPECT_NE(error.find("read error (Is a directory)"), std::string::npos) << error;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace kinema::training
