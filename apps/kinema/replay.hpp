// kinema CLI — runs a labelled log through the pipeline: each good row becomes
// an IMU and/or barometer sample, in file order. Shared by `events`,
// `attitude` and `eval`, so that every command sees the same engine.
#pragma once
#include <functional>
#include <string>

#include "drivers/log/labelled_log.hpp"
#include "drivers/source/sample_source.hpp"
#include "engine/pipeline.hpp"

namespace kinema::cli {

/// Settings for a recording: the defaults, with the nominal rate taken from
/// the log's `# rate_hz:` metadata when it has one.
PipelineSettings settings_for(const log::LabelledLogReader& reader, PipelineSettings base);

struct ReplayHooks {
  /// After each row's samples were pushed; imu_pushed tells whether the row
  /// carried an IMU sample the pipeline accepted.
  std::function<void(const log::LogRow& row, bool imu_pushed)> on_row;
  /// Every event, in emission order.
  std::function<void(const Event& e)> on_event;
};

/// How a log is replayed, beyond its rows as written.
struct ReplayOptions {
  /// Leave the gyroscope columns out, as an accelerometer-only device would
  /// have recorded the motion (`kinema train activity --no-gyro`: a model for
  /// such devices; `kinema eval activity --no-gyro` scores it). Default false.
  bool drop_gyro = false;
};

/// Reads every row of an open reader into the pipeline. Magnetometer readings
/// in rows of their own ride on the next IMU sample.
void replay(log::LabelledLogReader& reader, Pipeline& pipeline, const ReplayHooks& hooks,
            const ReplayOptions& options = {});

/// The reader's summary line on stderr ("NAME: N rows read, M skipped (first
/// at line L: reason)") when it skipped rows: every command that reads a log,
/// the evaluations too (whose per-row messages are silenced), says so.
void report_skipped_rows(const log::LabelledLogReader& reader);

/// Settings for a sample source (a device, or a log read as a source): the
/// defaults, with the nominal rate the source reports when it knows one.
PipelineSettings settings_for(const source::SampleSource& src, PipelineSettings base);

struct SourceReplayHooks {
  /// Every event, in emission order.
  std::function<void(const Event& e)> on_event;
  /// Every issue the source reports (device faults, malformed log rows).
  std::function<void(const source::SourceIssue& issue)> on_issue;
  /// After each sample was pushed and its events handed out (callers that
  /// show progress: the pedometer's display and plot).
  std::function<void(const source::SourceItem& item)> on_sample;
  /// Asked after each sample with its time; false stops the replay (--duration).
  std::function<bool(int64_t t_us)> keep_going;
};

/// The device path next to replay(): every item of a SampleSource into the
/// pipeline, until the source ends or keep_going says stop.
void replay_source(source::SampleSource& src, Pipeline& pipeline, const SourceReplayHooks& hooks);

}  // namespace kinema::cli
