// Step counting on the Oxford recordings (../shared/data/oxford-steps), with
// Step counting on the Oxford recordings (../shared/data/oxford-steps), with
// a gyroscope on the spsw pocket and wrist walks and the HAPT waist walks
// between daily postures (no true counts: steps per minute of walking, and
// steps in the posture rows), and false steps where nobody walks (BROAD,
// Wiimote gestures; BROAD and HAPT also with the accelerometer alone), scored
// as `kinema eval steps` scores them, at the recordings' rates and resampled
// to other devices' (12.5, 25, 500 Hz: `kinema eval steps --rate`), against
// regression floors. Skips when the data is absent.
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
/// Mean accuracy over the 48 recordings [0.9884; 0.9878 before the steps13 round].
constexpr double kMinMeanAccuracy = 0.986;
/// Median accuracy [0.9933; 0.9928].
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
/// the 17 trials (goal 0) [418 in 7 trials: the fast rotations, the
/// translations, which keep the tilt, and the magnet trials; 414 before the
/// steps13 quiet timer (false walks last a little longer), 853 in 13 before
/// the accelerometer's tilt check]. A margin of one false walk's 5 steps.
constexpr int64_t kMaxBroadAccelOnlyFalseSteps = 423;
/// Wiimote gestures: most files with any step, fraction (goal <= 5 %) [0 of
/// 378; 1 before the half-step check]. At most 1 file.
constexpr double kMaxWiimoteFilesWithSteps = 0.005;
/// spsw with the gyroscope (fused): STEP events in walking+turning rows per
/// minute of those rows, phone in a pocket [60.7 since the frame1 round:
/// two recordings with broken time stamps lose their walk at the vertical
/// check's 0.7 m/s bound, which the attitude's leak had lifted them past by
/// 0.3 %; 61.4 with the steps13 mends and
/// the steps14 lever together, the same after the steps16 lever bound; 60.3
/// with the lever alone; 57.5 before the long-lever swing start; 47.1 before
/// the swing start; 43.5 before the early start; 3.4 before the limb-swing
/// alternative of the vertical check] and watch [53.2, the same since the
/// frame1 round; 53.2; 51.7; 41.7; 37.6; 33.5; 6.1].
constexpr double kMinSpswPhoneStepsPerMin = 60.5;
constexpr double kMinSpswWatchStepsPerMin = 52.8;
/// Most STEP events in seated rows over one device's 155 files [phone 1, watch
/// 3 since the steps13 quiet timer; phone 1, watch 1 before].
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

/// Other devices' rates (issue 10: 12.5-500 Hz), each recording resampled to
/// it as `kinema eval steps --rate` does: a wearable's low rates and a
/// phone's high one. Oxford floors in brackets as above, measured at each rate.
struct RateFloors {
  float rate_hz;
  double min_mean, min_median, min_position, min_f1;
};
constexpr RateFloors kRateFloors[] = {
    {12.5f, 0.984, 0.990, 0.925, 0.977},  // [0.9862, 0.9925, swinging_arm 0.9280, 0.9792; 0.6907 mean before the steps13 round]
    {25.0f, 0.986, 0.991, 0.940, 0.978},  // [0.9882, 0.9929, swinging_arm 0.9427, 0.9805]
    {500.0f, 0.986, 0.991, 0.942, 0.978}, // [0.9880, 0.9930, swinging_arm 0.9445, 0.9806]
};
constexpr bool rate_floors_above_oxford() {
  for (const RateFloors& r : kRateFloors) {
    if (r.min_mean < kOxfordMeanAccuracy) return false;
  }
  return true;
}
static_assert(rate_floors_above_oxford(), "a rate's floor looser than the Oxford algorithm");

std::vector<kinema::eval::StepScore> score_dir(const std::string& dir, float rate_hz = 0.0f) {
  std::vector<kinema::eval::StepScore> out;
  for (const std::string& f : kinema::eval::list_recordings(dir)) {
    kinema::eval::StepRun run = kinema::eval::run_steps_file(f, kinema::MotionEngineSettings{}, rate_hz);
    EXPECT_TRUE(run.ok) << f << ": " << run.error;
    out.push_back(kinema::eval::score_steps(std::move(run)));
  }
  return out;
}

constexpr const char* kOxfordDir = KINEMA_DATA_DIR "/oxford-steps";

