// `kinema events`: the pipeline over a recording, as JSON Lines.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "apps/embedded/motion_engine.hpp"
#include "apps/kinema/activity_models.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/device_input.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/detector_options.hpp"
#include "apps/kinema/event_json.hpp"
#include "apps/kinema/json_writer.hpp"
#include "apps/kinema/replay.hpp"
#include "engine/attitude.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema events [--6d] [--only CLASSES] [--model FILE] [detector settings] [FILE|-]\n"
    "       kinema events [--6d] [--only CLASSES] --device SPEC [--baro SPEC] [--drdy CHIP:LINE]\n"
    "                     [--duration S]\n"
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
    "  --model FILE    activity model (from `kinema train activity`); default: the\n"
    "                  built-in spsw-phone model (a phone in a pocket).\n"
    "                  ACTIVITY events carry \"label\" (the model's label) and\n"
    "                  \"confidence\"; END the current one\n"
    "\n"
    "Malformed rows are reported on stderr with file and line, skipped, counted\n"
    "in END's \"skipped\", and also emitted as ERROR events with \"line\".\n"
    "\n"
    "With --device the samples come from a sensor on this machine, until\n"
    "--duration or Ctrl-C (END is written either way). Device faults are ERROR\n"
    "events with \"sensor\", \"code\" (io_error, device_lost, fifo_overflow,\n"
    "stalled, bad_data, config, time_adjusted, gave_up), \"message\" and, when\n"
    "known, \"lost_s\"; the device is retried with back-off; END counts them\n"
    "in \"issues\".\n"
    "\n";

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
    std::fputs(detector_options_help().c_str(), stdout);
    std::fputs(kDeviceOptionsHelp, stdout);
    return kExitOk;
  }
  const bool six_axis = args.flag("6d");
  std::string model_path;
  args.value("model", model_path);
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
  MotionEngineSettings engine_settings;
  std::string option_error;
  if (!take_detector_options(args, engine_settings, option_error)) {
    std::fprintf(stderr, "kinema events: %s\n%s", option_error.c_str(), kHelp);
    return kExitUsage;
  }
  DeviceArgs device;
  std::string device_error;
  if (!take_device_args(args, device, device_error)) {
    std::fprintf(stderr, "kinema events: %s\n%s", device_error.c_str(), kHelp);
    return kExitUsage;
  }
  const std::vector<std::string> files = args.positional();
  if (device.present && !files.empty()) {
    std::fprintf(stderr, "kinema events: give a FILE or --device, not both\n%s", kHelp);
    return kExitUsage;
  }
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
  // The device path (drivers/source/): a sensor here instead of a log.
  std::unique_ptr<source::SampleSource> dev;
  int input_code = kExitOk;
  if (!open_cli_input(device, path, "kinema events", reader, dev, input_code)) return input_code;
  PipelineSettings settings = dev ? settings_for(*dev, {}) : settings_for(reader, {});
  settings.attitude.use_magnetometer = !six_axis;
  engine_settings.pipeline = settings;
  std::unique_ptr<training::HostActivityModel> model_file;
  if (!take_activity_model(model_path, input_has_gyro(reader, dev.get()), "kinema events", engine_settings, model_file)) {
    return kExitBadInput;
  }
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
#if KINEMA_WITH_ACTIVITY
    if (e.cls == EventClass::kActivity) {
      const char* label = engine->activity().label(e.activity.label);
      line.str("label", label != nullptr ? label : "");
    }
#endif
    line.write();
  };
  if (dev) {
    SourceReplayHooks device_hooks;
    device_hooks.on_event = hooks.on_event;
    device_hooks.on_issue = [&](const source::SourceIssue& issue) {
      if (++messages <= kMaxStderrMessages) std::fprintf(stderr, "kinema events: %s\n", issue.message.c_str());
      if (selected[static_cast<int>(EventClass::kError)]) write_issue_json(issue);
    };
    DurationLimit limit(device.duration_s);
    device_hooks.keep_going = [&](int64_t t_us) { return limit.keep_going(t_us); };
    replay_source(*dev, pipeline, device_hooks);
  } else {
    replay(reader, pipeline, hooks);
  }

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
  if (dev) end.integer("issues", static_cast<int64_t>(dev->stats().issues));
  // The fused altitude where the vertical-motion detector has one, else the barometric one.
#if KINEMA_WITH_VERTICAL
  if (engine->vertical().has_altitude()) {
    end.num("altitude_m", engine->vertical().altitude_m(), 3);
  } else if (pipeline.has_altitude()) {
    end.num("altitude_m", pipeline.altitude_m(), 3);
  }
#else
  if (pipeline.has_altitude()) end.num("altitude_m", pipeline.altitude_m(), 3);
#endif
  // detectors' final state: one block per detector
#if KINEMA_WITH_ACTIVITY
  if (engine->activity().current() != ActivityClassifier::kNone) {
    end.str("activity", engine->activity().label(engine->activity().current()))
        .num("activity_confidence", engine->activity().current_confidence(), 3);
  }
#endif
#if KINEMA_WITH_GESTURES
  end.integer("shakes", engine->gestures().shakes()).integer("flicks", engine->gestures().flicks());
#endif
#if KINEMA_WITH_VERTICAL
  if (engine->vertical().has_altitude()) {
    end.str("vertical_state", vertical_state_name(engine->vertical().state()))
        .str("via", vertical_via_name(engine->vertical().via()))
        .num("vertical_speed_mps", engine->vertical().vertical_speed_mps(), 3)
        .integer("floors", engine->vertical().floors());
  }
#endif
#if KINEMA_WITH_STEPS
  {
    const StepCounterState& steps = engine->steps().state();
    end.integer("steps", steps.total).num("cadence_spm", steps.cadence_spm, 1)
        .num("distance_m", steps.distance_m, 2);
  }
#endif
  end.write();
  if (dev && !dev->error().empty()) {
    std::fprintf(stderr, "kinema events: %s\n", dev->error().c_str());
    return kExitBadInput;
  }
  if (!reader.error().empty()) {
    std::fprintf(stderr, "kinema events: %s\n", reader.error().c_str());
    return kExitBadInput;
  }
  report_skipped_rows(reader);
  return kExitOk;
}

}  // namespace kinema::cli
