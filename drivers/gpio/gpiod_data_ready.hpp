// kinema — a data-ready line through libgpiod's C++ binding (v1.6, Debian 12
// libgpiod-dev 1.6.3): the line is requested for rising-edge events, and each
// event's kernel time stamp (CLOCK_MONOTONIC for the v1 character-device ABI
// since Linux 5.7) times one sample. The binding throws std::system_error and
// friends; every call is caught here, so nothing leaves this class.
#pragma once
#include <memory>
#include <string>

#include "drivers/gpio/data_ready.hpp"

namespace kinema::gpio {

class GpiodDataReady final : public DataReady {
 public:
  /// `chip`: "gpiochip0", "/dev/gpiochip0", a label or a number (libgpiod's lookup).
  GpiodDataReady(std::string chip, unsigned line);
  ~GpiodDataReady() override;
  bool open(std::string& error) override;
  void close() override;
  WaitResult wait(int64_t timeout_us, std::vector<int64_t>& edges_us, std::string& error) override;
  bool edges_are_samples() const override { return true; }
  std::string name() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string chip_;
  unsigned line_;
};

/// Chips libgpiod can see: "gpiochip0 [pinctrl-bcm2711] (58 lines)" per entry.
std::vector<std::string> list_gpio_chips(std::string& error);

}  // namespace kinema::gpio
