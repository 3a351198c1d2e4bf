// kinema CLI — which activity model a command runs: a model file given with
// --model, or the default compiled into the binary (models/spsw-phone.inc:
// a phone in a trouser pocket, seated / standing_up / walking / turning /
// sitting_down; it keeps calling a walk a walk in pockets, bags and pouches it
// was not trained on, where hapt-waist, fitted to one waist mount, says
// "lying"; see models/README.md).
#pragma once
#include <memory>
#include <string>

#include "apps/embedded/motion_engine.hpp"
#include "classifiers/activity_model.hpp"
#include "classifiers/training/activity_model_file.hpp"

namespace kinema::cli {

/// The built-in default model (constant data, as firmware holds it).
const ActivityModel& default_activity_model();

/// `path` empty: the default. Else the file, kept alive by `holder`; nullptr
/// with `error` when it cannot be loaded.
const ActivityModel* select_activity_model(const std::string& path,
                                           std::unique_ptr<training::HostActivityModel>& holder,
                                           std::string& error);

/// A command's --model: settings.activity.model from `path` (empty: the
/// default), the file kept alive by `holder`. False, with the reason on
/// stderr after "COMMAND: ", when it cannot be loaded. True and nothing set
/// in a build without the classifier.
bool take_activity_model(const std::string& path, const char* command, MotionEngineSettings& settings,
                         std::unique_ptr<training::HostActivityModel>& holder);

}  // namespace kinema::cli
