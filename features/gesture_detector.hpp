// kinema — shake and flick gestures from the accelerometer (and the attitude
// where a gyroscope exists), as a streaming detector on the pipeline.
//
// Method (one concept: "an isolated burst of hand acceleration, read by its
// lobes once it is over"):
//  1. Linear acceleration in the device frame: the accelerometer minus the
//     attitude filter's gravity when a gyroscope is present (so rotating the
//     device is not a gesture), then a first-order 1 Hz high-pass on every
//     axis (it removes gravity without a gyroscope and any residual tilt error
//     with one). A hand gesture lives above 1 Hz; holding, tilting and the
//     slow sway of handling below it. It starts from the median of the
//     stream's first three samples, which no single bad reading can move.
//  2. Every axis is cut into lobes: runs of one sign outside a dead band, each
//     with its area (the velocity change it gives, m/s), its peak and length.
//     A move is an acceleration lobe followed by an equal and opposite braking
//     lobe; a move out and back is (+A, -2A, +A).
//  3. An episode starts when |a_lin| exceeds the trigger and ends after
//     `episode_end_quiet_s` below it, at the end of the stream (on_end), or,
//     longer than `max_episode_s`, is locomotion or handling and gives
//     nothing. Only then is it judged, so a shake's first half-cycle is never
//     reported as a flick and a shake is reported once, with its start and
//     real duration; the latency is bounded by max_episode_s plus the quiet.
//     - shake: on some axis at least `shake_min_lobes` consecutive
//       alternating lobes that are strong (peak >= shake_lobe_peak), of a
//       hand's rhythm (each no longer than shake_max_lobe_s) and regular (each
//       at least shake_lobe_fraction of the axis's largest), along a line:
//       the second principal axis of the episode's acceleration carries at
//       most shake_max_planarity of the first's energy (circles are planar).
//       A lobe cut by the recording (begun while the high-pass was still
//       settling after the stream began, or still open when it ended) counts
//       on its peak alone: the recording took its area, not the hand;
//     - flick: a single push-brake pair dominated by one axis: after a quiet
//       spell (walking and handling never give one), standing out from the
//       background before it (its velocity change against that RMS), at most
//       `flick_max_lobes` significant lobes on the dominant axis, at most
//       `flick_max_cross_lobes` as large on any other axis (a circle draws a
//       full cycle on two axes in quadrature), quick (the largest lobe's
//       velocity change over its length squared: lifting and turning the
//       device is slow), its velocity reversing at most once (not lobes both
//       before the push and after the brake), and, with a gyroscope, little
//       rotation. A move up along z from a device lying level (gravity
//       within flick_lift_level_deg of its z axis at the last still sample
//       before the burst) is the device being picked up off a surface, not
//       a flick.
//     The direction is the sign of the acceleration lobe on the dominant
//     axis: the largest lobe, if a significant opposite lobe precedes it, is
//     the braking (or turning) lobe, so the move went the other way; if it
//     comes first with its opposite after it, it is the acceleration itself;
//     alone, it is the sharp stop of a move whose smooth start stayed in the
//     dead band.
// Thresholds in m/s^2 scale with 1 / sensitivity.
//
// Core rules: fixed-size state, float, no heap, O(1) work per sample.
#pragma once
#include <cstdint>

#include "engine/detector.hpp"
#include "engine/lowpass.hpp"

