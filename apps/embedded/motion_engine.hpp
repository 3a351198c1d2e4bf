// kinema — the whole engine in one object: the pipeline with every detector
// the build includes riding on it. This is what a product embeds (the C API
// and the firmware image wrap it) and what `kinema events` runs, so both see
// the same engine. Core rules: fixed memory, no exceptions, no heap.
//
// Detectors join by (1) a member and a settings field below, (2) its
// initialiser and a line in the constructor that adds it to the pipeline,
// (3) their final state in the END summary (apps/kinema/cmd_events.cpp).
#pragma once
#include "engine/pipeline.hpp"

// build configuration: what a product leaves out at compile time. Each
// KINEMA_WITH_* is 1 (compiled in) or 0; CMake sets them from the options of
// the same name (apps/CMakeLists.txt, all ON by default); a build without
// CMake gets everything. A detector's #include, settings field, accessor,
// member and add_detector line sit inside `#if KINEMA_WITH_<NAME>`, and code
// outside the core (C API, CLI) tests the same macro before using them.
// MAG and BARO are inputs: without them the C API drops magnetometer readings
// and barometer samples (so the barometric code is not linked).
#ifndef KINEMA_WITH_STEPS
#define KINEMA_WITH_STEPS 1
#endif
#ifndef KINEMA_WITH_GESTURES
#define KINEMA_WITH_GESTURES 1
#endif
#ifndef KINEMA_WITH_VERTICAL
#define KINEMA_WITH_VERTICAL 1
#endif
#ifndef KINEMA_WITH_ACTIVITY
#define KINEMA_WITH_ACTIVITY 1
#endif
#ifndef KINEMA_WITH_MAG
#define KINEMA_WITH_MAG 1
#endif
#ifndef KINEMA_WITH_BARO
#define KINEMA_WITH_BARO 1
#endif
#if KINEMA_WITH_STEPS
#include "features/step_detector.hpp"
#endif
#if KINEMA_WITH_GESTURES
#include "features/gesture_detector.hpp"
#endif
#if KINEMA_WITH_VERTICAL
#include "features/vertical_motion.hpp"
#endif
#if KINEMA_WITH_ACTIVITY
#include "classifiers/activity_classifier.hpp"
#endif

namespace kinema {

struct MotionEngineSettings {
  PipelineSettings pipeline;
  // detector settings: one field per detector
#if KINEMA_WITH_ACTIVITY
  /// The model comes in here (activity.model): flash data or a host loader's.
  ActivityClassifierSettings activity;
#endif
#if KINEMA_WITH_GESTURES
  GestureDetectorSettings gestures;
#endif
#if KINEMA_WITH_VERTICAL
  VerticalMotionSettings vertical;
#endif
#if KINEMA_WITH_STEPS
  StepDetectorSettings steps;
#endif
};

class MotionEngine {
 public:
  explicit MotionEngine(const MotionEngineSettings& settings = {});
  MotionEngine(const MotionEngine&) = delete;
  MotionEngine& operator=(const MotionEngine&) = delete;

  bool push_imu(const ImuSample& s) { return pipeline_.push_imu(s); }
  bool push_baro(const BaroSample& s) { return pipeline_.push_baro(s); }
  size_t poll(Event* out, size_t max_events) { return pipeline_.poll(out, max_events); }
  void reset() { pipeline_.reset(); }

  Pipeline& pipeline() { return pipeline_; }
  const Pipeline& pipeline() const { return pipeline_; }
  // detector accessors: one per detector
#if KINEMA_WITH_ACTIVITY
  ActivityClassifier& activity() { return activity_; }
  const ActivityClassifier& activity() const { return activity_; }
#endif
#if KINEMA_WITH_GESTURES
  GestureDetector& gestures() { return gestures_; }
  const GestureDetector& gestures() const { return gestures_; }
#endif
#if KINEMA_WITH_VERTICAL
  VerticalMotion& vertical() { return vertical_; }
  const VerticalMotion& vertical() const { return vertical_; }
#endif
#if KINEMA_WITH_STEPS
  StepDetector& steps() { return steps_; }
  const StepDetector& steps() const { return steps_; }
#endif

 private:
  // Each component keeps its own settings: no copy of the whole here (on a
  // pedometer that copy was a fifth of the RAM).
  Pipeline pipeline_;
  // detector members: one per detector
#if KINEMA_WITH_ACTIVITY
  ActivityClassifier activity_;
#endif
#if KINEMA_WITH_GESTURES
  GestureDetector gestures_;
#endif
#if KINEMA_WITH_VERTICAL
  VerticalMotion vertical_;
#endif
#if KINEMA_WITH_STEPS
  StepDetector steps_;
#endif
};

}  // namespace kinema
