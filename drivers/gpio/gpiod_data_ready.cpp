#include "drivers/gpio/gpiod_data_ready.hpp"

#include <chrono>
#include <cstdlib>
#include <exception>
#include <gpiod.hpp>

namespace kinema::gpio {

namespace {
constexpr int64_t kNsPerUs = 1000;
constexpr const char* kConsumer = "kinema";
}  // namespace

bool parse_line_spec(const std::string& spec, std::string& chip, unsigned& line) {
  const size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= spec.size()) return false;
  char* end = nullptr;
  const unsigned long v = std::strtoul(spec.c_str() + colon + 1, &end, 10);
  if (end == nullptr || *end != '\0') return false;
  chip = spec.substr(0, colon);
  line = static_cast<unsigned>(v);
  return true;
}

struct GpiodDataReady::Impl {
  gpiod::chip chip;
  gpiod::line line;
};

GpiodDataReady::GpiodDataReady(std::string chip, unsigned line) : chip_(std::move(chip)), line_(line) {}
GpiodDataReady::~GpiodDataReady() { close(); }

std::string GpiodDataReady::name() const { return chip_ + ":" + std::to_string(line_); }

bool GpiodDataReady::open(std::string& error) {
  close();
  try {
    auto impl = std::make_unique<Impl>();
    impl->chip.open(chip_, gpiod::chip::OPEN_LOOKUP);
    impl->line = impl->chip.get_line(line_);
    impl->line.request({kConsumer, gpiod::line_request::EVENT_RISING_EDGE, 0});
    impl_ = std::move(impl);
    return true;
  } catch (const std::exception& e) {
    error = name() + ": " + e.what();
  } catch (...) {
    error = name() + ": unknown libgpiod error";
  }
  return false;
}

void GpiodDataReady::close() {
  if (!impl_) return;
  try {
    if (impl_->line.is_requested()) impl_->line.release();
  } catch (...) {
    // Releasing a line of a chip that went away: nothing left to do.
  }
  impl_.reset();
}

WaitResult GpiodDataReady::wait(int64_t timeout_us, std::vector<int64_t>& edges_us, std::string& error) {
  if (!impl_) {
    error = name() + ": line not open";
    return WaitResult::kError;
  }
  try {
    if (!impl_->line.event_wait(std::chrono::microseconds(timeout_us > 0 ? timeout_us : 0))) {
      return WaitResult::kTimeout;
    }
    for (const gpiod::line_event& ev : impl_->line.event_read_multiple()) {
      if (ev.event_type == gpiod::line_event::RISING_EDGE) edges_us.push_back(ev.timestamp.count() / kNsPerUs);
    }
    return WaitResult::kReady;
  } catch (const std::exception& e) {
    error = name() + ": " + e.what();
  } catch (...) {
    error = name() + ": unknown libgpiod error";
  }
  return WaitResult::kError;
}

std::vector<std::string> list_gpio_chips(std::string& error) {
  std::vector<std::string> out;
  try {
    for (const gpiod::chip& c : gpiod::make_chip_iter()) {
      out.push_back(c.name() + " [" + c.label() + "] (" + std::to_string(c.num_lines()) + " lines)");
    }
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown libgpiod error";
  }
  return out;
}

}  // namespace kinema::gpio
