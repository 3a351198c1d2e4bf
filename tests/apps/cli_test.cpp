// The kinema CLI as a user sees it: the built binary is run through the shell
// with its stdout, stderr and exit status captured, on simulated logs and on
// hand-written malformed ones, in a fresh temporary directory per test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Exit statuses of the CLI contract (apps/kinema/commands.hpp).
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;

constexpr int kEventProtocol = 1;
const std::string kAttitudeHeader = "t,qw,qx,qy,qz,gravx,gravy,gravz,linx,liny,linz,azimuth,pitch,roll";

/// Standard gravity; the still scenario lies flat, screen up, so the reaction
/// to gravity reads +g on device z.
constexpr double kGravityMps2 = 9.80665;
/// Allowed gravity error of the flat device, m/s^2: about 1 deg of tilt, well
/// above the simulated accelerometer bias and misalignment.
constexpr double kGravityTolMps2 = 0.2;
/// Quaternions are printed with 7 decimals; their norm may be off by a few of those.
constexpr double kUnitNormTol = 1e-5;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  // getline drops a trailing empty cell ("a,b," has three cells).
  if (!text.empty() && text.back() == sep && sep != '\n') parts.emplace_back();
  return parts;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// ---------------------------------------------------------------------------
// A minimal look into the flat JSON objects of `kinema events`.

/// True for one JSON object on one line that names its class.
bool looks_like_event(const std::string& line) {
  return line.size() >= 2 && line.front() == '{' && line.back() == '}' &&
         line.find("\"class\":\"") != std::string::npos;
}

/// The raw text of a scalar field ("REST" for a string, "1.5" for a number);
/// empty when absent. Nested arrays are not needed by these tests.
std::string field(const std::string& line, const std::string& key) {
  const std::string pattern = "\"" + key + "\":";
  const size_t at = line.find(pattern);
  if (at == std::string::npos) return "";
  size_t begin = at + pattern.size();
  if (line[begin] == '"') {
    ++begin;
    return line.substr(begin, line.find('"', begin) - begin);
  }
  return line.substr(begin, line.find_first_of(",}", begin) - begin);
}

double number(const std::string& line, const std::string& key) {
  const std::string text = field(line, key);
  return text.empty() ? std::nan("") : std::strtod(text.c_str(), nullptr);
}

// ---------------------------------------------------------------------------
// A labelled log as the tests need it: header and rows split into cells.

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
  /// Rows whose cell in `name` is filled (IMU rows for "ax", barometer rows for "p").
  size_t rows_with(const std::string& name) const {
    const int c = column(name);
    size_t n = 0;
    for (const auto& r : rows) n += (c >= 0 && !r[static_cast<size_t>(c)].empty()) ? 1 : 0;
    return n;
  }
};

/// Parses CSV text, skipping '#' metadata lines before the header.
Table parse_csv(const std::string& text) {
  Table t;
  for (const std::string& line : split(text, '\n')) {
    if (t.header.empty()) {
      if (!line.empty() && line[0] != '#') t.header = split(line, ',');
      continue;
    }
    if (!line.empty()) t.rows.push_back(split(line, ','));
  }
  return t;
}

// ---------------------------------------------------------------------------

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("kinema_cli_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept for a look when a test failed
  }

  fs::path path(const std::string& name) const { return dir_ / name; }

  /// Runs `kinema ARGS` through the shell (ARGS may redirect stdin) and
  /// captures stdout, stderr and the exit status.
  RunResult run(const std::string& args) const { return run_to(args, path(".stdout").string()); }

  /// run() with stdout going to `out_file` (/dev/full); RunResult::out is
  /// what it holds then (nothing when it is no regular file).
  RunResult run_to(const std::string& args, const std::string& out_file) const {
    const fs::path out = out_file, err = path(".stderr");
    const std::string cmd = std::string("'") + KINEMA_BINARY + "' " + args + " >" + quoted(out) +
                            " 2>" + quoted(err);
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (fs::is_regular_file(out)) r.out = read_text(out);
    r.err = read_text(err);
    return r;
  }

  /// Writes a simulated log; the test fails when the simulator does.
  fs::path simulate(const std::string& scenario, const std::string& file_name) const {
    const fs::path p = path(file_name);
    const RunResult r = run("simulate " + scenario + " --out " + quoted(p));
    EXPECT_EQ(r.exit_code, kExitOk) << r.err;
    return p;
  }

  /// Checks the stream invariants of `kinema events` output and returns its
  /// lines: VERSION first, END last, every line an object, t_emit never
  /// going back.
  static std::vector<std::string> check_event_stream(const std::string& out) {
    const std::vector<std::string> lines = split(out, '\n');
    EXPECT_GE(lines.size(), 2u) << out;
    if (lines.size() < 2) return lines;
    EXPECT_EQ(lines.front(), std::string("{\"class\":\"VERSION\",\"release\":\"") + KINEMA_VERSION +
                                 "\",\"proto\":" + std::to_string(kEventProtocol) + "}");
    EXPECT_EQ(field(lines.back(), "class"), "END") << lines.back();
    double previous_t_emit_s = -INFINITY;
    for (size_t i = 1; i < lines.size(); ++i) {
      const std::string& line = lines[i];
      EXPECT_TRUE(looks_like_event(line)) << "line " << i + 1 << ": " << line;
      const double t_s = number(line, "t"), t_emit_s = number(line, "t_emit");
      EXPECT_FALSE(std::isnan(t_s)) << line;
      EXPECT_FALSE(std::isnan(t_emit_s)) << line;
      EXPECT_LE(t_s, t_emit_s) << "an event cannot be emitted before it happened: " << line;
      EXPECT_GE(t_emit_s, previous_t_emit_s) << line;
      previous_t_emit_s = t_emit_s;
    }
    return lines;
  }

  static std::vector<std::string> classes(const std::vector<std::string>& lines) {
    std::vector<std::string> out;
    for (const std::string& l : lines) out.push_back(field(l, "class"));
    return out;
  }

  static size_t count(const std::vector<std::string>& v, const std::string& what) {
    return static_cast<size_t>(std::count(v.begin(), v.end(), what));
  }

  fs::path dir_;
};

