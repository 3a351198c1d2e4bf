// ActivityClassifier: events, hysteresis, dating, periodic reports, with a
// hand-made one-split model (still vs moving on the acceleration's spread).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "classifiers/activity_classifier.hpp"

namespace kinema {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kStdFeature = ActivityFeatures::kAccelNorm * ActivityFeatures::kStatsPerChannel + 1;

const char* const kLabels[] = {"still", "moving"};
// Pre-order: split (left = next node, right 2 further), leaf still, leaf moving.
const ActivityTreeNode kNodes[] = {{kStdFeature, 2, 0.5f}, {ActivityTreeNode::kLeaf, 0, 0.0f},
                                   {ActivityTreeNode::kLeaf, 0, 1.0f}};
const uint32_t kOffsets[] = {0};

/// A still / moving model of `kind` on 1 s windows every 0.1 s at 50 Hz, its
/// parameters still to fill in.
ActivityModel still_moving_model(ActivityModelKind kind) {
  ActivityModel m;
  m.kind = kind;
  m.features = {kActivityFeatureVersion, ActivityFeatures::kFeatureCount, 50.0f, 1.0f, 0.1f};
  m.class_count = 2;
  m.labels = kLabels;
  return m;
}

ActivityModel stump_model() {
  ActivityModel m = still_moving_model(ActivityModelKind::kForest);
  m.tree_count = 1;
  m.tree_offsets = kOffsets;
  m.nodes = kNodes;
  m.node_count = 3;
  return m;
}

struct Collect final : EventSink {
  std::vector<Event> events;
  void emit(const Event& e) override { events.push_back(e); }
};

/// Calls f(frame) for: still for [0, change_s), then a 2 Hz, 3 m/s^2 bounce
/// until bounce_end_s, then still again; 100 Hz.
template <typename F>
void for_each_frame(double change_s, double end_s, F f, double bounce_end_s = 1e9) {
  ImuSample sample;
  ImuFrame frame;
  frame.sample = &sample;
  frame.dt_s = 0.01f;
  frame.gravity_device_mps2 = Vec3{0, 0, 9.81f};
  for (int i = 0; i < static_cast<int>(end_s * 100); ++i) {
    const double t = i / 100.0;
    const bool bouncing = t >= change_s && t < bounce_end_s;
    const float lin = bouncing ? static_cast<float>(3.0 * std::sin(2 * kPi * 2.0 * t)) : 0.0f;
    sample.t_us = static_cast<int64_t>(std::llround(t * 1e6)) + 1000000;  // starts at 1 s
    sample.accel_mps2 = Vec3{0, 0, 9.81f + lin};
    frame.linear_accel_world_mps2 = Vec3{0, 0, lin};
    f(frame);
  }
}

std::vector<Event> run(const ActivityClassifierSettings& s, double change_s, double end_s,
                       double bounce_end_s = 1e9) {
  ActivityClassifier c(s);
  Collect sink;
  for_each_frame(change_s, end_s, [&](const ImuFrame& frame) { c.on_imu(frame, sink); }, bounce_end_s);
  return sink.events;
}

TEST(ActivityClassifier, NoModelNoEvents) {
  ActivityClassifierSettings s;
  EXPECT_TRUE(run(s, 2.0, 4.0).empty());
  ActivityModel bad = stump_model();
  bad.features.feature_count = 3;  // trained on other features
  s.model = &bad;
  EXPECT_FALSE(ActivityClassifier(s).enabled());
}

TEST(ActivityClassifier, ReportsChangesDatedWhenTheyBegan) {
  const ActivityModel m = stump_model();
  ActivityClassifierSettings s;
  s.model = &m;
  const std::vector<Event> ev = run(s, 5.0, 10.0);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].cls, EventClass::kActivity);
  EXPECT_EQ(ev[0].activity.label, 0);
  EXPECT_EQ(ev[0].t_us, 1000000);  // the first activity: from the first sample
  EXPECT_FLOAT_EQ(ev[0].activity.confidence, 1.0f);
  EXPECT_EQ(ev[1].activity.label, 1);
  // The change is at 6 s in the stream's time; judged within half a window.
  EXPECT_NEAR(ev[1].t_us * 1e-6, 6.0, 0.5);
  EXPECT_GT(ev[1].t_emit_us, ev[1].t_us);
  // The model names no confirm count: the classifier's default applies.
  EXPECT_LT(ev[1].t_emit_us * 1e-6, 6.0 + 1.0 + 0.1 * ActivityClassifier::kDefaultConfirmWindows);
}

