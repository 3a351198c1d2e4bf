// kinema — streaming windowed features for activity classification.
//
// Every IMU frame is resampled (linear interpolation) onto a fixed internal
// rate, so that a model trained at one sampling rate runs at any other. Each
// resampled tick carries kChannelCount orientation-free channels built from
// the fused state (ImuFrame): acceleration magnitude, vertical and horizontal
// world-frame linear acceleration, the rotation rate about the vertical (yaw
// rate = gyro . up) and about horizontal axes (tilt rate), the up direction
// in the device frame (gravity direction: posture), and the barometer's
// vertical speed. A window of `window_s` is evaluated every `hop_s`:
//   * per channel mean, standard deviation, min, max, and the trend (mean of
//     the window's second half minus its first half: which way a posture
//     changes, standing up vs sitting down);
//   * spectra of the vertical and horizontal linear acceleration from one
//     64-point complex FFT (the two real signals packed as re + i im), Hann
//     window centred on the window's centre (on its ticks, or on the means
//     of spectrum_decimation ticks: a longer span, finer bins): band power
//     fractions, dominant
//     frequency (gait cadence), log total power, the share of the power at
//     the dominant frequency (gait regularity), and the vertical share of the
//     two channels' power;
//   * posture: the tilt against the up direction held while last walking,
//     and the turn of the up direction between the window's halves;
//   * sway: over the last `sway_tau_s` (first-order running means, longer
//     than a window), the level of the yaw rate (mean of the log of each
//     hop's standard deviation) and its slow wander (log standard deviation
//     of the hops' means): a standing body sways about its vertical axis
//     (postural sway, ~0.1-1 Hz; Winter, Gait & Posture 3 (1995)), a seated
//     one is held by the seat. Measured on HAPT's waist phone (21 subjects,
//     8 s spans): standing's yaw wander is higher for every subject, d' 1.4,
//     against 1.1 for the 2.56 s window's own yaw-rate std; the horizontal
//     linear acceleration and the tilt rate barely differ (d' 0.1-0.2);
//   * step shape: the skewness of the world vertical linear acceleration and
//     of its rate of change (vertical jerk), and the share of the window's
//     ticks with the vertical acceleration above zero. Descending stairs
//     lands each step on a short, sharp impact (a few ticks far above zero,
//     a long dip below), climbing pushes up for longer. Measured on HAPT's
//     waist phone (21 subjects, 2.56 s windows of the walking segments):
//     walking vs downstairs d' -1.5 (positive share, 21 / 21 subjects),
//     +2.1 (jerk skewness, 21 / 21), upstairs vs downstairs -1.3 and +1.4;
//   * rise: how the body got into its posture. Standing up raises the waist
//     by a few tenths of a metre, sitting down lowers it as much, a walk
//     ends upright. Between two still periods around a short motion (a
//     posture transition), the acceleration magnitude less the still
//     periods' gravity, integrated twice with the velocity's drift removed
//     linearly (zero velocity at both still ends: a zero-velocity update,
//     Foxlin, IEEE CG&A 25(6) 2005), gives the height change; it is held
//     until the next transition, and a motion longer than a transition (a
//     walk) holds the upright prior instead. The magnitude needs no
//     attitude: the fused up direction lags the fast turn of a transition
//     and leaks gravity into the world-frame linear acceleration. Measured
//     on HAPT's waist phone over the labelled transitions (21 subjects):
//     sit_to_stand +0.30 m (sd 0.11), stand_to_sit -0.15 m (sd 0.30),
//     d' 2.0, the sign right for 81 of 86; held over the sitting and
//     standing rows, d' 1.5 (models/README.md, "Height change of the last
//     posture transition");
//   * turn: the same transition's change of the up direction in the device
//     frame, from the still period before it to the one after (taken once
//     the still run is long enough for the fused up direction to settle),
//     held as the rise is (0 before any transition and after a walk). The
//     absolute up direction carries each wearer's mount; the change over a
//     transition cancels it. Measured on HAPT's waist phone over the
//     labelled transitions (raw accelerometer, 1.5 s either side): the
//     device y change is positive for 41 of 42 stand_to_sit, negative for
//     43 of 44 sit_to_stand (d' about 3.7; the rise's sign: 81 of 86)
//     (models/README.md, "Turn of the last posture transition").
//
// Time-domain statistics are kept per hop-long block with Welford's update
// (Welford 1962; blocks merged as in Chan, Golub & LeVeque 1979), so that the
// work per tick is O(channels) and a window costs O(blocks), not O(samples),
// and float sums do not lose the small variance of a still device under the
// large mean of gravity.
//
// Core rules: all state fixed-size inside the object, no heap, float state.
#pragma once
#include <cstddef>
#include <cstdint>