// --- usage ------------------------------------------------------------------

TEST_F(CliTest, HelpExitsZeroWithUsage) {
  const RunResult top = run("--help");
  EXPECT_EQ(top.exit_code, kExitOk);
  EXPECT_NE(top.out.find("usage: kinema COMMAND"), std::string::npos) << top.out;
  for (const std::string cmd : {"events", "attitude", "simulate", "eval"}) {
    const RunResult r = run(cmd + " --help");
    EXPECT_EQ(r.exit_code, kExitOk) << cmd << ": " << r.err;
    EXPECT_NE(r.out.find("usage: kinema " + cmd), std::string::npos) << cmd << ": " << r.out;
  }
}

TEST_F(CliTest, EachEvaluationAnswersItsOwnHelp) {
  // `kinema eval KIND --help` describes KIND, not the overview or another kind.
  for (const std::string cmd : {"eval attitude", "eval steps", "eval gestures", "eval vertical",
                                "eval activity", "train activity"}) {
    const RunResult r = run(cmd + " --help");
    EXPECT_EQ(r.exit_code, kExitOk) << cmd << ": " << r.err;
    EXPECT_EQ(r.out.rfind("usage: kinema " + cmd + " ", 0), 0u) << cmd << ": " << r.out;
  }
}

TEST_F(CliTest, ABadNumberIsAUsageErrorNamingTheOptionAndItsRange) {
  const fs::path log = simulate("still", "still.csv");
  const struct {
    std::string args, says;
  } cases[] = {
      {"eval activity " + quoted(dir_) + " --model m.kam --settle abc", "--settle needs a number from 0 to 60 s, not 'abc'"},
      {"eval activity " + quoted(dir_) + " --model m.kam --confirm 2.5", "--confirm needs a whole number from 1 to 255"},
      {"eval activity " + quoted(dir_) + " --model m.kam --smooth 9", "--smooth needs a whole number from 1 to 8"},
      {"events --floor-height 3x " + quoted(log), "--floor-height needs a number from 2 to 10 m, not '3x'"},
      {"train activity " + quoted(dir_) + " --out m.kam --folds x", "--folds needs a whole number from 2 to 100, not 'x'"},
      {"train activity " + quoted(dir_) + " --out m.kam --settle -1", "--settle needs a number from 0 to 60 s, not '-1'"},
      {"train activity " + quoted(dir_) + " --out m.kam --evidence 0.25,y", "--evidence: 'y' is neither off nor"},
  };
  for (const auto& c : cases) {
    const RunResult r = run(c.args);
    EXPECT_EQ(r.exit_code, kExitUsage) << "kinema " << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << "kinema " << c.args << "\n" << r.err;
  }
}

TEST_F(CliTest, AnOptionIsGivenOnceWithADecimalValue) {
  // strtod took " 25", "0x10" (16 Hz) and "0x1p4"; an empty `--json=` wrote
  // no file and said nothing; a repeated option read as "unknown".
  const fs::path log = simulate("still", "still.csv");
  const std::string dir = quoted(dir_);
  const struct {
    std::string args, says;
  } cases[] = {
      {"eval steps --rate 0x10 " + dir, "--rate needs a number from 12.5 to 500 Hz, not '0x10'"},
      {"eval steps --rate 0x1p5 " + dir, "not '0x1p5'"},
      {"eval steps --rate ' 25' " + dir, "not ' 25'"},
      {"eval steps --rate= " + dir, "--rate needs a number from 12.5 to 500 Hz, not ''"},
      {"eval steps " + dir + " --rate", "--rate needs a number from 12.5 to 500 Hz, not ''"},
      {"eval steps --rate 25 --rate 50 " + dir, "option --rate given more than once"},
      {"eval steps --json= " + dir, "option --json needs a value"},
      {"events --6d --6d " + quoted(log), "option --6d given more than once"},
      {"events --height-m=1.6 --height-m=1.7 " + quoted(log), "option --height-m given more than once"},
      {"pedometer --fast --plot= " + quoted(log), "option --plot needs a value"},
      {"simulate still --rate 0x10", "bad value '0x10' for --rate"},
      {"events --duration 5 " + quoted(log), "--baro, --drdy and --duration need --device"},
      {"pedometer --fast --duration 5 " + quoted(log), "--baro, --drdy and --duration need --device"},
  };
  for (const auto& c : cases) {
    const RunResult r = run(c.args);
    EXPECT_EQ(r.exit_code, kExitUsage) << "kinema " << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << "kinema " << c.args << "\n" << r.err;
  }
  // A sign and an exponent are still decimal.
  EXPECT_EQ(run("events --height-m +1.6 --floor-height 3e0 " + quoted(log)).exit_code, kExitOk);
}

