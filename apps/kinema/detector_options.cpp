#include "apps/kinema/detector_options.hpp"

namespace kinema::cli {
namespace {

// Ranges: people are 0.5-2.5 m tall; sensitivity scales every gesture
// threshold by its inverse, from 1/4 (a shake's lobes must reach 48 m/s^2,
// about 5 g) to 4 (the 3 m/s^2 episode trigger falls to 0.75 m/s^2, ordinary
// handling); storeys are 2-10 m; a report period from 0.1 s to an hour.
const Args::Range kHeight{0.5, 2.5, "m"};
const Args::Range kSensitivity{0.25, 4.0};
const Args::Range kFloorHeight{2.0, 10.0, "m"};
const Args::Range kActivityEvery{0.1, 3600.0, "s"};

/// The options this build has (a detector compiled out takes none).
constexpr unsigned kBuilt = (KINEMA_WITH_STEPS ? kOptionHeight : 0u) |
                            (KINEMA_WITH_ACTIVITY ? kOptionActivityEvery : 0u) |
                            (KINEMA_WITH_GESTURES ? kOptionGestureSensitivity : 0u) |
                            (KINEMA_WITH_VERTICAL ? kOptionFloorHeight : 0u);

}  // namespace

std::string detector_options_help(unsigned which) {
  which &= kBuilt;
  if (which == 0) return {};
  std::string help = "Detector settings:\n";
  if (which & kOptionHeight) {
    help += "  --height-m H              user height for the stride model, m (0.5-2.5; default 1.70)\n";
  }
  if (which & kOptionActivityEvery) {
    help += "  --activity-every S        also re-emit the current ACTIVITY every S s (default: on change only)\n";
  }
  if (which & kOptionGestureSensitivity) {
    help += "  --gesture-sensitivity X   scale the gesture thresholds by 1/X (0.25-4; default 1)\n";
  }
  if (which & kOptionFloorHeight) help += "  --floor-height M          height of one FLOOR, m (2-10; default 3)\n";
  return help + "\n";
}

bool take_detector_options(Args& args, MotionEngineSettings& settings, std::string& error, unsigned which) {
  which &= kBuilt;
  bool ok = true;
  // Every option is taken even after a bad one, so none is left to read as unknown.
#if KINEMA_WITH_STEPS
  if (which & kOptionHeight) ok = args.number("height-m", kHeight, settings.steps.user_height_m) && ok;
#endif
#if KINEMA_WITH_ACTIVITY
  if (which & kOptionActivityEvery) {
    ok = args.number("activity-every", kActivityEvery, settings.activity.report_interval_s) && ok;
  }
#endif
#if KINEMA_WITH_GESTURES
  if (which & kOptionGestureSensitivity) {
    ok = args.number("gesture-sensitivity", kSensitivity, settings.gestures.sensitivity) && ok;
  }
#endif
#if KINEMA_WITH_VERTICAL
  if (which & kOptionFloorHeight) {
    ok = args.number("floor-height", kFloorHeight, settings.vertical.floor_height_m) && ok;
  }
#endif
  if (!ok) error = args.error();
  return ok;
}

}  // namespace kinema::cli
