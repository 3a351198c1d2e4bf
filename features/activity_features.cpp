#include "features/activity_features.hpp"

#include <cmath>
#include <cstring>

#include "engine/positive_finite.hpp"

namespace kinema {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kUsPerS = 1e6f;
/// Keeps log() and the band fractions finite on a perfectly still signal, (m/s^2)^2.
constexpr float kPowerFloor = 1e-9f;
/// Dominant-frequency search range, Hz: human gait fundamentals (Pachi & Ji,
/// "Frequency and velocity of people walking", The Structural Engineer 2005:
/// 1.6-2.4 Hz walking; wider here for slow shuffles and running).
constexpr float kGaitMin_hz = 0.6f;
constexpr float kGaitMax_hz = 3.5f;
/// Step frequencies of walking, Hz (Pachi & Ji 2005: 1.6-2.4; wider for slow
/// and brisk walkers): a window in this band updates the posture reference.
constexpr float kWalkStepMin_hz = 1.2f;
constexpr float kWalkStepMax_hz = 2.8f;
/// Floor under the sway standard deviations before their log, rad/s: below
/// the noise of any MEMS gyroscope, so a perfectly still or simulated signal
/// gives a finite level.
constexpr float kSwayStdFloor = 1e-4f;
/// A turn of the up direction between a window's halves above this restarts
/// the sway levels, rad (~9 deg: sitting down tilts the pelvis ~20 deg).
constexpr float kSwayRestartTurn_rad = 0.15f;
/// Winsorising limit of the wander's deviations, running stds (Huber-type).
constexpr float kSwayClipStd = 2.5f;
/// Below this variance a window's skewness is 0 (a still device: the
/// third moment is noise over nothing), (m/s^2)^2 and (m/s^3)^2 alike;
/// walking is 1-10 m/s^2 and 10-100 m/s^3 in std.
constexpr float kSkewMinVariance = 1e-4f;
/// Rounding slack of rise_still_s in hops (0.96 s at 0.32 s hops is 3, not 4).
constexpr float kRiseHopsSlack = 1e-3f;
/// A gravity estimate shorter than this has no direction (start-up), m/s^2.
constexpr float kMinGravity_mps2 = 1e-3f;

constexpr const char* kChannelNames[ActivityFeatures::kChannelCount] = {
    "accel_norm", "lin_vertical", "lin_horizontal", "yaw_rate", "tilt_rate", "up_x",   "up_y", "up_z",
    "baro_speed", "accel_x",      "accel_y",        "accel_z",  "gyro_x",    "gyro_y", "gyro_z", "jerk"};
constexpr const char* kStatNames[ActivityFeatures::kStatsPerChannel] = {"mean", "std", "min", "max",
                                                                        "trend"};
constexpr const char* kSpectralChannelNames[ActivityFeatures::kSpectralChannels] = {"lin_vertical",
                                                                                   "lin_horizontal"};
constexpr const char* kSpectralNames[ActivityFeatures::kSpectralPerChannel] = {
    "band0", "band1", "band2", "band3", "band4", "dominant_hz", "log_power", "peak_share"};

/// Twiddle factors of the 64-point FFT, e^(-2 pi i k / 64) for k < 32: the
/// values cosf and sinf (glibc) give for the float angle -2 kPi k / 64, which
/// the features of the shipped models were computed with, as constant data
/// (flash on the firmware, and the same on every target).
struct Twiddle {
  float re, im;
};
constexpr Twiddle kTwiddles[ActivityFeatures::kFftSize / 2] = {
    {0x1p+0, -0x0p+0},
    {0x1.fd88dap-1, -0x1.917a6cp-4},
    {0x1.f6297cp-1, -0x1.8f8b84p-3},
    {0x1.e9f416p-1, -0x1.294064p-2},
    {0x1.d906bcp-1, -0x1.87de2cp-2},
    {0x1.c38b2ep-1, -0x1.e2b5d4p-2},
    {0x1.a9b662p-1, -0x1.1c73b4p-1},
    {0x1.8bc806p-1, -0x1.44cf34p-1},
    {0x1.6a09e6p-1, -0x1.6a09e6p-1},
    {0x1.44cf32p-1, -0x1.8bc806p-1},
    {0x1.1c73b2p-1, -0x1.a9b664p-1},
    {0x1.e2b5cep-2, -0x1.c38b3p-1},
    {0x1.87de2ap-2, -0x1.d906bcp-1},
    {0x1.29406p-2, -0x1.e9f416p-1},
    {0x1.8f8b78p-3, -0x1.f6297ep-1},
    {0x1.917a6ap-4, -0x1.fd88dap-1},
    {-0x1.777a5cp-25, -0x1p+0},
    {-0x1.917a82p-4, -0x1.fd88dap-1},
    {-0x1.8f8b84p-3, -0x1.f6297cp-1},
    {-0x1.294066p-2, -0x1.e9f414p-1},
    {-0x1.87de3p-2, -0x1.d906bcp-1},
    {-0x1.e2b5dap-2, -0x1.c38b2ep-1},
    {-0x1.1c73b8p-1, -0x1.a9b66p-1},
    {-0x1.44cf32p-1, -0x1.8bc808p-1},
    {-0x1.6a09e6p-1, -0x1.6a09e6p-1},
    {-0x1.8bc808p-1, -0x1.44cf32p-1},
    {-0x1.a9b664p-1, -0x1.1c73b2p-1},
    {-0x1.c38b32p-1, -0x1.e2b5ccp-2},
    {-0x1.d906cp-1, -0x1.87de2p-2},
    {-0x1.e9f416p-1, -0x1.294066p-2},
    {-0x1.f6297ep-1, -0x1.8f8b82p-3},
    {-0x1.fd88dap-1, -0x1.917a6p-4},
};

/// The twiddles each stage of the FFT uses, contiguous (so that the
/// butterflies of a stage vectorise), re and im apart: the stage of span m
/// (half h = m / 2) reads w_j = kTwiddles[j * kFftSize / m], j < h, from
/// offset h - 2 (stages 4 .. kFftSize; the first stage needs none).
struct StageTwiddles {
  float re[ActivityFeatures::kFftSize - 2];
  float im[ActivityFeatures::kFftSize - 2];
  constexpr StageTwiddles() : re(), im() {
    for (int half = 2; half < ActivityFeatures::kFftSize; half <<= 1) {
      const int stride = ActivityFeatures::kFftSize / (2 * half);
      for (int j = 0; j < half; ++j) {
        re[half - 2 + j] = kTwiddles[j * stride].re;
        im[half - 2 + j] = kTwiddles[j * stride].im;
      }
    }
  }
};
constexpr StageTwiddles kStageTwiddles;

/// Load order of the in-place radix-2 FFT: the bit reversal of each index.
struct BitReverse {
  uint8_t index[ActivityFeatures::kFftSize];
  constexpr BitReverse() : index() {
    constexpr int kBits = 6;
    static_assert((1 << kBits) == ActivityFeatures::kFftSize, "kBits must match kFftSize");
    for (int i = 0; i < ActivityFeatures::kFftSize; ++i) {
      int r = 0;
      for (int bit = 0; bit < kBits; ++bit) r |= ((i >> bit) & 1) << (kBits - 1 - bit);
      index[i] = static_cast<uint8_t>(r);
    }
  }
};
constexpr BitReverse kBitReverse;
static_assert(kBitReverse.index[1] == ActivityFeatures::kFftSize / 2 &&
                  kBitReverse.index[ActivityFeatures::kFftSize / 2] == 1,
              "power_spectra's fused first stage pairs i and i + kFftSize / 2");

// "channel.stat" for every feature, built once (host reports only).
struct FeatureNames {
  char text[ActivityFeatures::kFeatureCount][32];
  FeatureNames() {
    int i = 0;
    for (const char* c : kChannelNames) {
      for (const char* s : kStatNames) join(text[i++], c, s);
    }
    for (const char* c : kSpectralChannelNames) {
      for (const char* s : kSpectralNames) join(text[i++], c, s);
    }
    join(text[i++], "posture", "tilt_from_gait");
    join(text[i++], "posture", "up_change");
    join(text[i++], "gait", "vertical_share");
    join(text[i++], "sway", "yaw_rate_log_std");
    join(text[i++], "sway", "yaw_wander_log_std");
    join(text[i++], "lin_vertical", "skew");
    join(text[i++], "lin_vertical", "positive_share");
    join(text[i++], "vertical_jerk", "skew");
    join(text[i++], "posture", "last_rise_m");
    join(text[i++], "posture", "last_turn_x");
    join(text[i++], "posture", "last_turn_y");
    join(text[i++], "posture", "last_turn_z");
  }
  static void join(char* out, const char* a, const char* b) {
    int n = 0;
    while (*a != '\0' && n < 30) out[n++] = *a++;
    out[n++] = '.';
    while (*b != '\0' && n < 31) out[n++] = *b++;
    out[n] = '\0';
  }
};

// Per-channel updates of window accumulators from one block (each a single
// contiguous loop, so that it vectorises).
inline void copy_channels(const float* __restrict src, float* __restrict dst) {
  for (int c = 0; c < ActivityFeatures::kChannelCount; ++c) dst[c] = src[c];
}
inline void add_channels(const float* __restrict src, float* __restrict acc) {
  for (int c = 0; c < ActivityFeatures::kChannelCount; ++c) acc[c] += src[c];
}
// Skewness (third standardised moment) from the power sums of n values
// (inv_n = 1 / n); 0 below kSkewMinVariance.
inline float skewness(float s1, float s2, float s3, float inv_n) {
  const float mean = s1 * inv_n;
  const float var = s2 * inv_n - mean * mean;
  if (!(var > kSkewMinVariance)) return 0.0f;
  const float m3 = s3 * inv_n - 3.0f * mean * s2 * inv_n + 2.0f * mean * mean * mean;
  return m3 / (var * std::sqrt(var));
}

// min/max written accumulator-first: x86's minss/maxss then take the block's
// value straight from memory (the compiler keeps the 16 accumulators in
// registers and does not vectorise these). A tie keeps the block's value
// instead of the accumulator's, which differ at most in the sign of a zero:
// the same number to every comparison.
inline void min_channels(const float* __restrict src, float* __restrict acc) {
  for (int c = 0; c < ActivityFeatures::kChannelCount; ++c) acc[c] = acc[c] < src[c] ? acc[c] : src[c];
}
inline void max_channels(const float* __restrict src, float* __restrict acc) {
  for (int c = 0; c < ActivityFeatures::kChannelCount; ++c) acc[c] = acc[c] > src[c] ? acc[c] : src[c];
}

}  // namespace