TEST_F(CliTest, OutputThatCannotBeWrittenIsAFailure) {
  // A full disk (/dev/full) or a directory as --json FILE: exit 1 with the
  // reason, never exit 0 with the output lost.
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  const fs::path log = simulate("walk_pocket", "walk.csv");
  for (const std::string cmd : {"events", "attitude", "pedometer --fast"}) {
    const RunResult r = run_to(cmd + " " + quoted(log), "/dev/full");
    EXPECT_EQ(r.exit_code, kExitBadInput) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("cannot write stdout"), std::string::npos) << cmd << ": " << r.err;
  }
  const RunResult full = run("eval steps --json /dev/full " + quoted(dir_));
  EXPECT_EQ(full.exit_code, kExitBadInput) << full.err;
  EXPECT_NE(full.err.find("cannot write /dev/full (No space left on device)"), std::string::npos) << full.err;
  EXPECT_NE(full.out.find("accuracy mean"), std::string::npos) << "the table still reaches stdout";
  const RunResult dir = run("eval steps --json " + quoted(dir_) + " " + quoted(dir_));
  EXPECT_EQ(dir.exit_code, kExitBadInput) << dir.err;
  EXPECT_NE(dir.err.find("(Is a directory)"), std::string::npos) << dir.err;
}

TEST_F(CliTest, ADirectoryAsTheFileSaysSo) {
  for (const std::string cmd : {"events", "attitude"}) {
    const RunResult r = run(cmd + " " + quoted(dir_));
    EXPECT_EQ(r.exit_code, kExitBadInput) << cmd;
    EXPECT_NE(r.err.find(dir_.string() + ": read error (Is a directory)"), std::string::npos) << cmd << ": " << r.err;
  }
}

TEST_F(CliTest, BadUsageExitsTwo) {
  const fs::path log = simulate("still", "still.csv");
  for (const std::string& args : {std::string(""), std::string("frobnicate"),
                                 "events --bogus " + quoted(log), "attitude --bogus " + quoted(log),
                                 "events " + quoted(log) + " " + quoted(log),
                                 "attitude " + quoted(log) + " " + quoted(log),
                                 std::string("simulate no_such_scenario"),
                                 std::string("eval nonsense " + quoted(dir_))}) {
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, kExitUsage) << "kinema " << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << "kinema " << args << " should say why";
  }
}

// The MLP's training options are range-checked before any data is read:
// usage errors (exit 2) that name the option and its range.
TEST_F(CliTest, TrainRefusesBadMlpOptions) {
  const std::string base = "train activity " + quoted(dir_) + " --out " + quoted(path("m.kam")) + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--hidden 0", "--hidden 0: each width a whole number 1-128"},
      {"--hidden 129", "--hidden 129: each width a whole number 1-128"},
      {"--hidden 32,x", "--hidden 32,x: each width a whole number 1-128"},
      {"--hidden 32,32,32,32", "--hidden 32,32,32,32: 1-3 hidden layers"},
      {"--mlp-iterations 0", "--mlp-iterations needs a whole number from 1 to 100000, not '0'"},
      {"--mlp-iterations 300x", "--mlp-iterations needs a whole number from 1 to 100000, not '300x'"},
      {"--mlp-method sgd", "--mlp-method sgd: rprop or backprop"},
      {"--mlp-members 0", "--mlp-members needs a whole number from 1 to 8, not '0'"},
      {"--mlp-members 9", "--mlp-members needs a whole number from 1 to 8, not '9'"},
      {"--seed 0", "--seed needs a whole number from 1 to 10000, not '0'"},
      {"--seed 1.5", "--seed needs a whole number from 1 to 10000, not '1.5'"},
      {"--seed 9999 --mlp-members 3", "--seed 9999 with --mlp-members 3: the members' seeds pass 10000"}};
  for (const auto& [bad, why] : cases) {
    const RunResult r = run(base + bad);
    EXPECT_EQ(r.exit_code, kExitUsage) << bad << "\n" << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << bad << ": " << r.err;
  }
  // Valid values pass the check: the run then fails on the data (none here), not on usage.
  const RunResult ok =
      run(base + "--hidden 64,32 --mlp-iterations 1000 --mlp-method backprop --mlp-members 8 --seed 9993");
  EXPECT_EQ(ok.exit_code, kExitBadInput) << ok.err;
  EXPECT_NE(ok.err.find("no recordings"), std::string::npos) << ok.err;
}

TEST_F(CliTest, MissingFileExitsOneNamingIt) {
  const fs::path missing = path("no_such_log.csv");
  for (const std::string cmd : {"events", "attitude"}) {
    const RunResult r = run(cmd + " " + quoted(missing));
    EXPECT_EQ(r.exit_code, kExitBadInput) << cmd;
    EXPECT_NE(r.err.find(missing.string()), std::string::npos) << cmd << ": " << r.err;
  }
}

// --- events -------------------------------------------------------------------

