// libFuzzer target: any byte string, decoded (pipeline_fuzz_format.hpp) into
// a stream of IMU (6-, 9-axis, accelerometer-only) and barometer samples,
// rate changes, resets and ends of stream with time steps sane and hostile
// and values up to NaN, Inf, FLT_MAX and denormals, fed to the whole engine
// (MotionEngine, or the C API over it) with every detector and a shipped
// activity model (or one made not to fit), the settings a user or a firmware
// integrator chooses (the CLI's detector options, kinema_config, the
// settings structs' switches and gates) at their defaults or at the ends of
// their documented ranges (pipeline_fuzz_format.hpp). Besides crashes, hangs and
// ASan/UBSan reports, it aborts when the engine breaks its own contracts:
//   - every event's t_emit >= t, payload values finite and in their ranges
//     (cadence >= 0, confidence in [0, 1], labels below the class count,
//     enums valid, floor deltas +-1, gap durations > 0), and t_emit no later
//     than the latest stamp pushed;
//   - per stream (since a reset), STEP counts rise by at least one from
//     event to event, and STEP, GESTURE, VERTICAL, FLOOR and ACTIVITY events
//     come in time order per class;
//   - the step counter and the stride distance never decrease;
//   - at most kMaxEventsPerCall events per call;
//   - the attitude a unit quaternion, the gravity, altitude and every other
//     state a finite number after every call.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>

#include "apps/embedded/kinema.h"
#include "apps/embedded/kinema_engine.hpp"
#include "apps/embedded/motion_engine.hpp"
#include "models/hapt-waist.inc"
#include "models/spsw-phone.inc"
#include "models/spsw-watch.inc"
#include "tests/fuzz/pipeline_fuzz_format.hpp"

namespace kinema::fuzz {
namespace {

/// Most events one call may emit: a refusal or a gap, REST / MOTION, a few
/// steps of a walk's confirmation, a gesture, a vertical change and a floor.
constexpr int kMaxEventsPerCall = 16;
/// How far a reported attitude may be from a unit quaternion.
constexpr float kUnitTolerance = 1e-3f;

[[noreturn]] void fail(const char* what, const Event& e) {
  std::fprintf(stderr, "pipeline_fuzz: %s (%s t %lld t_emit %lld)\n", what, event_class_name(e.cls),
               static_cast<long long>(e.t_us), static_cast<long long>(e.t_emit_us));
  std::abort();
}
[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "pipeline_fuzz: %s\n", what);
  std::abort();
}
void require(bool ok, const char* what) {
  if (!ok) fail(what);
}
bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}
  bool empty() const { return p_ == end_; }
  uint8_t u8() { return p_ < end_ ? *p_++ : 0; }
  int16_t i16() {
    const uint16_t lo = u8(), hi = u8();
    return static_cast<int16_t>(static_cast<uint16_t>(lo | hi << 8));
  }
  int64_t i64() {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(u8()) << (8 * i);
    return static_cast<int64_t>(v);
  }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

float hostile_value(int index) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float values[kHostileCount] = {
      std::numeric_limits<float>::quiet_NaN(), kInf, -kInf, std::numeric_limits<float>::max(),
      -std::numeric_limits<float>::max(), std::numeric_limits<float>::denorm_min(), 1e-40f,
      std::numeric_limits<float>::min(), 1e30f, -1e30f, 0.0f, -0.0f, 319.9f, 69.9f, 99.99f, 1200.01f};
  return values[index % kHostileCount];
}

