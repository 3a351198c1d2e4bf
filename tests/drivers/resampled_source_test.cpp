// A source's IMU stream at another rate (`kinema eval steps --rate`): going
// down, a sine below the anti-alias cut-off keeps its amplitude and one above
// it loses it; going up, the spline follows a sine closely; either way the
// output times are uniform, even from jittered input; barometer samples pass
// through at their own times in time order, a magnetometer reading rides on
// the next output sample, and a hole in the input stays a hole; a sample the
// engine refuses passes through as it is, for the engine to count, and
// leaves the samples around it as they would be without it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/source/log_source.hpp"
#include "drivers/source/resampled_source.hpp"
#include "engine/pipeline.hpp"

namespace kinema {
namespace {

using source::SourceItem;

constexpr double kTwoPi = 6.283185307179586;

struct Tone {
  double freq_hz = 1.0, amp = 1.0;
};

/// A log at `rate_hz` for `duration_s`: ax = the tone, az = g, gy = the tone /
/// 10; times jittered by +-jitter of a period (deterministic pattern).
std::string sine_log(double rate_hz, double duration_s, const Tone& tone, double jitter = 0.0,
                     bool nominal_rate = true) {
  std::string log = "# format: kinema-log 1\n";
  if (nominal_rate) log += "# rate_hz: " + std::to_string(rate_hz) + "\n";
  log += "t,ax,ay,az,gx,gy,gz\n";
  const int n = static_cast<int>(duration_s * rate_hz);
  char line[160];
  for (int i = 0; i < n; ++i) {
    const double wobble = (i % 3 == 0) ? jitter : (i % 3 == 1 ? -jitter : 0.0);
    const double t = (i + (i > 0 ? wobble : 0.0)) / rate_hz;
    const double v = tone.amp * std::sin(kTwoPi * tone.freq_hz * t);
    std::snprintf(line, sizeof line, "%.6f,%.6f,0,9.80665,0,%.6f,0\n", t, v, v / 10.0);
    log += line;
  }
  return log;
}

/// Every item the resampled source hands out, in order.
std::vector<SourceItem> resample_items(const std::string& log, float rate_hz) {
  source::LogSampleSource in;
  EXPECT_TRUE(in.open_memory(log, "sine.csv"));
  source::ResampleSettings rs;
  rs.rate_hz = rate_hz;
  source::ResampledSource out(in, rs);
  EXPECT_FLOAT_EQ(out.imu_rate_hz(), rate_hz);
  std::vector<SourceItem> items;
  SourceItem item;
  while (out.next(item)) items.push_back(item);
  return items;
}

/// The IMU samples of resample_items.
std::vector<ImuSample> resample(const std::string& log, float rate_hz) {
  std::vector<ImuSample> samples;
  for (const SourceItem& item : resample_items(log, rate_hz)) {
    if (item.kind == SourceItem::Kind::kImu) samples.push_back(item.imu);
  }
  return samples;
}

/// sqrt(2) x the rms of ax about its mean over samples after `from_s`: a pure
/// tone's amplitude.
double amplitude(const std::vector<ImuSample>& s, double from_s) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (const ImuSample& x : s) {
    if (x.t_us < from_s * 1e6) continue;
    sum += x.accel_mps2.x;
    sum2 += static_cast<double>(x.accel_mps2.x) * x.accel_mps2.x;
    ++n;
  }
  const double mean = sum / n;
  return std::sqrt(2.0 * (sum2 / n - mean * mean));
}

void expect_uniform(const std::vector<ImuSample>& s, int64_t period_us) {
  ASSERT_GT(s.size(), 2u);
  for (size_t i = 1; i < s.size(); ++i) {
    ASSERT_NEAR(static_cast<double>(s[i].t_us - s[i - 1].t_us), static_cast<double>(period_us), 1.0) << i;
  }
}

TEST(ResampledSource, DownsamplingKeepsASineBelowTheCutOff) {
  const auto out = resample(sine_log(200.0, 12.0, {2.0, 1.0}), 25.0f);
  expect_uniform(out, 40000);
  EXPECT_NEAR(out.size(), 12.0 * 25.0, 2.0);
  EXPECT_NEAR(amplitude(out, 2.0), 1.0, 0.02);
  EXPECT_NEAR(out.back().accel_mps2.z, 9.80665f, 1e-3f);  // unit DC gain: gravity kept
}

TEST(ResampledSource, DownsamplingRemovesASineAboveTheCutOff) {
  // 20 Hz: twice the 10 Hz cut-off at 25 Hz and above its Nyquist frequency;
  // unfiltered it would alias to 5 Hz at full amplitude.
  const auto out = resample(sine_log(200.0, 12.0, {20.0, 1.0}), 25.0f);
  expect_uniform(out, 40000);
  EXPECT_LT(amplitude(out, 2.0), 0.08);  // 4th-order Butterworth at 2 fc: 0.06
  // Just above the cut-off it is already down (0.4 x 12.5 Hz = 5 Hz; at 7 Hz, 0.25).
  const auto low = resample(sine_log(200.0, 12.0, {7.0, 1.0}), 12.5f);
  expect_uniform(low, 80000);
  EXPECT_LT(amplitude(low, 2.0), 0.35);
  // The gyroscope goes through the same filter.
  EXPECT_LT(std::fabs(out.back().gyro_rps.y), 0.01f);
}

TEST(ResampledSource, JitteredInputGivesAUniformGridWithOrWithoutANominalRate) {
  for (bool nominal : {true, false}) {
    SCOPED_TRACE(nominal);
    const auto out = resample(sine_log(200.0, 10.0, {1.0, 1.0}, 0.3, nominal), 50.0f);
    expect_uniform(out, 20000);
    EXPECT_NEAR(amplitude(out, 2.0), 1.0, 0.02);
  }
}

TEST(ResampledSource, UpsamplingFollowsTheSignalSmoothly) {
  const Tone tone{5.0, 1.0};  // a twentieth of the input rate
  const auto out = resample(sine_log(100.0, 5.0, tone), 500.0f);
  expect_uniform(out, 2000);
  EXPECT_NEAR(out.size(), 5.0 * 500.0, 6.0);
  double worst = 0.0;
  for (const ImuSample& s : out) {
    const double truth = tone.amp * std::sin(kTwoPi * tone.freq_hz * s.t_us * 1e-6);
    worst = std::max(worst, std::fabs(s.accel_mps2.x - truth));
  }
  // Linear interpolation is off by up to 1 - cos(pi f / fs) = 1.2 % at mid-interval.
  EXPECT_LT(worst, 0.005);
  EXPECT_NEAR(amplitude(out, 1.0), 1.0, 0.01);
}

TEST(ResampledSource, ASlowInputIsUpsampledNotCutAtEverySample) {
  // 12.5 Hz data (80 ms apart, as wearables log) to 500 Hz: each interval is
  // longer than max_bridge_s, but it is the input's own interval, not a
  // hole. Before, every sample restarted the grid: the output was the 12.5 Hz
  // samples themselves, which the engine (told 500 Hz) read as a GAP each,
  // and a walk counted 0 steps.
  for (bool nominal : {true, false}) {
    SCOPED_TRACE(nominal);
    const std::string log = sine_log(12.5, 8.0, {1.0, 1.0}, 0.0, nominal);
    const auto out = resample(log, 500.0f);
    expect_uniform(out, 2000);
    EXPECT_NEAR(out.size(), (8.0 - 0.08) * 500.0, 3.0);
    EXPECT_NEAR(amplitude(out, 1.0), 1.0, 0.02);
    // A hole of 1 s in it (the engine's GAP at any rate) is still one.
    const size_t from = log.find("\n3.040000,"), to = log.find("\n4.000000,");
    ASSERT_NE(from, std::string::npos);
    ASSERT_NE(to, std::string::npos);
    const auto holed = resample(log.substr(0, from) + log.substr(to), 500.0f);
    int holes = 0;
    for (size_t i = 1; i < holed.size(); ++i) {
      const int64_t dt_us = holed[i].t_us - holed[i - 1].t_us;
      if (dt_us != 2000) {
        ++holes;
        EXPECT_GT(dt_us, 900000) << i;
      }
    }
    EXPECT_EQ(holes, 1);
  }
}

TEST(ResampledSource, ARowWithoutAGyroscopeReadingIsNoZeroRate) {
  // A turn at a steady 1 rad/s, 100 Hz, with every 10th row's gyroscope
  // cells empty (a log merged from sensors that do not always both deliver),
  // and none at all from 4 s on. Before, a missing reading entered the
  // filter and the spline as 0: the rate read 0.9 at 12.5 Hz and dipped
  // towards 0 at 500 Hz, each output sample claiming a reading, also after
  // the gyroscope had stopped. Now a missing reading is bridged like a
  // missing sample, and once they have stopped the output has none.
  std::string log = "# format: kinema-log 1\n# rate_hz: 100\nt,ax,ay,az,gx,gy,gz\n";
  char line[96];
  for (int i = 0; i < 600; ++i) {
    const bool reading = i % 10 != 9 && i < 400;
    std::snprintf(line, sizeof line, reading ? "%.2f,0,0,9.80665,0,0,1\n" : "%.2f,0,0,9.80665,,,\n", i / 100.0);
    log += line;
  }
  for (float rate_hz : {12.5f, 500.0f}) {
    SCOPED_TRACE(rate_hz);
    const auto out = resample(log, rate_hz);
    ASSERT_GT(out.size(), 10u);
    for (const ImuSample& s : out) {
      if (s.t_us < 3900000) {
        ASSERT_TRUE(s.has_gyro) << s.t_us;
        ASSERT_NEAR(s.gyro_rps.z, 1.0f, 1e-4f) << s.t_us;
      }
      if (s.t_us > 4100000) {
        ASSERT_FALSE(s.has_gyro) << s.t_us;
      }
    }
  }
}

TEST(ResampledSource, ANominalRateTheSamplesContradictGivesWay) {
  // 100 Hz data marked '# rate_hz: 10000': the anti-alias filter designed on
  // the nominal interval put its cut-off (0.4 x 25 Hz) 100 times too low and
  // took a 2 Hz walk-like tone out. Marked 0.5 Hz, the same the other way.
  for (const char* nominal : {"10000", "0.5"}) {
    SCOPED_TRACE(nominal);
    std::string log = sine_log(100.0, 12.0, {2.0, 1.0}, 0.0, false);
    log.insert(log.find('\n') + 1, std::string("# rate_hz: ") + nominal + "\n");
    const auto out = resample(log, 25.0f);
    expect_uniform(out, 40000);
    EXPECT_NEAR(amplitude(out, 6.0), 1.0, 0.03);
  }
}

TEST(ResampledSource, BarometerAndMagnetometerPassThroughAndHolesStay) {
  const std::string log =
      "# format: kinema-log 1\n"
      "# rate_hz: 100\n"
      "t,ax,ay,az,gx,gy,gz,mx,my,mz,p\n"
      "0.00,0,0,9.8,0,0,0,,,,\n"
      "0.01,0,0,9.8,0,0,0,,,,\n"
      "0.02,0,0,9.8,0,0,0,,,,\n"
      "0.025,,,,,,,20,0,-40,1000.5\n"
      "0.03,0,0,9.8,0,0,0,,,,\n"
      "0.04,0,0,9.8,0,0,0,,,,\n"
      "0.05,0,0,9.8,0,0,0,,,,\n"
      "0.30,0,0,9.8,0,0,0,,,,\n"  // a 0.25 s hole
      "0.31,0,0,9.8,0,0,0,,,,\n"
      "0.32,0,0,9.8,0,0,0,,,,\n";
  source::LogSampleSource in;
  ASSERT_TRUE(in.open_memory(log, "mixed.csv"));
  source::ResampleSettings rs;
  rs.rate_hz = 200.0f;
  source::ResampledSource out(in, rs);
  std::vector<SourceItem> items;
  SourceItem item;
  while (out.next(item)) items.push_back(item);
  int64_t last_t_us = -1;
  int baro = 0, mag = 0;
  std::vector<int64_t> imu_t;
  for (const SourceItem& it : items) {
    EXPECT_GE(it.t_us(), last_t_us);  // one stream in time order
    last_t_us = it.t_us();
    if (it.kind == SourceItem::Kind::kBaro) {
      ++baro;
      EXPECT_EQ(it.baro.t_us, 25000);
      EXPECT_FLOAT_EQ(it.baro.pressure_hpa, 1000.5f);
    }
    if (it.kind == SourceItem::Kind::kImu) {
      imu_t.push_back(it.imu.t_us);
      if (it.imu.has_mag) {
        ++mag;
        EXPECT_FLOAT_EQ(it.imu.mag_ut.z, -40.0f);
        EXPECT_GE(it.imu.t_us, 25000);
      }
      EXPECT_NEAR(it.imu.accel_mps2.z, 9.8f, 1e-4f);
    }
  }
  EXPECT_EQ(baro, 1);
  EXPECT_EQ(mag, 1);
  // 0 .. 0.05 s at 5 ms, then the grid starts again at 0.30 s.
  const std::vector<int64_t> want = {0,      5000,   10000,  15000,  20000,  25000,  30000,
                                     35000,  40000,  45000,  50000,  300000, 305000, 310000,
                                     315000, 320000};
  EXPECT_EQ(imu_t, want);
  EXPECT_EQ(out.stats().baro_samples, 1u);
  EXPECT_EQ(out.stats().imu_samples, want.size());
}

/// The log with the row at `t_text` given `cells` instead (empty: the row left out).
std::string with_row(const std::string& log, const std::string& t_text, const std::string& cells) {
  const size_t at = log.find("\n" + t_text + ",");
  EXPECT_NE(at, std::string::npos) << t_text;
  const size_t end = log.find('\n', at + 1);
  return log.substr(0, at + 1) + (cells.empty() ? "" : t_text + "," + cells + "\n") + log.substr(end + 1);
}


TEST(ResampledSource, ASampleTheEngineRefusesPassesThroughAndTheRestIsUntouched) {
  // One row of a 100 Hz walk-like tone with an implausible reading, as a
  // glitching sensor writes it: the accelerometer at 1e30, the gyroscope at
  // 1e30, the accelerometer just past the engine's limit. Native, the engine
  // refuses that one sample; resampled, it must refuse that one sample too,
  // and every grid sample must be what it is without the row (filtered,
  // 1e30 rang through seconds of output; interpolated, it spread).
  const std::string clean = sine_log(100.0, 8.0, {2.0, 3.0});
  for (const char* cells : {"1e30,0,9.80665,0,0,0", "0,0,9.80665,1e30,0,0", "321,0,0,0,0,0"}) {
    for (float rate_hz : {12.5f, 500.0f}) {
      SCOPED_TRACE(std::string(cells) + " at " + std::to_string(rate_hz) + " Hz");
      const auto spiked = resample_items(with_row(clean, "4.000000", cells), rate_hz);
      const auto without = resample_items(with_row(clean, "4.000000", ""), rate_hz);
      Pipeline engine;
      int64_t last_t_us = -1;
      std::vector<ImuSample> grid;
      int passed = 0;
      for (const SourceItem& it : spiked) {
        ASSERT_EQ(it.kind, SourceItem::Kind::kImu);
        EXPECT_GE(it.t_us(), last_t_us);
        last_t_us = it.t_us();
        engine.push_imu(it.imu);
        if (it.imu.t_us == 4000000 && (it.imu.accel_mps2.norm() > 320.0f || it.imu.gyro_rps.norm() > 70.0f)) {
          ++passed;
        } else {
          grid.push_back(it.imu);
        }
      }
      EXPECT_EQ(passed, 1);
      ASSERT_EQ(grid.size(), without.size());
      for (size_t i = 0; i < grid.size(); ++i) {
        ASSERT_EQ(grid[i].t_us, without[i].imu.t_us) << i;
        ASSERT_EQ(grid[i].accel_mps2.x, without[i].imu.accel_mps2.x) << i;
        ASSERT_EQ(grid[i].gyro_rps.x, without[i].imu.gyro_rps.x) << i;
      }
      EXPECT_EQ(engine.stats().rejected, 1u);
      EXPECT_EQ(engine.stats().imu_samples, grid.size());
    }
  }
}

}  // namespace
}  // namespace kinema
