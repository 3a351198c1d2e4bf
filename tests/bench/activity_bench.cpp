// Activity classification cost: the whole detector (ActivityClassifier:
// features — resampling, block statistics, the packed FFT, posture — model
// inference and the decision: forward filter, hysteresis, dating), per input
// sample, amortised over the windows. Frames come from the pipeline over the
// simulator's walk_pocket scenario at 50 Hz (HAPT's rate, the models'
// internal rate) and 100 Hz (spsw's), computed once and cycled; hapt-waist
// (one window every 0.32 s) and spsw-phone (the default of `kinema events`,
// 0.1 s hops, a window classified every second hop: one every 0.2 s), and
// spsw-watch (the same windows); hapt-waist's nets on features with spectrum
// decimation 2. Counters: state bytes (ActivityFeatures,
// ActivityClassifier) and the model's bytes.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "classifiers/activity_classifier.hpp"
#include "drivers/sim/motion_simulator.hpp"
#include "engine/pipeline.hpp"
#include "features/activity_features.hpp"
#include "models/hapt-waist.inc"
#include "models/spsw-phone.inc"
#include "models/spsw-watch.inc"

namespace {

using namespace kinema;

constexpr std::size_t kFrames = 4096;
constexpr double kSkip_s = 5.5;  // start once the walk is under way

struct Frames {
  std::vector<ImuSample> samples;
  std::vector<ImuFrame> frames;
  int64_t span_us = 0;
  explicit Frames(double rate_hz) {
    sim::SimSettings settings;
    settings.imu_rate_hz = rate_hz;
    settings.baro_rate_hz = 0.0;
    settings.duration_s = kSkip_s + kFrames / rate_hz + 1.0;
    sim::MotionSimulator simulator;
    std::string error;
    if (!simulator.init("walk_pocket", settings, &error)) return;
    PipelineSettings ps;
    ps.imu_rate_hz = static_cast<float>(rate_hz);
    Pipeline pipeline(ps);
    Event ev[Pipeline::kQueueCapacity];
    sim::SimFrame f;
    samples.reserve(kFrames);
    while (samples.size() < kFrames && simulator.next(f)) {
      if (!f.imu) continue;
      ImuSample s;
      s.t_us = f.row.t_us;
      s.accel_mps2 = f.row.accel_mps2;
      s.gyro_rps = f.row.gyro_rps;
      pipeline.push_imu(s);
      pipeline.poll(ev, Pipeline::kQueueCapacity);
      if (f.row.t_s < kSkip_s) continue;
      samples.push_back(s);
      frames.push_back(pipeline.last_frame());
    }
    for (std::size_t i = 0; i < frames.size(); ++i) frames[i].sample = &samples[i];
    if (!samples.empty()) span_us = samples.back().t_us - samples.front().t_us + static_cast<int64_t>(1e6 / rate_hz);
  }
  bool ok() const { return frames.size() == kFrames; }
};

void features_and_inference(benchmark::State& state, double rate_hz, const ActivityModel& model) {
  static const Frames f50(50.0), f100(100.0);
  const Frames& in = rate_hz < 75.0 ? f50 : f100;
  if (!in.ok()) {
    state.SkipWithError("simulator failed");
    return;
  }
  ActivityClassifierSettings cs;
  cs.model = &model;
  ActivityClassifier classifier(cs);
  if (!classifier.enabled()) {
    state.SkipWithError("model does not fit the features");
    return;
  }
  struct Discard final : EventSink {
    void emit(const Event& e) override { benchmark::DoNotOptimize(e); }
  } sink;
  std::size_t i = 0;
  int64_t offset_us = 0;
  ImuSample s;
  ImuFrame frame;
  for (auto _ : state) {
    frame = in.frames[i];
    s = in.samples[i];
    s.t_us += offset_us;
    frame.sample = &s;
    classifier.on_imu(frame, sink);
    if (++i == kFrames) {
      i = 0;
      offset_us += in.span_us;
    }
  }
  benchmark::DoNotOptimize(classifier.windows());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["features_bytes"] = sizeof(ActivityFeatures);
  state.counters["classifier_bytes"] = sizeof(ActivityClassifier);
  state.counters["model_bytes"] = activity_model_bytes(model);
}

void BM_ActivityHaptModel50Hz(benchmark::State& s) { features_and_inference(s, 50.0, models::hapt_waist::kModel); }
void BM_ActivityHaptModel100Hz(benchmark::State& s) { features_and_inference(s, 100.0, models::hapt_waist::kModel); }
void BM_ActivitySpswModel50Hz(benchmark::State& s) { features_and_inference(s, 50.0, models::spsw_phone::kModel); }
void BM_ActivitySpswModel100Hz(benchmark::State& s) { features_and_inference(s, 100.0, models::spsw_phone::kModel); }
void BM_ActivitySpswWatchModel100Hz(benchmark::State& s) {
  features_and_inference(s, 100.0, models::spsw_watch::kModel);
}
// hapt-waist's nets on features with spectrum decimation 2 (the FFT over the
// means of tick pairs, act17): the cost of the decimation, the same inference.
void BM_ActivityHaptDecimated50Hz(benchmark::State& s) {
  ActivityModel m = models::hapt_waist::kModel;
  m.features.spectrum_decimation = 2;
  features_and_inference(s, 50.0, m);
}

BENCHMARK(BM_ActivityHaptModel50Hz);
BENCHMARK(BM_ActivityHaptModel100Hz);
BENCHMARK(BM_ActivitySpswModel50Hz);
BENCHMARK(BM_ActivitySpswModel100Hz);
BENCHMARK(BM_ActivitySpswWatchModel100Hz);
BENCHMARK(BM_ActivityHaptDecimated50Hz);

}  // namespace