/// A copy of a shipped model with one thing that does not fit.
ActivityModel misfit(const ActivityModel& m, int how) {
  ActivityModel out = m;
  switch (how) {
    case kMisfitRateZero: out.features.rate_hz = 0.0f; break;
    case kMisfitRateNaN: out.features.rate_hz = std::numeric_limits<float>::quiet_NaN(); break;
    case kMisfitRateHuge: out.features.rate_hz = 1e9f; break;
    case kMisfitRateTiny: out.features.rate_hz = 1e-3f; break;
    case kMisfitWindowZero: out.features.window_s = 0.0f; break;
    case kMisfitWindowHuge: out.features.window_s = 1e6f; break;
    case kMisfitWindowNaN: out.features.window_s = std::numeric_limits<float>::quiet_NaN(); break;
    case kMisfitHopZero: out.features.hop_s = 0.0f; break;
    case kMisfitHopHuge: out.features.hop_s = 1e6f; break;
    case kMisfitHopNegative: out.features.hop_s = -0.32f; break;
    case kMisfitFeatureCount: out.features.feature_count = static_cast<uint16_t>(m.features.feature_count + 1); break;
    case kMisfitVersion: out.features.version = static_cast<uint16_t>(m.features.version + 1); break;
    case kMisfitClassCount: out.class_count = kMaxActivityClasses + 1; break;
    case kMisfitStrideHuge: out.window_stride_hops = 255; break;
    case kMisfitConfirmHuge: out.confirm_windows = 255; break;
    default: break;
  }
  return out;
}

/// The contract checks on the events of one stream.
class Checker {
 public:
  void restart() {
    for (int64_t& t : last_t_) t = INT64_MIN;
    last_step_count_ = 0;
    last_total_ = 0;
    last_distance_m_ = 0.0f;
  }
  /// Starts counting the events of one call (or one drain of the queue: at
  /// most its capacity and the overflow's ERROR).
  void begin_call(int limit = kMaxEventsPerCall) {
    events_ = 0;
    limit_ = limit;
  }
  /// With PIPELINE_FUZZ_STATS set: events per class on stderr (to see what a seed reaches).
  void print_stats() const {
    if (std::getenv("PIPELINE_FUZZ_STATS") == nullptr) return;
    for (int c = 0; c < kClasses; ++c) {
      std::fprintf(stderr, "%s %u%s", event_class_name(static_cast<EventClass>(c)), per_class_[c],
                   c + 1 < kClasses ? ", " : "\n");
    }
  }
  void set_class_count(int n) { class_count_ = n; }
  /// A sample stamped t_us is being pushed (accepted or not).
  void pushing(int64_t t_us) {
    if (!pushed_ || t_us > latest_pushed_us_) latest_pushed_us_ = t_us;
    pushed_ = true;
  }

