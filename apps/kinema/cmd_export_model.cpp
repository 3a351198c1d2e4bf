// `kinema export-model FILE --out NAME.inc`: a model file as C++ constant
// data (a constexpr kinema::ActivityModel and its arrays) for firmware builds
// and for the model compiled into `kinema events` as its default.
#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/json_writer.hpp"
#include "classifiers/training/activity_model_file.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema export-model FILE --out NAME.inc [--namespace NS]\n"
    "\n"
    "Writes the activity model FILE (from `kinema train activity`) as C++ source:\n"
    "`NS::kModel`, a constexpr kinema::ActivityModel over constant arrays, ready to\n"
    "sit in flash. NS defaults to kinema::models::<file name, '-' as '_'>.\n";

std::string default_namespace(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  name = name.substr(0, name.find('.'));
  for (char& c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)))) c = '_';
  }
  return "kinema::models::" + name;
}

}  // namespace

int cmd_export_model(int argc, char** argv) {
  Args args(argc, argv);
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  std::string out_path, ns;
  args.value("out", out_path);
  args.value("namespace", ns);
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty() || pos.size() != 1 || out_path.empty()) {
    std::fprintf(stderr, "kinema export-model: %s\n%s",
                 args.error().empty() ? "give FILE and --out NAME.inc" : args.error().c_str(), kHelp);
    return kExitUsage;
  }
  std::string error;
  auto model = training::load_activity_model(pos[0], error);
  if (!model) {
    std::fprintf(stderr, "kinema export-model: %s\n", error.c_str());
    return kExitBadInput;
  }
  const std::string origin = pos[0].substr(pos[0].find_last_of('/') + 1);
  const std::string source =
      training::activity_model_source(*model, ns.empty() ? default_namespace(pos[0]) : ns, origin);
  return write_text_file(out_path, source, "kinema export-model") ? kExitOk : kExitBadInput;
}

}  // namespace kinema::cli