TEST_F(CliTest, SimulateStartCutsAClipMidRide) {
  // The same lift ride, whole and cut 15 s in: the clip starts at t = 0 with
  // the pressure the whole ride had at 15 s, and lasts --duration.
  const fs::path whole = path("lift.csv"), clip = path("lift_clip.csv");
  ASSERT_EQ(run("simulate lift_tall --ideal --out " + quoted(whole)).exit_code, kExitOk);
  const RunResult r = run("simulate lift_tall --ideal --start 15 --duration 10 --out " + quoted(clip));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  const Table a = parse_csv(read_text(whole)), b = parse_csv(read_text(clip));
  const int t = a.column("t"), p = a.column("p");
  ASSERT_GE(t, 0);
  ASSERT_GE(p, 0);
  ASSERT_EQ(b.column("p"), p);
  ASSERT_FALSE(b.rows.empty());
  EXPECT_NEAR(std::stod(b.rows.front()[static_cast<size_t>(t)]), 0.0, 0.02);
  EXPECT_NEAR(std::stod(b.rows.back()[static_cast<size_t>(t)]), 10.0, 0.05);
  auto first_pressure_after = [&](const Table& table, double t0_s) {
    for (const auto& row : table.rows) {
      if (std::stod(row[static_cast<size_t>(t)]) >= t0_s && !row[static_cast<size_t>(p)].empty())
        return std::stod(row[static_cast<size_t>(p)]);
    }
    return 0.0;
  };
  EXPECT_NEAR(first_pressure_after(b, 0.0), first_pressure_after(a, 15.0), 0.01);
  for (const std::string bad : {"--start -1", "--start 1e6", "--start x"}) {
    const RunResult e = run("simulate lift_tall " + bad);
    EXPECT_EQ(e.exit_code, kExitUsage) << bad;
    EXPECT_FALSE(e.err.empty()) << bad;
  }
}

TEST_F(CliTest, EventsOnStillLog) {
  const fs::path log = simulate("still", "still.csv");
  const Table table = parse_csv(read_text(log));
  const RunResult r = run("events " + quoted(log));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  const std::vector<std::string> lines = check_event_stream(r.out);
  ASSERT_FALSE(lines.empty());
  const std::string& end = lines.back();
  // Every row carries an IMU and/or a barometer sample; each one is counted.
  const size_t imu_rows = table.rows_with("ax"), baro_rows = table.rows_with("p");
  ASSERT_GT(imu_rows, 0u);
  EXPECT_EQ(field(end, "imu_samples"), std::to_string(imu_rows)) << end;
  EXPECT_EQ(field(end, "baro_samples"), std::to_string(baro_rows)) << end;
  EXPECT_EQ(field(end, "samples"), std::to_string(imu_rows + baro_rows)) << end;
  EXPECT_EQ(field(end, "skipped"), "0") << end;
  EXPECT_EQ(field(end, "rest"), "true") << end;
  EXPECT_GE(count(classes(lines), "REST"), 1u) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

// Without --model the activity model follows the input's sensors: a log
// without gyroscope columns gets the model trained without one
// (models/spsw-phone-accel.kam), a log with them spsw-phone; the two give
// different events on the same accelerometer-only walk, so the test tells
// which one ran.
TEST_F(CliTest, EventsPickTheDefaultActivityModelByTheInputsGyroscope) {
  const fs::path with_gyro = simulate("walk_pocket --no-mag --baro-rate 0", "walk.csv");
  // The same rows with the gyroscope columns left out.
  const Table table = parse_csv(read_text(with_gyro));
  const int gx = table.column("gx");
  ASSERT_GE(gx, 0);
  std::string text;
  for (const std::string& line : split(read_text(with_gyro), '\n')) {
    if (!line.empty() && line[0] == '#') text += line + "\n";
  }
  const auto row_text = [gx](const std::vector<std::string>& cells) {
    std::string line;
    for (size_t c = 0; c < cells.size(); ++c) {
      if (static_cast<int>(c) >= gx && static_cast<int>(c) < gx + 3) continue;
      line += (line.empty() ? "" : ",") + cells[c];
    }
    return line + "\n";
  };
  text += row_text(table.header);
  for (const auto& row : table.rows) text += row_text(row);
  const fs::path accel_only = path("walk_accel.csv");
  write_text(accel_only, text);
  const std::string models = std::string(KINEMA_SOURCE_DIR) + "/models/";
  const auto activity = [&](const fs::path& log, const std::string& model) {
    const std::string model_arg = model.empty() ? "" : "--model " + quoted(fs::path(models + model)) + " ";
    const RunResult r = run("events --only ACTIVITY " + model_arg + quoted(log));
    EXPECT_EQ(r.exit_code, kExitOk) << r.err;
    return r.out;
  };
  const std::string accel_default = activity(accel_only, "");
  ASSERT_NE(activity(accel_only, "spsw-phone-accel.kam"), activity(accel_only, "spsw-phone.kam"));
  EXPECT_EQ(accel_default, activity(accel_only, "spsw-phone-accel.kam"));
  EXPECT_EQ(activity(with_gyro, ""), activity(with_gyro, "spsw-phone.kam"));
}

TEST_F(CliTest, EventsOnlyFiltersClasses) {
  // rotate_x rests, turns and rests again: REST and MOTION both occur.
  const fs::path log = simulate("rotate_x", "rotate.csv");
  const std::vector<std::string> all = classes(check_event_stream(run("events " + quoted(log)).out));
  ASSERT_GE(count(all, "MOTION"), 1u);
  ASSERT_GE(count(all, "REST"), 1u);

  for (const std::string only : {"--only REST", "--only=rest"}) {
    const RunResult r = run("events " + only + " " + quoted(log));
    ASSERT_EQ(r.exit_code, kExitOk) << only << ": " << r.err;
    const std::vector<std::string> kept = classes(check_event_stream(r.out));
    EXPECT_EQ(count(kept, "REST"), count(all, "REST")) << only;
    EXPECT_EQ(count(kept, "REST") + 2, kept.size()) << only << ": only REST, VERSION and END\n" << r.out;
  }
  const RunResult bogus = run("events --only REST,BOGUS " + quoted(log));
  EXPECT_EQ(bogus.exit_code, kExitUsage);
  EXPECT_NE(bogus.err.find("BOGUS"), std::string::npos) << bogus.err;
}

TEST_F(CliTest, EventsDetectorSettingsTakeEffect) {
  // --activity-every: a still device keeps one activity; with the option it
  // is re-emitted every 5 s, same label, in time order.
  const fs::path still = simulate("still", "still.csv");
  const std::vector<std::string> once = check_event_stream(run("events --only ACTIVITY " + quoted(still)).out);
  ASSERT_EQ(count(classes(once), "ACTIVITY"), 1u);
  const std::vector<std::string> every =
      check_event_stream(run("events --only ACTIVITY --activity-every 5 " + quoted(still)).out);
  std::vector<std::string> activities;
  for (const std::string& line : every) {
    if (field(line, "class") == "ACTIVITY") activities.push_back(line);
  }
  const double duration_s = std::stod(field(every.back(), "t"));
  EXPECT_GE(activities.size(), static_cast<size_t>(duration_s / 5.0)) << duration_s << " s";
  for (size_t i = 1; i < activities.size(); ++i) {
    EXPECT_EQ(field(activities[i], "label"), field(activities[0], "label")) << activities[i];
    EXPECT_GT(std::stod(field(activities[i], "t")), std::stod(field(activities[i - 1], "t")));
  }
  // --gesture-sensitivity: the simulated shake (+-15 m/s^2) is one shake, and
  // none when the thresholds are four times higher.
  const fs::path shake = simulate("shake", "shake.csv");
  EXPECT_EQ(count(classes(check_event_stream(run("events --only GESTURE " + quoted(shake)).out)), "GESTURE"), 1u);
  EXPECT_EQ(count(classes(check_event_stream(
                run("events --only GESTURE --gesture-sensitivity 0.25 " + quoted(shake)).out)), "GESTURE"),
            0u);
  // --floor-height: two 3.4 m floors of stairs are 2 floors of 3 m, none of 10 m.
  const fs::path stairs = simulate("stairs_up", "stairs.csv");
  EXPECT_EQ(field(check_event_stream(run("events --only FLOOR " + quoted(stairs)).out).back(), "floors"), "2");
  EXPECT_EQ(field(check_event_stream(run("events --only FLOOR --floor-height 10 " + quoted(stairs)).out).back(),
                  "floors"),
            "0");
  // Out of range or not a number: a usage error that names the option.
  for (const std::string bad : {"--activity-every 0", "--gesture-sensitivity 9", "--floor-height x",
                                "--height-m 3", "--height-m -1"}) {
    const RunResult r = run("events " + bad + " " + quoted(still));
    EXPECT_EQ(r.exit_code, kExitUsage) << bad;
    const std::string option = bad.substr(0, bad.find(' '));
    EXPECT_NE(r.err.find(option), std::string::npos) << bad << ": " << r.err;
  }
}

TEST_F(CliTest, EventsSameFromFileStdinAndGzip) {
  // The simulator is deterministic: the same scenario gives the same samples
  // whether written plain or gzipped, so the event streams must match exactly.
  const fs::path plain = simulate("rotate_z", "rotate.csv");
  const fs::path gz = simulate("rotate_z", "rotate.csv.gz");
  const RunResult from_file = run("events " + quoted(plain));
  ASSERT_EQ(from_file.exit_code, kExitOk) << from_file.err;
  check_event_stream(from_file.out);
  for (const std::string& args : {"events - <" + quoted(plain), "events <" + quoted(plain),
                                 "events " + quoted(gz), "events - <" + quoted(gz)}) {
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, kExitOk) << args << ": " << r.err;
    EXPECT_EQ(r.out, from_file.out) << args;
  }
}

