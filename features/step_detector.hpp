// kinema — streaming step detector and step counter.
//
// Method (one pass, bounded work per sample, all state inside the object):
//  1. Step signal: the vertical linear acceleration in the world frame (the
//     fused attitude's, when a gyroscope is present) or the magnitude of the
//     acceleration minus its slow mean (accelerometer alone, where the
//     vertical from the low-passed accelerometer swings with the device).
//     Low-passed by a 2nd-order Butterworth; the step's time is the peak's
//     time minus the filter's group delay at low frequency. Samples further
//     apart than a heel strike's impact lasts (point samples below 25 Hz)
//     are read at a +-2 g full scale first, so that a caught impact does not
//     outweigh the step.
//  2. Step candidates: one per positive lobe of the signal (enters above a
//     threshold that follows the recent peak heights, leaves below a lower
//     one), with the lobe's peak time and its height above the preceding
//     valley; candidates closer than the shortest step interval merge.
//  3. Walking gate: a run of candidates counts only once it is regular —
//     `min_regular_steps` consecutive intervals in the step-frequency band,
//     close to their median, with steady heights, and a periodic signal
//     (normalised autocorrelation of the decimated signal at one stride lag).
//     The run's steps so far are then counted at once (retroactively).
//     Three alike, walking-sized candidates (even intervals, similar heights
//     under 1 g, a signal periodic over one step) confirm early. Soon
//     after a walk broke off, fewer regular intervals at its cadence resume it.
//     While walking, a candidate is a step when it closes a regular stride
//     (same foot to same foot; the two steps of a stride may peak unevenly);
//     one a whole stride after the last step also counts the missed step in
//     between. Short holes in the samples do not end a walk.
//     A run confirms only while the device's tilt stays bounded (the fused
//     gravity, or without a gyroscope the accelerometer's own direction,
//     averaged over 2 s): a carried device swings about a fixed tilt.
//     With a gyroscope, three candidates also confirm when the device's
//     rotation about the horizontal swings with their stride (a thigh or an
//     arm carrying it swings once per stride, two steps per swing); on a
//     long lever (a wrist: much linear acceleration per rad/s) that swing
//     stands in for the vertical check and widens the tilt bound.
//  4. Emission: a STEP event for each counted step whose emission is within
//     `max_emit_delay_s` of its time (the event contract); older buffered
//     steps are counted (the next event's `count` and the state include them)
//     but not emitted one by one. See the README section on steps.
//
// References: zero-crossing / peak step detectors with adaptive thresholds
// (Brajdic & Harle, UbiComp 2013, "Walk detection and step counting on
// unconstrained smartphones"); the Oxford step counter's windowed peak
// scoring with a minimum number of consecutive steps (Salvi et al., EMBC
// 2018); autocorrelation of the acceleration over a stride (Rai et al.,
// "Zee", MobiCom 2012). Stride model: step length = 0.415 x height (the
// rule of thumb used by pedometer makers, e.g. the ACE's 0.413 / 0.415 for
// women / men), scaled by cadence (see StepDetectorSettings).
#pragma once
#include <cstdint>

#include "engine/config.hpp"
#include "engine/detector.hpp"
#include "engine/lowpass.hpp"

namespace kinema {

/// Which scalar carries the steps.
enum class StepSignal : uint8_t {
  kAuto,       ///< vertical world-frame linear acceleration when fused, else magnitude
  kVertical,   ///< the frame's world-frame vertical linear acceleration
  kMagnitude,  ///< |accel| minus its slow mean
};

struct StepDetectorSettings {
  /// Signal to detect steps in. Default kAuto.
  StepSignal signal = StepSignal::kAuto;
  /// Cut-off of the 2nd-order Butterworth low-pass on the signal, Hz. Default
  /// 3 (steps are 0.5-3.5 Hz; the impact harmonics above are what makes a
  /// single step show two peaks).
  float lowpass_hz = 3.0f;
  /// Time constant of the slow mean removed from the magnitude, s. Default 1.
  float baseline_tau_s = 1.0f;
  /// Point samples (accelerometer alone): a heel strike's impact lasts about
  /// impact_duration_s (Oxford back pockets, native 100-200 Hz: ~0.04 s above
  /// 2 g, up to the phones' 4 g full scale). Samples further apart than that,
  /// from a device without its own low-pass (a low-power mode, naive
  /// down-sampling), catch an impact in one sample or miss it, and the filter
  /// weighs a caught one dt / duration times its area: each step's lobe then
  /// carries a spike or not, and the lobes between are lost under the slow
  /// mean it lifts (docs/notes/steps.md, steps17 round). At such intervals
  /// each axis is clipped at +-point_sample_full_scale_mps2 before the
  /// magnitude, as a device of the lowest full scale sold (+-2 g) reads it:
  /// the body's own motion at the step frequency stays within it, the
  /// impacts do not. A device that low-passes before sampling hands over
  /// impacts spread over several samples, within the bound. Defaults 0.04 s,
  /// 19.6 m/s^2 (2 g); <= 0 disables.
  float impact_duration_s = 0.04f;
  float point_sample_full_scale_mps2 = 19.6133f;

