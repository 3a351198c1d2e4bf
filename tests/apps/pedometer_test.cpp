// `kinema pedometer` as a user runs it: the built binary through the shell
// on a simulated walk (kinema simulate walk_pocket: exactly 90 steps).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
constexpr int kExitOk = 0, kExitBadInput = 1, kExitUsage = 2;
constexpr int kTrueSteps = 90;  ///< walk_pocket's scripted steps
constexpr int kCountTolerance = 3;

struct ShellRun {
  int code = -1;
  std::string out;
};

ShellRun sh(const std::string& cmd) {
  ShellRun r;
  std::FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class Pedometer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("kinema_pedometer_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    // The walk as an accelerometer-only phone would log it: the gyroscope
    // cells are emptied (with the fused vertical signal the simulated pocket
    // walk is a known gap, see tests/drivers/step_detector_sim_test.cpp).
    const std::string full = (dir_ / "walk_full.csv").string();
    log_ = (dir_ / "walk.csv").string();
    ASSERT_EQ(sh(std::string(KINEMA_BINARY) + " simulate walk_pocket --no-mag --out " + full).code, kExitOk);
    ASSERT_EQ(sh("awk -F, -v OFS=, '/^#/ {print; next} !h {for (i = 1; i <= NF; ++i) if ($i ~ /^g[xyz]$/) g[i] = 1;"
                 " h = 1; print; next} {for (i in g) $i = \"\"; print}' " + full + " > " + log_).code, kExitOk);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string bin() { return KINEMA_BINARY; }
  static fs::path dir_;
  static std::string log_;
};
fs::path Pedometer::dir_;
std::string Pedometer::log_;

int json_int(const std::string& text, const std::string& key) {
  const size_t at = text.find("\"" + key + "\":");
  return at == std::string::npos ? -1 : std::atoi(text.c_str() + at + key.size() + 3);
}

TEST_F(Pedometer, PlainLinesAndSummaryWhenNotATerminal) {
  const ShellRun r = sh(bin() + " pedometer --fast " + log_);
  ASSERT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("step "), std::string::npos);
  EXPECT_EQ(r.out.find("\033["), std::string::npos) << "terminal codes in a pipe";
  const size_t at = r.out.find("summary: ");
  ASSERT_NE(at, std::string::npos);
  const int steps = std::atoi(r.out.c_str() + at + 9);
  EXPECT_NEAR(steps, kTrueSteps, kCountTolerance);
  EXPECT_NE(r.out.find("truth: 90 steps"), std::string::npos);
}

TEST_F(Pedometer, JsonSummaryAndHeight) {
  const ShellRun a = sh(bin() + " pedometer --fast --json " + log_);
  ASSERT_EQ(a.code, kExitOk);
  EXPECT_EQ(a.out.find("step "), std::string::npos);
  EXPECT_NE(a.out.find("\"class\":\"SUMMARY\""), std::string::npos);
  EXPECT_NEAR(json_int(a.out, "steps"), kTrueSteps, kCountTolerance);
  EXPECT_EQ(json_int(a.out, "true_steps"), kTrueSteps);
  const ShellRun tall = sh(bin() + " pedometer --fast --json --height-m 2.0 " + log_);
  ASSERT_EQ(tall.code, kExitOk);
  EXPECT_GT(json_int(tall.out, "distance_m"), json_int(a.out, "distance_m"));
}

TEST_F(Pedometer, SpeedReplaysFasterThanRealTime) {
  // 60 s of recording at 50x is paced to about 1.2 s. The bounds are what
  // load cannot move: a replay that does not pace at all ends well inside
  // 1 s, and one that ignores --speed takes the recording's 60 s (a loaded
  // machine stretches the 1.2 s by its sleeps' overshoot, 27 s seen at a
  // load of 9, so no tighter bound is a test of kinema).
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(sh(bin() + " pedometer --speed 50 --json " + log_).code, kExitOk);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(s, 1.0);
  EXPECT_LT(s, 60.0);
}