#include "engine/detector.hpp"
#include "engine/lowpass.hpp"

namespace kinema {

/// Feature layout version: bump when the meaning or order of features changes
/// (a model file records the version it was trained with).
constexpr uint16_t kActivityFeatureVersion = 6;

struct ActivityFeatureSettings {
  /// Internal (resampled) rate, Hz. Default 50 (HAPT's rate; half of spsw's).
  float rate_hz = 50.0f;
  /// Window length, s; rounded to a whole number of hops, at most
  /// kMaxBlocks hops and kMaxWindowTicks ticks. Default 2.56 (the HAPT
  /// papers' window).
  float window_s = 2.56f;
  /// Time between two evaluated windows, s; rounded to whole ticks. Default 0.32.
  float hop_s = 0.32f;
  /// Time constant of the barometer's vertical speed low-pass, s. Default 1.
  float baro_speed_tau_s = 1.0f;
  /// A window counts as walking (and updates the posture reference) when the
  /// acceleration magnitude's standard deviation is at least this, m/s^2, and
  /// the vertical acceleration's dominant frequency is a gait cadence.
  /// Default 1.0 (walking: 1.5-4 m/s^2 at the waist or thigh; standing still: < 0.3).
  float gait_min_std_mps2 = 1.0f;
  /// Weight of each walking window in the posture reference (exponential
  /// average). Default 0.2 (about five windows).
  float gait_reference_weight = 0.2f;
  /// A window is evaluated every this many hops (1 = every hop). The block
  /// statistics stay hop-long, so an evaluated window's features are the
  /// ones it has with 1 — except the posture reference, which averages the
  /// evaluated walking windows only (over stride times the time) — and a
  /// model trained on windows every hop runs at 1/stride of the per-window
  /// cost (features and inference). Default 1.
  int window_stride_hops = 1;
  /// Time constant of the running sway levels (see the header), s. Default 15:
  /// postural sway needs several of its 1-10 s periods to be told from a
  /// still seat; HAPT's sitting and standing segments last 15-20 s.
  float sway_tau_s = 15.0f;
  /// Rise (see the header): a hop counts as still when the acceleration
  /// magnitude's standard deviation within it is below this, m/s^2.
  /// Default 0.2 (HAPT's waist phone: sitting and standing 0.02-0.13 for
  /// 80 % of the hops, transitions 0.1-1.2, walking 0.9-3.2).
  float rise_still_std_mps2 = 0.2f;
  /// A still period must last this long (rounded up to whole hops) to end
  /// a motion and anchor the next, s. Default 0.9 (three 0.32 s hops): a
  /// transition pauses for a hop or two halfway, a posture is held longer.
  float rise_still_s = 0.9f;
  /// Shortest motion between two still periods that counts as a posture
  /// transition, s (not counting the first still hop). Default 1.0:
  /// rising from a chair or sitting down takes 1.5-4 s, a shift on the seat less.
  float rise_min_motion_s = 1.0f;
  /// Longest one, s. Default 8 (HAPT's labelled transitions last at most
  /// 7 s); a longer motion is a walk, which ends upright: rise_prior_m.
  float rise_max_motion_s = 8.0f;
  /// The rise held after a motion longer than rise_max_motion_s, m.
  /// Default 0.4: a walk ends standing, as if risen from a seat (standing
  /// up raises the waist by about 0.4-0.5 m). Before any transition: 0.
  float rise_prior_m = 0.4f;
  /// An IMU interval longer than this restarts the windows (as on_gap), s.
  /// Default 0.5: interpolating across a longer hole would invent motion.
  float max_interval_s = 0.5f;
  /// Ticks averaged into one point of the spectra (1 to
  /// ActivityFeatures::kMaxSpectrumDecimation; anything else: 1). Default 1:
  /// the FFT takes the ticks themselves, kFftSize of them at most (1.28 s of
  /// a 2.56 s window at 50 Hz, 0.78 Hz bins). With d > 1 each point is the
  /// mean of d consecutive ticks — a d-tap box low-pass, gain
  /// |sin(pi f d / rate) / (d sin(pi f / rate))| (d = 2: cos(pi f / rate),
  /// 0.92 at 5 Hz and 0.73 at 12 Hz at 50 Hz; the gait bands lie below
  /// 5 Hz), then d:1 decimation — and the FFT spans
  /// min(window ticks / d, kFftSize) points centred on the window, its bins
  /// rate / (kFftSize d) wide: d = 2 spans a 128-tick window whole, 0.39 Hz
  /// bins. The box leaves part of what lies between rate / 2d and rate / d
  /// to fold below rate / 2d (d = 2 at 50 Hz: 12.5-25 Hz, gain 0.71 to 0),
  /// in the top band (5-12 Hz) and the total power. The points are aligned
  /// with the hops: configure rounds the hop to a whole number of d ticks
  /// (the nearest, at least d; at most kMaxWindowTicks). Measured for
  /// hapt-waist's MLPs (d = 2, models/README.md "Spectra over the whole
  /// window"): no gain over d = 1, so no shipped model uses it.
  int spectrum_decimation = 1;
};

/// One evaluated window.
struct ActivityWindow {
  int64_t t_start_us = 0;   ///< time of the window's first tick
  int64_t t_centre_us = 0;  ///< time of the window's centre
  int64_t t_end_us = 0;     ///< time of its last tick
  const float* features = nullptr;  ///< kFeatureCount values (valid until the next update)
};

class ActivityFeatures {
 public:
  // Channels of a tick (see the header comment).
  enum Channel : uint8_t {
    kAccelNorm,      ///< |accel|, m/s^2
    kLinVertical,    ///< world-frame linear acceleration, up component, m/s^2
    kLinHorizontal,  ///< world-frame linear acceleration, horizontal magnitude, m/s^2
    kYawRate,        ///< gyro . up (device frame), rad/s; 0 without gyroscope
    kTiltRate,       ///< |gyro - (gyro . up) up|, rad/s; 0 without gyroscope
    kUpX,            ///< up direction (unit) in the device frame, x
    kUpY,
    kUpZ,
    kBaroSpeed,      ///< vertical speed from the barometer, m/s; 0 without one
    kAccelX,         ///< device-frame accelerometer, m/s^2 (meaningful where the mount is fixed)
    kAccelY,
    kAccelZ,
    kGyroX,          ///< device-frame gyroscope, rad/s; 0 without gyroscope
    kGyroY,
    kGyroZ,
    kJerk,           ///< |d(linear acceleration)/dt| in the world frame, m/s^3
    kChannelCount
  };
  static constexpr int kStatsPerChannel = 5;  ///< mean, std, min, max, trend
  static constexpr int kSpectralChannels = 2; ///< vertical, horizontal linear accel
  /// Band edges of the spectral power fractions, Hz: slow sway, slow and
  /// normal gait fundamentals, gait harmonics, impacts.
  static constexpr int kBandCount = 5;
  static constexpr float kBandEdges_hz[kBandCount + 1] = {0.3f, 1.2f, 2.0f, 3.0f, 5.0f, 12.0f};
  /// Per spectral channel: band fractions, dominant frequency, log power, and
  /// the share of the power within one bin of the dominant one (how regular
  /// the gait is: level walking is periodic, stairs and shuffles less so).
  static constexpr int kSpectralPerChannel = kBandCount + 3;
  /// Posture feature: the angle between the window's mean up direction and
  /// the up direction the device had while its wearer last walked (rad;
  /// kNoReference before any walking). The body is upright when walking, so
  /// this angle is the trunk's or thigh's tilt whatever the device's mount:
  /// what tells sitting from standing with a device on the waist or in a pocket.
  /// Second posture feature: the angle between the mean up direction of the
  /// window's first half and of its second half (rad): a posture transition
  /// (standing up, sitting down, lying down) turns the trunk or thigh by tens
  /// of degrees, walking and turning on the spot leave it upright.
  static constexpr int kPostureFeatures = 2;
  /// Gait feature: the vertical share of the linear acceleration's power
  /// (vertical / (vertical + horizontal)): climbing lifts the body at every
  /// step, level walking mostly moves it forward.
  static constexpr int kGaitFeatures = 1;
  /// Sway features: the yaw rate's running log-std level within hops and
  /// its running log-std across hop means (both log rad/s).
  static constexpr int kSwayFeatures = 2;
  /// Step-shape features (see the header): skewness of the vertical linear
  /// acceleration, the share of ticks with it above zero, skewness of the
  /// vertical jerk.
  static constexpr int kShapeFeatures = 3;
  /// Rise feature (see the header): the height change of the last posture
  /// transition, m (rise_prior_m after a walk, 0 before any).
  static constexpr int kRiseFeatures = 1;
  /// Turn features (see the header): the change of the up direction in the
  /// device frame (x, y, z; unit vectors' difference) over the last posture
  /// transition, from the still period before it to the one after; 0 before
  /// any and after a walk.
  static constexpr int kTurnFeatures = 3;
  static constexpr float kNoReference = -1.0f;  ///< posture feature before any walking
  static constexpr int kFeatureCount = kChannelCount * kStatsPerChannel + kSpectralChannels * kSpectralPerChannel +
                                       kPostureFeatures + kGaitFeatures + kSwayFeatures + kShapeFeatures +
                                       kRiseFeatures + kTurnFeatures;

