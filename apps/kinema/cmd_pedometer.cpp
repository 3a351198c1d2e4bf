// `kinema pedometer`: the step counter as a person sees it — a recording
// replayed at real time (or faster) with a live display, a summary, and
// optionally a picture of the run.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "apps/kinema/activity_models.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/detector_options.hpp"
#include "apps/kinema/device_input.hpp"
#include "apps/kinema/json_writer.hpp"
#include "apps/kinema/replay.hpp"
#include "apps/kinema/step_plot.hpp"
#include "apps/kinema/step_score.hpp"

#if KINEMA_WITH_STEPS
namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema pedometer [FILE|-] [--speed N | --fast] [--plot FILE.png] [--json] [--height-m H]\n"
    "                        [--model FILE]\n"
    "       kinema pedometer --device SPEC [--baro SPEC] [--drdy CHIP:LINE] [--duration S]\n"
    "                        [--plot FILE.png] [--json] [--height-m H] [--model FILE]\n"
    "\n"
    "Counts steps in a labelled log (.csv or .csv.gz; '-' or nothing = stdin),\n"
    "replayed at real time (--speed N: N times faster; --fast: as fast as it\n"
    "reads). On a terminal the display (steps, cadence, distance, elapsed time,\n"
    "walking or not, the current activity) updates in place; otherwise one line\n"
    "per step and one per change of activity:\n"
    "  step N t=SECONDS cadence_spm=C distance_m=D\n"
    "  activity LABEL t=SECONDS confidence=C\n"
    "At the end a summary (with the true count and accuracy when the file has\n"
    "event=step rows or '# true_steps:'); --json writes it as one JSON object\n"
    "instead of the text (and no per-step lines).\n"
    "\n"
    "  --plot FILE.png  a picture: step signal, detected and true steps, cadence\n"
    "  --model FILE     activity model (from `kinema train activity`); default: the\n"
    "                   built-in spsw-phone model (a phone in a pocket)\n"
    "\n"
    "With --device the samples come from a sensor on this machine (live, so\n"
    "--speed and --fast do not apply), until --duration or Ctrl-C; the summary\n"
    "is written either way. Device faults go to stderr; the device is retried\n"
    "with back-off.\n";

/// The in-place display is redrawn at most this often (wall clock), s.
constexpr double kDisplayPeriodS = 0.1;
/// Cadence samples for the plot, s of recording time.
constexpr double kCadenceSampleS = 0.1;
/// The replay sleeps only when it is this far ahead of the clock, s.
constexpr double kMinSleepS = 0.005;
/// --speed: from a thousandth of real time (a 1 s recording over 17 min) to
/// a million times it (beyond, --fast is the same).
const Args::Range kSpeedRange{1e-3, 1e6};

std::string clock_text(double s) {
  char tmp[32];
  const int total = static_cast<int>(s);
  std::snprintf(tmp, sizeof tmp, "%02d:%02d", total / 60, total % 60);
  return tmp;
}

/// The device path of the same run: the engine over a live source through
/// replay_source, each sample shown to `on_row` as the log row it would be.
eval::StepRun run_steps_device(source::SampleSource& src, const MotionEngineSettings& settings, double duration_s,
                               const eval::StepRowHook& on_row, const eval::StepEventHook& on_event) {
  constexpr double kSPerUs = 1e-6;
  constexpr uint64_t kMaxStderrMessages = 20;
  eval::StepRun run;
  run.file = src.name();
  MotionEngineSettings s = settings;
  s.pipeline = settings_for(src, settings.pipeline);
  // Detector state can be large for a stack; the host keeps the engine on the heap.
  auto engine = std::make_unique<MotionEngine>(s);
  SourceReplayHooks hooks;
  hooks.on_event = [&](const Event& e) {
    on_event(e);
    if (e.cls != EventClass::kStep) return;
    run.detected.push_back(
        eval::DetectedStep{e.t_us * kSPerUs, e.t_emit_us * kSPerUs, e.step.count, e.step.cadence_spm});
  };
  uint64_t messages = 0;
  hooks.on_issue = [&](const source::SourceIssue& issue) {
    if (++messages <= kMaxStderrMessages) std::fprintf(stderr, "kinema pedometer: %s\n", issue.message.c_str());
  };
  bool first = true;
  int64_t t0_us = 0, t1_us = 0;
  log::LogRow row;
  hooks.on_sample = [&](const source::SourceItem& item) {
    row.t_us = item.t_us();
    row.t_s = static_cast<double>(row.t_us) * kSPerUs;
    row.has_accel = item.kind == source::SourceItem::Kind::kImu;
    row.has_pressure = item.kind == source::SourceItem::Kind::kBaro;
    if (first) t0_us = t1_us = row.t_us;
    first = false;
    t1_us = row.t_us > t1_us ? row.t_us : t1_us;
    on_row(row, *engine);
  };
  DurationLimit limit(duration_s);
  hooks.keep_going = [&](int64_t t_us) { return limit.keep_going(t_us); };
  replay_source(src, engine->pipeline(), hooks);
  run.final_state = engine->steps().state();
  run.duration_s = static_cast<double>(t1_us - t0_us) * kSPerUs;
  // A device that gave up still has its steps: the summary is written, and
  // the caller reports src.error() after it.
  run.ok = true;
  return run;
}

}  // namespace

