#include "apps/kinema/event_json.hpp"

#include <cctype>
#include <string>

namespace kinema::cli {

void event_to_json(const Event& e, JsonLine& line) {
  line.str("class", event_class_name(e.cls)).time("t", e.t_us).time("t_emit", e.t_emit_us);
  switch (e.cls) {
    case EventClass::kGap:
      line.str("sensor", sensor_name(e.gap.sensor)).num("duration_s", e.gap.duration_us * 1e-6);
      break;
    case EventClass::kError:
      line.str("sensor", sensor_name(e.error.sensor)).str("code", error_code_name(e.error.code));
      if (e.error.code == ErrorCode::kQueueOverflow) line.integer("dropped", e.error.count);
      break;
    case EventClass::kStep:
      line.integer("count", e.step.count).num("cadence_spm", e.step.cadence_spm, 1);
      break;
    case EventClass::kGesture:
      line.str("kind", gesture_kind_name(e.gesture.kind));
      if (e.gesture.kind == GestureKind::kFlick) {
        line.str("direction", direction_name(e.gesture.direction));
      } else {
        line.num("duration_s", e.gesture.duration_ms * 1e-3, 3).num("intensity", e.gesture.intensity, 2);
      }
      break;
    case EventClass::kVertical:
      line.str("state", vertical_state_name(e.vertical.state))
          .str("via", vertical_via_name(e.vertical.via))
          .num("vertical_speed_mps", e.vertical.vertical_speed_mmps * 1e-3, 3)
          .num("altitude_m", e.vertical.altitude_m, 2);
      break;
    case EventClass::kFloor:
      line.integer("delta", e.floor.delta).str("via", vertical_via_name(e.floor.via))
          .num("altitude_m", e.floor.altitude_m, 2);
      break;
    case EventClass::kActivity:
      // The label's text lives in the model; the caller adds it (see cmd_events).
      line.num("confidence", e.activity.confidence, 3);
      break;
    default:
      break;
  }
}

bool parse_class_list(const std::string& list, bool (&selected)[16], std::string& bad) {
  for (bool& s : selected) s = false;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    std::string name = list.substr(start, end - start);
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    bool found = false;
    for (int i = 0; i <= static_cast<int>(EventClass::kFloor); ++i) {
      if (name == event_class_name(static_cast<EventClass>(i))) {
        selected[i] = true;
        found = true;
      }
    }
    if (!found && name != "END" && name != "VERSION") {
      bad = name;
      return false;
    }
    start = end + 1;
  }
  return true;
}

}  // namespace kinema::cli
