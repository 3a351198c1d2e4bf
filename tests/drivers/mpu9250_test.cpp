// MPU-9250 with its AK8963: accelerometer low-pass, the magnetometer behind
// the bypass, sensitivity adjustment and axis turn, magnetic overflow.
#include <gtest/gtest.h>

#include "drivers/mpu6050/mpu6050_registers.hpp"
#include "drivers/mpu9250/mpu9250.hpp"
#include "drivers/mpu9250/mpu9250_registers.hpp"
#include "tests/drivers/chip_sims.hpp"

namespace kinema {
namespace {

struct Rig {
  source::ManualClock clock{1000000};
  test::Motion motion = test::wave_motion();
  test::InvensenseSim sim{test::mpu9250_layout(), clock, motion};
  test::Ak8963Sim mag{sim, clock, motion};
  test::SimBus bus;
  mpu9250::Mpu9250 chip{bus, 0x68, clock};
  Rig() {
    bus.attach(0x68, &sim);
    bus.attach(0x0C, &mag);
    clock.on_advance = [this](int64_t t) { sim.sync(t); };
  }
};

/// 0.15 uT per LSB, adjusted by up to ~20 %, plus rounding.
constexpr float kMagTol = 0.1f;

TEST(Mpu9250Driver, ReadsAccelGyroAndTheMagnetometerInTheDeviceFrame) {
  Rig r;
  std::string error;
  // Without the bypass the AK8963 does not answer.
  EXPECT_EQ(mpu6050::Mpu6050::who_am_i(r.bus, 0x0C), -1);
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  EXPECT_TRUE(r.chip.has_mag());
  EXPECT_EQ(r.sim.reg_value(0, mpu9250::reg::kAccelConfig2), 3);  // 44.8 Hz
  EXPECT_EQ(r.chip.fifo_capacity_samples(), 42u);
  std::vector<ImuSample> out;
  int with_mag = 0;
  for (int k = 0; k < 10; ++k) {
    r.clock.advance(20000);
    const size_t first = out.size();
    ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
    for (size_t i = first; i < out.size(); ++i) {
      if (!out[i].has_mag) continue;
      ++with_mag;
      EXPECT_EQ(i, out.size() - 1);  // rides on the newest sample
      const Vec3 truth = r.motion.mag_ut(0);
      EXPECT_NEAR(out[i].mag_ut.x, truth.x, kMagTol);
      EXPECT_NEAR(out[i].mag_ut.y, truth.y, kMagTol);
      EXPECT_NEAR(out[i].mag_ut.z, truth.z, kMagTol);
    }
  }
  EXPECT_EQ(with_mag, 10);
  EXPECT_EQ(out.size(), 20u);
}

TEST(Mpu9250Driver, MagneticOverflowDropsOnlyThatReading) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  r.mag.overflow_next = true;
  r.clock.advance(20000);
  std::vector<ImuSample> out;
  ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  ASSERT_FALSE(out.empty());
  EXPECT_FALSE(out.back().has_mag);
  r.clock.advance(20000);
  ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  EXPECT_TRUE(out.back().has_mag);
  std::vector<source::ChipNotice> n;
  r.chip.take_notices(n);
  ASSERT_EQ(n.size(), 1u);  // reported, as bad data
  EXPECT_EQ(n[0].code, source::SourceError::kBadData);
  EXPECT_NE(n[0].message.find("HOFL"), std::string::npos) << n[0].message;
}

TEST(Mpu9250Driver, WithoutMagnetometerWhenAskedOrAbsent) {
  Rig r;
  source::ImuChipConfig cfg;
  cfg.mag = false;
  std::string error;
  ASSERT_TRUE(r.chip.init(cfg, error)) << error;
  EXPECT_FALSE(r.chip.has_mag());
  test::SimBus bare;
  bare.attach(0x68, &r.sim);
  mpu9250::Mpu9250 alone(bare, 0x68, r.clock);
  ASSERT_TRUE(alone.init({}, error)) << error;  // the IMU goes on without it
  EXPECT_FALSE(alone.has_mag());
  std::vector<source::ChipNotice> n;
  alone.take_notices(n);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NE(n[0].message.find("AK8963"), std::string::npos) << n[0].message;
  EXPECT_NE(n[0].message.find("magnetometer off"), std::string::npos) << n[0].message;
}

TEST(Mpu9250Driver, AMagnetometerThatStopsAnsweringIsReportedOnceAndTheImuGoesOn) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init({}, error)) << error;
  std::vector<ImuSample> out;
  r.clock.advance(20000);
  ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
  EXPECT_TRUE(out.back().has_mag);
  r.bus.detach(0x0C);
  for (int k = 0; k < 3; ++k) {
    out.clear();
    r.clock.advance(20000);
    ASSERT_EQ(r.chip.read_fifo(out, error), source::ChipStatus::kOk) << error;
    EXPECT_EQ(out.size(), 2u);
    EXPECT_FALSE(out.back().has_mag);
  }
  std::vector<source::ChipNotice> n;
  r.chip.take_notices(n);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].code, source::SourceError::kIoError);
  EXPECT_NE(n[0].message.find("stopped answering"), std::string::npos) << n[0].message;
}

}  // namespace
}  // namespace kinema
