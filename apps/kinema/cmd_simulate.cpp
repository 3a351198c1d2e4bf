// kinema simulate — writes a simulated labelled log (drivers/sim).
//
//   kinema simulate SCENARIO [--out FILE|-] [--seed N] [--rate HZ]
//                   [--baro-rate HZ] [--start S] [--duration S] [--no-mag] [--ideal]
//
// Exit codes as in commands.hpp: 0 written, 1 write failure, 2 bad usage.
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "drivers/sim/motion_simulator.hpp"

namespace kinema::cli {
namespace {

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: kinema simulate SCENARIO [options]\n"
               "Writes a simulated labelled log (kinema-log 1): t, accel, gyro, mag, p,\n"
               "true_q*, true_moving, label, event.\n"
               "\n"
               "options:\n"
               "  --out FILE|-     output file, '-' = stdout (default); a .gz name is gzipped\n"
               "  --seed N         seed of all random draws (default 1)\n"
               "  --rate HZ        IMU rate (default 100)\n"
               "  --baro-rate HZ   barometer rate, 0 = none (default 25)\n"
               "  --start S        begin S seconds into the scenario, a clip cut mid-move\n"
               "                   (times still start at 0; default 0)\n"
               "  --duration S     run length in seconds, 0 = the scenario's (default 0)\n"
               "  --no-mag         no magnetometer columns\n"
               "  --ideal          exact sensors: no noise, bias, scale, misalignment,\n"
               "                   hard iron, baro drift or time jitter\n"
               "  -h, --help       this text\n"
               "\n"
               "scenarios:\n");
  for (const std::string& name : sim::scenario_names()) {
    sim::ScenarioInfo info;
    sim::scenario_info(name, &info);
    std::fprintf(out, "  %-12s %s\n", name.c_str(), info.description.c_str());
  }
}

int usage_error(const std::string& message) {
  std::fprintf(stderr, "kinema simulate: %s\n(try 'kinema simulate --help')\n", message.c_str());
  return kExitUsage;
}

bool parse_u64(const std::string& text, uint64_t* value) {
  if (text.empty() || text[0] == '-' || text[0] == '+') return false;
  constexpr int kBase = 10;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, kBase);
  if (errno != 0 || *end != '\0') return false;
  *value = v;
  return true;
}

}  // namespace

int cmd_simulate(int argc, char** argv) {
  Args args(argc, argv);
  if (args.help()) {
    print_usage(stdout);
    return kExitOk;
  }
  sim::SimSettings settings;
  std::string out = "-";
  if (args.flag("no-mag")) settings.mag = false;
  if (args.flag("ideal")) settings.ideal = true;
  if (args.value("out", out) && out.empty()) return usage_error("--out needs a file name or -");
  std::string text;
  if (args.value("seed", text) && !parse_u64(text, &settings.seed))
    return usage_error("bad value '" + text + "' for --seed");
  struct NumberOption {
    const char* name;
    double* value;
  };
  for (const NumberOption& o : {NumberOption{"rate", &settings.imu_rate_hz},
                                NumberOption{"baro-rate", &settings.baro_rate_hz},
                                NumberOption{"start", &settings.start_s},
                                NumberOption{"duration", &settings.duration_s}}) {
    if (args.value(o.name, text) && !parse_decimal(text, *o.value))
      return usage_error("bad value '" + text + "' for --" + o.name);
  }
  const std::vector<std::string> positional = args.positional();
  if (!args.error().empty()) return usage_error(args.error());
  if (positional.empty()) return usage_error("no scenario given");
  if (positional.size() > 1) return usage_error("more than one scenario given");
  const std::string& scenario = positional.front();

  // Settings are checked before anything is written, so that a bad value is a
  // usage error and not a half-written file.
  {
    sim::MotionSimulator check;
    std::string error;
    if (!check.init(scenario, settings, &error)) return usage_error(error);
  }
  std::string error;
  if (!sim::write_log(scenario, settings, out, &error)) {
    std::fprintf(stderr, "kinema simulate: %s\n", error.c_str());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace kinema::cli
