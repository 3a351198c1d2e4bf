// Step detector cost per sample (issue 10 goal: under 30 ns) and the size of
// its state (goal: under 2 KiB), on a synthetic walk at 100 Hz without gyro,
// and the same walk fused (gyroscope present: the vertical signal, the energy
// and tilt checks and the swing ring of a thigh swinging once per stride).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "features/step_detector.hpp"

namespace {

struct NullSink final : kinema::EventSink {
  uint64_t n = 0;
  void emit(const kinema::Event&) override { ++n; }
};

constexpr int kSamples = 100 * 60;  // one minute at 100 Hz
constexpr float kRateHz = 100.0f, kStepHz = 1.8f, kPi = 3.14159265f, kG = 9.81f;

/// The walk: a bounce and a heel-strike pulse per step along z (up), and,
/// when fused, a swing of 3 rad/s about x at half the step frequency.
std::vector<kinema::ImuSample> walk(bool gyro) {
  std::vector<kinema::ImuSample> samples(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const float t = static_cast<float>(i) / kRateHz;
    const float phase = std::fmod(t * kStepHz, 1.0f);
    const float a = kG + 1.5f * std::cos(2.0f * kPi * kStepHz * t) +
                    4.0f * std::exp(-0.5f * std::pow((phase - 0.5f) / (0.08f * kStepHz), 2.0f));
    samples[i].t_us = static_cast<int64_t>(i) * 10000;
    samples[i].accel_mps2 = kinema::Vec3{0.0f, 0.0f, a};
    samples[i].has_gyro = gyro;
    if (gyro) samples[i].gyro_rps = kinema::Vec3{3.0f * std::cos(kPi * kStepHz * t), 0.0f, 0.0f};
  }
  return samples;
}

void run(benchmark::State& state, bool fused) {
  const std::vector<kinema::ImuSample> samples = walk(fused);
  kinema::StepDetector det;
  NullSink sink;
  kinema::ImuFrame f;
  f.dt_s = 1.0f / kRateHz;
  f.fused = fused;
  f.gravity_device_mps2 = kinema::Vec3{0.0f, 0.0f, kG};
  // The fused linear acceleration has no mean (the pulses' would hold every lobe open).
  float mean_mps2 = 0.0f;
  for (const kinema::ImuSample& s : samples) mean_mps2 += (s.accel_mps2.z - kG) / static_cast<float>(kSamples);
  int i = 0;
  for (auto _ : state) {
    f.sample = &samples[i];
    f.linear_accel_world_mps2 = kinema::Vec3{0.0f, 0.0f, samples[i].accel_mps2.z - kG - mean_mps2};
    det.on_imu(f, sink);
    if (++i == kSamples) i = 0;
  }
  benchmark::DoNotOptimize(sink.n);
  state.counters["state_bytes"] = sizeof(kinema::StepDetector);
  state.counters["steps"] = det.state().total;
}

void BM_StepDetector(benchmark::State& state) { run(state, false); }
void BM_StepDetectorFused(benchmark::State& state) { run(state, true); }
BENCHMARK(BM_StepDetector);
BENCHMARK(BM_StepDetectorFused);

}  // namespace
