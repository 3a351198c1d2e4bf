#include "drivers/source/device_source.hpp"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <map>

#include "drivers/bmp280/bmp280.hpp"
#include "drivers/bmp388/bmp388.hpp"
#include "drivers/bmp280/bmp280_registers.hpp"
#include "drivers/bmp388/bmp388_registers.hpp"
#include "drivers/gpio/gpiod_data_ready.hpp"
#include "drivers/icm20948/icm20948.hpp"
#include "drivers/icm20948/icm20948_registers.hpp"
#include "drivers/iio/iio_streams.hpp"
#include "drivers/mpu6050/mpu6050.hpp"
#include "drivers/mpu6050/mpu6050_registers.hpp"
#include "drivers/mpu9250/mpu9250.hpp"
#include "drivers/mpu9250/mpu9250_registers.hpp"
#include "drivers/source/register_streams.hpp"

namespace kinema::source {

DeviceSource::DeviceSource(std::unique_ptr<DeviceStream> imu, std::unique_ptr<DeviceStream> baro, Clock& clock,
                           std::unique_ptr<Clock> owned_clock)
    : owned_clock_(std::move(owned_clock)), clock_(clock), imu_(std::move(imu)), baro_(std::move(baro)) {}

DeviceSource::~DeviceSource() {
  // Streams close their devices before the clock they use goes.
  imu_.reset();
  baro_.reset();
}

std::string DeviceSource::name() const { return imu_->name() + (baro_ ? " + " + baro_->name() : ""); }

bool DeviceSource::start(std::string& error) {
  const int64_t origin = clock_.now_us();
  imu_->set_time_origin(origin);
  if (baro_) baro_->set_time_origin(origin);
  if (!imu_->start(error)) return false;
  if (baro_ && !baro_->start(error)) return false;
  return true;
}

bool DeviceSource::next(SourceItem& item) {
  try {
    while (pending_.empty()) {
      if (stop_.load()) return false;
      if (imu_->gave_up()) {
        error_ = imu_->name() + ": gave up after repeated failures";
        return false;
      }
      int64_t timeout = kMaxWaitUs;
      if (baro_ && !baro_->gave_up()) {
        const int64_t now = clock_.now_us();
        int64_t due = baro_->next_due_us();
        if (due <= now) {
          baro_->pump(0, pending_);
          due = baro_->next_due_us();
        }
        // The IMU's wait ends when the barometer is next due.
        if (due > now && due - now < timeout) timeout = due - now;
      }
      imu_->pump(timeout, pending_);
      // Each stream's items are in time order already; interleave them.
      std::stable_sort(pending_.begin(), pending_.end(),
                       [](const SourceItem& a, const SourceItem& b) { return a.t_us() < b.t_us(); });
    }
  } catch (const std::exception& e) {
    error_ = name() + ": " + e.what();
    return false;
  } catch (...) {
    error_ = name() + ": unknown error";
    return false;
  }
  item = std::move(pending_.front());
  pending_.pop_front();
  if (item.kind == SourceItem::Kind::kImu) ++stats_.imu_samples;
  if (item.kind == SourceItem::Kind::kBaro) ++stats_.baro_samples;
  if (item.kind == SourceItem::Kind::kIssue) ++stats_.issues;
  return true;
}

// --- specs -------------------------------------------------------------------

namespace {

struct ParsedSpec {
  std::string kind;                 ///< "iio" or "i2c"
  std::string target;               ///< iio: N or NAME; i2c: bus path
  uint8_t address = 0;              ///< i2c
  std::map<std::string, std::string> options;
};

bool parse_spec(const std::string& text, ParsedSpec& out, std::string& error) {
  std::string head = text;
  const size_t comma = text.find(',');
  if (comma != std::string::npos) {
    head = text.substr(0, comma);
    std::string rest = text.substr(comma + 1);
    while (!rest.empty()) {
      const size_t c = rest.find(',');
      const std::string kv = rest.substr(0, c);
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        error = "bad option '" + kv + "' in '" + text + "' (want KEY=VALUE)";
        return false;
      }
      out.options[kv.substr(0, eq)] = kv.substr(eq + 1);
      rest = c == std::string::npos ? "" : rest.substr(c + 1);
    }
  }
  if (head.compare(0, 4, "iio:") == 0 && head.size() > 4) {
    out.kind = "iio";
    out.target = head.substr(4);
    return true;
  }
  if (head.compare(0, 4, "i2c:") == 0) {
    const size_t colon = head.rfind(':');
    if (colon > 4) {
      char* end = nullptr;
      const long addr = std::strtol(head.c_str() + colon + 1, &end, 0);
      if (end != nullptr && *end == '\0' && addr > 0 && addr < 0x80) {
        out.kind = "i2c";
        out.target = head.substr(4, colon - 4);
        out.address = static_cast<uint8_t>(addr);
        return true;
      }
    }
  }
  error = "bad device '" + text + "' (want iio:N, iio:NAME or i2c:/dev/i2c-N:0xADDR)";
  return false;
}

/// A barometer with a buffer (a pressure scan element) is read buffered like
/// an IMU; one without is polled through sysfs.
std::unique_ptr<DeviceStream> open_iio_baro(const std::string& which, float rate_hz, const DeviceSpec& spec,
                                            Clock& clk) {
  iio::DeviceInfo dev;
  const bool found = iio::find_device(spec.iio_sysfs_root, which, dev);
  const bool buffered = found && dev.has_buffer &&
                        std::find(dev.scan_elements.begin(), dev.scan_elements.end(), "in_pressure") !=
                            dev.scan_elements.end();
  if (buffered) {
    iio::IioOptions o;
    o.sysfs_root = spec.iio_sysfs_root;
    o.dev_root = spec.iio_dev_root;
    o.rate_hz = rate_hz;
    return std::make_unique<iio::IioBufferStream>(which, SensorId::kBaro, o, clk, spec.stream);
  }
  return std::make_unique<PolledBaroStream>("iio:" + which, nullptr,
                                            std::make_unique<iio::IioPressureChip>(which, spec.iio_sysfs_root),
                                            rate_hz, clk, spec.stream);
}

bool option_number(const ParsedSpec& s, const std::string& key, float& out, std::string& error) {
  const auto it = s.options.find(key);
  if (it == s.options.end()) return true;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || v < 0) {
    error = "bad value for " + key + ": '" + it->second + "'";
    return false;
  }
  out = static_cast<float>(v);
  return true;
}

