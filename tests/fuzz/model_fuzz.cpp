// libFuzzer target: any byte string read as an activity model file
// (load_activity_model) must neither crash, hang nor trip ASan/UBSan; and a
// model it accepts must run in the core: the predictor on fixed feature
// vectors and the classifier (its decision, filter, lead-ins and holds) over
// a short stream of still and bouncing frames, every probability finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "classifiers/activity_classifier.hpp"
#include "classifiers/training/activity_model_file.hpp"

namespace {

struct CountingSink final : kinema::EventSink {
  size_t events = 0;
  void emit(const kinema::Event&) override { ++events; }
};

volatile size_t g_sink = 0;

void check_finite(const float* p, int n) {
  for (int c = 0; c < n; ++c) {
    if (!std::isfinite(p[c])) std::abort();  // a silent wrong number: a finding
  }
}

void run_core(const kinema::ActivityModel& m) {
  using kinema::ActivityFeatures;
  float x[ActivityFeatures::kFeatureCount];
  float probs[kinema::kMaxActivityClasses];
  for (float value : {0.0f, 1.0f, -3.5f, 250.0f}) {
    for (int i = 0; i < ActivityFeatures::kFeatureCount; ++i) x[i] = value * static_cast<float>(i % 7 - 3);
    g_sink = g_sink + kinema::activity_model_predict(m, x, probs);
    check_finite(probs, m.class_count);
  }
  kinema::ActivityClassifierSettings s;
  s.model = &m;
  kinema::ActivityClassifier classifier(s);
  CountingSink sink;
  kinema::ImuSample sample;
  kinema::ImuFrame frame;
  frame.sample = &sample;
  frame.dt_s = 1.0f / m.features.rate_hz;
  frame.gravity_device_mps2 = kinema::Vec3{0, 0, 9.81f};
  // 6 s: still, then a 2 Hz bounce, so that windows of either kind are classified.
  const int samples = static_cast<int>(6.0f * m.features.rate_hz);
  for (int i = 0; i < samples; ++i) {
    const float t_s = static_cast<float>(i) * frame.dt_s;
    const float lin_mps2 = t_s < 3.0f ? 0.0f : 3.0f * std::sin(12.566371f * t_s);
    sample.t_us = static_cast<int64_t>(std::llround(t_s * 1e6f));
    sample.accel_mps2 = kinema::Vec3{0, 0, 9.81f + lin_mps2};
    frame.linear_accel_world_mps2 = kinema::Vec3{0, 0, lin_mps2};
    classifier.on_imu(frame, sink);
  }
  if (classifier.windows() > 0) check_finite(classifier.probabilities(), m.class_count);
  g_sink = g_sink + sink.events;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string error;
  std::unique_ptr<kinema::training::HostActivityModel> model = kinema::training::load_activity_model(in, "fuzz", error);
  g_sink = g_sink + error.size();
  if (model) run_core(model->view());
  return 0;
}