  void on_event(const Event& e) {
    if (trace_) {
      std::fprintf(stderr, "  -> %s t %lld t_emit %lld\n", event_class_name(e.cls), static_cast<long long>(e.t_us),
                   static_cast<long long>(e.t_emit_us));
    }
    ++per_class_[static_cast<int>(e.cls) % kClasses];
    if (++events_ > limit_) fail("too many events in one call", e);
    if (e.t_emit_us < e.t_us) fail("t_emit before t", e);
    if (!pushed_ || e.t_emit_us > latest_pushed_us_) fail("t_emit after every stamp pushed", e);
    switch (e.cls) {
      case EventClass::kGap:
        if (e.gap.duration_us <= 0) fail("gap of no duration", e);
        if (static_cast<uint8_t>(e.gap.sensor) > static_cast<uint8_t>(SensorId::kBaro)) fail("gap sensor", e);
        break;
      case EventClass::kError:
        if (e.error.count == 0) fail("error counts nothing", e);
        if (static_cast<uint8_t>(e.error.code) > static_cast<uint8_t>(ErrorCode::kQueueOverflow)) fail("error code", e);
        break;
      case EventClass::kRest:
      case EventClass::kMotion:
        break;
      case EventClass::kStep:
        if (e.step.count <= last_step_count_) fail("step count did not rise", e);
        last_step_count_ = e.step.count;
        if (!(std::isfinite(e.step.cadence_spm) && e.step.cadence_spm >= 0.0f)) fail("step cadence", e);
        in_order(e);
        break;
      case EventClass::kGesture:
        if (static_cast<uint8_t>(e.gesture.kind) > static_cast<uint8_t>(GestureKind::kFlick)) fail("gesture kind", e);
        if (static_cast<uint8_t>(e.gesture.direction) > static_cast<uint8_t>(Direction::kNegZ)) fail("direction", e);
        if (!(std::isfinite(e.gesture.intensity) && e.gesture.intensity >= 0.0f)) fail("gesture intensity", e);
        in_order(e);
        break;
      case EventClass::kVertical:
        if (static_cast<uint8_t>(e.vertical.state) > static_cast<uint8_t>(VerticalState::kDescending)) fail("state", e);
        if (static_cast<uint8_t>(e.vertical.via) > static_cast<uint8_t>(VerticalVia::kElevator)) fail("via", e);
        if (!std::isfinite(e.vertical.altitude_m)) fail("vertical altitude", e);
        in_order(e);
        break;
      case EventClass::kFloor:
        if (e.floor.delta != 1 && e.floor.delta != -1) fail("floor delta", e);
        if (static_cast<uint8_t>(e.floor.via) > static_cast<uint8_t>(VerticalVia::kElevator)) fail("floor via", e);
        if (!std::isfinite(e.floor.altitude_m)) fail("floor altitude", e);
        in_order(e);
        break;
      case EventClass::kActivity:
        if (e.activity.label >= class_count_) fail("activity label", e);
        if (!(e.activity.confidence >= 0.0f && e.activity.confidence <= 1.0f)) fail("activity confidence", e);
        in_order(e);
        break;
      default:
        fail("event class", e);
    }
  }

  /// The step counter's state: it never goes back within a stream, and each
  /// step adds a step length within the stride model's bounds for the
  /// user's height (StepDetectorSettings: min_ and max_step_length_per_height).
  void steps(uint32_t total, float distance_m, float cadence_spm, const StepDetectorSettings& s) {
    require(total >= last_total_, "step total went back");
    require(std::isfinite(distance_m) && distance_m >= last_distance_m_, "distance went back or not finite");
    require(std::isfinite(cadence_spm) && cadence_spm >= 0.0f, "cadence not finite");
    const double steps = static_cast<double>(total - last_total_);
    const double added_m = static_cast<double>(distance_m) - last_distance_m_;
    // Float sums: each step rounds by half an ulp of the distance.
    const float ulp_m = std::nextafter(distance_m, std::numeric_limits<float>::infinity()) - distance_m;
    const double slack_m = steps * ulp_m + 1e-5;
    if (added_m > steps * s.max_step_length_per_height * s.user_height_m * (1.0 + 1e-5) + slack_m ||
        added_m < steps * s.min_step_length_per_height * s.user_height_m * (1.0 - 1e-5) - slack_m) {
      std::fprintf(stderr, "%g steps added %g m (height %g m)\n", steps, added_m, s.user_height_m);
      fail("step length outside the stride model's bounds");
    }
    last_total_ = total;
    last_distance_m_ = distance_m;
  }

 private:
  void in_order(const Event& e) {
    int64_t& last = last_t_[static_cast<int>(e.cls)];
    if (e.t_us < last) fail("event before the previous one of its class", e);
    last = e.t_us;
  }

  static constexpr int kClasses = static_cast<int>(EventClass::kFloor) + 1;
  int64_t last_t_[kClasses];
  uint32_t per_class_[kClasses] = {};
  uint32_t last_step_count_ = 0;
  uint32_t last_total_ = 0;
  float last_distance_m_ = 0.0f;
  bool trace_ = std::getenv("PIPELINE_FUZZ_TRACE") != nullptr;
  bool pushed_ = false;
  int64_t latest_pushed_us_ = 0;
  int events_ = 0;
  int limit_ = kMaxEventsPerCall;
  int class_count_ = 0;
};