bool check_options(const ParsedSpec& s, const std::vector<std::string>& allowed, std::string& error) {
  for (const auto& kv : s.options) {
    if (std::find(allowed.begin(), allowed.end(), kv.first) == allowed.end()) {
      error = "unknown option '" + kv.first + "' for a " + s.kind + " device";
      return false;
    }
  }
  return true;
}

std::string imu_chip_for(i2c::I2cBus& bus, uint8_t address) {
  const int id = mpu6050::Mpu6050::who_am_i(bus, address);
  if (id == mpu6050::kWhoAmIValue) return "mpu6050";
  if (id == mpu9250::kWhoAmIValue || id == mpu9250::kWhoAmIValue9255) return "mpu9250";
  if (icm20948::Icm20948::who_am_i(bus, address) == icm20948::kWhoAmIValue) return "icm20948";
  return "";
}

std::string baro_chip_for(i2c::I2cBus& bus, uint8_t address) {
  const int id = bmp280::Bmp280::chip_id(bus, address);
  if (id == bmp280::kChipIdBmp280 || id == bmp280::kChipIdBme280) return "bmp280";
  const int id3 = bmp388::Bmp388::chip_id(bus, address);
  if (id3 == bmp388::kChipIdBmp388 || id3 == bmp388::kChipIdBmp390) return "bmp388";
  return "";
}

std::string hex_address(uint8_t a) {
  static const char* kDigits = "0123456789abcdef";
  return std::string("0x") + kDigits[a >> 4] + kDigits[a & 0xF];
}

}  // namespace