int cmd_pedometer(int argc, char** argv) {
  Args args(argc, argv);
  if (args.help()) {
    std::fputs(kHelp, stdout);
    std::fputs(detector_options_help(kOptionHeight).c_str(), stdout);
    std::fputs(kDeviceOptionsHelp, stdout);
    return kExitOk;
  }
  const bool fast = args.flag("fast");
  const bool json = args.flag("json");
  std::string plot_path;
  double speed = 0.0;  // stays 0 without --speed (its range starts above 0)
  args.number("speed", kSpeedRange, speed);
  const bool has_speed = speed > 0.0;
  if (!has_speed) speed = 1.0;
  args.value("plot", plot_path);
  std::string model_path;
  args.value("model", model_path);
  MotionEngineSettings settings;
  DeviceArgs device;
  std::string usage_error;
  // The display shows steps and the activity: no gesture, floor or re-report options.
  take_detector_options(args, settings, usage_error, kOptionHeight);
  if (usage_error.empty()) take_device_args(args, device, usage_error);
  const std::vector<std::string> files = args.positional();
  if (usage_error.empty()) usage_error = args.error();
  if (usage_error.empty() && files.size() > 1) usage_error = "give at most one FILE";
  if (usage_error.empty() && device.present && !files.empty()) usage_error = "give a FILE or --device, not both";
  if (usage_error.empty() && device.present && (fast || has_speed)) {
    usage_error = "--speed and --fast are for a recording; a device runs live";
  }
  if (usage_error.empty() && has_speed && fast) usage_error = "--speed and --fast exclude each other";
  if (usage_error.empty() && !plot_path.empty()) plot_path_usable(plot_path, &usage_error);
  if (!usage_error.empty()) {
    std::fprintf(stderr, "kinema pedometer: %s\n%s", usage_error.c_str(), kHelp);
    return kExitUsage;
  }
  const std::string path = files.empty() ? "-" : files[0];
  log::LabelledLogReader reader;
  std::unique_ptr<source::SampleSource> dev;
  int input_code = kExitOk;
  if (!open_cli_input(device, path, "kinema pedometer", reader, dev, input_code)) return input_code;
  std::unique_ptr<training::HostActivityModel> model_file;
  if (!take_activity_model(model_path, input_has_gyro(reader, dev.get()), "kinema pedometer", settings, model_file)) {
    return kExitBadInput;
  }

  const bool tty = !json && isatty(STDOUT_FILENO);
  const bool plain = !json && !tty;
  StepPlotData plot;
  plot.title = "kinema pedometer: " +
               (dev ? dev->name() : reader.meta("trial").empty() ? path : reader.meta("trial"));
  using Clock = std::chrono::steady_clock;
  const Clock::time_point wall0 = Clock::now();
  Clock::time_point last_draw = wall0 - std::chrono::seconds(1);
  bool first = true;
  double t0_s = 0.0, now_s = 0.0, next_cadence_s = 0.0;
  StepCounterState state;
  const MotionEngine* engine_seen = nullptr;  ///< set at the first row, before any event
  std::string activity;  ///< the label in force (empty before the first ACTIVITY event)
  int64_t activity_events = 0;

  const auto draw = [&](bool force) {
    if (!tty) return;
    const Clock::time_point wall = Clock::now();
    if (!force && std::chrono::duration<double>(wall - last_draw).count() < kDisplayPeriodS) return;
    last_draw = wall;
    std::printf("\r\033[K steps %6u   cadence %5.1f spm   distance %7.1f m   elapsed %s   %s   activity %s",
                state.total, state.cadence_spm, state.distance_m, clock_text(now_s - t0_s).c_str(),
                state.walking ? "walking" : "not walking", activity.empty() ? "-" : activity.c_str());
    std::fflush(stdout);
  };
  const eval::StepRowHook on_row = [&](const log::LogRow& row, const MotionEngine& engine) {
    if (first) {
      t0_s = row.t_s;
      next_cadence_s = row.t_s;
    }
    first = false;
    now_s = row.t_s;
    engine_seen = &engine;
    state = engine.steps().state();
    if (!plot_path.empty() && row.has_accel) {
      plot.t_s.push_back(row.t_s);
      plot.signal_mps2.push_back(engine.steps().signal_mps2());
      if (row.t_s >= next_cadence_s) {
        plot.cadence_t_s.push_back(row.t_s);
        plot.cadence_spm.push_back(state.cadence_spm);
        next_cadence_s = row.t_s + kCadenceSampleS;
      }
    }
    if (!fast && !dev) {  // a device is paced by itself
      const double ahead_s = (row.t_s - t0_s) / speed - std::chrono::duration<double>(Clock::now() - wall0).count();
      if (ahead_s > kMinSleepS) std::this_thread::sleep_for(std::chrono::duration<double>(ahead_s));
    }
    draw(false);
  };
  const eval::StepEventHook on_event = [&](const Event& e) {
#if KINEMA_WITH_ACTIVITY
    if (e.cls == EventClass::kActivity && engine_seen != nullptr) {
      const char* label = engine_seen->activity().label(e.activity.label);
      activity = label != nullptr ? label : "";
      ++activity_events;
      if (plain) {
        std::printf("activity %s t=%.3f confidence=%.2f\n", activity.c_str(), e.t_us * 1e-6, e.activity.confidence);
        std::fflush(stdout);
      }
      return;
    }
#endif
    if (!plain || e.cls != EventClass::kStep) return;
    if (engine_seen != nullptr) state = engine_seen->steps().state();
    std::printf("step %u t=%.3f cadence_spm=%.1f distance_m=%.2f\n", e.step.count, e.t_us * 1e-6,
                e.step.cadence_spm, state.distance_m);
    std::fflush(stdout);
  };
  eval::StepRun run = dev ? run_steps_device(*dev, settings, device.duration_s, on_row, on_event)
                          : eval::run_steps(reader, settings, on_row, on_event);
  state = run.final_state;
  draw(true);
  if (tty) std::fputs("\n", stdout);
  // A read that failed part-way (a truncated .gz) still has its steps: the
  // summary and the plot are written, then the error; the truth's count is
  // the whole recording's, so no accuracy is claimed against it.
  if (!run.ok) {
    run.has_truth = false;
    run.true_steps = 0;
    run.true_t_s.clear();
  }
  const eval::StepScore score = eval::score_steps(run);
  double cadence_sum = 0.0;
  for (const eval::DetectedStep& d : run.detected) cadence_sum += d.cadence_spm;
  const double mean_cadence = run.detected.empty() ? 0.0 : cadence_sum / static_cast<double>(run.detected.size());
  if (json) {
    JsonLine j;
    j.str("class", "SUMMARY").integer("steps", state.total).num("distance_m", state.distance_m, 2)
        .num("mean_cadence_spm", mean_cadence, 1).num("duration_s", run.duration_s, 3)
        .integer("walks", state.walks).integer("step_events", static_cast<int64_t>(run.detected.size()))
        .num("height_m", settings.steps.user_height_m, 2).integer("activity_events", activity_events);
    if (!activity.empty()) j.str("activity", activity);
    if (score.has_accuracy) j.integer("true_steps", run.true_steps).num("accuracy", score.accuracy, 4).num("f1", score.f1, 4);
    if (!score.delays_s.empty()) j.num("delay_median_s", score.delay_median_s, 3).num("delay_p95_s", score.delay_p95_s, 3);
    j.write();
  } else {
    std::printf("summary: %u steps, %.1f m, mean cadence %.1f spm, %u walk(s), %s of recording", state.total,
                state.distance_m, mean_cadence, state.walks, clock_text(run.duration_s).c_str());
    if (!activity.empty()) std::printf(", last activity %s", activity.c_str());
    std::fputs("\n", stdout);
    if (score.has_accuracy) {
      std::printf("truth: %lld steps, accuracy %.4f, step F1 %.4f\n", static_cast<long long>(run.true_steps),
                  score.accuracy, score.f1);
    }
  }
  if (!plot_path.empty()) {
    plot.true_t_s = run.true_t_s;
    for (const eval::DetectedStep& d : run.detected) plot.detected_t_s.push_back(d.t_s);
    std::string error;
    if (!write_step_plot(plot, plot_path, &error)) {
      std::fprintf(stderr, "kinema pedometer: %s\n", error.c_str());
      return kExitBadInput;
    }
  }
  if (!run.ok) {
    std::fprintf(stderr, "kinema pedometer: %s\n", run.error.c_str());
    return kExitBadInput;
  }
  if (dev && !dev->error().empty()) {
    std::fprintf(stderr, "kinema pedometer: %s\n", dev->error().c_str());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace kinema::cli
#else
namespace kinema::cli {
int cmd_pedometer(int /*argc*/, char** /*argv*/) {
  std::fputs("kinema: built without the step detector (KINEMA_WITH_STEPS=0)\n", stderr);
  return kExitUsage;
}
}  // namespace kinema::cli
#endif  // KINEMA_WITH_STEPS
