// kinema — a SampleSource that hands out another source's IMU stream at a
// different sampling rate, as a device running at that rate would have
// recorded the same motion. For evaluating the engine at rates the recordings
// were not made at (`kinema eval steps --rate HZ`).
//
// Going down (output rate below the input's): an anti-alias low-pass, then
// the filtered stream read off a uniform grid. The low-pass is a 4th-order
// Butterworth (two biquads, bilinear transform with pre-warping) run forward
// only, at the input rate, with its cut-off at 0.4 x the output rate: causal,
// as a device's own digital filter is, and where accelerometers put theirs
// (Bosch BMI160 normal mode: 3 dB at 0.405 x the output data rate, 5.06 Hz at
// 12.5 Hz through 324 Hz at 800 Hz). Its group delay (about 0.08 s at 12.5 Hz,
// 0.01 s at 100 Hz) is part of what such a device delivers.
// Going up: no filter (the input is band-limited already by its own device)
// and a cubic Hermite spline through the input samples, tangents from the
// neighbours' central differences over their true times (Catmull-Rom on a
// non-uniform grid). A high-rate device samples the continuous motion, which
// is smooth; linear interpolation would give a polyline with a corner at
// every input sample (energy at the input rate's harmonics, a derivative that
// jumps), and holding the last value would give steps. The spline follows a
// sine of a fifth of the input rate to within 1 % and has no corners. The
// content above the input's band is unknown and stays absent (a 3 Hz step
// filter does not see it; neither does it see the extra white noise per
// sample a wider-band device has, so none is added).
// Both ways the output grid is uniform: t0 + round(n x 1e6 / rate) us from the
// first input sample; a hole in the input (longer than max_bridge_s and than
// bridge_periods input intervals: the engine's own gap rule) is not bridged:
// the grid starts again after it, so the engine sees (and reports) the hole
// as it would in the original. A slow input's every interval is no hole:
// 12.5 Hz data (80 ms apart) goes up to 500 Hz through its spline.
// The accelerometer and the gyroscope are resampled alike. An IMU sample
// without a gyroscope reading (its cells empty) carries the last reading
// through the filter and the spline, as a missing sample is bridged (a zero
// in its place would drag the rate towards 0 there); once the readings have
// stopped for longer than a hole, the output has none either. A magnetometer
// reading rides on the first output sample at or after its time (magnetometers run at their own,
// lower rates; the latest reading wins when several fall in one output
// period). Barometer samples and issues pass through at their own times, in
// time order with the output IMU samples.
// An IMU sample the engine will refuse (non-finite, or beyond its plausible
// magnitudes) is kept out of the filter and the spline and passes through
// as it is, at its own time: the engine refuses and counts it as it would at
// the input rate. Filtered, one 1e30 spike would ring through seconds of
// output (all refused, or plausible and wrong), and interpolated it would
// spread over the samples around it.
//
// Host side (drivers/): nothing throws out of this interface.
#pragma once
#include <cstdint>
#include <deque>
#include <string>

#include "drivers/source/sample_source.hpp"
#include "engine/lowpass.hpp"
#include "engine/pipeline.hpp"

namespace kinema::source {

struct ResampleSettings {
  /// Output IMU rate, Hz. Required (> 0); the CLI checks 12.5-500 Hz.
  float rate_hz = 0.0f;
  /// Anti-alias cut-off (-3 dB) as a fraction of the output rate, applied
  /// only when going down. Default 0.4 (BMI160 normal mode, above).
  float cutoff_per_rate = 0.4f;
  /// Longest input interval the interpolation bridges, s; a longer hole
  /// restarts the grid after it. Default 0.05 (phones deliver in bursts of up
  /// to ~0.02 s; a step's lobe lasts ~0.25 s, so 0.05 s of spline through it
  /// keeps its shape).
  float max_bridge_s = 0.05f;
  /// ... or, when longer, this many input intervals (the measured mean one;
  /// before one is measured, the nominal one, else any first interval under
  /// the engine's attitude_reset_gap_us). Default: the engine's gap_periods
  /// (5), so that what the engine would take as a GAP in the original is one
  /// here, and a 12.5 Hz input's 80 ms intervals are bridged, not each a hole.
  float bridge_periods = PipelineStreamSettings{}.gap_periods;
  /// The engine's sample checks: IMU samples it would refuse by their values
  /// (imu_sample_plausible: not finite, beyond max_accel_mps2 or
  /// max_gyro_rps) pass through unresampled, for it to refuse (above).
  /// Default: the engine's defaults.
  PipelineStreamSettings engine_checks;
};

class ResampledSource final : public SampleSource {
 public:
  /// `inner` must outlive this source.
  ResampledSource(SampleSource& inner, const ResampleSettings& settings);