  /// Shortest interval between two steps, s. Default 0.2857 (3.5 Hz).
  float min_step_interval_s = 0.2857f;
  /// Longest interval between two steps of one walk, s. Default 1.2 (50
  /// steps/min): slow walking starts near 60 steps/min (Tudor-Locke & Rowe,
  /// Sports Med 2012, cadence bands of free-living ambulation), and a device
  /// moved up and down by hand, or buzzing on a table, makes regular "steps"
  /// at 30-45 per minute (BROAD trials 14, 27). At most kRingSize /
  /// (4 x kDecimatedRateHz) for the stride autocorrelation.
  float max_step_interval_s = 1.2f;

  /// A lobe starts when the signal exceeds max(min_peak_mps2,
  /// peak_fraction x recent peak height) and ends when it falls below
  /// release_fraction of that threshold. Defaults 0.6 m/s^2, 0.4, 0.0.
  float min_peak_mps2 = 0.6f;
  float peak_fraction = 0.4f;
  float release_fraction = 0.0f;
  /// Time constant of the recent peak height, in steps. Default 4.
  float peak_height_tau_steps = 4.0f;
  /// Between candidates the recent peak height decays with this time
  /// constant, s, so that one jolt does not blind the detector. Default 3.
  float peak_height_decay_s = 3.0f;

