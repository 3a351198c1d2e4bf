// kinema — events: small tagged values the core emits. JSON is written only by
// the CLI (apps/); here an event is a class tag, two times and a payload.
#pragma once
#include <cstdint>

namespace kinema {

enum class EventClass : uint8_t {
  kGap,       ///< a sensor stream had a hole; filters were reset as needed
  kRest,      ///< the device came to rest
  kMotion,    ///< the device started moving
  kError,     ///< bad input reached the engine (sample skipped)
  kStep,      ///< later issues: step detector
  kActivity,  ///< activity classifier
  kGesture,   ///< shake / flick
  kVertical,  ///< ascending / descending / level
  kFloor,     ///< floor changed
};

/// Which stream an event is about.
enum class SensorId : uint8_t { kImu, kMag, kBaro };

enum class ErrorCode : uint8_t {
  kNonFinite,      ///< NaN or Inf in a sample
  kTimeBackwards,  ///< time stamp not after the previous one of that sensor
  kOutOfRange,     ///< physically implausible magnitude
  kQueueOverflow,  ///< events were dropped because nobody drained the queue
};

// Bit-fields pack the sensor id and the duration into one 8-byte word so that
// an Event stays 32 bytes (the queue holds 64 of them in firmware RAM); 56 bits
// of microseconds still span 2^55 us, about 1100 years.
struct GapPayload {
  SensorId sensor : 8;
  int64_t duration_us : 56;  ///< time between the samples either side of the hole (at most kMaxGapDurationUs)
};
/// The longest duration a GAP carries, us: a longer hole (a clock that jumped
/// to the end of int64 time) is reported as this long; its t is still the
/// sample before it.
constexpr int64_t kMaxGapDurationUs = (int64_t{1} << 55) - 1;
struct ErrorPayload {
  SensorId sensor;
  ErrorCode code;
  uint32_t count;  ///< for kQueueOverflow: events dropped
};

// Payloads of the detector events (features/, classifiers/). Each fits in
// 8 bytes so that the event stays 32 bytes.
struct StepPayload {
  uint32_t count;     ///< running total, this step included
  float cadence_spm;  ///< steps per minute around this step
};

enum class GestureKind : uint8_t { kShake, kFlick };
/// Device-frame axis and sign of a flick: +x, -x, +y, -y, +z, -z.
enum class Direction : uint8_t { kPosX, kNegX, kPosY, kNegY, kPosZ, kNegZ };
struct GesturePayload {
  GestureKind kind;
  Direction direction;   ///< flicks only
  uint16_t duration_ms;  ///< shakes: length of the episode
  float intensity;       ///< shakes: RMS high-passed acceleration, m/s^2
};

enum class VerticalState : uint8_t { kLevel, kAscending, kDescending };
enum class VerticalVia : uint8_t { kUnknown, kStairs, kElevator };
struct VerticalPayload {
  VerticalState state;
  VerticalVia via;
  int16_t vertical_speed_mmps;  ///< fused vertical speed, mm/s (up positive)
  float altitude_m;             ///< fused altitude at t
};
struct FloorPayload {
  int8_t delta;  ///< floors changed: +1 up, -1 down
  VerticalVia via;
  float altitude_m;
};

struct ActivityPayload {
  uint16_t label;    ///< index into the model's label table
  float confidence;  ///< 0..1
};

struct Event {
  EventClass cls = EventClass::kError;
  int64_t t_us = 0;       ///< when the thing happened
  int64_t t_emit_us = 0;  ///< time of the sample whose processing emitted it
  union {
    GapPayload gap;
    ErrorPayload error;
    StepPayload step;
    GesturePayload gesture;
    VerticalPayload vertical;
    FloorPayload floor;
    ActivityPayload activity;
  };
  Event() : gap{SensorId::kImu, 0} {}
};

const char* event_class_name(EventClass c);
const char* sensor_name(SensorId s);
const char* error_code_name(ErrorCode c);
const char* gesture_kind_name(GestureKind k);
const char* direction_name(Direction d);  ///< "+x", "-x", ...
const char* vertical_state_name(VerticalState s);
const char* vertical_via_name(VerticalVia v);

}  // namespace kinema
