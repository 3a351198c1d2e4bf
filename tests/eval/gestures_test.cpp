// Gestures on ../shared/data/wiimote-gestures and the Oxford walks, scored by
// `kinema eval gestures` (the figures of ../shared/tools/score_gestures.py),
// against regression floors. Skips when the data is absent.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

// --- Regression floors ------------------------------------------------------
// Just past the figures measured when they were set (in brackets). Tighten
// them as the detector improves; the goals are in the comments.
/// % of shake files with a shake [98.1] (goal >= 98).
constexpr double kMinShakeInShakeFilesPct = 98.0;
/// % of the other files with a shake [0.6] (goal <= 2).
constexpr double kMaxShakeInOtherFilesPct = 1.5;
/// Worst single move: % of files whose first flick has the class's direction [92.1] (goal >= 95).
/// Was 90.0 [90.6]: the high-pass's median start finds move_away-z0930 (93.8).
constexpr double kMinWorstMovePct = 92.0;
/// % of pick_up files with a flick [6.1] (goal <= 10). Was 19.0 [18.4]:
/// flick_outer_lobe_fraction takes the five pick-ups whose lobes reverse the
/// velocity twice (lobes both before the push and after the brake); then 9.0
/// [8.2]: the high-pass's median start takes pick_up-z0316. One file more
/// is 8.2.
constexpr double kMaxPickUpFlickPct = 7.0;
/// % of circle files with a flick [10.3] (goal <= 10).
constexpr double kMaxCircleFlickPct = 11.0;
/// False gestures per 10 minutes of Oxford walking [0.16] (goal <= 1). Was
/// 0.9 [0.71]: flick_min_velocity_over_background_s takes 7 of the 9; one
/// more is 0.24.
constexpr double kMaxWalkFalsePer10Min = 0.2;

const std::string kGestures = KINEMA_DATA_DIR "/wiimote-gestures";
const std::string kWalks = KINEMA_DATA_DIR "/oxford-steps";

bool is_dir(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

/// The number after "key": at or after `from` in `json`.
double number_after(const std::string& json, const std::string& key, size_t from = 0) {
  const size_t at = json.find("\"" + key + "\":", from);
  if (at == std::string::npos) return -1.0;
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

TEST(GesturesEval, FloorsOnWiimoteAndOxford) {
  if (!is_dir(kGestures) || !is_dir(kWalks)) GTEST_SKIP() << "no " << kGestures << " or " << kWalks;
  const std::string out = ::testing::TempDir() + "gestures_eval.json";
  const std::string cmd = std::string(KINEMA_BINARY) + " eval gestures --walk " + kWalks + " --json " + out +
                          " " + kGestures + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string json = ss.str();
  EXPECT_GE(number_after(json, "shake_files_with_shake_pct"), kMinShakeInShakeFilesPct);
  EXPECT_LE(number_after(json, "other_files_with_shake_pct"), kMaxShakeInOtherFilesPct);
  EXPECT_NE(json.find("\"majority_directions_distinct\":true"), std::string::npos);
  for (const char* move : {"move_right", "move_left", "move_up", "move_down", "move_toward_screen",
                           "move_away_from_screen"}) {
    const size_t at = json.find(std::string("\"") + move + "\":");
    ASSERT_NE(at, std::string::npos) << move;
    EXPECT_GE(number_after(json, "first_flick_is_majority_pct", at), kMinWorstMovePct) << move;
  }
  EXPECT_LE(number_after(json, "pick_up_files_with_flick_pct"), kMaxPickUpFlickPct);
  EXPECT_LE(number_after(json, "circle_files_with_flick_pct"), kMaxCircleFlickPct);
  const double walk = number_after(json, "false_per_10min");
  EXPECT_GE(walk, 0.0);
  EXPECT_LE(walk, kMaxWalkFalsePer10Min);
}

}  // namespace