/// The C event back as the engine's (the C API translates field by field).
Event from_c(const kinema_event& c) {
  Event e;
  e.cls = static_cast<EventClass>(c.cls);
  e.t_us = c.t_us;
  e.t_emit_us = c.t_emit_us;
  switch (e.cls) {
    case EventClass::kGap: e.gap = GapPayload{static_cast<SensorId>(c.u.gap.sensor), c.u.gap.duration_us}; break;
    case EventClass::kError:
      e.error = ErrorPayload{static_cast<SensorId>(c.u.error.sensor), static_cast<ErrorCode>(c.u.error.code),
                             c.u.error.count};
      break;
    case EventClass::kStep: e.step = StepPayload{c.u.step.count, c.u.step.cadence_spm}; break;
    case EventClass::kGesture:
      e.gesture = GesturePayload{static_cast<GestureKind>(c.u.gesture.kind),
                                 static_cast<Direction>(c.u.gesture.direction), c.u.gesture.duration_ms,
                                 c.u.gesture.intensity_mps2};
      break;
    case EventClass::kVertical:
      e.vertical = VerticalPayload{static_cast<VerticalState>(c.u.vertical.state),
                                   static_cast<VerticalVia>(c.u.vertical.via), c.u.vertical.vertical_speed_mmps,
                                   c.u.vertical.altitude_m};
      break;
    case EventClass::kFloor:
      e.floor = FloorPayload{c.u.floor.delta, static_cast<VerticalVia>(c.u.floor.via), c.u.floor.altitude_m};
      break;
    case EventClass::kActivity: e.activity = ActivityPayload{c.u.activity.label, c.u.activity.confidence}; break;
    default: break;
  }
  return e;
}

/// One engine, through MotionEngine or through the C API, with its checks.
class Harness {
 public:
  Harness(const MotionEngineSettings& settings, const ActivityModel* model, bool use_mag, bool c_api,
          Delivery delivery)
      : c_api_(c_api), delivery_(delivery) {
    checker_.restart();
    if (c_api_) {
      kinema_config config;
      kinema_config_init(&config);
      config.imu_rate_hz = settings.pipeline.imu_rate_hz;
      config.emit_rest_motion = settings.pipeline.emit_rest_motion ? 1 : 0;
      config.use_magnetometer = use_mag ? 1 : 0;
      config.reference_pressure_hpa = settings.pipeline.altitude.reference_pressure_hpa;
      config.activity_model = model != nullptr ? kinema_activity_model_of(*model) : nullptr;
      static_assert(sizeof(c_storage_) >= sizeof(kinema_engine), "storage");
      c_ = kinema_create(c_storage_, sizeof c_storage_, &config);
      require(c_ != nullptr, "kinema_create refused a valid configuration");
      if (delivery_ == kDeliveryCallback) kinema_set_callback(c_, &Harness::c_callback, this);
      engine_ = &c_->engine;
    } else {
      engine_ = new (cpp_storage_) MotionEngine(settings);
      if (delivery_ == kDeliveryCallback) engine_->pipeline().set_callback(&Harness::callback, this);
    }
    checker_.set_class_count(engine_->activity().enabled() ? engine_->activity().model()->class_count : 0);
  }
  ~Harness() {
    checker_.print_stats();
    if (c_api_) {
      kinema_destroy(c_);
    } else {
      engine_->~MotionEngine();
    }
  }
  Harness(const Harness&) = delete;
  Harness& operator=(const Harness&) = delete;

  /// Samples pushed so far (IMU and barometer).
  int pushes() const { return pushes_; }

