// kinema — the C API (kinema.h) over MotionEngine. Core rules: no heap (the
// engine is built by placement new in the caller's storage), no exceptions,
// no RTTI; the only work added per sample is translating events.
#include "apps/embedded/kinema.h"

#include <cstddef>
#include <cstdint>
#include <new>

#include "apps/embedded/kinema_engine.hpp"
#include "apps/embedded/motion_engine.hpp"
#include "engine/attitude.hpp"

namespace kinema {
namespace {

// The C enums are the C++ ones by value, so events translate field by field.
static_assert(KINEMA_EVENT_GAP == static_cast<int>(EventClass::kGap), "event class values");
static_assert(KINEMA_EVENT_REST == static_cast<int>(EventClass::kRest), "event class values");
static_assert(KINEMA_EVENT_MOTION == static_cast<int>(EventClass::kMotion), "event class values");
static_assert(KINEMA_EVENT_ERROR == static_cast<int>(EventClass::kError), "event class values");
static_assert(KINEMA_EVENT_STEP == static_cast<int>(EventClass::kStep), "event class values");
static_assert(KINEMA_EVENT_ACTIVITY == static_cast<int>(EventClass::kActivity), "event class values");
static_assert(KINEMA_EVENT_GESTURE == static_cast<int>(EventClass::kGesture), "event class values");
static_assert(KINEMA_EVENT_VERTICAL == static_cast<int>(EventClass::kVertical), "event class values");
static_assert(KINEMA_EVENT_FLOOR == static_cast<int>(EventClass::kFloor), "event class values");
static_assert(KINEMA_SENSOR_BARO == static_cast<int>(SensorId::kBaro), "sensor values");
static_assert(KINEMA_ERROR_QUEUE_OVERFLOW == static_cast<int>(ErrorCode::kQueueOverflow), "error values");
static_assert(KINEMA_GESTURE_FLICK == static_cast<int>(GestureKind::kFlick), "gesture values");
static_assert(KINEMA_DIR_NEG_Z == static_cast<int>(Direction::kNegZ), "direction values");
static_assert(KINEMA_VERTICAL_DESCENDING == static_cast<int>(VerticalState::kDescending), "vertical values");
static_assert(KINEMA_VIA_ELEVATOR == static_cast<int>(VerticalVia::kElevator), "via values");
// The layout is part of the ABI (40 bytes on every target with 8-byte int64).
static_assert(sizeof(kinema_event) == 40, "kinema_event layout");
static_assert(offsetof(kinema_event, u) == 24, "kinema_event layout");

/// Events translated per round when polling: a stack buffer of C++ events.
constexpr size_t kPollChunk = 8;

constexpr uint32_t kBuildFeatures =
    (KINEMA_WITH_STEPS ? KINEMA_FEATURE_STEPS : 0u) | (KINEMA_WITH_GESTURES ? KINEMA_FEATURE_GESTURES : 0u) |
    (KINEMA_WITH_VERTICAL ? KINEMA_FEATURE_VERTICAL : 0u) |
    (KINEMA_WITH_ACTIVITY ? KINEMA_FEATURE_ACTIVITY : 0u) | (KINEMA_WITH_MAG ? KINEMA_FEATURE_MAG : 0u) |
    (KINEMA_WITH_BARO ? KINEMA_FEATURE_BARO : 0u) | (KINEMA_WITH_ATTITUDE ? KINEMA_FEATURE_ATTITUDE : 0u);

MotionEngineSettings engine_settings(const kinema_config& c) {
  MotionEngineSettings s;
  s.pipeline.imu_rate_hz = c.imu_rate_hz;
  s.pipeline.altitude.reference_pressure_hpa = c.reference_pressure_hpa;
#if KINEMA_WITH_ATTITUDE
  s.pipeline.attitude.use_magnetometer = KINEMA_WITH_MAG && c.use_magnetometer != 0;
#endif
  s.pipeline.emit_rest_motion = c.emit_rest_motion != 0;
#if KINEMA_WITH_ACTIVITY
  // The handle is the model's address (kinema_activity_model_of).
  s.activity.model = reinterpret_cast<const ActivityModel*>(c.activity_model);
#endif
  return s;
}

Vec3 vec(const float v[3]) { return {v[0], v[1], v[2]}; }
void put(const Vec3& v, float out[3]) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

kinema_event to_c(const Event& e) {
  kinema_event c{};
  c.t_us = e.t_us;
  c.t_emit_us = e.t_emit_us;
  c.cls = static_cast<uint32_t>(e.cls);
  switch (e.cls) {
    case EventClass::kGap:
      c.u.gap.duration_us = e.gap.duration_us;
      c.u.gap.sensor = static_cast<uint8_t>(e.gap.sensor);
      break;
    case EventClass::kError:
      c.u.error.count = e.error.count;
      c.u.error.sensor = static_cast<uint8_t>(e.error.sensor);
      c.u.error.code = static_cast<uint8_t>(e.error.code);
      break;
    case EventClass::kStep:
      c.u.step.count = e.step.count;
      c.u.step.cadence_spm = e.step.cadence_spm;
      break;
    case EventClass::kGesture:
      c.u.gesture.kind = static_cast<uint8_t>(e.gesture.kind);
      c.u.gesture.direction = static_cast<uint8_t>(e.gesture.direction);
      c.u.gesture.duration_ms = e.gesture.duration_ms;
      c.u.gesture.intensity_mps2 = e.gesture.intensity;
      break;
    case EventClass::kVertical:
      c.u.vertical.state = static_cast<uint8_t>(e.vertical.state);
      c.u.vertical.via = static_cast<uint8_t>(e.vertical.via);
      c.u.vertical.vertical_speed_mmps = e.vertical.vertical_speed_mmps;
      c.u.vertical.altitude_m = e.vertical.altitude_m;
      break;
    case EventClass::kFloor:
      c.u.floor.delta = e.floor.delta;
      c.u.floor.via = static_cast<uint8_t>(e.floor.via);
      c.u.floor.altitude_m = e.floor.altitude_m;
      break;
    case EventClass::kActivity:
      c.u.activity.label = e.activity.label;
      c.u.activity.confidence = e.activity.confidence;
      break;
    case EventClass::kRest:
    case EventClass::kMotion:
      break;
  }
  return c;
}

}  // namespace
}  // namespace kinema

