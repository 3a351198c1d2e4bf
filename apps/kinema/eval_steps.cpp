// `kinema eval steps DIR`: the step counter scored on labelled recordings
// (apps/kinema/step_score.hpp has the definitions).
#include <cstdio>
#include <string>
#include <vector>

#include "apps/kinema/attitude_score.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/json_writer.hpp"
#include "apps/kinema/step_score.hpp"

#if KINEMA_WITH_STEPS
namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema eval steps [--rate HZ] [--json FILE] DIR\n"
    "\n"
    "Runs the engine (default settings) over every recording in DIR and scores\n"
    "its STEP events as ../shared/tools/score_steps.py does. Per recording:\n"
    "true and counted steps, accuracy = 1 - |counted - true| / true, step\n"
    "precision / recall / F1 (each detection, after removing the median delay\n"
    "to the nearest true step, matched to at most one true step within\n"
    "+-0.25 s), the removed offset, and t_emit - t median / p95. Summary: mean\n"
    "and median accuracy, the mean per '# position:', pooled P/R/F1, pooled\n"
    "delays; recordings without true steps are scored for false steps (files\n"
    "with any step, steps counted). --json FILE writes the same as JSON.\n"
    "--rate HZ (12.5 to 500): each recording's IMU stream is resampled to HZ\n"
    "before it reaches the engine, as a device at that rate would record it\n"
    "(going down: a causal 4th-order Butterworth anti-alias low-pass at\n"
    "0.4 x HZ, then a uniform grid; going up: a cubic spline through the\n"
    "samples; barometer samples pass at their own times); the truth is\n"
    "unchanged; the JSON summary then carries rate_hz.\n";

/// The sampling rates the step detector is specified for (issue 10), Hz.
constexpr double kMinRateHz = 12.5;
constexpr double kMaxRateHz = 500.0;

std::string score_json(const eval::StepScore& s) {
  JsonLine j(nullptr);
  j.str("file", s.run.file).str("trial", s.run.trial).str("position", s.run.position)
      .integer("true", s.run.true_steps).integer("counted", s.counted)
      .integer("detected", static_cast<int64_t>(s.run.detected.size()));
  if (s.has_accuracy) j.num("accuracy", s.accuracy, 6); else j.raw("accuracy", "null");
  j.integer("tp", s.tp).integer("fp", s.fp).integer("fn", s.fn).num("precision", s.precision, 6)
      .num("recall", s.recall, 6).num("f1", s.f1, 6).num("offset_s", s.offset_s, 4)
      .integer("state_total", s.run.final_state.total).integer("walks", s.run.final_state.walks)
      .integer("unemitted", s.run.final_state.unemitted)
      .num("distance_m", s.run.final_state.distance_m, 2);
  if (!s.delays_s.empty()) j.num("delay_median_s", s.delay_median_s, 4).num("delay_p95_s", s.delay_p95_s, 4);
  return j.text() + "}";
}

/// rate_hz > 0: the --rate the recordings were resampled to (a field only then).
std::string summary_json(const eval::StepSummary& s, double rate_hz) {
  JsonLine j(nullptr);
  if (rate_hz > 0.0) j.num("rate_hz", rate_hz, 3);
  j.integer("files", s.files).integer("true_steps", s.true_steps).integer("counted_steps", s.counted_steps);
  if (s.scored > 0) {
    j.num("mean_accuracy", s.mean_accuracy, 6).num("median_accuracy", s.median_accuracy, 6);
  }
  j.num("precision", s.precision, 6).num("recall", s.recall, 6).num("f1", s.f1, 6);
  std::string pos = "{";
  for (const auto& [k, v] : s.mean_accuracy_per_position) {
    if (pos.size() > 1) pos += ',';
    char tmp[32];
    std::snprintf(tmp, sizeof tmp, "%.6f", v);
    pos += json_quote(k) + ":" + tmp;
  }
  j.raw("mean_accuracy_per_position", pos + "}");
  if (s.has_delays) j.num("delay_median_s", s.delay_median_s, 4).num("delay_p95_s", s.delay_p95_s, 4);
  j.integer("files_without_truth", s.files_without_truth)
      .integer("files_with_false_steps", s.files_with_false_steps)
      .integer("false_steps", s.false_steps);
  return j.text() + "}";
}

}  // namespace

