// Step counting on the Oxford recordings (../shared/data/oxford-steps), and
// false steps where nobody walks (BROAD, Wiimote gestures), scored as
// `kinema eval steps` scores them, against regression floors. Skips when the
// data is absent.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "apps/kinema/attitude_score.hpp"
#include "apps/kinema/step_score.hpp"

namespace {

// --- Regression floors ---------------------------------------------------------
// Just below the figures measured when set (in brackets): a real regression
// fails, float noise does not. Tighten as the detector improves; never looser
// than the Oxford algorithm's published 93.7 % mean (kOxfordMeanAccuracy).
constexpr double kOxfordMeanAccuracy = 0.937;
/// Mean accuracy over the 48 recordings [0.9877].
constexpr double kMinMeanAccuracy = 0.985;
/// Median accuracy [0.9931].
constexpr double kMinMedianAccuracy = 0.991;
/// Worst carrying position's mean accuracy [swinging_arm 0.9445].
constexpr double kMinPositionAccuracy = 0.940;
/// Pooled step F1 (+-0.25 s after the median delay) [0.9779].
constexpr double kMinStepF1 = 0.975;
/// Every STEP event leaves within 0.5 s of its step (the event contract).
constexpr double kMaxDelayS = 0.5;
/// BROAD: most steps counted over the 17 trials (goal 0) [0; 47 in trials 14
/// and 27 before the 50 steps/min cadence floor, 453 before the tilt check].
/// A small margin: a false walk is confirmed with 5 steps at once.
constexpr int64_t kMaxBroadFalseSteps = 5;
/// Wiimote gestures: most files with any step, fraction (goal <= 5 %) [1 of 378].
constexpr double kMaxWiimoteFilesWithSteps = 0.01;
static_assert(kMinMeanAccuracy >= kOxfordMeanAccuracy, "floor looser than the Oxford algorithm");

std::vector<kinema::eval::StepScore> score_dir(const std::string& dir) {
  std::vector<kinema::eval::StepScore> out;
  for (const std::string& f : kinema::eval::list_recordings(dir)) {
    kinema::eval::StepRun run = kinema::eval::run_steps_file(f, kinema::MotionEngineSettings{});
    EXPECT_TRUE(run.ok) << f << ": " << run.error;
    out.push_back(kinema::eval::score_steps(std::move(run)));
  }
  return out;
}

TEST(OxfordSteps, AccuracyF1AndDelayFloors) {
  const std::string dir = KINEMA_DATA_DIR "/oxford-steps";
  const auto scores = score_dir(dir);
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  ASSERT_EQ(scores.size(), 48u);
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_GE(s.mean_accuracy, kMinMeanAccuracy);
  EXPECT_GE(s.median_accuracy, kMinMedianAccuracy);
  EXPECT_GE(s.worst_position_accuracy, kMinPositionAccuracy);
  EXPECT_GE(s.f1, kMinStepF1);
  ASSERT_TRUE(s.has_delays);
  for (const auto& sc : scores) {
    for (double d : sc.delays_s) {
      EXPECT_LE(d, kMaxDelayS) << sc.run.file;
      EXPECT_GE(d, 0.0) << sc.run.file;
    }
  }
}

TEST(BroadSteps, FalseStepsCeiling) {
  const std::string dir = KINEMA_DATA_DIR "/broad";
  const auto scores = score_dir(dir);
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_EQ(s.files_without_truth, s.files);
  EXPECT_LE(s.false_steps, kMaxBroadFalseSteps);
}

TEST(WiimoteSteps, FewFilesWithAnyStep) {
  const std::string dir = KINEMA_DATA_DIR "/wiimote-gestures";
  const auto scores = score_dir(dir);
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_LE(static_cast<double>(s.files_with_false_steps), kMaxWiimoteFilesWithSteps * s.files);
}

}  // namespace