  void push_imu(const ImuSample& s) {
    ++pushes_;
    if (trace_) {
      std::fprintf(stderr, "imu t %lld a %g %g %g g %g %g %g m %g %g %g gyro %d mag %d\n",
                   static_cast<long long>(s.t_us), s.accel_mps2.x, s.accel_mps2.y, s.accel_mps2.z, s.gyro_rps.x,
                   s.gyro_rps.y, s.gyro_rps.z, s.mag_ut.x, s.mag_ut.y, s.mag_ut.z, s.has_gyro, s.has_mag);
    }
    checker_.begin_call();
    checker_.pushing(s.t_us);
    if (c_api_) {
      kinema_imu_sample c{};
      c.t_us = s.t_us;
      put(s.accel_mps2, c.accel_mps2);
      put(s.gyro_rps, c.gyro_rps);
      put(s.mag_ut, c.mag_ut);
      c.has_gyro = s.has_gyro ? 1 : 0;
      c.has_mag = s.has_mag ? 1 : 0;
      const int accepted = kinema_push_imu(c_, &c);
      require(accepted == 0 || accepted == 1, "kinema_push_imu returned neither 0 nor 1");
    } else {
      engine_->push_imu(s);
    }
    after_call();
  }
  void push_baro(const BaroSample& s) {
    ++pushes_;
    if (trace_) std::fprintf(stderr, "baro t %lld p %g\n", static_cast<long long>(s.t_us), s.pressure_hpa);
    checker_.begin_call();
    checker_.pushing(s.t_us);
    if (c_api_) {
      const int accepted = kinema_push_baro(c_, s.t_us, s.pressure_hpa);
      require(accepted == 0 || accepted == 1, "kinema_push_baro returned neither 0 nor 1");
    } else {
      engine_->push_baro(s);
    }
    after_call();
  }
  void finish() {
    if (trace_) std::fprintf(stderr, "finish\n");
    checker_.begin_call();
    engine_->pipeline().finish();
    after_call();
  }
  void reset() {
    if (trace_) std::fprintf(stderr, "reset\n");
    if (c_api_) {
      kinema_reset(c_);
    } else {
      engine_->reset();
    }
    checker_.restart();
    check_state();
  }

 private:
  static void put(const Vec3& v, float out[3]) {
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
  }
  static void callback(const Event& e, void* self) { static_cast<Harness*>(self)->checker_.on_event(e); }
  static void c_callback(const kinema_event* e, void* self) { static_cast<Harness*>(self)->checker_.on_event(from_c(*e)); }

  void poll() {
    const size_t chunk = delivery_ == kDeliveryPollSmall ? 3 : kPollBuffer;
    if (c_api_) {
      kinema_event out[kPollBuffer];
      size_t n;
      while ((n = kinema_poll(c_, out, chunk)) > 0) {
        for (size_t i = 0; i < n; ++i) checker_.on_event(from_c(out[i]));
      }
    } else {
      Event out[kPollBuffer];
      size_t n;
      while ((n = engine_->poll(out, chunk)) > 0) {
        for (size_t i = 0; i < n; ++i) checker_.on_event(out[i]);
      }
    }
  }

  void after_call() {
    if (delivery_ == kDeliveryPollEach || delivery_ == kDeliveryPollSmall) {
      poll();
    } else if (delivery_ == kDeliveryPollRare && ++calls_ % kRarePollCalls == 0) {
      checker_.begin_call(static_cast<int>(Pipeline::kQueueCapacity) + 1);
      poll();
    }
    check_state();
  }

