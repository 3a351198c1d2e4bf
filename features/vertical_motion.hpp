// kinema — vertical motion: altitude and vertical speed from the barometer
// fused with the world-frame vertical acceleration, the state (level,
// ascending, descending), the means (stairs, elevator) and floors changed.
//
// Method:
//  1. Altitude from pressure: the seed's barometric formula
//     (engine/altitude.hpp, as the pipeline computes it). A pressure equal to
//     the previous one within `repeat_accept_s` is a held value (loggers that
//     write the latest reading into every row), not a new measurement.
//  2. A two-state Kalman filter [altitude, vertical speed] predicted with the
//     world-frame vertical linear acceleration at every IMU sample and
//     corrected by every new barometric altitude. The acceleration's slow
//     offset (scale error of |g|, tilt error) is removed by a long low-pass;
//     its noise density grows with the body motion, so the filter trusts the
//     accelerometer in a smooth ride and the barometer while walking
//     (barometer noise ~0.1 hPa, settable; any barometer rate, any IMU rate).
//  3. State from the smoothed vertical speed: a climb or descent starts where
//     the speed first passed `onset_speed_mps` and is confirmed once the
//     altitude has changed by `confirm_change_m` (a floor is ~3 m; wrist and
//     pressure noise move the altitude by well under a metre; a slow
//     barometer's noise by more, and then the change must exceed three of
//     its standard deviations) from the level of a hold or two before the
//     onset (until the speed passes, the level follows the move); it ends after
//     `level_hold_s` below `level_speed_mps` (until the move resumes above
//     `move_speed_mps`). The onset is reported at the level of the readings
//     themselves; a move already under way at the first reading (a clip cut
//     mid-ride) from the first sample, at the altitude a line through the
//     first `start_fit_s` of readings gives. The stream's end closes a move
//     already in its hold and reports one not yet confirmed for long enough.
//  4. Means from the motion itself: stairs when the body moves (RMS of the
//     high-passed acceleration magnitude, step rhythm) and the mean vertical
//     rate is a human one; elevator for a smooth ride or one faster than
//     people climb.
//     VERTICAL events come in time order: none is dated before the one
//     before it (a stop dated where the readings last went on, when a change
//     of means was reported since, is dated at that report). So do FLOOR
//     events (one counted at a stop, on its mean, may otherwise come before
//     one counted on the way).
//  5. FLOOR events each `floor_height_m` of altitude changed while moving:
//     on the way as the smoothed readings go on past a floor's line, at the
//     mean time and altitude of the readings around when the device passed
//     it; at a stop (and a stream's end after one) on the stop's mean.
//
// Core rules: fixed-size state, float, no heap, O(1) work per sample.
#pragma once
#include <cstdint>

#include "engine/detector.hpp"
#include "engine/lowpass.hpp"