// A change is dated where the new class's margin over the others crossed
// zero between the two windows, not at their midpoint.
TEST(ActivityClassifier, AChangeIsDatedWhereTheProbabilitiesCrossed) {
  const float before[3] = {0.7f, 0.1f, 0.2f}, after[3] = {0.3f, 0.6f, 0.1f};
  // Class 1's margin: 0.1 - 0.7 = -0.6, then 0.6 - 0.3 = +0.3: crossed two thirds of the way.
  EXPECT_FLOAT_EQ(ActivityClassifier::crossing_fraction(before, after, 3, 1), 2.0f / 3.0f);
  const float sure_before[2] = {1.0f, 0.0f}, sure_after[2] = {0.0f, 1.0f};  // 0/1 votes: the midpoint
  EXPECT_FLOAT_EQ(ActivityClassifier::crossing_fraction(sure_before, sure_after, 2, 1), 0.5f);
  const float tie[2] = {0.5f, 0.5f};  // a tie before: it crossed at the previous window
  EXPECT_FLOAT_EQ(ActivityClassifier::crossing_fraction(tie, sure_after, 2, 1), 0.0f);
}

TEST(ActivityClassifier, TheModelsConfirmCountUnlessTheSettingsGiveOne) {
  ActivityModel m = stump_model();
  m.confirm_windows = 20;  // 2 s: the 1.5 s bounce below does not last
  ActivityClassifierSettings s;
  s.model = &m;
  std::vector<Event> ev = run(s, 5.0, 6.5);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].activity.label, 0);
  s.confirm_windows = 1;  // an explicit setting wins over the model's
  ev = run(s, 5.0, 6.5);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].activity.label, 1);
}

// The model's window stride: a window classified every 2 hops (0.2 s) with
// confirm 10 needs 2 s of the new activity, against 1 s every hop.
TEST(ActivityClassifier, TheModelsWindowStrideUnlessTheSettingsGiveOne) {
  ActivityModel m = stump_model();
  m.confirm_windows = 10;
  m.window_stride_hops = 2;
  ActivityClassifierSettings s;
  s.model = &m;
  std::vector<Event> ev = run(s, 5.0, 6.7);  // a 1.7 s bounce: too short at 0.2 s per window
  ASSERT_EQ(ev.size(), 1u);
  s.window_stride_hops = 1;  // an explicit setting wins over the model's
  ev = run(s, 5.0, 6.7);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].activity.label, 1);
  s.window_stride_hops = 0;  // the model's 2 again, confirm 1: dated within half a window
  s.confirm_windows = 1;
  ev = run(s, 5.0, 7.0);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[1].t_us * 1e-6, 6.0, 0.5);
}

TEST(ActivityClassifier, HysteresisIgnoresABlip) {
  const ActivityModel m = stump_model();
  ActivityClassifierSettings s;
  s.model = &m;
  s.confirm_windows = 20;  // 2 s: the 1 s bounce below does not last
  ActivityClassifier c(s);
  std::vector<Event> ev = run(s, 5.0, 6.5);  // 1.5 s of bounce, about 1.5 s of winning windows
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].activity.label, 0);
}

TEST(ActivityClassifier, PeriodicReportsKeepTimeOrder) {
  const ActivityModel m = stump_model();
  ActivityClassifierSettings s;
  s.model = &m;
  s.report_interval_s = 1.0f;
  const std::vector<Event> ev = run(s, 5.0, 10.0);
  ASSERT_GE(ev.size(), 8u);
  int changes = 0;
  for (size_t i = 1; i < ev.size(); ++i) {
    EXPECT_GE(ev[i].t_us, ev[i - 1].t_us);
    EXPECT_GE(ev[i].t_emit_us, ev[i - 1].t_emit_us);
    changes += ev[i].activity.label != ev[i - 1].activity.label;
  }
  EXPECT_EQ(changes, 1);
}