  /// Walking gate: consecutive regular step intervals before counting (at
  /// least 2, so that strides can be compared; at most StepDetector::kMaxRun - 1). Default 4.
  uint8_t min_regular_steps = 4;
  /// Within resume_window_s of the last step of a walk that broke off (a
  /// turn, a door, a stumble), a run resumes it after this many regular
  /// intervals at that walk's cadence (within interval_tolerance): a person
  /// who was walking a moment ago most likely walks again, and fewer of the
  /// resumed walk's first steps are too old for an event. 2..min_regular_steps.
  /// Default 2.
  uint8_t resume_regular_steps = 2;
  /// How long after a walk's last step it may resume that way, s. Default 3.
  float resume_window_s = 3.0f;
  /// Early start: a run of three candidates (two step intervals) already
  /// confirms a walk when its steps are alike and walking-sized, so that a
  /// walk's third step gets its event instead of its fifth (a candidate is
  /// known ~0.2 s after its step, so the first two are too old either way).
  /// Two intervals cannot show regular strides, nor fill two strides of the
  /// autocorrelation ring, so the early test asks instead:
  /// - each of the two step intervals within early_max_interval_ratio of
  ///   their mean, either way: a healthy walker's step times vary by a few
  ///   per cent (stride-time CV ~2 %, Hausdorff, J NeuroEng Rehabil 2005).
  ///   A device on one side of the body that peaks unevenly within a stride
  ///   goes through the full gate instead. Default 1.2.
  float early_max_interval_ratio = 1.2f;
  /// - the three heights within this ratio of each other. Default 2.
  float early_max_height_ratio = 2.0f;
  /// - every height at most early_max_height_mps2: a walker's bounce, not a
  ///   shake's or a run's. In walking a foot is always on the ground and the
  ///   trunk's vertical acceleration is a fraction of 1 g (e.g. Menz, Lord &
  ///   Fitzpatrick, Gait & Posture 2003, pelvis and head in level walking);
  ///   three-candidate runs at the Oxford walk starts have mean heights of
  ///   2.3-7.9 m/s^2 (5th-95th percentile). A device shaken by hand (the
  ///   Wiimote shakes: 8-15 m/s^2), or a runner's bounce, waits for the full
  ///   gate. Default 9.81 (1 g).
  float early_max_height_mps2 = 9.81f;
  /// - the normalised autocorrelation of the signal at a lag of one step
  ///   interval (the last step against the one before) at least this: the
  ///   two feet's steps look alike. Default 0.8; > 1 disables the early start.
  ///   (The half-step check, max_half_step_correlation, applies too.)
  float early_min_step_correlation = 0.8f;
  /// Swing start (gyroscope, fused attitude): a run of three candidates (one
  /// stride, the two step intervals may be uneven) also confirms a walk when
  /// the device's rotation rate about the horizontal (the gyroscope minus its
  /// component along the fused gravity, device frame) swings with that
  /// stride: a device in a pocket rides the thigh, a watch the forearm, and
  /// both swing forward and back once per stride, half the step frequency,
  /// in step with the heel strikes. Over the latest stride, the normalised
  /// autocorrelation of that rate (all three axes, dot products)
  /// - at a lag of one stride (the candidates' two intervals) at least
  ///   swing_min_stride_correlation: the rotation repeats with the stride.
  ///   Default 0.6; > 1 disables the swing start. Measured (README section on
  ///   steps, steps10 round): the BROAD hand motions reach at most 0.45 where
  ///   the other tests pass and the one below holds;
  /// - at a lag of one step (half the stride) at most
  ///   swing_max_step_correlation: the limb is at the other end of its swing
  ///   one step later. A device rocked or turned in the hand at the rate of
  ///   its candidates (one lobe per turn) repeats there instead. Default -0.3
  ///   (a sinusoidal swing gives -1).
  /// The full gate's other tests apply: step intervals in
  /// min/max_step_interval_s, each at least min_step_share_of_stride of the
  /// stride, heights within max_height_ratio, the half-step check of the
  /// signal over the stride, and the fused vertical and tilt checks. It serves
  /// short walks (a Timed-Up-and-Go leg is 4-5 steps between the stand-up and
  /// a turn), where missed and extra lobes rarely leave 5 regular candidates.
  /// The run's earlier candidates that keep the stride (each within
  /// interval_tolerance of it to the candidate two later) and the heights
  /// (max_height_ratio) are counted with the three, without events (too old).
  float swing_min_stride_correlation = 0.6f;  ///< at a lag of one stride, unitless; default 0.6 (above)
  float swing_max_step_correlation = -0.3f;   ///< at a lag of one step, unitless; default -0.3 (above)
  /// A run that passes the swing start's rotation tests but fails the fused
  /// vertical or tilt check (a wrist: the arm's swing puts more in
  /// horizontally than the body's bounce does vertically, and just after a
  /// stand-up the 2 s tilt average still holds the seated arm) confirms
  /// anyway when the device rides a long lever (docs/notes/steps.md, steps14
  /// round; spsw watch walks 1,384 -> 1,738 steps, BROAD 0):
  /// - rms(linear acceleration, vertical and horizontal, low-passed as the
  ///   signal) >= swing_min_linear_per_rotation_mps x rms(|gyro|), both over
  ///   energy_tau_s, m/s. A device at radius r from the pivot of a swing at
  ///   angular frequency W sees a tangential acceleration of r x W per rad/s
  ///   of its rotation rate, whichever way the limb points: a wrist 0.6 m
  ///   from the shoulder at W ~ 5.5 rad/s gives ~3 m/s before the low-pass
  ///   (measured at those runs: spsw watch 1.44-2.18 m/s, 5th-95th
  ///   percentile; pocket 1.34-2.34). A device rocked or turned in the hand
  ///   pivots a few cm from its centre: BROAD's hand motions reach at most
  ///   1.11 m/s where their tilt spread is within 35 deg (trial 36 opens
  ///   between 1.0 and 1.15). The same bound at every sampling rate: the
  ///   frame's linear acceleration no longer carries the attitude's timing
  ///   leak of up to g |w| dt per rad/s (docs/notes/steps.md, frame1 round;
  ///   steps16 added g dt / 2 to the bound for it). BROAD trial 36's highest
  ///   lever at a tilt within 35 deg now reads 1.10 native (286 Hz), 1.10 at
  ///   500 Hz, 1.10 at 100, 1.10 at 50, 1.12 at 25, 1.17 at 12.5 Hz (1.11,
  ///   1.10, 1.13, 1.17, 1.28, 1.55 with the leak); the spsw watch's, 1.18 at
  ///   least, 1.39 at the 5th percentile (steps16, leak-corrected). Default
  ///   1.25 m/s; <= 0 disables.
  /// - the same ratio at most swing_max_linear_per_rotation_mps, m/s: an arm
  ///   is the longest lever a carried device rides (a wrist ~0.6 m from the
  ///   shoulder at a stride's W ~ 5.5 rad/s: ~3.3 m/s), and more linear
  ///   acceleration per rad/s is the hand translating the device (spsw runs
  ///   at most 2.30 watch / 2.34 phone, native; BROAD trial 16, fast
  ///   translation, 5.4-5.8 m/s at 50 and 500 Hz, where it opened a walk of
  ///   3-6 steps). Default 3.5 m/s; <= 0 disables the cap.
  /// - the tilt spread (as max_tilt_spread_deg, over tilt_tau_s) at most
  ///   swing_max_tilt_spread_deg, deg: an arm swings the wrist wider than a
  ///   thigh swings a pocket, and the walk starts right after the stand-up,
  ///   but a carried device keeps an orientation (watch runs: 30 deg at the
  ///   median, 42 at the 95th percentile; BROAD's long-lever motion, a device
  ///   swept by the arm near a magnet, trial 30, at 41.8 deg and more, and it
  ///   opens at 45). Default 35; >= 90 disables.
  /// A walk confirmed this way ends when its tilt passes
  /// swing_max_tilt_spread_deg (others at max_tilt_spread_deg).
  float swing_min_linear_per_rotation_mps = 1.25f;
  float swing_max_linear_per_rotation_mps = 3.5f;
  float swing_max_tilt_spread_deg = 35.0f;
  /// Largest relative deviation of a stride (two steps) from the run's
  /// median stride. Default 0.15.
  float interval_tolerance = 0.15f;
  /// Shortest step interval of the run as a share of its median stride: how
  /// uneven the two steps of a stride may be. Default 0.25.
  float min_step_share_of_stride = 0.25f;
  /// Candidate heights (peak over valley) accepted as steps, m/s^2.
  /// Defaults 1.0 .. 30 (a controller gesture or a shake is far above).
  float min_height_mps2 = 1.0f;
  float max_height_mps2 = 30.0f;
  /// Largest ratio of the highest to the lowest candidate height in the
  /// confirming run. Default 4.
  float max_height_ratio = 4.0f;
  /// Smallest normalised autocorrelation of the signal at a lag of one stride
  /// (two steps) for a run to confirm walking; -1 disables. Default 0.5.
  float min_stride_correlation = 0.5f;
  /// Largest normalised autocorrelation of the signal at a lag of half a step
  /// interval for a run to confirm walking (both gates). A step signal is
  /// about anti-periodic over half a step; one that repeats there too has
  /// lobes between the candidates that merged (a 5 Hz shake's lobes 0.2 s
  /// apart give candidates 0.4 s apart) or missed the threshold (candidates
  /// at every other step: the walk would lock at half its cadence). Default 0.
  float max_half_step_correlation = 0.0f;
  /// With the vertical signal (fused attitude): smallest ratio of vertical to
  /// horizontal linear-acceleration energy (both low-passed as the signal,
  /// averaged over energy_tau_s) for a run to confirm walking. Default 1.
  float min_vertical_to_horizontal = 1.0f;
  /// With a gyroscope, a run that fails the vertical-over-horizontal check
  /// (a limb's swing puts more energy in horizontally: a pocket on the thigh,
  /// a watch on the wrist) still confirms when both of these hold, with
  /// rms(.) over energy_tau_s and |gyro| the device's rotation rate:
  /// - rms(vertical) >= min_vertical_per_rotation_mps x rms(|gyro|), m/s^2
  ///   per rad/s (= m/s). The body bounces at every step whatever the device
  ///   does, and a device on a limb rotates no more than the limb swings; a
  ///   device turned in the hand gets its linear acceleration from being
  ///   turned about a point a few cm off, so per rad/s it moves little
  ///   vertically. Default 0.7; <= 0 disables the alternative.
  /// - rms(horizontal excess) = sqrt(H - V) <= max_horizontal_per_rotation_mps
  ///   x rms(|gyro|), m/s: the tangential acceleration of a device at radius
  ///   r on a limb swinging at angular frequency W is r x W per rad/s of its
  ///   rotation rate (thigh pocket ~0.33 m at W ~ 6 rad/s: 2 m/s); a device
  ///   translated by the hand moves sideways without rotating. Default 2.
  /// Measured at the runs that would confirm without the vertical check
  /// (README section on steps): spsw pocket rms ratio 0.68 m/s and watch
  /// 0.52 m/s at the 5th percentile, BROAD hand motions at most 0.61;
  /// horizontal excess at most 1.7 (pocket) / 1.95 m/s (watch), BROAD
  /// translation 5.6.
  float min_vertical_per_rotation_mps = 0.7f;
  float max_horizontal_per_rotation_mps = 2.0f;
  /// Averaging time of those energies, s. Default 2.
  float energy_tau_s = 2.0f;
  /// With a gyroscope (fused attitude): largest spread of the device's tilt,
  /// deg — the angle of the mean resultant of the gravity direction in the
  /// device frame, acos |mean(g / |g|)|, averaged over tilt_tau_s (for a
  /// sinusoidal swing of amplitude A it is about A / sqrt 2). A device carried
  /// by a walker keeps its orientation to gravity within a bounded swing (hand,
  /// waist, pocket thigh swing ~ +-25 deg, wrist arm swing ~ +-35 deg; turns
  /// change only the heading); a device turned over in the hand does not.
  /// Measured on HAPT waist / spsw pocket and wrist walking vs the BROAD hand
  /// motions (README section on steps). Default 30; >= 90 disables.
  float max_tilt_spread_deg = 30.0f;
  /// Without a gyroscope (accelerometer alone): the same tilt check on the
  /// accelerometer's own direction (its unit vector averaged over
  /// tilt_tau_s), deg, for a run to confirm walking. That direction is
  /// gravity's to within the linear accelerations: a carried device swings
  /// about a fixed tilt, a device turned over in the hand sweeps it. A
  /// walker's linear accelerations (heel strikes, a back pocket's jolts) and a
  /// limb's swing widen the spread, and so does a stand-up just before a walk
  /// (a thigh pocket turns ~90 deg): Oxford back-pocket walks lose steps below
  /// 35 deg, spsw wrist and pocket walks below 45 deg (README section on steps,
  /// steps11 round). So the bound is wider than the fused one, and it only
  /// gates the start of a walk (ending walks on it costs the swinging arm).
  /// Default 45; >= 90 disables.
  float accel_max_tilt_spread_deg = 45.0f;
  /// Averaging time of the gravity direction for the tilt spread, s. Default 2.
  float tilt_tau_s = 2.0f;
  /// While walking, a candidate closer than this fraction of the expected
  /// interval after the last step is an extra peak of the same step. Default 0.6.
  float extra_peak_fraction = 0.6f;
  /// While walking, an interval longer than this multiple of the expected one
  /// ends the walk (the candidate starts a new run). Default 1.6.
  float break_fraction = 1.6f;
  /// While walking, the largest relative deviation of a stride (this step
  /// back to the one before the last) from two expected intervals. Default 0.3.
  float walking_stride_tolerance = 0.3f;

