// BROAD attitude benchmark (../shared/data/broad): the default pipeline over
// every recording, scored as `kinema eval attitude` scores it, against
// regression floors. Skips when the data is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "apps/kinema/attitude_score.hpp"

namespace {

// --- Regression floors, RMS degrees ------------------------------------------
// Each is about 3 % above the figure measured when it was set (in brackets),
// so that a real regression fails and float noise does not. Update this block
// when the filter improves; tighten, never loosen past kTotalCeilingDeg.
/// 9-axis (with magnetometer), mean over all trials: total [1.745].
constexpr double kMax9dMeanTotalDeg = 1.80;
/// 9-axis, mean over all trials: inclination [0.572].
constexpr double kMax9dMeanInclinationDeg = 0.59;
/// 9-axis, mean over the undisturbed trials: total [1.562].
constexpr double kMax9dUndisturbedTotalDeg = 1.62;
/// 9-axis, mean over the magnetically/mechanically disturbed trials: total [2.005].
constexpr double kMax9dDisturbedTotalDeg = 2.07;
/// 6-axis (no magnetometer; heading drifts freely, so only inclination is
/// scored), mean over all trials: inclination [0.572].
constexpr double kMax6dMeanInclinationDeg = 0.59;
/// No total-error floor may be looser than this, whatever the filter does.
constexpr double kTotalCeilingDeg = 4.63;
static_assert(kMax9dMeanTotalDeg <= kTotalCeilingDeg, "floor looser than the ceiling");
static_assert(kMax9dUndisturbedTotalDeg <= kTotalCeilingDeg, "floor looser than the ceiling");
static_assert(kMax9dDisturbedTotalDeg <= kTotalCeilingDeg, "floor looser than the ceiling");

const std::string kBroadDir = KINEMA_DATA_DIR "/broad";
/// BROAD's `# group:` values.
const std::string kUndisturbed = "undisturbed", kDisturbed = "disturbed", kAll = "all";

struct Evaluation {
  std::vector<kinema::eval::TrialScore> trials;
  std::vector<kinema::eval::GroupMean> means;
  const kinema::eval::GroupMean* group(const std::string& name) const {
    for (const auto& g : means) {
      if (g.group == name && g.trials > 0) return &g;
    }
    return nullptr;
  }
};

/// Scores every recording; each must be scorable (BROAD always has truth).
Evaluation evaluate(const std::vector<std::string>& files, bool use_magnetometer) {
  kinema::PipelineSettings settings;
  settings.attitude.use_magnetometer = use_magnetometer;
  Evaluation ev;
  for (const std::string& f : files) {
    kinema::eval::TrialScore s = kinema::eval::score_attitude_file(f, settings);
    EXPECT_TRUE(s.ok) << f << ": " << s.error;
    if (s.ok) ev.trials.push_back(std::move(s));
  }
  ev.means = kinema::eval::group_means(ev.trials);
  return ev;
}

/// Prints a mean (stdout) and records it as a test property, e.g. "9d_all_total".
void report(const std::string& mode, const kinema::eval::GroupMean& g) {
  std::printf("BROAD %s %-11s (%2d trials): total %.3f  heading %.3f  inclination %.3f deg RMS\n",
              mode.c_str(), g.group.c_str(), g.trials, g.total_deg, g.heading_deg, g.inclination_deg);
  char value[32];
  const std::pair<const char*, double> figures[] = {
      {"total", g.total_deg}, {"heading", g.heading_deg}, {"inclination", g.inclination_deg}};
  for (const auto& [metric, deg] : figures) {
    std::snprintf(value, sizeof value, "%.3f", deg);
    ::testing::Test::RecordProperty(mode + "_" + g.group + "_" + metric, value);
  }
}

class BroadAttitude : public ::testing::Test {
 protected:
  void SetUp() override {
    files_ = kinema::eval::list_recordings(kBroadDir);
    if (files_.empty()) GTEST_SKIP() << "no BROAD recordings in " << kBroadDir;
  }
  std::vector<std::string> files_;
};

TEST_F(BroadAttitude, NineAxisMeetsFloors) {
  const Evaluation ev = evaluate(files_, /*use_magnetometer=*/true);
  ASSERT_EQ(ev.trials.size(), files_.size());
  const auto* all = ev.group(kAll);
  const auto* undisturbed = ev.group(kUndisturbed);
  const auto* disturbed = ev.group(kDisturbed);
  ASSERT_NE(all, nullptr);
  ASSERT_NE(undisturbed, nullptr) << "no '# group: " << kUndisturbed << "' recordings";
  ASSERT_NE(disturbed, nullptr) << "no '# group: " << kDisturbed << "' recordings";
  EXPECT_EQ(undisturbed->trials + disturbed->trials, all->trials);
  for (const auto* g : {all, undisturbed, disturbed}) report("9d", *g);

  EXPECT_LE(all->total_deg, kMax9dMeanTotalDeg);
  EXPECT_LE(all->inclination_deg, kMax9dMeanInclinationDeg);
  EXPECT_LE(undisturbed->total_deg, kMax9dUndisturbedTotalDeg);
  EXPECT_LE(disturbed->total_deg, kMax9dDisturbedTotalDeg);
}

TEST_F(BroadAttitude, SixAxisInclinationMeetsFloor) {
  const Evaluation ev = evaluate(files_, /*use_magnetometer=*/false);
  ASSERT_EQ(ev.trials.size(), files_.size());
  const auto* all = ev.group(kAll);
  ASSERT_NE(all, nullptr);
  for (const auto& g : ev.means) {
    if (g.trials > 0) report("6d", g);
  }
  EXPECT_LE(all->inclination_deg, kMax6dMeanInclinationDeg);
}

}  // namespace