// A transition model: both classes equally common, a change between two
// classified windows once in `1 / p_change` windows.
struct Sticky {
  float prior[2] = {0.5f, 0.5f};
  float transitions[4];
  explicit Sticky(float p_change) : transitions{1.0f - p_change, p_change, p_change, 1.0f - p_change} {}
};

/// The stump with confirm 1, filtered through `sticky`'s transitions (which
/// must outlive the model).
ActivityModel filtered_stump(const Sticky& sticky) {
  ActivityModel m = stump_model();
  m.confirm_windows = 1;
  m.transitions = sticky.transitions;
  m.class_prior = sticky.prior;
  return m;
}

// The forward filter takes a change only once the windows' evidence outweighs
// the transitions' odds against it: with a stump's 0/1 votes floored at 0.01,
// each window is worth a factor of 100, so odds of 1e-6 need three windows
// where the windows alone need one; the event is still dated from the first
// window that called the change.
TEST(ActivityClassifier, TheFilterWaitsForTheEvidenceTheTransitionsAskFor) {
  ActivityModel m = stump_model();
  m.confirm_windows = 1;
  ActivityClassifierSettings s;
  s.model = &m;
  const std::vector<Event> alone = run(s, 5.0, 10.0);
  const Sticky sticky(1e-6f);
  m.transitions = sticky.transitions;
  m.class_prior = sticky.prior;
  EXPECT_TRUE(ActivityClassifier(s).filtering());
  const std::vector<Event> filtered = run(s, 5.0, 10.0);
  ASSERT_EQ(alone.size(), 2u);
  ASSERT_EQ(filtered.size(), 2u);
  EXPECT_EQ(filtered[1].activity.label, 1);
  const int64_t window_us = 100000;  // one 0.1 s hop
  EXPECT_GE(filtered[1].t_emit_us - alone[1].t_emit_us, 2 * window_us);
  EXPECT_LE(filtered[1].t_emit_us - alone[1].t_emit_us, 3 * window_us);
  EXPECT_EQ(filtered[1].t_us, alone[1].t_us);
  EXPECT_GT(filtered[1].activity.confidence, 0.5f);

  s.use_transitions = false;  // the settings can turn the filter off
  EXPECT_FALSE(ActivityClassifier(s).filtering());
  EXPECT_EQ(run(s, 5.0, 10.0)[1].t_emit_us, alone[1].t_emit_us);
}

// A change the filter takes late is dated back to the windows' own run of
// it, but never before an event already emitted (a periodic report).
TEST(ActivityClassifier, FilteredChangesAndReportsKeepTimeOrder) {
  const Sticky sticky(1e-6f);
  const ActivityModel m = filtered_stump(sticky);
  ActivityClassifierSettings s;
  s.model = &m;
  s.report_interval_s = 0.1f;  // a report every window
  const std::vector<Event> ev = run(s, 5.0, 10.0);
  ASSERT_GE(ev.size(), 40u);
  int changes = 0;
  for (size_t i = 1; i < ev.size(); ++i) {
    EXPECT_GE(ev[i].t_us, ev[i - 1].t_us);
    changes += ev[i].activity.label != ev[i - 1].activity.label;
  }
  EXPECT_EQ(changes, 1);
}

// A bounce shorter than the evidence the transitions ask for is no change.
TEST(ActivityClassifier, TheFilterIgnoresAnUnlikelyBlip) {
  const Sticky sticky(1e-30f);  // 15 windows of evidence
  const ActivityModel m = filtered_stump(sticky);
  ActivityClassifierSettings s;
  s.model = &m;
  s.evidence_exponent = 1.0f;
  EXPECT_EQ(run(s, 5.0, 5.3).size(), 1u);
  s.use_transitions = false;
  EXPECT_EQ(run(s, 5.0, 5.3).size(), 2u);
}

