// kinema — motion simulator (see motion_simulator.hpp).
//
// Structure: the scenario table at the bottom maps each name to a factory
// that returns a Scenario = a pose function t -> (q, p) + labelled segments +
// events + metadata. Everything else (timeline, differentiation, sensor and
// error models, row assembly) is common to all scenarios.
//
// Internally all motion is computed in double precision: the sensor values
// are differences of poses, and float would lose the 1e-4 rad/s accuracy.
#include "drivers/sim/motion_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

namespace kinema::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kUsPerS = 1e6;
constexpr double kSecondsPerHour = 3600.0;

// ---------------------------------------------------------------- math ----

struct D3 {
  double x = 0.0, y = 0.0, z = 0.0;
  D3 operator+(const D3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  D3 operator-(const D3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  D3 operator*(double s) const { return {x * s, y * s, z * s}; }
  double dot(const D3& o) const { return x * o.x + y * o.y + z * o.z; }
  D3 cross(const D3& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
  double norm() const { return std::sqrt(dot(*this)); }
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  Vec3 to_float() const {
    return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
  }
};

constexpr std::array<D3, 3> kAxes = {{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
constexpr D3 kUp{0.0, 0.0, 1.0};

/// Unit quaternion, same convention as engine/quaternion.hpp (Hamilton,
/// rotates device-frame vectors into ENU).
struct DQ {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
  DQ operator*(const DQ& p) const {
    return {w * p.w - x * p.x - y * p.y - z * p.z, w * p.x + x * p.w + y * p.z - z * p.y,
            w * p.y - x * p.z + y * p.w + z * p.x, w * p.z + x * p.y - y * p.x + z * p.w};
  }
  DQ conjugate() const { return {w, -x, -y, -z}; }
  D3 rotate(const D3& v) const {
    const D3 u{x, y, z};
    const D3 t = u.cross(v) * 2.0;
    return v + t * w + u.cross(t);
  }
  D3 rotate_inverse(const D3& v) const { return conjugate().rotate(v); }
  static DQ axis_angle(const D3& unit_axis, double angle_rad) {
    const double s = std::sin(0.5 * angle_rad);
    return {std::cos(0.5 * angle_rad), unit_axis.x * s, unit_axis.y * s, unit_axis.z * s};
  }
  /// Rotation vector (axis * angle) of this rotation, angle in [0, pi].
  D3 rotation_vector() const {
    const DQ q = w < 0.0 ? DQ{-w, -x, -y, -z} : *this;
    const D3 v{q.x, q.y, q.z};
    const double s = v.norm();
    if (s == 0.0) return {};
    return v * (2.0 * std::atan2(s, q.w) / s);
  }
  Quat to_float() const {
    return {static_cast<float>(w), static_cast<float>(x), static_cast<float>(y),
            static_cast<float>(z)};
  }
};

/// Quaternion whose rotation maps the standard axes onto the given columns
/// (a proper orthonormal basis). Shepperd's method, largest-pivot branch.
DQ quat_from_columns(const D3& c0, const D3& c1, const D3& c2) {
  const double m00 = c0.x, m10 = c0.y, m20 = c0.z;
  const double m01 = c1.x, m11 = c1.y, m21 = c1.z;
  const double m02 = c2.x, m12 = c2.y, m22 = c2.z;
  const double tr = m00 + m11 + m22;
  DQ q;
  if (tr > 0.0) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    q = {0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s};
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m00 - m11 - m22);
    q = {(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s};
  } else if (m11 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m11 - m00 - m22);
    q = {(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m22 - m00 - m11);
    q = {(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s};
  }
  return q;
}

/// 3x3 matrix for the sensors' axis/scale errors.
struct M3 {
  std::array<std::array<double, 3>, 3> m{{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
  D3 operator*(const D3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
};

// -------------------------------------------------------------- random ----

/// splitmix64 (Steele, Lea, Flood 2014): derives independent stream seeds.
uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Portable generator: std::mt19937_64 is fully specified by the standard,
/// std::normal_distribution is not, so the normal deviates are our own
/// (Box-Muller) and the output is the same with every standard library.
class Rng {
 public:
  Rng(uint64_t seed, uint64_t stream) : engine_(splitmix64(seed ^ splitmix64(stream))) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() {
    constexpr int kDropBits = 11;  // 64 - 53 mantissa bits
    constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
    return static_cast<double>(engine_() >> kDropBits) * kScale;
  }
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }
  D3 normal3() {
    const double a = normal(), b = normal(), c = normal();
    return {a, b, c};
  }
  D3 unit3() {
    for (;;) {
      const D3 v = normal3();
      const double n = v.norm();
      if (n > 0.0) return v * (1.0 / n);
    }
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Independent random streams, so that e.g. --no-mag leaves the gyro noise
/// unchanged.
enum Stream : uint64_t {
  kStreamConstants = 1, kStreamImuJitter, kStreamBaroJitter, kStreamAccel, kStreamGyro,
  kStreamMag, kStreamBaro
};

// ------------------------------------------------------ profile helpers ----

/// A smooth point-to-point move: starts at rest at t_start, covers `amount`
/// (metres, radians, or 1 for an envelope) in `duration` and ends at rest.
/// Its rate rises from 0 to the cruise rate in `ramp` seconds with a
/// raised-cosine *acceleration* (rate = cruise * (x - sin(2 pi x) / (2 pi)),
/// x = time into the ramp / ramp), holds, and falls the same way, so rate,
/// acceleration and jerk are all continuous (no step in any accelerometer
/// reading). A ramp covers cruise * ramp / 2, hence
/// cruise = amount / (duration - ramp); peak acceleration = 2 cruise / ramp.
struct SmoothMove {
  double t_start_s = 0.0, duration_s = 1.0, ramp_s = 0.0, amount = 0.0;

  double cruise() const { return amount / (duration_s - ramp_s); }
  /// Rate at t (amount per second).
  double rate(double t_s) const {
    const double u = t_s - t_start_s;
    if (u <= 0.0 || u >= duration_s) return 0.0;
    const double edge = std::min(u, duration_s - u);
    if (edge >= ramp_s) return cruise();
    const double x = edge / ramp_s;
    return cruise() * (x - std::sin(2.0 * kPi * x) / (2.0 * kPi));
  }
  /// Rate as a fraction of cruise, in [0, 1]: an on/off envelope.
  double envelope(double t_s) const { return rate(t_s) / cruise(); }
  /// Amount covered by t.
  double value(double t_s) const {
    const double u = t_s - t_start_s;
    if (u <= 0.0) return 0.0;
    if (u >= duration_s) return amount;
    if (u > duration_s - ramp_s) return amount - ramp_part(duration_s - u);
    if (u < ramp_s) return ramp_part(u);
    return cruise() * (0.5 * ramp_s + (u - ramp_s));
  }
  double t_end_s() const { return t_start_s + duration_s; }
  /// Instants where the profile changes formula (quadrature breakpoints).
  std::vector<double> breakpoints() const {
    return {t_start_s, t_start_s + ramp_s, t_end_s() - ramp_s, t_end_s()};
  }

 private:
  /// Integral of the ramp's rate over its first u seconds.
  double ramp_part(double u) const {
    const double w = 2.0 * kPi / ramp_s;
    return cruise() * (u * u / (2.0 * ramp_s) + (std::cos(w * u) - 1.0) / (w * w * ramp_s));
  }
};

/// Position as the integral of a velocity function, for paths with no closed
/// form (walking with turns). The integral is tabulated once on cells no
/// longer than kCell_s, split at the velocity's breakpoints, with 5-point
/// Gauss-Legendre quadrature (exact to rounding for these smooth pieces); a
/// query adds the quadrature from its cell's start, so the result is a smooth
/// function of t inside every cell and can be differentiated numerically.
class PathIntegral {
 public:
  PathIntegral(std::function<D3(double)> velocity, std::vector<double> breaks, double t_end_s)
      : velocity_(std::move(velocity)) {
    constexpr double kCell_s = 0.01;
    breaks.push_back(0.0);
    breaks.push_back(t_end_s);
    std::sort(breaks.begin(), breaks.end());
    t_.push_back(0.0);
    p_.push_back({});
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
      const double a = std::max(breaks[i], 0.0), b = std::min(breaks[i + 1], t_end_s);
      if (!(b > a)) continue;
      const int n = static_cast<int>(std::ceil((b - a) / kCell_s));
      for (int k = 1; k <= n; ++k) {
        const double t1 = k == n ? b : a + (b - a) * k / n;
        p_.push_back(p_.back() + integrate(t_.back(), t1));
        t_.push_back(t1);
      }
    }
  }
  D3 operator()(double t_s) const {
    // Last cell start at or before t (the first cell for t < 0).
    const auto it = std::upper_bound(t_.begin(), t_.end(), t_s);
    const std::size_t i = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
    return p_[i] + integrate(t_[i], t_s);
  }

 private:
  D3 integrate(double a, double b) const {
    // Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30).
    static constexpr std::array<double, 5> kNode = {0.0, -0.5384693101056831, 0.5384693101056831,
                                                    -0.9061798459386640, 0.9061798459386640};
    static constexpr std::array<double, 5> kWeight = {
        0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
        0.2369268850561891};
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    D3 sum;
    for (std::size_t i = 0; i < kNode.size(); ++i) sum = sum + velocity_(mid + half * kNode[i]) * kWeight[i];
    return sum * half;
  }
  std::function<D3(double)> velocity_;
  std::vector<double> t_;
  std::vector<D3> p_;
};

// ----------------------------------------------------------- scenarios ----

struct Pose {
  DQ q;  ///< device -> ENU
  D3 p;  ///< device position, ENU metres from the floor origin
};

/// An activity interval [t0, t1) with its label; outside all segments the
/// device is at rest with kRestLabel.
struct Segment {
  double t0_s, t1_s;
  const char* label;
  bool moving;
};
struct EventSpec {
  double t_s;
  const char* name;
};

constexpr char kRestLabel[] = "still";
constexpr char kStepEvent[] = "step";

struct Scenario {
  ScenarioInfo info;
  std::function<Pose(double)> pose;
  std::vector<Segment> segments;
  std::vector<EventSpec> events;
};

/// Heading (yaw about Up) of a device lying flat.
DQ yaw(double angle_rad) { return DQ::axis_angle(kUp, angle_rad); }

/// A pose that never changes.
std::function<Pose(double)> fixed_pose(const Pose& pose) {
  return [pose](double) { return pose; };
}

// still: flat on a table, screen up, heading rotated 25 deg about Up.
namespace still {
constexpr double kDuration_s = 60.0;
constexpr double kYaw_deg = 25.0;
constexpr double kTableHeight_m = 0.75;
}  // namespace still

Scenario make_still(double /*t_end_s*/) {
  using namespace still;
  Scenario s;
  s.info = {"still", "table",
            "flat on a table, screen up, rotated 25 deg about Up (device y 25 deg west of "
            "north); 60 s at rest",
            kDuration_s};
  s.pose = fixed_pose({yaw(kYaw_deg * kDegToRad), {0.0, 0.0, kTableHeight_m}});
  return s;
}

// rotate_<axis>: identity attitude (flat, screen up, device y north), rest,
// then 450 deg (1.25 turns) about the device axis, then rest.
namespace rotate {
constexpr double kRestBefore_s = 5.0;
constexpr double kAngle_deg = 450.0;   // 1.25 turns: ends 90 deg from the start
constexpr double kRamp_s = 0.5;        // smooth rate ramps (SmoothMove)
constexpr double kRate_dps = 90.0;     // cruise rate
constexpr double kTurn_s = kAngle_deg / kRate_dps + kRamp_s;  // 5.5 s
constexpr double kRestAfter_s = 5.0;
constexpr double kDuration_s = kRestBefore_s + kTurn_s + kRestAfter_s;  // 15.5 s
constexpr double kHoldHeight_m = 1.0;
constexpr char kLabel[] = "rotate";
}  // namespace rotate

Scenario make_rotation(int axis, double /*t_end_s*/) {
  using namespace rotate;
  static constexpr std::array<const char*, 3> kNames = {"rotate_x", "rotate_y", "rotate_z"};
  static constexpr std::array<const char*, 3> kAxisNames = {"x", "y", "z"};
  Scenario s;
  const std::string a = kAxisNames[static_cast<std::size_t>(axis)];
  s.info = {kNames[static_cast<std::size_t>(axis)], "hand",
            "starts flat, screen up, device y north (identity attitude); rest 0-5 s; "
            "5-10.5 s: a right-handed rotation about device +" + a +
                " of exactly 450 deg (1.25 turns): rate ramps 0->90 deg/s in 0.5 s (raised-cosine "
                "angular acceleration), holds 90 deg/s for 4.5 s, ramps down in 0.5 s; rest 10.5-15.5 s "
                "(final attitude = 90 deg about device " + a + "); label rotate while turning",
            kDuration_s};
  const SmoothMove turn{kRestBefore_s, kTurn_s, kRamp_s, kAngle_deg * kDegToRad};
  const D3 axis_vec = kAxes[static_cast<std::size_t>(axis)];
  s.pose = [turn, axis_vec](double t) {
    // Body-frame rotation: right-multiplied onto the (identity) start attitude.
    return Pose{DQ::axis_angle(axis_vec, turn.value(t)), {0.0, 0.0, kHoldHeight_m}};
  };
  s.segments = {{turn.t_start_s, turn.t_end_s(), kLabel, true}};
  return s;
}

// walk_pocket: phone in the right front trouser pocket.
namespace walk {
constexpr double kRestBefore_s = 5.0;
constexpr int kSteps = 90;
constexpr double kStepRate_hz = 1.8;
constexpr double kWalk_s = kSteps / kStepRate_hz;  // 50 s
constexpr double kRestAfter_s = 5.0;
constexpr double kDuration_s = kRestBefore_s + kWalk_s + kRestAfter_s;  // 60 s
constexpr double kRamp_s = 0.5;            // gait envelope ramps at start/stop
constexpr double kStepLength_m = 0.7;
constexpr double kSpeed_mps = kStepLength_m * kStepRate_hz;  // 1.26 m/s cruise
constexpr double kSpeedModulation = 0.1;   // +-10 %, fastest at heel strike
constexpr double kBounce_m = 0.02;         // hip +-2 cm (4 cm peak to peak), lowest at heel strike
constexpr double kSway_m = 0.02;           // hip sideways +-2 cm at half the step rate
constexpr double kJolt_m = 0.0036;         // heel-strike jolt: Gaussian dip of the hip ...
constexpr double kJoltWidth_s = 0.03;      // ... giving a ~+4 m/s^2 vertical spike at contact
constexpr double kJoltReach = 12.0;        // jolts farther than this many widths are ignored
                                           // (exp(-72): no step that the 0.1 ms differences could see)
constexpr double kThighSwing_deg = 25.0;   // thigh flexion +-25 deg at half the step rate
constexpr double kHipHeight_m = 0.9;
constexpr double kHipHalfWidth_m = 0.1;    // right hip joint, right of the body centre
constexpr double kPocketDepth_m = 0.2;     // phone centre along the thigh below the hip joint
constexpr double kPocketFront_m = 0.06;    // phone centre in front of the thigh axis
constexpr double kHeading0_deg = 30.0;     // initial walking direction, from East towards North
constexpr double kMountTiltZ_deg = 8.0;    // phone not quite aligned with the thigh ...
constexpr double kMountTiltX_deg = 5.0;    // ... (twist about its z, lean about its x)
struct Turn { double t_start_s, angle_deg; };
constexpr std::array<Turn, 2> kTurns = {{{20.0, 90.0}, {38.0, -90.0}}};
constexpr double kTurn_s = 3.0;
constexpr double kTurnRamp_s = 1.0;
constexpr char kLabel[] = "walking";
}  // namespace walk

Scenario make_walk(double t_end_s) {
  using namespace walk;
  Scenario s;
  s.info = {"walk_pocket", "front_pocket",
            "phone upright in the right front trouser pocket, screen towards the thigh, "
            "slightly tilted; rest 0-5 s; 5-55 s walking: exactly 90 steps at 1.8 steps/s "
            "(heel strikes at 5 + (k + 0.5)/1.8 s, k = 0..89, event step), 0.7 m steps "
            "(1.26 m/s +-10 %), hip bounce 4 cm peak to peak with a jolt at each contact, "
            "+-2 cm sway, thigh swing +-25 deg at 0.9 Hz with the phone 0.2 m below the hip, "
            "gait ramping in/out over 0.5 s; heading 30 deg from East, turning +90 deg at "
            "20-23 s and -90 deg at 38-41 s; rest 55-60 s; label walking / still",
            kDuration_s};
  const SmoothMove gait{kRestBefore_s, kWalk_s, kRamp_s, 1.0};
  const double t_first_strike = kRestBefore_s + 0.5 / kStepRate_hz;
  std::vector<SmoothMove> turns;
  for (const Turn& turn : kTurns)
    turns.push_back({turn.t_start_s, kTurn_s, kTurnRamp_s, turn.angle_deg * kDegToRad});
  auto heading = [turns](double t) {
    double a = kHeading0_deg * kDegToRad;
    for (const SmoothMove& m : turns) a += m.value(t);
    return a;
  };
  // Gait phase: 0 at the first (right-foot) heel strike, +1 per step.
  auto step_phase = [t_first_strike](double t) { return (t - t_first_strike) * kStepRate_hz; };

  auto velocity = [gait, heading, step_phase](double t) {
    const double v = kSpeed_mps * gait.envelope(t) *
                     (1.0 + kSpeedModulation * std::cos(2.0 * kPi * step_phase(t)));
    const double a = heading(t);
    return D3{v * std::cos(a), v * std::sin(a), 0.0};
  };
  std::vector<double> breaks = gait.breakpoints();
  for (const SmoothMove& m : turns) {
    const std::vector<double> b = m.breakpoints();
    breaks.insert(breaks.end(), b.begin(), b.end());
  }
  const PathIntegral path(velocity, breaks, std::max(t_end_s, kDuration_s));

  std::vector<double> strikes;
  for (int k = 0; k < kSteps; ++k) strikes.push_back(t_first_strike + k / kStepRate_hz);

  // Phone mounting in walker axes (x forward, y left, z up): device x to the
  // walker's right, device y up the thigh, device z backwards (screen towards
  // the thigh), then a small twist and lean.
  const DQ mount = quat_from_columns({0.0, -1.0, 0.0}, {0.0, 0.0, 1.0}, {-1.0, 0.0, 0.0}) *
                   DQ::axis_angle(kAxes[2], kMountTiltZ_deg * kDegToRad) *
                   DQ::axis_angle(kAxes[0], kMountTiltX_deg * kDegToRad);
  s.pose = [gait, heading, step_phase, path, strikes, mount](double t) {
    const double e = gait.envelope(t);
    const double phase = step_phase(t);
    // Hip: bounce (lowest at contact), sway (half step rate), heel jolts.
    double hip_z = kHipHeight_m - e * kBounce_m * std::cos(2.0 * kPi * phase);
    for (const double ts : strikes) {
      const double u = (t - ts) / kJoltWidth_s;
      if (std::fabs(u) < kJoltReach) hip_z -= gait.envelope(ts) * kJolt_m * std::exp(-0.5 * u * u);
    }
    const double sway = -e * kSway_m * std::sin(kPi * phase);  // over the stance foot
    // Thigh flexion (knee forward): a rotation by -flexion about walker +y,
    // largest at the right (pocket) foot's contact, even steps.
    const double flexion = e * kThighSwing_deg * kDegToRad * std::cos(kPi * phase);
    const DQ thigh = DQ::axis_angle(kAxes[1], -flexion);
    const DQ walker = yaw(heading(t));
    const D3 hip_joint{0.0, -kHipHalfWidth_m + sway, hip_z};
    const D3 lever = thigh.rotate({kPocketFront_m, 0.0, -kPocketDepth_m});
    const D3 p = path(t) + walker.rotate(hip_joint + lever);
    return Pose{walker * thigh * mount, p};
  };
  s.segments = {{gait.t_start_s, gait.t_end_s(), kLabel, true}};
  for (const double ts : strikes) s.events.push_back({ts, kStepEvent});
  return s;
}

// Hand-held pose shared by shake and lift: reading the screen, top tilted up.
namespace hand {
constexpr double kPitch_deg = 35.0;   // screen tilted towards the user
constexpr double kYaw_deg = -20.0;
constexpr double kHeight_m = 1.2;
}  // namespace hand

DQ hand_attitude() {
  return yaw(hand::kYaw_deg * kDegToRad) * DQ::axis_angle(kAxes[0], hand::kPitch_deg * kDegToRad);
}

// shake: rest, a 1.5 s shake along device x, rest.
namespace shake {
constexpr double kRestBefore_s = 5.0;
constexpr double kShake_s = 1.5;
constexpr double kRamp_s = 0.25;
constexpr double kRestAfter_s = 5.0;
constexpr double kDuration_s = kRestBefore_s + kShake_s + kRestAfter_s;  // 11.5 s
constexpr double kFreq_hz = 5.0;
constexpr double kAccel_mps2 = 15.0;   // peak acceleration of the oscillation
constexpr double kTwist_deg = 8.0;     // the wrist twists about device z along with it
constexpr char kLabel[] = "shake";
}  // namespace shake

Scenario make_shake(double /*t_end_s*/) {
  using namespace shake;
  Scenario s;
  s.info = {"shake", "hand",
            "hand-held (35 deg pitch, screen up); rest 0-5 s; 5-6.5 s: shake along device x at "
            "5 Hz, +-15 m/s^2 (+-1.5 cm), with a +-8 deg twist about device z, envelope "
            "ramping over 0.25 s; rest 6.5-11.5 s; label shake and event shake at 5 s",
            kDuration_s};
  const SmoothMove envelope{kRestBefore_s, kShake_s, kRamp_s, 1.0};
  const double omega = 2.0 * kPi * kFreq_hz;
  const double amplitude_m = kAccel_mps2 / (omega * omega);
  const DQ base = hand_attitude();
  s.pose = [envelope, omega, amplitude_m, base](double t) {
    const double wave = envelope.envelope(t) * std::sin(omega * (t - envelope.t_start_s));
    const D3 p = D3{0.0, 0.0, hand::kHeight_m} + base.rotate(kAxes[0] * (amplitude_m * wave));
    return Pose{base * DQ::axis_angle(kAxes[2], kTwist_deg * kDegToRad * wave), p};
  };
  s.segments = {{envelope.t_start_s, envelope.t_end_s(), kLabel, true}};
  s.events = {{envelope.t_start_s, kLabel}};
  return s;
}

// lift: standing in a lift holding the phone; up 4 floors, wait, down again.
namespace lift {
constexpr int kFloors = 4;
constexpr double kFloorHeight_m = 3.0;
constexpr double kRise_m = kFloors * kFloorHeight_m;  // 12 m
constexpr double kSpeed_mps = 1.2;
constexpr double kRamp_s = 2.5;  // smooth speed ramp: peak 2 * 1.2 / 2.5 = 0.96 m/s^2
constexpr double kTravel_s = kRise_m / kSpeed_mps + kRamp_s;  // 12.5 s
constexpr double kRestBefore_s = 5.0;
constexpr double kWaitTop_s = 10.0;
constexpr double kRestAfter_s = 5.0;
constexpr double kUpStart_s = kRestBefore_s;
constexpr double kDownStart_s = kUpStart_s + kTravel_s + kWaitTop_s;  // 27.5 s
constexpr double kDuration_s = kDownStart_s + kTravel_s + kRestAfter_s;  // 45 s
constexpr char kUpLabel[] = "lift_up";
constexpr char kDownLabel[] = "lift_down";
}  // namespace lift

Scenario make_lift(double /*t_end_s*/) {
  using namespace lift;
  Scenario s;
  s.info = {"lift", "hand",
            "standing in a lift, phone hand-held (35 deg pitch); rest 0-5 s; 5-17.5 s up 4 "
            "floors = 12 m (speed ramps 0->1.2 m/s in 2.5 s with a raised-cosine "
            "acceleration, peak 0.96 m/s^2, cruise 7.5 s, ramp down 2.5 s), label lift_up; "
            "rest 17.5-27.5 s; 27.5-40 s down 12 m the same way, label lift_down; rest "
            "40-45 s; pressure follows the altitude",
            kDuration_s};
  const SmoothMove up{kUpStart_s, kTravel_s, kRamp_s, kRise_m};
  const SmoothMove down{kDownStart_s, kTravel_s, kRamp_s, kRise_m};
  const DQ q = hand_attitude();
  s.pose = [up, down, q](double t) {
    return Pose{q, {0.0, 0.0, hand::kHeight_m + up.value(t) - down.value(t)}};
  };
  s.segments = {{up.t_start_s, up.t_end_s(), kUpLabel, true},
                {down.t_start_s, down.t_end_s(), kDownLabel, true}};
  return s;
}

// ---------------------------------------------- stairs and lift variants ----
// Hand-held phone (the shake/lift pose) carried by a walker: every leg of a
// route is a run of steps on the level or on stairs, or a lift ride, or a
// wait. The body rises and falls with each step (a bounce lowest at heel
// strike, with a heel-strike jolt, as walk_pocket), moves forward along
// world y at the step length per step, and on stairs climbs one riser per
// step along a raised-cosine profile. Labels: walking, stairs_up,
// stairs_down, elevator_up, elevator_down, waiting, still; event step at
// each heel strike.
namespace route {
constexpr double kStepLength_m = 0.6;      // level step
constexpr double kTread_m = 0.28;          // stair step forward
constexpr double kRiser_m = 0.17;          // 20 risers per 3.4 m floor
constexpr double kBounce_m = 0.025;        // body bounce +-2.5 cm, lowest at heel strike
constexpr double kJolt_m = 0.003;          // heel-strike dip (a few m/s^2 spike)
constexpr double kJoltWidth_s = 0.03;
constexpr double kJoltReach = 12.0;        // as walk::kJoltReach
constexpr double kHandSway_deg = 4.0;      // the hand's small roll with each step
constexpr double kRestBefore_s = 5.0;
constexpr double kRestAfter_s = 5.0;
constexpr char kWalking[] = "walking";
constexpr char kWaiting[] = "waiting";
constexpr char kStairsUp[] = "stairs_up";
constexpr char kStairsDown[] = "stairs_down";
constexpr char kElevatorUp[] = "elevator_up";
constexpr char kElevatorDown[] = "elevator_down";

enum class Leg { kRest, kWalk, kStairs, kLift };
struct LegSpec {
  Leg kind;
  double amount;   ///< steps (walk, stairs: signed, + up) or metres (lift, + up) or seconds (rest)
  double rate;     ///< steps/s (walk, stairs) or cruise m/s (lift)
  double ramp_s;   ///< lift speed ramp, s
  const char* label;
};

/// A route: the legs one after the other from t = kRestBefore_s.
Scenario make_route(const char* name, const std::string& description, const std::vector<LegSpec>& legs) {
  Scenario s;
  struct Step { double t_s; double rise_m; double forward_m; double period_s; };
  std::vector<Step> steps;
  std::vector<SmoothMove> rides;
  double t = kRestBefore_s;
  for (const LegSpec& leg : legs) {
    double t_end = t;
    if (leg.kind == Leg::kRest) {
      t_end = t + leg.amount;
    } else if (leg.kind == Leg::kLift) {
      const double travel_s = std::fabs(leg.amount) / leg.rate + leg.ramp_s;
      rides.push_back({t, travel_s, leg.ramp_s, leg.amount});
      t_end = t + travel_s;
    } else {
      const int n = static_cast<int>(std::lround(std::fabs(leg.amount)));
      const double period_s = 1.0 / leg.rate;
      const double sign = leg.amount < 0.0 ? -1.0 : 1.0;
      for (int k = 0; k < n; ++k) {
        const bool stairs = leg.kind == Leg::kStairs;
        steps.push_back({t + (k + 0.5) * period_s, stairs ? sign * kRiser_m : 0.0,
                         stairs ? kTread_m : kStepLength_m, period_s});
      }
      t_end = t + n * period_s;
    }
    s.segments.push_back({t, t_end, leg.label, leg.kind != Leg::kRest});
    t = t_end;
  }
  // Whole seconds, so that every rate gives a whole number of samples.
  const double duration_s = std::ceil(t + kRestAfter_s);
  s.info = {name, "hand", description, duration_s};
  const DQ base = hand_attitude();
  s.pose = [steps, rides, base](double t_s) {
    double z = hand::kHeight_m, y = 0.0, roll = 0.0;
    for (const Step& st : steps) {
      // Rise and forward motion over the step centred on its heel strike.
      const double u = (t_s - (st.t_s - 0.5 * st.period_s)) / st.period_s;
      const double f = u <= 0.0 ? 0.0 : (u >= 1.0 ? 1.0 : u - std::sin(2.0 * kPi * u) / (2.0 * kPi));
      z += st.rise_m * f;
      y += st.forward_m * f;
      if (u > 0.0 && u < 1.0) {
        z -= kBounce_m * 0.5 * (1.0 + std::cos(2.0 * kPi * (u - 0.5)));
        roll += kHandSway_deg * kDegToRad * std::sin(2.0 * kPi * u);
      }
      const double w = (t_s - st.t_s) / kJoltWidth_s;
      if (std::fabs(w) < kJoltReach) z -= kJolt_m * std::exp(-0.5 * w * w);
    }
    for (const SmoothMove& ride : rides) z += ride.value(t_s);
    return Pose{base * DQ::axis_angle(kAxes[1], roll), {0.0, y, z}};
  };
  for (const Step& st : steps) s.events.push_back({st.t_s, kStepEvent});
  return s;
}
}  // namespace route

// stairs_up / stairs_down: two floors of 3.4 m (40 risers of 0.17 m) at 1.6
// (down 1.8) steps/s, a landing of 4 level steps after each flight of 10; a
// short walk before and after.
Scenario make_stairs(double /*t_end_s*/, bool up) {
  using namespace route;
  const double sign = up ? 1.0 : -1.0;
  const double rate = up ? 1.6 : 1.8;  // people go down stairs a little faster
  const char* label = up ? kStairsUp : kStairsDown;
  std::vector<LegSpec> legs = {{Leg::kWalk, 6, 1.8, 0.0, kWalking}};
  for (int flight = 0; flight < 4; ++flight) {
    legs.push_back({Leg::kStairs, sign * 10, rate, 0.0, label});
    if (flight < 3) legs.push_back({Leg::kWalk, 4, 1.6, 0.0, label});
  }
  legs.push_back({Leg::kWalk, 6, 1.8, 0.0, kWalking});
  return make_route(up ? "stairs_up" : "stairs_down",
                    std::string("phone hand-held (35 deg pitch) by a walker; rest 0-5 s; 6 level steps "
                                "(0.6 m, 1.8 steps/s); then ") + (up ? "up" : "down") +
                        " two floors of stairs (6.8 m): 4 flights of 10 risers (0.17 m, tread 0.28 m) at " +
                        (up ? "1.6" : "1.8") + " steps/s with landings of 4 level steps (label " + label +
                        " over flights and landings); 6 level steps; rest 5 s; body bounce +-2.5 cm and "
                        "a heel-strike jolt at each step (event step), hand roll +-4 deg",
                    legs);
}

/// A lift ride with the doors: 5 steps in, 6 s waiting, the ride (`metres`,
/// + up, at `cruise_mps` with `ramp_s` raised-cosine speed ramps), 6 s
/// waiting, 5 steps out. `ride` describes the ride for the description.
Scenario make_lift_route(const char* name, const std::string& ride, double metres, double cruise_mps,
                         double ramp_s) {
  using namespace route;
  const char* label = metres > 0.0 ? kElevatorUp : kElevatorDown;
  return make_route(name,
                    "phone hand-held (35 deg pitch); rest 0-5 s; 5 steps into the lift (1.8 steps/s); "
                    "6 s waiting for the doors; " + ride + " raised-cosine speed ramps, label " + label +
                        "; 6 s waiting; 5 steps out; rest 5 s (to a whole second)",
                    {{Leg::kWalk, 5, 1.8, 0.0, kWalking},
                     {Leg::kRest, 6.0, 0.0, 0.0, kWaiting},
                     {Leg::kLift, metres, cruise_mps, ramp_s, label},
                     {Leg::kRest, 6.0, 0.0, 0.0, kWaiting},
                     {Leg::kWalk, 5, 1.8, 0.0, kWalking}});
}

// lift_tall: walk into the lift, wait for the doors, ride up 9 tall floors fast,
// wait for the doors, walk out.
Scenario make_lift_tall(double /*t_end_s*/) {
  return make_lift_route("lift_tall", "up 31.5 m (9 floors of 3.5 m) at 2.5 m/s cruise with 3 s", 31.5, 2.5, 3.0);
}

// lift_slow: one floor down in an old, slow lift, with the same doors.
Scenario make_lift_slow(double /*t_end_s*/) {
  return make_lift_route("lift_slow", "down 3.4 m (one floor) at 0.5 m/s cruise with 2 s", -3.4, 0.5, 2.0);
}

// lift_medium: four floors down at an office lift's speed (about the rides of
// ../shared/data/stairs-lift), with the same doors.
Scenario make_lift_medium(double /*t_end_s*/) {
  return make_lift_route("lift_medium", "down 13.6 m (4 floors of 3.4 m) at 1 m/s cruise with 1.5 s", -13.6, 1.0,
                         1.5);
}

// stairs_up_fast: one floor taken briskly, two flights and one landing.
Scenario make_stairs_up_fast(double /*t_end_s*/) {
  using namespace route;
  return make_route("stairs_up_fast",
                    "phone hand-held (35 deg pitch) by a walker; rest 0-5 s; 6 level steps (0.6 m, 1.8 "
                    "steps/s); up one floor (3.4 m): 2 flights of 10 risers (0.17 m) at 2.2 steps/s with a "
                    "landing of 3 level steps (label stairs_up); 6 level steps; rest 5 s",
                    {{Leg::kWalk, 6, 1.8, 0.0, kWalking},
                     {Leg::kStairs, 10, 2.2, 0.0, kStairsUp},
                     {Leg::kWalk, 3, 2.0, 0.0, kStairsUp},
                     {Leg::kStairs, 10, 2.2, 0.0, kStairsUp},
                     {Leg::kWalk, 6, 1.8, 0.0, kWalking}});
}

struct ScenarioEntry {
  const char* name;
  std::function<Scenario(double t_end_s)> make;
};

const std::vector<ScenarioEntry>& scenario_table() {
  static const std::vector<ScenarioEntry> table = {
      {"still", make_still},
      {"rotate_x", [](double t) { return make_rotation(0, t); }},
      {"rotate_y", [](double t) { return make_rotation(1, t); }},
      {"rotate_z", [](double t) { return make_rotation(2, t); }},
      {"walk_pocket", make_walk},
      {"shake", make_shake},
      {"lift", make_lift},
      {"stairs_up", [](double t) { return make_stairs(t, true); }},
      {"stairs_down", [](double t) { return make_stairs(t, false); }},
      {"lift_tall", make_lift_tall},
      {"lift_slow", make_lift_slow},
      {"lift_medium", make_lift_medium},
      {"stairs_up_fast", make_stairs_up_fast},
  };
  return table;
}

const ScenarioEntry* find_scenario(const std::string& name) {
  for (const ScenarioEntry& e : scenario_table())
    if (name == e.name) return &e;
  return nullptr;
}

// ------------------------------------------------ clips and transients ----

/// The scenario from `start_s` on, shifted to start at t = 0: a clip cut
/// out of a longer recording (a lift already moving at the first sample).
void cut_start(Scenario& s, double start_s) {
  if (!(start_s > 0.0)) return;
  const std::function<Pose(double)> pose = s.pose;
  s.pose = [pose, start_s](double t_s) { return pose(t_s + start_s); };
  std::vector<Segment> segments;
  for (Segment seg : s.segments) {
    if (seg.t1_s <= start_s) continue;
    seg.t0_s = std::max(seg.t0_s - start_s, 0.0);
    seg.t1_s -= start_s;
    segments.push_back(seg);
  }
  s.segments = std::move(segments);
  std::vector<EventSpec> events;
  for (EventSpec ev : s.events) {
    if (ev.t_s < start_s) continue;
    ev.t_s -= start_s;
    events.push_back(ev);
  }
  s.events = std::move(events);
  s.info.duration_s -= start_s;
}

/// Sum of the pressure transients at run time `t_s`, hPa.
double pulse_offset_hpa(const std::vector<PressurePulse>& pulses, double t_s) {
  double offset_hpa = 0.0;
  for (const PressurePulse& pulse : pulses) {
    const double u = (t_s - pulse.t_s) / pulse.duration_s;
    if (u > 0.0 && u < 1.0) offset_hpa += pulse.amplitude_hpa * 0.5 * (1.0 - std::cos(2.0 * kPi * u));
  }
  return offset_hpa;
}

// -------------------------------------------------------- sensor model ----

/// Random error constants of one run.
struct ErrorConstants {
  M3 accel_axes, gyro_axes;  ///< (I + scale) * (I + misalignment)
  D3 accel_bias_mps2, gyro_bias_rps, mag_offset_ut;
};

M3 axis_matrix(Rng& rng, double scale_sd, double misalign_sd_rad) {
  M3 a;
  for (int r = 0; r < 3; ++r) {
    const double scale = 1.0 + scale_sd * rng.normal();
    for (int c = 0; c < 3; ++c) {
      const double m = r == c ? 1.0 : misalign_sd_rad * rng.normal();
      a.m[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = scale * m;
    }
  }
  return a;
}

ErrorConstants draw_constants(const SensorErrors& e, uint64_t seed) {
  Rng rng(seed, kStreamConstants);
  ErrorConstants c;
  c.accel_axes = axis_matrix(rng, e.accel_scale_error, e.accel_misalignment_deg * kDegToRad);
  c.gyro_axes = axis_matrix(rng, e.gyro_scale_error, e.gyro_misalignment_deg * kDegToRad);
  c.accel_bias_mps2 = rng.normal3() * e.accel_bias_mps2;
  c.gyro_bias_rps = rng.unit3() * e.gyro_bias_rps;
  c.mag_offset_ut = rng.unit3() * e.mag_hard_iron_ut;
  return c;
}

/// Sample times of one sensor, microseconds: nominal n / rate (n = 0, 1, ...)
/// while below the run's end, plus clipped Gaussian jitter (none on the
/// first sample, so that t >= 0); strictly increasing by construction.
std::vector<int64_t> sample_times_us(double rate_hz, double duration_s, double jitter_fraction,
                                     Rng rng) {
  constexpr double kJitterClip_sd = 3.0;
  std::vector<int64_t> out;
  if (!(rate_hz > 0.0)) return out;
  const double period_us = kUsPerS / rate_hz;
  const double sd_us = jitter_fraction * period_us;
  const double end_us = duration_s * kUsPerS;
  for (uint64_t n = 0;; ++n) {
    const double nominal_us = static_cast<double>(n) * period_us;
    if (nominal_us >= end_us) break;
    double jitter_us = 0.0;
    if (n > 0 && sd_us > 0.0)
      jitter_us = std::clamp(sd_us * rng.normal(), -kJitterClip_sd * sd_us, kJitterClip_sd * sd_us);
    int64_t t_us = std::llround(nominal_us + jitter_us);
    if (!out.empty() && t_us <= out.back()) t_us = out.back() + 1;
    out.push_back(t_us);
  }
  return out;
}

std::string format_number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

constexpr double kSeaLevelPressure_hpa = 1013.25;
constexpr double kPressureExponent = 0.190284;
constexpr double kAltitudeScale_ft = 145366.45;
constexpr double kFootToMetre = 0.3048;

constexpr double kMaxRate_hz = 10000.0;
constexpr double kMaxDuration_s = 24.0 * 3600.0;
constexpr double kMaxJitterFraction = 0.1;
/// Step for the numerical derivatives of the trajectory: small enough that
/// the O(h^2) truncation is far below 1e-4 rad/s and 1e-4 m/s^2, large
/// enough that double rounding (~1e-16 * 100 m / h^2) stays negligible.
constexpr double kDiffStep_s = 1e-4;
constexpr char kLicence[] = "MIT (kinema project; simulated data)";

}  // namespace

// -------------------------------------------------------------- public ----

SensorErrors SensorErrors::none() {
  SensorErrors e;
  e.accel_noise_mps2 = e.accel_bias_mps2 = e.accel_scale_error = e.accel_misalignment_deg = 0.0;
  e.gyro_noise_rps = e.gyro_bias_rps = e.gyro_bias_walk_rps_per_sqrt_s = 0.0;
  e.gyro_scale_error = e.gyro_misalignment_deg = 0.0;
  e.mag_hard_iron_ut = e.mag_noise_ut = 0.0;
  e.baro_noise_hpa = e.baro_quantum_hpa = e.baro_drift_hpa_per_sqrt_s = 0.0;
  e.time_jitter_fraction = 0.0;
  return e;
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  for (const ScenarioEntry& e : scenario_table()) names.emplace_back(e.name);
  return names;
}

bool scenario_info(const std::string& name, ScenarioInfo* info) {
  const ScenarioEntry* e = find_scenario(name);
  if (!e) return false;
  if (info) *info = e->make(0.0).info;
  return true;
}

double standard_pressure_hpa(double altitude_m) {
  const double h_ft = altitude_m / kFootToMetre;
  return kSeaLevelPressure_hpa * std::pow(1.0 - h_ft / kAltitudeScale_ft, 1.0 / kPressureExponent);
}

double standard_altitude_m(double pressure_hpa) {
  const double h_ft =
      (1.0 - std::pow(pressure_hpa / kSeaLevelPressure_hpa, kPressureExponent)) * kAltitudeScale_ft;
  return h_ft * kFootToMetre;
}

struct MotionSimulator::Impl {
  SimSettings settings;
  SensorErrors errors;
  Scenario scenario;
  double duration_s = 0.0;
  ErrorConstants constants;
  D3 gravity_up, field_world_ut;
  std::vector<int64_t> imu_t_us, baro_t_us;
  std::vector<const char*> imu_event;  ///< event name per IMU sample, or nullptr
  uint64_t steps = 0;
  std::size_t imu_i = 0, baro_i = 0;
  uint64_t rows = 0;
  int64_t last_imu_us = 0;
  D3 gyro_bias_rps;
  double baro_drift_hpa = 0.0;
  int64_t last_baro_us = 0;
  Rng accel_rng{0, kStreamAccel}, gyro_rng{0, kStreamGyro}, mag_rng{0, kStreamMag},
      baro_rng{0, kStreamBaro};
  bool ready = false;

  const Segment* segment_at(double t_s) const {
    for (const Segment& s : scenario.segments)
      if (t_s >= s.t0_s && t_s < s.t1_s) return &s;
    return nullptr;
  }

  void fill(int64_t t_us, bool imu, bool baro, SimFrame& f) {
    const double t = static_cast<double>(t_us) / kUsPerS;
    const double h = kDiffStep_s;
    const Pose before = scenario.pose(t - h), now = scenario.pose(t), after = scenario.pose(t + h);
    // Body rate: the rotation from q(t-h) to q(t+h) in the device frame over
    // 2h (exact for a constant rate, O(h^2) otherwise).
    const D3 gyro_true = (before.q.conjugate() * after.q).rotation_vector() * (1.0 / (2.0 * h));
    const D3 vel = (after.p - before.p) * (1.0 / (2.0 * h));
    const D3 acc = (after.p - now.p * 2.0 + before.p) * (1.0 / (h * h));

    f = SimFrame{};
    f.imu = imu;
    f.baro = baro;
    f.true_position_m = now.p.to_float();
    f.true_velocity_mps = vel.to_float();
    f.true_accel_mps2 = acc.to_float();
    f.true_gyro_rps = gyro_true.to_float();
    f.true_altitude_m = settings.earth.ground_altitude_m + now.p.z;
    f.true_pressure_hpa = standard_pressure_hpa(f.true_altitude_m);

    log::LogRow& r = f.row;
    r.line = ++rows;
    r.t_us = t_us;
    r.t_s = t;
    const Segment* seg = segment_at(t);
    r.label = seg ? seg->label : kRestLabel;
    r.true_moving = seg && seg->moving ? 1 : 0;

    if (imu) {
      const double dt_s = static_cast<double>(t_us - last_imu_us) / kUsPerS;
      last_imu_us = t_us;
      gyro_bias_rps = gyro_bias_rps + gyro_rng.normal3() *
                                          (errors.gyro_bias_walk_rps_per_sqrt_s * std::sqrt(dt_s));
      const D3 specific_force = now.q.rotate_inverse(acc + gravity_up);
      const D3 accel = constants.accel_axes * specific_force + constants.accel_bias_mps2 +
                       accel_rng.normal3() * errors.accel_noise_mps2;
      const D3 gyro = constants.gyro_axes * gyro_true + gyro_bias_rps +
                      gyro_rng.normal3() * errors.gyro_noise_rps;
      r.has_accel = r.has_gyro = r.has_truth = true;
      r.accel_mps2 = accel.to_float();
      r.gyro_rps = gyro.to_float();
      r.true_q = now.q.to_float();
      if (settings.mag) {
        const D3 mag = now.q.rotate_inverse(field_world_ut) + constants.mag_offset_ut +
                       mag_rng.normal3() * errors.mag_noise_ut;
        r.has_mag = true;
        r.mag_ut = mag.to_float();
      }
      const char* ev = imu_event[imu_i - 1];
      if (ev) r.event = ev;
    }
    if (baro) {
      const double dt_s = static_cast<double>(t_us - last_baro_us) / kUsPerS;
      last_baro_us = t_us;
      baro_drift_hpa += errors.baro_drift_hpa_per_sqrt_s * std::sqrt(dt_s) * baro_rng.normal();
      double p = f.true_pressure_hpa + baro_drift_hpa + errors.baro_noise_hpa * baro_rng.normal() +
                 errors.baro_trend_hpa_per_h * static_cast<double>(t_us) / (kUsPerS * kSecondsPerHour) +
                 pulse_offset_hpa(settings.pressure_pulses, t);
      if (errors.baro_quantum_hpa > 0.0)
        p = std::round(p / errors.baro_quantum_hpa) * errors.baro_quantum_hpa;
      r.has_pressure = true;
      r.pressure_hpa = p;
    }
  }
};

MotionSimulator::MotionSimulator() : impl_(std::make_unique<Impl>()) {}
MotionSimulator::~MotionSimulator() = default;

bool MotionSimulator::init(const std::string& name, const SimSettings& settings,
                           std::string* error) {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  impl_ = std::make_unique<Impl>();
  const ScenarioEntry* entry = find_scenario(name);
  if (!entry) return fail("unknown scenario '" + name + "'");
  if (!(settings.imu_rate_hz > 0.0 && settings.imu_rate_hz <= kMaxRate_hz))
    return fail("IMU rate must be in (0, " + format_number(kMaxRate_hz) + "] Hz");
  if (!(settings.baro_rate_hz >= 0.0 && settings.baro_rate_hz <= kMaxRate_hz))
    return fail("barometer rate must be in [0, " + format_number(kMaxRate_hz) + "] Hz");
  if (!(settings.duration_s >= 0.0 && settings.duration_s <= kMaxDuration_s))
    return fail("duration must be in [0, " + format_number(kMaxDuration_s) + "] s");
  for (const PressurePulse& pulse : settings.pressure_pulses) {
    if (!(pulse.duration_s > 0.0) || !std::isfinite(pulse.t_s) || !std::isfinite(pulse.amplitude_hpa))
      return fail("a pressure pulse needs a finite start and amplitude and a positive duration");
  }
  const SensorErrors errors = settings.ideal ? SensorErrors::none() : settings.errors;
  if (!(errors.time_jitter_fraction >= 0.0 && errors.time_jitter_fraction <= kMaxJitterFraction))
    return fail("time jitter must be in [0, " + format_number(kMaxJitterFraction) + "] periods");

  Impl& m = *impl_;
  m.settings = settings;
  m.errors = errors;
  // 0: the scenario's own length; a cut start is made up after the cut
  m.scenario = entry->make(settings.duration_s > 0.0 ? settings.duration_s + settings.start_s : 0.0);
  if (!(settings.start_s >= 0.0 && settings.start_s < m.scenario.info.duration_s))
    return fail("start must be in [0, " + format_number(m.scenario.info.duration_s) + ") s");
  cut_start(m.scenario, settings.start_s);
  m.duration_s = settings.duration_s > 0.0 ? settings.duration_s : m.scenario.info.duration_s;
  m.constants = draw_constants(errors, settings.seed);
  m.gyro_bias_rps = m.constants.gyro_bias_rps;
  m.gravity_up = kUp * settings.earth.gravity_mps2;
  const double dip = settings.earth.mag_dip_deg * kDegToRad;
  m.field_world_ut = D3{0.0, std::cos(dip), -std::sin(dip)} * settings.earth.mag_field_ut;
  m.imu_t_us = sample_times_us(settings.imu_rate_hz, m.duration_s, errors.time_jitter_fraction,
                               Rng(settings.seed, kStreamImuJitter));
  m.baro_t_us = sample_times_us(settings.baro_rate_hz, m.duration_s, errors.time_jitter_fraction,
                                Rng(settings.seed, kStreamBaroJitter));
  // Each event goes on the first IMU row at or after its instant.
  m.imu_event.assign(m.imu_t_us.size(), nullptr);
  for (const EventSpec& ev : m.scenario.events) {
    const int64_t ev_us = std::llround(ev.t_s * kUsPerS);
    const auto it = std::lower_bound(m.imu_t_us.begin(), m.imu_t_us.end(), ev_us);
    if (it == m.imu_t_us.end()) continue;
    const char*& slot = m.imu_event[static_cast<std::size_t>(it - m.imu_t_us.begin())];
    if (slot) continue;  // two events within one IMU period: only the first is kept
    slot = ev.name;
    if (std::string(ev.name) == kStepEvent) ++m.steps;
  }
  m.accel_rng = Rng(settings.seed, kStreamAccel);
  m.gyro_rng = Rng(settings.seed, kStreamGyro);
  m.mag_rng = Rng(settings.seed, kStreamMag);
  m.baro_rng = Rng(settings.seed, kStreamBaro);
  m.ready = true;
  return true;
}

bool MotionSimulator::next(SimFrame& frame) {
  Impl& m = *impl_;
  if (!m.ready) return false;
  const bool imu_left = m.imu_i < m.imu_t_us.size();
  const bool baro_left = m.baro_i < m.baro_t_us.size();
  if (!imu_left && !baro_left) return false;
  const int64_t t_imu = imu_left ? m.imu_t_us[m.imu_i] : INT64_MAX;
  const int64_t t_baro = baro_left ? m.baro_t_us[m.baro_i] : INT64_MAX;
  const int64_t t_us = std::min(t_imu, t_baro);
  const bool imu = t_imu == t_us, baro = t_baro == t_us;
  if (imu) ++m.imu_i;
  if (baro) ++m.baro_i;
  m.fill(t_us, imu, baro, frame);
  return true;
}

log::LogColumns MotionSimulator::columns() const {
  log::LogColumns c;
  c.accel = c.gyro = true;
  c.mag = impl_->settings.mag;
  c.pressure = impl_->settings.baro_rate_hz > 0.0;
  c.truth = c.moving = c.label = c.event = true;
  return c;
}

std::vector<std::pair<std::string, std::string>> MotionSimulator::metadata() const {
  const Impl& m = *impl_;
  std::vector<std::pair<std::string, std::string>> md = {
      {"dataset", "kinema-sim"},
      {"trial", m.scenario.info.name},
      {"subject", "sim"},
      {"device", "phone"},
      {"position", m.scenario.info.position},
      {"rate_hz", format_number(m.settings.imu_rate_hz)},
      {"baro_rate_hz", format_number(m.settings.baro_rate_hz)},
      {"seed", std::to_string(m.settings.seed)},
      {"sensor_errors", m.settings.ideal ? "ideal" : "default"},
      {"duration_s", format_number(m.duration_s)},
  };
  const bool has_steps = std::any_of(m.scenario.events.begin(), m.scenario.events.end(),
                                     [](const EventSpec& e) { return std::string(e.name) == kStepEvent; });
  if (has_steps) md.emplace_back("true_steps", std::to_string(m.steps));
  md.emplace_back("licence", kLicence);
  return md;
}

uint64_t MotionSimulator::true_steps() const { return impl_->steps; }
double MotionSimulator::duration_s() const { return impl_->duration_s; }
const ScenarioInfo& MotionSimulator::info() const { return impl_->scenario.info; }

bool simulate(const std::string& scenario, const SimSettings& settings,
              const std::function<void(const SimFrame&)>& sink, std::string* error) {
  MotionSimulator sim;
  if (!sim.init(scenario, settings, error)) return false;
  SimFrame frame;
  while (sim.next(frame)) sink(frame);
  return true;
}

bool write_log(const std::string& scenario, const SimSettings& settings, const std::string& path,
               std::string* error) {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  MotionSimulator sim;
  if (!sim.init(scenario, settings, error)) return false;
  log::LabelledLogWriter writer;
  if (!writer.open(path, sim.columns(), sim.metadata())) return fail(writer.error());
  SimFrame frame;
  while (sim.next(frame))
    if (!writer.write(frame.row)) return fail(writer.error());
  if (!writer.close()) return fail(writer.error());
  return true;
}

}  // namespace kinema::sim
