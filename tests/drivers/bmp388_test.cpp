// BMP388 register driver against the simulator: calibration parsing, rate
// and oversampling choice, data-ready, configuration errors, and the FIFO
// (bursts of pressure + temperature frames, sensor time, config frames,
// overflow), alone and through the barometer stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>

#include "drivers/bmp388/bmp388.hpp"
#include "drivers/source/register_streams.hpp"
#include "tests/drivers/chip_sims.hpp"

namespace kinema {
namespace {

struct Rig {
  source::ManualClock clock{1000000};
  test::Bmp388Sim sim{clock, test::wave_motion()};
  test::SimBus bus;
  bmp388::Bmp388 chip{bus, 0x77, clock};
  Rig() {
    bus.attach(0x77, &sim);
    clock.on_advance = [this](int64_t t) { sim.sync(t); };
  }
};

/// Compensation error of the register path (the simulator bisects adc_P).
constexpr double kHpaTol = 0.005;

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

TEST(Bmp388Fifo, BurstsGiveEveryMeasurementOfTheRampInOrder) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init(25.0f, error)) << error;
  EXPECT_TRUE(r.chip.has_fifo());
  EXPECT_EQ(r.sim.fifo_config_1(), 0x1F);  // on, stop on full, sensor time, pressure, temperature
  EXPECT_EQ(r.sim.fifo_flushes, 1u);       // emptied at start
  EXPECT_EQ(r.chip.fifo_capacity_samples(), 73u);
  std::vector<float> p;
  for (int k = 0; k < 6; ++k) {
    r.clock.advance(170000);
    ASSERT_EQ(r.chip.read_fifo(p, error), source::ChipStatus::kOk) << error;
  }
  ASSERT_EQ(p.size(), r.sim.measured_hpa.size());
  EXPECT_EQ(p.size(), 25u);  // 1.02 s at 25 Hz
  for (size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p[i], r.sim.measured_hpa[i], kHpaTol) << i;
  EXPECT_EQ(r.sim.fifo_size(), 0u);
  // The sensor-time frame after the last one: the chip's counter at that measurement.
  EXPECT_EQ(r.chip.sensor_time(), static_cast<uint32_t>(r.sim.measured_us.back() / 40) & 0xFFFFFFu);
}

TEST(Bmp388Fifo, OverflowKeepsWhatItHeldFlushesAndGoesOn) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init(25.0f, error)) << error;
  r.clock.advance(4000000);  // 100 measurements; 73 frames fit
  std::vector<float> p;
  EXPECT_EQ(r.chip.read_fifo(p, error), source::ChipStatus::kOverflow);
  EXPECT_NE(error.find("FIFO full"), std::string::npos) << error;
  ASSERT_EQ(p.size(), 73u);  // stop on full: the oldest, whole and in order
  for (size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p[i], r.sim.measured_hpa[i], kHpaTol) << i;
  EXPECT_EQ(r.sim.fifo_flushes, 2u);
  EXPECT_EQ(r.sim.fifo_size(), 0u);
  p.clear();
  r.clock.advance(200000);
  ASSERT_EQ(r.chip.read_fifo(p, error), source::ChipStatus::kOk) << error;
  ASSERT_EQ(p.size(), 5u);
  for (size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p[i], r.sim.measured_hpa[73 + i], kHpaTol) << i;
}

TEST(Bmp388Fifo, ControlFramesAndLostFraming) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.chip.init(25.0f, error)) << error;
  std::vector<float> p;
  r.sim.config_change_next = true;  // skipped, counted, nothing lost
  r.clock.advance(200000);
  ASSERT_EQ(r.chip.read_fifo(p, error), source::ChipStatus::kOk) << error;
  EXPECT_EQ(p.size(), 5u);
  EXPECT_EQ(r.chip.config_changes(), 1u);
  // Two measurements, then a frame that cannot be right, then more: what came
  // before it is kept, nothing after it decoded, the FIFO flushed.
  const auto broken_after_two = [&](bool& hook, const char* what) {
    p.clear();
    r.clock.advance(80000);
    hook = true;
    r.clock.advance(120000);
    EXPECT_EQ(r.chip.read_fifo(p, error), source::ChipStatus::kBadData);
    EXPECT_NE(error.find(what), std::string::npos) << error;
    EXPECT_EQ(p.size(), 2u);
    EXPECT_EQ(r.sim.fifo_size(), 0u);
  };
  broken_after_two(r.sim.config_error_next, "config-error");
  broken_after_two(r.sim.garbage_next, "header 19");  // a byte that is no header: the framing is lost
  for (float v : p) EXPECT_GT(v, 900.0f);
}

/// The BMP388 behind the barometer stream, read in bursts.
struct StreamRig {
  source::ManualClock clock{1000000};
  test::Bmp388Sim sim{clock, test::wave_motion()};
  test::SimBus* bus = nullptr;
  std::unique_ptr<source::PolledBaroStream> stream;
  std::deque<source::SourceItem> items;
  StreamRig() {
    clock.on_advance = [this](int64_t t) { sim.sync(t); };
    auto b = std::make_unique<test::SimBus>();
    bus = b.get();
    bus->attach(0x76, &sim);
    auto chip = std::make_unique<bmp388::Bmp388>(*bus, 0x76, clock);
    stream = std::make_unique<source::PolledBaroStream>("BMP388 sim", std::move(b), std::move(chip), 25.0f, clock,
                                                        source::StreamSettings{});
  }
  void run_for(int64_t us) {
    const int64_t end = clock.now_us() + us;
    while (clock.now_us() < end) stream->pump(end - clock.now_us(), items);
  }
};

