#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "drivers/i2c/i2c_bus.hpp"

namespace kinema::i2c {

LinuxI2cBus::~LinuxI2cBus() {
  if (fd_ >= 0) ::close(fd_);
}

bool LinuxI2cBus::open(const std::string& path, std::string& error) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

int LinuxI2cBus::do_transfer(uint8_t address, const uint8_t* write, size_t write_len, uint8_t* read,
                          size_t read_len) {
  if (fd_ < 0) return -EBADF;
  // One I2C_RDWR call with two messages gives the repeated start that the
  // register read protocol of these chips needs (MPU-6050 PS §9.3, BMP280
  // DS §5.2.2); i2c-dev caps one message at 8192 bytes.
  i2c_msg msgs[2]{};
  msgs[0].addr = address;
  msgs[0].flags = 0;
  msgs[0].len = static_cast<__u16>(write_len);
  msgs[0].buf = const_cast<__u8*>(write);
  int count = 1;
  if (read_len > 0) {
    msgs[1].addr = address;
    msgs[1].flags = I2C_M_RD;
    msgs[1].len = static_cast<__u16>(read_len);
    msgs[1].buf = read;
    count = 2;
  }
  i2c_rdwr_ioctl_data data{msgs, static_cast<__u32>(count)};
  if (::ioctl(fd_, I2C_RDWR, &data) < 0) return -errno;
  return 0;
}

bool is_absent_error(int negative_errno) {
  const int e = -negative_errno;
  return e == ENXIO || e == EREMOTEIO || e == ENODEV || e == ENOENT;
}

std::string describe_errno(int negative_errno) {
  const int e = -negative_errno;
  std::string s = std::strerror(e);
  if (e == ENXIO || e == EREMOTEIO) s += " (no acknowledge from the chip)";
  return s;
}

std::string RegisterDevice::name() const {
  char addr[8];
  std::snprintf(addr, sizeof addr, "0x%02x", address_);
  return bus_->name() + ":" + addr;
}

}  // namespace kinema::i2c
