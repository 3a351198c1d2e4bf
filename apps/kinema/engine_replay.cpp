#include "apps/kinema/engine_replay.hpp"

#include <memory>

#include "apps/kinema/replay.hpp"

namespace kinema::eval {

std::string EngineRun::meta(const std::string& key) const {
  for (const auto& kv : metadata) {
    if (kv.first == key) return kv.second;
  }
  return "";
}

std::string recording_stem(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  for (const std::string ext : {".csv.gz", ".csv"}) {
    if (name.size() >= ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0) {
      return name.substr(0, name.size() - ext.size());
    }
  }
  return name;
}

EngineRun run_engine(const std::string& path, const std::function<void(const log::LogRow&)>& on_row) {
  EngineRun run;
  run.file = recording_stem(path);
  log::LabelledLogReader reader;
  reader.set_diagnostic_sink([](const std::string&) {});  // counted; one summary line per file
  if (!reader.open(path)) {
    run.error = reader.error();
    return run;
  }
  run.metadata = reader.metadata();
  MotionEngineSettings settings;
  settings.pipeline = cli::settings_for(reader, {});
  auto engine = std::make_unique<MotionEngine>(settings);  // detector state is large for a stack
  bool first = true;
  cli::ReplayHooks hooks;
  hooks.on_row = [&](const log::LogRow& row, bool) {
    if (first) run.first_t_s = row.t_s;
    first = false;
    run.last_t_s = row.t_s;
    if (on_row) on_row(row);
  };
  hooks.on_event = [&](const Event& e) { run.events.push_back(e); };
  cli::replay(reader, engine->pipeline(), hooks);
  cli::report_skipped_rows(reader);
  if (!reader.error().empty()) {
    run.error = reader.error();
    return run;
  }
  run.end_t_us = engine->pipeline().last_t_us();
#if KINEMA_WITH_VERTICAL
  run.has_altitude = engine->vertical().has_altitude() || engine->pipeline().has_altitude();
  run.end_altitude_m = engine->vertical().has_altitude() ? engine->vertical().altitude_m()
                                                         : engine->pipeline().altitude_m();
#else
  run.has_altitude = engine->pipeline().has_altitude();
  run.end_altitude_m = engine->pipeline().altitude_m();
#endif
  run.ok = true;
  return run;
}

}  // namespace kinema::eval