namespace kinema {

struct GestureDetectorSettings {
  /// Scales every acceleration threshold by 1 / sensitivity: 2 fires on
  /// gestures half as strong, 0.5 needs twice the strength. 0.25-4 (the range
  /// `kinema events --gesture-sensitivity` takes: 4 brings the 3 m/s^2
  /// trigger down to ordinary handling, 1/4 raises a shake's lobes to 5 g);
  /// not positive = 1. Default 1.
  float sensitivity = 1.0f;
  /// Cut-off of the high-pass that removes gravity and slow handling, Hz.
  /// Default 1 (hand gestures are above it, tilting below).
  float highpass_cutoff_hz = 1.0f;
  /// |linear acceleration| that starts (and keeps alive) an episode, m/s^2.
  /// Default 3.
  float trigger_mps2 = 3.0f;
  /// An episode ends after this long below the trigger, s. Default 0.35
  /// (bridges the zero crossing between a move's lobes).
  float episode_end_quiet_s = 0.35f;
  /// Episodes longer than this are handling or locomotion, never a gesture, s.
  /// Default 4.
  float max_episode_s = 4.0f;
  /// Dead band of the lobe cutter, m/s^2: samples inside it extend the
  /// current lobe without adding to it. Default 1.5.
  float lobe_deadband_mps2 = 1.5f;
  /// A lobe counts as significant when its area is at least this fraction of
  /// the largest lobe's on the dominant axis. Default 0.3.
  float significant_lobe_fraction = 0.3f;

  /// Flick: time since the previous episode ended (or the stream began), s.
  /// Default 0.5.
  float flick_quiet_before_s = 0.5f;
  /// Flick: without the quiet spell, the episodes before (within
  /// flick_quiet_before_s of each other) must have peaked below this fraction
  /// of the flick's peak |a_lin| (a flick stands out from what went before;
  /// a step's burst does not from the last step's). Default 0.5.
  float flick_standout_ratio = 0.5f;
  /// Flick: largest RMS |linear acceleration| between episodes before it,
  /// m/s^2, a hard ceiling: a flick starts from a hand holding the device
  /// fairly still; a walking body keeps shaking it below the trigger. Taken
  /// as it was at the last sample inside the lobe dead band before the
  /// trigger: a move's smooth start (up to a few tenths of a second just
  /// under the trigger) is the move, not its background. Below it the move
  /// must also stand out from that background
  /// (flick_min_velocity_over_background_s). Default 1.1 (1.0 before that
  /// test; at 1.25 BROAD's tapping trial, 1.24, gives a flick).
  float flick_max_background_mps2 = 1.1f;
  /// Flick: smallest velocity change of the largest lobe on the dominant
  /// axis (m/s) per m/s^2 of that background RMS, s. The jitter of a walking
  /// or handled device (RMS b, about sqrt(2) b in each half-cycle of a step
  /// of 0.25-0.5 s) changes the velocity by 0.2-0.45 b s in a lobe, and a
  /// burst of it above the trigger by not much more; a deliberate move
  /// changes it by several times that. 0 turns the test off. Default 0.8 (on
  /// wiimote-gestures every class's first flicks are at 1.22 s or more but
  /// move_away-z0942, 0.88; the walking and BROAD flicks below the ceiling
  /// at 0.07-0.70 but two, 1.17 and 10.4).
  float flick_min_velocity_over_background_s = 0.8f;
  /// Flick: averaging time of that background, s. Default 1.
  float flick_background_tau_s = 1.0f;
  /// Flick: longest episode (above the trigger), s. Default 1.5.
  float flick_max_duration_s = 1.5f;
  /// Flick: smallest share of the episode's energy on the dominant axis.
  /// Default 0.45 (the hand's arc and tilt spread a straight move).
  float flick_min_linearity = 0.45f;
  /// Flick: most significant lobes on the dominant axis (out and back is 3).
  /// Default 3.
  int flick_max_lobes = 3;
  /// Flick: most lobes on any other axis with a significant lobe's area
  /// (push and brake of the hand's arc are 2; a circle has 3 or more).
  /// Default 2.
  int flick_max_cross_lobes = 2;
  /// Flick: a move starts from a still hand with its push and ends with its
  /// brake, or goes out and back (push, brake, return: the velocity reverses
  /// once). A lobe before the push (a wind-up, a lift) *and* one after the
  /// brake, each with at least this fraction of the largest lobe's area on
  /// the dominant axis, reverse it twice (back, out, back): no single move,
  /// e.g. a device lifted off a table and brought down into the hand, whose
  /// lobes go +small, -big, +bigger, -medium. A wind-up alone or a return
  /// alone is still a flick. 0 turns the rule off. Default 0.2 (on
  /// wiimote-gestures those pick-ups' outer lobes are 0.23-0.52 and
  /// 0.27-0.40 of the largest; no move that scores has both above 0.17).
  float flick_outer_lobe_fraction = 0.2f;
  /// Flick: smallest peak |linear acceleration| on the dominant axis, m/s^2.
  /// Default 4.
  float flick_min_peak_mps2 = 4.0f;
  /// Flick: smallest quickness of the largest lobe, its area (m/s) over its
  /// length squared, m/s^3 (a 10 m/s^2 push of 0.2 s gives 30; lifting the
  /// device from a table, 2 to 6). Default 6.
  float flick_min_quickness_mps3 = 6.0f;
  /// Flick, with a gyroscope: largest rotation over the episode, deg
  /// (a flick translates; picking up or turning the device rotates it).
  /// Default 60.
  float flick_max_rotation_deg = 60.0f;
  /// Flick: a move up (along the reaction to gravity, on the z axis) that
  /// begins with the device lying level, gravity within this angle of its
  /// +z or -z axis, deg, is the device being picked up off a surface, not a
  /// flick: a device lying on a table cannot be flicked, and a hand holding
  /// it up to use it tilts it more. A table is level to a degree or two; the
  /// accelerometer's offset and its resolution (one Wiimote count, 1/26 g,
  /// is 2.2 deg) add a few. 0 turns the rule off. Default 6 (on
  /// wiimote-gestures the upward pick-ups lie at 2.7-5.0 deg, 30 of the 31
  /// move_up files at 6.3 deg or more).
  float flick_lift_level_deg = 6.0f;

