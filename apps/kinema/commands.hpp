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

class Args;
/// The kinds of `kinema eval` (apps/kinema/eval_*.cpp), each given the
/// arguments after its name; each answers its own --help.
int eval_gestures(Args& args);
int eval_vertical(Args& args);
int eval_steps(Args& args);
int cmd_pedometer(int argc, char** argv);
/// Activity classification (apps/kinema/cmd_train.cpp, eval_activity.cpp, cmd_export_model.cpp).
int cmd_train(int argc, char** argv);
int cmd_export_model(int argc, char** argv);
int eval_activity(Args& args);
/// `kinema devices` (apps/kinema/cmd_devices.cpp): sensors on this machine.
int cmd_devices(int argc, char** argv);

}  // namespace kinema::cli
