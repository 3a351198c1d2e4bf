// ICM-20948 register driver against the banked simulator, with the AK09916
// magnetometer behind the simulated chip's own I2C master.
#include <gtest/gtest.h>

#include <deque>

#include "drivers/icm20948/icm20948.hpp"
#include "drivers/source/register_streams.hpp"
#include "tests/drivers/chip_sims.hpp"

namespace kinema {
namespace {

struct Rig {
  source::ManualClock clock{1000000};
  test::InvensenseSim sim{test::icm20948_layout(), clock, test::wave_motion()};
  test::SimBus bus;
  icm20948::Icm20948 chip{bus, 0x69, clock};
  Rig() {
    bus.attach(0x69, &sim);
    clock.on_advance = [this](int64_t t) { sim.sync(t); };
  }
};

TEST(Icm20948Driver, ConfiguresBank2AndReadsTheMotion) {
  Rig r;
  source::ImuChipConfig cfg;
  cfg.rate_hz = 100.0f;
  cfg.accel_range_g = 8.0f;
  cfg.gyro_range_dps = 500.0f;
  std::string error;
  ASSERT_TRUE(r.chip.init(cfg, error)) << error;
  EXPECT_EQ(r.sim.reg_value(2, 0x00), 10);                        // 1.1 kHz / 11 = 100 Hz
  EXPECT_EQ(r.sim.reg_value(2, 0x01) & 0x07, (1 << 1) | 1);       // +-500 deg/s, DLPF on
  EXPECT_EQ((r.sim.reg_value(2, 0x01) >> 3) & 7, 4);              // 23.9 Hz: widest at or below 50 Hz
  EXPECT_EQ(r.sim.reg_value(2, 0x14) & 0x07, (2 << 1) | 1);       // +-8 g
  EXPECT_EQ((r.sim.reg_value(2, 0x11) | r.sim.reg_value(2, 0x10) << 8), 10);
  EXPECT_EQ(r.sim.reg_value(0, 0x67), 0x1E);
  EXPECT_FLOAT_EQ(r.chip.rate_hz(), 100.0f);
  r.sim.produced_us.clear();
  std::vector<ImuSample> out;
  for (int k = 0; k < 5; ++k) {
    r.clock.advance(100000);
    ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  }
  ASSERT_EQ(out.size(), r.sim.produced_us.size());
  const test::Motion m = test::wave_motion();
  for (size_t i = 0; i < out.size(); ++i) {
    const double t = r.sim.produced_us[i] * 1e-6;
    EXPECT_NEAR(out[i].accel_mps2.x, m.accel_mps2(t).x, 0.003f);
    EXPECT_NEAR(out[i].accel_mps2.z, m.accel_mps2(t).z, 0.003f);
    EXPECT_NEAR(out[i].gyro_rps.z, m.gyro_rps(t).z, 0.0005f);
  }
}

TEST(Icm20948Driver, OverflowFlagInBank0ResetsTheFifo) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.clock.advance(1000000);  // 100 samples > 42
  std::vector<ImuSample> out;
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOverflow);
  EXPECT_TRUE(out.empty());
  EXPECT_GE(r.sim.fifo_resets, 2u);
  r.clock.advance(50000);
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  EXPECT_EQ(out.size(), 5u);
}

TEST(Icm20948Driver, ABusErrorForgetsTheBankAndRecovers) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.clock.advance(30000);
  std::vector<ImuSample> out;
  r.bus.fail_next(1, EREMOTEIO);
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kIoError);
  EXPECT_NE(error.find("no acknowledge"), std::string::npos) << error;
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  EXPECT_EQ(out.size(), 3u);
  EXPECT_EQ(icm20948::Icm20948::who_am_i(r.bus, 0x69), 0xEA);
}

/// A slowly turning horizontal field with a steady vertical part, uT: known
/// at every instant, so each reading can be checked against its own time.
test::Motion turning_field() {
  test::Motion m = test::wave_motion();
  m.mag_ut = [](double t) {
    return Vec3(static_cast<float>(30.0 * std::cos(0.5 * t)), static_cast<float>(30.0 * std::sin(0.5 * t)), -40.0f);
  };
  return m;
}

