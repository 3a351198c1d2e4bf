#include "apps/embedded/motion_engine.hpp"

namespace kinema {

MotionEngine::MotionEngine(const MotionEngineSettings& settings)
    : pipeline_(settings.pipeline)
#if KINEMA_WITH_ACTIVITY
      , activity_(settings.activity)
#endif
#if KINEMA_WITH_GESTURES
      , gestures_(settings.gestures)
#endif
#if KINEMA_WITH_VERTICAL
      , vertical_(settings.vertical)
#endif
#if KINEMA_WITH_STEPS
      , steps_(settings.steps)
#endif
{
  // detectors: pipeline_.add_detector(&member);
#if KINEMA_WITH_ACTIVITY
  pipeline_.add_detector(&activity_);
#endif
#if KINEMA_WITH_GESTURES
  pipeline_.add_detector(&gestures_);
#endif
#if KINEMA_WITH_VERTICAL
  pipeline_.add_detector(&vertical_);
#endif
#if KINEMA_WITH_STEPS
  pipeline_.add_detector(&steps_);
#endif
}

}  // namespace kinema
