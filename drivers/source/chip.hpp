// kinema — what a register-level chip driver offers the device streams: an
// IMU with a FIFO (MPU-6050, MPU-9250, ICM-20948) or a barometer read on a
// schedule (BMP280, BMP388, an IIO pressure channel). Samples come out in SI
// units in the device frame; the stream gives them their time stamps.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/source/sample_source.hpp"
#include "engine/samples.hpp"

namespace kinema::source {

/// Requested IMU configuration; each chip picks the nearest it can do and
/// reports the rate it got (rate_hz()).
struct ImuChipConfig {
  /// Output (FIFO) rate, Hz. Default 100 (the engine's fallback rate).
  float rate_hz = 100.0f;
  /// Accelerometer full scale, g; the smallest range at least this wide is
  /// chosen. Default 4 (walking peaks stay under 3 g).
  float accel_range_g = 4.0f;
  /// Gyroscope full scale, deg/s, chosen the same way. Default 1000 (a
  /// flicked wrist reaches several hundred deg/s).
  float gyro_range_dps = 1000.0f;
  /// Digital low-pass bandwidth, Hz; 0 = the widest one at or below half the
  /// rate (anti-aliasing). Default 0.
  float bandwidth_hz = 0.0f;
  /// Read the magnetometer when the chip has one (MPU-9250's AK8963). Default true.
  bool mag = true;
};

enum class ChipStatus : uint8_t {
  kOk,
  kOverflow,  ///< FIFO overflowed: it was reset, the data in it dropped
  kBadData,   ///< data that cannot be right (misaligned FIFO count); FIFO reset
  kNotReady,  ///< no new measurement yet (barometers)
  kIoError,   ///< the bus failed (the message says how)
  kLost,      ///< the device is gone (sysfs entry or device node removed)
};

/// A fault that did not stop the chip (its magnetometer stopped answering,
/// a magnetic overflow): the stream reports it as an ERROR issue and goes on.
struct ChipNotice {
  SourceError code;
  std::string message;
};

class ImuChip {
 public:
  virtual ~ImuChip() = default;
  virtual const char* chip_name() const = 0;
  /// Identifies (WHO_AM_I), resets, configures and starts the FIFO. False with
  /// `error` set; `identified` tells whether the chip answered as itself.
  virtual bool init(const ImuChipConfig& config, std::string& error) = 0;
  /// The output rate the chip was set to, Hz (after init).
  virtual float rate_hz() const = 0;
  virtual bool has_mag() const { return false; }
  /// Appends every complete sample in the FIFO, oldest first (t_us left 0).
  /// On kOverflow / kBadData nothing is appended and the FIFO is reset.
  virtual ChipStatus read_fifo(std::vector<ImuSample>& out, std::string& error) = 0;
  /// FIFO capacity in samples (for the length of a loss after an overflow).
  virtual size_t fifo_capacity_samples() const = 0;
  /// Moves the notices gathered since the last call (init included) to `out`.
  virtual void take_notices(std::vector<ChipNotice>& out) { (void)out; }
};

class BaroChip {
 public:
  virtual ~BaroChip() = default;
  virtual const char* chip_name() const = 0;
  /// Identifies, resets, configures for continuous measurement at about
  /// `rate_hz` (or the chip's nearest rate).
  virtual bool init(float rate_hz, std::string& error) = 0;
  virtual float rate_hz() const = 0;
  /// The latest compensated pressure, hPa.
  virtual ChipStatus read(float& pressure_hpa, std::string& error) = 0;
  /// Whether init set up a FIFO (BMP388): then read_fifo() is used, not read().
  virtual bool has_fifo() const { return false; }
  /// Appends every pressure measured since the last call, oldest first, one
  /// per output period (hPa). kOverflow: the FIFO filled up and stopped; what
  /// it held is appended (whole frames only), it was flushed, and what was
  /// measured while it was full is lost. kBadData: a frame that cannot be
  /// right; the frames before it are appended, the FIFO flushed.
  virtual ChipStatus read_fifo(std::vector<float>& pressures_hpa, std::string& error) {
    (void)pressures_hpa;
    error = std::string(chip_name()) + " has no FIFO";
    return ChipStatus::kIoError;
  }
  /// FIFO capacity in measurements (0 without a FIFO).
  virtual size_t fifo_capacity_samples() const { return 0; }
};

}  // namespace kinema::source