TEST(Bmp388Fifo, TheStreamTimesFramesByCountAndRate) {
  StreamRig r;
  std::string error;
  ASSERT_TRUE(r.stream->start(error)) << error;
  r.run_for(3000000);
  std::vector<source::SourceItem> baro;
  for (const source::SourceItem& it : r.items) {
    ASSERT_EQ(it.kind, source::SourceItem::Kind::kBaro) << it.issue.message;
    baro.push_back(it);
  }
  ASSERT_GE(baro.size(), 70u);
  ASSERT_LE(baro.size(), r.sim.measured_hpa.size());
  for (size_t i = 0; i < baro.size(); ++i) {
    EXPECT_NEAR(baro[i].baro.pressure_hpa, r.sim.measured_hpa[i], kHpaTol) << i;
    // Within a period of when the chip measured it.
    EXPECT_NEAR(static_cast<double>(baro[i].baro.t_us), static_cast<double>(r.sim.measured_us[i]), 40000.0) << i;
    if (i > 0) {
      EXPECT_EQ(baro[i].baro.t_us - baro[i - 1].baro.t_us, 40000) << i;  // the ODR, not the read times
    }
  }
}

TEST(Bmp388Fifo, TheStreamFollowsAChipWhoseClockIsOnePercentSlow) {
  StreamRig r;
  r.sim.oscillator_scale = 1.01;
  std::string error;
  ASSERT_TRUE(r.stream->start(error)) << error;
  r.run_for(30000000);
  std::vector<int64_t> t;
  for (const source::SourceItem& it : r.items) {
    ASSERT_EQ(it.kind, source::SourceItem::Kind::kBaro) << it.issue.message;
    t.push_back(it.baro.t_us);
  }
  ASSERT_GE(t.size(), 700u);
  for (size_t i = 0; i < t.size(); ++i) {
    // Counted at the nominal 40 ms the times would be 0.3 s early after 30 s;
    // slewed to the host clock they stay within two periods of the truth.
    EXPECT_NEAR(static_cast<double>(t[i]), static_cast<double>(r.sim.measured_us[i]), 80000.0) << i;
    if (i > 0) {
      EXPECT_GE(t[i] - t[i - 1], 34000) << i;  // within 15 % of the ODR: corrections are small steps
      EXPECT_LE(t[i] - t[i - 1], 46000) << i;
    }
  }
}

TEST(Bmp388Fifo, TheStreamReportsAnOverflowAsAGapAndKeepsTheSamples) {
  StreamRig r;
  std::string error;
  ASSERT_TRUE(r.stream->start(error)) << error;
  r.run_for(1000000);
  const size_t before = r.items.size();
  r.clock.advance(5000000);  // nobody reads for 5 s: the FIFO fills and stops
  r.run_for(1000000);
  int64_t last = INT64_MIN, jump = 0;
  size_t overflows = 0, baro = 0;
  for (const source::SourceItem& it : r.items) {
    if (it.kind == source::SourceItem::Kind::kIssue) {
      EXPECT_EQ(it.issue.code, source::SourceError::kFifoOverflow) << it.issue.message;
      EXPECT_GT(it.issue.lost_us, 1500000);  // 5 s minus the 2.9 s the FIFO held
      ++overflows;
      continue;
    }
    ++baro;
    EXPECT_GT(it.baro.t_us, last);
    if (last != INT64_MIN) jump = std::max(jump, it.baro.t_us - last);
    last = it.baro.t_us;
  }
  EXPECT_EQ(overflows, 1u);
  EXPECT_GT(before, 20u);
  EXPECT_GE(baro, before + 73 + 20);  // the full FIFO's frames are kept
  EXPECT_GT(jump, 1500000);           // the hole the engine will see as a GAP
  EXPECT_TRUE(r.stream->up());
}

TEST(Bmp388Fifo, ABarometerThatStopsIsStalledReopenedAndKeepsItsSamples) {
  StreamRig r;
  std::string error;
  ASSERT_TRUE(r.stream->start(error)) << error;
  r.run_for(1000000);
  const size_t before = r.items.size();
  r.sim.stopped = true;
  r.run_for(2000000);
  r.sim.stopped = false;
  r.run_for(1000000);
  size_t stalled = 0, baro = 0;
  int64_t last = INT64_MIN;
  for (const source::SourceItem& it : r.items) {
    if (it.kind == source::SourceItem::Kind::kIssue) {
      EXPECT_EQ(it.issue.code, source::SourceError::kStalled) << it.issue.message;
      ++stalled;
      continue;
    }
    ++baro;
    EXPECT_GT(it.baro.t_us, last);
    last = it.baro.t_us;
  }
  EXPECT_GE(stalled, 1u);
  EXPECT_GE(before, 20u);
  EXPECT_GE(baro, before + 15);  // what came before is kept, and it measures again
  EXPECT_TRUE(r.stream->up());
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