TEST_F(CliTest, EventsReportMalformedRows) {
  // Good rows around one of each kind of bad row; line numbers are 1-based
  // and count the header.
  constexpr double kPeriodS = 0.01;
  constexpr int kGoodRows = 20;
  struct Bad {
    int after_good_row;  ///< inserted after this many good rows
    std::string text;
  };
  // Each bad row follows the good row it names; the first three sit half a
  // period later, so that their time is fine and only their own fault counts.
  constexpr double kBetweenRows = 0.5;
  const auto t_text = [](int good_row, double offset_periods) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", (good_row + offset_periods) * kPeriodS);
    return std::string(buf);
  };
  const std::string kRest = ",0,0,9.81,0,0,0";
  const std::vector<Bad> bad = {
      {3, t_text(3, kBetweenRows) + ",abc,0,9.81,0,0,0"},  // unparsable number
      {6, t_text(6, kBetweenRows) + ",0,0,9.81,0,0"},      // one cell short
      {9, t_text(9, kBetweenRows) + ",0,0,nan,0,0,0"},     // NaN
      {12, t_text(12, 0.0) + kRest},                       // repeats the previous row's time
      {15, t_text(13, kBetweenRows) + kRest},              // goes back in time
  };
  std::string text = "# format: kinema-log 1\nt,ax,ay,az,gx,gy,gz\n";
  int line = 2;
  std::vector<int> bad_lines;
  size_t next_bad = 0;
  for (int i = 0; i < kGoodRows; ++i) {
    text += t_text(i, 0.0) + kRest + "\n";
    ++line;
    if (next_bad < bad.size() && bad[next_bad].after_good_row == i) {
      text += bad[next_bad++].text + "\n";
      bad_lines.push_back(++line);
    }
  }
  ASSERT_EQ(next_bad, bad.size());
  const fs::path log = path("malformed.csv");
  write_text(log, text);

  const RunResult r = run("events " + quoted(log));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  const std::vector<std::string> lines = check_event_stream(r.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(field(lines.back(), "skipped"), std::to_string(bad.size())) << lines.back();
  EXPECT_EQ(field(lines.back(), "samples"), std::to_string(kGoodRows)) << lines.back();
  std::vector<int> error_lines;
  for (const std::string& l : lines) {
    if (field(l, "class") == "ERROR") error_lines.push_back(std::atoi(field(l, "line").c_str()));
  }
  EXPECT_EQ(error_lines, bad_lines);
  for (const int n : bad_lines) {
    const std::string where = log.string() + ":" + std::to_string(n) + ":";
    EXPECT_NE(r.err.find(where), std::string::npos) << where << " not in\n" << r.err;
  }
}

