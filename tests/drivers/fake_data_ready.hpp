// A fake data-ready line for the register-stream tests: each sample the
// simulated chip produces is a rising edge, time-stamped like the kernel's
// (the sample's own time plus an interrupt latency); waiting advances the
// ManualClock to the next sample, so tests run without real time passing.
#pragma once
#include <deque>

#include "drivers/gpio/data_ready.hpp"
#include "tests/drivers/chip_sims.hpp"

namespace kinema::test {

class FakeDataReady final : public gpio::DataReady {
 public:
  FakeDataReady(source::ManualClock& clock, InvensenseSim& sim, int64_t latency_us = 0)
      : clock_(clock), sim_(sim), latency_us_(latency_us) {
    sim_.on_sample = [this](int64_t t_us) {
      if (open_) edges_.push_back(t_us + latency_us_);
    };
  }
  bool open(std::string& error) override {
    if (fail_open) {
      error = "fake line: cannot request";
      return false;
    }
    open_ = true;
    ++opens;
    return true;
  }
  void close() override { open_ = false; }
  gpio::WaitResult wait(int64_t timeout_us, std::vector<int64_t>& edges_us, std::string& error) override {
    if (fail_next) {
      fail_next = false;
      error = "fake line: read failed";
      return gpio::WaitResult::kError;
    }
    if (edges_.empty()) {
      const int64_t now = clock_.now_us();
      const int64_t next = sim_.stopped ? now + timeout_us : sim_.next_sample_us() + latency_us_;
      clock_.advance(std::max<int64_t>(0, std::min(now + timeout_us, next) - now));
    }
    if (edges_.empty()) return gpio::WaitResult::kTimeout;
    edges_us.insert(edges_us.end(), edges_.begin(), edges_.end());
    edges_.clear();
    return gpio::WaitResult::kReady;
  }
  bool edges_are_samples() const override { return true; }
  std::string name() const override { return "fake-gpio:0"; }

  bool fail_open = false;
  bool fail_next = false;
  int opens = 0;

 private:
  source::ManualClock& clock_;
  InvensenseSim& sim_;
  int64_t latency_us_;
  bool open_ = false;
  std::deque<int64_t> edges_;
};

}  // namespace kinema::test