  void check_state() {
    const Pipeline& p = engine_->pipeline();
    const Quat q = p.attitude();
    require(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z),
            "attitude not finite");
    const float norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!(std::fabs(norm - 1.0f) < kUnitTolerance)) {
      std::fprintf(stderr, "q %g %g %g %g\n", q.w, q.x, q.y, q.z);
      fail("attitude not a unit quaternion");
    }
    const ImuFrame& f = p.last_frame();
    require(finite(f.gravity_device_mps2) && finite(f.linear_accel_world_mps2), "frame not finite");
    require(std::isfinite(f.dt_s) && f.dt_s >= 0.0f, "frame dt not finite");
    require(std::isfinite(p.imu_period_s()) && p.imu_period_s() > 0.0f, "imu period not positive");
    require(!p.has_altitude() || std::isfinite(p.altitude_m()), "altitude not finite");
    require(finite(p.attitude_filter().bias_rps()), "gyro bias not finite");
    const VerticalMotion& v = engine_->vertical();
    require(std::isfinite(v.altitude_m()) && std::isfinite(v.vertical_speed_mps()), "vertical state not finite");
    const ActivityClassifier& a = engine_->activity();
    if (a.enabled() && a.windows() > 0) {
      float sum = 0.0f;
      for (int c = 0; c < a.model()->class_count; ++c) {
        const float pc = a.probabilities()[c];
        require(pc >= 0.0f && pc <= 1.0f + kUnitTolerance, "activity probability out of [0, 1]");
        sum += pc;
      }
      require(std::fabs(sum - 1.0f) < 1e-2f, "activity probabilities do not sum to 1");
    }
    const StepCounterState& s = engine_->steps().state();
    checker_.steps(s.total, s.distance_m, s.cadence_spm, engine_->steps().settings());
    if (c_api_) {
      kinema_state st;
      kinema_get_state(c_, &st);
      require(st.step_count == s.total, "C state's step count");
      for (float x : st.attitude_q) require(std::isfinite(x), "C attitude not finite");
      for (float x : st.gravity_device_mps2) require(std::isfinite(x), "C gravity not finite");
      require(std::isfinite(st.altitude_m) && std::isfinite(st.activity_confidence) && std::isfinite(st.cadence_spm) &&
                  std::isfinite(st.distance_m),
              "C state not finite");
    }
  }

  static constexpr size_t kPollBuffer = 16;
  bool c_api_;
  Delivery delivery_;
  Checker checker_;
  kinema_engine* c_ = nullptr;
  MotionEngine* engine_ = nullptr;
  alignas(KINEMA_STORAGE_ALIGN) unsigned char c_storage_[sizeof(kinema_engine)];
  alignas(MotionEngine) unsigned char cpp_storage_[sizeof(MotionEngine)];
  unsigned calls_ = 0;
  int pushes_ = 0;
  /// PIPELINE_FUZZ_TRACE set: every call on stderr (to turn a finding into a test).
  bool trace_ = std::getenv("PIPELINE_FUZZ_TRACE") != nullptr;
};

const ActivityModel* shipped_model(int choice) {
  switch (choice) {
    case kModelHaptWaist: return &models::hapt_waist::kModel;
    case kModelSpswPhone: return &models::spsw_phone::kModel;
    case kModelSpswWatch: return &models::spsw_watch::kModel;
    default: return nullptr;
  }
}

/// Wrapping addition: the harness itself must not overflow; the engine gets
/// whatever int64 comes out.
int64_t add_wrapping(int64_t t, int64_t d) {
  return static_cast<int64_t>(static_cast<uint64_t>(t) + static_cast<uint64_t>(d));
}

int64_t period_us(float rate_hz) {
  return static_cast<int64_t>(std::llround(1e6 / (rate_hz > 0.0f ? rate_hz : kDefaultStreamRateHz)));
}

int64_t step_us(int step, int64_t period) {
  if (step <= kStepJitterLast) return period + period * (step - kStepExact) / 20;
  switch (step) {
    case kStepDouble: return 2 * period;
    case kStepGap: return period * 11 / 2;
    case kStepSame: return 0;
    case kStepBack: return -period;
    case kStepMicro: return 1;
    case kStepLongGap: return 2000000;
    case kStepHugeJump: return int64_t{1} << 40;
    default: return 0;  // kStepAbsolute: handled by the caller
  }
}

/// The CLI's detector options from header[4] (pipeline_fuzz_format.hpp).
void apply_cli_options(uint8_t h4, MotionEngineSettings& settings) {
  settings.steps.user_height_m = kUserHeightsM[h4 & 0x03];
  settings.gestures.sensitivity = kGestureSensitivities[h4 >> 2 & 0x03];
  settings.vertical.floor_height_m = kFloorHeightsM[h4 >> 4 & 0x03];
  settings.activity.report_interval_s = kActivityEveryS[h4 >> 6 & 0x03];
}