  /// A hole in the samples up to this long keeps the walk and the filters
  /// going (some phones deliver in bursts, dropping repeated time stamps);
  /// a longer one ends the walk, s. Default 0.2 (shorter than a step).
  float max_bridged_gap_s = 0.2f;

  /// A step is emitted only if its event leaves within this delay of the
  /// step's time, s (the STEP event contract). Default 0.5.
  float max_emit_delay_s = 0.5f;

  /// Cadence: exponential average of step intervals over this many steps. Default 4.
  float cadence_tau_steps = 4.0f;
  /// User height for the stride model, m: positive and finite (people are
  /// 0.5-2.5 m tall, the range `kinema events --height-m` takes); any other
  /// value keeps the default. Default 1.70.
  float user_height_m = 1.70f;
  /// Step length as a fraction of height at the reference cadence. Default 0.415.
  float step_length_per_height = 0.415f;
  /// Cadence at which the step length is step_length_per_height x height, steps/min.
  /// Default 110 (ordinary walking).
  float reference_cadence_spm = 110.0f;
  /// Relative change of step length per step/min of cadence above (or below)
  /// the reference; people lengthen their steps as they speed up. Default 0.004.
  float step_length_per_spm = 0.004f;
  /// Step length limits as fractions of height. Defaults 0.25 .. 0.9.
  float min_step_length_per_height = 0.25f;
  float max_step_length_per_height = 0.9f;
};

#if KINEMA_WITH_ATTITUDE
/// The device's rotation rate about the horizontal (a limb's swing), decimated
/// for StepDetector's swing start. Left out of builds without an attitude
/// filter (KINEMA_WITH_ATTITUDE=0: their frames are never fused), so that a
/// pedometer-only image keeps its RAM.
class StepSwingRing {
 public:
  /// 10 Hz (a thigh swings at ~1 Hz) for 4.8 s: a window and a lag of one
  /// stride each, for the slowest stride (2 x max_step_interval_s).
  static constexpr int kRateHz = 10;
  static constexpr int kSize = 48;
  void reset();
  /// Adds one gyroscope sample, rad/s.
  void add(const Vec3& gyro_rps);
  /// Closes a decimation period of 1 / kRateHz s: stores the mean rotation
  /// rate of the period minus its component along the current gravity (the
  /// device turns a few degrees in 0.1 s; projecting the mean once costs a
  /// division per period instead of per sample).
  void close_period(const Vec3& gravity_device_mps2);
  /// Normalised autocorrelation (dot products, per-axis means removed): the
  /// latest window_s against the window_s that ends lag_s earlier; 0 when the
  /// ring holds too little or nothing turns.
  float correlation(float lag_s, float window_s) const;

