// MPU-6050 register driver against the register-level simulator: reset and
// configuration registers, FIFO reads converted to SI for a known motion,
// overflow, a misaligned FIFO, and bus errors.
#include <gtest/gtest.h>

#include "drivers/mpu6050/mpu6050.hpp"
#include "drivers/mpu6050/mpu6050_registers.hpp"
#include "tests/drivers/chip_sims.hpp"

namespace kinema {
namespace {

struct Rig {
  source::ManualClock clock{1000000};
  test::InvensenseSim sim{test::mpu6050_layout(), clock, test::wave_motion()};
  test::SimBus bus;
  mpu6050::Mpu6050 chip{bus, mpu6050::kAddressAd0Low, clock};
  Rig() {
    bus.attach(mpu6050::kAddressAd0Low, &sim);
    clock.on_advance = [this](int64_t t) { sim.sync(t); };
  }
};

/// One LSB at +-4 g is 0.0012 m/s^2, at +-1000 deg/s 0.00053 rad/s; rounding
/// in the simulator adds half of that.
constexpr float kAccelTol = 0.002f;
constexpr float kGyroTol = 0.001f;

void expect_motion(const ImuSample& s, double t_s) {
  const test::Motion m = test::wave_motion();
  const Vec3 a = m.accel_mps2(t_s), g = m.gyro_rps(t_s);
  EXPECT_NEAR(s.accel_mps2.x, a.x, kAccelTol);
  EXPECT_NEAR(s.accel_mps2.y, a.y, kAccelTol);
  EXPECT_NEAR(s.accel_mps2.z, a.z, kAccelTol);
  EXPECT_NEAR(s.gyro_rps.x, g.x, kGyroTol);
  EXPECT_NEAR(s.gyro_rps.y, g.y, kGyroTol);
  EXPECT_NEAR(s.gyro_rps.z, g.z, kGyroTol);
}

TEST(Mpu6050Driver, ResetsAndConfiguresRangeRateAndLowPass) {
  Rig r;
  // The part starts asleep (PWR_MGMT_1 reset value 0x40): no samples.
  r.clock.advance(100000);
  EXPECT_TRUE(r.sim.produced_us.empty());
  source::ImuChipConfig cfg;
  cfg.rate_hz = 200.0f;
  cfg.accel_range_g = 4.0f;
  cfg.gyro_range_dps = 1000.0f;
  std::string error;
  ASSERT_TRUE(r.chip.init(cfg, error)) << error;
  EXPECT_EQ(r.sim.device_resets, 1u);
  EXPECT_EQ(r.sim.reg_value(0, mpu6050::reg::kSmplrtDiv), 4);          // 1 kHz / (1 + 4)
  EXPECT_EQ(r.sim.reg_value(0, mpu6050::reg::kConfig), 2);             // 98 Hz <= 100 Hz
  EXPECT_EQ(r.sim.reg_value(0, mpu6050::reg::kAccelConfig), 1 << 3);   // +-4 g
  EXPECT_EQ(r.sim.reg_value(0, mpu6050::reg::kGyroConfig), 2 << 3);    // +-1000 deg/s
  EXPECT_EQ(r.sim.reg_value(0, mpu6050::reg::kFifoEn), 0x78);
  EXPECT_EQ(r.sim.reg_value(0, mpu6050::reg::kPwrMgmt1), 0x01);
  EXPECT_FLOAT_EQ(r.chip.rate_hz(), 200.0f);
  EXPECT_EQ(r.chip.fifo_capacity_samples(), 85u);
}

TEST(Mpu6050Driver, FifoGivesTheKnownMotionInSiUnits) {
  Rig r;
  source::ImuChipConfig cfg;
  cfg.rate_hz = 100.0f;
  std::string error;
  ASSERT_TRUE(r.chip.init(cfg, error)) << error;
  r.sim.produced_us.clear();
  std::vector<ImuSample> out;
  for (int k = 0; k < 10; ++k) {
    r.clock.advance(50000);  // 5 samples per read
    ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  }
  ASSERT_EQ(out.size(), r.sim.produced_us.size());
  ASSERT_EQ(out.size(), 50u);
  for (size_t i = 0; i < out.size(); ++i) expect_motion(out[i], r.sim.produced_us[i] * 1e-6);
}

TEST(Mpu6050Driver, OverflowResetsTheFifoAndReturnsNothing) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.clock.advance(2000000);  // 200 samples into an 85-sample FIFO
  std::vector<ImuSample> out;
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOverflow);
  EXPECT_TRUE(out.empty());
  EXPECT_NE(error.find("overflow"), std::string::npos) << error;
  EXPECT_EQ(r.sim.fifo_size(), 0u);
  // The overflow flag was cleared (read) and the FIFO restarted: good data again.
  const size_t before = r.sim.produced_us.size();
  r.clock.advance(100000);
  ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  ASSERT_EQ(out.size(), r.sim.produced_us.size() - before);
  for (size_t i = 0; i < out.size(); ++i) expect_motion(out[i], r.sim.produced_us[before + i] * 1e-6);
}

TEST(Mpu6050Driver, MisalignedFifoIsDroppedNotDecoded) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.sim.misalign_next = true;
  r.clock.advance(30000);
  std::vector<ImuSample> out;
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kBadData);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(r.sim.fifo_size(), 0u);
}

TEST(Mpu6050Driver, AStuckFifoIsDroppedNotDecoded) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.clock.advance(50000);
  r.sim.stuck_fifo_bytes = 120;  // FIFO_COUNT says 10 frames and never drops; FIFO_R_W gives 0xFF
  std::vector<ImuSample> out;
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kBadData);
  EXPECT_NE(error.find("FIFO stuck"), std::string::npos) << error;
  EXPECT_TRUE(out.empty());
  EXPECT_GE(r.sim.fifo_resets, 2u);  // reset, which does not help it
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kBadData);
  EXPECT_TRUE(out.empty());
}

TEST(Mpu6050Driver, BusErrorsAreReportedWithoutPartialSamples) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.clock.advance(50000);
  std::vector<ImuSample> out;
  r.bus.fail_next(1, EIO);
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kIoError);
  EXPECT_NE(error.find("Input/output error"), std::string::npos) << error;
  EXPECT_TRUE(out.empty());
  r.bus.unplugged = true;
  EXPECT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kIoError);
  EXPECT_TRUE(i2c::is_absent_error(r.bus.last_error()));
  EXPECT_FALSE(r.chip.init({}, error));
}

TEST(Mpu6050Driver, WrongWhoAmIIsRefused) {
  source::ManualClock clock;
  test::InvensenseSim sim(test::mpu9250_layout(), clock, test::wave_motion());  // answers 0x71
  test::SimBus bus;
  bus.attach(0x68, &sim);
  mpu6050::Mpu6050 chip(bus, 0x68, clock);
  std::string error;
  EXPECT_FALSE(chip.init({}, error));
  EXPECT_NE(error.find("WHO_AM_I"), std::string::npos) << error;
  EXPECT_EQ(mpu6050::Mpu6050::who_am_i(bus, 0x68), 0x71);
  EXPECT_EQ(mpu6050::Mpu6050::who_am_i(bus, 0x69), -1);
}

}  // namespace
}  // namespace kinema
