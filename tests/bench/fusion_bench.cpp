// Cost per sample of attitude fusion (9-axis and 6-axis AttitudeFilter) and
// of the whole Pipeline for one IMU sample. The input is realistic and keeps
// changing: 4096 IMU samples of the simulator's walk_pocket scenario (sensor
// errors on) at BROAD's 285.7 Hz, generated once and cycled. items/s in the
// output is samples per second; ns per sample = 1e9 / items_per_second.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/sim/motion_simulator.hpp"
#include "engine/attitude_filter.hpp"
#include "engine/pipeline.hpp"

namespace {

using namespace kinema;

constexpr double kRate_hz = 285.7;     // BROAD's IMU rate
constexpr std::size_t kSamples = 4096;  // power of two: the index wraps with a mask
constexpr std::size_t kIndexMask = kSamples - 1;
constexpr double kSkip_s = 5.5;        // start once the walk is under way

struct BenchInput {
  std::vector<ImuSample> samples;
  std::vector<float> dt_s;    ///< interval to the previous sample (jittered)
  int64_t span_us = 0;        ///< time covered by one pass over the samples

  BenchInput() {
    sim::SimSettings settings;
    settings.imu_rate_hz = kRate_hz;
    settings.baro_rate_hz = 0.0;
    sim::MotionSimulator simulator;
    std::string error;
    if (!simulator.init("walk_pocket", settings, &error)) return;
    sim::SimFrame f;
    while (samples.size() < kSamples && simulator.next(f)) {
      if (!f.imu || f.row.t_s < kSkip_s) continue;
      ImuSample s;
      s.t_us = f.row.t_us;
      s.accel_mps2 = f.row.accel_mps2;
      s.gyro_rps = f.row.gyro_rps;
      s.mag_ut = f.row.mag_ut;
      s.has_mag = f.row.has_mag;
      samples.push_back(s);
    }
    const float period_s = static_cast<float>(1.0 / kRate_hz);
    dt_s.assign(samples.size(), period_s);
    for (std::size_t i = 1; i < samples.size(); ++i)
      dt_s[i] = static_cast<float>(samples[i].t_us - samples[i - 1].t_us) * 1e-6f;
    if (!samples.empty()) {
      span_us = samples.back().t_us - samples.front().t_us +
                static_cast<int64_t>(1e6 / kRate_hz);
    }
  }
  bool ok() const { return samples.size() == kSamples; }
};

const BenchInput& input() {
  static const BenchInput in;
  return in;
}

void fusion(benchmark::State& state, bool use_magnetometer) {
  const BenchInput& in = input();
  if (!in.ok()) {
    state.SkipWithError("simulator failed");
    return;
  }
  AttitudeFilterSettings settings;
  settings.use_magnetometer = use_magnetometer;
  AttitudeFilter filter(settings);
  filter.set_sample_period(static_cast<float>(1.0 / kRate_hz));
  std::size_t i = 0;
  for (auto _ : state) {
    const ImuSample& s = in.samples[i & kIndexMask];
    filter.update(s.gyro_rps, s.accel_mps2, use_magnetometer ? &s.mag_ut : nullptr,
                  in.dt_s[i & kIndexMask]);
    Quat q = use_magnetometer ? filter.quaternion() : filter.quaternion_6d();
    benchmark::DoNotOptimize(q);
    ++i;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

void BM_Fusion9Axis(benchmark::State& state) { fusion(state, true); }
void BM_Fusion6Axis(benchmark::State& state) { fusion(state, false); }

void BM_PipelineImu9Axis(benchmark::State& state) {
  const BenchInput& in = input();
  if (!in.ok()) {
    state.SkipWithError("simulator failed");
    return;
  }
  PipelineSettings settings;
  settings.imu_rate_hz = static_cast<float>(kRate_hz);
  Pipeline pipeline(settings);
  Event events[Pipeline::kQueueCapacity];
  std::size_t i = 0;
  int64_t offset_us = 0;  // time keeps increasing from one pass to the next
  for (auto _ : state) {
    ImuSample s = in.samples[i & kIndexMask];
    s.t_us += offset_us;
    benchmark::DoNotOptimize(pipeline.push_imu(s));
    benchmark::DoNotOptimize(pipeline.poll(events, Pipeline::kQueueCapacity));
    Quat q = pipeline.attitude();
    benchmark::DoNotOptimize(q);
    if ((++i & kIndexMask) == 0) offset_us += in.span_us;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

BENCHMARK(BM_Fusion9Axis);
BENCHMARK(BM_Fusion6Axis);
BENCHMARK(BM_PipelineImu9Axis);

}  // namespace
