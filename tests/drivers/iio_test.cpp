// The IIO path without hardware: scan-type parsing and decoding, then whole
// devices as a fake sysfs tree in a temporary directory with a FIFO (mkfifo)
// standing in for /dev/iio:deviceN, fed with packed scans in three channel
// layouts (big-endian 16-bit like inv_mpu6050; 12-bit left-justified
// big-endian, accelerometer only; repeated little-endian elements with a
// shift), plus a polled pressure device, and faults: the writer going away,
// the device node and sysfs entry disappearing, an unreadable attribute.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "drivers/iio/iio_channel.hpp"
#include "drivers/iio/iio_device.hpp"
#include "drivers/iio/iio_streams.hpp"
#include "drivers/source/device_source.hpp"
#include "drivers/source/register_streams.hpp"
#include "tests/drivers/fake_iio.hpp"

namespace kinema {
namespace {

namespace fs = std::filesystem;
using source::SourceError;
using test::FakeIio;
using source::SourceItem;

TEST(IioScanType, ParsesTheAbiForms) {
  iio::ScanType t;
  ASSERT_TRUE(iio::parse_scan_type("be:s16/16>>0\n", t));
  EXPECT_TRUE(t.big_endian);
  EXPECT_TRUE(t.is_signed);
  EXPECT_EQ(t.bits, 16u);
  EXPECT_EQ(t.storage_bits, 16u);
  EXPECT_EQ(t.shift, 0u);
  EXPECT_EQ(t.repeat, 1u);
  ASSERT_TRUE(iio::parse_scan_type("le:u12/16>>4", t));
  EXPECT_FALSE(t.big_endian);
  EXPECT_FALSE(t.is_signed);
  EXPECT_EQ(t.bits, 12u);
  EXPECT_EQ(t.shift, 4u);
  ASSERT_TRUE(iio::parse_scan_type("le:s24/32X3>>8", t));
  EXPECT_EQ(t.repeat, 3u);
  EXPECT_EQ(t.storage_bytes(), 4u);
  for (const char* bad : {"", "xe:s16/16>>0", "le:q16/16>>0", "le:s17/16>>0", "le:s16/12>>0", "le:s12/16>>8",
                          "le:s16/16", "le:s16/16>>0junk"}) {
    EXPECT_FALSE(iio::parse_scan_type(bad, t)) << bad;
  }
}

TEST(IioScanType, DecodesEndiannessShiftAndSign) {
  iio::ScanChannel c;
  ASSERT_TRUE(iio::parse_scan_type("be:s12/16>>4", c.type));
  const uint8_t minus_one[2] = {0xFF, 0xF0};  // -1 left-justified
  EXPECT_EQ(iio::decode_raw(c, minus_one), -1);
  const uint8_t big[2] = {0x7F, 0xF5};  // 2047, low nibble is noise
  EXPECT_EQ(iio::decode_raw(c, big), 2047);
  ASSERT_TRUE(iio::parse_scan_type("le:u16/16>>0", c.type));
  const uint8_t le[2] = {0x34, 0x12};
  EXPECT_EQ(iio::decode_raw(c, le), 0x1234);
  ASSERT_TRUE(iio::parse_scan_type("le:s64/64>>0", c.type));
  const int64_t ts = -123456789012345;
  uint8_t b[8];
  std::memcpy(b, &ts, 8);  // this host is little-endian (x86-64, arm64)
  EXPECT_EQ(iio::decode_raw(c, b), ts);
  c.scale = 0.5;
  c.offset = 2;
  ASSERT_TRUE(iio::parse_scan_type("le:s16/16>>0", c.type));
  const uint8_t four[2] = {4, 0};
  EXPECT_DOUBLE_EQ(iio::decode_value(c, four), 3.0);
}

TEST(IioScanType, LayoutAlignsEachElementAndPadsTheScan) {
  std::vector<iio::ScanChannel> ch(3);
  iio::parse_scan_type("le:s16/16>>0", ch[0].type);
  ch[0].index = 0;
  iio::parse_scan_type("le:s64/64>>0", ch[1].type);
  ch[1].index = 5;
  iio::parse_scan_type("le:s16/16>>0", ch[2].type);
  ch[2].index = 1;
  EXPECT_EQ(iio::layout_scan(ch), 16u);
  EXPECT_EQ(ch[0].byte_offset, 0u);
  EXPECT_EQ(ch[1].byte_offset, 2u);  // index 1 sorted second
  EXPECT_EQ(ch[2].byte_offset, 8u);  // the timestamp aligned to 8
}

// ---------------------------------------------------------------------------
void put_be16(std::vector<uint8_t>& b, size_t at, int v) {
  b[at] = static_cast<uint8_t>((v >> 8) & 0xFF);
  b[at + 1] = static_cast<uint8_t>(v & 0xFF);
}
void put_le(std::vector<uint8_t>& b, size_t at, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

struct IioRig {
  FakeIio fake;
  source::SystemClock clock;
  std::unique_ptr<source::DeviceSource> src;
  void open(const std::string& which, float rate_hz = 0.0f, source::StreamSettings s = {}) {
    iio::IioOptions o;
    o.sysfs_root = fake.sys();
    o.dev_root = fake.dev();
    o.rate_hz = rate_hz;
    src = std::make_unique<source::DeviceSource>(std::make_unique<iio::IioBufferStream>(which, SensorId::kImu, o, clock, s), nullptr,
                                                 clock);
    std::string error;
    ASSERT_TRUE(src->start(error)) << error;
  }
  std::vector<SourceItem> take(size_t n) {
    std::vector<SourceItem> out;
    SourceItem it;
    while (out.size() < n && src->next(it)) out.push_back(it);
    return out;
  }
};

constexpr double kAccelScale = 0.000598550;   // inv_mpu6050 at +-2 g, m/s^2 per count
constexpr const char* kAccelScaleText = "0.000598550";
constexpr double kGyroScale = 0.001064724;    // +-2000 deg/s, rad/s per count
constexpr const char* kGyroScaleText = "0.001064724";
constexpr int64_t kTs0Ns = 1234567890123;
constexpr int64_t kScanPeriodNs = 10000000;   // 100 Hz

TEST(IioDevice, Mpu6050LikeBigEndianScansWithTimestamp) {
  IioRig r;
  FakeIio& f = r.fake;
  f.buffered(0, "mpu6050");
  f.put(f.dir(0) + "/in_accel_scale", kAccelScaleText);
  f.put(f.dir(0) + "/in_anglvel_scale", kGyroScaleText);
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_accel_") + "xyz"[a], a, "be:s16/16>>0");
  f.channel(0, "in_temp", 3, "be:s16/16>>0");
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_anglvel_") + "xyz"[a], 4 + a, "be:s16/16>>0");
  f.channel(0, "in_timestamp", 7, "le:s64/64>>0");
  // accel 6 + anglvel 6 = 12 bytes, timestamp aligned to 16: 24-byte scans.
  constexpr int kScans = 40;
  for (int k = 0; k < kScans; ++k) {
    std::vector<uint8_t> scan(24, 0);
    put_be16(scan, 0, 100 * k - 2000);
    put_be16(scan, 2, -300);
    put_be16(scan, 4, 16384);
    put_be16(scan, 6, -k);
    put_be16(scan, 8, 7);
    put_be16(scan, 10, 32767);
    put_le(scan, 16, static_cast<uint64_t>(kTs0Ns + k * kScanPeriodNs), 8);
    f.write(scan);
  }
  r.open("0", 100.0f);
  // What the driver set in sysfs.
  EXPECT_EQ(f.get(f.dir(0) + "/buffer/enable"), "1");
  EXPECT_EQ(f.get(f.dir(0) + "/buffer/length"), "128");
  EXPECT_EQ(f.get(f.dir(0) + "/scan_elements/in_accel_y_en"), "1");
  EXPECT_EQ(f.get(f.dir(0) + "/scan_elements/in_temp_en"), "0");
  EXPECT_EQ(f.get(f.dir(0) + "/scan_elements/in_timestamp_en"), "1");
  EXPECT_EQ(f.get(f.dir(0) + "/trigger/current_trigger"), "mpu6050-dev0");
  EXPECT_EQ(f.get(f.dir(0) + "/current_timestamp_clock"), "monotonic");
  EXPECT_EQ(std::stod(f.get(f.dir(0) + "/sampling_frequency")), 100.0);
  const auto items = r.take(kScans);
  ASSERT_EQ(items.size(), static_cast<size_t>(kScans));
  for (int k = 0; k < kScans; ++k) {
    const ImuSample& s = items[k].imu;
    ASSERT_EQ(items[k].kind, SourceItem::Kind::kImu);
    EXPECT_NEAR(s.accel_mps2.x, (100 * k - 2000) * kAccelScale, 1e-5);
    EXPECT_NEAR(s.accel_mps2.y, -300 * kAccelScale, 1e-5);
    EXPECT_NEAR(s.accel_mps2.z, 16384 * kAccelScale, 1e-4);
    EXPECT_TRUE(s.has_gyro);
    EXPECT_NEAR(s.gyro_rps.x, -k * kGyroScale, 1e-6);
    EXPECT_NEAR(s.gyro_rps.z, 32767 * kGyroScale, 1e-4);
    EXPECT_FALSE(s.has_mag);
    // Kernel time stamps, in the monotonic base, less the source's origin.
    EXPECT_EQ(s.t_us - items[0].imu.t_us, k * kScanPeriodNs / 1000);
  }
}

TEST(IioDevice, LeftJustified12BitAccelerometerWithoutGyro) {
  IioRig r;
  FakeIio& f = r.fake;
  f.buffered(2, "adxl345");
  f.put(f.dir(2) + "/in_accel_x_scale", "0.038300");
  f.put(f.dir(2) + "/in_accel_y_scale", "0.038300");
  f.put(f.dir(2) + "/in_accel_z_scale", "0.038300");
  f.put(f.dir(2) + "/in_accel_z_offset", "-10");
  for (int a = 0; a < 3; ++a) f.channel(2, std::string("in_accel_") + "xyz"[a], a, "be:s12/16>>4");
  f.channel(2, "in_timestamp", 3, "le:s64/64>>0");
  for (int k = 0; k < 5; ++k) {
    std::vector<uint8_t> scan(16, 0);
    put_be16(scan, 0, (-5 * 16) | 0x9);  // -5, noise in the low nibble
    put_be16(scan, 2, (2047 * 16));
    put_be16(scan, 4, (266 * 16));
    put_le(scan, 8, static_cast<uint64_t>(kTs0Ns + k * kScanPeriodNs), 8);
    f.write(scan);
  }
  r.open("adxl345");  // by name
  const auto items = r.take(5);
  ASSERT_EQ(items.size(), 5u);
  EXPECT_NEAR(items[0].imu.accel_mps2.x, -5 * 0.0383, 1e-5);
  EXPECT_NEAR(items[0].imu.accel_mps2.y, 2047 * 0.0383, 1e-3);
  EXPECT_NEAR(items[0].imu.accel_mps2.z, (266 - 10) * 0.0383, 1e-4);
  EXPECT_FALSE(items[0].imu.has_gyro);
  EXPECT_FLOAT_EQ(r.src->imu_rate_hz(), 50.0f);  // left as the device had it
}

TEST(IioDevice, RepeatedLittleEndianElementsWithShiftAndMagnetometer) {
  IioRig r;
  FakeIio& f = r.fake;
  f.buffered(1, "imu9");
  f.put(f.dir(1) + "/in_accel_scale", "0.01");
  f.put(f.dir(1) + "/in_anglvel_scale", "0.001");
  f.put(f.dir(1) + "/in_magn_scale", "0.001");  // gauss per count
  f.channel(1, "in_accel", 0, "le:s16/16X3>>0");
  f.channel(1, "in_anglvel", 1, "le:s24/32X3>>8");
  for (int a = 0; a < 3; ++a) f.channel(1, std::string("in_magn_") + "xyz"[a], 2 + a, "le:s16/16>>0");
  f.channel(1, "in_timestamp", 5, "le:s64/64>>0");
  // accel 0..5, anglvel at 8..19, magn 20..25, timestamp at 32: 40 bytes.
  std::vector<uint8_t> scan(40, 0);
  put_le(scan, 0, static_cast<uint16_t>(-981), 2);
  put_le(scan, 2, 5, 2);
  put_le(scan, 4, 981, 2);
  put_le(scan, 8, static_cast<uint32_t>(-1000) << 8 | 0xAB, 4);  // noise below the shift
  put_le(scan, 12, static_cast<uint32_t>(2000) << 8, 4);
  put_le(scan, 16, static_cast<uint32_t>(-3) << 8, 4);
  put_le(scan, 20, 200, 2);
  put_le(scan, 22, static_cast<uint16_t>(-100), 2);
  put_le(scan, 24, 450, 2);
  put_le(scan, 32, static_cast<uint64_t>(kTs0Ns), 8);
  f.write(scan);
  r.open("1");
  const auto items = r.take(1);
  ASSERT_EQ(items.size(), 1u);
  const ImuSample& s = items[0].imu;
  EXPECT_NEAR(s.accel_mps2.x, -9.81, 1e-5);
  EXPECT_NEAR(s.accel_mps2.y, 0.05, 1e-6);
  EXPECT_NEAR(s.gyro_rps.x, -1.0, 1e-6);
  EXPECT_NEAR(s.gyro_rps.y, 2.0, 1e-6);
  EXPECT_NEAR(s.gyro_rps.z, -0.003, 1e-7);
  ASSERT_TRUE(s.has_mag);
  EXPECT_NEAR(s.mag_ut.x, 20.0, 1e-4);  // 0.2 gauss = 20 uT
  EXPECT_NEAR(s.mag_ut.y, -10.0, 1e-4);
  EXPECT_NEAR(s.mag_ut.z, 45.0, 1e-4);
}

TEST(IioDevice, PartialScansWaitForTheirRest) {
  IioRig r;
  FakeIio& f = r.fake;
  f.buffered(0, "acc");
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_accel_") + "xyz"[a], a, "le:s16/16>>0");
  f.channel(0, "in_timestamp", 3, "le:s64/64>>0");
  std::vector<uint8_t> scan(16, 0);
  put_le(scan, 0, 1, 2);
  put_le(scan, 8, static_cast<uint64_t>(kTs0Ns), 8);
  std::vector<uint8_t> a(scan.begin(), scan.begin() + 5), b(scan.begin() + 5, scan.end());
  f.write(a);
  r.open("0");
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    f.write(b);
  });
  const auto items = r.take(1);
  late.join();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_FLOAT_EQ(items[0].imu.accel_mps2.x, 1.0f);
}

TEST(IioDevice, WriterGoneIsDeviceLostThenRecoversAndFinallyGivesUp) {
  IioRig r;
  FakeIio& f = r.fake;
  f.buffered(0, "mpu6050");
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_accel_") + "xyz"[a], a, "le:s16/16>>0");
  f.channel(0, "in_timestamp", 3, "le:s64/64>>0");
  auto scans = [&](int from, int n) {
    for (int k = from; k < from + n; ++k) {
      std::vector<uint8_t> scan(16, 0);
      put_le(scan, 0, static_cast<uint64_t>(k), 2);
      put_le(scan, 8, static_cast<uint64_t>(kTs0Ns + k * kScanPeriodNs), 8);
      f.write(scan);
    }
  };
  scans(0, 10);
  source::StreamSettings s;
  s.stall_timeout_us = 300000;
  s.backoff.initial_us = 20000;
  s.backoff.max_attempts = 3;
  r.open("0", 0.0f, s);
  f.close_writer();  // the 10 scans stay readable, then end of data
  auto items = r.take(11);
  ASSERT_EQ(items.size(), 11u);
  for (int k = 0; k < 10; ++k) EXPECT_FLOAT_EQ(items[k].imu.accel_mps2.x, static_cast<float>(k));
  EXPECT_EQ(items[10].issue.code, SourceError::kDeviceLost);
  EXPECT_EQ(items[10].issue.t_us, items[9].imu.t_us);
  // The node is still there: the reopen works, a new writer brings new scans.
  f.open_writer(0);
  scans(10, 5);
  const auto more = r.take(5);
  ASSERT_EQ(more.size(), 5u);
  EXPECT_FLOAT_EQ(more[4].imu.accel_mps2.x, 14.0f);
  EXPECT_GT(more[0].imu.t_us, items[9].imu.t_us);
  // Now the device goes away for good: node and sysfs entry removed.
  f.close_writer();
  fs::remove(f.dev() + "/iio:device0");
  fs::remove_all(f.dir(0));
  const auto rest = r.take(20);
  size_t lost = 0, gave_up = 0;
  for (const SourceItem& i : rest) {
    lost += i.kind == SourceItem::Kind::kIssue && i.issue.code == SourceError::kDeviceLost;
    gave_up += i.kind == SourceItem::Kind::kIssue && i.issue.code == SourceError::kGaveUp;
  }
  EXPECT_GE(lost, 2u);
  EXPECT_EQ(gave_up, 1u);
  SourceItem it;
  EXPECT_FALSE(r.src->next(it));
}

TEST(IioDevice, ASilentBufferIsStalled) {
  IioRig r;
  FakeIio& f = r.fake;
  f.buffered(0, "mpu6050");
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_accel_") + "xyz"[a], a, "le:s16/16>>0");
  source::StreamSettings s;
  s.stall_timeout_us = 200000;
  r.open("0", 0.0f, s);
  const auto items = r.take(1);
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].issue.code, SourceError::kStalled);
}