/// A firmware integrator's settings from header[5].
void apply_integrator_settings(uint8_t h5, MotionEngineSettings& settings) {
  settings.pipeline.altitude.reference_pressure_hpa = kReferencePressuresHpa[h5 & 0x03];
  StepDetectorSettings& steps = settings.steps;
  constexpr auto kLongestRun = static_cast<uint8_t>(StepDetector::kMaxRun - 1);
  switch (h5 >> 2 & 0x03) {
    case kStepGateShortest:
      steps.min_regular_steps = steps.resume_regular_steps = 2;
      steps.signal = StepSignal::kVertical;
      break;
    case kStepGateLongest:
      steps.min_regular_steps = steps.resume_regular_steps = kLongestRun;
      steps.signal = StepSignal::kMagnitude;
      break;
    case kStepGateWide:
      steps.min_regular_steps = kLongestRun;
      steps.resume_regular_steps = 2;
      break;
    default: break;
  }
  ActivityClassifierSettings& activity = settings.activity;
  switch (h5 >> 4 & 0x03) {
    case kDecisionQuickest:
      activity.confirm_windows = 1;
      activity.smoothing_windows = 1;
      activity.window_stride_hops = 1;
      activity.use_transitions = false;
      activity.stagger_mlp_members = false;
      break;
    case kDecisionSlowest:
      activity.confirm_windows = 255;
      activity.smoothing_windows = ActivityClassifier::kMaxSmoothingWindows;
      activity.window_stride_hops = 255;
      break;
    case kDecisionSmoothed: activity.smoothing_windows = ActivityClassifier::kMaxSmoothingWindows; break;
    default: break;
  }
  if ((h5 & kAttitudeEverySampleBit) != 0) {
    settings.pipeline.attitude.slow_loop_rate_hz = 0.0f;
    settings.pipeline.attitude.latency_compensation_periods = 0.0f;
  }
  if ((h5 & kStreamEndsBit) != 0) {
    settings.pipeline.rate_relearn_gaps = 0;
    settings.vertical.max_floor_events_per_sample = 1;
    settings.pipeline.attitude.motion_bias_estimation = false;
    settings.pipeline.attitude.rest_bias_estimation = false;
    // > 1 turns them off (StepDetectorSettings).
    steps.early_min_step_correlation = 2.0f;
    steps.swing_min_stride_correlation = 2.0f;
  }
}

