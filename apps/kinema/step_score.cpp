#include "apps/kinema/step_score.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>
#include <memory>

#include "apps/kinema/replay.hpp"
#include "drivers/source/log_source.hpp"
#include "drivers/source/resampled_source.hpp"

#if KINEMA_WITH_STEPS
namespace kinema::eval {
namespace {

constexpr double kSPerUs = 1e-6;
constexpr double kPercentMax = 100.0;
constexpr double kMedianPercent = 50.0;
constexpr double kP95Percent = 95.0;

std::string stem(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  for (const std::string ext : {".csv.gz", ".csv"}) {
    if (name.size() >= ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0) {
      return name.substr(0, name.size() - ext.size());
    }
  }
  return name;
}

}  // namespace

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q / kPercentMax * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

namespace {

/// Every STEP event into run.detected.
void keep_step(StepRun& run, const Event& e) {
  if (e.cls != EventClass::kStep) return;
  run.detected.push_back(DetectedStep{e.t_us * kSPerUs, e.t_emit_us * kSPerUs, e.step.count, e.step.cadence_spm});
}

/// The truth rows (event=step) and the time span, row by row.
struct RowTally {
  bool first = true;
  double t0_s = 0.0, t1_s = 0.0;
  void add(StepRun& run, const log::LogRow& row) {
    if (first) t0_s = row.t_s;
    first = false;
    t1_s = row.t_s;
    if (row.event == "step") run.true_t_s.push_back(row.t_s);
  }
};

/// What every run ends with: metadata, the truth's count, time order.
void finish_run(StepRun& run, const log::LabelledLogReader& reader, const RowTally& rows,
                const StepCounterState& state, const std::string& error) {
  run.trial = reader.meta("trial");
  run.position = reader.meta("position");
  run.final_state = state;
  run.duration_s = rows.t1_s - rows.t0_s;
  // '# true_steps:' is a count: strtoll read "1e2" as 1 (accuracy -25) and
  // "abc" as 0. Anything else is reported and the event=step rows count.
  const std::string meta_steps = reader.meta("true_steps");
  int64_t meta_count = -1;
  const char* end = meta_steps.data() + meta_steps.size();
  const auto [ptr, ec] = std::from_chars(meta_steps.data(), end, meta_count);
  const bool meta_ok = !meta_steps.empty() && ec == std::errc() && ptr == end && meta_count >= 0;
  if (!meta_steps.empty() && !meta_ok) {
    std::fprintf(stderr, "%s: '# true_steps: %s' is no count of steps; ignored (%zu event=step rows)\n",
                 reader.name().c_str(), meta_steps.c_str(), run.true_t_s.size());
  }
  run.has_truth = meta_ok || !run.true_t_s.empty();
  run.true_steps = meta_ok ? meta_count : static_cast<int64_t>(run.true_t_s.size());
  std::sort(run.true_t_s.begin(), run.true_t_s.end());
  std::stable_sort(run.detected.begin(), run.detected.end(),
                   [](const DetectedStep& a, const DetectedStep& b) { return a.t_s < b.t_s; });
  run.ok = error.empty();
  run.error = error;
}

/// run_steps_file with the IMU stream resampled to rate_hz on its way in.
StepRun run_steps_resampled(const std::string& path, const MotionEngineSettings& settings, float rate_hz) {
  StepRun run;
  run.file = stem(path);
  source::LogSampleSource src;
  if (!src.open(path)) {
    run.error = src.error();
    return run;
  }
  RowTally rows;
  src.set_row_hook([&](const log::LogRow& row) { rows.add(run, row); });
  source::ResampleSettings rs;
  rs.rate_hz = rate_hz;
  rs.engine_checks = settings.pipeline;  // what the engine refuses passes through
  source::ResampledSource resampled(src, rs);
  MotionEngineSettings s = settings;
  s.pipeline = cli::settings_for(resampled, settings.pipeline);
  auto engine = std::make_unique<MotionEngine>(s);
  cli::SourceReplayHooks hooks;
  hooks.on_event = [&](const Event& e) { keep_step(run, e); };
  cli::replay_source(resampled, engine->pipeline(), hooks);
  cli::report_skipped_rows(src.reader());
  finish_run(run, src.reader(), rows, engine->steps().state(), src.error());
  return run;
}

}  // namespace

StepRun run_steps(log::LabelledLogReader& reader, const MotionEngineSettings& settings,
                  const StepRowHook& on_row, const StepEventHook& on_event) {
  StepRun run;
  run.file = stem(reader.name());
  MotionEngineSettings s = settings;
  s.pipeline = cli::settings_for(reader, settings.pipeline);
  // Detector state can be large for a stack; the host keeps the engine on the heap.
  auto engine = std::make_unique<MotionEngine>(s);
  cli::ReplayHooks hooks;
  RowTally rows;
  hooks.on_row = [&](const log::LogRow& row, bool) {
    rows.add(run, row);
    if (on_row) on_row(row, *engine);
  };
  hooks.on_event = [&](const Event& e) {
    if (on_event) on_event(e);
    keep_step(run, e);
  };
  cli::replay(reader, engine->pipeline(), hooks);
  cli::report_skipped_rows(reader);
  finish_run(run, reader, rows, engine->steps().state(), reader.error());
  return run;
}

StepRun run_steps_file(const std::string& path, const MotionEngineSettings& settings, float resample_hz) {
  if (resample_hz > 0.0f) return run_steps_resampled(path, settings, resample_hz);
  log::LabelledLogReader reader;
  reader.set_diagnostic_sink([](const std::string&) {});  // counted; one summary line per file
  if (!reader.open(path)) {
    StepRun run;
    run.file = stem(path);
    run.error = reader.error();
    return run;
  }
  return run_steps(reader, settings);
}

StepScore score_steps(StepRun run, double tolerance_s) {
  StepScore sc;
  sc.run = std::move(run);
  const std::vector<double>& truth = sc.run.true_t_s;
  const std::vector<DetectedStep>& det = sc.run.detected;
  // score_steps.py: the last STEP event's count (every event carries one).
  sc.counted = det.empty() ? 0 : det.back().count;
  if (sc.run.has_truth && sc.run.true_steps > 0) {
    sc.has_accuracy = true;
    sc.accuracy = 1.0 - std::fabs(static_cast<double>(sc.counted - sc.run.true_steps)) /
                            static_cast<double>(sc.run.true_steps);
  }
  for (const DetectedStep& d : det) sc.delays_s.push_back(d.t_emit_s - d.t_s);
  if (!sc.delays_s.empty()) {
    sc.delay_median_s = percentile(sc.delays_s, kMedianPercent);
    sc.delay_p95_s = percentile(sc.delays_s, kP95Percent);
  }
  // Matching, as score_steps.py's match().
  if (!det.empty() && !truth.empty()) {
    std::vector<double> diff;
    diff.reserve(det.size());
    for (const DetectedStep& d : det) {
      size_t j = static_cast<size_t>(std::lower_bound(truth.begin(), truth.end(), d.t_s) - truth.begin());
      double nearest;
      if (truth.size() == 1) {
        nearest = truth[0];
      } else {
        j = std::min(std::max<size_t>(j, 1), truth.size() - 1);
        nearest = std::fabs(d.t_s - truth[j - 1]) <= std::fabs(d.t_s - truth[j]) ? truth[j - 1] : truth[j];
      }
      diff.push_back(d.t_s - nearest);
    }
    sc.offset_s = percentile(diff, kMedianPercent);
    std::vector<bool> used(truth.size(), false);
    for (const DetectedStep& d : det) {
      const double t = d.t_s - sc.offset_s;
      const size_t lo = static_cast<size_t>(std::lower_bound(truth.begin(), truth.end(), t - tolerance_s) - truth.begin());
      const size_t hi = static_cast<size_t>(std::upper_bound(truth.begin(), truth.end(), t + tolerance_s) - truth.begin());
      size_t best = truth.size();
      for (size_t k = lo; k < hi; ++k) {
        if (used[k]) continue;
        if (best == truth.size() || std::fabs(truth[k] - t) < std::fabs(truth[best] - t)) best = k;
      }
      if (best != truth.size()) {
        used[best] = true;
        ++sc.tp;
      }
    }
  }
  sc.fp = static_cast<int64_t>(det.size()) - sc.tp;
  sc.fn = static_cast<int64_t>(truth.size()) - sc.tp;
  sc.precision = det.empty() ? 0.0 : static_cast<double>(sc.tp) / static_cast<double>(det.size());
  sc.recall = truth.empty() ? 0.0 : static_cast<double>(sc.tp) / static_cast<double>(truth.size());
  sc.f1 = sc.precision + sc.recall > 0.0 ? 2.0 * sc.precision * sc.recall / (sc.precision + sc.recall) : 0.0;
  return sc;
}

StepSummary summarise_steps(const std::vector<StepScore>& scores) {
  StepSummary s;
  std::vector<double> acc, delays;
  std::map<std::string, std::vector<double>> per_pos;
  int64_t tp = 0, fp = 0, fn = 0;
  for (const StepScore& sc : scores) {
    ++s.files;
    tp += sc.tp;
    fp += sc.fp;
    fn += sc.fn;
    s.true_steps += sc.run.true_steps;
    s.counted_steps += sc.counted;
    delays.insert(delays.end(), sc.delays_s.begin(), sc.delays_s.end());
    if (sc.has_accuracy) {
      acc.push_back(sc.accuracy);
      per_pos[sc.run.position].push_back(sc.accuracy);
    }
    if (!sc.run.has_truth) {
      ++s.files_without_truth;
      s.false_steps += sc.counted;
      if (sc.counted > 0) ++s.files_with_false_steps;
    }
  }
  s.scored = static_cast<int>(acc.size());
  if (!acc.empty()) {
    double sum = 0.0;
    for (double a : acc) sum += a;
    s.mean_accuracy = sum / static_cast<double>(acc.size());
    s.median_accuracy = percentile(acc, kMedianPercent);
  }
  s.worst_position_accuracy = acc.empty() ? 0.0 : 1.0;
  for (const auto& [pos, v] : per_pos) {
    double sum = 0.0;
    for (double a : v) sum += a;
    s.mean_accuracy_per_position[pos] = sum / static_cast<double>(v.size());
    s.files_per_position[pos] = static_cast<int>(v.size());
    s.worst_position_accuracy = std::min(s.worst_position_accuracy, s.mean_accuracy_per_position[pos]);
  }
  s.precision = tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0;
  s.recall = tp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 0.0;
  s.f1 = s.precision + s.recall > 0.0 ? 2.0 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  s.delays = static_cast<int64_t>(delays.size());
  if (!delays.empty()) {
    s.has_delays = true;
    s.delay_median_s = percentile(delays, kMedianPercent);
    s.delay_p95_s = percentile(delays, kP95Percent);
  }
  return s;
}

}  // namespace kinema::eval
#endif  // KINEMA_WITH_STEPS