  /// Shake: a lobe counts when its peak reaches this, m/s^2. Default 12
  /// (a shake is vigorous; the bounce of a walker's hand stays well below).
  float shake_lobe_peak_mps2 = 12.0f;
  /// Shake: longest lobe that counts, s (half a period of 1 Hz; steps are
  /// excluded by the episode length, circles by the planarity). Default 0.5.
  float shake_max_lobe_s = 0.5f;
  /// Shake: a lobe counts when its area is at least this fraction of the
  /// axis's largest (a regular rhythm). Default 0.25.
  float shake_lobe_fraction = 0.25f;
  /// Shake: fewest counted, consecutive alternating lobes on one axis
  /// (two back-and-forth cycles). Default 4.
  int shake_min_lobes = 4;
  /// Shake: largest ratio of the second to the first principal energy of the
  /// episode's acceleration. Default 0.3.
  float shake_max_planarity = 0.3f;
};

class GestureDetector final : public Detector {
 public:
  /// Lobes kept per axis and episode (the latest); more make no flick.
  static constexpr int kMaxLobes = 16;

  explicit GestureDetector(const GestureDetectorSettings& settings = {});

  void on_imu(const ImuFrame& frame, EventSink& sink) override;
  void on_gap(int64_t t_us) override;
  void on_end(int64_t t_us, EventSink& sink) override;
  void reset() override;

  const GestureDetectorSettings& settings() const { return settings_; }
  uint32_t shakes() const { return shakes_; }
  uint32_t flicks() const { return flicks_; }

 private:
  struct Lobe {
    float area_mps = 0.0f;  ///< integral of |a| over the lobe
    float peak_mps2 = 0.0f;
    float length_s = 0.0f;
    int8_t sign = 0;        ///< +1, -1; 0 = no lobe yet
    bool cut = false;       ///< began in the high-pass's settling after the stream began, or ended with it
  };
  struct AxisTrack {
    Lobe current;
    float since_outside_s = 0.0f;  ///< time since the signal was last outside the dead band
    Lobe lobes[kMaxLobes];         ///< ring of the episode's closed lobes
    int count = 0;                 ///< lobes closed in the episode (may exceed kMaxLobes)
    /// The i-th kept lobe, oldest first (i < kept()).
    const Lobe& kept_lobe(int i) const;
    int kept() const { return count < kMaxLobes ? count : kMaxLobes; }
  };