TEST(IioDevice, MissingOrUnusableDevicesFailToStart) {
  FakeIio f;
  source::SystemClock clock;
  iio::IioOptions o;
  o.sysfs_root = f.sys();
  o.dev_root = f.dev();
  std::string error;
  iio::IioBufferStream none("0", SensorId::kImu, o, clock, {});
  EXPECT_FALSE(none.start(error));
  EXPECT_NE(error.find("no such device"), std::string::npos) << error;
  f.put(f.dir(0) + "/name", "bmp280");
  f.put(f.dir(0) + "/in_pressure_input", "100.0");
  iio::IioBufferStream nobuf("bmp280", SensorId::kImu, o, clock, {});
  EXPECT_FALSE(nobuf.start(error));
  EXPECT_NE(error.find("no buffer"), std::string::npos) << error;
  const std::vector<iio::DeviceInfo> list = iio::list_devices(f.sys());
  ASSERT_EQ(list.size(), 1u);
  EXPECT_TRUE(list[0].has_pressure);
  EXPECT_FALSE(list[0].has_buffer);
}

TEST(IioPressure, PolledSysfsInputAndRawWithScale) {
  FakeIio f;
  f.put(f.dir(0) + "/name", "bmp280");
  f.put(f.dir(0) + "/in_pressure_input", "100.123400");
  f.put(f.dir(1) + "/name", "ms5611");
  f.put(f.dir(1) + "/in_pressure_raw", "25000");
  f.put(f.dir(1) + "/in_pressure_scale", "0.004");
  source::ManualClock clock(1000000);
  source::PolledBaroStream input("iio:0", nullptr, std::make_unique<iio::IioPressureChip>("0", f.sys()), 10.0f,
                                 clock, {});
  source::PolledBaroStream raw("iio:ms5611", nullptr, std::make_unique<iio::IioPressureChip>("ms5611", f.sys()),
                               10.0f, clock, {});
  std::string error;
  ASSERT_TRUE(input.start(error)) << error;
  ASSERT_TRUE(raw.start(error)) << error;
  std::deque<SourceItem> a, b;
  for (int i = 0; i < 3; ++i) {
    input.pump(200000, a);
    raw.pump(0, b);
  }
  ASSERT_EQ(a.size(), 3u);
  ASSERT_FALSE(b.empty());
  EXPECT_NEAR(a[0].baro.pressure_hpa, 1001.234, 1e-3);
  EXPECT_NEAR(b[0].baro.pressure_hpa, 1000.0, 1e-3);
  EXPECT_EQ(a[1].baro.t_us - a[0].baro.t_us, 100000);
  // An attribute that cannot be read (here a directory: EISDIR) is an I/O error;
  // a value that is not a number is bad data; a vanished device is lost.
  fs::remove(f.dir(0) + "/in_pressure_input");
  fs::create_directories(f.dir(0) + "/in_pressure_input");
  a.clear();
  input.pump(200000, a);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].issue.code, SourceError::kIoError);
  f.put(f.dir(1) + "/in_pressure_raw", "n/a");
  b.clear();
  raw.pump(200000, b);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].issue.code, SourceError::kBadData);
  fs::remove_all(f.dir(1));
  b.clear();
  raw.pump(200000, b);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].issue.code, SourceError::kDeviceLost);
}


