// `kinema events --device` and `kinema devices` as a user runs them, on a fake
// IIO tree (tests/drivers/fake_iio.hpp): the binary reads packed scans from a
// FIFO standing in for /dev/iio:device0 and writes the event stream.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "tests/drivers/fake_iio.hpp"

namespace kinema {
namespace {

constexpr int kExitOk = 0, kExitBadInput = 1, kExitUsage = 2;
constexpr int kScans = 300;
constexpr int64_t kTs0Ns = 1000000000;
constexpr int64_t kPeriodNs = 10000000;  // 100 Hz

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(KINEMA_BINARY) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

void make_mpu6050(test::FakeIio& f) {
  f.buffered(0, "mpu6050");
  f.put(f.dir(0) + "/in_accel_scale", "0.000598550");
  f.put(f.dir(0) + "/in_anglvel_scale", "0.001064724");
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_accel_") + "xyz"[a], a, "be:s16/16>>0");
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_anglvel_") + "xyz"[a], 3 + a, "be:s16/16>>0");
  f.channel(0, "in_timestamp", 6, "le:s64/64>>0");
  for (int k = 0; k < kScans; ++k) {
    std::vector<uint8_t> scan(24, 0);
    const int16_t z = 16384;  // 1 g, lying flat and still
    scan[4] = static_cast<uint8_t>(z >> 8);
    scan[5] = static_cast<uint8_t>(z & 0xFF);
    const uint64_t ts = static_cast<uint64_t>(kTs0Ns + k * kPeriodNs);
    for (int i = 0; i < 8; ++i) scan[16 + i] = static_cast<uint8_t>(ts >> (8 * i));
    f.write(scan);
  }
}

std::string roots(const test::FakeIio& f) { return "--iio-root '" + f.sys() + "' --dev-root '" + f.dev() + "'"; }

TEST(DeviceCli, EventsFromAnIioDeviceUntilDuration) {
  test::FakeIio f;
  make_mpu6050(f);
  const CliRun r = run("events --device iio:0,rate=100 --duration 2 " + roots(f));
  ASSERT_EQ(r.code, kExitOk) << r.out;
  EXPECT_EQ(r.out.rfind("{\"class\":\"VERSION\"", 0), 0u) << r.out;
  const size_t end = r.out.find("{\"class\":\"END\"");
  ASSERT_NE(end, std::string::npos) << r.out;
  const std::string end_line = r.out.substr(end);
  // 2 s of 100 Hz samples (the one at exactly 2 s ends the run).
  EXPECT_NE(end_line.find("\"imu_samples\":201"), std::string::npos) << end_line;
  EXPECT_NE(end_line.find("\"issues\":0"), std::string::npos) << end_line;
  EXPECT_NE(r.out.find("{\"class\":\"REST\""), std::string::npos) << r.out;  // still, flat
}

TEST(DeviceCli, DevicesListsTheFakeTree) {
  test::FakeIio f;
  make_mpu6050(f);
  const CliRun r = run("devices --no-probe " + roots(f));
  ASSERT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("imu   iio:0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mpu6050: accel gyro, buffer"), std::string::npos) << r.out;
}

TEST(DeviceCli, BadSpecIsAUsageErrorAndAMissingDeviceBadInput) {
  test::FakeIio f;
  EXPECT_EQ(run("events --device usb:3").code, kExitUsage);
  EXPECT_EQ(run("events --baro iio:0").code, kExitUsage);
  EXPECT_EQ(run("events --device iio:0 some.csv").code, kExitUsage);
  EXPECT_EQ(run("events --device iio:7 " + roots(f)).code, kExitBadInput);
  EXPECT_EQ(run("events --device i2c:/nonexistent/i2c-3:0x68").code, kExitBadInput);
}

}  // namespace
}  // namespace kinema