constexpr float ActivityFeatures::kBandEdges_hz[];

const char* ActivityFeatures::feature_name(int i) {
  static const FeatureNames names;
  return (i >= 0 && i < kFeatureCount) ? names.text[i] : nullptr;
}

int ActivityFeatures::feature_index(const char* name) {
  for (int i = 0; i < kFeatureCount; ++i) {
    if (std::strcmp(feature_name(i), name) == 0) return i;
  }
  return -1;
}

ActivityFeatures::ActivityFeatures(const ActivityFeatureSettings& settings) { configure(settings); }

namespace {
/// x rounded and held to [1, most] (not finite, or below 1: 1).
int whole_count(float x, int most) {
  const float n = std::round(x);
  if (!(n >= 1.0f)) return 1;
  return n < static_cast<float>(most) ? static_cast<int>(n) : most;
}
/// The spectrum decimation configure() uses: 1 out of range.
int valid_decimation(int d) { return d >= 1 && d <= ActivityFeatures::kMaxSpectrumDecimation ? d : 1; }
/// `ticks` rounded to the nearest multiple of d, at least d and at most
/// ActivityFeatures::kMaxWindowTicks (d <= kMaxSpectrumDecimation).
int whole_points(int ticks, int d) {
  int n = (ticks + d / 2) / d * d;
  if (n < d) n = d;
  while (n > ActivityFeatures::kMaxWindowTicks) n -= d;
  return n;
}
static_assert(ActivityFeatures::kMaxSpectrumDecimation <= ActivityFeatures::kMaxWindowTicks,
              "a hop of one decimated point fits the longest window");
}  // namespace

