// kinema — IIO devices as streams: an IMU or a barometer through the buffer
// (scan elements enabled, sampling frequency and trigger set, packed scans
// read from /dev/iio:deviceN with poll(), timed by the timestamp channel),
// and a barometer without a buffer polled through sysfs (in_pressure_input,
// or _raw with _scale and _offset), as many pressure drivers have none.
//
// IIO units (Documentation/ABI/testing/sysfs-bus-iio): acceleration m/s^2,
// angular velocity rad/s, magnetic field gauss, pressure kPa, timestamp ns.
#pragma once
#include <string>
#include <vector>

#include "drivers/iio/iio_channel.hpp"
#include "drivers/iio/iio_device.hpp"
#include "drivers/source/chip.hpp"
#include "drivers/source/device_stream.hpp"

namespace kinema::iio {

struct IioOptions {
  std::string sysfs_root = kDefaultSysfsRoot;
  std::string dev_root = kDefaultDevRoot;
  /// Sampling frequency to set, Hz; 0 = leave the device's. Default 0.
  float rate_hz = 0.0f;
  /// Trigger to attach (trigger/current_trigger); empty = keep the current one,
  /// or when none is set, the device's own "<name>-dev<N>" trigger if listed.
  std::string trigger;
  /// buffer/length, scans. Default 128.
  int buffer_length = 128;
};

class IioBufferStream final : public source::DeviceStream {
 public:
  /// `which`: device index "0" or name "mpu6050"; `sensor`: kImu (accel,
  /// anglvel, magn channels) or kBaro (the pressure channel).
  IioBufferStream(std::string which, SensorId sensor, const IioOptions& options, source::Clock& clock,
                  const source::StreamSettings& settings);
  ~IioBufferStream() override;
  bool has_mag() const override { return has_mag_; }
  /// A barometer buffer is read on a schedule next to the IMU's blocking
  /// wait (its scans carry their own time stamps, so a late read costs only
  /// latency); an IMU buffer blocks in poll().
  int64_t next_due_us() const override;
  /// Bytes per scan of the current layout (tests).
  size_t scan_bytes() const { return scan_bytes_; }

 private:
  Outcome open_device() override;
  Outcome read_some(int64_t timeout_us) override;
  void close_device() override;
  Outcome setup_channels(const DeviceInfo& dev);
  void decode_scans();
  /// The time of scan `k` of `count` decoded now.
  int64_t scan_time_us(const uint8_t* scan, size_t k, size_t count, int64_t now, int64_t period_us);

  std::string which_;
  IioOptions options_;
  DeviceInfo dev_;
  std::vector<ScanChannel> channels_;
  int accel_[3] = {-1, -1, -1}, gyro_[3] = {-1, -1, -1}, magn_[3] = {-1, -1, -1};
  int timestamp_ = -1;
  int pressure_ = -1;
  int64_t next_read_us_ = 0;  ///< barometer: next scheduled read
  bool has_mag_ = false;
  bool ts_monotonic_ = false;
  bool ts_offset_known_ = false;
  int64_t ts_offset_us_ = 0;
  size_t scan_bytes_ = 0;
  int fd_ = -1;
  std::vector<uint8_t> pending_;
};

/// An IIO pressure channel read through sysfs, as a BaroChip for the polled stream.
class IioPressureChip final : public source::BaroChip {
 public:
  IioPressureChip(std::string which, std::string sysfs_root);
  const char* chip_name() const override { return "IIO pressure"; }
  bool init(float rate_hz, std::string& error) override;
  float rate_hz() const override { return rate_hz_; }
  source::ChipStatus read(float& pressure_hpa, std::string& error) override;

 private:
  std::string which_, root_, value_path_;
  bool raw_ = false;
  double scale_ = 1.0, offset_ = 0.0;
  float rate_hz_ = 0.0f;
};

}  // namespace kinema::iio
