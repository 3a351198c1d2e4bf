// kinema CLI — one function per subcommand. Each takes the arguments after
// the subcommand name and returns the process exit code:
// 0 success, 1 bad input (unreadable or malformed file), 2 bad usage.
#pragma once

namespace kinema::cli {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;

int cmd_events(int argc, char** argv);
int cmd_attitude(int argc, char** argv);
int cmd_simulate(int argc, char** argv);
int cmd_eval(int argc, char** argv);

}  // namespace kinema::cli
