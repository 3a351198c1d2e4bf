#include "apps/kinema/detector_options.hpp"

#include <cstdio>

namespace kinema::cli {
namespace {

/// One settable value: its option name, accepted range and unit for the message.
struct Range {
  const char* option;
  double min;
  double max;
  const char* unit;
};

// Ranges: people are 0.5-2.5 m tall; sensitivity scales every gesture
// threshold by its inverse, from 1/4 (a shake's lobes must reach 48 m/s^2,
// about 5 g) to 4 (the 3 m/s^2 episode trigger falls to 0.75 m/s^2, ordinary
// handling); storeys are 2-10 m; a report period from 0.1 s to an hour.
constexpr Range kHeight{"height-m", 0.5, 2.5, "m"};
constexpr Range kSensitivity{"gesture-sensitivity", 0.25, 4.0, ""};
constexpr Range kFloorHeight{"floor-height", 2.0, 10.0, "m"};
constexpr Range kActivityEvery{"activity-every", 0.1, 3600.0, "s"};

/// Reads `--range.option` into `out` if present: true when absent or valid.
bool take(Args& args, const Range& range, float& out, std::string& error) {
  std::string text;
  if (!args.value(range.option, text)) return true;
  double v = 0.0;
  if (!parse_positive(text, v) || v < range.min || v > range.max) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "--%s needs a number from %g to %g%s%s, not '%s'", range.option,
                  range.min, range.max, *range.unit ? " " : "", range.unit, text.c_str());
    error = msg;
    return false;
  }
  out = static_cast<float>(v);
  return true;
}

}  // namespace

const char* const kDetectorOptionsHelp =
    "Detector settings:\n"
    "  --height-m H              user height for the stride model, m (0.5-2.5; default 1.70)\n"
    "  --activity-every S        also re-emit the current ACTIVITY every S s (default: on change only)\n"
    "  --gesture-sensitivity X   scale the gesture thresholds by 1/X (0.25-4; default 1)\n"
    "  --floor-height M          height of one FLOOR, m (2-10; default 3)\n"
    "\n";

bool take_detector_options(Args& args, MotionEngineSettings& settings, std::string& error) {
  bool ok = true;
  // Every option is taken even after a bad one, so none is left to read as unknown.
#if KINEMA_WITH_STEPS
  ok = take(args, kHeight, settings.steps.user_height_m, error) && ok;
#endif
#if KINEMA_WITH_ACTIVITY
  ok = take(args, kActivityEvery, settings.activity.report_interval_s, error) && ok;
#endif
#if KINEMA_WITH_GESTURES
  ok = take(args, kSensitivity, settings.gestures.sensitivity, error) && ok;
#endif
#if KINEMA_WITH_VERTICAL
  ok = take(args, kFloorHeight, settings.vertical.floor_height_m, error) && ok;
#endif
  return ok;
}

}  // namespace kinema::cli
