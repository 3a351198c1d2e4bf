// A fake Linux IIO tree for tests: /sys/bus/iio/devices and /dev in a fresh
// temporary directory, with a FIFO (mkfifo) as /dev/iio:deviceN that the test
// writes packed scans into. Shared by the driver tests and the CLI test.
#pragma once
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "drivers/iio/iio_device.hpp"

namespace kinema::test {

namespace fs = std::filesystem;

/// A fake /sys/bus/iio/devices and /dev in a temporary directory.
class FakeIio {
 public:
  FakeIio() {
    char tmpl[] = "/tmp/kinema_iio_XXXXXX";
    base_ = mkdtemp(tmpl);
    fs::create_directories(sys());
    fs::create_directories(dev());
  }
  ~FakeIio() {
    for (const auto& w : wfds_) ::close(w.second);
    std::error_code ec;
    fs::remove_all(base_, ec);
  }
  std::string sys() const { return base_ + "/sys"; }
  std::string dev() const { return base_ + "/dev"; }
  std::string dir(int n) const { return sys() + "/iio:device" + std::to_string(n); }
  void put(const std::string& path, const std::string& text) {
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path) << text << "\n";
  }
  std::string get(const std::string& path) const {
    std::string t;
    iio::read_trimmed(path, t);
    return t;
  }
  void channel(int n, const std::string& name, int index, const std::string& type) {
    const std::string se = dir(n) + "/scan_elements/" + name;
    put(se + "_en", "0");
    put(se + "_index", std::to_string(index));
    put(se + "_type", type);
  }
  /// A buffered device with its FIFO, opened for writing and reading (so a
  /// writer exists before the driver opens it).
  void buffered(int n, const std::string& name) {
    put(dir(n) + "/name", name);
    put(dir(n) + "/buffer/enable", "0");
    put(dir(n) + "/buffer/length", "0");
    put(dir(n) + "/trigger/current_trigger", "");
    put(dir(n) + "/current_timestamp_clock", "realtime");
    put(dir(n) + "/sampling_frequency", "50");
    put(sys() + "/trigger" + std::to_string(n) + "/name", name + "-dev" + std::to_string(n));
    open_writer(n);
  }
  void open_writer(int n) {
    const std::string node = dev() + "/iio:device" + std::to_string(n);
    if (!fs::exists(node)) {
      ASSERT_EQ(::mkfifo(node.c_str(), 0600), 0) << std::strerror(errno);
    }
    wfd_ = ::open(node.c_str(), O_RDWR | O_NONBLOCK);
    ASSERT_GE(wfd_, 0);
    wfds_[n] = wfd_;
  }
  /// Closes the writer of the device opened last.
  void close_writer() {
    for (auto it = wfds_.begin(); it != wfds_.end(); ++it) {
      if (it->second == wfd_) {
        wfds_.erase(it);
        break;
      }
    }
    ::close(wfd_);
    wfd_ = -1;
  }
  /// Writes to device `n`'s FIFO (write() writes to the one opened last).
  void write_to(int n, const std::vector<uint8_t>& bytes) {
    ASSERT_EQ(wfds_.count(n), 1u);
    ASSERT_EQ(::write(wfds_[n], bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  /// Pressure per count of buffered_barometer(), kPa (an IIO driver's scale).
  static constexpr double kPressureScaleKpa = 0.00001;
  /// A BMP280 under the kernel's driver with a triggered buffer at device
  /// `n`: `scans` scans of le:u32 pressure (1000 hPa, falling 0.01 hPa a
  /// scan), an le:s32 temperature channel (left off by the reader), and the
  /// time stamp, `period_ns` apart from `ts0_ns`.
  void buffered_barometer(int n, int scans, int64_t ts0_ns, int64_t period_ns) {
    buffered(n, "bmp280");
    put(dir(n) + "/in_pressure_scale", "0.00001");
    channel(n, "in_pressure", 0, "le:u32/32>>0");
    channel(n, "in_temp", 1, "le:s32/32>>0");
    channel(n, "in_timestamp", 2, "le:s64/64>>0");
    const auto put_le = [](std::vector<uint8_t>& b, size_t at, uint64_t v, int bytes) {
      for (int i = 0; i < bytes; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
    };
    std::vector<uint8_t> all;
    for (int k = 0; k < scans; ++k) {
      std::vector<uint8_t> scan(16, 0);  // pressure 4 + temperature 4, the time stamp aligned at 8
      put_le(scan, 0, static_cast<uint64_t>(10000000 - 100 * k), 4);
      put_le(scan, 4, 2500, 4);
      put_le(scan, 8, static_cast<uint64_t>(ts0_ns + k * period_ns), 8);
      all.insert(all.end(), scan.begin(), scan.end());
    }
    write_to(n, all);
  }
  /// Room in the FIFO for `bytes` written before the reader starts (a pipe
  /// holds 64 KiB by default; Linux lets root raise it, F_SETPIPE_SZ).
  void grow_pipe(int bytes) { ASSERT_GE(::fcntl(wfd_, F_SETPIPE_SZ, bytes), bytes) << std::strerror(errno); }
  void write(const std::vector<uint8_t>& bytes) {
    ASSERT_EQ(::write(wfd_, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }

 private:
  std::string base_;
  int wfd_ = -1;
  std::map<int, int> wfds_;
};


}  // namespace kinema::test