  bool next(SourceItem& item) override;
  void request_stop() override { inner_.request_stop(); }
  std::string name() const override { return inner_.name(); }
  std::string error() const override { return inner_.error(); }
  float imu_rate_hz() const override { return settings_.rate_hz; }
  bool has_mag() const override { return inner_.has_mag(); }
  const SourceStats& stats() const override { return stats_; }

  /// Whether the anti-alias low-pass runs (output rate below the input's;
  /// known after the first two input samples).
  bool filtering() const { return filtering_; }

 private:
  struct Knot {
    int64_t t_us = 0;
    Vec3 accel_mps2, gyro_rps;
    bool has_gyro = false;  ///< a reading at most a hole old (gyro_rps: the last one)
  };
  void add_input(const ImuSample& s);
  /// Output samples from the spline segment knots_[0] -> knots_[1]: grid times
  /// in [t0, t1), or up to and including t1 when `last`.
  void emit_segment(bool last);
  /// The last segment (one-sided tangent at its end), before a hole or the end.
  void flush_spline();
  /// Hands out the held items (barometer samples, refused IMU samples) up to t_us, in order.
  void release_held_until(int64_t t_us);
  void push_output(int64_t t_us, const Vec3& accel, const Vec3& gyro, bool has_gyro);
  /// Designs the anti-alias sections for an input interval; the first design
  /// settles them on `settle_on`.
  void design_filter(float input_dt_s, const Knot& settle_on);
  /// The longest input interval the spline bridges now, s (max_bridge_s, bridge_periods).
  float bridge_limit_s() const;
  void restart_grid(int64_t t_us);
  /// (b - a) / (t_b - t_a), per sensor.
  static Knot slope(const Knot& a, const Knot& b);

  SampleSource& inner_;
  ResampleSettings settings_;
  SourceStats stats_;
  std::deque<SourceItem> out_;       ///< ready to hand out
  std::deque<SourceItem> held_;      ///< barometer and refused IMU samples waiting for the IMU grid to pass them
  bool ended_ = false;

  // Anti-alias filter (two sections per sensor): designed on the source's
  // nominal interval, or on the measured mean one when it has none or the
  // measured one contradicts it.
  bool filtering_ = false;
  BiquadLowpass accel_lp_[2], gyro_lp_[2];  ///< two sections: a 4th-order Butterworth
  float designed_dt_s_ = 0.0f;
  float mean_dt_s_ = 0.0f;    ///< mean of the bridged input intervals, s
  NominalRateCheck nominal_check_{inner_.imu_rate_hz()};  ///< whether the source's nominal rate holds
  int64_t n_intervals_ = 0;
  int64_t n_inputs_ = 0;
  int64_t last_input_t_us_ = 0;
  Vec3 last_gyro_rps_;  ///< the latest gyroscope reading, held across samples without one
  int64_t last_gyro_t_us_ = 0;
  bool gyro_seen_ = false;

  // Spline segment: its two knots (filtered values) and their tangents (the
  // same struct holding d/dt per second); n_knots_ of them held.
  Knot knots_[2];
  Knot tangent_[2];
  int n_knots_ = 0;
  int64_t grid_t0_us_ = 0;   ///< time of output sample 0 of the current grid
  int64_t grid_n_ = 0;       ///< index of the next output sample
  bool pending_mag_ = false;       ///< a magnetometer reading waits for the grid to reach its time
  int64_t pending_mag_t_us_ = 0;
  Vec3 pending_mag_ut_;
};

}  // namespace kinema::source
