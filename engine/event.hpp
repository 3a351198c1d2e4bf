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
  int64_t duration_us : 56;  ///< time between the samples either side of the hole
};
struct ErrorPayload {
  SensorId sensor;
  ErrorCode code;
  uint32_t count;  ///< for kQueueOverflow: events dropped
};

struct Event {
  EventClass cls = EventClass::kError;
  int64_t t_us = 0;       ///< when the thing happened
  int64_t t_emit_us = 0;  ///< time of the sample whose processing emitted it
  union {
    GapPayload gap;
    ErrorPayload error;
  };
  Event() : gap{SensorId::kImu, 0} {}
};

const char* event_class_name(EventClass c);
const char* sensor_name(SensorId s);
const char* error_code_name(ErrorCode c);

}  // namespace kinema