bool ActivityFeatures::fits(float rate_hz, float window_s, float hop_s, int spectrum_decimation) {
  if (!(rate_hz >= kMinRateHz && rate_hz <= kMaxRateHz)) return false;
  if (spectrum_decimation != valid_decimation(spectrum_decimation)) return false;
  const float hop_ticks = std::round(hop_s * rate_hz);
  if (!(hop_ticks >= 1.0f && hop_ticks <= static_cast<float>(kMaxWindowTicks))) return false;
  if (static_cast<int>(hop_ticks) % spectrum_decimation != 0) return false;
  const float blocks = std::round(window_s * rate_hz / hop_ticks);
  return blocks >= 1.0f && blocks <= static_cast<float>(kMaxBlocks) &&
         blocks * hop_ticks <= static_cast<float>(kMaxWindowTicks);
}

void ActivityFeatures::configure(const ActivityFeatureSettings& settings) {
  settings_ = settings;
  float rate_hz = positive_finite(settings.rate_hz) ? settings.rate_hz : ActivityFeatureSettings{}.rate_hz;
  rate_hz = std::fmin(std::fmax(rate_hz, kMinRateHz), kMaxRateHz);
  settings_.rate_hz = rate_hz;
  tick_period_s_ = 1.0f / rate_hz;
  tick_period_us_ = static_cast<int64_t>(std::lround(kUsPerS / rate_hz));
  const int decimation = valid_decimation(settings.spectrum_decimation);
  settings_.spectrum_decimation = decimation;
  inv_decimation_ = 1.0f / static_cast<float>(decimation);
  block_ticks_ = whole_points(whole_count(settings.hop_s * rate_hz, kMaxWindowTicks), decimation);
  blocks_per_window_ = whole_count(settings.window_s * rate_hz / static_cast<float>(block_ticks_), kMaxBlocks);
  while (blocks_per_window_ > 1 && blocks_per_window_ * block_ticks_ > kMaxWindowTicks) --blocks_per_window_;
  if (settings_.window_stride_hops < 1) settings_.window_stride_hops = 1;
  const float hop_s = static_cast<float>(block_ticks_) / rate_hz;
  {
    const float tau_s = settings_.sway_tau_s > 0.0f ? settings_.sway_tau_s : 0.0f;
    sway_level_.k = hop_s / (tau_s + hop_s);
  }
  inv_block_ticks_ = 1.0f / static_cast<float>(block_ticks_);
  const int window_points = window_ticks() / decimation;  // hops are whole points
  fft_span_ = window_points < kFftSize ? window_points : kFftSize;
  inv_fft_span_ = 1.0f / static_cast<float>(fft_span_);
  hann_power_ = 0.0f;
  for (int i = 0; i < kFftSize; ++i) {
    // Periodic Hann over the span; zero beyond it (zero padding).
    hann_[i] = i < fft_span_
                   ? 0.5f * (1.0f - std::cos(2.0f * kPi * (i + 0.5f) / fft_span_))
                   : 0.0f;
    hann_power_ += hann_[i] * hann_[i];
  }
  // The points' rate over kFftSize (for decimation 1 the very expression the
  // shipped models' features were computed with).
  const float point_rate_hz = decimation == 1 ? rate_hz : rate_hz * inv_decimation_;
  bin_hz_ = point_rate_hz / kFftSize;
  const float bin_hz = bin_hz_;
  // Band b starts at its first bin (k >= 1) at or above its lower edge.
  for (int b = 0; b <= kBandCount; ++b) {
    int k = 1;
    while (k <= kFftSize / 2 && k * bin_hz < kBandEdges_hz[b]) ++k;
    band_first_bin_[b] = static_cast<uint8_t>(k);
  }
  gait_bin_lo_ = static_cast<int>(std::ceil(kGaitMin_hz / bin_hz));
  gait_bin_hi_ = static_cast<int>(std::floor(kGaitMax_hz / bin_hz));
  if (gait_bin_lo_ < 1) gait_bin_lo_ = 1;
  if (gait_bin_hi_ > kFftSize / 2) gait_bin_hi_ = kFftSize / 2;
  if (gait_bin_hi_ < gait_bin_lo_) gait_bin_hi_ = gait_bin_lo_;
  stream_started_ = false;
  baro_seen_ = false;
  baro_speed_mps_ = 0.0f;
  gait_up_valid_ = false;
  gait_up_ = Vec3{};
  rise_still_hops_ = static_cast<int>(std::ceil(settings_.rise_still_s / hop_s - kRiseHopsSlack));
  if (rise_still_hops_ < 1) rise_still_hops_ = 1;
  rise_held_m_ = 0.0f;
  turn_held_ = Vec3{};
  reset();
}

