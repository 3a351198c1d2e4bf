// kinema evaluation — step counting scored as issue 10 defines it and
// ../shared/tools/score_steps.py implements it:
//   counted   the last STEP event's count
//   accuracy  1 - |counted - true_steps| / true_steps (not clipped)
//   P/R/F1    the median (detected - nearest true) time is removed from every
//             detection, then each detection in time order takes the nearest
//             still-unmatched true step within +-tolerance (0.25 s)
//   delay     t_emit - t of every STEP event: median and 95th percentile
//             (numpy's linear interpolation), pooled over files
// Files without true steps (no `# true_steps:` and no event=step rows) are
// scored for false steps only.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "apps/embedded/motion_engine.hpp"
#include "drivers/log/labelled_log.hpp"

#if KINEMA_WITH_STEPS
namespace kinema::eval {

constexpr double kStepToleranceS = 0.25;

/// One STEP event as the engine emitted it.
struct DetectedStep {
  double t_s = 0.0, t_emit_s = 0.0;
  uint32_t count = 0;
  float cadence_spm = 0.0f;
};

/// What a run of the engine over one recording gives.
struct StepRun {
  std::string file;             ///< name without .csv/.csv.gz
  std::string trial, position;  ///< metadata
  bool has_truth = false;       ///< `# true_steps:` or event=step rows present
  int64_t true_steps = 0;       ///< `# true_steps:` (else the number of step rows)
  std::vector<double> true_t_s; ///< event=step times
  std::vector<DetectedStep> detected;
  StepCounterState final_state;
  double duration_s = 0.0;
  bool ok = false;
  std::string error;
};

/// Per-row hook for callers that show progress (the pedometer): the row, the
/// engine after it, and the events it produced.
using StepRowHook = std::function<void(const log::LogRow& row, const MotionEngine& engine)>;
using StepEventHook = std::function<void(const Event& e)>;

/// Runs the whole engine (MotionEngine, defaults + `settings`) over a recording.
StepRun run_steps(log::LabelledLogReader& reader, const MotionEngineSettings& settings,
                  const StepRowHook& on_row = {}, const StepEventHook& on_event = {});
/// resample_hz > 0: the recording's IMU stream is resampled to that rate on
/// its way in (drivers/source/resampled_source.hpp: as a device at that rate
/// would have recorded it), the truth unchanged.
StepRun run_steps_file(const std::string& path, const MotionEngineSettings& settings, float resample_hz = 0.0f);

struct StepScore {
  StepRun run;
  int64_t counted = 0;
  double accuracy = 0.0;  ///< valid when run.has_truth and true_steps > 0
  bool has_accuracy = false;
  int64_t tp = 0, fp = 0, fn = 0;
  double precision = 0.0, recall = 0.0, f1 = 0.0, offset_s = 0.0;
  std::vector<double> delays_s;  ///< t_emit - t per STEP event
  double delay_median_s = 0.0, delay_p95_s = 0.0;
};

/// Scores one run (see the header comment).
StepScore score_steps(StepRun run, double tolerance_s = kStepToleranceS);

struct StepSummary {
  int files = 0;
  int scored = 0;  ///< files with an accuracy
  double mean_accuracy = 0.0, median_accuracy = 0.0;
  int64_t true_steps = 0, counted_steps = 0;
  double precision = 0.0, recall = 0.0, f1 = 0.0;  ///< pooled over files
  std::map<std::string, double> mean_accuracy_per_position;
  std::map<std::string, int> files_per_position;
  bool has_delays = false;
  double delay_median_s = 0.0, delay_p95_s = 0.0;  ///< pooled
  int64_t delays = 0;
  int files_without_truth = 0;     ///< scored for false steps only
  int files_with_false_steps = 0;  ///< of those, files with any step
  int64_t false_steps = 0;         ///< steps counted in them
  double worst_position_accuracy = 0.0;
};

StepSummary summarise_steps(const std::vector<StepScore>& scores);

/// numpy's percentile (linear interpolation between closest ranks), q in [0, 100].
double percentile(std::vector<double> v, double q);

}  // namespace kinema::eval
#endif  // KINEMA_WITH_STEPS
