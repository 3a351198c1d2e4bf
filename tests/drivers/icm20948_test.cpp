// ICM-20948 register driver against the banked simulator.
#include <gtest/gtest.h>

#include "drivers/icm20948/icm20948.hpp"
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

}  // namespace
}  // namespace kinema
