// The C API (apps/embedded/kinema.h) against MotionEngine directly: the same
// samples give the same events, field by field, and the same state, whether
// events are polled or called back; and the API's own contract (storage
// checks, version, refusals, queue overflow, reset).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "apps/embedded/kinema.h"
#include "apps/embedded/motion_engine.hpp"
#include "tests/apps/capi_samples.hpp"

namespace kinema {
namespace {

/// Storage for one engine, 8-byte aligned, on the heap (tests only).
struct Storage {
  explicit Storage(size_t bytes) : words((bytes + sizeof(uint64_t) - 1) / sizeof(uint64_t) + 1) {}
  void* data() { return words.data(); }
  size_t size() const { return words.size() * sizeof(uint64_t); }
  std::vector<uint64_t> words;
};

/// Every field the C struct carries for the engine's event, compared.
void expect_same(const Event& e, const kinema_event& c, size_t index) {
  SCOPED_TRACE(testing::Message() << "event " << index << " " << event_class_name(e.cls));
  ASSERT_EQ(c.cls, static_cast<uint32_t>(e.cls));
  EXPECT_EQ(c.t_us, e.t_us);
  EXPECT_EQ(c.t_emit_us, e.t_emit_us);
  switch (e.cls) {
    case EventClass::kGap:
      EXPECT_EQ(c.u.gap.sensor, static_cast<uint8_t>(e.gap.sensor));
      EXPECT_EQ(c.u.gap.duration_us, e.gap.duration_us);
      break;
    case EventClass::kError:
      EXPECT_EQ(c.u.error.sensor, static_cast<uint8_t>(e.error.sensor));
      EXPECT_EQ(c.u.error.code, static_cast<uint8_t>(e.error.code));
      EXPECT_EQ(c.u.error.count, e.error.count);
      break;
    case EventClass::kStep:
      EXPECT_EQ(c.u.step.count, e.step.count);
      EXPECT_EQ(c.u.step.cadence_spm, e.step.cadence_spm);
      break;
    case EventClass::kGesture:
      EXPECT_EQ(c.u.gesture.kind, static_cast<uint8_t>(e.gesture.kind));
      EXPECT_EQ(c.u.gesture.direction, static_cast<uint8_t>(e.gesture.direction));
      EXPECT_EQ(c.u.gesture.duration_ms, e.gesture.duration_ms);
      EXPECT_EQ(c.u.gesture.intensity_mps2, e.gesture.intensity);
      break;
    case EventClass::kVertical:
      EXPECT_EQ(c.u.vertical.state, static_cast<uint8_t>(e.vertical.state));
      EXPECT_EQ(c.u.vertical.via, static_cast<uint8_t>(e.vertical.via));
      EXPECT_EQ(c.u.vertical.vertical_speed_mmps, e.vertical.vertical_speed_mmps);
      EXPECT_EQ(c.u.vertical.altitude_m, e.vertical.altitude_m);
      break;
    case EventClass::kFloor:
      EXPECT_EQ(c.u.floor.delta, e.floor.delta);
      EXPECT_EQ(c.u.floor.via, static_cast<uint8_t>(e.floor.via));
      EXPECT_EQ(c.u.floor.altitude_m, e.floor.altitude_m);
      break;
    case EventClass::kActivity:
      EXPECT_EQ(c.u.activity.label, e.activity.label);
      EXPECT_EQ(c.u.activity.confidence, e.activity.confidence);
      break;
    case EventClass::kRest:
    case EventClass::kMotion:
      break;
  }
}

struct Streams {
  std::vector<Event> engine_events;
  std::vector<kinema_event> capi_events;
};

void collect(const kinema_event* e, void* context) {
  static_cast<std::vector<kinema_event>*>(context)->push_back(*e);
}

/// Feeds `input` to a MotionEngine and to a C API engine (polled or called
/// back) with the same settings; collects both event streams.
Streams run_both(const std::vector<test::CapiInput>& input, bool callback, kinema_state* state,
             std::unique_ptr<MotionEngine>* engine_out) {
  Streams run;
  kinema_config cfg;
  kinema_config_init(&cfg);
  cfg.imu_rate_hz = 100.0f;
  MotionEngineSettings settings;
  settings.pipeline.imu_rate_hz = cfg.imu_rate_hz;
  auto engine = std::make_unique<MotionEngine>(settings);
  Storage storage(kinema_storage_size());
  kinema_engine* k = kinema_create(storage.data(), storage.size(), &cfg);
  EXPECT_NE(k, nullptr);
  if (k == nullptr) return run;
  if (callback) kinema_set_callback(k, &collect, &run.capi_events);

  Event ev[Pipeline::kQueueCapacity];
  kinema_event cev[5];  // odd batch size: exercises partial polls
  for (const test::CapiInput& in : input) {
    if (in.has_baro) {
      const BaroSample b{in.t_us, in.pressure_hpa};
      EXPECT_EQ(engine->push_baro(b), kinema_push_baro(k, in.t_us, in.pressure_hpa) == 1);
    }
    if (in.has_imu) {
      EXPECT_EQ(engine->push_imu(test::engine_sample(in.imu)), kinema_push_imu(k, &in.imu) == 1);
    }
    size_t n;
    while ((n = engine->poll(ev, Pipeline::kQueueCapacity)) > 0) run.engine_events.insert(run.engine_events.end(), ev, ev + n);
    while ((n = kinema_poll(k, cev, 5)) > 0) run.capi_events.insert(run.capi_events.end(), cev, cev + n);
  }
  kinema_get_state(k, state);
  EXPECT_EQ(kinema_step_count(k), state->step_count);
  kinema_destroy(k);
  *engine_out = std::move(engine);
  return run;
}

class CapiVsEngine : public testing::TestWithParam<std::tuple<const char*, bool>> {};

TEST_P(CapiVsEngine, SameEventsAndState) {
  const auto [scenario, callback] = GetParam();
  const std::vector<test::CapiInput> input = test::simulated_input(scenario, 30.0);
  ASSERT_FALSE(input.empty());
  kinema_state st{};
  std::unique_ptr<MotionEngine> engine;
  const Streams run = run_both(input, callback, &st, &engine);
  ASSERT_TRUE(engine);
  ASSERT_EQ(run.capi_events.size(), run.engine_events.size());
  ASSERT_GT(run.engine_events.size(), 0u) << "the scenario should produce events";
  for (size_t i = 0; i < run.engine_events.size(); ++i) expect_same(run.engine_events[i], run.capi_events[i], i);

  const Pipeline& p = engine->pipeline();
  const Quat q = p.attitude();
  EXPECT_EQ(st.attitude_q[0], q.w);
  EXPECT_EQ(st.attitude_q[1], q.x);
  EXPECT_EQ(st.attitude_q[2], q.y);
  EXPECT_EQ(st.attitude_q[3], q.z);
#if KINEMA_WITH_ATTITUDE
  // Gravity is the frame's, in the latest sample's own attitude, not q's.
  EXPECT_EQ(st.gravity_device_mps2[0], p.last_frame().gravity_device_mps2.x);
  EXPECT_EQ(st.gravity_device_mps2[1], p.last_frame().gravity_device_mps2.y);
  EXPECT_EQ(st.gravity_device_mps2[2], p.last_frame().gravity_device_mps2.z);
#endif
  EXPECT_EQ(st.at_rest != 0, p.at_rest());
  EXPECT_EQ(st.has_altitude != 0, p.has_altitude());
  EXPECT_EQ(st.altitude_m, p.altitude_m());
  EXPECT_EQ(st.imu_samples, p.stats().imu_samples);
  EXPECT_EQ(st.baro_samples, p.stats().baro_samples);
  EXPECT_EQ(st.rejected, p.stats().rejected);
#if KINEMA_WITH_STEPS
  EXPECT_EQ(st.step_count, engine->steps().state().total);
  EXPECT_EQ(st.cadence_spm, engine->steps().state().cadence_spm);
#endif
  // The counter agrees with the last STEP event it emitted (it may be ahead:
  // steps counted without an event of their own).
  for (auto it = run.capi_events.rbegin(); it != run.capi_events.rend(); ++it) {
    if (it->cls == KINEMA_EVENT_STEP) {
      EXPECT_GE(st.step_count, it->u.step.count);
      break;
    }
  }
}

#if KINEMA_WITH_ATTITUDE
TEST(Capi, AccelLessTheStatesGravityIsNoLinearAccelerationInASteadyTurn) {
  // Ideal sensors turned at a steady rate, 12.5 Hz: the accelerometer less
  // the state's gravity must be near zero. With gravity from the reported
  // attitude (half a sample ahead) it was g |w| dt / 2, about 0.4 m/s^2.
  constexpr double kRateHz = 12.5;
  constexpr double kSettleS = 2.0;
  constexpr double kMeanLinearMaxMps2 = 0.05;
  sim::SimSettings settings;
  settings.duration_s = 15.0;
  settings.imu_rate_hz = kRateHz;
  settings.ideal = true;
  kinema_config cfg;
  kinema_config_init(&cfg);
  cfg.imu_rate_hz = static_cast<float>(kRateHz);
  Storage storage(kinema_storage_size());
  kinema_engine* k = kinema_create(storage.data(), storage.size(), &cfg);
  ASSERT_NE(k, nullptr);
  double sum = 0.0;
  int n = 0;
  std::string error;
  const bool ok = sim::simulate("rotate_x", settings, [&](const sim::SimFrame& f) {
    if (!f.row.has_accel) return;
    kinema_imu_sample in{};
    in.t_us = f.row.t_us;
    test::put3(f.row.accel_mps2, in.accel_mps2);
    in.has_gyro = f.row.has_gyro ? 1 : 0;
    if (f.row.has_gyro) test::put3(f.row.gyro_rps, in.gyro_rps);
    if (kinema_push_imu(k, &in) != 1 || f.row.t_us < static_cast<int64_t>(kSettleS * 1e6)) return;
    kinema_state st{};
    kinema_get_state(k, &st);
    double sq = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double lin = in.accel_mps2[a] - st.gravity_device_mps2[a];
      sq += lin * lin;
    }
    sum += std::sqrt(sq);
    ++n;
  }, &error);
  kinema_destroy(k);
  ASSERT_TRUE(ok) << error;
  ASSERT_GT(n, 0);
  EXPECT_LT(sum / n, kMeanLinearMaxMps2);
}
#endif

INSTANTIATE_TEST_SUITE_P(Scenarios, CapiVsEngine,
                         testing::Combine(testing::Values("walk_pocket", "shake", "lift", "still"),
                                          testing::Bool()));

TEST(Capi, CreateChecksStorageAndVersion) {
  Storage storage(kinema_storage_size() + 16);
  EXPECT_EQ(kinema_create(nullptr, storage.size(), nullptr), nullptr);
  EXPECT_EQ(kinema_create(storage.data(), kinema_storage_size() - 1, nullptr), nullptr);
  char* misaligned = static_cast<char*>(storage.data()) + 4;
  EXPECT_EQ(kinema_create(misaligned, kinema_storage_size(), nullptr), nullptr);
  kinema_config cfg;
  kinema_config_init(&cfg);
  cfg.api_version = (KINEMA_API_VERSION_MAJOR + 1u) << 16;
  EXPECT_EQ(kinema_create(storage.data(), storage.size(), &cfg), nullptr);
  kinema_engine* k = kinema_create(storage.data(), storage.size(), nullptr);
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(static_cast<void*>(k), storage.data());
  EXPECT_EQ(kinema_api_version(), static_cast<uint32_t>(KINEMA_API_VERSION));
  kinema_destroy(k);
}

TEST(Capi, BuildFeaturesFollowTheConfiguration) {
  const uint32_t f = kinema_build_features();
  EXPECT_EQ((f & KINEMA_FEATURE_STEPS) != 0, KINEMA_WITH_STEPS == 1);
  EXPECT_EQ((f & KINEMA_FEATURE_GESTURES) != 0, KINEMA_WITH_GESTURES == 1);
  EXPECT_EQ((f & KINEMA_FEATURE_VERTICAL) != 0, KINEMA_WITH_VERTICAL == 1);
  EXPECT_EQ((f & KINEMA_FEATURE_ACTIVITY) != 0, KINEMA_WITH_ACTIVITY == 1);
  EXPECT_EQ((f & KINEMA_FEATURE_MAG) != 0, KINEMA_WITH_MAG == 1);
  EXPECT_EQ((f & KINEMA_FEATURE_BARO) != 0, KINEMA_WITH_BARO == 1);
  EXPECT_EQ((f & KINEMA_FEATURE_ATTITUDE) != 0, KINEMA_WITH_ATTITUDE == 1);
}

TEST(Capi, OverflowIsReportedFirstAndResetForgets) {
  Storage storage(kinema_storage_size());
  kinema_engine* k = kinema_create(storage.data(), storage.size(), nullptr);
  ASSERT_NE(k, nullptr);
  constexpr int kRefused = 100;  // more than the 64 the queue holds
  kinema_imu_sample s{};
  s.accel_mps2[0] = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < kRefused; ++i) {
    s.t_us = i;
    EXPECT_EQ(kinema_push_imu(k, &s), 0);
  }
  kinema_event ev[8];
  ASSERT_GT(kinema_poll(k, ev, 8), 0u);
  EXPECT_EQ(ev[0].cls, static_cast<uint32_t>(KINEMA_EVENT_ERROR));
  EXPECT_EQ(ev[0].u.error.code, KINEMA_ERROR_QUEUE_OVERFLOW);
  EXPECT_EQ(ev[0].u.error.count, static_cast<uint32_t>(kRefused - 64));
  EXPECT_EQ(ev[1].u.error.code, KINEMA_ERROR_NON_FINITE);
  kinema_state st;
  kinema_get_state(k, &st);
  EXPECT_EQ(st.rejected, static_cast<uint32_t>(kRefused));
  kinema_reset(k);
  EXPECT_EQ(kinema_poll(k, ev, 8), 0u);
  kinema_get_state(k, &st);
  EXPECT_EQ(st.rejected, 0u);
  EXPECT_EQ(st.activity_label, 0xFFFF);
  kinema_destroy(k);
}

}  // namespace
}  // namespace kinema