// Class weights scale each window's probabilities before the decision. A
// forest of the stump twice and a tree that always says still gives the
// bounce 2/3 moving; weighting still by 3 (1 against 2/3) keeps it still
// throughout, and the settings' weights replace the model's.
TEST(ActivityClassifier, ClassWeightsTipTheDecision) {
  const ActivityTreeNode nodes[] = {{kStdFeature, 2, 0.5f}, {ActivityTreeNode::kLeaf, 0, 0.0f},
                                    {ActivityTreeNode::kLeaf, 0, 1.0f}, {kStdFeature, 2, 0.5f},
                                    {ActivityTreeNode::kLeaf, 0, 0.0f}, {ActivityTreeNode::kLeaf, 0, 1.0f},
                                    {ActivityTreeNode::kLeaf, 0, 0.0f}};
  const uint32_t offsets[] = {0, 3, 6};
  ActivityModel m = stump_model();
  m.tree_count = 3;
  m.tree_offsets = offsets;
  m.nodes = nodes;
  m.node_count = 7;
  m.confirm_windows = 1;
  ActivityClassifierSettings s;
  s.model = &m;
  std::vector<Event> ev = run(s, 5.0, 8.0);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].activity.label, 1);
  EXPECT_NEAR(ev[1].activity.confidence, 2.0f / 3.0f, 1e-6f);
  const float still_weighted[] = {3.0f, 1.0f};
  m.class_weights = still_weighted;
  ev = run(s, 5.0, 8.0);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].activity.label, 0);
  const float even[] = {1.0f, 1.0f};
  s.class_weights = even;
  EXPECT_EQ(run(s, 5.0, 8.0).size(), 2u);
  const float moving_weighted[] = {1.0f, 3.0f};  // the renormalised probability is the confidence
  s.class_weights = moving_weighted;
  ev = run(s, 5.0, 8.0);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[1].activity.confidence, 6.0f / 7.0f, 1e-6f);
  const float zero[] = {1.0f, 0.0f};  // a weight must be positive: it scales a probability
  m.class_weights = zero;
  EXPECT_FALSE(activity_model_valid(m, ActivityFeatures::kFeatureCount));
}

// A minimum duration holds the reported class: a change that wins within
// it is reported when it ends, dated where it began; a blip within it is
// never reported.
TEST(ActivityClassifier, AMinimumDurationHoldsTheClassButNotTheDating) {
  ActivityModel m = stump_model();
  m.confirm_windows = 1;
  const uint8_t still_held[] = {40, 0};  // 4 s of 0.1 s windows after still is reported
  m.min_windows = still_held;
  const uint8_t none[] = {0, 0};
  ActivityClassifierSettings unheld;  // the settings' holds replace the model's
  unheld.model = &m;
  unheld.min_windows = none;
  ActivityClassifierSettings held_settings;
  held_settings.model = &m;
  const std::vector<Event> free_run = run(unheld, 1.5, 8.0), held = run(held_settings, 1.5, 8.0);
  ASSERT_EQ(free_run.size(), 2u);
  ASSERT_EQ(held.size(), 2u);
  EXPECT_EQ(held[1].activity.label, 1);
  EXPECT_EQ(held[1].t_us, free_run[1].t_us);
  EXPECT_EQ(held[1].t_emit_us, held[0].t_emit_us + 40 * 100000);
  EXPECT_GT(held[1].t_emit_us, free_run[1].t_emit_us + 1000000);
  // A 1 s bounce: reported without the hold, not within it.
  EXPECT_EQ(run(unheld, 1.5, 8.0, 2.5).size(), 3u);
  EXPECT_EQ(run(held_settings, 1.5, 8.0, 2.5).size(), 1u);
}