void ActivityFeatures::reset() {
  have_prev_ = false;
  stream_started_ = false;
  block_head_ = 0;
  block_fill_ = 0;
  blocks_done_ = 0;
  hops_to_window_ = 0;  // the first full window is evaluated
  sway_level_.reset();
  sway_mean_rps_ = 0.0f;
  sway_var_rps2_ = 0.0f;
  have_prev_tick_ = false;
  prev_tick_vertical_mps2_ = 0.0f;
  // The held rise is kept across a hole (like the posture reference); the
  // integral needs a new still anchor.
  rise_anchored_ = false;
  rise_still_run_ = 0;
  rise_candidate_valid_ = false;
  ring_head_ = 0;
  point_fill_ = 0;
  for (auto& ring : spectral_ring_) {
    for (float& v : ring) v = 0.0f;
  }
  for (float& f : features_) f = 0.0f;
  window_ = ActivityWindow{};
  window_.features = features_;
}

void ActivityFeatures::channels_of(const ImuFrame& f, float* out) {
  const ImuSample& s = *f.sample;
  out[kAccelNorm] = s.accel_mps2.norm();
  const Vec3& lin = f.linear_accel_world_mps2;
  out[kLinVertical] = lin.z;
  out[kLinHorizontal] = std::sqrt(lin.x * lin.x + lin.y * lin.y);
  const float g = f.gravity_device_mps2.norm();
  const Vec3 up = g > kMinGravity_mps2 ? f.gravity_device_mps2 * (1.0f / g) : Vec3{};
  if (s.has_gyro) {
    const float yaw = s.gyro_rps.dot(up);
    out[kYawRate] = yaw;
    out[kTiltRate] = (s.gyro_rps - up * yaw).norm();
  } else {
    out[kYawRate] = 0.0f;
    out[kTiltRate] = 0.0f;
  }
  out[kUpX] = up.x;
  out[kUpY] = up.y;
  out[kUpZ] = up.z;
  out[kBaroSpeed] = baro_speed_mps_;
  out[kAccelX] = s.accel_mps2.x;
  out[kAccelY] = s.accel_mps2.y;
  out[kAccelZ] = s.accel_mps2.z;
  out[kGyroX] = s.has_gyro ? s.gyro_rps.x : 0.0f;
  out[kGyroY] = s.has_gyro ? s.gyro_rps.y : 0.0f;
  out[kGyroZ] = s.has_gyro ? s.gyro_rps.z : 0.0f;
  out[kJerk] = have_prev_ && f.dt_s > 0.0f ? (lin - prev_lin_mps2_).norm() / f.dt_s : 0.0f;
  prev_lin_mps2_ = lin;
}

void ActivityFeatures::on_baro(int64_t t_us, float altitude_m) {
  if (baro_seen_ && t_us > baro_t_us_) {
    const float dt_s = static_cast<float>(t_us - baro_t_us_) / kUsPerS;
    const float raw_mps = (altitude_m - baro_alt_m_) / dt_s;
    const float tau_s = settings_.baro_speed_tau_s > 0.0f ? settings_.baro_speed_tau_s : dt_s;
    baro_speed_mps_ += (dt_s / (tau_s + dt_s)) * (raw_mps - baro_speed_mps_);
  }
  baro_seen_ = true;
  baro_t_us_ = t_us;
  baro_alt_m_ = altitude_m;
}

