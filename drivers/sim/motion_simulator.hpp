// kinema — motion simulator: scripted phone motions turned into labelled logs.
//
// A scenario is a kinematic trajectory (attitude q(t), device -> ENU, and
// position p(t) in ENU metres) plus its labels, events and metadata. From the
// trajectory the simulator derives what ideal sensors would read
//   gyro  = body angular rate (central difference of q on a 0.1 ms step),
//   accel = R^T (p'' + g_up)   (reaction to gravity: +g on z lying flat),
//   mag   = R^T B_world,
//   p     = standard-atmosphere pressure at the device's altitude,
// and then passes them through a seeded sensor-error model (noise, biases and
// their drift, scale factors, misalignment, hard iron, baro drift and
// quantisation, sample-time jitter). `SimSettings::ideal` turns every error
// off so that tests can compare against exact truth.
//
// Output rows are those of the labelled-log format (../shared/data/README.md):
// one row per IMU sample (accel, gyro, mag, truth), plus a pressure-only row
// wherever a barometer sample falls between IMU samples (a barometer sample at
// the same microsecond as an IMU sample shares its row). Times are strictly
// increasing. Deterministic: the same scenario and settings give the same
// rows, run after run; the random draws are portable (own normal generator
// over the fully specified std::mt19937_64), so only last-bit differences of
// another platform's libm can change the output.
//
// Host side (drivers/): uses the standard library freely; nothing throws out.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "drivers/log/labelled_log.hpp"
#include "engine/quaternion.hpp"
#include "engine/vec3.hpp"

namespace kinema::sim {

/// The Earth as the sensors see it, in the world frame East-North-Up.
struct EarthModel {
  /// Standard gravity, m/s^2, pointing down (accelerometers read it as +up).
  /// Default 9.80665 (CGPM 1901 conventional value).
  double gravity_mps2 = 9.80665;
  /// Geomagnetic field strength, microtesla. Default 48 (mid-latitude Europe).
  double mag_field_ut = 48.0;
  /// Magnetic dip (inclination), degrees below the horizon, positive down
  /// (northern hemisphere). The field is (0, B cos dip, -B sin dip) in ENU:
  /// magnetic north taken as true north. Default 60.
  double mag_dip_deg = 60.0;
  /// Altitude of the scenario's floor (position z = 0), metres above mean sea
  /// level. Default 110.8 m, where the standard atmosphere gives ~1000.0 hPa.
  double ground_altitude_m = 110.8;
};

/// Sensor-error model. Every random constant (bias, scale, misalignment, hard
/// iron) is drawn once per run from the seed. Defaults are typical of a
/// consumer phone IMU of the last decade (orders of magnitude from data sheets
/// such as Bosch BMI160 / Invensense ICM-20600 and field experience).
struct SensorErrors {
  /// Accelerometer white noise, standard deviation per sample and axis, m/s^2.
  /// Default 0.02.
  double accel_noise_mps2 = 0.02;
  /// Accelerometer constant bias, standard deviation per axis, m/s^2.
  /// Default 0.02.
  double accel_bias_mps2 = 0.02;
  /// Accelerometer scale-factor error, standard deviation per axis, fraction
  /// (0.005 = 0.5 %). Default 0.005.
  double accel_scale_error = 0.005;
  /// Accelerometer axis misalignment, standard deviation of each off-diagonal
  /// element of the (non-orthogonal) axis matrix, degrees. Default 0.3.
  double accel_misalignment_deg = 0.3;

