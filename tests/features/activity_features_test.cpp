// ActivityFeatures: the packed 64-point FFT against a direct DFT in double
// precision (of the ticks, and of the means of tick pairs with spectrum
// decimation 2), window statistics against direct computation, window
// timing, and independence from the input rate (internal resampling).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "features/activity_features.hpp"

namespace kinema {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = ActivityFeatures::kFftSize;

/// Hann-windowed, mean-removed power spectrum by the DFT's definition.
std::vector<double> reference_power(const std::vector<float>& x, int span) {
  double mean = 0.0;
  for (int i = 0; i < span; ++i) mean += x[i];
  mean /= span;
  std::vector<double> p(kN / 2 + 1);
  for (int k = 0; k <= kN / 2; ++k) {
    double re = 0.0, im = 0.0;
    for (int n = 0; n < span; ++n) {
      const double w = 0.5 * (1.0 - std::cos(2.0 * kPi * (n + 0.5) / span));
      re += (x[n] - mean) * w * std::cos(2.0 * kPi * k * n / kN);
      im -= (x[n] - mean) * w * std::sin(2.0 * kPi * k * n / kN);
    }
    p[k] = re * re + im * im;
  }
  return p;
}

TEST(ActivityFeatures, PackedFftMatchesDirectDft) {
  ActivityFeatures f;  // 2.56 s at 50 Hz: the span is the full 64 points
  std::vector<float> a(kN), b(kN);
  for (int i = 0; i < kN; ++i) {
    a[i] = static_cast<float>(std::sin(2 * kPi * 1.9 * i / 50.0) + 0.3 * std::cos(2 * kPi * 7.0 * i / 50.0) + 0.1);
    b[i] = static_cast<float>(0.5 * std::sin(2 * kPi * 3.3 * i / 50.0 + 0.4) - 2.0 + 0.01 * (i % 7));
  }
  std::vector<float> pa(kN / 2 + 1), pb(kN / 2 + 1);
  f.power_spectra(a.data(), b.data(), pa.data(), pb.data());
  const std::vector<double> ra = reference_power(a, kN), rb = reference_power(b, kN);
  double peak_a = 0, peak_b = 0;
  for (int k = 0; k <= kN / 2; ++k) {
    peak_a = std::max(peak_a, ra[k]);
    peak_b = std::max(peak_b, rb[k]);
  }
  for (int k = 0; k <= kN / 2; ++k) {
    EXPECT_NEAR(pa[k], ra[k], 1e-4 * peak_a) << "bin " << k;
    EXPECT_NEAR(pb[k], rb[k], 1e-4 * peak_b) << "bin " << k;
  }
}

/// Frames of a device upright (gravity +z), vertical oscillation at f_hz.
struct Synth {
  ImuSample sample;
  ImuFrame frame;
  void at(double t_s, double f_hz, double amp) {
    sample.t_us = static_cast<int64_t>(std::llround(t_s * 1e6));
    const float lin = static_cast<float>(amp * std::sin(2 * kPi * f_hz * t_s));
    sample.accel_mps2 = Vec3{0.0f, 0.0f, 9.81f + lin};
    sample.gyro_rps = Vec3{0.0f, 0.0f, 0.2f};
    sample.has_gyro = true;
    frame.sample = &sample;
    frame.gravity_device_mps2 = Vec3{0.0f, 0.0f, 9.81f};
    frame.linear_accel_world_mps2 = Vec3{0.0f, 0.0f, lin};
    frame.fused = true;
  }
};

std::vector<float> last_window(double rate_hz, double duration_s, int64_t* centre_us = nullptr,
                               const ActivityFeatureSettings& settings = {}, double f_hz = 1.8) {
  ActivityFeatures f(settings);
  Synth s;
  std::vector<float> out;
  const int n = static_cast<int>(duration_s * rate_hz);
  for (int i = 0; i < n; ++i) {
    s.at(i / rate_hz, f_hz, 2.0);
    s.frame.dt_s = static_cast<float>(1.0 / rate_hz);
    if (f.on_imu(s.frame)) {
      out.assign(f.window().features, f.window().features + ActivityFeatures::kFeatureCount);
      if (centre_us) *centre_us = f.window().t_centre_us;
    }
  }
  return out;
}

int index_of(const char* name) { return ActivityFeatures::feature_index(name); }

TEST(ActivityFeatures, StatisticsAndSpectrumOfAKnownSignal) {
  const std::vector<float> w = last_window(50.0, 10.0);
  ASSERT_EQ(w.size(), static_cast<size_t>(ActivityFeatures::kFeatureCount));
  // A 2 m/s^2 sine: std = 2 / sqrt(2), range +-2; 1.8 Hz dominant (bins of 0.78 Hz).
  EXPECT_NEAR(w[index_of("lin_vertical.std")], 2.0 / std::sqrt(2.0), 0.05);
  EXPECT_NEAR(w[index_of("lin_vertical.max")], 2.0, 0.05);
  EXPECT_NEAR(w[index_of("lin_vertical.min")], -2.0, 0.05);
  EXPECT_NEAR(w[index_of("lin_vertical.mean")], 0.0, 0.1);
  EXPECT_NEAR(w[index_of("lin_vertical.dominant_hz")], 1.8, 50.0 / kN / 2 + 1e-3);
  EXPECT_NEAR(w[index_of("yaw_rate.mean")], 0.2, 1e-5);
  EXPECT_NEAR(w[index_of("up_z.mean")], 1.0, 1e-5);
  EXPECT_NEAR(w[index_of("tilt_rate.mean")], 0.0, 1e-5);
  // 1.8 Hz falls between the bins at 1.56 and 2.34 Hz: its power is in the
  // 1.2-2 and 2-3 Hz bands.
  EXPECT_GT(w[index_of("lin_vertical.band1")] + w[index_of("lin_vertical.band2")], 0.9);
  // Walking-like: the posture reference is set and the device did not tilt.
  EXPECT_NEAR(w[index_of("posture.tilt_from_gait")], 0.0, 1e-3);
  // No turn of the up direction; all the motion vertical; a pure tone (its
  // power within one bin of the peak).
  EXPECT_NEAR(w[index_of("posture.up_change")], 0.0, 1e-3);
  EXPECT_NEAR(w[index_of("gait.vertical_share")], 1.0, 1e-3);
  EXPECT_GT(w[index_of("lin_vertical.peak_share")], 0.9);
}

/// The last window's features for a vertical linear acceleration v(t) at
/// 50 Hz (the internal rate: ticks are the samples), and the reference step
/// shape of its ticks by the definitions, in double.
struct ShapeCase {
  std::vector<float> features;
  double skew = 0.0, positive_share = 0.0, jerk_skew = 0.0;
};
template <typename F>
ShapeCase shape_of(F v_of_t) {
  constexpr double kRate = 50.0;
  ActivityFeatures f;
  Synth syn;
  ShapeCase out;
  std::vector<double> v;
  int64_t start_us = 0, end_us = 0;
  for (int i = 0; i < 500; ++i) {
    const double t = i / kRate;
    syn.at(t, 1.8, 0.0);
    const float lin = static_cast<float>(v_of_t(t));
    syn.sample.accel_mps2.z = 9.81f + lin;
    syn.frame.linear_accel_world_mps2 = Vec3{0.0f, 0.0f, lin};
    syn.frame.dt_s = static_cast<float>(1.0 / kRate);
    v.push_back(lin);
    if (f.on_imu(syn.frame)) {
      out.features.assign(f.window().features, f.window().features + ActivityFeatures::kFeatureCount);
      start_us = f.window().t_start_us;
      end_us = f.window().t_end_us;
    }
  }
  const auto skew = [](const std::vector<double>& x) {
    double m = 0, m2 = 0, m3 = 0;
    for (double e : x) m += e / x.size();
    for (double e : x) {
      m2 += (e - m) * (e - m) / x.size();
      m3 += (e - m) * (e - m) * (e - m) / x.size();
    }
    return m3 / std::pow(m2, 1.5);
  };
  const int first = static_cast<int>(std::llround(start_us * kRate / 1e6));
  const int last = static_cast<int>(std::llround(end_us * kRate / 1e6));
  std::vector<double> w(v.begin() + first, v.begin() + last + 1), jerk;
  for (int i = first; i <= last; ++i) jerk.push_back((v[i] - v[i - 1]) * kRate);
  out.skew = skew(w);
  out.jerk_skew = skew(jerk);
  for (double e : w) out.positive_share += (e > 0.0 ? 1.0 : 0.0) / w.size();
  return out;
}

// Step shape: a sharp landing (a fast rise, a slow fall back below zero, as
// descending stairs) is skewed up with few ticks above zero and a positive
// jerk skew; the same played backwards (a slow push, a sudden drop) has the
// opposite jerk skew; a sine is nearly symmetric. Each against the definitions.
TEST(ActivityFeatures, StepShapeSkewnessAndPositiveShare) {
  constexpr double kStep_s = 0.55;
  const auto landing = [](double t) {
    const double phase = std::fmod(t, kStep_s);
    return 6.0 * std::exp(-phase / 0.06) - 6.0 * 0.06 / kStep_s;
  };
  const auto push = [&](double t) { return landing(1000.0 * kStep_s - t); };
  const auto sine = [](double t) { return 2.0 * std::sin(2 * kPi * 1.8 * t); };
  const int skew = index_of("lin_vertical.skew"), share = index_of("lin_vertical.positive_share"),
            jerk = index_of("vertical_jerk.skew");
  ASSERT_GE(skew, 0);
  ASSERT_GE(share, 0);
  ASSERT_GE(jerk, 0);
  for (const ShapeCase& c : {shape_of(landing), shape_of(push), shape_of(sine)}) {
    ASSERT_EQ(c.features.size(), static_cast<size_t>(ActivityFeatures::kFeatureCount));
    EXPECT_NEAR(c.features[skew], c.skew, 1e-3 * std::fabs(c.skew) + 1e-3);
    // One tick: a sample at a zero crossing may change sign in the resampling's rounding.
    EXPECT_NEAR(c.features[share], c.positive_share, 1.5 / 128);
    EXPECT_NEAR(c.features[jerk], c.jerk_skew, 1e-3 * std::fabs(c.jerk_skew) + 1e-3);
  }
  const ShapeCase l = shape_of(landing), p = shape_of(push), s = shape_of(sine);
  EXPECT_GT(l.features[skew], 1.0);
  EXPECT_LT(l.features[share], 0.35);
  EXPECT_GT(l.features[jerk], 1.0);
  EXPECT_LT(p.features[jerk], -1.0);
  EXPECT_NEAR(s.features[skew], 0.0, 0.05);
  EXPECT_NEAR(s.features[share], 0.5, 0.03);
  EXPECT_NEAR(s.features[jerk], 0.0, 0.2);  // 4.6 periods in the window: not exactly 0
}

// A still device: no shape to speak of (the skewness of noise over nothing is 0).
TEST(ActivityFeatures, StepShapeOfAStillDeviceIsZero) {
  const ShapeCase c = shape_of([](double) { return 0.0; });
  ASSERT_EQ(c.features.size(), static_cast<size_t>(ActivityFeatures::kFeatureCount));
  EXPECT_EQ(c.features[index_of("lin_vertical.skew")], 0.0f);
  EXPECT_EQ(c.features[index_of("vertical_jerk.skew")], 0.0f);
  EXPECT_EQ(c.features[index_of("lin_vertical.positive_share")], 0.0f);
}

TEST(ActivityFeatures, UpChangeIsTheTurnBetweenTheWindowHalves) {
  // The device turns about its x axis at a steady 0.4 rad/s while its
  // wearer sways horizontally: the halves of a 2.56 s window (8 blocks of
  // 16 ticks at 50 Hz) are centred 64 ticks = 1.28 s apart.
  ActivityFeatures f;
  ImuSample sample;
  ImuFrame frame;
  constexpr double kRate_hz = 50.0, kTurn_rps = 0.4;
  std::vector<float> w;
  for (int i = 0; i < 500; ++i) {
    const double t_s = i / kRate_hz, phi = kTurn_rps * t_s;
    const Vec3 up{0.0f, static_cast<float>(std::sin(phi)), static_cast<float>(std::cos(phi))};
    const float sway = static_cast<float>(1.0 * std::sin(2 * kPi * 1.0 * t_s));
    sample.t_us = static_cast<int64_t>(std::llround(t_s * 1e6));
    sample.accel_mps2 = up * 9.81f;
    sample.gyro_rps = Vec3{static_cast<float>(kTurn_rps), 0.0f, 0.0f};
    sample.has_gyro = true;
    frame.sample = &sample;
    frame.dt_s = static_cast<float>(1.0 / kRate_hz);
    frame.gravity_device_mps2 = up * 9.81f;
    frame.linear_accel_world_mps2 = Vec3{sway, 0.0f, 0.0f};
    if (f.on_imu(frame)) w.assign(f.window().features, f.window().features + ActivityFeatures::kFeatureCount);
  }
  ASSERT_FALSE(w.empty());
  EXPECT_NEAR(w[index_of("posture.up_change")], kTurn_rps * 1.28, 1e-3);
  EXPECT_NEAR(w[index_of("gait.vertical_share")], 0.0, 1e-3);  // all the motion horizontal
  EXPECT_NEAR(w[index_of("tilt_rate.mean")], kTurn_rps, 1e-4);
}

ActivityFeatureSettings decimated(int d) {
  ActivityFeatureSettings s;
  s.spectrum_decimation = d;
  return s;
}

// Decimation 2: the spectral features of a window are those of a direct DFT
// of the means of its tick pairs — all 64 of a 2.56 s window at 50 Hz, bins
// of 25 / 64 Hz — with the bands, the gait search and the total as the
// features define them.
TEST(ActivityFeatures, DecimatedSpectraAreTheDftOfThePairMeans) {
  constexpr double kRate = 50.0;
  ActivityFeatures f(decimated(2));
  ASSERT_EQ(f.window_ticks(), 128);
  ASSERT_EQ(f.fft_span_points(), kN);
  ASSERT_FLOAT_EQ(f.bin_hz(), 25.0f / kN);
  Synth syn;
  std::vector<float> vertical, horizontal, features;
  int64_t start_us = 0;
  for (int i = 0; i < 500; ++i) {  // 10 s; samples on the ticks
    const double t = i / kRate;
    syn.at(t, 1.8, 0.0);
    const float v = static_cast<float>(std::sin(2 * kPi * 1.9 * t) + 0.3 * std::cos(2 * kPi * 7.0 * t) +
                                       0.4 * std::sin(2 * kPi * 0.7 * t));
    const float h = static_cast<float>(1.2 + 0.5 * std::sin(2 * kPi * 3.3 * t + 0.4) + 0.2 * std::sin(2 * kPi * 9.1 * t));
    syn.frame.linear_accel_world_mps2 = Vec3{h, 0.0f, v};
    syn.sample.accel_mps2 = Vec3{h, 0.0f, 9.81f + v};
    syn.frame.dt_s = static_cast<float>(1.0 / kRate);
    vertical.push_back(v);
    horizontal.push_back(h);
    if (f.on_imu(syn.frame)) {
      features.assign(f.window().features, f.window().features + ActivityFeatures::kFeatureCount);
      start_us = f.window().t_start_us;
    }
  }
  ASSERT_FALSE(features.empty());
  const int first = static_cast<int>(std::llround(start_us * kRate / 1e6));
  const double bin_hz = 25.0 / kN;
  const char* channels[] = {"lin_vertical", "lin_horizontal"};
  const std::vector<float>* signals[] = {&vertical, &horizontal};
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(channels[c]);
    std::vector<float> points(kN);
    for (int i = 0; i < kN; ++i) {
      points[i] = 0.5f * ((*signals[c])[first + 2 * i] + (*signals[c])[first + 2 * i + 1]);
    }
    const std::vector<double> p = reference_power(points, kN);
    double total = 0.0, hann_power = 0.0;
    for (int k = 1; k <= kN / 2; ++k) total += p[k];
    for (int n = 0; n < kN; ++n) hann_power += std::pow(0.5 * (1.0 - std::cos(2.0 * kPi * (n + 0.5) / kN)), 2);
    for (int b = 0; b < ActivityFeatures::kBandCount; ++b) {
      double band = 0.0;
      for (int k = 1; k <= kN / 2; ++k) {
        const double f_hz = k * bin_hz;
        if (f_hz >= ActivityFeatures::kBandEdges_hz[b] && f_hz < ActivityFeatures::kBandEdges_hz[b + 1]) band += p[k];
      }
      const std::string name = std::string(channels[c]) + ".band" + std::to_string(b);
      EXPECT_NEAR(features[index_of(name.c_str())], band / total, 1e-4) << name;
    }
    int peak = 2;  // the gait search, 0.6-3.5 Hz: bins 2..8
    for (int k = 3; k <= 8; ++k) peak = p[k] > p[peak] ? k : peak;
    EXPECT_FLOAT_EQ(features[index_of((std::string(channels[c]) + ".dominant_hz").c_str())],
                    static_cast<float>(peak * bin_hz));
    EXPECT_NEAR(features[index_of((std::string(channels[c]) + ".log_power").c_str())], std::log(total / hann_power),
                1e-4);
    EXPECT_NEAR(features[index_of((std::string(channels[c]) + ".peak_share").c_str())],
                (p[peak - 1] + p[peak] + p[peak + 1]) / total, 1e-4);
  }
  // 1.9 Hz vertical, 3.3 Hz horizontal: the bins at 1.95 and 3.13 Hz.
  EXPECT_FLOAT_EQ(features[index_of("lin_vertical.dominant_hz")], static_cast<float>(5 * bin_hz));
  EXPECT_FLOAT_EQ(features[index_of("lin_horizontal.dominant_hz")], static_cast<float>(8 * bin_hz));
}

