// kinema — what a kinema_engine (kinema.h) is: MotionEngine plus the C API's
// own bits, all in the caller's storage. C++ firmware can size a static
// buffer with sizeof(kinema_engine) from here (apps/firmware/ does); C callers
// ask kinema_storage_size() at run time.
#pragma once
#include <cstdint>

#include "apps/embedded/kinema.h"
#include "apps/embedded/motion_engine.hpp"

namespace kinema {

/// State the C API reads from delivered events, for detectors that publish it
/// only so (and the step counter in a build without the step detector).
struct EventState {
  uint16_t activity_label = 0xFFFF;  ///< 0xFFFF: no ACTIVITY event yet
  float activity_confidence = 0.0f;
  uint8_t vertical_state = KINEMA_VERTICAL_LEVEL;
  int32_t floors = 0;
  uint32_t step_count = 0;
  float cadence_spm = 0.0f;

  void observe(const Event& e) {
    switch (e.cls) {
      case EventClass::kActivity:
        activity_label = e.activity.label;
        activity_confidence = e.activity.confidence;
        break;
      case EventClass::kVertical:
        vertical_state = static_cast<uint8_t>(e.vertical.state);
        break;
      case EventClass::kFloor:
        floors += e.floor.delta;
        break;
      case EventClass::kStep:
        step_count = e.step.count;
        cadence_spm = e.step.cadence_spm;
        break;
      default:
        break;
    }
  }
};

#if KINEMA_WITH_ACTIVITY
/// The C handle of a model in flash, for kinema_config::activity_model.
inline const kinema_activity_model* kinema_activity_model_of(const ActivityModel& model) {
  return reinterpret_cast<const kinema_activity_model*>(&model);
}
#endif

}  // namespace kinema

struct kinema_engine {
  explicit kinema_engine(const kinema::MotionEngineSettings& s) : engine(s) {}

  /// Pipeline callback while a C callback is set: translate, observe, forward.
  static void trampoline(const kinema::Event& e, void* context);

  kinema::MotionEngine engine;
  kinema::EventState seen;
  kinema_event_callback callback = nullptr;
  void* callback_context = nullptr;
};