  /// Gyroscope white noise, standard deviation per sample and axis, rad/s.
  /// Default 0.002.
  double gyro_noise_rps = 0.002;
  /// Gyroscope constant bias: the initial bias vector has this magnitude and
  /// a random direction, rad/s. Default 0.01 (~0.6 deg/s).
  double gyro_bias_rps = 0.01;
  /// Gyroscope bias random walk (drift), rad/s per sqrt(second), per axis.
  /// Default 1e-4.
  double gyro_bias_walk_rps_per_sqrt_s = 1e-4;
  /// Gyroscope scale-factor error, standard deviation per axis, fraction.
  /// Default 0.005.
  double gyro_scale_error = 0.005;
  /// Gyroscope axis misalignment, standard deviation of each off-diagonal
  /// element, degrees. Default 0.3.
  double gyro_misalignment_deg = 0.3;

  /// Magnetometer hard-iron offset: magnitude of a random-direction constant
  /// vector added to every reading, microtesla. Default 5.
  double mag_hard_iron_ut = 5.0;
  /// Magnetometer white noise, standard deviation per sample and axis,
  /// microtesla. Default 0.3.
  double mag_noise_ut = 0.3;

  /// Barometer white noise, standard deviation per sample, hPa. Default 0.05
  /// (~0.4 m of altitude; phone barometers' RMS noise is of this order).
  double baro_noise_hpa = 0.05;
  /// Barometer output resolution: readings are rounded to a multiple of this,
  /// hPa; 0 = no rounding. Default 0.01.
  double baro_quantum_hpa = 0.01;
  /// Barometer drift (weather, temperature), random walk, hPa per sqrt(s).
  /// Default 0.002 (~0.015 hPa over a minute).
  double baro_drift_hpa_per_sqrt_s = 0.002;

  /// Barometer trend (weather: a front passing changes the pressure by about
  /// 1 hPa per hour), added linearly from t = 0, hPa per hour. Default 0.
  double baro_trend_hpa_per_h = 0.0;
  /// Sample-time jitter: standard deviation of each sample's time about its
  /// nominal instant, as a fraction of the sample period; clipped to 3 sigma.
  /// At most 0.1 (so that times stay strictly increasing). Default 0.02.
  double time_jitter_fraction = 0.02;