/// The Oxford recordings' scores against the floors (skips when there are none).
void expect_oxford_scores(const std::vector<kinema::eval::StepScore>& scores, double min_mean, double min_median,
                          double min_position, double min_f1) {
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << kOxfordDir;
  ASSERT_EQ(scores.size(), 48u);
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_GE(s.mean_accuracy, min_mean);
  EXPECT_GE(s.median_accuracy, min_median);
  EXPECT_GE(s.worst_position_accuracy, min_position);
  EXPECT_GE(s.f1, min_f1);
  ASSERT_TRUE(s.has_delays);
  for (const auto& sc : scores) {
    for (double d : sc.delays_s) {
      EXPECT_LE(d, kMaxDelayS) << sc.run.file;
      EXPECT_GE(d, 0.0) << sc.run.file;
    }
  }
}

/// The Oxford recordings (resampled to rate_hz when > 0) against the floors.
void expect_oxford_floors(float rate_hz, double min_mean, double min_median, double min_position, double min_f1) {
  expect_oxford_scores(score_dir(kOxfordDir, rate_hz), min_mean, min_median, min_position, min_f1);
}

TEST(OxfordSteps, AccuracyF1AndDelayFloors) {
  expect_oxford_floors(0.0f, kMinMeanAccuracy, kMinMedianAccuracy, kMinPositionAccuracy, kMinStepF1);
}

TEST(OxfordSteps, FloorsAtOtherDevicesRates) {
  for (const RateFloors& r : kRateFloors) {
    SCOPED_TRACE(testing::Message() << "--rate " << r.rate_hz);
    expect_oxford_floors(r.rate_hz, r.min_mean, r.min_median, r.min_position, r.min_f1);
  }
}

/// How in_memory_copy() rewrites a recording.
struct CopyOptions {
  /// Keep the gyroscope and magnetometer columns (false: the accelerometer
  /// alone, as a pedometer-only product records it).
  bool gyro_and_mag = false;
  /// > 0: point samples at this rate, Hz, as a device without its own
  /// low-pass (a low-power accelerometer mode, naive down-sampling) hands
  /// them over: the first row at or after each 1 / rate grid point is kept,
  /// nothing filtered, and a dropped row's step mark moves to the next kept
  /// row; `# rate_hz` says the new rate. 0: every row.
  double point_rate_hz = 0.0;
};

/// The recording at `path` as a log in memory: its metadata (the nominal
/// rate among them), `t`, ax, ay, az (and with opt.gyro_and_mag gx..gz,
/// mx..mz) as read (float values printed exactly), the row's label and, when
/// the recording has one, its event column; every other column dropped.
/// Empty when the file cannot be read.
std::string in_memory_copy(const std::string& path, const CopyOptions& opt = {}) {
  kinema::log::LabelledLogReader reader;
  if (!reader.open(path)) {
    ADD_FAILURE() << path << ": " << reader.error();
    return {};
  }
  const bool gyro_and_mag = opt.gyro_and_mag && reader.has_gyro() && reader.has_mag();
  const bool events = reader.has_column("event");
  std::string out;
  char cells[192];
  for (const auto& [key, value] : reader.metadata()) {
    if (key == "rate_hz" && opt.point_rate_hz > 0.0) {
      std::snprintf(cells, sizeof cells, "%g", opt.point_rate_hz);
      out += "# rate_hz: " + std::string(cells) + "\n";
    } else {
      out += "# " + key + ": " + value + "\n";
    }
  }
  out += std::string("t,ax,ay,az") + (gyro_and_mag ? ",gx,gy,gz,mx,my,mz" : "") + ",label" +
         (events ? ",event" : "") + "\n";
  kinema::log::LogRow row;
  bool have_grid = false, pending_step = false;
  double next_t_s = 0.0;
  constexpr double kGridSlackS = 1e-9;  // a row on a grid point is at it
  while (reader.next(row)) {
    if (!row.has_accel) continue;
    if (opt.point_rate_hz > 0.0) {
      pending_step = pending_step || row.event == "step";
      if (!have_grid) next_t_s = row.t_s;
      have_grid = true;
      if (row.t_s + kGridSlackS < next_t_s) continue;
      while (next_t_s <= row.t_s + kGridSlackS) next_t_s += 1.0 / opt.point_rate_hz;
    }
    std::snprintf(cells, sizeof cells, ",%.9g,%.9g,%.9g", row.accel_mps2.x, row.accel_mps2.y, row.accel_mps2.z);
    out.append(row.t_text.data(), row.t_text.size()).append(cells);
    if (gyro_and_mag) {
      std::snprintf(cells, sizeof cells, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", row.gyro_rps.x, row.gyro_rps.y,
                    row.gyro_rps.z, row.mag_ut.x, row.mag_ut.y, row.mag_ut.z);
      out.append(cells);
    }
    out.append(",").append(row.label.data(), row.label.size());
    if (events) {
      out.append(",");
      if (pending_step) {
        out.append("step");
      } else {
        out.append(row.event.data(), row.event.size());
      }
      pending_step = false;
    }
    out.append("\n");
  }
  return out;
}

