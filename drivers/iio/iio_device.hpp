// kinema — Linux IIO devices in sysfs: discovery under a root directory
// (default /sys/bus/iio/devices, configurable so tests use a fake tree), and
// the small text-file reads and writes the IIO ABI is made of.
#pragma once
#include <string>
#include <vector>

namespace kinema::iio {

inline constexpr const char* kDefaultSysfsRoot = "/sys/bus/iio/devices";
inline constexpr const char* kDefaultDevRoot = "/dev";

struct DeviceInfo {
  int index = -1;           ///< N of iio:deviceN
  std::string name;         ///< the `name` attribute ("mpu6050", "bmp280")
  std::string sysfs_dir;    ///< <root>/iio:deviceN
  bool has_buffer = false;  ///< scan_elements/ and buffer/ present
  bool has_accel = false, has_gyro = false, has_magn = false, has_pressure = false;
  std::vector<std::string> scan_elements;  ///< channel names with an _en file
};

/// Every iio:deviceN under `root`, by index. Nothing throws; a missing root
/// gives an empty list.
std::vector<DeviceInfo> list_devices(const std::string& root);
/// The device "N" (index) or "NAME" (first device with that name); false
/// when there is none.
bool find_device(const std::string& root, const std::string& which, DeviceInfo& out);

/// Reads a whole small file; 0 or the errno of the failure.
int read_text(const std::string& path, std::string& out);
/// Writes `value` to a sysfs attribute (or a plain file); 0 or the errno.
int write_text(const std::string& path, const std::string& value);
/// read_text, trimmed of surrounding white space.
int read_trimmed(const std::string& path, std::string& out);
/// Reads a number; false when absent or not a number.
bool read_number(const std::string& path, double& out);
bool file_exists(const std::string& path);

}  // namespace kinema::iio