// A 1.8 Hz oscillation (a gait cadence) in a 2.56 s window at 50 Hz: 64
// ticks span 1.28 s, bins of 0.78 Hz (1.56 or 2.34, at least 0.23 Hz off);
// the means of tick pairs span the whole window, bins of 0.39 Hz, and read
// 1.95 Hz, within half a bin.
TEST(ActivityFeatures, DecimationTwoHalvesTheBinsOfTheDominantFrequency) {
  const ActivityFeatures one(decimated(1)), two(decimated(2));
  EXPECT_FLOAT_EQ(one.bin_hz(), 50.0f / kN);
  EXPECT_FLOAT_EQ(two.bin_hz(), 25.0f / kN);
  const int dominant = index_of("lin_vertical.dominant_hz");
  const float coarse = last_window(50.0, 10.0, nullptr, decimated(1))[dominant];
  const float fine = last_window(50.0, 10.0, nullptr, decimated(2))[dominant];
  EXPECT_GT(std::fabs(coarse - 1.8f), 0.5f * two.bin_hz());
  EXPECT_LE(std::fabs(fine - 1.8f), 0.5f * two.bin_hz());
  EXPECT_NEAR(fine / two.bin_hz(), std::round(fine / two.bin_hz()), 1e-4);
  // Still a walking window: the posture reference is set.
  EXPECT_NEAR(last_window(50.0, 10.0, nullptr, decimated(2))[index_of("posture.tilt_from_gait")], 0.0, 1e-3);
}

