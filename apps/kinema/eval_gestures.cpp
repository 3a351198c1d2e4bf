// `kinema eval gestures DIR [--walk DIR2] [--json FILE]`: the gesture scoring
// of ../shared/tools/score_gestures.py (the reference implementation), on the
// engine `kinema events` runs:
// - shake: % of the shake files with a shake, % of the other files with one;
// - each single move: the direction most common among the files' first
//   flicks, % of its files whose first flick has it, % with no flick;
//   whether the six classes' directions are six different ones;
// - % of the pick_up and of the circle_* files with a flick;
// - --walk: every GESTURE in DIR2's recordings is false, per 10 minutes.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "apps/kinema/attitude_score.hpp"
#include "apps/kinema/cli_args.hpp"
#include "apps/kinema/commands.hpp"
#include "apps/kinema/engine_replay.hpp"
#include "apps/kinema/json_writer.hpp"

namespace kinema::cli {
namespace {

constexpr const char* kHelp =
    "usage: kinema eval gestures [--walk DIR2] [--json FILE] DIR\n"
    "\n"
    "Runs the engine over every recording in DIR (one gesture per file,\n"
    "'# truth_gesture:') and prints: shake found in the shake files and in the\n"
    "others; for each single move the most common first-flick direction and\n"
    "the share of files whose first flick has it; flicks in the pick_up and\n"
    "circle files. --walk DIR2: gestures per 10 minutes in DIR2 (all false).\n"
    "The figures are those of ../shared/tools/score_gestures.py.\n";

const char* const kMoves[] = {"move_right", "move_left", "move_up", "move_down",
                              "move_toward_screen", "move_away_from_screen"};
constexpr double kPercent = 100.0;
constexpr double kSecondsPer10Min = 600.0;
constexpr double kSecondsPerMinute = 60.0;

struct FileGestures {
  std::string truth;
  bool shake = false, flick = false;
  std::string first_flick;  ///< direction, "" when none
};

/// Rounded to one decimal, as the reference prints it.
double pct(int part, int whole) {
  return whole > 0 ? static_cast<double>(static_cast<long long>(kPercent * part / whole * 10.0 + 0.5)) / 10.0
                   : 0.0;
}

FileGestures gestures_of(const eval::EngineRun& run) {
  FileGestures g;
  g.truth = run.meta("truth_gesture");
  std::vector<Event> ev;
  for (const Event& e : run.events) {
    if (e.cls == EventClass::kGesture) ev.push_back(e);
  }
  std::stable_sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) { return a.t_us < b.t_us; });
  for (const Event& e : ev) {
    if (e.gesture.kind == GestureKind::kShake) g.shake = true;
    if (e.gesture.kind == GestureKind::kFlick) {
      if (!g.flick) g.first_flick = direction_name(e.gesture.direction);
      g.flick = true;
    }
  }
  return g;
}

}  // namespace