/// The ICM-20948 with its AK09916 on the auxiliary bus.
struct MagRig {
  source::ManualClock clock{1000000};
  test::InvensenseSim sim{test::icm20948_layout(), clock, turning_field()};
  test::Ak09916Sim ak{[this] { return sim.bus_time_us(); }, turning_field()};
  test::SimBus bus;
  icm20948::Icm20948 chip{bus, 0x68, clock};
  MagRig() {
    bus.attach(0x68, &sim);
    sim.aux = &ak;
    clock.on_advance = [this](int64_t t) { sim.sync(t); };
  }
  /// The samples of one FIFO read `us` from now (which must succeed).
  std::vector<ImuSample> read_after(int64_t us) {
    clock.advance(us);
    std::vector<ImuSample> out;
    std::string error;
    EXPECT_EQ(chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
    return out;
  }
  std::vector<source::ChipNotice> notices() {
    std::vector<source::ChipNotice> n;
    chip.take_notices(n);
    return n;
  }
};

// 0.15 uT per LSB, and the reading is at most one magnetometer period (10 ms)
// older than its frame: 30 uT * 0.5 rad/s * 10 ms.
constexpr float kMagTolUt = 0.075f + 0.15f;

TEST(Icm20948Magnetometer, ReadThroughTheI2cMasterIntoTheFifoInSiUnitsAndTheImuFrame) {
  MagRig r;
  source::ImuChipConfig cfg;
  cfg.rate_hz = 100.0f;
  std::string error;
  ASSERT_TRUE(r.chip.init(cfg, error)) << error;
  EXPECT_TRUE(r.notices().empty());
  EXPECT_TRUE(r.chip.has_mag());
  EXPECT_EQ(r.ak.soft_resets, 1u);
  EXPECT_EQ(r.ak.mode(), 0x08);  // continuous mode 4, 100 Hz: the fastest not above the IMU's 100 Hz
  EXPECT_FLOAT_EQ(r.chip.mag_rate_hz(), 100.0f);
  EXPECT_EQ(r.sim.reg_value(3, 0x03), 0x8C);  // I2C_SLV0_ADDR: read from 0x0C
  EXPECT_EQ(r.sim.reg_value(3, 0x04), 0x10);  // I2C_SLV0_REG: from ST1
  EXPECT_EQ(r.sim.reg_value(3, 0x05), 0x89);  // I2C_SLV0_CTRL: on, 9 bytes (ST1..ST2)
  EXPECT_EQ(r.sim.reg_value(0, 0x66), 0x01);  // FIFO_EN_1: SLV_0 into the FIFO
  EXPECT_EQ(r.chip.fifo_capacity_samples(), 512u / 21u);
  r.sim.produced_us.clear();
  std::vector<ImuSample> out;
  for (int k = 0; k < 10; ++k) {
    r.clock.advance(100000);
    ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  }
  ASSERT_EQ(out.size(), r.sim.produced_us.size());
  const test::Motion m = turning_field();
  size_t with_mag = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const double t = r.sim.produced_us[i] * 1e-6;
    EXPECT_NEAR(out[i].accel_mps2.x, m.accel_mps2(t).x, 0.003f);  // the frame is not shifted by the mag bytes
    EXPECT_NEAR(out[i].gyro_rps.z, m.gyro_rps(t).z, 0.001f);
    if (!out[i].has_mag) continue;
    ++with_mag;
    const Vec3 want = m.mag_ut(t);
    EXPECT_NEAR(out[i].mag_ut.x, want.x, kMagTolUt) << i;
    EXPECT_NEAR(out[i].mag_ut.y, want.y, kMagTolUt) << i;
    EXPECT_NEAR(out[i].mag_ut.z, want.z, kMagTolUt) << i;
  }
  // Each magnetometer measurement reaches exactly one frame (ST2 read releases it).
  size_t measured = 0;
  for (int64_t t : r.ak.measured_us) measured += t > r.sim.produced_us.front() - 10000 && t <= r.sim.produced_us.back();
  EXPECT_NEAR(static_cast<double>(with_mag), static_cast<double>(measured), 1.0);
  EXPECT_GE(with_mag, out.size() * 9 / 10);
}

TEST(Icm20948Magnetometer, ModeIsTheFastestNotAboveTheImuRate) {
  const std::pair<float, uint8_t> cases[] = {{200.0f, 0x08}, {60.0f, 0x06}, {30.0f, 0x04}, {12.0f, 0x02}, {5.0f, 0x02}};
  for (const auto& c : cases) {
    MagRig r;
    source::ImuChipConfig cfg;
    cfg.rate_hz = c.first;
    std::string error;
    ASSERT_TRUE(r.chip.init(cfg, error)) << error;
    EXPECT_EQ(r.ak.mode(), c.second) << c.first << " Hz";
  }
}