// --- attitude -----------------------------------------------------------------

TEST_F(CliTest, AttitudeOfStillLog) {
  const fs::path log = simulate("still", "still.csv");
  const Table in = parse_csv(read_text(log));
  const int t_col = in.column("t"), ax_col = in.column("ax");
  ASSERT_GE(t_col, 0);
  ASSERT_GE(ax_col, 0);
  std::vector<std::string> imu_times;
  for (const auto& row : in.rows) {
    if (!row[static_cast<size_t>(ax_col)].empty()) imu_times.push_back(row[static_cast<size_t>(t_col)]);
  }

  for (const std::string mode : {"", "--6d "}) {
    const RunResult r = run("attitude " + mode + quoted(log));
    ASSERT_EQ(r.exit_code, kExitOk) << mode << r.err;
    const std::vector<std::string> lines = split(r.out, '\n');
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines.front(), kAttitudeHeader);
    const Table out = parse_csv(r.out);
    ASSERT_EQ(out.rows.size(), imu_times.size()) << mode << "one row per IMU row";
    const int qw = out.column("qw"), gx = out.column("gravx");
    ASSERT_GE(qw, 0);
    ASSERT_GE(gx, 0);
    for (size_t i = 0; i < out.rows.size(); ++i) {
      const auto& row = out.rows[i];
      ASSERT_EQ(row.size(), out.header.size()) << mode << "row " << i;
      ASSERT_EQ(row[0], imu_times[i]) << mode << "row " << i << ": t must be the input's text";
      double norm_sq = 0.0;
      for (int k = 0; k < 4; ++k) {
        const double q = std::strtod(row[static_cast<size_t>(qw + k)].c_str(), nullptr);
        norm_sq += q * q;
      }
      ASSERT_NEAR(std::sqrt(norm_sq), 1.0, kUnitNormTol) << mode << "row " << i;
      const double grav[3] = {std::strtod(row[static_cast<size_t>(gx)].c_str(), nullptr),
                              std::strtod(row[static_cast<size_t>(gx + 1)].c_str(), nullptr),
                              std::strtod(row[static_cast<size_t>(gx + 2)].c_str(), nullptr)};
      ASSERT_NEAR(grav[0], 0.0, kGravityTolMps2) << mode << "row " << i;
      ASSERT_NEAR(grav[1], 0.0, kGravityTolMps2) << mode << "row " << i;
      ASSERT_NEAR(grav[2], kGravityMps2, kGravityTolMps2) << mode << "row " << i;
    }
  }
}

TEST_F(CliTest, AttitudeLinearAccelerationInATurnIsNotTheReportedAttitudesLead) {
  // A device turned at a steady rate by ideal sensors has no linear
  // acceleration. Gravity taken out with the reported attitude, carried half
  // a sample ahead, left g |w| dt / 2 of it (mean 0.48 m/s^2 at 12.5 Hz);
  // grav and lin are the frame's, at the accelerometer's own instant, and
  // lin + grav is the accelerometer reading.
  const fs::path log = path("turn.csv");
  ASSERT_EQ(run("simulate rotate_x --ideal --rate 12.5 --out " + quoted(log)).exit_code, kExitOk);
  const Table in = parse_csv(read_text(log));
  const int ax = in.column("ax");
  ASSERT_GE(ax, 0);
  const RunResult r = run("attitude " + quoted(log));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  const Table out = parse_csv(r.out);
  const int gx = out.column("gravx"), lx = out.column("linx");
  ASSERT_GE(gx, 0);
  ASSERT_GE(lx, 0);
  std::vector<const std::vector<std::string>*> imu_rows;
  for (const auto& row : in.rows) {
    if (!row[static_cast<size_t>(ax)].empty()) imu_rows.push_back(&row);
  }
  ASSERT_EQ(out.rows.size(), imu_rows.size());
  const auto cell = [](const std::vector<std::string>& row, int col) {
    return std::strtod(row[static_cast<size_t>(col)].c_str(), nullptr);
  };
  constexpr double kPrintedTolMps2 = 2e-4;  // two columns printed to 5 decimals
  constexpr double kMeanLinearMaxMps2 = 0.05;
  constexpr size_t kSettleRows = 25;         // 2 s for the filter to settle
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < out.rows.size(); ++i) {
    double sq = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double lin = cell(out.rows[i], lx + k);
      EXPECT_NEAR(lin + cell(out.rows[i], gx + k), cell(*imu_rows[i], ax + k), kPrintedTolMps2) << "row " << i;
      sq += lin * lin;
    }
    if (i >= kSettleRows) {
      sum += std::sqrt(sq);
      ++n;
    }
  }
  ASSERT_GT(n, 0u);
  EXPECT_LT(sum / static_cast<double>(n), kMeanLinearMaxMps2);
}

// --- eval ---------------------------------------------------------------------

