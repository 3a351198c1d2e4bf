// kinema — the whole engine in one object: the pipeline with every detector
// the build includes riding on it. This is what a product embeds (the C API
// and the firmware image wrap it) and what `kinema events` runs, so both see
// the same engine. Core rules: fixed memory, no exceptions, no heap.
//
// Detectors join by (1) a member and a settings field below, (2) a line in
// the constructor that adds it to the pipeline, (3) their final state in the
// END summary (apps/kinema/cmd_events.cpp).
#pragma once
#include "engine/pipeline.hpp"

namespace kinema {

struct MotionEngineSettings {
  PipelineSettings pipeline;
  // detector settings: one field per detector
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
  const MotionEngineSettings& settings() const { return settings_; }
  // detector accessors: one per detector

 private:
  MotionEngineSettings settings_;
  Pipeline pipeline_;
  // detector members: one per detector
};

}  // namespace kinema
