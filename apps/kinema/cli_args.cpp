#include "apps/kinema/cli_args.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "apps/kinema/commands.hpp"

namespace kinema::cli {

Args::Args(int argc, char** argv) : args_(argv, argv + argc), used_(args_.size(), false) {}

bool Args::flag(const std::string& name) {
  const std::string want = (name.size() == 1 ? "-" : "--") + name;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (!used_[i] && args_[i] == want) {
      used_[i] = true;
      return true;
    }
  }
  return false;
}

bool Args::value(const std::string& name, std::string& out) {
  const std::string want = "--" + name;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (used_[i]) continue;
    if (args_[i] == want) {
      used_[i] = true;
      if (i + 1 >= args_.size()) {
        error_ = "option " + want + " needs a value";
        return false;
      }
      used_[i + 1] = true;
      out = args_[i + 1];
      return true;
    }
    if (args_[i].compare(0, want.size() + 1, want + "=") == 0) {
      used_[i] = true;
      out = args_[i].substr(want.size() + 1);
      return true;
    }
  }
  return false;
}

std::vector<std::string> Args::positional() {
  std::vector<std::string> out;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (used_[i]) continue;
    const std::string& a = args_[i];
    if (a.size() > 1 && a[0] == '-') {
      if (error_.empty()) error_ = "unknown option " + a;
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

bool Args::number(const std::string& name, const Range& range, double& out) {
  std::string text;
  if (!value(name, text)) return true;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool parsed = !text.empty() && end != nullptr && *end == '\0' && std::isfinite(v);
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