  /// All errors off: exact sensors at exact nominal times.
  static SensorErrors none();
};

/// A pressure transient the barometer sees without any change of altitude:
/// a door or a lift's doors closing, a gust through a window, a hand over
/// the port. A raised-cosine pulse of `amplitude_hpa` (peak, either sign)
/// lasting `duration_s` from `t_s` (run time, after any start cut).
struct PressurePulse {
  double t_s = 0.0;           ///< start, s
  double duration_s = 1.0;    ///< length, s (> 0)
  double amplitude_hpa = 0.3; ///< peak offset, hPa
};

/// Settings of one simulation run.
struct SimSettings {
  /// Seed of every random draw (error constants, noise, jitter). Default 1.
  uint64_t seed = 1;
  /// IMU (accel + gyro + mag) sampling rate, Hz, in (0, 10000]. Default 100.
  double imu_rate_hz = 100.0;
  /// Whether the magnetometer is simulated (mx, my, mz columns). Default true.
  bool mag = true;
  /// Barometer sampling rate, Hz, in [0, 10000]; 0 = no barometer (no `p`
  /// column). Default 25.
  double baro_rate_hz = 25.0;
  /// Length of the run, seconds; 0 = the scenario's own length. A longer run
  /// holds the scenario's final pose (at rest), a shorter one cuts it.
  /// Default 0.
  double duration_s = 0.0;
  /// The run starts this far into the scenario, s, in [0, the scenario's
  /// length): a clip that begins mid-move (a lift already riding, a climb
  /// under way). Times, labels and events are shifted so that the run still
  /// starts at t = 0; `duration_s` counts from the cut. Default 0.
  double start_s = 0.0;
  /// Pressure transients added to every barometer reading (not to the
  /// truth). Default none.
  std::vector<PressurePulse> pressure_pulses;
  /// Exact sensors: `errors` is ignored and SensorErrors::none() used.
  /// Default false.
  bool ideal = false;
  /// Sensor-error model used unless `ideal`.
  SensorErrors errors;
  /// Gravity, magnetic field and ground altitude.
  EarthModel earth;
};

/// What a scenario is, for --help and for the log's metadata.
struct ScenarioInfo {
  std::string name;         ///< CLI name, e.g. "walk_pocket"
  std::string position;     ///< where the device is carried: table, hand, front_pocket
  std::string description;  ///< exact motion profile, one paragraph
  double duration_s = 0.0;  ///< the scenario's own length, seconds
};

/// One output row with the truth that goes with it.
struct SimFrame {
  /// The row as it goes into the labelled log. Its `label` and `event` views
  /// point to static strings and stay valid for the life of the program;
  /// `t_text` is empty and `line` is the 1-based row number.
  log::LogRow row;
  bool imu = false;   ///< the row carries an IMU sample (accel, gyro, truth)
  bool baro = false;  ///< the row carries a barometer sample
  Vec3 true_position_m;       ///< device position, ENU, from the floor origin
  Vec3 true_velocity_mps;     ///< d/dt of true_position_m, ENU
  Vec3 true_accel_mps2;       ///< kinematic acceleration p'', ENU (no gravity)
  Vec3 true_gyro_rps;         ///< exact body angular rate, device frame
  double true_altitude_m = 0.0;     ///< ground_altitude_m + position z
  double true_pressure_hpa = 0.0;   ///< standard atmosphere at true_altitude_m
};

/// The scenario names, a CLI contract: still, rotate_x, rotate_y, rotate_z,
/// walk_pocket, shake, lift, stairs_up, stairs_down, lift_tall, lift_slow,
/// lift_medium, stairs_up_fast.
std::vector<std::string> scenario_names();
/// Description of a scenario; false when the name is unknown.
bool scenario_info(const std::string& name, ScenarioInfo* info);

/// Standard atmosphere (ICAO, as used by the U.S. NOAA/NWS pressure-altitude
/// formula h_ft = (1 - (p/1013.25)^0.190284) * 145366.45), inverted:
/// pressure in hPa at `altitude_m` metres above mean sea level.
double standard_pressure_hpa(double altitude_m);
/// The same formula forward: altitude in metres for `pressure_hpa`.
double standard_altitude_m(double pressure_hpa);

/// Streaming generator: init(), then next() until it returns false.
class MotionSimulator {
 public:
  MotionSimulator();
  ~MotionSimulator();
  MotionSimulator(const MotionSimulator&) = delete;
  MotionSimulator& operator=(const MotionSimulator&) = delete;

  /// Prepares a run. False with *error set (when error is not null) for an
  /// unknown scenario or settings out of range.
  bool init(const std::string& scenario, const SimSettings& settings, std::string* error);
  /// The next row in time order; false after the last one (or before init).
  bool next(SimFrame& frame);

  /// Columns of the log this run produces (mag and p as the settings say).
  log::LogColumns columns() const;
  /// Metadata for the log: dataset, trial, device, position, rate_hz,
  /// baro_rate_hz, seed, sensor_errors, duration_s, true_steps (scenarios
  /// with steps), licence. `format` is added by the writer.
  std::vector<std::pair<std::string, std::string>> metadata() const;
  /// Number of `step` events the run will emit.
  uint64_t true_steps() const;
  /// Length of the run, seconds.
  double duration_s() const;
  /// The scenario being run.
  const ScenarioInfo& info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs a whole scenario, calling `sink` for every row in order.
bool simulate(const std::string& scenario, const SimSettings& settings,
              const std::function<void(const SimFrame&)>& sink, std::string* error);

/// Runs a scenario into a labelled log at `path` ("-" = stdout, ".gz" =
/// gzip) with columns t, accel, gyro, [mag], [p], true_q*, true_moving,
/// label, event. False with *error set on bad settings or a write failure.
bool write_log(const std::string& scenario, const SimSettings& settings,
               const std::string& path, std::string* error);

}  // namespace kinema::sim