void run(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const uint8_t h0 = in.u8(), h1 = in.u8(), h2 = in.u8(), h3 = in.u8(), h4 = in.u8(), h5 = in.u8();
  MotionEngineSettings settings;
  apply_cli_options(h4, settings);
  apply_integrator_settings(h5, settings);
  settings.pipeline.imu_rate_hz = kRatesHz[h0 & 0x07];
  const bool use_mag = (h0 & 0x08) != 0;
  settings.pipeline.attitude.use_magnetometer = use_mag;
  settings.pipeline.emit_rest_motion = (h0 & 0x10) != 0;
  const auto delivery = static_cast<Delivery>((h0 >> 5) & 0x03);
  const bool c_api = (h0 & 0x80) != 0;
  const ActivityModel* model = shipped_model(h1 & 0x03);
  ActivityModel misfitted;
  if (model != nullptr && (h1 >> 2 & 0x0F) != kMisfitNone) {
    misfitted = misfit(*model, h1 >> 2 & 0x0F);
    model = &misfitted;
  }
  settings.activity.model = model;
  int64_t period = period_us(kRatesHz[h2 % kRateCount]);
  int64_t t = kStartTimesUs[h3 % kStartTimeCount];

  Harness harness(settings, model, use_mag, c_api, delivery);
  if (std::getenv("PIPELINE_FUZZ_TRACE") != nullptr) {
    std::fprintf(stderr, "imu_rate_hz %g mag %d rest_motion %d delivery %d c_api %d model %d misfit %d period_us %lld\n",
                 settings.pipeline.imu_rate_hz, use_mag, settings.pipeline.emit_rest_motion, delivery, c_api, h1 & 3,
                 h1 >> 2 & 0x0F, static_cast<long long>(period));
    std::fprintf(stderr,
                 "height_m %g sensitivity %g floor_m %g activity_every_s %g reference_hpa %g step_gate %d decision %d "
                 "attitude_every_sample %d stream_ends %d\n",
                 settings.steps.user_height_m, settings.gestures.sensitivity, settings.vertical.floor_height_m,
                 settings.activity.report_interval_s, settings.pipeline.altitude.reference_pressure_hpa, h5 >> 2 & 3,
                 h5 >> 4 & 3, (h5 & kAttitudeEverySampleBit) != 0, (h5 & kStreamEndsBit) != 0);
  }
  ImuSample last;
  last.accel_mps2 = {0.0f, 0.0f, 9.81f};
  while (!in.empty() && harness.pushes() < kMaxPushes) {
    const uint8_t op = in.u8();
    const int kind = op & kOpKindMask;
    const int step = op >> kOpStepShift;
    int hostile_slot = -1;
    float hostile = 0.0f;
    if ((op & kOpHostileBit) != 0) {
      const uint8_t hb = in.u8();
      hostile_slot = hb & 0x0F;
      hostile = hostile_value(hb >> 4);
    }
    if (kind == kOpImu6 || kind == kOpImu9 || kind == kOpAccel || kind == kOpBaro) {
      t = step == kStepAbsolute ? in.i64() : add_wrapping(t, step_us(step, period));
    }
    const int64_t t_sample = hostile_slot > kHostilePressureSlot ? (hostile_slot & 1 ? INT64_MAX : INT64_MIN) : t;
    switch (kind) {
      case kOpImu6:
      case kOpImu9:
      case kOpAccel: {
        ImuSample s;
        s.t_us = t_sample;
        float v[9] = {};
        const int n = kind == kOpImu9 ? 9 : kind == kOpImu6 ? 6 : 3;
        for (int i = 0; i < n; ++i) {
          const float lsb = i < 3 ? kLsbAccelMps2 : i < 6 ? kLsbGyroRps : kLsbMagUt;
          v[i] = static_cast<float>(in.i16()) * lsb;
        }
        if (hostile_slot >= 0 && hostile_slot < 9) v[hostile_slot] = hostile;
        s.accel_mps2 = {v[0], v[1], v[2]};
        s.gyro_rps = {v[3], v[4], v[5]};
        s.mag_ut = {v[6], v[7], v[8]};
        s.has_gyro = kind != kOpAccel;
        s.has_mag = kind == kOpImu9 || (kind == kOpAccel && hostile_slot >= 6 && hostile_slot < 9);
        harness.push_imu(s);
        last = s;
        break;
      }
      case kOpBaro: {
        BaroSample b;
        b.t_us = t_sample;
        b.pressure_hpa = kPressureOffsetHpa + static_cast<float>(in.i16()) * kLsbPressureHpa;
        if (hostile_slot == kHostilePressureSlot) b.pressure_hpa = hostile;
        harness.push_baro(b);
        break;
      }
      case kOpRate:
        period = period_us(kRatesHz[in.u8() % kRateCount]);
        break;
      case kOpReset:
        harness.reset();
        break;
      case kOpFinish:
        harness.finish();
        break;
      case kOpRepeat: {
        const int n = in.u8() + 1;
        for (int i = 0; i < n && harness.pushes() < kMaxPushes; ++i) {
          t = add_wrapping(t, period);
          last.t_us = t;
          harness.push_imu(last);
        }
        break;
      }
      default:
        break;
    }
  }
  harness.finish();
}

}  // namespace
}  // namespace kinema::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kinema::fuzz::run(data, size);
  return 0;
}