  static constexpr int kFftSize = 64;          ///< points of the FFT (power of two)
  static constexpr int kMaxWindowTicks = 128;  ///< longest window, ticks
  static constexpr int kMaxBlocks = 16;        ///< most hops per window
  /// Largest ActivityFeatureSettings::spectrum_decimation.
  static constexpr int kMaxSpectrumDecimation = 4;

  /// Internal rates the features run at, Hz (configure clamps to them).
  /// At least kMinRateHz: the spectra's gait band (up to 3.5 Hz) lies below
  /// the Nyquist frequency. At most kMaxRateHz: a tick of 1 ms at least, and
  /// at most max_interval_s x kMaxRateHz ticks per frame (bounded work per
  /// sample; pipeline_fuzz: a model at 1e9 Hz had ticks of 0 us, a loop
  /// without end; at 1e-3 Hz the gait bins ran past the spectrum).
  static constexpr float kMinRateHz = 8.0f;
  static constexpr float kMaxRateHz = 1000.0f;
  /// Whether configure() computes the features at exactly this rate, window,
  /// hop and spectrum decimation (as a model was trained on them), instead of
  /// clamping: the rate within [kMinRateHz, kMaxRateHz], a hop of at least
  /// one tick and a whole number of decimation ticks, a window of 1 to
  /// kMaxBlocks hops and at most kMaxWindowTicks ticks, the decimation within
  /// [1, kMaxSpectrumDecimation].
  static bool fits(float rate_hz, float window_s, float hop_s, int spectrum_decimation = 1);