void kinema_engine::trampoline(const kinema::Event& e, void* context) {
  kinema_engine* self = static_cast<kinema_engine*>(context);
  self->seen.observe(e);
  const kinema_event c = kinema::to_c(e);
  self->callback(&c, self->callback_context);
}

static_assert(alignof(kinema_engine) <= KINEMA_STORAGE_ALIGN, "raise KINEMA_STORAGE_ALIGN");

extern "C" {

uint32_t kinema_api_version(void) { return KINEMA_API_VERSION; }

uint32_t kinema_build_features(void) { return kinema::kBuildFeatures; }

void kinema_config_init(kinema_config* config) {
  if (config == nullptr) return;
  const kinema::MotionEngineSettings d;
  *config = kinema_config{};
  config->api_version = KINEMA_API_VERSION;
  config->imu_rate_hz = d.pipeline.imu_rate_hz;
  config->reference_pressure_hpa = d.pipeline.altitude.reference_pressure_hpa;
#if KINEMA_WITH_ATTITUDE
  config->use_magnetometer = d.pipeline.attitude.use_magnetometer ? 1 : 0;
#else
  config->use_magnetometer = 1;  // the documented default; nothing reads it
#endif
  config->emit_rest_motion = d.pipeline.emit_rest_motion ? 1 : 0;
}

size_t kinema_storage_size(void) { return sizeof(kinema_engine); }

kinema_engine* kinema_create(void* storage, size_t storage_size, const kinema_config* config) {
  if (storage == nullptr || storage_size < sizeof(kinema_engine) ||
      reinterpret_cast<uintptr_t>(storage) % KINEMA_STORAGE_ALIGN != 0) {
    return nullptr;
  }
  kinema_config defaults;
  if (config == nullptr) {
    kinema_config_init(&defaults);
    config = &defaults;
  }
  if ((config->api_version >> 16) != KINEMA_API_VERSION_MAJOR) return nullptr;
  return new (storage) kinema_engine(kinema::engine_settings(*config));
}

void kinema_destroy(kinema_engine* engine) {
  if (engine != nullptr) engine->~kinema_engine();
}

void kinema_reset(kinema_engine* engine) {
  engine->engine.reset();
  engine->seen = kinema::EventState{};
}

int kinema_push_imu(kinema_engine* engine, const kinema_imu_sample* sample) {
  kinema::ImuSample s;
  s.t_us = sample->t_us;
  s.accel_mps2 = kinema::vec(sample->accel_mps2);
  s.has_gyro = sample->has_gyro != 0;
  if (s.has_gyro) s.gyro_rps = kinema::vec(sample->gyro_rps);
  s.has_mag = KINEMA_WITH_MAG && sample->has_mag != 0;
  if (s.has_mag) s.mag_ut = kinema::vec(sample->mag_ut);
  return engine->engine.push_imu(s) ? 1 : 0;
}

int kinema_push_baro(kinema_engine* engine, int64_t t_us, float pressure_hpa) {
#if KINEMA_WITH_BARO
  kinema::BaroSample s;
  s.t_us = t_us;
  s.pressure_hpa = pressure_hpa;
  return engine->engine.push_baro(s) ? 1 : 0;
#else
  (void)engine;
  (void)t_us;
  (void)pressure_hpa;
  return 0;
#endif
}

size_t kinema_poll(kinema_engine* engine, kinema_event* out, size_t max_events) {
  kinema::Event chunk[kinema::kPollChunk];
  size_t total = 0;
  while (total < max_events) {
    const size_t want = max_events - total < kinema::kPollChunk ? max_events - total : kinema::kPollChunk;
    const size_t n = engine->engine.poll(chunk, want);
    for (size_t i = 0; i < n; ++i) {
      engine->seen.observe(chunk[i]);
      out[total + i] = kinema::to_c(chunk[i]);
    }
    total += n;
    if (n < want) break;
  }
  return total;
}

void kinema_set_callback(kinema_engine* engine, kinema_event_callback callback, void* context) {
  engine->callback = callback;
  engine->callback_context = context;
  if (callback != nullptr) {
    engine->engine.pipeline().set_callback(&kinema_engine::trampoline, engine);
  } else {
    engine->engine.pipeline().set_callback(nullptr, nullptr);
  }
}

void kinema_get_state(const kinema_engine* engine, kinema_state* state) {
  const kinema::Pipeline& p = engine->engine.pipeline();
  *state = kinema_state{};
  const kinema::Quat q = p.attitude();
  state->attitude_q[0] = q.w;
  state->attitude_q[1] = q.x;
  state->attitude_q[2] = q.y;
  state->attitude_q[3] = q.z;
  // The frame's gravity, at the latest accelerometer sample's own attitude:
  // accel minus it is the linear acceleration the detectors see. The reported
  // q runs half a sample ahead and would leave g |w| dt / 2 of it in a turn.
  kinema::put(p.gravity_device_mps2(), state->gravity_device_mps2);
#if KINEMA_WITH_ATTITUDE
  kinema::put(p.attitude_filter().bias_rps(), state->gyro_bias_rps);
  state->mag_disturbed = p.attitude_filter().mag_disturbed() ? 1 : 0;
#endif
  state->has_altitude = p.has_altitude() ? 1 : 0;
  state->altitude_m = p.has_altitude() ? p.altitude_m() : 0.0f;
  state->at_rest = p.at_rest() ? 1 : 0;
#if KINEMA_WITH_STEPS
  // The detector's own counter also holds steps counted without an event.
  const kinema::StepCounterState& steps = engine->engine.steps().state();
  state->step_count = steps.total;
  state->cadence_spm = steps.cadence_spm;
  state->distance_m = steps.distance_m;
  state->walking = steps.walking ? 1 : 0;
#else
  state->step_count = engine->seen.step_count;
  state->cadence_spm = engine->seen.cadence_spm;
#endif
  state->activity_label = engine->seen.activity_label;
  state->activity_confidence = engine->seen.activity_confidence;
  state->vertical_state = engine->seen.vertical_state;
  state->floors = engine->seen.floors;
  const kinema::PipelineStats& st = p.stats();
  state->imu_samples = static_cast<uint32_t>(st.imu_samples);
  state->baro_samples = static_cast<uint32_t>(st.baro_samples);
  state->rejected = static_cast<uint32_t>(st.rejected);
  state->gaps = static_cast<uint32_t>(st.gaps);
}

uint32_t kinema_step_count(const kinema_engine* engine) {
#if KINEMA_WITH_STEPS
  return engine->engine.steps().state().total;
#else
  return engine->seen.step_count;
#endif
}

void kinema_attitude(const kinema_engine* engine, float q_wxyz[4]) {
  const kinema::Quat q = engine->engine.pipeline().attitude();
  q_wxyz[0] = q.w;
  q_wxyz[1] = q.x;
  q_wxyz[2] = q.y;
  q_wxyz[3] = q.z;
}

}  // extern "C"
