// kinema — the interface a detector (features/, classifiers/) implements to
// ride on the pipeline. The engine calls it once per accepted sample with the
// fused state; the detector emits events through the sink. Detectors own
// fixed-size state only (firmware rules). The stamps they see are in time
// order per sensor and within +-kMaxTimeStampUs (engine/pipeline.hpp), so
// that their own stamp arithmetic cannot overflow.
#pragma once
#include <cstdint>

#include "engine/event.hpp"
#include "engine/quaternion.hpp"
#include "engine/samples.hpp"

namespace kinema {

/// What the pipeline knows after fusing one IMU sample.
struct ImuFrame {
  const ImuSample* sample = nullptr;
  float dt_s = 0.0f;        ///< time since the previous IMU sample (nominal after a gap)
  /// Device -> ENU at the sample's stamp (6-axis when no magnetometer), the
  /// attitude to report (AttitudeFilter::quaternion()).
  Quat attitude;
  /// The reaction to gravity in the device frame, and the accelerometer less
  /// it in ENU, both in the attitude the accelerometer reading was taken in
  /// (AttitudeFilter::quaternion_at_sample(): not `attitude`, whose carry
  /// ahead would leave g |w| dt / 2 of spurious linear acceleration).
  Vec3 gravity_device_mps2;
  Vec3 linear_accel_world_mps2;
  bool at_rest = false;
  bool fused = false;       ///< false for accelerometer-only input (no gyroscope)
};

class EventSink {
 public:
  virtual void emit(const Event& e) = 0;

 protected:
  ~EventSink() = default;
};

class Detector {
 public:
  virtual void on_imu(const ImuFrame& frame, EventSink& sink) = 0;
  virtual void on_baro(const BaroSample& /*sample*/, float /*altitude_m*/, EventSink& /*sink*/) {}
  /// A hole in the stream: drop whatever depends on continuity.
  virtual void on_gap(int64_t /*t_us*/) {}
  /// The stream ended (end of a recording, device closed): close whatever
  /// episode is still open, emitting through the sink.
  virtual void on_end(int64_t /*t_us*/, EventSink& /*sink*/) {}
  virtual void reset() = 0;

 protected:
  ~Detector() = default;
};

}  // namespace kinema
