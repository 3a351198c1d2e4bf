// kinema — the FIFO read shared by the InvenSense parts (MPU-6050, MPU-9250,
// ICM-20948): read the byte count, check it, read whole frames in bursts,
// decode. A frame is accelerometer x,y,z then gyroscope x,y,z, each a
// big-endian two's-complement int16 (the order of the sensor data registers:
// MPU-6000/6050 Register Map RM-MPU-6000A-00 rev 4.2 §4.6 "FIFO_EN": the FIFO
// is written in ascending register order; the same holds for the MPU-9250
// (RM-MPU-9250A-00 rev 1.6, register 35) and the ICM-20948 (DS-000189 rev 1.3,
// FIFO_EN_2, bank 0 register 0x67)).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/source/chip.hpp"

namespace kinema::invensense {

/// Bytes of one FIFO frame: 3 accelerometer + 3 gyroscope int16.
inline constexpr size_t kFrameBytes = 12;
/// Largest single read, bytes: every Linux I2C adapter accepts 255 in one
/// message; a burst is the whole number of frames that fits.
inline constexpr size_t kMaxMessageBytes = 255;
/// Bursts of at least this many frames are checked for a FIFO that does not drain.
inline constexpr size_t kStuckCheckFrames = 2;
inline constexpr double kStandardGravityMps2 = 9.80665;
inline constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

struct FifoRegisters {
  uint8_t count_high;         ///< FIFO_COUNTH (FIFO_COUNTL follows it)
  uint8_t count_high_mask;    ///< bits of FIFO_COUNTH that belong to the count
  uint8_t read_write;         ///< FIFO_R_W
  uint16_t capacity_bytes;    ///< FIFO size
  /// External-sensor bytes after the accelerometer and gyroscope in each frame
  /// (EXT_SLV_SENS_DATA of an I2C-master slave written to the FIFO: they come
  /// last, the FIFO being filled in register order). Default 0.
  size_t ext_bytes = 0;
};

/// Conversion of raw counts to SI units.
struct FifoScale {
  float accel_mps2_per_lsb;
  float gyro_rps_per_lsb;
};

/// Sensitivity from a range: counts per g (or per deg/s) at full scale
/// `range` for a signed 16-bit output, 32768 / range.
inline FifoScale scale_for(double accel_range_g, double gyro_range_dps) {
  constexpr double kFullScaleCounts = 32768.0;
  return {static_cast<float>(accel_range_g * kStandardGravityMps2 / kFullScaleCounts),
          static_cast<float>(gyro_range_dps * kRadPerDeg / kFullScaleCounts)};
}

/// Index of the smallest entry of `ranges` (ascending) at least `want`, or the last.
size_t pick_range(const float* ranges, size_t n, float want);
/// Index of the widest bandwidth in `bandwidths_hz` not above `target_hz`,
/// searched among [first, last]; the narrowest one when none fits.
size_t pick_bandwidth(const float* bandwidths_hz, size_t first, size_t last, float target_hz);

/// Reads all complete frames. Returns kOverflow when the count shows a full
/// FIFO, kBadData when the count is not a whole number of frames or does not
/// drop after a burst of two frames or more (a stuck FIFO), kIoError
/// on a bus error; the caller resets the FIFO on anything but kOk. The
/// external bytes of every frame appended to `out` go, concatenated, to
/// `ext_out` (cleared first) when regs.ext_bytes > 0.
source::ChipStatus read_frames(i2c::RegisterDevice& dev, const FifoRegisters& regs,
                               const FifoScale& scale, std::vector<ImuSample>& out,
                               std::string& error, std::vector<uint8_t>* ext_out = nullptr);

}  // namespace kinema::invensense
