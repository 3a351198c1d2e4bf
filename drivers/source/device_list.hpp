// kinema — what `kinema devices` lists: IIO devices (with their channel kinds
// and whether they have a buffer), I2C buses with the known chips found at
// the usual addresses, and GPIO chips for a data-ready line.
#pragma once
#include <string>
#include <vector>

namespace kinema::source {

struct FoundDevice {
  std::string spec;         ///< what to pass to --device / --baro / --drdy ("iio:0", "i2c:/dev/i2c-1:0x68")
  std::string role;         ///< "imu", "baro", "drdy"
  std::string description;  ///< "mpu6050: accel gyro, buffer" / "MPU-6050 (WHO_AM_I 0x68)"
};

struct ListOptions {
  std::string iio_sysfs_root = "/sys/bus/iio/devices";
  std::string dev_root = "/dev";  ///< where i2c-N and gpiochipN are looked for
  bool probe_i2c = true;          ///< read ID registers at 0x68, 0x69, 0x76, 0x77
};

/// Never throws; `notes` gets one line per thing that could not be looked at.
std::vector<FoundDevice> list_available_devices(const ListOptions& options, std::vector<std::string>& notes);

}  // namespace kinema::source