TEST_F(Pedometer, PlotIsAPng) {
  const std::string png = (dir_ / "run.png").string();
  ASSERT_EQ(sh(bin() + " pedometer --fast --plot " + png + " " + log_).code, kExitOk);
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST_F(Pedometer, UsageAndInputErrors) {
  EXPECT_EQ(sh(bin() + " pedometer --speed 0 " + log_).code, kExitUsage);
  EXPECT_EQ(sh(bin() + " pedometer --speed 2 --fast " + log_).code, kExitUsage);
  EXPECT_EQ(sh(bin() + " pedometer --height-m 5 " + log_).code, kExitUsage);
  EXPECT_EQ(sh(bin() + " pedometer --bogus " + log_).code, kExitUsage);
  EXPECT_EQ(sh(bin() + " pedometer --fast " + (dir_ / "missing.csv").string()).code, kExitBadInput);
  EXPECT_EQ(sh(bin() + " pedometer --help").code, kExitOk);
}

TEST_F(Pedometer, ShowsTheCurrentActivityOfTheDefaultModelOrAnother) {
  // Issue 10: the display carries the current activity when a model gives
  // one. Without a terminal that is a line per ACTIVITY event, the first
  // dated to the recording's first sample; --json counts them and names the
  // last. The labels are the model's own: spsw-phone's by default, HAPT's
  // with --model models/hapt-waist.kam.
  const auto activity_lines = [](const std::string& out) {
    std::vector<std::string> labels;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("activity ", 0) == 0) labels.push_back(line.substr(9, line.find(' ', 9) - 9));
    }
    return labels;
  };
  const ShellRun plain = sh(bin() + " pedometer --fast " + log_);
  ASSERT_EQ(plain.code, kExitOk);
  const std::vector<std::string> phone = activity_lines(plain.out);
  ASSERT_FALSE(phone.empty()) << plain.out;
  EXPECT_NE(plain.out.find("activity " + phone[0] + " t=0.000 "), std::string::npos) << plain.out;
  for (const std::string& label : phone) {
    EXPECT_TRUE(label == "seated" || label == "standing_up" || label == "walking" || label == "turning" ||
                label == "sitting_down")
        << label;
  }
  const ShellRun json = sh(bin() + " pedometer --fast --json " + log_);
  ASSERT_EQ(json.code, kExitOk);
  EXPECT_EQ(json_int(json.out, "activity_events"), static_cast<int>(phone.size())) << json.out;
  EXPECT_NE(json.out.find("\"activity\":\"" + phone.back() + "\""), std::string::npos) << json.out;

  const std::string hapt = std::string(KINEMA_SOURCE_DIR) + "/models/hapt-waist.kam";
  const ShellRun waist = sh(bin() + " pedometer --fast --model " + hapt + " " + log_);
  ASSERT_EQ(waist.code, kExitOk);
  const std::vector<std::string> labels = activity_lines(waist.out);
  ASSERT_FALSE(labels.empty()) << waist.out;
  for (const std::string& label : labels) {
    EXPECT_TRUE(label == "walking" || label == "walking_upstairs" || label == "walking_downstairs" ||
                label == "sitting" || label == "standing" || label == "lying")
        << label;
  }
  EXPECT_EQ(sh(bin() + " pedometer --fast --model " + (dir_ / "missing.kam").string() + " " + log_).code,
            kExitBadInput);
}

TEST_F(Pedometer, TakesOnlyTheSettingsOfWhatItShows) {
  // It shows no gestures or floors and reports the activity on changes only:
  // those detectors' options are unknown here, as any other would be.
  for (const std::string opt : {"--gesture-sensitivity 2", "--floor-height 4", "--activity-every 5"}) {
    EXPECT_EQ(sh(bin() + " pedometer --fast " + opt + " " + log_).code, kExitUsage) << opt;
  }
  const ShellRun help = sh(bin() + " pedometer --help");
  EXPECT_NE(help.out.find("--height-m H"), std::string::npos);
  EXPECT_EQ(help.out.find("--gesture-sensitivity"), std::string::npos);
  EXPECT_EQ(help.out.find("--floor-height"), std::string::npos);
}

/// `cmd` with its stderr in the output too.
ShellRun sh_both(const std::string& cmd) { return sh("(" + cmd + " 2>&1)"); }

TEST_F(Pedometer, ATruncatedRecordingStillGetsItsSummaryThenExitsOne) {
  // A .csv.gz cut at 60 %: the steps read before the cut are counted and
  // summarised (text and --json), then the error names file and line. The
  // truth's 90 steps are the whole walk's, so no accuracy is claimed.
  const std::string gz = (dir_ / "walk.csv.gz").string(), cut = (dir_ / "cut.csv.gz").string();
  ASSERT_EQ(sh("gzip -c " + log_ + " > " + gz + " && head -c $(( $(wc -c < " + gz + ") * 6 / 10 )) " + gz +
               " > " + cut).code, kExitOk);
  const ShellRun text = sh_both(bin() + " pedometer --fast " + cut);
  EXPECT_EQ(text.code, kExitBadInput) << text.out;
  const size_t at = text.out.find("summary: ");
  ASSERT_NE(at, std::string::npos) << text.out;
  const int steps = std::atoi(text.out.c_str() + at + 9);
  EXPECT_GT(steps, kTrueSteps / 4) << text.out;
  EXPECT_LT(steps, kTrueSteps) << text.out;
  EXPECT_EQ(text.out.find("truth: "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("cut.csv.gz:"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("truncated gzip data"), std::string::npos) << text.out;
  const ShellRun json = sh(bin() + " pedometer --fast --json " + cut);
  EXPECT_EQ(json.code, kExitBadInput);
  EXPECT_EQ(json_int(json.out, "steps"), steps) << json.out;
  EXPECT_EQ(json_int(json.out, "true_steps"), -1) << json.out;
}

TEST_F(Pedometer, APlotNameWithNoImageFormatIsAUsageErrorBeforeTheRun) {
  // OpenCV picks the format by the extension; without one (or with an
  // unknown one) imwrite throws. That is found before the replay, not after
  // a real-time run of the whole recording (this one is not --fast).
  for (const std::string& name : {std::string("plot"), std::string("plot.pngx"), dir_.string()}) {
    const ShellRun r = sh_both(bin() + " pedometer --plot " + name + " " + log_);
    EXPECT_EQ(r.code, kExitUsage) << name << ": " << r.out;
    EXPECT_NE(r.out.find("--plot " + name + ": no image format"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("summary: "), std::string::npos) << r.out;
  }
  // A writable name that cannot be created fails at the end, naming it.
  const ShellRun r = sh_both(bin() + " pedometer --fast --plot /proc/kinema.png " + log_);
  EXPECT_EQ(r.code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("cannot write /proc/kinema.png"), std::string::npos) << r.out;
}

}  // namespace
