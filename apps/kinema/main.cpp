// kinema — command-line driver of the motion-sensing engine.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "apps/kinema/commands.hpp"

namespace {

constexpr const char* kUsage =
    "usage: kinema COMMAND [ARGS]\n"
    "\n"
    "commands:\n"
    "  events [FILE|-]     run the pipeline over a labelled log, JSON Lines on stdout\n"
    "  attitude [FILE|-]   fused attitude per IMU sample, CSV on stdout\n"
    "  simulate SCENARIO   write a simulated labelled log with its truth\n"
    "  eval attitude DIR   score the attitude filter on recordings with truth\n"
    "  eval steps DIR      score the step counter (accuracy, step F1, delays, false steps)\n"
    "  pedometer [FILE|-]  count steps with a live display, summary and --plot\n"
    "  eval gestures DIR   score shake and flick detection (one gesture per file)\n"
    "  eval vertical DIR   score stairs/lift detection and altitude change\n"
    "  eval activity DIR --model FILE   score activity classification row by row\n"
    "  train activity DIR --out FILE    train an activity model (OpenCV), CV by subject\n"
    "  export-model FILE --out NAME.inc an activity model as C++ constant data\n"
    "  devices             list the IMUs, barometers and GPIO lines found here\n"
    "\n"
    "'kinema COMMAND --help' describes each. Exit status: 0 success, 1 bad input,\n"
    "2 bad usage.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace kinema::cli;
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  const char* cmd = argv[1];
  if (std::strcmp(cmd, "--help") == 0 || std::strcmp(cmd, "-h") == 0 || std::strcmp(cmd, "help") == 0) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (std::strcmp(cmd, "--version") == 0) {
    std::printf("kinema %s\n", KINEMA_VERSION);
    return kExitOk;
  }
  int rc = -1;
  // The host side catches what libraries throw here, at the boundary.
  try {
    if (std::strcmp(cmd, "events") == 0) rc = cmd_events(argc - 2, argv + 2);
    else if (std::strcmp(cmd, "attitude") == 0) rc = cmd_attitude(argc - 2, argv + 2);
    else if (std::strcmp(cmd, "simulate") == 0) rc = cmd_simulate(argc - 2, argv + 2);
    else if (std::strcmp(cmd, "eval") == 0) rc = cmd_eval(argc - 2, argv + 2);
    // further commands: one line each, declared in apps/kinema/commands.hpp
    else if (std::strcmp(cmd, "devices") == 0) rc = cmd_devices(argc - 2, argv + 2);
    else if (std::strcmp(cmd, "pedometer") == 0) rc = cmd_pedometer(argc - 2, argv + 2);
    else if (std::strcmp(cmd, "train") == 0) rc = cmd_train(argc - 2, argv + 2);
    else if (std::strcmp(cmd, "export-model") == 0) rc = cmd_export_model(argc - 2, argv + 2);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinema %s: %s\n", cmd, e.what());
    return kExitBadInput;
  }
  if (rc < 0) {
    std::fprintf(stderr, "kinema: unknown command '%s'\n\n%s", cmd, kUsage);
    return kExitUsage;
  }
  // Output that did not reach stdout (a full disk, a closed descriptor) is a
  // failed run, not a success with nothing said.
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    const char* why = errno != 0 ? std::strerror(errno) : "write error";
    if (rc == kExitOk) std::fprintf(stderr, "kinema %s: cannot write stdout (%s)\n", cmd, why);
    return rc == kExitOk ? kExitBadInput : rc;
  }
  return rc;
}
