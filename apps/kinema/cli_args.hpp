// kinema CLI — a small argument scanner shared by the subcommands: options are
// taken by name (`--name`, `--name VALUE`, `--name=VALUE`), whatever is left
// must be positional, and anything unknown is a usage error.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace kinema::cli {

class Args {
 public:
  Args(int argc, char** argv);
  /// True (and consumed) when `--name` is present.
  bool flag(const std::string& name);
  /// Takes the value of `--name`; false when absent. A missing value is an error.
  bool value(const std::string& name, std::string& out);
  /// The positional arguments left after the options were taken; sets error()
  /// when an unknown option remains. "-" counts as positional (stdin).
  std::vector<std::string> positional();
  const std::string& error() const { return error_; }
  bool help() { return flag("help") || flag("h"); }

 private:
  std::vector<std::string> args_;
  std::vector<bool> used_;
  std::string error_;
};

/// A strictly positive decimal number, the whole of `text` (an option's value).
bool parse_positive(const std::string& text, double& out);

/// Commands of the form `kinema CMD KIND [ARGS]` (eval, train): `--help`
/// before or after KIND prints `help`; otherwise `run(kind, args)` gets the
/// arguments after KIND and returns the exit code (it reports unknown kinds).
int run_kind_command(int argc, char** argv, const char* help,
                     const std::function<int(const std::string& kind, Args& args)>& run);

}  // namespace kinema::cli