namespace kinema {

struct VerticalMotionSettings {
  /// Barometer noise, standard deviation per reading, hPa. Default 0.1.
  float baro_noise_hpa = 0.1f;
  /// A reading equal to the previous one counts as new only after this long,
  /// s. Default 1 (a held value is not a measurement; a barometer that
  /// truly reads the same for a second is).
  float repeat_accept_s = 1.0f;
  /// A barometric altitude further than this many standard deviations of
  /// the innovation from the filter's is a pressure transient and skipped.
  /// Default 4.
  float outlier_gate_sigma = 4.0f;
  /// Readings that stay outside the gate this long re-anchor the filter, s.
  /// Default 2.
  float outlier_reset_s = 2.0f;
  /// Uncertainty of the vertical speed at the first reading, m/s. Default
  /// 2.5 (a clip may start in a riding lift; office lifts run at 1-2.5 m/s).
  float initial_speed_sd_mps = 2.5f;
  /// A move under way at the first reading (no level before it) starts at
  /// the altitude of a line fitted to the readings of this long from the
  /// first, s. Default 4 (a lift's or a flight's speed is steady that long).
  float start_fit_s = 4.0f;
  /// The acceleration noise densities hold for a barometer read at least
  /// this often, s; for a slower one they grow (in variance) with its
  /// period, so that the filter follows the readings as quickly in seconds
  /// instead of coasting past a lift's stop. Default 0.2 (5 Hz: the real
  /// session's watch, a new reading every ~0.15 s, keeps them as they are).
  float noise_reference_period_s = 0.2f;
  /// Vertical acceleration noise density at rest, m/s^2. Default 0.3.
  float accel_noise_mps2 = 0.3f;
  /// Without a gyroscope: the random vertical acceleration the filter allows
  /// for, m/s^2 (lifts accelerate at a few tenths; people's vertical
  /// speed changes slowly). Default 0.1.
  float unfused_accel_noise_mps2 = 0.1f;
  /// Acceleration noise per m/s^2 of body motion (RMS), added in variance to
  /// accel_noise_mps2. Default 1.
  float accel_noise_per_motion = 1.0f;
  /// Time constant of the vertical acceleration's slow offset, s. Default 20.
  float accel_offset_tau_s = 20.0f;
  /// Time constant of the speed used for the state, s. Default 1.
  float speed_tau_s = 1.0f;
  /// Body motion: high-pass of |accel| (time constant, s). Default 0.5.
  float motion_highpass_tau_s = 0.5f;
  /// Body motion: averaging of its square (time constant, s). Default 2.
  float motion_tau_s = 2.0f;

  /// Smoothing of the level altitude a climb or descent starts from, s.
  /// Default 2.
  float level_altitude_tau_s = 2.0f;
  /// Speed at which a climb or descent may begin, m/s. Default 0.1.
  float onset_speed_mps = 0.1f;
  /// Speed that, with the altitude change, confirms it, m/s. Default 0.15.
  float move_speed_mps = 0.15f;
  /// Altitude change since the onset that confirms it, m, or three standard
  /// deviations of the difference of two smoothed readings when that is
  /// more (1.6 m at 1 Hz with 0.1 hPa). Default 1.2.
  float confirm_change_m = 1.2f;
  /// The change must have held this long before the climb or descent is
  /// reported (its t stays the onset), s. Default 2 (pressure transients of
  /// doors and gusts come and go within that).
  float confirm_hold_s = 2.0f;
  /// Below this speed for level_hold_s it is level again, m/s. Default 0.08.
  float level_speed_mps = 0.08f;
  /// s. Default 4 (a landing between flights is shorter).
  float level_hold_s = 4.0f;
  /// The level, the confirmation of a move and its stop are judged on the
  /// barometric altitude (which, unlike the filter's, does not overshoot a
  /// lift's stop); their times span at least this many barometer periods,
  /// so that a slow barometer's noise averages out (0.1 hPa is 0.85 m per
  /// reading; 4 readings halve it). Default 4.
  float min_baro_periods = 4.0f;
  /// A move has stopped when the smoothed barometric altitude has not gone
  /// on by this fraction of a floor for level_hold_s, or by three standard
  /// deviations of the difference of two smoothed readings when that is
  /// more (1.6 m at 1 Hz with 0.1 hPa). Default 0.15 (0.45 m, a tenth of
  /// what a flight of stairs climbs in that time).
  float stop_hysteresis_floors = 0.15f;

  /// Stairs need at least this much body motion (RMS), m/s^2. Default 0.8.
  float stairs_min_motion_mps2 = 0.8f;
  /// Stairs are not climbed faster than this on average, m/s. Default 0.6.
  float stairs_max_speed_mps = 0.6f;
  /// A change of means is reported once it has held this long, s. Default 3.
  float via_hold_s = 3.0f;