// A stream that opens in a transition began in the state it leaves: with
// "moving" given the lead-in "still", a stream whose first window is
// already moving reports still from its first sample (confidence: that
// window's probability of still, here 0) and moving from the first window's
// centre, both when that window decides; without the lead-in, or with it
// switched off, moving from the first sample. A later change is dated as
// before; after a hole the features cannot bridge, the rule applies again.
TEST(ActivityClassifier, AStreamOpeningInATransitionBeganInItsLeadIn) {
  ActivityModel m = stump_model();
  m.confirm_windows = 1;
  ActivityClassifierSettings s;
  s.model = &m;
  // Moving from the start, still after 3 s, a 1 s hole (the features bridge
  // 0.5 s), then moving again.
  const auto run_with_hole = [](const ActivityClassifierSettings& settings) {
    ActivityClassifier c(settings);
    Collect sink;
    for_each_frame(0.0, 8.0, [&](const ImuFrame& frame) {
      const int64_t t_us = frame.sample->t_us;  // the stream's time + 1 s
      if (t_us >= 5000000 && t_us < 6000000) return;
      if (t_us < 4000000 || t_us >= 6000000) return c.on_imu(frame, sink);
      ImuSample still_sample = *frame.sample;
      ImuFrame still = frame;
      still.sample = &still_sample;
      still_sample.accel_mps2 = Vec3{0, 0, 9.81f};
      still.linear_accel_world_mps2 = Vec3{0, 0, 0};
      c.on_imu(still, sink);
    });
    return sink.events;
  };
  const std::vector<Event> plain = run_with_hole(s);
  ASSERT_EQ(plain.size(), 3u);
  EXPECT_EQ(plain[0].activity.label, 1);
  EXPECT_EQ(plain[0].t_us, 1000000);
  EXPECT_EQ(plain[1].activity.label, 0);
  EXPECT_EQ(plain[2].activity.label, 1);
  EXPECT_EQ(plain[2].t_us, 6000000);  // the first sample after the hole

  const int8_t lead_in[] = {ActivityModel::kNoLeadIn, 0};
  m.lead_in = lead_in;
  const std::vector<Event> led = run_with_hole(s);
  ASSERT_EQ(led.size(), 5u);
  for (size_t i : {size_t{0}, size_t{3}}) {
    const Event& still = led[i];
    const Event& moving = led[i + 1];
    const int64_t start_us = i == 0 ? 1000000 : 6000000;
    EXPECT_EQ(still.activity.label, 0) << i;
    EXPECT_EQ(still.t_us, start_us) << i;
    EXPECT_EQ(still.activity.confidence, 0.0f) << i;
    EXPECT_EQ(moving.activity.label, 1) << i;
    EXPECT_NEAR((moving.t_us - start_us) * 1e-6, 0.5, 0.02) << i;  // the first 1 s window's centre
    EXPECT_EQ(still.t_emit_us, moving.t_emit_us) << i;
    EXPECT_EQ(moving.t_emit_us, (i == 0 ? plain[0] : plain[2]).t_emit_us) << i;
  }
  // The change to still in between: the same event as without the lead-in.
  EXPECT_EQ(led[2].activity.label, 0);
  EXPECT_EQ(led[2].t_us, plain[1].t_us);
  EXPECT_EQ(led[2].t_emit_us, plain[1].t_emit_us);
  for (size_t i = 1; i < led.size(); ++i) EXPECT_GE(led[i].t_us, led[i - 1].t_us) << i;

  // Confirmed over two windows: the class still from its run's first window.
  m.confirm_windows = 2;
  const std::vector<Event> confirmed = run_with_hole(s);
  ASSERT_GE(confirmed.size(), 2u);
  EXPECT_EQ(confirmed[1].t_us, led[1].t_us);
  EXPECT_EQ(confirmed[1].t_emit_us, led[1].t_emit_us + 100000);  // one 0.1 s hop later
  m.confirm_windows = 1;

  // Switched off: as without the lead-in.
  s.use_lead_in = false;
  const std::vector<Event> off = run_with_hole(s);
  ASSERT_EQ(off.size(), plain.size());
  for (size_t i = 0; i < off.size(); ++i) {
    EXPECT_EQ(off[i].t_us, plain[i].t_us) << i;
    EXPECT_EQ(off[i].activity.label, plain[i].activity.label) << i;
  }
  // A stream that opens still reports no lead-in, and its later change to
  // moving is dated as without one.
  s.use_lead_in = true;
  const std::vector<Event> opens_still = run(s, 2.0, 5.0);
  m.lead_in = nullptr;
  const std::vector<Event> opens_still_plain = run(s, 2.0, 5.0);
  ASSERT_EQ(opens_still.size(), 2u);
  ASSERT_EQ(opens_still_plain.size(), 2u);
  EXPECT_EQ(opens_still[1].t_us, opens_still_plain[1].t_us);
  EXPECT_EQ(opens_still[1].t_emit_us, opens_still_plain[1].t_emit_us);

  const int8_t itself[] = {ActivityModel::kNoLeadIn, 1};  // a class is no lead-in of itself
  m.lead_in = itself;
  EXPECT_FALSE(activity_model_valid(m, ActivityFeatures::kFeatureCount));
  const int8_t beyond[] = {ActivityModel::kNoLeadIn, 2};
  m.lead_in = beyond;
  EXPECT_FALSE(activity_model_valid(m, ActivityFeatures::kFeatureCount));
}