DeviceOpenResult open_device_source(const DeviceSpec& spec) {
  DeviceOpenResult r;
  try {
    auto clock = std::make_unique<SystemClock>();
    Clock& clk = *clock;
    ParsedSpec is;
    if (!parse_spec(spec.imu, is, r.error)) {
      r.bad_spec = true;
      return r;
    }
    std::unique_ptr<DeviceStream> imu, baro;
    if (is.kind == "iio") {
      iio::IioOptions o;
      o.sysfs_root = spec.iio_sysfs_root;
      o.dev_root = spec.iio_dev_root;
      if (!check_options(is, {"rate", "trigger"}, r.error) || !option_number(is, "rate", o.rate_hz, r.error)) {
        r.bad_spec = true;
        return r;
      }
      if (is.options.count("trigger")) o.trigger = is.options["trigger"];
      if (!spec.drdy.empty()) {
        r.error = "--drdy paces register drivers; an IIO device uses its own trigger";
        r.bad_spec = true;
        return r;
      }
      imu = std::make_unique<iio::IioBufferStream>(is.target, SensorId::kImu, o, clk, spec.stream);
    } else {
      ImuChipConfig cfg;
      if (!check_options(is, {"chip", "rate", "accel_g", "gyro_dps", "bw", "mag"}, r.error) ||
          !option_number(is, "rate", cfg.rate_hz, r.error) ||
          !option_number(is, "accel_g", cfg.accel_range_g, r.error) ||
          !option_number(is, "gyro_dps", cfg.gyro_range_dps, r.error) ||
          !option_number(is, "bw", cfg.bandwidth_hz, r.error)) {
        r.bad_spec = true;
        return r;
      }
      cfg.mag = !(is.options.count("mag") && is.options["mag"] == "0");
      std::unique_ptr<gpio::DataReady> drdy;
      if (!spec.drdy.empty()) {
        std::string chip;
        unsigned line = 0;
        if (!gpio::parse_line_spec(spec.drdy, chip, line)) {
          r.error = "bad --drdy '" + spec.drdy + "' (want gpiochipN:LINE)";
          r.bad_spec = true;
          return r;
        }
        drdy = std::make_unique<gpio::GpiodDataReady>(chip, line);
      }
      auto bus = std::make_unique<i2c::LinuxI2cBus>();
      if (!bus->open(is.target, r.error)) return r;
      std::string chip = is.options.count("chip") ? is.options["chip"] : imu_chip_for(*bus, is.address);
      std::unique_ptr<ImuChip> c;
      if (chip == "mpu6050") c = std::make_unique<mpu6050::Mpu6050>(*bus, is.address, clk);
      if (chip == "mpu9250") c = std::make_unique<mpu9250::Mpu9250>(*bus, is.address, clk);
      if (chip == "icm20948") c = std::make_unique<icm20948::Icm20948>(*bus, is.address, clk);
      if (!c) {
        r.error = is.target + ":" + hex_address(is.address) +
                  (chip.empty() ? ": no MPU-6050, MPU-9250 or ICM-20948 answers there" : ": unknown chip '" + chip + "'");
        r.bad_spec = !chip.empty();
        return r;
      }
      const std::string name = std::string(c->chip_name()) + " " + is.target + ":" + hex_address(is.address);
      imu = std::make_unique<RegisterImuStream>(name, std::move(bus), std::move(c), std::move(drdy), cfg, clk,
                                                spec.stream);
    }
    if (!spec.baro.empty()) {
      ParsedSpec bs;
      if (!parse_spec(spec.baro, bs, r.error)) {
        r.bad_spec = true;
        return r;
      }
      float rate = 0.0f;
      if (!check_options(bs, bs.kind == "iio" ? std::vector<std::string>{"rate"}
                                              : std::vector<std::string>{"rate", "chip"},
                         r.error) ||
          !option_number(bs, "rate", rate, r.error)) {
        r.bad_spec = true;
        return r;
      }
      constexpr float kDefaultBaroRateHz = 25.0f;
      if (rate <= 0.0f) rate = kDefaultBaroRateHz;
      if (bs.kind == "iio") {
        baro = open_iio_baro(bs.target, rate, spec, clk);
      } else {
        auto bus = std::make_unique<i2c::LinuxI2cBus>();
        if (!bus->open(bs.target, r.error)) return r;
        std::string chip = bs.options.count("chip") ? bs.options["chip"] : baro_chip_for(*bus, bs.address);
        std::unique_ptr<BaroChip> c;
        if (chip == "bmp280") c = std::make_unique<bmp280::Bmp280>(*bus, bs.address, clk);
        if (chip == "bmp388") c = std::make_unique<bmp388::Bmp388>(*bus, bs.address, clk);
        if (!c) {
          r.error = bs.target + ":" + hex_address(bs.address) +
                    (chip.empty() ? ": no BMP280, BME280, BMP388 or BMP390 answers there"
                                  : ": unknown chip '" + chip + "'");
          r.bad_spec = !chip.empty();
          return r;
        }
        const std::string name = std::string(chip == "bmp280" ? "BMP280 " : "BMP388 ") + bs.target + ":" +
                                 hex_address(bs.address);
        baro = std::make_unique<PolledBaroStream>(name, std::move(bus), std::move(c), rate, clk, spec.stream);
      }
    }
    auto src = std::make_unique<DeviceSource>(std::move(imu), std::move(baro), clk, std::move(clock));
    if (!src->start(r.error)) return r;
    r.source = std::move(src);
  } catch (const std::exception& e) {
    r.error = e.what();
    r.source.reset();
  } catch (...) {
    r.error = "unknown error while opening the device";
    r.source.reset();
  }
  return r;
}

}  // namespace kinema::source
