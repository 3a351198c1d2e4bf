// kinema CLI — which activity model a command runs: a model file given with
// --model, or a default compiled into the binary, picked by the input's
// sensors: models/spsw-phone.inc for input with a gyroscope (a phone in a
// trouser pocket, seated / standing_up / walking / turning / sitting_down; it
// keeps calling a walk a walk in pockets, bags and pouches it was not trained
// on, where hapt-waist, fitted to one waist mount, says "lying"), and
// models/spsw-phone-accel.inc, the same data and labels trained with the
// gyroscope left out, for input without one (the gyroscope model reads every
// rate there as 0, which it never saw: macro F1 0.54 on its own training
// files so read; see models/README.md, "Input without a gyroscope").
#pragma once
#include <memory>
#include <string>

#include "apps/embedded/motion_engine.hpp"
#include "classifiers/activity_model.hpp"
#include "classifiers/training/activity_model_file.hpp"
#include "drivers/log/labelled_log.hpp"
#include "drivers/source/sample_source.hpp"

namespace kinema::cli {

/// The built-in default model for input with a gyroscope or without one
/// (constant data, as firmware holds it).
const ActivityModel& default_activity_model(bool has_gyro = true);

/// Whether a command's input has a gyroscope: every device kinema drives
/// does (`device` set); a log, when it has the gx, gy, gz columns.
bool input_has_gyro(const log::LabelledLogReader& reader, const source::SampleSource* device);

/// `path` empty: the default for `has_gyro`. Else the file, kept alive by
/// `holder`; nullptr with `error` when it cannot be loaded.
const ActivityModel* select_activity_model(const std::string& path, bool has_gyro,
                                           std::unique_ptr<training::HostActivityModel>& holder,
                                           std::string& error);

/// A command's --model: settings.activity.model from `path` (empty: the
/// default for input with or without a gyroscope, `has_gyro`), the file kept
/// alive by `holder`. False, with the reason on stderr after "COMMAND: ",
/// when it cannot be loaded. True and nothing set in a build without the
/// classifier.
bool take_activity_model(const std::string& path, bool has_gyro, const char* command, MotionEngineSettings& settings,
                         std::unique_ptr<training::HostActivityModel>& holder);

}  // namespace kinema::cli
