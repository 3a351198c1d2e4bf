// Vertical motion on ../shared/data/stairs-lift, scored by `kinema eval
// vertical` (the figures of ../shared/tools/score_vertical.py), against
// regression floors. Skips when the data is absent.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

// --- Regression floors ------------------------------------------------------
// Just past the figures measured when they were set (in brackets).
/// Segments found with direction and via [5 of 5] (goal: all).
constexpr int kMinSegmentsFound = 5;
/// False alarms in the session [0] (goal 0).
constexpr int kMaxFalseAlarms = 0;
/// Mean |altitude change error| over the segments, m [0.22] (goal <= 0.3;
/// 0.20 before the readings' stop was kept to a still body, which halved
/// the 1 Hz simulated errors; README, "Gestures and vertical motion").
constexpr double kMaxAltitudeErrorM = 0.23;

const std::string kDir = KINEMA_DATA_DIR "/stairs-lift";

double number_after(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1.0;
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

TEST(VerticalEval, FloorsOnStairsLift) {
  struct stat st {};
  if (stat(kDir.c_str(), &st) != 0) GTEST_SKIP() << "no " << kDir;
  const std::string out = ::testing::TempDir() + "vertical_eval.json";
  const std::string cmd = std::string(KINEMA_BINARY) + " eval vertical --json " + out + " " + kDir + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string json = ss.str();
  const size_t summary = json.find("\"summary\":");
  ASSERT_NE(summary, std::string::npos);
  const std::string s = json.substr(summary);
  EXPECT_EQ(number_after(s, "segments"), 5.0);
  EXPECT_GE(number_after(s, "found"), kMinSegmentsFound);
  const double fa = number_after(s, "false_alarms");
  EXPECT_GE(fa, 0.0);
  EXPECT_LE(fa, kMaxFalseAlarms);
  const double err = number_after(s, "altitude_abs_err_m_mean");
  EXPECT_GE(err, 0.0);
  EXPECT_LE(err, kMaxAltitudeErrorM);
}

}  // namespace