constexpr double kPressureScaleKpa = FakeIio::kPressureScaleKpa;
constexpr int64_t kBaroPeriodNs = 40000000;  // 25 Hz
void make_buffered_baro(FakeIio& f, int n, int scans) { f.buffered_barometer(n, scans, kTs0Ns, kBaroPeriodNs); }

TEST(IioPressure, ABufferedBarometerIsReadLikeTheImu) {
  FakeIio f;
  constexpr int kScans = 20;
  make_buffered_baro(f, 1, kScans);
  source::SystemClock clock;
  iio::IioOptions o;
  o.sysfs_root = f.sys();
  o.dev_root = f.dev();
  o.rate_hz = 25.0f;
  iio::IioBufferStream baro("bmp280", SensorId::kBaro, o, clock, {});
  std::string error;
  ASSERT_TRUE(baro.start(error)) << error;
  EXPECT_EQ(f.get(f.dir(1) + "/scan_elements/in_pressure_en"), "1");
  EXPECT_EQ(f.get(f.dir(1) + "/scan_elements/in_temp_en"), "0");
  EXPECT_EQ(f.get(f.dir(1) + "/scan_elements/in_timestamp_en"), "1");
  EXPECT_EQ(f.get(f.dir(1) + "/buffer/enable"), "1");
  EXPECT_EQ(baro.sensor(), SensorId::kBaro);
  EXPECT_LE(baro.next_due_us(), clock.now_us());  // due at once: read on a schedule, not blocking
  std::deque<SourceItem> items;
  for (int i = 0; i < 50 && items.size() < static_cast<size_t>(kScans); ++i) baro.pump(100000, items);
  ASSERT_EQ(items.size(), static_cast<size_t>(kScans));
  EXPECT_GT(baro.next_due_us(), clock.now_us());  // the next read a few periods on
  for (int k = 0; k < kScans; ++k) {
    ASSERT_EQ(items[k].kind, SourceItem::Kind::kBaro) << items[k].issue.message;
    EXPECT_NEAR(items[k].baro.pressure_hpa, (10000000 - 100 * k) * kPressureScaleKpa * 10.0, 1e-3);
    EXPECT_EQ(items[k].baro.t_us - items[0].baro.t_us, k * kBaroPeriodNs / 1000);  // the scans' own stamps
  }
}