// The setting out of range is 1; the hop is rounded to whole points (the
// nearest, at least one) so that the points stay aligned with the windows;
// fits() accepts only what configure keeps as it is; a window of fewer
// points than the FFT is spanned whole.
TEST(ActivityFeatures, SpectrumDecimationIsValidatedAndAlignsTheHop) {
  for (const int d : {0, -1, 5, 1000}) {
    const ActivityFeatures f(decimated(d));
    EXPECT_EQ(f.settings().spectrum_decimation, 1) << d;
    EXPECT_EQ(f.bin_hz(), ActivityFeatures().bin_hz()) << d;
    EXPECT_FALSE(ActivityFeatures::fits(50.0f, 2.56f, 0.32f, d)) << d;
  }
  ActivityFeatureSettings s;
  s.hop_s = 0.3f;  // 15 ticks at 50 Hz
  s.window_s = 2.4f;
  for (const auto& [d, hop_ticks] : {std::pair{1, 15}, {2, 16}, {3, 15}, {4, 16}}) {
    s.spectrum_decimation = d;
    const ActivityFeatures f(s);
    EXPECT_EQ(f.hop_ticks(), hop_ticks) << d;
    EXPECT_EQ(f.window_ticks() % d, 0) << d;
    EXPECT_EQ(ActivityFeatures::fits(50.0f, s.window_s, s.hop_s, d), hop_ticks == 15) << d;
  }
  EXPECT_EQ(ActivityFeatures(decimated(4)).fft_span_points(), 32);  // 128 ticks / 4
  s.spectrum_decimation = 2;
  s.hop_s = 0.02f;  // one tick: rounded up to one point
  EXPECT_EQ(ActivityFeatures(s).hop_ticks(), 2);
  EXPECT_TRUE(ActivityFeatures::fits(50.0f, 2.56f, 0.32f, 2));
}

