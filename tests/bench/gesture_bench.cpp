// ns per sample of GestureDetector::on_imu, on the simulator's shake scenario
// (bursts, lobes and episodes all exercised), and its state size.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "drivers/sim/motion_simulator.hpp"
#include "features/gesture_detector.hpp"

namespace {

using namespace kinema;

struct NullSink final : EventSink {
  size_t n = 0;
  void emit(const Event&) override { ++n; }
};

std::vector<ImuSample> shake_samples() {
  std::vector<ImuSample> out;
  sim::SimSettings settings;
  settings.baro_rate_hz = 0.0;
  std::string error;
  sim::simulate("shake", settings, [&](const sim::SimFrame& f) {
    if (!f.imu) return;
    ImuSample s;
    s.t_us = f.row.t_us;
    s.accel_mps2 = f.row.accel_mps2;
    s.has_gyro = false;
    out.push_back(s);
  }, &error);
  return out;
}

void BM_GestureDetector(benchmark::State& state) {
  static const std::vector<ImuSample> samples = shake_samples();
  GestureDetector d;
  NullSink sink;
  ImuFrame f;
  f.dt_s = 0.01f;
  size_t i = 0;
  for (auto _ : state) {
    f.sample = &samples[i];
    d.on_imu(f, sink);
    if (++i == samples.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["state_bytes"] = static_cast<double>(sizeof(GestureDetector));
  benchmark::DoNotOptimize(sink.n);
}
BENCHMARK(BM_GestureDetector);

}  // namespace