  /// A climb or descent that resumes in the same direction within this long
  /// of the last one's end keeps counting floors from where it left off (a
  /// landing, a pause on the stairs), s. Default 60.
  float floor_continue_s = 60.0f;
  /// Height of one floor, m: 2-10 (storeys; the range `kinema events
  /// --floor-height` takes); <= 0 (or NaN) counts no floors. Default 3.
  float floor_height_m = 3.0f;
  /// Most FLOOR events one sample emits. Floors reached at once beyond it
  /// (a 20 m/s lift read by a 1 Hz barometer passes 27 at its stop; a
  /// pressure step the filter re-anchored to, hundreds) are owed and paid
  /// this many a sample, with their own t, altitude and means; floors()
  /// counts them as they are paid, so that it is always the sum of the FLOOR
  /// deltas emitted. At least 1 (less is 1). Default 4.
  int max_floor_events_per_sample = 4;
  /// A change short of a whole floor by at most this fraction of it counts
  /// as the floor (the next one is still a whole floor_height_m on), so that
  /// the noise of the readings does not decide a ride that stops exactly a
  /// floor's height on. Default 0.15 (0.45 m).
  float floor_tolerance_floors = 0.15f;
  /// A FLOOR counted on the way is reported at the mean time and altitude
  /// of the barometric readings over this long, centred where the smoothed
  /// readings say the device passed it (they reach it level_altitude_tau_s
  /// after the device did), s; at least min_baro_periods periods. Default 2
  /// (50 readings of a 25 Hz barometer, 0.12 m of noise; a centred mean is
  /// moved by a lift's acceleration of 1 m/s^2 by a W^2 / 24, 1/6 m, where
  /// the filter's altitude coasts past a stop and lags a start without a
  /// gyroscope by up to 1.5 m).
  float floor_window_s = 2.0f;
};

class VerticalMotion final : public Detector {
 public:
  explicit VerticalMotion(const VerticalMotionSettings& settings = {});

  void on_imu(const ImuFrame& frame, EventSink& sink) override;
  void on_baro(const BaroSample& sample, float altitude_m, EventSink& sink) override;
  void on_gap(int64_t t_us) override;
  void on_end(int64_t t_us, EventSink& sink) override;
  void reset() override;

  bool has_altitude() const { return initialised_; }
  float altitude_m() const { return h_m_; }
  float vertical_speed_mps() const { return v_mps_; }
  VerticalState state() const { return state_; }
  VerticalVia via() const { return via_; }
  int32_t floors() const { return floors_; }  ///< net floors changed
  const VerticalMotionSettings& settings() const { return settings_; }

 private:
  void update_imu(const ImuFrame& frame, EventSink& sink);
  void update_baro(const BaroSample& sample, float altitude_m, EventSink& sink);
  void end_stream(int64_t t_us, EventSink& sink);
  void update_state(int64_t t_us, EventSink& sink);
  VerticalVia classify() const;
  /// Altitude at the first reading from the line through the first start_fit_s.
  float start_altitude_m() const;
  /// The first readings are enough to place that altitude.
  bool start_fit_ok() const;
  /// The candidate is a move: ascending or descending from its onset.
  void start_move(int64_t t_us, EventSink& sink);
  /// The move is over: level again since since_us, reported at end_h_m.
  void end_move(int64_t t_us, int64_t since_us, float end_h_m, EventSink& sink);
  /// The level's snapshots start from the level now (settled: a stop's mean,
  /// not the first readings).
  void start_level_snapshots(int64_t t_us, bool settled);
  /// The level's smoothing and snapshots, while level.
  void update_level(int64_t t_us);
  /// end_move once the filter's speed has held below the level speed.
  void end_move_at_hold(int64_t t_us, EventSink& sink);
  void emit_vertical(EventSink& sink, int64_t t_us, int64_t t_emit_us, float altitude_m);
  /// altitude_m is past the next floor's line from floor_ref_m_.
  bool floor_reached(int dir, float altitude_m) const;
  /// Owes a FLOOR event, reported at report_m and t_us, for every
  /// floor_height_m that altitude_m is past floor_ref_m_.
  void count_floors(int dir, float altitude_m, float report_m, int64_t t_us);
  /// Emits up to max_floor_events_per_sample of the owed floors (at the end
  /// of each on_imu, on_baro and on_end: their bodies are below).
  void pay_floors(int64_t t_emit_us, EventSink& sink);
  /// Most floors owed (a change of 30 km: beyond any barometer's range).
  static constexpr int32_t kMaxOwedFloors = 10000;
  /// The history_ entry of a slot number (a ring).
  static int slot_index(int32_t slot);
  /// An accepted barometric altitude into the readings' history.
  void record_reading(int64_t t_us, float altitude_m);
  /// Mean time and altitude of the readings over floor_window_s centred on
  /// t_us (false: none kept there).
  bool window_mean(int64_t t_us, int64_t* mean_t_us, float* mean_m) const;
  /// The terms below from the barometer's period, once per reading.
  void update_period_terms();
  /// Factor on the process noise for the barometer's period (>= 1).
  float period_noise_scale() const;
  /// Standard deviation of the smoothed readings' noise, m.
  float smoothed_reading_sd_m() const;
  /// kStopNoiseSigmas standard deviations of the difference of two smoothed readings, m.
  float stop_noise_m() const;
  /// How far the smoothed readings must go on for a move to go on, m.
  float stop_hysteresis_m() const;
  /// How long the readings must stay within the hysteresis for a stop, s.
  float stop_span_s() const;
  /// A duration in s, at least min_baro_periods barometer periods.
  float baro_span_s(float duration_s) const;

