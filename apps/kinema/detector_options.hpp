// kinema CLI — the detector settings that `kinema events` and `kinema
// pedometer` let a user set (issue 10: a settable user height; issue 11: the
// current activity re-emitted every N seconds; issue 12: gesture sensitivity
// and the floor height). Each is checked against a sensible range, so a bad
// value is a usage error that names the option and the range. A command
// takes only the options whose detectors it shows: the pedometer shows no
// gestures or floors, so it takes --height-m alone.
#pragma once
#include <string>

#include "apps/embedded/motion_engine.hpp"
#include "apps/kinema/cli_args.hpp"

namespace kinema::cli {

/// Which detector options a command takes (a bit set).
enum DetectorOption : unsigned {
  kOptionHeight = 1u << 0,              ///< --height-m
  kOptionActivityEvery = 1u << 1,       ///< --activity-every
  kOptionGestureSensitivity = 1u << 2,  ///< --gesture-sensitivity
  kOptionFloorHeight = 1u << 3,         ///< --floor-height
  kAllDetectorOptions = kOptionHeight | kOptionActivityEvery | kOptionGestureSensitivity | kOptionFloorHeight,
};

/// The lines of `which` options for a command's --help (those of detectors
/// this build has).
std::string detector_options_help(unsigned which = kAllDetectorOptions);

/// Takes the `which` options (those of detectors this build has) from `args`
/// into `settings`. False, with `error` set, when a value is not a number in
/// range.
bool take_detector_options(Args& args, MotionEngineSettings& settings, std::string& error,
                           unsigned which = kAllDetectorOptions);

}  // namespace kinema::cli
