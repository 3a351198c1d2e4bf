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

ActivityModel stump_model() {
  ActivityModel m;
  m.kind = ActivityModelKind::kForest;
  m.features = {kActivityFeatureVersion, ActivityFeatures::kFeatureCount, 50.0f, 1.0f, 0.1f};
  m.class_count = 2;
  m.labels = kLabels;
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

/// still for [0, change_s), then a 2 Hz, 3 m/s^2 bounce; 100 Hz.
std::vector<Event> run(const ActivityClassifierSettings& s, double change_s, double end_s) {
  ActivityClassifier c(s);
  Collect sink;
  ImuSample sample;
  ImuFrame frame;
  frame.sample = &sample;
  frame.dt_s = 0.01f;
  frame.gravity_device_mps2 = Vec3{0, 0, 9.81f};
  for (int i = 0; i < static_cast<int>(end_s * 100); ++i) {
    const double t = i / 100.0;
    const float lin = t < change_s ? 0.0f : static_cast<float>(3.0 * std::sin(2 * kPi * 2.0 * t));
    sample.t_us = static_cast<int64_t>(std::llround(t * 1e6)) + 1000000;  // starts at 1 s
    sample.accel_mps2 = Vec3{0, 0, 9.81f + lin};
    frame.linear_accel_world_mps2 = Vec3{0, 0, lin};
    c.on_imu(frame, sink);
  }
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

}  // namespace
}  // namespace kinema
