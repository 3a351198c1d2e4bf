#include "drivers/source/device_list.hpp"

#include <dirent.h>

#include <algorithm>
#include <exception>

#include "drivers/bmp280/bmp280.hpp"
#include "drivers/bmp280/bmp280_registers.hpp"
#include "drivers/bmp388/bmp388.hpp"
#include "drivers/bmp388/bmp388_registers.hpp"
#include "drivers/gpio/gpiod_data_ready.hpp"
#include "drivers/icm20948/icm20948.hpp"
#include "drivers/icm20948/icm20948_registers.hpp"
#include "drivers/iio/iio_device.hpp"
#include "drivers/mpu6050/mpu6050.hpp"
#include "drivers/mpu6050/mpu6050_registers.hpp"
#include "drivers/mpu9250/mpu9250_registers.hpp"

namespace kinema::source {

namespace {

std::vector<std::string> entries_with_prefix(const std::string& dir, const std::string& prefix) {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.compare(0, prefix.size(), prefix) == 0) out.push_back(n);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

std::string hex(int v) {
  static const char* kDigits = "0123456789abcdef";
  return std::string("0x") + kDigits[(v >> 4) & 0xF] + kDigits[v & 0xF];
}

void probe_bus(const std::string& path, std::vector<FoundDevice>& out, std::vector<std::string>& notes) {
  i2c::LinuxI2cBus bus;
  std::string error;
  if (!bus.open(path, error)) {
    notes.push_back(error);
    return;
  }
  for (const uint8_t a : {mpu6050::kAddressAd0Low, mpu6050::kAddressAd0High}) {
    const int id = mpu6050::Mpu6050::who_am_i(bus, a);
    std::string chip;
    if (id == mpu6050::kWhoAmIValue) chip = "MPU-6050";
    if (id == mpu9250::kWhoAmIValue) chip = "MPU-9250";
    if (id == mpu9250::kWhoAmIValue9255) chip = "MPU-9255";
    if (chip.empty() && icm20948::Icm20948::who_am_i(bus, a) == icm20948::kWhoAmIValue) chip = "ICM-20948";
    if (!chip.empty()) out.push_back({"i2c:" + path + ":" + hex(a), "imu", chip});
  }
  for (const uint8_t a : {bmp280::kAddressSdoLow, bmp280::kAddressSdoHigh}) {
    const int id = bmp280::Bmp280::chip_id(bus, a);
    std::string chip;
    if (id == bmp280::kChipIdBmp280) chip = "BMP280";
    if (id == bmp280::kChipIdBme280) chip = "BME280";
    if (chip.empty()) {
      const int id3 = bmp388::Bmp388::chip_id(bus, a);
      if (id3 == bmp388::kChipIdBmp388) chip = "BMP388";
      if (id3 == bmp388::kChipIdBmp390) chip = "BMP390";
    }
    if (!chip.empty()) out.push_back({"i2c:" + path + ":" + hex(a), "baro", chip});
  }
}

}  // namespace

std::vector<FoundDevice> list_available_devices(const ListOptions& options, std::vector<std::string>& notes) {
  std::vector<FoundDevice> out;
  try {
    const std::vector<iio::DeviceInfo> iio_devices = iio::list_devices(options.iio_sysfs_root);
    if (iio_devices.empty()) notes.push_back("no IIO devices under " + options.iio_sysfs_root);
    for (const iio::DeviceInfo& d : iio_devices) {
      std::string kinds;
      if (d.has_accel) kinds += " accel";
      if (d.has_gyro) kinds += " gyro";
      if (d.has_magn) kinds += " magn";
      if (d.has_pressure) kinds += " pressure";
      const std::string role = d.has_accel ? "imu" : d.has_pressure ? "baro" : "other";
      out.push_back({"iio:" + std::to_string(d.index), role,
                     d.name + ":" + (kinds.empty() ? std::string(" (no known channels)") : kinds) +
                         (d.has_buffer ? ", buffer" : ", no buffer (polled)")});
    }
    const std::vector<std::string> buses = entries_with_prefix(options.dev_root, "i2c-");
    if (buses.empty()) notes.push_back("no I2C buses (" + options.dev_root + "/i2c-*; modprobe i2c-dev?)");
    for (const std::string& b : buses) {
      const std::string path = options.dev_root + "/" + b;
      if (options.probe_i2c) {
        probe_bus(path, out, notes);
      } else {
        out.push_back({"i2c:" + path + ":0xADDR", "bus", "not probed"});
      }
    }
    const std::vector<std::string> chips = entries_with_prefix(options.dev_root, "gpiochip");
    if (chips.empty()) notes.push_back("no GPIO chips (" + options.dev_root + "/gpiochip*)");
    std::string gpio_error;
    const std::vector<std::string> described = chips.empty() ? std::vector<std::string>{}
                                                             : gpio::list_gpio_chips(gpio_error);
    if (!gpio_error.empty()) notes.push_back("libgpiod: " + gpio_error);
    for (const std::string& c : chips) {
      std::string desc = "GPIO chip";
      for (const std::string& d : described) {
        if (d.compare(0, c.size() + 1, c + " ") == 0) desc = d.substr(c.size() + 1);
      }
      out.push_back({c + ":LINE", "drdy", desc});
    }
  } catch (const std::exception& e) {
    notes.push_back(e.what());
  }
  return out;
}

}  // namespace kinema::source
