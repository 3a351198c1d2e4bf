// kinema evaluation — one recording through the whole MotionEngine (the same
// engine `kinema events` runs), keeping its events for scoring. Shared by
// `kinema eval gestures` and `kinema eval vertical`.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "apps/embedded/motion_engine.hpp"
#include "drivers/log/labelled_log.hpp"
#include "engine/event.hpp"

namespace kinema::eval {

struct EngineRun {
  bool ok = false;
  std::string error;     ///< why the file could not be read
  std::string file;      ///< file name without .csv/.csv.gz
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<Event> events;  ///< every event, in emission order
  double first_t_s = 0.0, last_t_s = 0.0;  ///< first and last row time
  int64_t end_t_us = 0;        ///< END's t (latest accepted sample)
  bool has_altitude = false;   ///< END carries altitude_m
  double end_altitude_m = 0.0; ///< END's altitude_m (fused where available)

  std::string meta(const std::string& key) const;
};

/// Runs the engine with default settings (and the log's rate) over `path`;
/// `on_row` (optional) sees every row after its samples were pushed.
EngineRun run_engine(const std::string& path,
                     const std::function<void(const log::LogRow&)>& on_row = {});

/// `path`'s file name without .csv / .csv.gz.
std::string recording_stem(const std::string& path);

}  // namespace kinema::eval
