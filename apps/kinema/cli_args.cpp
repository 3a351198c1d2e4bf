#include "apps/kinema/cli_args.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "apps/kinema/commands.hpp"

namespace kinema::cli {

Args::Args(int argc, char** argv) : args_(argv, argv + argc), used_(args_.size(), false) {}

bool Args::flag(const std::string& name) {
  const std::string want = (name.size() == 1 ? "-" : "--") + name;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (!used_[i] && args_[i] == want) {
      used_[i] = true;
      taken_.push_back(want);
      return true;
    }
  }
  return false;
}

Args::Found Args::find_value(const std::string& name, std::string& out) {
  const std::string want = "--" + name;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (used_[i]) continue;
    const bool separate = args_[i] == want;
    if (!separate && args_[i].compare(0, want.size() + 1, want + "=") != 0) continue;
    used_[i] = true;
    taken_.push_back(want);
    if (separate && i + 1 < args_.size()) used_[i + 1] = true;
    out = !separate ? args_[i].substr(want.size() + 1) : i + 1 < args_.size() ? args_[i + 1] : "";
    return out.empty() ? Found::kEmpty : Found::kValue;
  }
  return Found::kAbsent;
}

bool Args::value(const std::string& name, std::string& out) {
  std::string text;
  const Found found = find_value(name, text);
  // `--json=` or a trailing `--json` is no file name, not "no file".
  if (found == Found::kEmpty && error_.empty()) error_ = "option --" + name + " needs a value";
  if (found != Found::kValue) return false;
  out = text;
  return true;
}

std::vector<std::string> Args::positional() {
  std::vector<std::string> out;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (used_[i]) continue;
    const std::string& a = args_[i];
    if (a.size() > 1 && a[0] == '-') {
      const std::string name = a.substr(0, a.find('='));
      const bool again = std::find(taken_.begin(), taken_.end(), name) != taken_.end();
      if (error_.empty()) error_ = again ? "option " + name + " given more than once" : "unknown option " + a;
      continue;
    }
    out.push_back(a);
  }
  return out;
}

int run_kind_command(int argc, char** argv, const char* help,
                     const std::function<int(const std::string& kind, Args& args)>& run) {
  if (argc < 1 || std::string(argv[0]) == "--help" || std::string(argv[0]) == "-h") {
    std::fputs(help, argc < 1 ? stderr : stdout);
    return argc < 1 ? kExitUsage : kExitOk;
  }
  const std::string kind = argv[0];
  Args args(argc - 1, argv + 1);
  return run(kind, args);
}

int print_help(const char* help) {
  std::fputs(help, stdout);
  return kExitOk;
}

bool parse_decimal(const std::string& text, double& out) {
  const char* begin = text.c_str();
  const char* end = begin + text.size();
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') ++begin;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool Args::number(const std::string& name, const Range& range, double& out) {
  std::string text;
  if (find_value(name, text) == Found::kAbsent) return true;
  double v = 0.0;
  const bool parsed = parse_decimal(text, v);
  if (parsed && v >= range.min && v <= range.max && (!range.whole || v == std::floor(v))) {
    out = v;
    return true;
  }
  if (error_.empty()) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "--%s needs %s from %g to %g%s%s, not '%s'", name.c_str(),
                  range.whole ? "a whole number" : "a number", range.min, range.max, *range.unit ? " " : "",
                  range.unit, text.c_str());
    error_ = msg;
  }
  return false;
}

}  // namespace kinema::cli