int eval_steps(Args& args) {
  if (args.help()) return print_help(kHelp);
  std::string json_path;
  args.value("json", json_path);
  double rate_hz = 0.0;  // 0: the recording's own rate
  args.number("rate", {kMinRateHz, kMaxRateHz, "Hz"}, rate_hz);
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty() || pos.size() != 1) {
    std::fprintf(stderr, "kinema eval steps: %s\n%s", args.error().empty() ? "give one DIR" : args.error().c_str(),
                 kHelp);
    return kExitUsage;
  }
  std::string why_none;
  const std::vector<std::string> files = eval::list_recordings(pos[0], &why_none);
  if (files.empty()) {
    std::fprintf(stderr, "kinema eval steps: %s\n", why_none.c_str());
    return kExitBadInput;
  }
  std::vector<eval::StepScore> scores;
  std::printf("%-36s %-13s %5s %5s %7s %6s %6s %6s %6s %6s %6s %5s %5s\n", "trial", "position", "true", "count",
              "acc", "P", "R", "F1", "off_s", "dmed_s", "d95_s", "walks", "late");
  for (const std::string& f : files) {
    eval::StepRun run = eval::run_steps_file(f, MotionEngineSettings{}, static_cast<float>(rate_hz));
    if (!run.ok) {
      std::fprintf(stderr, "kinema eval steps: %s: skipped (%s)\n", f.c_str(), run.error.c_str());
      continue;
    }
    eval::StepScore s = eval::score_steps(std::move(run));
    char acc[16] = "-";
    if (s.has_accuracy) std::snprintf(acc, sizeof acc, "%.3f", s.accuracy);
    const std::string name = s.run.trial.empty() ? s.run.file : s.run.trial;
    std::printf("%-36.36s %-13.13s %5lld %5lld %7s %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %5u %5u\n", name.c_str(),
                s.run.position.c_str(), static_cast<long long>(s.run.true_steps),
                static_cast<long long>(s.counted), acc, s.precision, s.recall, s.f1, s.offset_s,
                s.delays_s.empty() ? 0.0 : s.delay_median_s, s.delays_s.empty() ? 0.0 : s.delay_p95_s,
                s.run.final_state.walks, s.run.final_state.unemitted);
    std::fflush(stdout);
    scores.push_back(std::move(s));
  }
  if (scores.empty()) {
    std::fprintf(stderr, "kinema eval steps: no recording in %s could be read\n", pos[0].c_str());
    return kExitBadInput;
  }
  const eval::StepSummary sum = eval::summarise_steps(scores);
  std::printf("\nfiles %d  true %lld  counted %lld\n", sum.files, static_cast<long long>(sum.true_steps),
              static_cast<long long>(sum.counted_steps));
  if (sum.scored > 0) {
    std::printf("accuracy mean %.4f  median %.4f\n", sum.mean_accuracy, sum.median_accuracy);
    std::printf("overall (pooled) precision %.4f  recall %.4f  F1 %.4f\n", sum.precision, sum.recall, sum.f1);
    for (const auto& [k, v] : sum.mean_accuracy_per_position) std::printf("  mean accuracy %-14s %.4f\n", k.c_str(), v);
  }
  if (sum.has_delays) {
    std::printf("emission delay (all files pooled): median %.3f s, p95 %.3f s\n", sum.delay_median_s,
                sum.delay_p95_s);
  }
  if (sum.files_without_truth > 0) {
    std::printf("false steps: %d of %d files without true steps have any (%.1f %%), %lld steps in all\n",
                sum.files_with_false_steps, sum.files_without_truth,
                100.0 * sum.files_with_false_steps / sum.files_without_truth, static_cast<long long>(sum.false_steps));
  }
  if (!json_path.empty()) {
    std::string out = "{\"summary\":" + summary_json(sum, rate_hz) + ",\"files\":[";
    for (size_t i = 0; i < scores.size(); ++i) out += (i ? "," : "") + score_json(scores[i]);
    out += "]}\n";
    if (!write_text_file(json_path, out, "kinema eval steps")) return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace kinema::cli
#else
namespace kinema::cli {
int eval_steps(Args& /*args*/) {
  std::fputs("kinema: built without the step detector (KINEMA_WITH_STEPS=0)\n", stderr);
  return kExitUsage;
}
}  // namespace kinema::cli
#endif  // KINEMA_WITH_STEPS