// decide() on the model's probabilities of the same windows replays what
// on_imu decides (the trainer scores its folds that way): the same events,
// here with a change, a filter and periodic reports.
TEST(ActivityClassifier, DecideOnStoredProbabilitiesReplaysOnImu) {
  const Sticky sticky(1e-3f);
  ActivityModel m = filtered_stump(sticky);
  m.window_stride_hops = 2;
  ActivityClassifierSettings s;
  s.model = &m;
  s.report_interval_s = 0.5f;
  const std::vector<Event> live = run(s, 5.0, 10.0);
  // The same stream through the features alone, then decide().
  ActivityFeatureSettings fs;
  fs.rate_hz = m.features.rate_hz;
  fs.window_s = m.features.window_s;
  fs.hop_s = m.features.hop_s;
  fs.window_stride_hops = m.window_stride_hops;
  ActivityFeatures features(fs);
  ActivityClassifier replay(s);
  Collect sink;
  for_each_frame(5.0, 10.0, [&](const ImuFrame& frame) {
    if (!features.on_imu(frame)) return;
    float probs[kMaxActivityClasses];
    activity_model_predict(m, features.window().features, probs);
    replay.decide(probs, features.window().t_centre_us, frame.sample->t_us, features.stream_start_us(), sink);
  });
  ASSERT_GE(live.size(), 3u);
  ASSERT_EQ(sink.events.size(), live.size());
  for (size_t i = 0; i < live.size(); ++i) {
    EXPECT_EQ(sink.events[i].t_us, live[i].t_us) << i;
    EXPECT_EQ(sink.events[i].t_emit_us, live[i].t_emit_us) << i;
    EXPECT_EQ(sink.events[i].activity.label, live[i].activity.label) << i;
    EXPECT_EQ(sink.events[i].activity.confidence, live[i].activity.confidence) << i;
  }
}

TEST(ActivityClassifier, ATransitionModelThatIsNoProbabilityIsRefused) {
  ActivityModel m = stump_model();
  Sticky bad(0.1f);
  bad.transitions[1] = 0.5f;  // the first row sums to 1.4
  m.transitions = bad.transitions;
  m.class_prior = bad.prior;
  EXPECT_FALSE(activity_model_valid(m, ActivityFeatures::kFeatureCount));
  const Sticky good(0.1f);
  m.transitions = good.transitions;
  EXPECT_TRUE(activity_model_valid(m, ActivityFeatures::kFeatureCount));
  m.class_prior = nullptr;  // the prior goes with the transitions
  EXPECT_FALSE(activity_model_valid(m, ActivityFeatures::kFeatureCount));
}

