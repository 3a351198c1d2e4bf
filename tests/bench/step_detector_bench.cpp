// Step detector cost per sample (issue 10 goal: under 30 ns) and the size of
// its state (goal: under 2 KiB), on a synthetic walk at 100 Hz without gyro.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "features/step_detector.hpp"

namespace {

struct NullSink final : kinema::EventSink {
  uint64_t n = 0;
  void emit(const kinema::Event&) override { ++n; }
};

void BM_StepDetector(benchmark::State& state) {
  constexpr int kSamples = 100 * 60;  // one minute at 100 Hz
  constexpr float kRateHz = 100.0f, kStepHz = 1.8f, kPi = 3.14159265f;
  std::vector<kinema::ImuSample> samples(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const float t = static_cast<float>(i) / kRateHz;
    const float phase = std::fmod(t * kStepHz, 1.0f);
    const float a = 9.81f + 1.5f * std::cos(2.0f * kPi * kStepHz * t) +
                    4.0f * std::exp(-0.5f * std::pow((phase - 0.5f) / (0.08f * kStepHz), 2.0f));
    samples[i].t_us = static_cast<int64_t>(i) * 10000;
    samples[i].accel_mps2 = kinema::Vec3{0.0f, 0.0f, a};
    samples[i].has_gyro = false;
  }
  kinema::StepDetector det;
  NullSink sink;
  kinema::ImuFrame f;
  f.dt_s = 1.0f / kRateHz;
  int i = 0;
  for (auto _ : state) {
    f.sample = &samples[i];
    det.on_imu(f, sink);
    if (++i == kSamples) i = 0;
  }
  benchmark::DoNotOptimize(sink.n);
  state.counters["state_bytes"] = sizeof(kinema::StepDetector);
  state.counters["steps"] = det.state().total;
}
BENCHMARK(BM_StepDetector);

}  // namespace
