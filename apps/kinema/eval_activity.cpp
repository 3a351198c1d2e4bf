// `kinema eval activity DIR --model FILE`: the activity classifier over every
// recording in DIR, scored row by row (apps/kinema/activity_score.hpp, the
// rules of ../shared/tools/score_activity.py).
#include <cstdio>
#include <string>
#include <vector>

#include "apps/kinema/activity_score.hpp"
#include "apps/kinema/attitude_score.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/json_writer.hpp"
#include "classifiers/training/activity_model_file.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema eval activity DIR --model FILE [--device NAME] [--settle S] [--confirm N] [--smooth N]\n"
    "                            [--no-gyro] [--json FILE]\n"
    "\n"
    "Runs the activity classifier with the model FILE over every recording in DIR\n"
    "(only those whose `# device:` is NAME with --device) and scores it row by row\n"
    "against the rows' `label`, over rows labelled with one of the model's classes,\n"
    "leaving out S seconds after each true change (default 2): accuracy, macro F1,\n"
    "per-class F1, confusion matrix, and the median decision latency (t_emit of the\n"
    "first event reporting a new true label, minus the change). --json FILE writes\n"
    "the same as JSON. --confirm N, --smooth N override the classifier's hysteresis.\n"
    "--no-gyro leaves the gyroscope columns out, as an accelerometer-only device\n"
    "would have recorded the motion (a model trained with `kinema train activity\n"
    "--no-gyro`, or any model on such input).\n";

}  // namespace

int eval_activity(Args& args) {
  if (args.help()) return print_help(kHelp);
  std::string model_path, device, json_path;
  args.value("model", model_path);
  args.value("device", device);
  args.value("json", json_path);
  double settle_s = 2.0;
  ActivityClassifierSettings cs;  // confirm 0: the model's own choice
  args.number("settle", {0.0, 60.0, "s"}, settle_s);
  args.number("confirm", {1, 255, "", true}, cs.confirm_windows);
  args.number("smooth", {1, ActivityClassifier::kMaxSmoothingWindows, "", true}, cs.smoothing_windows);
  ReplayOptions replay;
  replay.drop_gyro = args.flag("no-gyro");
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty() || pos.size() != 1 || model_path.empty()) {
    std::fprintf(stderr, "kinema eval activity: %s\n%s",
                 args.error().empty() ? "give DIR and --model FILE" : args.error().c_str(), kHelp);
    return kExitUsage;
  }
  std::string error;
  auto model = training::load_activity_model(model_path, error);
  if (!model) {
    std::fprintf(stderr, "kinema eval activity: %s\n", error.c_str());
    return kExitBadInput;
  }
  cs.model = &model->view();
  eval::ActivityScore score(model->labels);
  size_t scored_files = 0;
  std::string why_none;
  const std::vector<std::string> files = eval::list_recordings(pos[0], &why_none);
  if (files.empty()) {
    std::fprintf(stderr, "kinema eval activity: %s\n", why_none.c_str());
    return kExitBadInput;
  }
  for (const std::string& path : files) {
    eval::TruthRows truth;
    if (!eval::read_truth_rows(path, truth, error)) {
      std::fprintf(stderr, "kinema eval activity: %s: skipped (%s)\n", path.c_str(), error.c_str());
      continue;
    }
    if (!device.empty() && truth.device != device) continue;
    std::vector<eval::ActivityMark> events;
    if (!eval::run_activity(path, cs, events, error, replay)) {
      std::fprintf(stderr, "kinema eval activity: %s: skipped (%s)\n", path.c_str(), error.c_str());
      continue;
    }
    score.add_file(truth, std::move(events), settle_s);
    ++scored_files;
  }
  if (scored_files == 0) {
    std::fprintf(stderr, "kinema eval activity: no recordings%s in %s\n",
                 device.empty() ? "" : (" of device " + device).c_str(), pos[0].c_str());
    return kExitBadInput;
  }
  std::printf("files: %zu  settle: %g s  model: %s (%u bytes)\n", scored_files, settle_s, model_path.c_str(),
              activity_model_bytes(model->view()));
  std::fputs(eval::format_activity_report(score).c_str(), stdout);
  if (!json_path.empty()) {
    char head[64];
    std::snprintf(head, sizeof head, "{\"files\":%zu,\"settle\":%g,\"score\":", scored_files, settle_s);
    if (!write_text_file(json_path, head + eval::activity_score_json(score) + "}\n", "kinema eval activity")) {
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace kinema::cli