/// The recording at `path` as an accelerometer-only log, in memory (every row).
std::string accelerometer_only(const std::string& path) { return in_memory_copy(path); }

/// Scores of the recordings in `dir`, each read as in_memory_copy(f, opt) writes it.
std::vector<kinema::eval::StepScore> score_copies(const std::string& dir, const CopyOptions& opt) {
  std::vector<kinema::eval::StepScore> out;
  for (const std::string& f : kinema::eval::list_recordings(dir)) {
    kinema::log::LabelledLogReader reader;
    if (!reader.open_memory(in_memory_copy(f, opt), f)) {
      ADD_FAILURE() << f << ": " << reader.error();
      continue;
    }
    if (!opt.gyro_and_mag) {
      EXPECT_FALSE(reader.has_gyro()) << f;
    }
    kinema::eval::StepRun run = kinema::eval::run_steps(reader, kinema::MotionEngineSettings{});
    EXPECT_TRUE(run.ok) << f << ": " << run.error;
    out.push_back(kinema::eval::score_steps(std::move(run)));
  }
  return out;
}

/// Point samples at 12.5 Hz, no anti-alias filter (CopyOptions::point_rate_hz):
/// a heel strike's impact (~40 ms at 4 g in the Oxford back pockets) is caught
/// by one sample of 80 ms or missed, so each step's lobe carries it or not,
/// and its broadband energy folds into the step band (docs/notes/steps.md,
/// steps17 round). `--rate 12.5` filters first, as a device with a digital
/// low-pass delivers (kRateFloors). Floors in brackets as above.
constexpr double kPointRateHz = 12.5;
/// Oxford mean / median / worst position / F1 [0.9837 / 0.9892 / swinging_arm
/// 0.9279 / 0.9697 with each axis read at the lowest full scale (2 g); 0.9704
/// / 0.9888 / back_pocket 0.8770 / 0.9621 before; with the anti-alias filter
/// 0.9862 / 0.9925 / swinging_arm 0.9280 / 0.9792].
constexpr double kMinPointMeanAccuracy = 0.982;
constexpr double kMinPointMedianAccuracy = 0.988;
constexpr double kMinPointPositionAccuracy = 0.926;
constexpr double kMinPointStepF1 = 0.968;
/// BROAD with its gyroscope, most steps [6: one walk in trial 16, a fast
/// vertical translation: five even lobes of 10-29 m/s^2, the vertical
/// dominant and the tilt steady, pass the full gate; the native and filtered
/// runs hold a sixth, low lobe there that fails the height ratio. A bound on
/// the valleys at free fall took it (steps17) but was dropped: the 3 Hz
/// low-pass of a vertical acceleration that never goes below -g dips to
/// -1.1 g on a runner's flight phase, and a thigh pocket reached -1.11 g in
/// spsw]. Not raised for that one walk.
constexpr int64_t kMaxBroadPointFalseSteps = 6;
/// The same with the accelerometer alone [354 in 10 trials: the +-2 g
/// reading costs 47 (307 before; trial 21, fast combined, 0 -> 22, 16 and 30
/// +11 and +14: hand motion past 2 g reads smaller and more even); 418
/// native, kMaxBroadAccelOnlyFalseSteps]. A false walk's 5 steps.
constexpr int64_t kMaxBroadPointAccelOnlyFalseSteps = 359;
static_assert(kMinPointMeanAccuracy >= kOxfordMeanAccuracy, "floor looser than the Oxford algorithm");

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

