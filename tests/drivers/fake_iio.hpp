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
