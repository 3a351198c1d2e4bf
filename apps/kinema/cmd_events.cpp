// `kinema events`: the pipeline over a recording, as JSON Lines.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "apps/embedded/motion_engine.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/event_json.hpp"
#include "apps/kinema/json_writer.hpp"
#include "apps/kinema/replay.hpp"
#include "engine/attitude.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema events [--6d] [--only CLASSES] [FILE|-]\n"
    "\n"
    "Runs the pipeline over a labelled log (.csv or .csv.gz; '-' or nothing =\n"
    "stdin) and writes one JSON object per line to stdout, flushed per line:\n"
    "first {\"class\":\"VERSION\",\"release\":...,\"proto\":1}, then the events in\n"
    "emission order, each with \"class\", \"t\" (s, when it happened) and\n"
    "\"t_emit\" (s, the sample whose processing emitted it), last\n"
    "{\"class\":\"END\",...} with the totals and the final state.\n"
    "\n"
    "  --6d            ignore the magnetometer (heading free)\n"
    "  --only CLASSES  comma-separated classes to emit (GAP,REST,MOTION,ERROR,...);\n"
    "                  VERSION and END are always written\n"
    "\n"
    "Malformed rows are reported on stderr with file and line, skipped, counted\n"
    "in END's \"skipped\", and also emitted as ERROR events with \"line\".\n";

/// Reader problems arrive as text "NAME:LINE: reason (detail)", NAME being the
/// reader's name(). The line is read right after NAME: the detail may itself
/// hold ": " (`ax: "abc"`), so searching from the end finds the wrong colon.
int64_t line_of(const std::string& message, const std::string& name) {
  if (message.size() <= name.size() || message.compare(0, name.size(), name) != 0 ||
      message[name.size()] != ':') {
    return 0;
  }
  constexpr int kBase = 10;
  return std::strtoll(message.c_str() + name.size() + 1, nullptr, kBase);
}

std::string vec_json(const Vec3& v, double scale = 1.0) {
  char tmp[96];
  std::snprintf(tmp, sizeof tmp, "[%.6f,%.6f,%.6f]", v.x * scale, v.y * scale, v.z * scale);
  return tmp;
}

}  // namespace

int cmd_events(int argc, char** argv) {
  Args args(argc, argv);
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  const bool six_axis = args.flag("6d");
  std::string only;
  bool selected[16];
  for (bool& s : selected) s = true;
  if (args.value("only", only)) {
    std::string bad;
    if (!parse_class_list(only, selected, bad)) {
      std::fprintf(stderr, "kinema events: unknown event class '%s'\n", bad.c_str());
      return kExitUsage;
    }
  }
  const std::vector<std::string> files = args.positional();
  if (!args.error().empty() || files.size() > 1) {
    std::fprintf(stderr, "kinema events: %s\n%s",
                 args.error().empty() ? "give at most one FILE" : args.error().c_str(), kHelp);
    return kExitUsage;
  }
  const std::string path = files.empty() ? "-" : files[0];

  log::LabelledLogReader reader;
  int64_t last_t_us = 0;
  uint64_t messages = 0;
  constexpr uint64_t kMaxStderrMessages = 20;
  reader.set_diagnostic_sink([&](const std::string& msg) {
    if (++messages <= kMaxStderrMessages) std::fprintf(stderr, "%s\n", msg.c_str());
    if (!selected[static_cast<int>(EventClass::kError)]) return;
    JsonLine line;
    line.str("class", "ERROR").time("t", last_t_us).time("t_emit", last_t_us)
        .str("sensor", "input").str("code", "malformed_row")
        .integer("line", line_of(msg, reader.name()))
        .str("message", msg);
    line.write();
  });
  if (!reader.open(path)) {
    std::fprintf(stderr, "kinema events: %s\n", reader.error().c_str());
    return kExitBadInput;
  }
  PipelineSettings settings = settings_for(reader, {});
  settings.attitude.use_magnetometer = !six_axis;
  MotionEngineSettings engine_settings;
  engine_settings.pipeline = settings;
  // Detector state can be large for a stack; the host keeps the engine on the heap.
  auto engine = std::make_unique<MotionEngine>(engine_settings);
  Pipeline& pipeline = engine->pipeline();

  JsonLine version;
  version.str("class", "VERSION").str("release", KINEMA_VERSION).integer("proto", kEventProtocol);
  version.write();

  ReplayHooks hooks;
  hooks.on_row = [&](const log::LogRow& row, bool) { last_t_us = row.t_us; };
  hooks.on_event = [&](const Event& e) {
    if (!selected[static_cast<int>(e.cls)]) return;
    JsonLine line;
    event_to_json(e, line);
    line.write();
  };
  replay(reader, pipeline, hooks);

  const PipelineStats& st = pipeline.stats();
  const Quat q = pipeline.attitude();
  char quat[128];
  std::snprintf(quat, sizeof quat, "[%.6f,%.6f,%.6f,%.6f]", q.w, q.x, q.y, q.z);
  JsonLine end;
  end.str("class", "END").time("t", pipeline.last_t_us()).time("t_emit", pipeline.last_t_us())
      .integer("samples", static_cast<int64_t>(st.imu_samples + st.baro_samples))
      .integer("skipped", static_cast<int64_t>(reader.stats().skipped))
      .integer("rejected", static_cast<int64_t>(st.rejected))
      .integer("gaps", static_cast<int64_t>(st.gaps))
      .integer("imu_samples", static_cast<int64_t>(st.imu_samples))
      .integer("baro_samples", static_cast<int64_t>(st.baro_samples))
      .boolean("rest", pipeline.at_rest())
      .raw("attitude", quat)
      .raw("gyro_bias_dps", vec_json(pipeline.attitude_filter().bias_rps(), kDegPerRad))
      .boolean("mag_disturbed", pipeline.attitude_filter().mag_disturbed());
  if (pipeline.has_altitude()) end.num("altitude_m", pipeline.altitude_m(), 3);
  // detectors' final state: one block per detector
  end.write();
  if (!reader.error().empty()) {
    std::fprintf(stderr, "kinema events: %s\n", reader.error().c_str());
    return kExitBadInput;
  }
  if (reader.stats().skipped > 0) std::fprintf(stderr, "%s\n", reader.summary().c_str());
  return kExitOk;
}

}  // namespace kinema::cli
