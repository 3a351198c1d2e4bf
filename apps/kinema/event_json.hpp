// kinema CLI — the JSON form of the engine's events (protocol 1). Field
// names are a contract: see README "Event stream".
#pragma once
#include "apps/kinema/json_writer.hpp"
#include "engine/event.hpp"

namespace kinema::cli {

constexpr int kEventProtocol = 1;

/// Fills `line` with the event's class, times and payload fields.
void event_to_json(const Event& e, JsonLine& line);

/// Parses "GAP,REST" style class lists (case-insensitive); false on an
/// unknown name, with that name in `bad`.
bool parse_class_list(const std::string& list, bool (&selected)[16], std::string& bad);

}  // namespace kinema::cli
