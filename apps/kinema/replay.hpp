// kinema CLI — runs a labelled log through the pipeline: each good row becomes
// an IMU and/or barometer sample, in file order. Shared by `events`,
// `attitude` and `eval`, so that every command sees the same engine.
#pragma once
#include <functional>
#include <string>

#include "drivers/log/labelled_log.hpp"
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

/// Reads every row of an open reader into the pipeline. Magnetometer readings
/// in rows of their own ride on the next IMU sample.
void replay(log::LabelledLogReader& reader, Pipeline& pipeline, const ReplayHooks& hooks);

}  // namespace kinema::cli