/// `check` on the summary of `dir` resampled to each of kRateFloors' rates;
/// skips when the data is absent.
template <typename Check>
void at_each_rate(const std::string& dir, const Check& check) {
  for (const RateFloors& r : kRateFloors) {
    SCOPED_TRACE(testing::Message() << "--rate " << r.rate_hz);
    const auto scores = score_dir(dir, r.rate_hz);
    if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
    check(kinema::eval::summarise_steps(scores));
  }
}

/// [0 at each rate; before the steps16 lever bound (the fused attitude's
/// leak per rad/s added) and cap, 19 at 12.5 Hz (trials 32 and 36) and 6 / 3
/// at 50 / 500 Hz (trial 16, a fast translation) through the steps14 long
/// lever; 5 in one trial at 50 Hz before the steps13 peak parabola.]
TEST(BroadSteps, FalseStepsCeilingAtOtherDevicesRates) {
  at_each_rate(KINEMA_DATA_DIR "/broad", [](const kinema::eval::StepSummary& s) {
    EXPECT_LE(s.false_steps, kMaxBroadFalseSteps);
  });
}

TEST(BroadSteps, FalseStepsCeilingWithTheAccelerometerAlone) {
  const std::string dir = KINEMA_DATA_DIR "/broad";
  const auto scores = score_copies(dir, CopyOptions{});
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_EQ(s.files, 17);
  EXPECT_LE(s.false_steps, kMaxBroadAccelOnlyFalseSteps);
}

TEST(OxfordSteps, FloorsForPointSamplesWithoutALowPass) {
  CopyOptions point;
  point.point_rate_hz = kPointRateHz;
  const auto scores = score_copies(kOxfordDir, point);
  expect_oxford_scores(scores, kMinPointMeanAccuracy, kMinPointMedianAccuracy, kMinPointPositionAccuracy,
                       kMinPointStepF1);
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  std::printf("oxford point samples at %.1f Hz: mean %.4f median %.4f worst position %.4f F1 %.4f\n", kPointRateHz,
              s.mean_accuracy, s.median_accuracy, s.worst_position_accuracy, s.f1);
}

TEST(BroadSteps, FalseStepsCeilingForPointSamplesWithoutALowPass) {
  const std::string dir = KINEMA_DATA_DIR "/broad";
  CopyOptions point;
  point.gyro_and_mag = true;
  point.point_rate_hz = kPointRateHz;
  const auto scores = score_copies(dir, point);
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_EQ(s.files, 17);
  EXPECT_EQ(s.files_without_truth, s.files);
  EXPECT_LE(s.false_steps, kMaxBroadPointFalseSteps);
  std::printf("broad point samples at %.1f Hz: %lld false steps\n", kPointRateHz,
              static_cast<long long>(s.false_steps));
}

TEST(BroadSteps, FalseStepsCeilingForPointSamplesWithTheAccelerometerAlone) {
  const std::string dir = KINEMA_DATA_DIR "/broad";
  CopyOptions point;
  point.point_rate_hz = kPointRateHz;
  const auto scores = score_copies(dir, point);
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_EQ(s.files, 17);
  EXPECT_LE(s.false_steps, kMaxBroadPointAccelOnlyFalseSteps);
  std::printf("broad point samples at %.1f Hz, accelerometer alone: %lld false steps\n", kPointRateHz,
              static_cast<long long>(s.false_steps));
}

TEST(WiimoteSteps, FewFilesWithAnyStep) {
  const std::string dir = KINEMA_DATA_DIR "/wiimote-gestures";
  const auto scores = score_dir(dir);
  if (scores.empty()) GTEST_SKIP() << "no recordings in " << dir;
  const kinema::eval::StepSummary s = kinema::eval::summarise_steps(scores);
  EXPECT_LE(static_cast<double>(s.files_with_false_steps), kMaxWiimoteFilesWithSteps * s.files);
}

/// [0 of 378 at each rate.]
TEST(WiimoteSteps, FewFilesWithAnyStepAtOtherDevicesRates) {
  at_each_rate(KINEMA_DATA_DIR "/wiimote-gestures", [](const kinema::eval::StepSummary& s) {
    EXPECT_LE(static_cast<double>(s.files_with_false_steps), kMaxWiimoteFilesWithSteps * s.files);
  });
}

}  // namespace