TEST_F(CliTest, EvalAttitudeOnSimulatedDir) {
  const fs::path data = path("logs");
  fs::create_directories(data);
  // Rotations have moving rows with truth; one plain, one gzipped.
  simulate("rotate_x", "logs/turn_x.csv");
  simulate("rotate_z", "logs/turn_z.csv.gz");
  const fs::path json = path("eval.json");
  const RunResult r = run("eval attitude --json " + quoted(json) + " " + quoted(data));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("\nturn_x "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nturn_z "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nmean (2 trials)"), std::string::npos) << r.out;
  const std::string j = read_text(json);
  ASSERT_FALSE(j.empty());
  EXPECT_EQ(j.front(), '{') << j;
  EXPECT_EQ(j.substr(j.find_last_not_of('\n')), "}\n") << j;
  EXPECT_NE(j.find("\"trials\":{"), std::string::npos) << j;
  EXPECT_NE(j.find("\"mean\":{"), std::string::npos) << j;
  EXPECT_NE(j.find("\"turn_x\":"), std::string::npos) << j;
  EXPECT_NE(j.find("\"turn_z\":"), std::string::npos) << j;

  const RunResult six = run("eval attitude --6d " + quoted(data));
  EXPECT_EQ(six.exit_code, kExitOk) << six.err;
  EXPECT_NE(six.out.find("\nmean (2 trials)"), std::string::npos) << six.out;
}

TEST_F(CliTest, EvalStepsRateResamplesWithinTheIssuesRange) {
  const fs::path data = path("walks");
  fs::create_directories(data);
  simulate("walk_pocket", "walks/walk.csv");  // 90 true steps, 100 Hz
  for (const std::string rate : {"12.5", "500"}) {  // the ends of the range
    SCOPED_TRACE(rate);
    const fs::path json = path("steps.json");
    const RunResult r = run("eval steps --rate " + rate + " --json " + quoted(json) + " " + quoted(data));
    ASSERT_EQ(r.exit_code, kExitOk) << r.err;
    EXPECT_NE(r.out.find("\nwalk_pocket "), std::string::npos) << r.out;
    const std::string j = read_text(json);
    EXPECT_DOUBLE_EQ(number(j, "rate_hz"), std::stod(rate)) << j;
    // The truth is unchanged and the walk is counted at every rate.
    EXPECT_NE(j.find("\"true_steps\":90,"), std::string::npos) << j;
    EXPECT_NEAR(number(j, "counted_steps"), 90.0, 2.0) << j;  // measured: 90 at each
  }
  const RunResult native = run("eval steps --json " + quoted(path("native.json")) + " " + quoted(data));
  ASSERT_EQ(native.exit_code, kExitOk) << native.err;
  EXPECT_EQ(read_text(path("native.json")).find("rate_hz"), std::string::npos);  // only with --rate
  for (const std::string bad : {"5", "12.4", "501", "abc", "-25", ""}) {
    const RunResult r = run("eval steps --rate '" + bad + "' " + quoted(data));
    EXPECT_EQ(r.exit_code, kExitUsage) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--rate"), std::string::npos) << r.err;
  }
}

TEST_F(CliTest, EvaluationsSayWhichRowsOfAFileTheySkipped) {
  // The evaluations silence the reader's per-row messages; the rows were
  // still skipped, and each file that lost some says how many and where,
  // natively and resampled alike.
  const fs::path data = path("walks");
  fs::create_directories(data);
  const Table walk = parse_csv(read_text(simulate("walk_pocket", "walk.csv")));
  std::string text = "# true_steps: 90\n";
  for (size_t c = 0; c < walk.header.size(); ++c) text += (c ? "," : "") + walk.header[c];
  text += "\n";
  for (size_t i = 0; i < walk.rows.size(); ++i) {
    for (size_t c = 0; c < walk.rows[i].size(); ++c) {
      text += (c ? "," : "") + (i == 500 && walk.header[c] == "ax" ? std::string("nan") : walk.rows[i][c]);
    }
    text += "\n";
  }
  write_text(data / "walk.csv", text);
  const std::string says = (data / "walk.csv").string() + ": " + std::to_string(walk.rows.size() - 1) +
                           " rows read, 1 skipped (first at line 503: not a finite number)";
  for (const std::string args : {"eval steps", "eval steps --rate 25", "eval gestures", "eval vertical"}) {
    const RunResult r = run(args + " " + quoted(data));
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
  }
}

TEST_F(CliTest, ABadRecordingIsSkippedAndNoneReadableIsAFailure) {
  // One bad file among good ones: named, skipped, the rest scored. Only bad
  // files (or an empty --walk DIR2): exit 1 with a message, not a summary of
  // zeros ("0 false alarms, 0.00 per 10 min") that reads as a perfect score.
  const fs::path good = path("good"), bad = path("bad"), none = path("none");
  fs::create_directories(good);
  fs::create_directories(bad);
  fs::create_directories(none);
  simulate("walk_pocket", "good/walk.csv");
  write_text(good / "broken.csv", "no header here\n1,2,3\n");
  write_text(bad / "broken.csv", "no header here\n1,2,3\n");
  const RunResult mixed = run("eval steps " + quoted(good));
  EXPECT_EQ(mixed.exit_code, kExitOk) << mixed.err;
  EXPECT_NE(mixed.err.find((good / "broken.csv").string() + ": skipped"), std::string::npos) << mixed.err;
  EXPECT_NE(mixed.out.find("\nwalk_pocket "), std::string::npos) << mixed.out;
  for (const std::string kind : {"steps", "gestures", "vertical"}) {
    const RunResult r = run("eval " + kind + " " + quoted(bad));
    EXPECT_EQ(r.exit_code, kExitBadInput) << kind << ": " << r.out;
    EXPECT_NE(r.err.find("no recording in " + bad.string() + " could be read"), std::string::npos) << kind << ": " << r.err;
  }
  const RunResult empty_walk = run("eval gestures --walk " + quoted(none) + " " + quoted(good));
  EXPECT_EQ(empty_walk.exit_code, kExitBadInput) << empty_walk.out;
  EXPECT_NE(empty_walk.err.find("no recordings (.csv, .csv.gz) in " + none.string()), std::string::npos) << empty_walk.err;
  const RunResult bad_walk = run("eval gestures --walk " + quoted(bad) + " " + quoted(good));
  EXPECT_EQ(bad_walk.exit_code, kExitBadInput) << bad_walk.out;
  EXPECT_NE(bad_walk.err.find((bad / "broken.csv").string() + ": skipped"), std::string::npos) << bad_walk.err;
}

