// BMP280: the datasheet's worked example for the integer compensation, and
// the register driver against the simulated chip.
#include <gtest/gtest.h>

#include "drivers/bmp280/bmp280.hpp"
#include "drivers/bmp280/bmp280_compensation.hpp"
#include "tests/drivers/chip_sims.hpp"

namespace kinema {
namespace {

// BST-BMP280-DS001 rev 1.14 §3.12 (the worked example of the compensation):
// trimming parameters of a sample part, adc_T = 519888, adc_P = 415148 give
// t_fine = 128422, T = 25.08 degC and p = 100653.27 Pa. The table carries
// t_fine with its fraction (128422.287); the integer code truncates it, which
// moves p by 0.013 Pa, so the integer result is 100653.25 Pa (Q24.8 25767233).
constexpr int32_t kExampleAdcT = 519888;
constexpr int32_t kExampleAdcP = 415148;
constexpr int32_t kExampleTFine = 128422;
constexpr int32_t kExampleTCentiDeg = 2508;
constexpr double kExamplePressurePa = 100653.27;
constexpr uint32_t kExampleQ24_8 = 25767233;
/// The table's two decimals plus the truncated t_fine.
constexpr double kExampleTolPa = 0.02;

TEST(Bmp280Compensation, DatasheetWorkedExample) {
  const bmp280::Calibration c = test::bmp280_example_calibration();
  int32_t t_fine = 0;
  EXPECT_EQ(bmp280::compensate_temperature(c, kExampleAdcT, t_fine), kExampleTCentiDeg);
  EXPECT_EQ(t_fine, kExampleTFine);
  const uint32_t q = bmp280::compensate_pressure_q24_8(c, kExampleAdcP, t_fine);
  EXPECT_NEAR(q / 256.0, kExamplePressurePa, kExampleTolPa);
  EXPECT_EQ(q, kExampleQ24_8);
  // The floating-point formula of §8.1 (the simulator's, independent code) agrees.
  EXPECT_NEAR(test::bmp280_pressure_double(c, kExampleAdcT, kExampleAdcP), kExamplePressurePa, kExampleTolPa);
}

TEST(Bmp280Compensation, ParsesCalibrationLittleEndian) {
  const uint8_t bytes[24] = {0x70, 0x6B, 0x43, 0x67, 0x18, 0xFC, 0x7D, 0x8E, 0x43, 0xD6, 0xD0, 0x0B,
                             0x27, 0x0B, 0x8C, 0x00, 0xF9, 0xFF, 0x8C, 0x3C, 0xF8, 0xC6, 0x70, 0x17};
  const bmp280::Calibration c = bmp280::parse_calibration(bytes);
  const bmp280::Calibration e = test::bmp280_example_calibration();
  EXPECT_EQ(c.dig_t1, e.dig_t1);
  EXPECT_EQ(c.dig_t2, e.dig_t2);
  EXPECT_EQ(c.dig_t3, e.dig_t3);
  EXPECT_EQ(c.dig_p1, e.dig_p1);
  EXPECT_EQ(c.dig_p2, e.dig_p2);
  EXPECT_EQ(c.dig_p6, e.dig_p6);
  EXPECT_EQ(c.dig_p8, e.dig_p8);
  EXPECT_EQ(c.dig_p9, e.dig_p9);
}

struct Bmp280Rig {
  source::ManualClock clock{1000000};
  test::Bmp280Sim sim{clock, test::wave_motion()};
  test::SimBus bus;
  bmp280::Bmp280 chip{bus, 0x76, clock};
  Bmp280Rig() { bus.attach(0x76, &sim); }
};

/// Quantisation of the simulated ADC (1 count ~ 0.0016 hPa at x16) plus rounding.
constexpr double kPressureTolHpa = 0.005;

TEST(Bmp280Driver, ConfiguresNormalModeAndReadsTheTruePressure) {
  Bmp280Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init(25.0f, error)) << error;
  EXPECT_STREQ(r.chip.chip_name(), "BMP280");
  // osrs_t x2, osrs_p x16, normal mode; IIR 16, t_sb 0.5 ms (§3.4 table 7).
  EXPECT_EQ(r.sim.ctrl(), (0x02 << 5) | (0x05 << 2) | 0x03);
  EXPECT_EQ(r.sim.config(), (0 << 5) | (0x04 << 2));
  EXPECT_NEAR(r.chip.rate_hz(), 26.1f, 0.3f);
  for (int i = 0; i < 5; ++i) {
    r.clock.advance(40000);
    float p = 0;
    ASSERT_EQ(r.chip.read(p, error), source::ChipStatus::kOk) << error;
    EXPECT_NEAR(p, r.sim.last_true_hpa, kPressureTolHpa);
    EXPECT_NEAR(r.chip.temperature_c(), 25.08f, 0.01f);
  }
}

TEST(Bmp280Driver, RefusesAnotherChipAndReportsNack) {
  Bmp280Rig r;
  r.sim.chip_id = 0x55;
  std::string error;
  EXPECT_FALSE(r.chip.init(25.0f, error));
  EXPECT_NE(error.find("chip id"), std::string::npos) << error;
  r.bus.unplugged = true;
  EXPECT_FALSE(r.chip.init(25.0f, error));
  EXPECT_NE(error.find("no acknowledge"), std::string::npos) << error;
}

TEST(Bmp280Driver, SkippedMeasurementIsNotReadyAndEioIsAnError) {
  Bmp280Rig r;
  std::string error;
  float p = 0;
  // Before configuration the data registers hold their reset value 0x80000.
  EXPECT_EQ(r.chip.read(p, error), source::ChipStatus::kNotReady);
  ASSERT_TRUE(r.chip.init(25.0f, error)) << error;
  r.bus.fail_next(1, EIO);
  EXPECT_EQ(r.chip.read(p, error), source::ChipStatus::kIoError);
  EXPECT_EQ(r.chip.read(p, error), source::ChipStatus::kOk) << error;
}

TEST(Bmp280Driver, NvmCopyThatNeverEndsFailsInit) {
  Bmp280Rig r;
  r.sim.nvm_busy_reads = 1000;
  std::string error;
  EXPECT_FALSE(r.chip.init(25.0f, error));
  EXPECT_NE(error.find("im_update"), std::string::npos) << error;
}

}  // namespace
}  // namespace kinema