 private:
  struct Sample {
    int16_t x, y, z;  ///< mrad/s, device frame
  };
  Sample ring_[kSize] = {};
  int head_ = 0;
  int count_ = 0;
  int n_ = 0;  ///< samples added in this period
  Vec3 sum_;   ///< their sum, rad/s
};
#endif

/// The counter a firmware caller reads without parsing events.
struct StepCounterState {
  uint32_t total = 0;         ///< steps counted since start (or reset)
  float cadence_spm = 0.0f;   ///< current cadence, steps/min; 0 when not walking
  float distance_m = 0.0f;    ///< stride-model distance since start
  bool walking = false;       ///< a regular walk is in progress
  int64_t last_step_t_us = 0; ///< time of the last counted step
  uint32_t unemitted = 0;     ///< steps counted without an event of their own
  uint32_t walks = 0;         ///< walks confirmed (runs of regular steps)
};

class StepDetector final : public Detector {
 public:
  /// Candidate ring: enough for the longest confirming run (min_regular_steps
  /// up to kMaxRun - 1; the default run is 5 candidates).
  static constexpr int kMaxRun = 8;
  /// Decimated signal ring for the stride autocorrelation: 2 strides of the
  /// slowest walk (2 x 2 x max_step_interval_s = 4.8 s) at kDecimatedRateHz.
  static constexpr int kDecimatedRateHz = 20;
  static constexpr int kRingSize = 96;