TEST_F(CliTest, AMalformedTrueStepCountIsReportedAndTheStepRowsCount) {
  // strtoll read '# true_steps: 1e2' as 1 (accuracy -25) and 'abc' as 0.
  const fs::path data = path("walks");
  fs::create_directories(data);
  std::string text = read_text(simulate("walk_pocket", "walk.csv"));
  const size_t at = text.find("# true_steps: 90\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "# true_steps: 1e2\n");
  write_text(data / "walk.csv", text);
  const fs::path json = path("steps.json");
  const RunResult r = run("eval steps --json " + quoted(json) + " " + quoted(data));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.err.find("walk.csv: '# true_steps: 1e2' is no count of steps; ignored (90 event=step rows)"),
            std::string::npos) << r.err;
  EXPECT_NE(read_text(json).find("\"true\":90,"), std::string::npos) << read_text(json);
}

TEST_F(CliTest, ARateTheSamplesContradictIsSaidAndNoRateIsIgnored) {
  // '# rate_hz: 10000' on 100 Hz data: that is said on stderr, and the
  // engine, told 10000 Hz, reports the first steady intervals as GAPs
  // (rate_relearn_gaps - 1 of them) before it relearns the rate from them and
  // counts the walk. '# rate_hz: 1e300' is no rate at all
  // (an infinite float in the engine, the same GAP at every sample): ignored,
  // the rate is learnt from the samples.
  std::string text = read_text(simulate("walk_pocket", "walk.csv"));
  const size_t at = text.find("# rate_hz: 100\n");
  ASSERT_NE(at, std::string::npos);
  std::string wrong = text, huge = text;
  wrong.replace(at, 15, "# rate_hz: 10000\n");
  huge.replace(at, 15, "# rate_hz: 1e300\n");
  write_text(path("wrong.csv"), wrong);
  write_text(path("huge.csv"), huge);
  const RunResult w = run("events --only STEP " + quoted(path("wrong.csv")));
  EXPECT_EQ(w.exit_code, kExitOk) << w.err;
  EXPECT_NE(w.err.find("wrong.csv: '# rate_hz: 10000' but its samples come at 100.0 Hz"), std::string::npos) << w.err;
  const std::vector<std::string> wrong_lines = check_event_stream(w.out);
  ASSERT_FALSE(wrong_lines.empty());
  EXPECT_EQ(field(wrong_lines.back(), "gaps"), "2") << wrong_lines.back();
  EXPECT_NEAR(number(wrong_lines.back(), "steps"), 90.0, 3.0) << wrong_lines.back();
  const RunResult h = run("events --only STEP " + quoted(path("huge.csv")));
  EXPECT_EQ(h.exit_code, kExitOk) << h.err;
  EXPECT_TRUE(h.err.empty()) << h.err;
  const std::vector<std::string> lines = check_event_stream(h.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(field(lines.back(), "gaps"), "0") << lines.back();
  EXPECT_NEAR(number(lines.back(), "steps"), 90.0, 3.0) << lines.back();
}

TEST_F(CliTest, EvalAttitudeWithoutRecordingsExitsOne) {
  const fs::path empty = path("empty");
  fs::create_directories(empty);
  const RunResult r = run("eval attitude " + quoted(empty));
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.err.find(empty.string()), std::string::npos) << r.err;
  // A recording without moving rows cannot be scored either.
  simulate("still", "empty/still.csv");
  EXPECT_EQ(run("eval attitude " + quoted(empty)).exit_code, kExitBadInput);
}

TEST_F(CliTest, EveryEvalAndTheTrainerSayWhyADirCannotBeRead) {
  // A DIR that does not exist is not "a DIR without recordings": the message
  // gives the system's reason, an empty one says it holds none.
  const fs::path missing = path("no_such_dir");
  const fs::path empty = path("empty_dir");
  fs::create_directories(empty);
  for (const std::string& cmd : std::vector<std::string>{"eval steps", "eval gestures", "eval vertical", "eval attitude",
                                "eval activity --model " + std::string(KINEMA_SOURCE_DIR) + "/models/hapt-waist.kam",
                                "train activity --out " + path("m.kam").string()}) {
    const RunResult r = run(cmd + " " + quoted(missing));
    EXPECT_EQ(r.exit_code, kExitBadInput) << cmd;
    EXPECT_NE(r.err.find("cannot open " + missing.string() + " (No such file or directory)"), std::string::npos)
        << cmd << ": " << r.err;
  }
  const RunResult r = run("eval steps " + quoted(empty));
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.err.find("no recordings (.csv, .csv.gz) in " + empty.string()), std::string::npos) << r.err;
}

}  // namespace