// pipeline_fuzz: a model whose features the features cannot compute as it
// was trained on them (a rate of 1e9 Hz had ticks of 0 us, a loop without
// end; 1e-3 Hz read past the spectrum; a window of 1e6 s was clamped to
// 16 hops, other features than the model's) is refused: no events.
TEST(ActivityClassifier, AModelWhoseFeaturesDoNotFitIsRefused) {
  struct Misfit {
    float rate_hz, window_s, hop_s;
  };
  const float nan = std::nanf("");
  for (const Misfit f : {Misfit{1e9f, 1.0f, 0.1f}, Misfit{1e-3f, 1.0f, 0.1f}, Misfit{0.0f, 1.0f, 0.1f},
                         Misfit{nan, 1.0f, 0.1f}, Misfit{50.0f, 1e6f, 0.1f}, Misfit{50.0f, nan, 0.1f},
                         Misfit{50.0f, 0.0f, 0.1f}, Misfit{50.0f, 1.0f, 0.0f}, Misfit{50.0f, 1.0f, -0.32f},
                         Misfit{50.0f, 1.0f, 1e6f}}) {
    SCOPED_TRACE(testing::Message() << f.rate_hz << " Hz, window " << f.window_s << " s, hop " << f.hop_s << " s");
    ActivityModel m = stump_model();
    m.features.rate_hz = f.rate_hz;
    m.features.window_s = f.window_s;
    m.features.hop_s = f.hop_s;
    ActivityClassifierSettings s;
    s.model = &m;
    ActivityClassifier c(s);
    EXPECT_FALSE(c.enabled());
    EXPECT_TRUE(run(s, 1.0, 4.0).empty());
  }
  // The stump itself (50 Hz, 1 s, 0.1 s) fits.
  const ActivityModel m = stump_model();
  EXPECT_TRUE(ActivityFeatures::fits(m.features.rate_hz, m.features.window_s, m.features.hop_s));
}

// A model's spectrum decimation configures its features: the stump at
// decimation 2 on hops of 6 ticks (0.12 s) reports as it does at 1 — its
// feature (lin_vertical.std) does not depend on the spectra — while hops of
// 5 ticks (0.1 s), which the features would round to 6, and a decimation
// beyond kMaxSpectrumDecimation are refused.
TEST(ActivityClassifier, TheModelsSpectrumDecimationConfiguresTheFeatures) {
  ActivityModel m = stump_model();
  m.features.hop_s = 0.12f;
  ActivityClassifierSettings s;
  s.model = &m;
  const std::vector<Event> plain = run(s, 2.0, 4.0);
  ASSERT_FALSE(plain.empty());
  m.features.spectrum_decimation = 2;
  EXPECT_EQ(ActivityClassifier(s).features().settings().spectrum_decimation, 2);
  const std::vector<Event> decimated = run(s, 2.0, 4.0);
  ASSERT_EQ(decimated.size(), plain.size());
  for (size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(decimated[i].t_us, plain[i].t_us) << i;
    EXPECT_EQ(decimated[i].activity.label, plain[i].activity.label) << i;
  }
  m.features.hop_s = 0.1f;
  EXPECT_FALSE(ActivityClassifier(s).enabled());
  m.features.hop_s = 0.12f;
  m.features.spectrum_decimation = ActivityFeatures::kMaxSpectrumDecimation + 1;
  EXPECT_FALSE(ActivityClassifier(s).enabled());
}

// The stagger's turns and means from a stream start: member 0's output alone,
// then the mean over the members seen so far, then over every member's
// latest; a reset starts over from member 0 with nothing seen.
TEST(MlpMemberStagger, AveragesTheLatestOfTheMembersSeenSinceTheStart) {
  MlpMemberStagger s;
  s.configure(3, 2);
  const float out[][2] = {{0.9f, 0.1f}, {0.6f, 0.4f}, {0.3f, 0.7f}, {0.0f, 1.0f}};
  float mean[2];
  EXPECT_EQ(s.next_member(), 0);
  s.put(out[0], mean);  // member 0
  EXPECT_FLOAT_EQ(mean[0], 0.9f);
  EXPECT_FLOAT_EQ(mean[1], 0.1f);
  EXPECT_EQ(s.next_member(), 1);
  s.put(out[1], mean);  // members 0, 1
  EXPECT_FLOAT_EQ(mean[0], 0.75f);
  s.put(out[2], mean);  // members 0, 1, 2
  EXPECT_FLOAT_EQ(mean[0], 0.6f);
  EXPECT_EQ(s.next_member(), 0);
  s.put(out[3], mean);  // member 0's new output replaces its old one
  EXPECT_FLOAT_EQ(mean[0], 0.3f);
  EXPECT_FLOAT_EQ(mean[1], 0.7f);
  EXPECT_EQ(s.next_member(), 1);
  s.reset();
  EXPECT_EQ(s.next_member(), 0);
  s.put(out[1], mean);  // nothing from before the reset
  EXPECT_FLOAT_EQ(mean[0], 0.6f);
  EXPECT_FLOAT_EQ(mean[1], 0.4f);
}