bool ActivityFeatures::on_imu(const ImuFrame& frame) {
  if (frame.sample == nullptr) return false;
  const int64_t t_us = frame.sample->t_us;
  float ch[kChannelCount];
  channels_of(frame, ch);
  const int64_t max_interval_us = static_cast<int64_t>(settings_.max_interval_s * kUsPerS);
  if (have_prev_ && (t_us <= prev_t_us_ || t_us - prev_t_us_ > max_interval_us)) {
    if (t_us <= prev_t_us_) return false;  // the pipeline refuses these; be safe
    reset();
  }
  if (!stream_started_) {
    stream_started_ = true;
    stream_start_us_ = t_us;
  }
  bool completed = false;
  if (!have_prev_) {
    have_prev_ = true;
    next_tick_us_ = t_us;
    prev_t_us_ = t_us;
    for (int c = 0; c < kChannelCount; ++c) prev_ch_[c] = ch[c];
  }
  const int64_t span_us = t_us - prev_t_us_;
  while (next_tick_us_ <= t_us) {
    float tick[kChannelCount];
    const float a = span_us > 0 ? static_cast<float>(next_tick_us_ - prev_t_us_) / static_cast<float>(span_us)
                                : 1.0f;
    for (int c = 0; c < kChannelCount; ++c) tick[c] = prev_ch_[c] + a * (ch[c] - prev_ch_[c]);
    last_tick_us_ = next_tick_us_;
    next_tick_us_ += tick_period_us_;
    push_tick(tick);
    if (block_fill_ == 0 && blocks_done_ >= blocks_per_window_) {
      if (hops_to_window_ == 0) {
        compute_window();
        completed = true;
        hops_to_window_ = settings_.window_stride_hops;
      }
      --hops_to_window_;
    }
  }
  prev_t_us_ = t_us;
  for (int c = 0; c < kChannelCount; ++c) prev_ch_[c] = ch[c];
  return completed;
}

void ActivityFeatures::push_tick(const float* ch) {
  Block& b = blocks_[block_head_];
  const int n = ++block_fill_;
  // Step shape: power sums (the window's moments come from their totals).
  const float v = ch[kLinVertical];
  const float j = have_prev_tick_ ? (v - prev_tick_vertical_mps2_) * settings_.rate_hz : 0.0f;
  prev_tick_vertical_mps2_ = v;
  have_prev_tick_ = true;
  if (rise_anchored_) {
    // Rectangle rule, speed first: the drift removal in update_rise assumes it.
    rise_speed_mps_ += (ch[kAccelNorm] - rise_gravity_mps2_) * tick_period_s_;
    rise_height_m_ += rise_speed_mps_ * tick_period_s_;
  }
  const float v2 = v * v, j2 = j * j;
  const float shape[kShapeSums] = {v, v2, v2 * v, j, j2, j2 * j, v > 0.0f ? 1.0f : 0.0f};
  if (n == 1) {
    for (int c = 0; c < kChannelCount; ++c) {
      b.mean[c] = ch[c];
      b.m2[c] = 0.0f;
      b.min[c] = ch[c];
      b.max[c] = ch[c];
    }
    for (int s = 0; s < kShapeSums; ++s) b.shape[s] = shape[s];
  } else {
    for (int s = 0; s < kShapeSums; ++s) b.shape[s] += shape[s];
    // Branch-free min/max so that the channel loop vectorises.
    const float inv_n = 1.0f / static_cast<float>(n);
    for (int c = 0; c < kChannelCount; ++c) {
      const float x = ch[c];
      const float delta = x - b.mean[c];
      const float mean = b.mean[c] + delta * inv_n;
      b.mean[c] = mean;
      b.m2[c] += delta * (x - mean);
      b.min[c] = x < b.min[c] ? x : b.min[c];
      b.max[c] = x > b.max[c] ? x : b.max[c];
    }
  }
  // A spectral point: the tick itself, or the mean of spectrum_decimation ticks.
  float point_v = ch[kLinVertical], point_h = ch[kLinHorizontal];
  bool point_done = true;
  if (settings_.spectrum_decimation > 1) {
    point_sum_[0] = point_fill_ == 0 ? point_v : point_sum_[0] + point_v;
    point_sum_[1] = point_fill_ == 0 ? point_h : point_sum_[1] + point_h;
    point_done = ++point_fill_ == settings_.spectrum_decimation;
    if (point_done) {
      point_fill_ = 0;
      point_v = point_sum_[0] * inv_decimation_;
      point_h = point_sum_[1] * inv_decimation_;
    }
  }
  if (point_done) {
    spectral_ring_[0][ring_head_] = point_v;
    spectral_ring_[1][ring_head_] = point_h;
    ring_head_ = ring_head_ + 1 == kRingPoints ? 0 : ring_head_ + 1;
  }
  if (n == block_ticks_) {
    update_sway(b);
    update_rise(b);
    block_fill_ = 0;
    block_head_ = (block_head_ + 1) % kMaxBlocks;
    if (blocks_done_ < kMaxBlocks) ++blocks_done_;
  }
}

void ActivityFeatures::update_sway(const Block& b) {
  // Plain mean over the first blocks, then the exponential one: no start-up bias.
  const float var = b.m2[kYawRate] * inv_block_ticks_;
  sway_level_.update(0.5f * std::log(var + kSwayStdFloor * kSwayStdFloor));
  // The wander: exponentially weighted variance of the hop means, with the
  // level's weights (1/n at first: the exact running one), each deviation
  // clipped to kSwayClipStd running stds once warm, so that a posture
  // transition (yaw rates ten times the sway's) raises it by a bounded factor.
  const float w = sway_level_.gain();
  float d = b.mean[kYawRate] - sway_mean_rps_;
  if (!sway_level_.averaging) {
    const float limit = kSwayClipStd * std::sqrt(sway_var_rps2_) + kSwayStdFloor;
    d = d > limit ? limit : (d < -limit ? -limit : d);
  }
  sway_mean_rps_ += w * d;
  sway_var_rps2_ = (1.0f - w) * (sway_var_rps2_ + w * d * d);
}