  explicit StepDetector(const StepDetectorSettings& settings = {});

  void on_imu(const ImuFrame& frame, EventSink& sink) override;
  void on_gap(int64_t t_us) override;
  void reset() override;

  const StepCounterState& state() const { return state_; }
  const StepDetectorSettings& settings() const { return settings_; }
  /// Changes the stride model's height from the next step on, m (ignored
  /// unless positive and finite).
  void set_user_height_m(float height_m);
  /// Current step signal (after filtering), m/s^2: for plots and tests.
  float signal_mps2() const { return signal_; }

 private:
  struct Candidate {
    int64_t t_us = 0;   ///< step time (peak time minus filter delay)
    float height = 0.0f;
  };
  void configure_filters(float dt_s);
  void on_candidate(const Candidate& c, int64_t now_us, EventSink& sink);
  bool run_is_regular(int n) const;
  /// The early start's test on the run's last three candidates: 0 when it
  /// fails, else the candidates it counts (the three and the run's earlier
  /// ones at their step interval).
  int early_start_length() const;
  /// The attitude checks of the gate: vertical dominance (vertical signal
  /// only) and bounded tilt (of the fused gravity, or without a gyroscope of
  /// the accelerometer's direction).
  bool carried_like_walking() const;
  /// The swing start's test on the run's last three candidates: 0 when it
  /// fails (always without a gyroscope), else the candidates it counts.
  int swing_start_length() const;
  /// Normalised autocorrelation of the decimated signal: its latest window_s
  /// against the window_s that ends lag_s earlier (-1 when the ring holds
  /// less than lag_s + window_s).
  float lag_correlation(float lag_s, float window_s) const;
  void count_step(const Candidate& c, int64_t now_us, EventSink& sink, bool emit);
  /// may_resume: the walk may resume on resume_regular_steps (a break in the
  /// steps, not a gap in the data or a tumbling device).
  void end_walk(bool may_resume);