/// A 105-2 "MLP" of two members that ignore their input: each outputs its
/// bias, member 0 (0.8, 0.2) and member 1 (0.3, 0.7) once normalised.
struct TwoConstantNets {
  static constexpr int kIn = ActivityFeatures::kFeatureCount;
  const uint16_t layer_sizes[2] = {kIn, 2};
  std::vector<float> weights = std::vector<float>(2 * (kIn + 1) * 2, 0.0f);
  std::vector<float> input_scale = std::vector<float>(2 * 2 * kIn, 0.0f);
  const float output_scale[8] = {1, 0, 1, 0, 1, 0, 1, 0};
  ActivityModel m = still_moving_model(ActivityModelKind::kMlp);
  TwoConstantNets() {
    // alpha 2, beta 1: each output is tanh(bias).
    const float bias[2][2] = {{std::atanh(0.8f), std::atanh(0.2f)}, {std::atanh(0.3f), std::atanh(0.7f)}};
    for (int e = 0; e < 2; ++e) {
      for (int c = 0; c < 2; ++c) weights[static_cast<size_t>(e * (kIn + 1) * 2 + kIn * 2 + c)] = bias[e][c];
    }
    m.layer_count = 1;
    m.layer_sizes = layer_sizes;
    m.weights = weights.data();
    m.weight_count = static_cast<uint32_t>(weights.size());
    m.input_scale = input_scale.data();
    m.output_scale = output_scale;
    m.activation_alpha = 2.0f;
    m.activation_beta = 1.0f;
    m.mlp_members = 2;
  }
};

/// probabilities()[0] after each classified window of 3 s of frames, a 2 s
/// hole (longer than the features bridge), then 3 s more.
std::vector<float> first_class_per_window(const ActivityClassifierSettings& s) {
  ActivityClassifier c(s);
  Collect sink;
  std::vector<float> p;
  uint32_t windows = 0;
  for (double offset_s : {0.0, 5.0}) {
    for_each_frame(10.0, 3.0, [&](ImuFrame frame) {
      ImuSample moved = *frame.sample;
      moved.t_us += static_cast<int64_t>(offset_s * 1e6);
      frame.sample = &moved;
      c.on_imu(frame, sink);
      // windows() counts from 0 again at the restart, before its first window.
      if (c.windows() != windows && c.windows() > 0) p.push_back(c.probabilities()[0]);
      windows = c.windows();
    });
  }
  return p;
}

// An ensemble's classifier evaluates one member per window, in turn from
// each stream start: the first window after a start decides on member 0
// alone, every later one on both members' latest outputs; with the stagger
// off, on both members' outputs from the first window.
TEST(ActivityClassifier, AnMlpEnsembleTakesOneMemberPerWindowFromEachStreamStart) {
  const TwoConstantNets nets;
  ASSERT_TRUE(activity_model_valid(nets.m, ActivityFeatures::kFeatureCount));
  ActivityClassifierSettings s;
  s.model = &nets.m;
  const std::vector<float> staggered = first_class_per_window(s);
  s.stagger_mlp_members = false;
  const std::vector<float> plain = first_class_per_window(s);
  // 1 s windows every 0.1 s: 21 in each 3 s stream.
  ASSERT_EQ(staggered.size(), 42u);
  ASSERT_EQ(plain.size(), staggered.size());
  for (size_t w = 0; w < staggered.size(); ++w) {
    const bool stream_start = w == 0 || w == 21;
    EXPECT_NEAR(staggered[w], stream_start ? 0.8f : 0.55f, 1e-5f) << w;
    EXPECT_NEAR(plain[w], 0.55f, 1e-5f) << w;
  }
}

}  // namespace
}  // namespace kinema