TEST(Icm20948Magnetometer, OverflowDropsThatReadingWithANotice) {
  MagRig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.read_after(50000);
  r.ak.overflow_next = true;
  const std::vector<ImuSample> out = r.read_after(100000);
  EXPECT_EQ(r.chip.mag_overflows(), 1u);
  size_t with_mag = 0;
  for (const ImuSample& s : out) with_mag += s.has_mag;
  EXPECT_GE(with_mag, 7u);
  EXPECT_LT(with_mag, out.size());
  const auto n = r.notices();
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].code, source::SourceError::kBadData);
  EXPECT_NE(n[0].message.find("HOFL"), std::string::npos) << n[0].message;
}

TEST(Icm20948Magnetometer, AMagnetometerThatStopsAnsweringIsDroppedAndTheImuGoesOn) {
  MagRig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.read_after(100000);
  r.ak.answering = false;
  std::vector<ImuSample> out;
  for (int k = 0; k < 5; ++k) {
    out = r.read_after(100000);
    EXPECT_EQ(out.size(), 10u);  // accelerometer and gyroscope go on
    if (k > 0) {
      for (const ImuSample& s : out) EXPECT_FALSE(s.has_mag);  // no stale repeats
    }
  }
  auto n = r.notices();
  ASSERT_EQ(n.size(), 1u);  // one ERROR for the outage, not one per read
  EXPECT_EQ(n[0].code, source::SourceError::kIoError);
  EXPECT_NE(n[0].message.find("I2C_SLV0_NACK"), std::string::npos) << n[0].message;
  // It answers again: readings come back (the frames of the batch that saw
  // the last NACK are still dropped).
  r.ak.answering = true;
  r.read_after(100000);
  out = r.read_after(100000);
  size_t with_mag = 0;
  for (const ImuSample& s : out) with_mag += s.has_mag;
  EXPECT_GE(with_mag, 9u);
}

TEST(Icm20948Magnetometer, AbsentAtInitTheImuRunsWithoutItAndSaysSo) {
  Rig r;  // nothing on the auxiliary bus
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  EXPECT_FALSE(r.chip.has_mag());
  std::vector<source::ChipNotice> n;
  r.chip.take_notices(n);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NE(n[0].message.find("does not answer"), std::string::npos) << n[0].message;
  EXPECT_EQ(r.sim.reg_value(0, 0x03) & 0x20, 0);  // USER_CTRL: the I2C master off again
  EXPECT_EQ(r.sim.reg_value(0, 0x66), 0x00);
  r.clock.advance(100000);
  std::vector<ImuSample> out;
  ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  EXPECT_EQ(out.size(), 10u);
}

TEST(Icm20948Magnetometer, TheStreamReportsTheLossAsAnErrorAndKeepsTheImuSamples) {
  source::ManualClock clock{1000000};
  test::InvensenseSim sim{test::icm20948_layout(), clock, turning_field()};
  test::Ak09916Sim ak{[&] { return sim.bus_time_us(); }, turning_field()};
  sim.aux = &ak;
  clock.on_advance = [&](int64_t t) { sim.sync(t); };
  auto bus = std::make_unique<test::SimBus>();
  bus->attach(0x68, &sim);
  auto chip = std::make_unique<icm20948::Icm20948>(*bus, 0x68, clock);
  source::ImuChipConfig cfg;
  source::RegisterImuStream stream("ICM-20948 sim", std::move(bus), std::move(chip), nullptr, cfg, clock, {});
  std::string error;
  ASSERT_TRUE(stream.start(error)) << error;
  EXPECT_TRUE(stream.has_mag());
  std::deque<source::SourceItem> items;
  for (int k = 0; k < 50; ++k) stream.pump(100000, items);
  ak.answering = false;
  for (int k = 0; k < 50; ++k) stream.pump(100000, items);
  size_t imu = 0, mag_before = 0, mag_after = 0, errors = 0;
  bool lost = false;
  int64_t last_t = INT64_MIN;
  for (const source::SourceItem& it : items) {
    if (it.kind == source::SourceItem::Kind::kIssue) {
      EXPECT_EQ(it.issue.code, source::SourceError::kIoError) << it.issue.message;
      ++errors;
      lost = true;
      continue;
    }
    ASSERT_EQ(it.kind, source::SourceItem::Kind::kImu);
    EXPECT_GT(it.imu.t_us, last_t);
    last_t = it.imu.t_us;
    ++imu;
    (lost ? mag_after : mag_before) += it.imu.has_mag;
  }
  EXPECT_EQ(errors, 1u);
  EXPECT_GT(mag_before, 40u);
  EXPECT_LE(mag_after, 5u);     // at most the poll that was under way
  EXPECT_GE(imu, 95u);          // 1 s of 100 Hz, nothing lost
}

}  // namespace
}  // namespace kinema