  StepDetectorSettings settings_;
  StepCounterState state_;

  // Filters (rate-adaptive: reconfigured when the sampling interval moves).
  Butterworth2 lowpass_;
  Lowpass1 baseline_;
  float configured_dt_s_ = 0.0f;
  float mean_dt_s_ = 0.0f;
  float group_delay_s_ = 0.0f;
  float signal_ = 0.0f;
  bool uses_vertical_ = false;
  bool clip_axes_ = false;          ///< samples are further apart than an impact lasts
  bool fused_ = false;              ///< the last frame carried a fused attitude
  float energy_k_ = 0.0f;
  float vertical_energy_ = 0.0f;    ///< EMA of the filtered vertical acceleration squared
  float horizontal_energy_ = 0.0f;  ///< same, horizontal
  float rotation_energy_ = 0.0f;    ///< EMA of |gyro|^2, (rad/s)^2
  /// The vertical-dominance check of the walking gate (vertical signal only).
  bool vertical_ok() const;
  Vec3 gravity_dir_mean_;           ///< EMA of the unit gravity direction, device frame
  float tilt_k_ = 0.0f;             ///< per-sample gain of that EMA
  float min_tilt_resultant_ = 0.0f; ///< cos(max_tilt_spread_deg)
  float swing_min_tilt_resultant_ = 0.0f; ///< cos(swing_max_tilt_spread_deg)
  float accel_min_tilt_resultant_ = 0.0f; ///< cos(accel_max_tilt_spread_deg)
  bool tilt_ok() const;
  /// The tilt check of a walk in progress (fused): tilt_ok(), or for a walk
  /// the long lever opened, the swing's own bound.
  bool walk_tilt_ok() const;
  /// |mean gravity direction| >= r (r: the cosine of a tilt spread).
  bool tilt_resultant_at_least(float r) const;
  /// The swing start's long-lever alternative to the vertical and tilt checks.
  bool on_a_long_lever() const;

  // Lobe tracking.
  bool in_lobe_ = false;
  bool lobe_after_seen_ = false;  ///< lobe_after_max_ (below) has arrived
  float lobe_max_ = 0.0f;
  int64_t lobe_max_t_us_ = 0;
  float lobe_before_max_ = 0.0f;  ///< the sample before the lobe's highest
  float lobe_after_max_ = 0.0f;   ///< the sample after it
  float valley_ = 0.0f;          ///< lowest signal since the last lobe
  float lobe_valley_ = 0.0f;     ///< valley before the current lobe
  float peak_height_ = 0.0f;     ///< recent peak value (EMA over steps, decaying in time)
  float peak_decay_k_ = 0.0f;    ///< per-sample decay gain of peak_height_

  // Run of candidates (not walking) and walking state.
  Candidate run_[kMaxRun];
  int run_len_ = 0;
  float interval_s_ = 0.0f;      ///< expected step interval while walking
  int64_t prev_step_t_us_ = 0;   ///< the step before the last (0: none in this walk)
  float last_step_latency_s_ = 0.0f;  ///< how long after its time the last step was counted
  int64_t last_sample_t_us_ = 0;  ///< time of the last IMU sample (0: none)
  bool missed_last_ = false;     ///< the last step was counted for a missed lobe
  bool lever_walk_ = false;      ///< this walk was confirmed on the long lever (swing start)
  int64_t resume_until_us_ = 0;  ///< a run may resume the last walk until then (0: none)
  float resume_interval_s_ = 0.0f;  ///< that walk's step interval

  // Decimated signal ring for the autocorrelation.
  int16_t ring_[kRingSize] = {};  ///< mm/s^2 (kRingLsbPerMps2 in the .cpp)
  int ring_head_ = 0;
  int ring_count_ = 0;
  float decim_acc_ = 0.0f;
  int decim_n_ = 0;
  float decim_elapsed_s_ = 0.0f;
#if KINEMA_WITH_ATTITUDE
  StepSwingRing swing_;
  int swing_ticks_ = 0;  ///< kDecimatedRateHz periods since the swing ring's last one
  /// The long lever's bound squared, (m/s)^2 (settings).
  float lever_min_sq_ = 0.0f;
#endif
};

}  // namespace kinema
