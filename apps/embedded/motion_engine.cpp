#include "apps/embedded/motion_engine.hpp"

namespace kinema {

MotionEngine::MotionEngine(const MotionEngineSettings& settings)
    : settings_(settings), pipeline_(settings.pipeline) {
  // detectors: pipeline_.add_detector(&member);
}

}  // namespace kinema