  /// Holds the stream's first samples; at the kStartSamples-th starts the
  /// high-pass from their median and returns true (false while holding).
  bool start_from_median(const Vec3& a);
  void track_lobe(AxisTrack& axis, float a_mps2, float dt_s);
  void close_lobe(AxisTrack& axis);
  void start_episode(int64_t t_us);
  /// Judges the finished episode: a shake, a flick or nothing.
  void finish_episode(EventSink& sink, int64_t t_emit_us);
  bool is_shake() const;
  /// The flick's direction, or false when the episode is no flick.
  bool flick_direction(Direction& out) const;
  /// A lobe before the push and one after the brake (indices into the axis's
  /// lobes), both at least flick_outer_lobe_fraction of the largest lobe's
  /// area: the hand's velocity reversed twice, which no single move does.
  bool reverses_twice(const AxisTrack& axis, int push, int brake, float largest_mps) const;
  /// The move on this axis and sign went up from a device lying level: a pick-up.
  bool lifted_off_level(int axis_index, int move_sign) const;
  float planarity() const;
  float highpass_tau_s() const;
  int dominant_axis() const;  ///< by the episode's energy
  void emit_gesture(EventSink& sink, int64_t t_emit_us, GestureKind kind, Direction direction);

  GestureDetectorSettings settings_;
  float scale_ = 1.0f;  ///< 1 / sensitivity
  Lowpass1 lp_[3];      ///< slow part of each axis; the signal is x - lp
  Lowpass1 background_; ///< mean square |a_lin| between episodes
  float background_still_sq_ = 0.0f;   ///< background_ at the last sample inside the dead band, m^2/s^4
  float background_before_sq_ = 0.0f;  ///< background_still_sq_ as the episode began, m^2/s^4
  float lp_dt_s_ = 0.0f;
  /// Samples that start the high-pass from their median: the fewest whose
  /// median no single sample can move.
  static constexpr int kStartSamples = 3;
  Vec3 held_accel_mps2_[kStartSamples - 1];  ///< the stream's first samples, until the median is taken
  int held_ = 0;  ///< of them seen since the stream (re)started (kStartSamples once started)
  float stream_s_ = 0.0f;  ///< time since the stream (re)started, counted up to the high-pass's time constant
  AxisTrack axes_[3];
  bool active_ = false;
  bool spent_ = false;            ///< the episode outlasted max_episode_s
  int64_t episode_start_us_ = 0;
  int64_t last_loud_us_ = 0;      ///< latest sample above the trigger
  float episode_s_ = 0.0f;
  float loud_s_ = 0.0f;           ///< time above the trigger in the episode
  float quiet_s_ = 0.0f;          ///< time below the trigger since it was last above
  float idle_s_ = 0.0f;           ///< time since the previous episode ended
  bool idle_since_start_ = true;  ///< no episode yet since the stream (re)started
  bool quiet_before_ = true;      ///< the current episode began after a quiet spell
  float previous_peak_mps2_ = 0.0f;  ///< peak |a_lin| of the episodes just before (0 after a quiet spell)
  float episode_peak_mps2_ = 0.0f;   ///< peak |a_lin| of this episode
  float moment_[6] = {};          ///< integral of a_i a_j: xx, yy, zz, xy, xz, yz
  float rotation_rad_ = 0.0f;     ///< integral of |gyro| over the episode
  Vec3 rest_gravity_mps2_;        ///< the slow acceleration (gravity's reaction) as the episode began
  float peak_mps2_[3] = {};       ///< largest |a| per axis in the episode
  float sum_sq_ = 0.0f;           ///< for the shake's RMS intensity
  float sum_time_s_ = 0.0f;
  uint32_t shakes_ = 0, flicks_ = 0;
};

}  // namespace kinema