TEST(IioPressure, TheBaroSpecPicksTheBufferWhenThereIsOneElsePolls) {
  // iio:0 the IMU, iio:1 a barometer with a buffer, iio:2 one without.
  FakeIio f;
  f.buffered(0, "mpu6050");
  for (int a = 0; a < 3; ++a) f.channel(0, std::string("in_accel_") + "xyz"[a], a, "be:s16/16>>0");
  f.channel(0, "in_timestamp", 3, "le:s64/64>>0");
  make_buffered_baro(f, 1, 25);
  f.put(f.dir(2) + "/name", "ms5611");
  f.put(f.dir(2) + "/in_pressure_input", "100.5");
  for (const std::string baro : {"iio:1", "iio:2"}) {
    for (int k = 0; k < 100; ++k) {  // each run reads its own second of IMU scans
      std::vector<uint8_t> scan(16, 0);
      put_be16(scan, 4, 16384);
      put_le(scan, 8, static_cast<uint64_t>(kTs0Ns + k * kScanPeriodNs), 8);
      f.write_to(0, scan);
    }
    source::DeviceSpec spec;
    spec.imu = "iio:0";
    spec.baro = baro + ",rate=25";
    spec.iio_sysfs_root = f.sys();
    spec.iio_dev_root = f.dev();
    source::DeviceOpenResult r = source::open_device_source(spec);
    ASSERT_TRUE(r.source) << r.error;
    std::vector<SourceItem> baros;
    SourceItem it;
    size_t imu = 0;
    while ((baros.size() < 5 || imu < 50) && r.source->next(it)) {
      if (it.kind == SourceItem::Kind::kBaro) baros.push_back(it);
      if (it.kind == SourceItem::Kind::kImu) ++imu;
      ASSERT_NE(it.kind, SourceItem::Kind::kIssue) << baro << ": " << it.issue.message;
    }
    ASSERT_GE(baros.size(), 5u) << baro;
    if (baro == "iio:1") {
      // Buffered: the scans' values and their own 40 ms time stamps.
      EXPECT_NEAR(baros[0].baro.pressure_hpa, 1000.0, 1e-3);
      EXPECT_NEAR(baros[1].baro.pressure_hpa, 999.99, 1e-3);
      EXPECT_EQ(baros[4].baro.t_us - baros[0].baro.t_us, 4 * kBaroPeriodNs / 1000);
      EXPECT_EQ(f.get(f.dir(1) + "/buffer/enable"), "1");
    } else {
      EXPECT_NEAR(baros[0].baro.pressure_hpa, 1005.0, 1e-3);  // polled in_pressure_input
    }
  }
}

}  // namespace
}  // namespace kinema