  /// The readings' history for FLOOR altitudes, in slots of a quarter of
  /// floor_window_s: 24 slots (12 s by default) cover the level's 2 s lag
  /// and half a window (at 1 Hz 4 periods, 8 slots) with room to spare.
  static constexpr int kSlotsPerWindow = 4;
  static constexpr int kHistorySlots = 24;
  struct ReadingSlot {
    float sum_m = 0.0f;    ///< altitudes less start_h0_m_
    float sum_t_s = 0.0f;  ///< times since the slot's start
    uint16_t n = 0;
  };

  VerticalMotionSettings settings_;
  // Kalman filter
  bool initialised_ = false;
  float h_m_ = 0.0f, v_mps_ = 0.0f;
  float p_hh_ = 0.0f, p_hv_ = 0.0f, p_vv_ = 0.0f;
  float baro_var_m2_ = 0.0f;
  float last_pressure_hpa_ = 0.0f;
  int64_t last_accepted_us_ = 0;
  bool outlier_ = false;           ///< the readings since outlier_since_us_ were outside the gate
  int64_t outlier_since_us_ = 0;
  // acceleration and body motion
  MeanStartLowpass1 accel_offset_;  ///< slow offset of the vertical acceleration
  Lowpass1 magnitude_lp_;
  Lowpass1 motion_sq_;
  float lp_dt_s_ = 0.0f;
  float motion_sq_mps4_ = 0.0f;  ///< mean square of the body motion
  Lowpass1 speed_lp_;
  float speed_dt_s_ = 0.0f;
  bool imu_seen_ = false;
  // state machine
  VerticalState state_ = VerticalState::kLevel;
  VerticalVia via_ = VerticalVia::kUnknown;
  int8_t candidate_dir_ = 0;
  int64_t candidate_t_us_ = 0;
  int64_t candidate_seen_us_ = 0;  ///< latest sample above the onset speed in the candidate's direction
  float candidate_h_m_ = 0.0f;
  float report_h_m_ = 0.0f;        ///< the altitude the move is reported from
  float onset_h_m_ = 0.0f;         ///< the filter's altitude at candidate_t_us_
  bool candidate_from_start_ = false;  ///< no level before it: under way at the first reading
  float motion_sum_ = 0.0f;  ///< integral of the body motion since the onset
  float motion_time_s_ = 0.0f;
  bool holding_ = false;
  bool confirming_ = false;        ///< the candidate's change is waiting out confirm_hold_s
  int64_t confirm_since_us_ = 0;
  bool slow_ = false;              ///< below the moving speed since slow_since_us_
  int64_t slow_since_us_ = 0;
  float slow_h_m_ = 0.0f;          ///< altitude at slow_since_us_
  float level_h_m_ = 0.0f;         ///< smoothed altitude while level
  int64_t level_since_us_ = 0;     ///< the level smoothing's first sample
  float level_snap_h_m_ = 0.0f;    ///< level_h_m_ at level_snap_us_
  float level_old_h_m_ = 0.0f;     ///< level_h_m_ at the snapshot before
  int64_t level_snap_us_ = 0;
  uint8_t level_snaps_ = 0;        ///< snapshots since the level started (up to 2: level_old_h_m_ is one)
  int64_t start_us_ = 0;           ///< the first barometer reading
  float start_h0_m_ = 0.0f;        ///< its altitude
  float fit_n_ = 0.0f, fit_t_ = 0.0f, fit_tt_ = 0.0f, fit_h_ = 0.0f, fit_th_ = 0.0f;  ///< line-fit sums
  float level_k_ = 1.0f;
  bool level_lp_started_ = false;
  int64_t hold_start_us_ = 0;
  float hold_h_m_ = 0.0f;          ///< altitude at hold_start_us_
  float hold_baro_sum_m_ = 0.0f;   ///< barometric altitudes accepted during the hold
  int32_t hold_baro_count_ = 0;
  VerticalVia pending_via_ = VerticalVia::kUnknown;
  int64_t pending_since_us_ = 0;
  float floor_ref_m_ = 0.0f;
  ReadingSlot history_[kHistorySlots];
  int32_t history_head_ = -1;      ///< the latest slot (its number since start_us_; -1: none)
  float slot_s_ = 0.0f;            ///< a slot's length, s
  int32_t window_slots_ = 0;       ///< the window, in slots
  MeanStartLowpass1 baro_lp_;      ///< barometric altitude smoothed over level_altitude_tau_s, m
  int64_t baro_lp_us_ = 0;         ///< its last reading (when baro_lp_n_ > 0)
  uint32_t baro_lp_n_ = 0;         ///< readings in it (0: none yet; counted up to a thousand)
  int8_t last_move_dir_ = 0;       ///< direction of the last move (0: none since the start)
  int64_t last_move_end_us_ = 0;
  int32_t floors_ = 0;
  int32_t owed_floors_ = 0;        ///< floors counted, not yet emitted (signed: up positive)
  int64_t owed_t_us_ = 0;          ///< their t, altitude and means
  float owed_altitude_m_ = 0.0f;
  VerticalVia owed_via_ = VerticalVia::kUnknown;
  bool vertical_emitted_ = false;  ///< a VERTICAL event since the reset: last_vertical_t_us_ is its t
  int64_t last_vertical_t_us_ = 0;
  bool floor_emitted_ = false;     ///< likewise for FLOOR events
  int64_t last_floor_t_us_ = 0;
  int64_t last_t_us_ = 0;          ///< the state machine's last sample (when clock_started_)
  bool clock_started_ = false;
  float baro_period_s_ = 0.0f;     ///< mean interval of the accepted readings (0: none yet)
  // from baro_period_s_ (update_period_terms)
  float terms_period_s_ = 0.0f;    ///< the period they are for
  float noise_scale_ = 1.0f;       ///< period_noise_scale()
  float stop_hysteresis_m_ = 0.0f; ///< stop_hysteresis_m()
  float stop_noise_m_ = 0.0f;      ///< stop_noise_m()
  float confirm_change_m_ = 0.0f;  ///< confirm_change_m, at least stop_noise_m()
  float stop_span_s_ = 0.0f;       ///< stop_span_s()
  float confirm_hold_s_ = 0.0f;    ///< confirm_hold_s, at least min_baro_periods periods
  float level_hold_s_ = 0.0f;      ///< level_hold_s, likewise
  float speed_hold_s_ = 0.0f;      ///< how long the speed's hold ends a move, s (at least level_hold_s_)
  float speed_tau_s_ = 0.0f;       ///< speed_tau_s, likewise
  float stop_ref_m_ = 0.0f;        ///< smoothed barometric altitude where the move last went on
  int64_t stop_ref_us_ = 0;        ///< and when
  float stop_baro_sum_m_ = 0.0f;   ///< barometric altitudes accepted since stop_ref_us_
  int32_t stop_baro_count_ = 0;
};

}  // namespace kinema