void ActivityFeatures::update_rise(const Block& b) {
  const float hop_s = static_cast<float>(block_ticks_) * tick_period_s_;
  if (rise_anchored_) rise_span_s_ += hop_s;
  const float gravity_mps2 = b.mean[kAccelNorm];
  const bool still = b.m2[kAccelNorm] * inv_block_ticks_ <
                     settings_.rise_still_std_mps2 * settings_.rise_still_std_mps2;
  if (!still) {
    rise_still_run_ = 0;
    rise_candidate_valid_ = false;
    // Longer than any transition: a walk (or a long fidget), which ends upright.
    if (rise_anchored_ && rise_span_s_ > settings_.rise_max_motion_s) {
      rise_held_m_ = settings_.rise_prior_m;
      turn_held_ = Vec3{};
      rise_anchored_ = false;
    }
    return;
  }
  if (++rise_still_run_ == 1 && rise_anchored_) {
    // The motion ends at this hop. With v(t) the integrated speed over the
    // span T and v(T) its end value, removing the drift v(T) t / T (zero
    // speed at both still ends) takes v(T) T / 2 off the height; the
    // gravity read at the two ends, g0 and g1, differs slightly (the
    // accelerometer's bias and scale per axis, another posture), and taking
    // it as the ramp g0 + (g1 - g0) t / T instead of g0 adds
    // (g1 - g0) T^2 / 12 once the drift is removed.
    const float span_s = rise_span_s_;
    rise_candidate_m_ = rise_height_m_ - 0.5f * rise_speed_mps_ * span_s +
                        (gravity_mps2 - rise_gravity_mps2_) * span_s * span_s * (1.0f / 12.0f);
    const float motion_s = span_s - hop_s;
    rise_candidate_valid_ = motion_s >= settings_.rise_min_motion_s && motion_s <= settings_.rise_max_motion_s;
  }
  if (rise_still_run_ >= rise_still_hops_) {
    const Vec3 up{b.mean[kUpX], b.mean[kUpY], b.mean[kUpZ]};
    if (rise_candidate_valid_) {
      rise_held_m_ = rise_candidate_m_;
      // Taken once the still run is long enough: the fused up direction lags
      // the transition's fast turn and has settled by then.
      turn_held_ = up - rise_anchor_up_;
    }
    rise_candidate_valid_ = false;
    // (Re-)anchor on the newest still hop.
    rise_anchored_ = true;
    rise_anchor_up_ = up;
    rise_gravity_mps2_ = gravity_mps2;
    rise_speed_mps_ = 0.0f;
    rise_height_m_ = 0.0f;
    rise_span_s_ = 0.0f;
  }
}

