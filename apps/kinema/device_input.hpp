// kinema CLI — reading sensors on this machine instead of a file: the
// options every reading command shares (--device, --baro, --drdy,
// --iio-root, --dev-root, --duration), opening the source, stopping it on
// Ctrl-C, and the ERROR line for what a device reports.
#pragma once
#include <memory>
#include <string>

#include "apps/kinema/cli_args.hpp"
#include "drivers/log/labelled_log.hpp"
#include "drivers/source/device_source.hpp"

namespace kinema::cli {

/// Usage text for the options, to append to a command's --help.
extern const char* const kDeviceOptionsHelp;

struct DeviceArgs {
  bool present = false;       ///< --device was given
  source::DeviceSpec spec;
  double duration_s = 0.0;    ///< --duration: stop after this much source time; 0 = until Ctrl-C
};

/// Takes the device options from `args`. False with `error` for a bad value
/// or --baro/--drdy without --device.
bool take_device_args(Args& args, DeviceArgs& out, std::string& error);

/// Opens the device source; null after printing why (to stderr, prefixed by
/// `command`), with `exit_code` set (usage error or bad input). The source
/// stops cleanly on SIGINT / SIGTERM.
std::unique_ptr<source::SampleSource> open_cli_device(const DeviceArgs& args, const char* command, int& exit_code);

/// The input of a reading command: the device when --device was given (into
/// `dev`), else the log at `path` opened in `reader`. False after printing
/// why (prefixed by `command`), with `exit_code` set.
bool open_cli_input(const DeviceArgs& args, const std::string& path, const char* command,
                    log::LabelledLogReader& reader, std::unique_ptr<source::SampleSource>& dev, int& exit_code);

/// Whether a sample at `t_us` is still within --duration (counted from the first).
class DurationLimit {
 public:
  explicit DurationLimit(double duration_s) : limit_us_(static_cast<int64_t>(duration_s * 1e6)) {}
  bool keep_going(int64_t t_us);

 private:
  int64_t limit_us_;
  bool started_ = false;
  int64_t first_us_ = 0;
};

/// Writes a source issue as an ERROR event line (JSON Lines, stdout):
/// class, t, t_emit, sensor, code, message, and line / lost_s when known.
void write_issue_json(const source::SourceIssue& issue);

}  // namespace kinema::cli
