#include "engine/event.hpp"

namespace kinema {

const char* event_class_name(EventClass c) {
  switch (c) {
    case EventClass::kGap: return "GAP";
    case EventClass::kRest: return "REST";
    case EventClass::kMotion: return "MOTION";
    case EventClass::kError: return "ERROR";
    case EventClass::kStep: return "STEP";
    case EventClass::kActivity: return "ACTIVITY";
    case EventClass::kGesture: return "GESTURE";
    case EventClass::kVertical: return "VERTICAL";
    case EventClass::kFloor: return "FLOOR";
  }
  return "UNKNOWN";
}

const char* sensor_name(SensorId s) {
  switch (s) {
    case SensorId::kImu: return "imu";
    case SensorId::kMag: return "mag";
    case SensorId::kBaro: return "baro";
  }
  return "unknown";
}

const char* error_code_name(ErrorCode c) {
  switch (c) {
    case ErrorCode::kNonFinite: return "non_finite";
    case ErrorCode::kTimeBackwards: return "time_backwards";
    case ErrorCode::kOutOfRange: return "out_of_range";
    case ErrorCode::kQueueOverflow: return "queue_overflow";
  }
  return "unknown";
}

const char* gesture_kind_name(GestureKind k) {
  return k == GestureKind::kShake ? "shake" : "flick";
}

const char* direction_name(Direction d) {
  switch (d) {
    case Direction::kPosX: return "+x";
    case Direction::kNegX: return "-x";
    case Direction::kPosY: return "+y";
    case Direction::kNegY: return "-y";
    case Direction::kPosZ: return "+z";
    case Direction::kNegZ: return "-z";
  }
  return "?";
}

const char* vertical_state_name(VerticalState s) {
  switch (s) {
    case VerticalState::kLevel: return "level";
    case VerticalState::kAscending: return "ascending";
    case VerticalState::kDescending: return "descending";
  }
  return "?";
}

const char* vertical_via_name(VerticalVia v) {
  switch (v) {
    case VerticalVia::kUnknown: return "unknown";
    case VerticalVia::kStairs: return "stairs";
    case VerticalVia::kElevator: return "elevator";
  }
  return "?";
}

}  // namespace kinema