void ActivityFeatures::compute_window() {
  const int nb = blocks_per_window_;
  const int first = (block_head_ - nb + kMaxBlocks) % kMaxBlocks;
  const int half = nb / 2;
  const float inv_nb = 1.0f / static_cast<float>(nb);
  const float inv_half = half > 0 ? 1.0f / static_cast<float>(half) : 0.0f;
  const float inv_total = 1.0f / static_cast<float>(nb * block_ticks_);
  // Blocks outer, channels inner (contiguous, vectorisable); each channel's
  // sums still run over the blocks in window order. One statistic per loop:
  // a fused loop keeps 7 x 16 accumulators live, which the compiler spills
  // instead of vectorising.
  float mean[kChannelCount], lo[kChannelCount], hi[kChannelCount];
  float first_half[kChannelCount], second_half[kChannelCount], m2[kChannelCount], spread[kChannelCount];
  const Block* window_blocks[kMaxBlocks];
  for (int k = 0, i = first; k < nb; ++k, i = i + 1 == kMaxBlocks ? 0 : i + 1) window_blocks[k] = &blocks_[i];
  for (int c = 0; c < kChannelCount; ++c) {
    mean[c] = 0.0f;
    first_half[c] = 0.0f;
    second_half[c] = 0.0f;
    m2[c] = 0.0f;
    spread[c] = 0.0f;
  }
  copy_channels(window_blocks[0]->min, lo);
  copy_channels(window_blocks[0]->max, hi);
  for (int k = 0; k < nb; ++k) add_channels(window_blocks[k]->mean, mean);
  for (int k = 0; k < nb; ++k) min_channels(window_blocks[k]->min, lo);
  for (int k = 0; k < nb; ++k) max_channels(window_blocks[k]->max, hi);
  for (int k = 0; k < half; ++k) add_channels(window_blocks[k]->mean, first_half);
  for (int k = nb - half; k < nb; ++k) add_channels(window_blocks[k]->mean, second_half);
  for (int k = 0; k < nb; ++k) add_channels(window_blocks[k]->m2, m2);
  for (int c = 0; c < kChannelCount; ++c) mean[c] *= inv_nb;
  // Chan et al.: M2 = sum of block M2 + n_block * sum of (block mean - mean)^2.
  for (int k = 0; k < nb; ++k) {
    const float* block_mean = window_blocks[k]->mean;
    for (int c = 0; c < kChannelCount; ++c) {
      const float d = block_mean[c] - mean[c];
      spread[c] += d * d;
    }
  }
  float* out = features_;
  for (int c = 0; c < kChannelCount; ++c) {
    const float var = (m2[c] + spread[c] * static_cast<float>(block_ticks_)) * inv_total;
    out[0] = mean[c];
    out[1] = var > 0.0f ? std::sqrt(var) : 0.0f;
    out[2] = lo[c];
    out[3] = hi[c];
    out[4] = (second_half[c] - first_half[c]) * inv_half;
    out += kStatsPerChannel;
  }
  float power[kSpectralChannels];
  compute_spectrum(out, power);
  out += kSpectralChannels * kSpectralPerChannel;
  // Posture against the walking reference (see the header).
  const Vec3 up = Vec3{features_[kUpX * kStatsPerChannel], features_[kUpY * kStatsPerChannel],
                       features_[kUpZ * kStatsPerChannel]}.normalized();
  const float* vertical_spectrum = features_ + kChannelCount * kStatsPerChannel;
  const float dominant_hz = vertical_spectrum[kBandCount];
  const bool walking = features_[kAccelNorm * kStatsPerChannel + 1] >= settings_.gait_min_std_mps2 &&
                       dominant_hz >= kWalkStepMin_hz && dominant_hz <= kWalkStepMax_hz;
  if (walking && up.norm_sq() > 0.0f) {
    gait_up_ = gait_up_valid_ ? (gait_up_ + (up - gait_up_) * settings_.gait_reference_weight).normalized() : up;
    gait_up_valid_ = true;
  }
  if (gait_up_valid_) {
    float c = up.dot(gait_up_);
    c = c > 1.0f ? 1.0f : (c < -1.0f ? -1.0f : c);
    out[0] = std::acos(c);
  } else {
    out[0] = kNoReference;
  }
  // Turn of the up direction between the window's halves (see the header).
  if (half > 0) {
    const Vec3 up_first = Vec3{first_half[kUpX], first_half[kUpY], first_half[kUpZ]}.normalized();
    const Vec3 up_second = Vec3{second_half[kUpX], second_half[kUpY], second_half[kUpZ]}.normalized();
    float c = up_first.dot(up_second);
    c = c > 1.0f ? 1.0f : (c < -1.0f ? -1.0f : c);
    out[1] = std::acos(c);
  } else {
    out[1] = 0.0f;
  }
  // A posture transition restarts the sway levels: what came before it is
  // another posture.
  if (out[1] > kSwayRestartTurn_rad) sway_level_.restart();
  out += kPostureFeatures;
  out[0] = power[0] / (power[0] + power[1] + kPowerFloor);
  out += kGaitFeatures;
  out[0] = sway_level_.y;
  out[1] = 0.5f * std::log(sway_var_rps2_ + kSwayStdFloor * kSwayStdFloor);
  out += kSwayFeatures;
  // Step shape from the blocks' power sums.
  float shape[kShapeSums] = {};
  for (int k = 0; k < nb; ++k) {
    for (int s = 0; s < kShapeSums; ++s) shape[s] += window_blocks[k]->shape[s];
  }
  out[0] = skewness(shape[kV1], shape[kV2], shape[kV3], inv_total);
  out[1] = shape[kVPositive] * inv_total;
  out[2] = skewness(shape[kJ1], shape[kJ2], shape[kJ3], inv_total);
  out += kShapeFeatures;
  out[0] = rise_held_m_;
  out += kRiseFeatures;
  out[0] = turn_held_.x;
  out[1] = turn_held_.y;
  out[2] = turn_held_.z;
  const int64_t window_span_us = static_cast<int64_t>(window_ticks() - 1) * tick_period_us_;
  window_.t_end_us = last_tick_us_;
  window_.t_start_us = last_tick_us_ - window_span_us;
  window_.t_centre_us = last_tick_us_ - window_span_us / 2;
  window_.features = features_;
}