int eval_gestures(Args& args) {
  if (args.help()) return print_help(kHelp);
  std::string json_path, walk_dir;
  args.value("json", json_path);
  const bool walk = args.value("walk", walk_dir);
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty() || pos.size() != 1) {
    std::fprintf(stderr, "kinema eval gestures: %s\n%s",
                 args.error().empty() ? "give one DIR" : args.error().c_str(), kHelp);
    return kExitUsage;
  }
  std::string why_none;
  const std::vector<std::string> files = eval::list_recordings(pos[0], &why_none);
  if (files.empty()) {
    std::fprintf(stderr, "kinema eval gestures: %s\n", why_none.c_str());
    return kExitBadInput;
  }
  // --walk's files are listed first: an empty DIR2 must not pass as "0 gestures".
  const std::vector<std::string> walks = walk ? eval::list_recordings(walk_dir, &why_none) : std::vector<std::string>{};
  if (walk && walks.empty()) {
    std::fprintf(stderr, "kinema eval gestures: %s\n", why_none.c_str());
    return kExitBadInput;
  }
  std::vector<FileGestures> per;
  std::map<std::string, int> class_counts;
  for (const std::string& f : files) {
    const eval::EngineRun run = eval::run_engine(f);
    if (!run.ok) {
      std::fprintf(stderr, "kinema eval gestures: %s: skipped (%s)\n", f.c_str(), run.error.c_str());
      continue;
    }
    per.push_back(gestures_of(run));
    ++class_counts[per.back().truth];
  }
  if (per.empty()) {
    std::fprintf(stderr, "kinema eval gestures: no recording in %s could be read\n", pos[0].c_str());
    return kExitBadInput;
  }
  int shake_n = 0, shake_hit = 0, other_n = 0, other_hit = 0;
  int pick_n = 0, pick_flick = 0, circle_n = 0, circle_flick = 0;
  for (const FileGestures& g : per) {
    if (g.truth == "shake") {
      ++shake_n;
      shake_hit += g.shake;
    } else {
      ++other_n;
      other_hit += g.shake;
    }
    if (g.truth == "pick_up") {
      ++pick_n;
      pick_flick += g.flick;
    }
    if (g.truth.rfind("circle", 0) == 0) {
      ++circle_n;
      circle_flick += g.flick;
    }
  }
  std::printf("files: %zu\n", per.size());
  std::printf("shake files with a shake: %.1f%%   other files with a shake: %.1f%%\n",
              pct(shake_hit, shake_n), pct(other_hit, other_n));
  JsonLine json(nullptr);
  json.integer("files", static_cast<int64_t>(per.size()))
      .num("shake_files_with_shake_pct", pct(shake_hit, shake_n), 1)
      .num("other_files_with_shake_pct", pct(other_hit, other_n), 1);
  std::string moves_json = "{";
  std::vector<std::string> majorities;
  bool all_have_majority = true;
  for (const char* move : kMoves) {
    std::vector<std::string> firsts;
    for (const FileGestures& g : per) {
      if (g.truth == move) firsts.push_back(g.first_flick);
    }
    // Most common direction; ties go to the one seen first (as Counter.most_common).
    std::vector<std::pair<std::string, int>> counts;
    int none = 0;
    for (const std::string& d : firsts) {
      if (d.empty()) {
        ++none;
        continue;
      }
      auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == d; });
      if (it == counts.end()) counts.emplace_back(d, 1); else ++it->second;
    }
    std::string majority;
    int best = 0;
    for (const auto& c : counts) {
      if (c.second > best) {
        best = c.second;
        majority = c.first;
      }
    }
    const int n = static_cast<int>(firsts.size());
    if (n > 0) {
      majorities.push_back(majority);
      all_have_majority = all_have_majority && !majority.empty();
    }
    std::printf("  %-24s n=%3d majority=%-3s first-flick-is-majority=%5.1f%% no-flick=%5.1f%%", move, n,
                majority.empty() ? "-" : majority.c_str(), pct(best, n), pct(none, n));
    std::string dirs_json = "{";
    for (size_t i = 0; i < counts.size(); ++i) {
      std::printf(" %s:%d", counts[i].first.c_str(), counts[i].second);
      dirs_json += (i ? "," : "") + json_quote(counts[i].first) + ":" + std::to_string(counts[i].second);
    }
    std::printf("\n");
    JsonLine m(nullptr);
    m.integer("files", n).num("first_flick_is_majority_pct", pct(best, n), 1).num("no_flick_pct", pct(none, n), 1);
    if (!majority.empty()) m.str("majority_direction", majority);
    m.raw("first_flick_directions", dirs_json + "}");
    moves_json += (moves_json.size() > 1 ? "," : "") + json_quote(move) + ":" + m.text() + "}";
  }
  std::vector<std::string> sorted = majorities;
  std::sort(sorted.begin(), sorted.end());
  const bool distinct = !majorities.empty() && all_have_majority &&
                        std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
  std::printf("six majority directions distinct: %s\n", distinct ? "True" : "False");
  std::printf("pick_up files with a flick: %.1f%%   circle files with a flick: %.1f%%\n", pct(pick_flick, pick_n),
              pct(circle_flick, circle_n));
  json.raw("moves", moves_json + "}").boolean("majority_directions_distinct", distinct)
      .num("pick_up_files_with_flick_pct", pct(pick_flick, pick_n), 1)
      .num("circle_files_with_flick_pct", pct(circle_flick, circle_n), 1);
  if (walk) {
    int64_t gestures = 0;
    double seconds = 0.0;
    int nfiles = 0;
    for (const std::string& f : walks) {
      const eval::EngineRun run = eval::run_engine(f);
      if (!run.ok) {
        std::fprintf(stderr, "kinema eval gestures: %s: skipped (%s)\n", f.c_str(), run.error.c_str());
        continue;
      }
      ++nfiles;
      seconds += run.last_t_s - run.first_t_s;
      for (const Event& e : run.events) gestures += e.cls == EventClass::kGesture;
    }
    if (nfiles == 0) {
      std::fprintf(stderr, "kinema eval gestures: no recording in %s could be read\n", walk_dir.c_str());
      return kExitBadInput;
    }
    const double per_10min = seconds > 0.0 ? gestures / (seconds / kSecondsPer10Min) : 0.0;
    std::printf("walk: %d files, %.1f min, %lld gestures, %.2f per 10 min\n", nfiles, seconds / kSecondsPerMinute,
                static_cast<long long>(gestures), per_10min);
    JsonLine w(nullptr);
    w.integer("files", nfiles).num("minutes", seconds / kSecondsPerMinute, 1).integer("gestures", gestures)
        .num("false_per_10min", per_10min, 2);
    json.raw("walk", w.text() + "}");
  }
  if (!json_path.empty()) {
    if (!write_text_file(json_path, json.text() + "}\n", "kinema eval gestures")) return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace kinema::cli
