// kinema — sensors on this machine as one SampleSource: an IMU stream (IIO
// buffer or register chip, paced by a data-ready line or polled) and an
// optional barometer stream, interleaved in time order, each with its own
// retry and back-off. Time base: CLOCK_MONOTONIC minus the moment the source
// started, so the first sample is near t = 0.
//
// open_device_source() builds one from the command-line specs:
//   iio:N | iio:NAME [,rate=HZ] [,trigger=NAME]
//   i2c:/dev/i2c-1:0x68 [,chip=mpu6050|mpu9250|icm20948|bmp280|bmp388]
//                       [,rate=HZ] [,accel_g=G] [,gyro_dps=DPS] [,bw=HZ] [,mag=0]
//   drdy: gpiochip0:17 (chip name, path or label, and line offset)
#pragma once
#include <atomic>
#include <deque>
#include <memory>
#include <string>

#include "drivers/source/clock.hpp"
#include "drivers/source/device_stream.hpp"
#include "drivers/source/sample_source.hpp"

namespace kinema::source {

class DeviceSource final : public SampleSource {
 public:
  /// `baro` may be null. The clock must outlive the source unless owned.
  DeviceSource(std::unique_ptr<DeviceStream> imu, std::unique_ptr<DeviceStream> baro, Clock& clock,
               std::unique_ptr<Clock> owned_clock = nullptr);
  ~DeviceSource() override;
  /// Opens both streams once (fails fast: a device that is not there is an
  /// error now, not a retry loop) and fixes the time origin.
  bool start(std::string& error);

  bool next(SourceItem& item) override;
  void request_stop() override { stop_.store(true); }
  std::string name() const override;
  std::string error() const override { return error_; }
  float imu_rate_hz() const override { return imu_->rate_hz(); }
  bool has_mag() const override { return imu_->has_mag(); }
  const SourceStats& stats() const override { return stats_; }

  DeviceStream& imu_stream() { return *imu_; }
  DeviceStream* baro_stream() { return baro_.get(); }

  /// Longest single wait inside next(), so that a stop request is seen, us.
  static constexpr int64_t kMaxWaitUs = 100000;

 private:
  std::unique_ptr<Clock> owned_clock_;
  Clock& clock_;
  std::unique_ptr<DeviceStream> imu_;
  std::unique_ptr<DeviceStream> baro_;
  std::deque<SourceItem> pending_;
  SourceStats stats_;
  std::string error_;
  std::atomic<bool> stop_{false};
  bool baro_gave_up_reported_ = false;
};

/// What the command line says.
struct DeviceSpec {
  std::string imu;   ///< --device
  std::string baro;  ///< --baro (empty: none)
  std::string drdy;  ///< --drdy (empty: poll)
  std::string iio_sysfs_root = "/sys/bus/iio/devices";
  std::string iio_dev_root = "/dev";
  StreamSettings stream;
};

struct DeviceOpenResult {
  std::unique_ptr<SampleSource> source;  ///< null on failure
  std::string error;
  bool bad_spec = false;  ///< the spec itself is malformed (a usage error)
};

/// Parses the specs, identifies the chips, opens everything once. For the
/// CLI (`kinema events --device`, `kinema pedometer --device`).
DeviceOpenResult open_device_source(const DeviceSpec& spec);

}  // namespace kinema::source
