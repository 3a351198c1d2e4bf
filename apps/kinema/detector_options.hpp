// kinema CLI — the detector settings that `kinema events` and `kinema
// pedometer` let a user set (issue 10: a settable user height; issue 11: the
// current activity re-emitted every N seconds; issue 12: gesture sensitivity
// and the floor height). Each is checked against a sensible range, so a bad
// value is a usage error that names the option and the range.
#pragma once
#include <string>

#include "apps/embedded/motion_engine.hpp"
#include "apps/kinema/cli_args.hpp"

namespace kinema::cli {

/// The options' lines for a command's --help.
extern const char* const kDetectorOptionsHelp;

/// Takes --height-m, --activity-every, --gesture-sensitivity and
/// --floor-height (those of detectors this build has) from `args` into
/// `settings`. False, with `error` set, when a value is not a number in range.
bool take_detector_options(Args& args, MotionEngineSettings& settings, std::string& error);

}  // namespace kinema::cli
