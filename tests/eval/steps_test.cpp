// Step counting on the Oxford recordings (../shared/data/oxford-steps), with
// a gyroscope on the spsw pocket and wrist walks and the HAPT waist walks
// between daily postures (no true counts: steps per minute of walking, and
// steps in the posture rows), and false steps where nobody walks (BROAD,
// Wiimote gestures; BROAD and HAPT also with the accelerometer alone), scored
// as `kinema eval steps` scores them, against regression floors. Skips when
// the data is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "apps/kinema/attitude_score.hpp"
#include "apps/kinema/step_score.hpp"

namespace {

// --- Regression floors ---------------------------------------------------------
// Just below the figures measured when set (in brackets): a real regression
// fails, float noise does not. Tighten as the detector improves; never looser
// than the Oxford algorithm's published 93.7 % mean (kOxfordMeanAccuracy).
constexpr double kOxfordMeanAccuracy = 0.937;
/// Mean accuracy over the 48 recordings [0.9878].
constexpr double kMinMeanAccuracy = 0.986;
/// Median accuracy [0.9928].
constexpr double kMinMedianAccuracy = 0.992;
/// Worst carrying position's mean accuracy [swinging_arm 0.9445].
constexpr double kMinPositionAccuracy = 0.943;
/// Pooled step F1 (+-0.25 s after the median delay) [0.9800; 0.9779 before
/// the early start].
constexpr double kMinStepF1 = 0.978;
/// Every STEP event leaves within 0.5 s of its step (the event contract).
constexpr double kMaxDelayS = 0.5;
/// BROAD: most steps counted over the 17 trials (goal 0) [0; 47 in trials 14
/// and 27 before the 50 steps/min cadence floor, 453 before the tilt check].
/// A small margin: a false walk is confirmed with 5 steps at once.
constexpr int64_t kMaxBroadFalseSteps = 5;
/// BROAD with its gyroscope and magnetometer columns dropped (accelerometer
/// alone, as a pedometer-only product records it): most steps counted over
/// the 17 trials (goal 0) [414 in 7 trials: the fast rotations, the
/// translations, which keep the tilt, and the magnet trials; 853 in 13 before
/// the accelerometer's tilt check]. A margin of one false walk's 5 steps.
constexpr int64_t kMaxBroadAccelOnlyFalseSteps = 419;
/// Wiimote gestures: most files with any step, fraction (goal <= 5 %) [0 of
/// 378; 1 before the half-step check]. At most 1 file.
constexpr double kMaxWiimoteFilesWithSteps = 0.005;
/// spsw with the gyroscope (fused): STEP events in walking+turning rows per
/// minute of those rows, phone in a pocket [60.3; 57.5 before the long-lever
/// swing start; 47.1 before the swing start; 43.5 before the early start; 3.4
/// before the limb-swing alternative of the vertical check] and watch [51.7;
/// 41.7; 37.6; 33.5; 6.1].
constexpr double kMinSpswPhoneStepsPerMin = 59.5;
constexpr double kMinSpswWatchStepsPerMin = 51.0;
/// Most STEP events in seated rows over one device's 155 files [phone 1, watch 1].
constexpr int kMaxSpswSeatedSteps = 3;
/// HAPT (phone on the waist, 21 subjects): STEP events in walking,
/// walking_upstairs and walking_downstairs rows per minute of them, fused
/// [92.22; 97.37 walking, 88.55 upstairs, 90.24 downstairs].
constexpr double kMinHaptWalkingStepsPerMin = 92.0;
/// The same with the gyroscope columns dropped [91.34].
constexpr double kMinHaptAccelOnlyWalkingStepsPerMin = 91.0;
/// HAPT: most STEP events in the sitting, standing, lying and posture
/// transition rows (1.86 h), fused and with the accelerometer alone
/// [fused 5, one walk in a stand_to_lie; accelerometer alone 3]. A margin of one false walk's 5 steps.
constexpr int kMaxHaptPostureSteps = 10;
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

/// The recording at `path` as an accelerometer-only log, in memory: `t` and
/// ax, ay, az as read (float values printed exactly) and the row's label,
/// every other column dropped. Empty when the file cannot be read.
std::string accelerometer_only(const std::string& path) {
  kinema::log::LabelledLogReader reader;
  if (!reader.open(path)) {
    ADD_FAILURE() << path << ": " << reader.error();
    return {};
  }
  std::string out = "t,ax,ay,az,label\n";
  kinema::log::LogRow row;
  char cells[96];
  while (reader.next(row)) {
    if (!row.has_accel) continue;
    std::snprintf(cells, sizeof cells, ",%.9g,%.9g,%.9g,", row.accel_mps2.x, row.accel_mps2.y, row.accel_mps2.z);
    out.append(row.t_text.data(), row.t_text.size()).append(cells).append(row.label.data(), row.label.size()).append("\n");
  }
  return out;
}

/// STEP events and the duration of the rows of each label, over a set of files.
struct LabelTally {
  double seconds = 0.0;
  int steps = 0;
};
struct LabelledSteps {
  std::map<std::string, LabelTally> by_label;
  int files = 0;
  /// Totals over the labels `pick` accepts.
  template <typename Pick>
  LabelTally over(Pick pick) const {
    LabelTally sum;
    for (const auto& [label, t] : by_label) {
      if (!pick(label)) continue;
      sum.seconds += t.seconds;
      sum.steps += t.steps;
    }
    return sum;
  }
};

/// Each row's label holds from its time to the next row's; each detected step
/// takes the label of the last row at or before its time. Files whose name
/// lacks `suffix` are skipped; with `accel_only` each file is read as
/// accelerometer_only() writes it.
LabelledSteps tally_by_label(const std::string& dir, const std::string& suffix, bool accel_only = false) {
  LabelledSteps out;
  for (const std::string& f : kinema::eval::list_recordings(dir)) {
    if (f.find(suffix) == std::string::npos) continue;
    kinema::log::LabelledLogReader reader;
    reader.set_diagnostic_sink([](const std::string&) {});
    if (!(accel_only ? reader.open_memory(accelerometer_only(f), f) : reader.open(f))) {
      ADD_FAILURE() << f << ": " << reader.error();
      continue;
    }
    EXPECT_TRUE(!accel_only || !reader.has_gyro()) << f;
    std::vector<std::pair<double, std::string>> rows;
    const kinema::eval::StepRun run = kinema::eval::run_steps(
        reader, kinema::MotionEngineSettings{},
        [&](const kinema::log::LogRow& row, const kinema::MotionEngine&) {
          rows.emplace_back(row.t_s, std::string(row.label));
        });
    EXPECT_TRUE(run.ok) << f << ": " << run.error;
    ++out.files;
    for (size_t i = 1; i < rows.size(); ++i) out.by_label[rows[i].second].seconds += rows[i].first - rows[i - 1].first;
    for (const auto& step : run.detected) {
      auto it = std::upper_bound(rows.begin(), rows.end(), std::make_pair(step.t_s, std::string("\xff")));
      if (it == rows.begin()) continue;
      ++out.by_label[std::prev(it)->second].steps;
    }
  }
  return out;
}

TEST(SpswSteps, PocketAndWristWalksCountWithAGyroscope) {
  const std::string dir = KINEMA_DATA_DIR "/spsw";
  for (const auto& [suffix, floor] : {std::make_pair(std::string("_sp"), kMinSpswPhoneStepsPerMin),
                                      std::make_pair(std::string("_sw"), kMinSpswWatchStepsPerMin)}) {
    SCOPED_TRACE(suffix);
    const LabelledSteps t = tally_by_label(dir, suffix);
    if (t.files == 0) GTEST_SKIP() << "no recordings in " << dir;
    const LabelTally walking = t.over([](const std::string& l) { return l == "walking" || l == "turning"; });
    ASSERT_GT(walking.seconds, 0.0);
    EXPECT_GE(60.0 * walking.steps / walking.seconds, floor);
    EXPECT_LE(t.over([](const std::string& l) { return l == "seated"; }).steps, kMaxSpswSeatedSteps);
  }
}

TEST(HaptSteps, WalkingBoutsCountAndPosturesDoNot) {
  const std::string dir = KINEMA_DATA_DIR "/hapt";
  for (const bool accel_only : {false, true}) {
    SCOPED_TRACE(accel_only ? "accelerometer alone" : "fused");
    const LabelledSteps t = tally_by_label(dir, ".csv", accel_only);
    if (t.files == 0) GTEST_SKIP() << "no recordings in " << dir;
    EXPECT_EQ(t.files, 42);
    const auto walking = [](const std::string& l) { return l.rfind("walking", 0) == 0; };
    const LabelTally walks = t.over(walking);
    // The unlabelled rows are left out of both: they hold the walks between
    // the protocol's bouts (turns, the walk to the start after getting up).
    const LabelTally postures = t.over([&](const std::string& l) { return !l.empty() && !walking(l); });
    ASSERT_GT(walks.seconds, 0.0);
    ASSERT_GT(postures.seconds, 0.0);
    EXPECT_GE(60.0 * walks.steps / walks.seconds,
              accel_only ? kMinHaptAccelOnlyWalkingStepsPerMin : kMinHaptWalkingStepsPerMin);
    EXPECT_LE(postures.steps, kMaxHaptPostureSteps);
    for (const auto& [label, tally] : t.by_label) {
      std::printf("hapt %-20s %8.1f min %6d STEP events %7.2f /min\n", label.empty() ? "(unlabelled)" : label.c_str(),
                  tally.seconds / 60.0, tally.steps, 60.0 * tally.steps / tally.seconds);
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

TEST(BroadSteps, FalseStepsCeilingWithTheAccelerometerAlone) {
  const std::string dir = KINEMA_DATA_DIR "/broad";
  std::vector<kinema::eval::StepScore> scores;
  for (const std::string& f : kinema::eval::list_recordings(dir)) {
    kinema::log::LabelledLogReader reader;
    ASSERT_TRUE(reader.open_memory(accelerometer_only(f), f)) << reader.error();
    ASSERT_FALSE(reader.has_gyro());
    kinema::eval::StepRun run = kinema::eval::run_steps(reader, kinema::MotionEngineSettings{});
    EXPECT_TRUE(run.ok) << f << ": " << run.error;
    scores.push_back(kinema::eval::score_steps(std::move(run)));
  }
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_EQ(s.files, 17);
  EXPECT_LE(s.false_steps, kMaxBroadAccelOnlyFalseSteps);
}

TEST(WiimoteSteps, FewFilesWithAnyStep) {
  const std::string dir = KINEMA_DATA_DIR "/wiimote-gestures";
  const auto scores = score_dir(dir);
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_LE(static_cast<double>(s.files_with_false_steps), kMaxWiimoteFilesWithSteps * s.files);
}

}  // namespace