// A spsw-sized window (0.8 s, 40 ticks, every 0.1 s = 5 ticks at 50 Hz) with
// decimation 2: hops of 6 ticks, the FFT over all of the window's points,
// windows still evaluated and the gait search still in range.
TEST(ActivityFeatures, ShortWindowsDecimateWhole) {
  ActivityFeatureSettings s = decimated(2);
  s.window_s = 0.8f;
  s.hop_s = 0.1f;
  const ActivityFeatures f(s);
  EXPECT_EQ(f.hop_ticks(), 6);
  EXPECT_EQ(f.fft_span_points(), f.window_ticks() / 2);
  const std::vector<float> w = last_window(50.0, 5.0, nullptr, s, 3.0);
  ASSERT_EQ(w.size(), static_cast<size_t>(ActivityFeatures::kFeatureCount));
  const float dominant = w[index_of("lin_vertical.dominant_hz")];
  EXPECT_GE(dominant, 0.6f);
  EXPECT_LE(dominant, 3.5f);
  EXPECT_NEAR(dominant, 3.0f, f.bin_hz());
}

TEST(ActivityFeatures, InputRateDoesNotMatter) {
  const std::vector<float> a = last_window(50.0, 10.0), b = last_window(100.0, 10.0), c = last_window(104.4, 10.0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (const char* name : {"lin_vertical.std", "accel_norm.mean", "lin_vertical.dominant_hz", "yaw_rate.mean"}) {
    const int i = index_of(name);
    EXPECT_NEAR(a[i], b[i], 0.03 * std::fabs(a[i]) + 0.02) << name;
    EXPECT_NEAR(a[i], c[i], 0.03 * std::fabs(a[i]) + 0.02) << name;
  }
}

TEST(ActivityFeatures, WindowTimingAndHop) {
  ActivityFeatureSettings s;
  s.window_s = 1.0f;
  s.hop_s = 0.1f;
  ActivityFeatures f(s);
  EXPECT_EQ(f.hop_ticks(), 5);
  EXPECT_EQ(f.window_ticks(), 50);
  Synth syn;
  int windows = 0;
  int64_t first_end = -1;
  for (int i = 0; i < 200; ++i) {  // 2 s at 100 Hz
    syn.at(i / 100.0, 1.0, 1.0);
    if (f.on_imu(syn.frame)) {
      if (windows == 0) first_end = f.window().t_end_us;
      EXPECT_EQ(f.window().t_end_us - f.window().t_start_us, 49 * 20000);
      EXPECT_EQ(f.window().t_centre_us, f.window().t_end_us - 49 * 20000 / 2);
      ++windows;
    }
  }
  EXPECT_EQ(first_end, 49 * 20000);  // the first full window ends on its 50th tick
  EXPECT_EQ(windows, 1 + (199 * 10000 - 49 * 20000) / 100000);
}

// Rates beyond the features' range are clamped to it (pipeline_fuzz: 1e9 Hz
// gave ticks of 0 us and a loop without end, 1e-3 Hz gait bins past the
// spectrum), so that the ticks per frame stay bounded.
TEST(ActivityFeatures, RatesBeyondTheRangeAreClamped) {
  const float nan = std::nanf("");
  for (const float rate_hz : {1e9f, 1e5f, 1e-3f, 0.0f, -50.0f, nan, std::numeric_limits<float>::infinity()}) {
    SCOPED_TRACE(rate_hz);
    ActivityFeatureSettings s;
    s.rate_hz = rate_hz;
    ActivityFeatures f(s);
    EXPECT_GE(f.settings().rate_hz, ActivityFeatures::kMinRateHz);
    EXPECT_LE(f.settings().rate_hz, ActivityFeatures::kMaxRateHz);
    EXPECT_FALSE(ActivityFeatures::fits(rate_hz, s.window_s, s.hop_s));
    Synth syn;
    for (int i = 0; i < 300; ++i) {  // 3 s at 100 Hz: ends
      syn.at(i / 100.0, 1.0, 1.0);
      f.on_imu(syn.frame);
    }
  }
  EXPECT_TRUE(ActivityFeatures::fits(50.0f, 2.56f, 0.32f));
}

// A stride of 2 evaluates every second window of stride 1, the first full
// window included, with the very same features (what lets a model trained
// on every hop run at half the window cost); the device's up direction is
// steady here, so the posture reference is the same too.
TEST(ActivityFeatures, WindowStrideEvaluatesEverySecondWindowUnchanged) {
  ActivityFeatureSettings s;
  s.window_s = 1.0f;
  s.hop_s = 0.1f;
  ActivityFeatures every(s);
  s.window_stride_hops = 2;
  ActivityFeatures second(s);
  Synth syn;
  int windows = 0, strided = 0;
  for (int i = 0; i < 400; ++i) {  // 4 s at 100 Hz, walking
    syn.at(i / 100.0, 1.8, 2.0);
    const bool a = every.on_imu(syn.frame);
    const bool b = second.on_imu(syn.frame);
    if (a) ++windows;
    EXPECT_EQ(b, a && windows % 2 == 1) << "sample " << i;
    if (!b) continue;
    ++strided;
    EXPECT_EQ(second.window().t_end_us, every.window().t_end_us);
    for (int k = 0; k < ActivityFeatures::kFeatureCount; ++k) {
      ASSERT_EQ(second.window().features[k], every.window().features[k]) << ActivityFeatures::feature_name(k);
    }
  }
  EXPECT_GT(windows, 20);
  EXPECT_EQ(strided, (windows + 1) / 2);
}

/// Frames of an upright device turning about the vertical: a 6.25 Hz sine
/// of yaw rate (8 ticks a period at 50 Hz, two whole periods per 16-tick
/// hop: every hop's std is amplitude / sqrt 2, its mean 0) plus a slow
/// wander of +-wander_rps that flips every hop (hop means +-wander_rps);
/// amplitudes set per second. Returns {level, wander} at the end of each second.
struct SwayAt {
  float level, wander;
};
std::vector<SwayAt> sway_levels(const std::vector<double>& amplitude_rps, double wander_rps,
                                double turn_at_s = -1.0) {
  ActivityFeatureSettings settings;  // 50 Hz, 0.32 s hops
  settings.sway_tau_s = 8.0f;
  ActivityFeatures f(settings);
  ImuSample sample;
  ImuFrame frame;
  const int level_i = index_of("sway.yaw_rate_log_std"), wander_i = index_of("sway.yaw_wander_log_std");
  std::vector<SwayAt> per_s;
  SwayAt now{0.0f, 0.0f};
  for (size_t sec = 0; sec < amplitude_rps.size(); ++sec) {
    for (int i = 0; i < 50; ++i) {
      const int tick = static_cast<int>(sec) * 50 + i;
      const double t_s = tick / 50.0;
      const double slow = (tick / 16) % 2 == 0 ? wander_rps : -wander_rps;
      const float yaw = static_cast<float>(amplitude_rps[sec] * std::sin(2 * kPi * 6.25 * t_s) + slow);
      sample.t_us = static_cast<int64_t>(std::llround(t_s * 1e6));
      // Optionally the device tilts by 0.5 rad about x at turn_at_s (sitting
      // down), upright before and tilted after.
      const float tilt = turn_at_s >= 0.0 && t_s >= turn_at_s ? 0.5f : 0.0f;
      const Vec3 up{0.0f, std::sin(tilt), std::cos(tilt)};
      sample.accel_mps2 = up * 9.81f;
      sample.gyro_rps = up * yaw;
      sample.has_gyro = true;
      frame.sample = &sample;
      frame.dt_s = 0.02f;
      frame.gravity_device_mps2 = up * 9.81f;
      frame.linear_accel_world_mps2 = Vec3{};
      if (f.on_imu(frame)) now = {f.window().features[level_i], f.window().features[wander_i]};
    }
    per_s.push_back(now);
  }
  return per_s;
}

// The sway level is the running mean of log(hop std) of the yaw rate: from
// the first windows on it is the level of a steady signal (no start-up
// bias), and after a change it moves with the 8 s time constant, so a
// window 2.56 s long still carries the seconds before it. The wander is the
// spread of the hops' means, blind to what varies within a hop.
TEST(ActivityFeatures, SwayLevelAndWanderOfTheYawRate) {
  std::vector<double> amplitude(60, 0.1);      // 60 s swaying, 0.1 rad/s
  amplitude.insert(amplitude.end(), 8, 0.01);  // then 8 s ten times stiller
  constexpr double kWander_rps = 0.02;
  const std::vector<SwayAt> s = sway_levels(amplitude, kWander_rps);
  const double sway = std::log(0.1 / std::sqrt(2.0)), still = std::log(0.01 / std::sqrt(2.0));
  EXPECT_NEAR(s[3].level, sway, 1e-3);  // first windows: the plain mean
  EXPECT_NEAR(s[59].level, sway, 1e-3);
  // 8 s (= tau) after the change: 1/e of the way left (to 3 %: hop-wise
  // steps, and the hop that straddles the change).
  EXPECT_NEAR(s[67].level, still + (sway - still) * std::exp(-1.0), 0.03 * (sway - still));
  EXPECT_GT(s[62].level, still + 0.5 * (sway - still));  // 3 s after: still mostly the past
  // Hop means +-0.02 rad/s: a std of 0.02 (the exponential weights' mean
  // ripples by a few % of it), whatever the within-hop amplitude.
  for (int sec : {3, 59, 67}) EXPECT_NEAR(s[sec].wander, std::log(kWander_rps), 0.05) << sec;
  const std::vector<SwayAt> steady = sway_levels(std::vector<double>(20, 0.1), 0.0);
  EXPECT_LT(steady[19].wander, std::log(kWander_rps) - 3.0);  // no wander: the floor
}

// A posture transition (the up direction turning between a window's halves)
// restarts both levels: a few seconds after sitting down they are the seated
// body's, not the standing one's before it.
TEST(ActivityFeatures, APostureTransitionRestartsTheSwayLevels) {
  std::vector<double> amplitude(40, 0.1);       // 40 s standing, 0.1 rad/s sway
  amplitude.insert(amplitude.end(), 10, 0.01);  // then seated, ten times stiller
  const std::vector<SwayAt> restarted = sway_levels(amplitude, 0.0, 40.0);
  const std::vector<SwayAt> upright = sway_levels(amplitude, 0.0);
  const double still = std::log(0.01 / std::sqrt(2.0));
  EXPECT_NEAR(restarted[45].level, still, 0.05);       // 6 s after: the seated level
  EXPECT_GT(upright[45].level, still + 1.0);           // without the turn: still the past
}

/// A scripted stream at 50 Hz for the rise feature: each phase is still,
/// a posture transition (the waist moved by rise_m along a minimum-jerk
/// path, Flash & Hogan 1985, while the device tilts by tilt_rad), or a walk
/// (a 1.8 Hz, 2 m/s^2 vertical bounce). The specific force is gravity plus
/// the vertical acceleration, turned with the device: only its magnitude
/// carries the rise. Returns the features of the last window of each phase.
struct RisePhase {
  enum Kind { kStill, kTransition, kWalk } kind;
  double duration_s;
  double rise_m = 0.0;
  double tilt_rad = 0.0;
};
std::vector<std::vector<float>> features_after(const std::vector<RisePhase>& phases) {
  constexpr double kRate = 50.0, kG = 9.81;
  ActivityFeatures f;
  Synth syn;
  std::vector<std::vector<float>> out;
  std::vector<float> last(ActivityFeatures::kFeatureCount, -100.0f);
  double t0 = 0.0, tilt = 0.0;
  int i = 0;
  for (const RisePhase& p : phases) {
    const int n = static_cast<int>(p.duration_s * kRate);
    for (int k = 0; k < n; ++k, ++i) {
      const double s = k / (p.duration_s * kRate);  // 0..1 through the phase
      double a_up = 0.0, angle = tilt;
      if (p.kind == RisePhase::kTransition) {
        // z = d (10 s^3 - 15 s^4 + 6 s^5): z'' = d (60 s - 180 s^2 + 120 s^3) / T^2.
        a_up = p.rise_m * (60 * s - 180 * s * s + 120 * s * s * s) / (p.duration_s * p.duration_s);
        angle = tilt + p.tilt_rad * s;
      } else if (p.kind == RisePhase::kWalk) {
        a_up = 2.0 * std::sin(2 * kPi * 1.8 * k / kRate);
      }
      syn.at(t0 + k / kRate, 1.8, 0.0);
      const double fz = kG + a_up;
      syn.sample.accel_mps2 = Vec3{0.0f, static_cast<float>(fz * std::sin(angle)), static_cast<float>(fz * std::cos(angle))};
      syn.frame.gravity_device_mps2 = Vec3{0.0f, static_cast<float>(kG * std::sin(angle)), static_cast<float>(kG * std::cos(angle))};
      syn.frame.linear_accel_world_mps2 = Vec3{0.0f, 0.0f, static_cast<float>(a_up)};
      syn.frame.dt_s = static_cast<float>(1.0 / kRate);
      if (f.on_imu(syn.frame)) last.assign(f.window().features, f.window().features + ActivityFeatures::kFeatureCount);
    }
    t0 += n / kRate;
    if (p.kind == RisePhase::kTransition) tilt += p.tilt_rad;
    out.push_back(last);
  }
  return out;
}

/// One feature, by name, of each phase's last window.
std::vector<float> feature_after(const std::vector<RisePhase>& phases, const char* name) {
  const int index = index_of(name);
  std::vector<float> out;
  for (const std::vector<float>& features : features_after(phases)) out.push_back(features[static_cast<size_t>(index)]);
  return out;
}

/// Sitting down, a shift on the seat, standing up and a walk (the rise and
/// turn tests' stream).
const std::vector<RisePhase> kSitStandWalk = {
    {RisePhase::kStill, 6.0},                    // 0: standing, no transition yet
    {RisePhase::kTransition, 1.2, -0.45, 0.35},  // sitting down (tilting 20 deg)
    {RisePhase::kStill, 4.0},                    // 2: seated
    {RisePhase::kStill, 20.0},                   // 3: still seated
    {RisePhase::kTransition, 0.6, -0.15, 0.05},  // a shift on the seat: too short
    {RisePhase::kStill, 4.0},                    // 5
    {RisePhase::kTransition, 1.5, 0.45, -0.35},  // standing up
    {RisePhase::kStill, 4.0},                    // 7: standing
    {RisePhase::kWalk, 12.0},                    // 8: walking
    {RisePhase::kStill, 4.0},                    // 9: standing after the walk
};

// Sitting down lowers the waist: the height change of the transition, from
// the acceleration magnitude integrated twice between the still periods
// around it, is held through the seated period whatever the device's tilt;
// standing up gives it back; a walk holds the upright prior instead.
TEST(ActivityFeatures, RiseHoldsTheLastTransitionsHeightChangeUntilAWalk) {
  const ActivityFeatureSettings defaults;
  const std::vector<float> r = feature_after(kSitStandWalk, "posture.last_rise_m");
  ASSERT_EQ(r.size(), 10u);
  EXPECT_EQ(r[0], 0.0f);
  EXPECT_NEAR(r[2], -0.45, 0.03);
  EXPECT_EQ(r[3], r[2]);  // held, not decaying
  EXPECT_EQ(r[5], r[2]);
  EXPECT_NEAR(r[7], 0.45, 0.03);
  EXPECT_EQ(r[8], defaults.rise_prior_m);  // the walk is longer than any transition
  EXPECT_EQ(r[9], defaults.rise_prior_m);
}

// The same transitions turn the device: the up direction's change in the
// device frame from the still period before each to the one after is held
// through the next posture (sitting down tilts up from (0, 0, 1) to
// (0, sin 0.35, cos 0.35); standing up turns it by -0.35 rad from where the
// shift on the seat left it, 0.40 rad); the shift is too short to be a
// transition, and a walk holds none (0).
TEST(ActivityFeatures, TurnHoldsTheLastTransitionsChangeOfTheUpDirection) {
  const std::vector<float> x = feature_after(kSitStandWalk, "posture.last_turn_x");
  const std::vector<float> y = feature_after(kSitStandWalk, "posture.last_turn_y");
  const std::vector<float> z = feature_after(kSitStandWalk, "posture.last_turn_z");
  ASSERT_EQ(y.size(), 10u);
  const float dy = static_cast<float>(std::sin(0.35)), dz = static_cast<float>(std::cos(0.35) - 1.0);
  EXPECT_EQ(y[0], 0.0f);
  EXPECT_NEAR(x[2], 0.0f, 1e-4f);
  EXPECT_NEAR(y[2], dy, 0.01f);
  EXPECT_NEAR(z[2], dz, 0.01f);
  EXPECT_EQ(y[3], y[2]);  // held
  EXPECT_EQ(y[5], y[2]);  // the shift is no transition
  EXPECT_NEAR(y[7], std::sin(0.05) - std::sin(0.40), 0.01);
  EXPECT_NEAR(z[7], std::cos(0.05) - std::cos(0.40), 0.01);
  EXPECT_EQ(y[8], 0.0f);  // a walk: no transition's turn
  EXPECT_EQ(y[9], 0.0f);
}

TEST(ActivityFeatures, LongHoleRestartsTheWindows) {
  ActivityFeatures f;
  Synth syn;
  for (int i = 0; i < 300; ++i) {
    syn.at(i / 50.0, 1.8, 2.0);
    f.on_imu(syn.frame);
  }
  const int64_t start = f.stream_start_us();
  syn.at(300 / 50.0 + 2.0, 1.8, 2.0);  // a 2 s hole
  EXPECT_FALSE(f.on_imu(syn.frame));
  EXPECT_GT(f.stream_start_us(), start);
}

}  // namespace
}  // namespace kinema
