// `kinema eval KIND DIR`: scores the engine on labelled recordings.
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "apps/kinema/attitude_score.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/json_writer.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema eval KIND [ARGS]   (kinema eval KIND --help describes each)\n"
    "\n"
    "Scores the engine on labelled recordings (default settings):\n"
    "  attitude [--6d] [--json FILE] DIR      attitude error against true_q*\n"
    "  steps [--rate HZ] [--json FILE] DIR    step counts, step F1, delays, false steps\n"
    "  gestures [--walk DIR2] [--json FILE] DIR   shake and flick per gesture file\n"
    "  vertical [--json FILE] DIR|FILE        stairs and lift segments, altitude change\n"
    "  activity DIR --model FILE [--device NAME] [--settle S] [--json FILE]\n"
    "                                         activity row by row\n";

constexpr const char* kAttitudeHelp =
    "usage: kinema eval attitude [--6d] [--json FILE] DIR\n"
    "\n"
    "Runs the attitude filter over every recording with true_q* in DIR (from\n"
    "the first sample, no alignment, default settings) and prints per trial\n"
    "the RMS error in degrees over rows with true_moving = 1 (total, heading,\n"
    "inclination of e = q_est * conj(q_true)), then the mean over all trials\n"
    "and over each '# group:'. --6d leaves the magnetometer out. --json FILE\n"
    "writes the same as JSON. A progress bar goes to stderr when it is a terminal.\n";

constexpr int kProgressWidth = 40;

void progress(size_t done, size_t total, const std::string& name) {
  if (!isatty(STDERR_FILENO) || total == 0) return;
  const int filled = static_cast<int>(kProgressWidth * done / total);
  std::fprintf(stderr, "\r[%-*.*s] %zu/%zu %-40.40s", kProgressWidth, filled,
               "########################################", done, total, name.c_str());
  if (done == total) std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
}

std::string errors_json(const eval::AttitudeErrors& e, const std::string& group, int trials) {
  JsonLine j(nullptr);
  j.num("total", e.total_deg, 4).num("heading", e.heading_deg, 4).num("inclination", e.inclination_deg, 4);
  if (!group.empty()) j.str("group", group);
  if (trials >= 0) j.integer("trials", trials); else j.integer("rows", static_cast<int64_t>(e.rows));
  return j.text() + "}";
}

int eval_attitude(Args& args) {
  if (args.help()) return print_help(kAttitudeHelp);
  const bool six_axis = args.flag("6d");
  std::string json_path;
  args.value("json", json_path);
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty() || pos.size() != 1) {
    std::fprintf(stderr, "kinema eval attitude: %s\n%s",
                 args.error().empty() ? "give one DIR" : args.error().c_str(), kAttitudeHelp);
    return kExitUsage;
  }
  std::string why_none;
  const std::vector<std::string> files = eval::list_recordings(pos[0], &why_none);
  if (files.empty()) {
    std::fprintf(stderr, "kinema eval attitude: %s\n", why_none.c_str());
    return kExitBadInput;
  }
  PipelineSettings settings;
  settings.attitude.use_magnetometer = !six_axis;
  std::vector<eval::TrialScore> trials;
  std::printf("%-48s %-11s %8s %8s %8s\n", "trial", "group", "total", "heading", "incl");
  for (size_t i = 0; i < files.size(); ++i) {
    progress(i, files.size(), files[i]);
    eval::TrialScore s = eval::score_attitude_file(files[i], settings);
    if (!s.ok) {
      std::fprintf(stderr, "kinema eval attitude: %s: skipped (%s)\n", files[i].c_str(), s.error.c_str());
      continue;
    }
    std::printf("%-48s %-11s %8.3f %8.3f %8.3f\n", s.file.c_str(), s.group.c_str(), s.errors.total_deg,
                s.errors.heading_deg, s.errors.inclination_deg);
    std::fflush(stdout);
    trials.push_back(std::move(s));
  }
  progress(files.size(), files.size(), "");
  if (trials.empty()) {
    std::fprintf(stderr, "kinema eval attitude: no recording in %s has truth\n", pos[0].c_str());
    return kExitBadInput;
  }
  const std::vector<eval::GroupMean> means = eval::group_means(trials);
  for (const eval::GroupMean& g : means) {
    if (g.trials == 0) continue;
    char label[64];
    std::snprintf(label, sizeof label, "mean (%d trials)", g.trials);
    std::printf("%-48s %-11s %8.3f %8.3f %8.3f\n", label, g.group.c_str(), g.total_deg, g.heading_deg,
                g.inclination_deg);
  }
  if (!json_path.empty()) {
    std::string out = "{\"mode\":\"";
    out += six_axis ? "6d" : "9d";
    out += "\",\"trials\":{";
    for (size_t i = 0; i < trials.size(); ++i) {
      if (i > 0) out += ',';
      out += json_quote(trials[i].file) + ":" + errors_json(trials[i].errors, trials[i].group, -1);
    }
    out += "},\"mean\":{";
    bool first = true;
    for (const eval::GroupMean& g : means) {
      if (g.trials == 0) continue;
      if (!first) out += ',';
      first = false;
      eval::AttitudeErrors e;
      e.total_deg = g.total_deg;
      e.heading_deg = g.heading_deg;
      e.inclination_deg = g.inclination_deg;
      out += json_quote(g.group) + ":" + errors_json(e, "", g.trials);
    }
    out += "}}\n";
    if (!write_text_file(json_path, out, "kinema eval attitude")) return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

int cmd_eval(int argc, char** argv) {
  return run_kind_command(argc, argv, kHelp, [&](const std::string& kind, Args& args) {
    if (kind == "attitude") return eval_attitude(args);
    // other evaluations: one line each, declared in apps/kinema/commands.hpp
    if (kind == "gestures") return eval_gestures(args);
    if (kind == "vertical") return eval_vertical(args);
    if (kind == "steps") return eval_steps(args);
    if (kind == "activity") return eval_activity(args);
    std::fprintf(stderr, "kinema eval: unknown evaluation '%s'\n%s", kind.c_str(), kHelp);
    return kExitUsage;
  });
}

}  // namespace kinema::cli
