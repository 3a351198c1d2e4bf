// kinema — the lowest level of the register drivers: one combined I2C
// transaction (write the register address, repeated start, read) on a bus.
// Linux's /dev/i2c-N does it with ioctl(I2C_RDWR); tests put a simulated bus
// with register-level chip models in its place.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace kinema::i2c {

class I2cBus {
 public:
  virtual ~I2cBus() = default;
  /// Writes `write_len` bytes to the 7-bit `address`, then (when read_len > 0)
  /// reads `read_len` bytes after a repeated start, in one transaction.
  /// Returns 0 or a negative errno (-EIO, -ENXIO / -EREMOTEIO for a NACK,
  /// -ENODEV when the adapter went away).
  int transfer(uint8_t address, const uint8_t* write, size_t write_len, uint8_t* read, size_t read_len) {
    last_error_ = do_transfer(address, write, write_len, read, read_len);
    return last_error_;
  }
  /// Return code of the latest transfer (0 or a negative errno).
  int last_error() const { return last_error_; }
  /// For messages: "/dev/i2c-1".
  virtual std::string name() const = 0;

 protected:
  virtual int do_transfer(uint8_t address, const uint8_t* write, size_t write_len, uint8_t* read,
                          size_t read_len) = 0;

 private:
  int last_error_ = 0;
};

/// True for the errors of a chip or adapter that is not there (any more):
/// no acknowledge (ENXIO, EREMOTEIO) or no device (ENODEV).
bool is_absent_error(int negative_errno);

/// /dev/i2c-N through ioctl(I2C_RDWR) (linux/i2c-dev.h, Documentation/i2c/dev-interface.rst).
class LinuxI2cBus final : public I2cBus {
 public:
  ~LinuxI2cBus() override;
  /// Opens the device node; false with `error` set.
  bool open(const std::string& path, std::string& error);
  std::string name() const override { return path_; }

 private:
  int do_transfer(uint8_t address, const uint8_t* write, size_t write_len, uint8_t* read,
                  size_t read_len) override;
  int fd_ = -1;
  std::string path_;
};

/// "ENXIO (no acknowledge)" style text for a transfer's return code.
std::string describe_errno(int negative_errno);

/// A chip at one address: register reads and writes with the usual
/// auto-incrementing address (InvenSense and Bosch parts alike).
class RegisterDevice {
 public:
  RegisterDevice(I2cBus& bus, uint8_t address) : bus_(&bus), address_(address) {}
  /// Reads `n` bytes starting at `reg`. 0 or a negative errno.
  int read(uint8_t reg, uint8_t* out, size_t n) { return bus_->transfer(address_, &reg, 1, out, n); }
  int read_u8(uint8_t reg, uint8_t& out) { return read(reg, &out, 1); }
  int write_u8(uint8_t reg, uint8_t value) {
    const uint8_t buf[2] = {reg, value};
    return bus_->transfer(address_, buf, 2, nullptr, 0);
  }
  uint8_t address() const { return address_; }
  I2cBus& bus() { return *bus_; }
  /// "/dev/i2c-1:0x68".
  std::string name() const;

 private:
  I2cBus* bus_;
  uint8_t address_;
};

}  // namespace kinema::i2c