  explicit ActivityFeatures(const ActivityFeatureSettings& settings = {});
  /// Rates outside [kMinRateHz, kMaxRateHz] are clamped (not positive or not
  /// finite: the default), hops to 1..kMaxWindowTicks ticks (whole
  /// spectrum_decimation ticks), windows to whole hops within kMaxBlocks and
  /// kMaxWindowTicks; a spectrum_decimation out of range is 1.
  void configure(const ActivityFeatureSettings& settings);

  /// Feeds one fused IMU frame; true when a window was completed, then
  /// window() describes it.
  bool on_imu(const ImuFrame& frame);
  /// Barometric altitude (from the pipeline) for the vertical speed channel.
  void on_baro(int64_t t_us, float altitude_m);
  /// Forget the windows (a hole in the stream); settings are kept.
  void reset();

  const ActivityWindow& window() const { return window_; }
  const ActivityFeatureSettings& settings() const { return settings_; }
  int window_ticks() const { return block_ticks_ * blocks_per_window_; }
  int hop_ticks() const { return block_ticks_; }
  float tick_period_s() const { return tick_period_s_; }
  /// Points of the FFT span (ticks / spectrum_decimation), at most kFftSize.
  int fft_span_points() const { return fft_span_; }
  /// Width of a spectral bin, Hz: rate / (kFftSize x spectrum_decimation).
  float bin_hz() const { return bin_hz_; }
  /// Time of the first frame since the last reset, us.
  int64_t stream_start_us() const { return stream_start_us_; }

