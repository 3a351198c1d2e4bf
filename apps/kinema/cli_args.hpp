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
  /// Takes the value of `--name`; false when absent. A missing or empty value
  /// is an error (false, error() set).
  bool value(const std::string& name, std::string& out);
  /// The positional arguments left after the options were taken; sets error()
  /// when an unknown option remains (or one given twice: only the first is
  /// taken). "-" counts as positional (stdin).
  std::vector<std::string> positional();
  /// Takes `--name` as a number in [range.min, range.max] (a whole one when
  /// range.whole) into `out`, which stays as it is when the option is absent.
  /// False, with error() naming the option, its range and the text given, when
  /// the value is not such a number.
  struct Range {
    double min;
    double max;
    const char* unit = "";  ///< for the message ("s", "m"); empty: none
    bool whole = false;     ///< an integer (counts, folds)
  };
  bool number(const std::string& name, const Range& range, double& out);
  template <typename T>
  bool number(const std::string& name, const Range& range, T& out) {
    double v = static_cast<double>(out);
    if (!number(name, range, v)) return false;
    out = static_cast<T>(v);
    return true;
  }
  const std::string& error() const { return error_; }
  bool help() { return flag("help") || flag("h"); }

 private:
  enum class Found { kAbsent, kEmpty, kValue };
  /// Takes `--name VALUE` or `--name=VALUE` (marked used); kEmpty for an empty or missing value.
  Found find_value(const std::string& name, std::string& out);
  std::vector<std::string> args_;
  std::vector<bool> used_;
  std::vector<std::string> taken_;  ///< options taken, as written ("--rate")
  std::string error_;
};


/// Commands of the form `kinema CMD KIND [ARGS]` (eval, train): no KIND, or
/// `--help` in its place, prints `help` (the overview of the kinds); otherwise
/// `run(kind, args)` gets the arguments after KIND and returns the exit code
/// (it reports unknown kinds, and each kind answers its own `--help`).
int run_kind_command(int argc, char** argv, const char* help,
                     const std::function<int(const std::string& kind, Args& args)>& run);

/// A finite decimal number ("25", "+1.6", "3e0"), the whole text; false for
/// anything else: strtod would also take " 25", "0x10" and "0x1p4".
bool parse_decimal(const std::string& text, double& out);

/// `help` on stdout; kExitOk (a command's answer to --help).
int print_help(const char* help);

}  // namespace kinema::cli