void ActivityFeatures::power_spectra(const float* a, const float* b, float* power_a, float* power_b) const {
  float re[kFftSize], im[kFftSize];
  float mean_a = 0.0f, mean_b = 0.0f;
  for (int i = 0; i < fft_span_; ++i) {
    mean_a += a[i];
    mean_b += b[i];
  }
  mean_a *= inv_fft_span_;
  mean_b *= inv_fft_span_;
  // Bit-reversed load fused with the first stage (every twiddle exactly 1):
  // index i < kFftSize / 2 lands on an even r and i + kFftSize / 2 on r + 1,
  // and the butterfly of that pair is their sum and difference (the same
  // operations on the same operands as a separate pass). Past the span the
  // signal is zero-padded.
  constexpr int kHalf = kFftSize / 2;
  const int span = fft_span_;
  const int both = span > kHalf ? span - kHalf : 0;  // i and i + kHalf in the span
  const int single = span < kHalf ? span : kHalf;    // i in the span
  int i = 0;
  for (; i < both; ++i) {
    const int r = kBitReverse.index[i];
    const float a0 = (a[i] - mean_a) * hann_[i], a1 = (a[i + kHalf] - mean_a) * hann_[i + kHalf];
    const float b0 = (b[i] - mean_b) * hann_[i], b1 = (b[i + kHalf] - mean_b) * hann_[i + kHalf];
    re[r] = a0 + a1;
    re[r + 1] = a0 - a1;
    im[r] = b0 + b1;
    im[r + 1] = b0 - b1;
  }
  for (; i < single; ++i) {
    const int r = kBitReverse.index[i];
    const float a0 = (a[i] - mean_a) * hann_[i], b0 = (b[i] - mean_b) * hann_[i];
    re[r] = a0 + 0.0f;
    re[r + 1] = a0 - 0.0f;
    im[r] = b0 + 0.0f;
    im[r + 1] = b0 - 0.0f;
  }
  for (; i < kHalf; ++i) {
    const int r = kBitReverse.index[i];
    re[r] = 0.0f;
    re[r + 1] = 0.0f;
    im[r] = 0.0f;
    im[r + 1] = 0.0f;
  }
  for (int m = 4; m <= kFftSize; m <<= 1) {
    const int half = m >> 1;
    const float* w_re = kStageTwiddles.re + half - 2;
    const float* w_im = kStageTwiddles.im + half - 2;
    for (int k = 0; k < kFftSize; k += m) {
      for (int j = 0; j < half; ++j) {
        const int p = k + j, q = p + half;
        const float tr = w_re[j] * re[q] - w_im[j] * im[q];
        const float ti = w_re[j] * im[q] + w_im[j] * re[q];
        re[q] = re[p] - tr;
        im[q] = im[p] - ti;
        re[p] += tr;
        im[p] += ti;
      }
    }
  }
  // Z = A + iB with A, B the spectra of the real signals a and b:
  // A_k = (Z_k + conj Z_{N-k}) / 2, B_k = (Z_k - conj Z_{N-k}) / 2i.
  for (int k = 0; k <= kFftSize / 2; ++k) {
    const int nk = (kFftSize - k) & (kFftSize - 1);
    const float ar = 0.5f * (re[k] + re[nk]), ai = 0.5f * (im[k] - im[nk]);
    const float br = 0.5f * (im[k] + im[nk]), bi = -0.5f * (re[k] - re[nk]);
    power_a[k] = ar * ar + ai * ai;
    power_b[k] = br * br + bi * bi;
  }
}

void ActivityFeatures::compute_spectrum(float* out, float* power_out) {
  // The span is centred on the window's centre. The window ends on a hop,
  // a whole number of points: the ring's newest point is its last.
  const int window = window_ticks() / settings_.spectrum_decimation;
  const int start_offset = (window - fft_span_) / 2;
  int start = ring_head_ - (window - start_offset);
  if (start < 0) start += kRingPoints;
  float a[kFftSize], b[kFftSize];
  // The span in at most two contiguous runs of the ring.
  const int first_run = kRingPoints - start < fft_span_ ? kRingPoints - start : fft_span_;
  for (int i = 0; i < first_run; ++i) {
    a[i] = spectral_ring_[0][start + i];
    b[i] = spectral_ring_[1][start + i];
  }
  for (int i = first_run; i < fft_span_; ++i) {
    a[i] = spectral_ring_[0][i - first_run];
    b[i] = spectral_ring_[1][i - first_run];
  }
  float power[kSpectralChannels][kFftSize / 2 + 1];
  power_spectra(a, b, power[0], power[1]);
  const float bin_hz = bin_hz_;
  for (int s = 0; s < kSpectralChannels; ++s) {
    // The total in bin order, each band's sum over its own bins.
    const float* p = power[s];
    float bands[kBandCount];
    float total = 0.0f;
    int k = 1;
    for (; k < band_first_bin_[0]; ++k) total += p[k];
    for (int b = 0; b < kBandCount; ++b) {
      float sum = 0.0f;
      for (; k < band_first_bin_[b + 1]; ++k) {
        sum += p[k];
        total += p[k];
      }
      bands[b] = sum;
    }
    for (; k <= kFftSize / 2; ++k) total += p[k];
    int peak = gait_bin_lo_;
    for (k = gait_bin_lo_ + 1; k <= gait_bin_hi_; ++k) {
      if (p[k] > p[peak]) peak = k;
    }
    const float inv_total = 1.0f / (total + kPowerFloor);
    for (int b = 0; b < kBandCount; ++b) out[b] = bands[b] * inv_total;
    out[kBandCount] = peak * bin_hz;
    out[kBandCount + 1] = std::log(total / hann_power_ + kPowerFloor);
    // The peak and its neighbours: a Hann window spreads a pure tone over three bins.
    // Bin 0 (the mean, removed) is not part of the total.
    const float near_peak = (peak > 1 ? power[s][peak - 1] : 0.0f) + power[s][peak] +
                            (peak < kFftSize / 2 ? power[s][peak + 1] : 0.0f);
    out[kBandCount + 2] = near_peak * inv_total;
    power_out[s] = total / hann_power_;
    out += kSpectralPerChannel;
  }
}

}  // namespace kinema