  /// Name of feature i ("lin_vertical.std", "lin_horizontal.band2", ...), for
  /// training reports; nullptr out of range.
  static const char* feature_name(int i);
  /// Index of the feature named `name` (as feature_name gives it); -1 if none.
  static int feature_index(const char* name);

  /// Power spectra (bins 0..kFftSize/2) of two real signals of
  /// fft_span_points() points, mean removed, Hann-windowed and zero-padded
  /// to kFftSize, from one packed complex FFT: what the spectral features
  /// are made of (exposed for the reference test).
  void power_spectra(const float* a, const float* b, float* power_a, float* power_b) const;

 private:
  /// Step-shape sums of a block (see Block::shape).
  enum ShapeSum : uint8_t { kV1, kV2, kV3, kJ1, kJ2, kJ3, kVPositive, kShapeSums };
  struct Block {
    float mean[kChannelCount];
    float m2[kChannelCount];  ///< sum of squared deviations from the block mean
    float min[kChannelCount];
    float max[kChannelCount];
    /// Step shape: raw power sums of the vertical linear acceleration v and
    /// of its tick-to-tick rate of change j (sum of v, v^2, v^3, j, j^2,
    /// j^3) and the count of ticks with v > 0.
    float shape[kShapeSums];
  };

  void channels_of(const ImuFrame& f, float* out);
  void push_tick(const float* ch);
  void compute_window();
  /// Folds a completed block into the running sway levels.
  void update_sway(const Block& b);
  /// Folds a completed block into the rise tracker (see the header).
  void update_rise(const Block& b);
  /// Writes the spectral features; returns the total (Hann-normalised) power
  /// of each spectral channel in `power_out`.
  void compute_spectrum(float* out, float* power_out);

  ActivityFeatureSettings settings_;
  float tick_period_s_ = 0.0f;
  int64_t tick_period_us_ = 0;
  int block_ticks_ = 1;        ///< ticks per block = per hop
  int blocks_per_window_ = 1;
  float inv_block_ticks_ = 1.0f;  ///< 1 / block_ticks_

  // Resampling state: the previous frame's channels and time.
  bool have_prev_ = false;
  int64_t prev_t_us_ = 0;
  float prev_ch_[kChannelCount];
  int64_t next_tick_us_ = 0;
  int64_t stream_start_us_ = 0;
  bool stream_started_ = false;

