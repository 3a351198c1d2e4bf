// kinema — pressure altitude from a barometer reading.
//
// Seed document, sensor overview "Pressure Sensor": h_alt = (1 - (p / p_0)^0.190284) * 145366.45
// feet, the NOAA/NWS pressure-altitude formula of the International Standard
// Atmosphere troposphere. The seed prints p_0 = 1013.2 in the formula but
// names 1013.25 hPa as standard sea-level pressure; 1013.25 hPa is the ISA
// value (with 1013.2 the altitude at exactly 1013.25 hPa would be -1.4 ft), so
// kinema uses it as the default and makes the reference settable (QNH, a local
// calibration, or a pressure recorded at a known height).
//
// Header-only; float, no heap, no exceptions.
#pragma once

#include <cmath>
#include <limits>

namespace kinema {

/// ISA standard sea-level pressure, hPa.
constexpr float kStandardSeaLevelPressure_hpa = 1013.25f;
/// Exponent of the pressure ratio in the seed's formula (approximately
/// R * L / (g * M) of the ISA troposphere, 0.19026).
constexpr float kBarometricExponent = 0.190284f;
/// Scale of the seed's formula, feet (approximately T_0 / L of the ISA
/// troposphere, 44.3 km).
constexpr float kBarometricScale_ft = 145366.45f;
/// International foot, exactly.
constexpr float kMetresPerFoot = 0.3048f;

struct AltitudeSettings {
  /// Pressure at which the altitude is zero, hPa. Default: ISA sea level, so
  /// the result is the standard "pressure altitude"; set it to the local QNH
  /// (or to a reading taken at a known point) for altitude above that datum.
  /// Positive and finite: a QNH (870-1085 hPa on record) or any reading the
  /// pipeline takes (PipelineStreamSettings::min_pressure_hpa ..
  /// max_pressure_hpa, 100-1200); the pipeline keeps the default for any
  /// other value, where every altitude would be NaN.
  float reference_pressure_hpa = kStandardSeaLevelPressure_hpa;
};

/// Altitude in feet above the level where the pressure is `reference_hpa`
/// (seed's barometric formula, computed as -expm1(e * log(p / p_0)) so that the
/// small difference 1 - (p/p_0)^e keeps full float precision near the
/// reference). Returns NaN if either pressure is not positive (or is NaN):
/// the formula has no meaning there and a silent 0 would look like a valid
/// altitude.
inline float pressure_altitude_ft(float pressure_hpa,
                                  float reference_hpa = kStandardSeaLevelPressure_hpa) {
  if (!(pressure_hpa > 0.0f) || !(reference_hpa > 0.0f)) {
    return std::numeric_limits<float>::quiet_NaN();
  }
  const float log_ratio = std::log(pressure_hpa / reference_hpa);
  return -std::expm1(kBarometricExponent * log_ratio) * kBarometricScale_ft;
}

inline float pressure_altitude_ft(float pressure_hpa, const AltitudeSettings& settings) {
  return pressure_altitude_ft(pressure_hpa, settings.reference_pressure_hpa);
}

/// pressure_altitude_ft() in metres.
inline float pressure_altitude_m(float pressure_hpa,
                                 float reference_hpa = kStandardSeaLevelPressure_hpa) {
  return pressure_altitude_ft(pressure_hpa, reference_hpa) * kMetresPerFoot;
}

inline float pressure_altitude_m(float pressure_hpa, const AltitudeSettings& settings) {
  return pressure_altitude_m(pressure_hpa, settings.reference_pressure_hpa);
}

}  // namespace kinema
