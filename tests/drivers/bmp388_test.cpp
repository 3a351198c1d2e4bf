// BMP388 register driver against the simulator: calibration parsing, rate
// and oversampling choice, data-ready, configuration errors.
#include <gtest/gtest.h>

#include "drivers/bmp388/bmp388.hpp"
#include "tests/drivers/chip_sims.hpp"

namespace kinema {
namespace {

struct Rig {
  source::ManualClock clock{1000000};
  test::Bmp388Sim sim{clock, test::wave_motion()};
  test::SimBus bus;
  bmp388::Bmp388 chip{bus, 0x77, clock};
  Rig() { bus.attach(0x77, &sim); }
};

TEST(Bmp388Driver, ReadsTheTruePressureAtTheChosenRate) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init(25.0f, error)) << error;
  EXPECT_FLOAT_EQ(r.chip.rate_hz(), 25.0f);
  EXPECT_EQ(r.sim.odr(), 3);  // 200 / 2^3
  // x16 pressure, x1 temperature: 234 + 392 + 16*2020 + 163 + 2020 = 35.1 ms < 40 ms.
  EXPECT_EQ(r.sim.osr(), 4);
  for (int i = 0; i < 5; ++i) {
    r.clock.advance(40000);
    float p = 0;
    ASSERT_EQ(r.chip.read(p, error), source::ChipStatus::kOk) << error;
    EXPECT_NEAR(p, r.sim.last_true_hpa, 0.01);
  }
  EXPECT_GT(r.chip.temperature_c(), 0.0f);
  EXPECT_LT(r.chip.temperature_c(), 60.0f);
}

TEST(Bmp388Driver, FasterRateTakesLessOversampling) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init(100.0f, error)) << error;
  EXPECT_EQ(r.sim.odr(), 1);
  // x4 would take 234 + 392 + 4*2020 + 163 + 2020 = 10.9 ms > 10 ms; x2 takes 6.8 ms.
  EXPECT_EQ(r.sim.osr(), 1);
}

TEST(Bmp388Driver, ConfigurationErrorAndNotReady) {
  Rig r;
  std::string error;
  r.sim.conf_error = true;
  EXPECT_FALSE(r.chip.init(25.0f, error));
  EXPECT_NE(error.find("ERR_REG"), std::string::npos) << error;
  r.sim.conf_error = false;
  ASSERT_TRUE(r.chip.init(25.0f, error)) << error;
  r.sim.drdy = false;
  float p = 0;
  EXPECT_EQ(r.chip.read(p, error), source::ChipStatus::kNotReady);
}

TEST(Bmp388Compensation, CalibrationBytesParse) {
  const bmp388::NvmCalibration n = test::Bmp388Sim::nvm();
  uint8_t b[21];
  test::SimBus bus;
  source::ManualClock clock;
  test::Bmp388Sim sim(clock, test::Motion());
  bus.attach(0x76, &sim);
  i2c::RegisterDevice dev(bus, 0x76);
  ASSERT_EQ(dev.read(0x31, b, sizeof b), 0);
  const bmp388::NvmCalibration p = bmp388::parse_calibration(b);
  EXPECT_EQ(p.t1, n.t1);
  EXPECT_EQ(p.t3, n.t3);
  EXPECT_EQ(p.p1, n.p1);
  EXPECT_EQ(p.p5, n.p5);
  EXPECT_EQ(p.p8, n.p8);
  EXPECT_EQ(p.p9, n.p9);
  EXPECT_EQ(p.p11, n.p11);
  const bmp388::Calibration c = bmp388::scale_calibration(p);
  // §9.1: PAR_T1 = NVM_PAR_T1 * 2^8, PAR_P5 = NVM_PAR_P5 * 2^3.
  EXPECT_DOUBLE_EQ(c.t1, n.t1 * 256.0);
  EXPECT_DOUBLE_EQ(c.p5, n.p5 * 8.0);
  EXPECT_DOUBLE_EQ(c.p1, (n.p1 - 16384.0) / 1048576.0);
}

}  // namespace
}  // namespace kinema