  // Blocks (ring) and the spectral channels' raw ticks (ring).
  Block blocks_[kMaxBlocks];
  int block_head_ = 0;         ///< block being filled
  int block_fill_ = 0;         ///< ticks in it so far
  int blocks_done_ = 0;        ///< completed blocks since reset (saturates)
  int hops_to_window_ = 0;     ///< full windows to skip before the next evaluated one
  /// The spectral channels' newest points (ticks, or means of
  /// spectrum_decimation ticks): the FFT span is centred on the window, so
  /// the ring holds it and the half of the rest after it, never the window's
  /// oldest points. Decimated, a kMaxWindowTicks window has at most kFftSize
  /// points, all in the span.
  static constexpr int kRingPoints = kFftSize + (kMaxWindowTicks - kFftSize) / 2;
  float spectral_ring_[kSpectralChannels][kRingPoints];
  int ring_head_ = 0;          ///< next write position
  float inv_decimation_ = 1.0f;  ///< 1 / settings_.spectrum_decimation (validated)
  float point_sum_[kSpectralChannels] = {};  ///< the point being averaged: sum of its ticks so far
  int point_fill_ = 0;         ///< ticks in it
  int64_t last_tick_us_ = 0;

  // Jerk: the previous frame's linear acceleration.
  Vec3 prev_lin_mps2_;
  // Vertical jerk: the previous tick's vertical linear acceleration.
  float prev_tick_vertical_mps2_ = 0.0f;
  bool have_prev_tick_ = false;
  // Posture reference (unit up vector while walking), kept across gaps.
  Vec3 gait_up_;
  bool gait_up_valid_ = false;

  // Sway: the running level of log(block std) of the yaw rate (1/n weights
  // until the time constant; gain hop / (sway_tau_s + hop)), and the running
  // mean and variance of its block means with the same weights.
  MeanStartLowpass1 sway_level_;
  float sway_mean_rps_ = 0.0f;
  float sway_var_rps2_ = 0.0f;

  // Rise: double integral of |accel| - gravity since the last still period
  // (anchored), the span it covers, and the candidate height change of the
  // motion that the current still run ends (valid once the run is long enough).
  bool rise_anchored_ = false;
  float rise_gravity_mps2_ = 0.0f;  ///< |accel| of the anchoring still hop
  float rise_speed_mps_ = 0.0f;     ///< integral of |accel| - gravity
  float rise_height_m_ = 0.0f;      ///< integral of rise_speed_mps_
  float rise_span_s_ = 0.0f;        ///< time integrated since the anchor
  int rise_still_run_ = 0;          ///< consecutive still hops
  bool rise_candidate_valid_ = false;  ///< rise_candidate_m_ is a transition's
  float rise_candidate_m_ = 0.0f;     ///< height change of the motion the still run ends
  float rise_held_m_ = 0.0f;        ///< the feature
  Vec3 rise_anchor_up_;             ///< up direction of the anchoring still hop (device frame)
  Vec3 turn_held_;                  ///< the turn features: up change of the last transition
  int rise_still_hops_ = 1;         ///< rise_still_s in hops

  // Barometer vertical speed.
  bool baro_seen_ = false;
  int64_t baro_t_us_ = 0;
  float baro_alt_m_ = 0.0f;
  float baro_speed_mps_ = 0.0f;

  // FFT window (the twiddles and the load order are constant tables in the
  // .cpp). The FFT spans min(window points, kFftSize) points centred on the
  // window's centre, Hann-weighted and zero-padded to kFftSize.
  float hann_[kFftSize];
  float hann_power_ = 1.0f;    ///< sum of squared window weights
  int fft_span_ = kFftSize;    ///< points
  float inv_fft_span_ = 1.0f;  ///< 1 / fft_span_
  float bin_hz_ = 1.0f;        ///< rate / (kFftSize x decimation)
  /// Band b's bins are band_first_bin_[b] .. band_first_bin_[b + 1] - 1 (the
  /// bands are contiguous); bins outside them count in the total only.
  uint8_t band_first_bin_[kBandCount + 1];
  int gait_bin_lo_ = 1, gait_bin_hi_ = 1;  ///< bins searched for the dominant frequency

  float features_[kFeatureCount];
  ActivityWindow window_;
};

}  // namespace kinema
