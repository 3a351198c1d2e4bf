// `kinema pedometer --device` as a user runs it: a simulated walk (kinema
// simulate walk_pocket, 90 scripted steps) packed into IIO scans of an
// accelerometer-only device on a fake IIO tree (tests/drivers/fake_iio.hpp).
// The pedometer reads them from the FIFO standing in for /dev/iio:device0,
// counts the steps and writes its summary, at --duration or on Ctrl-C.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "drivers/log/labelled_log.hpp"
#include "tests/drivers/fake_iio.hpp"

namespace kinema {
namespace {

constexpr int kExitOk = 0, kExitUsage = 2;
constexpr int kTrueSteps = 90;  ///< walk_pocket's scripted steps
constexpr int kCountTolerance = 3;
constexpr double kAccelScale = 0.001197101;  ///< m/s^2 per LSB: the MPU-6050's +-4 g range
constexpr int64_t kTs0Ns = 1000000000;
constexpr int kScanBytes = 16;              ///< 3 x s16, padding to 8, s64 time stamp
constexpr int kPipeBytes = 1 << 20;

std::string g_walk;  ///< the simulated walk, written once

std::string shell(const std::string& cmd, int* code = nullptr) {
  std::string out;
  FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (p == nullptr) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  if (code != nullptr) *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

/// An accelerometer-only IIO device whose FIFO holds the whole walk.
void make_walking_device(test::FakeIio& f) {
  f.buffered(0, "mpu6050");
  f.grow_pipe(kPipeBytes);
  f.put(f.dir(0) + "/in_accel_scale", std::to_string(kAccelScale));
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_accel_") + "xyz"[a], a, "be:s16/16>>0");
  f.channel(0, "in_timestamp", 3, "le:s64/64>>0");
  log::LabelledLogReader reader;
  ASSERT_TRUE(reader.open(g_walk)) << reader.error();
  log::LogRow row;
  std::vector<uint8_t> all;
  while (reader.next(row)) {
    if (!row.has_accel) continue;
    uint8_t scan[kScanBytes] = {};
    const float a[3] = {row.accel_mps2.x, row.accel_mps2.y, row.accel_mps2.z};
    for (int i = 0; i < 3; ++i) {
      const auto v = static_cast<int16_t>(std::lround(a[i] / kAccelScale));
      scan[2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
      scan[2 * i + 1] = static_cast<uint8_t>(v & 0xFF);
    }
    const auto ts = static_cast<uint64_t>(kTs0Ns + std::llround(row.t_s * 1e9));
    for (int i = 0; i < 8; ++i) scan[8 + i] = static_cast<uint8_t>(ts >> (8 * i));
    all.insert(all.end(), scan, scan + kScanBytes);
  }
  f.write(all);
}

std::string roots(const test::FakeIio& f) { return "--iio-root '" + f.sys() + "' --dev-root '" + f.dev() + "'"; }

/// The integer after `"key":` in a JSON line, or -1.
long json_int(const std::string& line, const std::string& key) {
  const size_t at = line.find("\"" + key + "\":");
  return at == std::string::npos ? -1 : std::strtol(line.c_str() + at + key.size() + 3, nullptr, 10);
}

class PedometerDevice : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_walk = "/tmp/kinema_pedometer_device_" + std::to_string(getpid()) + ".csv";
    int code = -1;
    shell(std::string(KINEMA_BINARY) + " simulate walk_pocket --no-mag --out " + g_walk, &code);
    ASSERT_EQ(code, kExitOk);
  }
  static void TearDownTestSuite() { std::remove(g_walk.c_str()); }
};

TEST_F(PedometerDevice, CountsTheWalkFromTheDeviceUntilDuration) {
  test::FakeIio f;
  make_walking_device(f);
  int code = -1;
  const std::string out =
      shell(std::string(KINEMA_BINARY) + " pedometer --device iio:0,rate=100 --duration 59.9 --json " + roots(f),
            &code);
  ASSERT_EQ(code, kExitOk) << out;
  ASSERT_EQ(out.rfind("{\"class\":\"SUMMARY\"", 0), 0u) << out;
  EXPECT_NEAR(json_int(out, "steps"), kTrueSteps, kCountTolerance) << out;
  EXPECT_NE(out.find("\"duration_s\":59.9"), std::string::npos) << out;
}

TEST_F(PedometerDevice, TakesABarometerTheSameWay) {
  test::FakeIio f;
  make_walking_device(f);
  constexpr int kBaroScans = 1500;          // 60 s at 25 Hz
  constexpr int64_t kBaroPeriodNs = 40000000;
  f.buffered_barometer(1, kBaroScans, kTs0Ns, kBaroPeriodNs);
  int code = -1;
  const std::string out = shell(std::string(KINEMA_BINARY) +
                                    " pedometer --device iio:0,rate=100 --baro iio:1,rate=25 --duration 59.9 --json " +
                                    roots(f),
                                &code);
  ASSERT_EQ(code, kExitOk) << out;
  EXPECT_NEAR(json_int(out, "steps"), kTrueSteps, kCountTolerance) << out;
  EXPECT_EQ(f.get(f.dir(1) + "/scan_elements/in_pressure_en"), "1");  // read through its buffer
}

TEST_F(PedometerDevice, CtrlCEndsTheRunWithTheSummary) {
  test::FakeIio f;
  make_walking_device(f);
  int out_pipe[2];
  ASSERT_EQ(pipe(out_pipe), 0);
  const std::string sys = f.sys(), dev = f.dev();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    const int null_fd = open("/dev/null", O_WRONLY);
    dup2(null_fd, STDERR_FILENO);
    close(out_pipe[0]);
    execl(KINEMA_BINARY, KINEMA_BINARY, "pedometer", "--device", "iio:0,rate=100", "--iio-root", sys.c_str(),
          "--dev-root", dev.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out_pipe[1]);
  // Not a tty: one line per step. Once the walk's last steps are out the
  // device has nothing more to give; Ctrl-C must end the run with the summary.
  FILE* out = fdopen(out_pipe[0], "r");
  ASSERT_NE(out, nullptr);
  std::string text;
  char line[512];
  bool interrupted = false;
  while (std::fgets(line, sizeof line, out) != nullptr) {
    text += line;
    if (!interrupted && std::string(line).rfind("step ", 0) == 0 &&
        std::strtol(line + 5, nullptr, 10) >= kTrueSteps - kCountTolerance) {
      kill(pid, SIGINT);
      interrupted = true;
    }
  }
  std::fclose(out);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(interrupted) << text;
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), kExitOk) << text;
  const size_t summary = text.find("summary: ");
  ASSERT_NE(summary, std::string::npos) << text;
  EXPECT_NEAR(std::strtol(text.c_str() + summary + 9, nullptr, 10), kTrueSteps, kCountTolerance) << text;
}

TEST_F(PedometerDevice, DeviceOptionsAreChecked) {
  int code = -1;
  const std::string bin = KINEMA_BINARY;
  shell(bin + " pedometer --device usb:3", &code);
  EXPECT_EQ(code, kExitUsage);
  shell(bin + " pedometer --baro iio:0", &code);
  EXPECT_EQ(code, kExitUsage);
  shell(bin + " pedometer --device iio:0 walk.csv", &code);
  EXPECT_EQ(code, kExitUsage);
  shell(bin + " pedometer --device iio:0 --fast", &code);
  EXPECT_EQ(code, kExitUsage);
}

}  // namespace
}  // namespace kinema
