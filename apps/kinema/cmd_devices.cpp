// `kinema devices`: the sensors this machine offers to --device, --baro and --drdy.
#include <cstdio>
#include <string>
#include <vector>

#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "drivers/source/device_list.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema devices [--iio-root DIR] [--dev-root DIR] [--no-probe]\n"
    "\n"
    "Lists what `kinema events --device` can read: Linux IIO devices (with\n"
    "their channels and whether they have a buffer), the known chips answering\n"
    "on each /dev/i2c-N at 0x68/0x69 (MPU-6050, MPU-9250, ICM-20948) and\n"
    "0x76/0x77 (BMP280, BME280, BMP388, BMP390), and GPIO chips for --drdy.\n"
    "One line per device: ROLE SPEC DESCRIPTION; notes on stderr.\n"
    "\n"
    "  --iio-root DIR  IIO sysfs root (default /sys/bus/iio/devices)\n"
    "  --dev-root DIR  where i2c-N and gpiochipN are (default /dev)\n"
    "  --no-probe      list I2C buses without reading their chips' ID registers\n";

}  // namespace

int cmd_devices(int argc, char** argv) {
  Args args(argc, argv);
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  source::ListOptions options;
  args.value("iio-root", options.iio_sysfs_root);
  args.value("dev-root", options.dev_root);
  options.probe_i2c = !args.flag("no-probe");
  const std::vector<std::string> rest = args.positional();
  if (!args.error().empty() || !rest.empty()) {
    std::fprintf(stderr, "kinema devices: %s\n%s",
                 args.error().empty() ? "no arguments expected" : args.error().c_str(), kHelp);
    return kExitUsage;
  }
  std::vector<std::string> notes;
  const std::vector<source::FoundDevice> found = source::list_available_devices(options, notes);
  for (const source::FoundDevice& d : found) {
    std::printf("%-5s %-28s %s\n", d.role.c_str(), d.spec.c_str(), d.description.c_str());
  }
  for (const std::string& n : notes) std::fprintf(stderr, "kinema devices: %s\n", n.c_str());
  if (found.empty()) std::fprintf(stderr, "kinema devices: nothing found\n");
  return kExitOk;
}

}  // namespace kinema::cli
