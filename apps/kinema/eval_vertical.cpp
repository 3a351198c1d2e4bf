// `kinema eval vertical DIR|FILE [--json FILE]`: the vertical-motion scoring
// of ../shared/tools/score_vertical.py (the reference implementation), on the
// engine `kinema events` runs. Segments are maximal runs of one label among
// stairs_up, stairs_down, elevator_up, elevator_down; a segment is found when
// an ascending/descending VERTICAL event with its direction and `via` starts
// in [start - 5 s, end + 5 s]; a false alarm is such an event outside every
// segment's window. Altitude: the pressure's change over the segment (mean of
// its first and last three pressure rows, the reference's formula) against
// the engine's: altitude_m of the last VERTICAL, FLOOR or END event in the
// window minus that of the first one (0 when none falls there).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
    "usage: kinema eval vertical [--json FILE] DIR|FILE\n"
    "\n"
    "Runs the engine over labelled stairs/lift recordings and prints per\n"
    "segment (stairs_up, stairs_down, elevator_up, elevator_down) whether a\n"
    "VERTICAL event with its direction and via starts in it (5 s slack), the\n"
    "altitude change the pressure implies and the one the engine reports,\n"
    "then false alarms and the mean |altitude error|. The figures are those\n"
    "of ../shared/tools/score_vertical.py.\n";

constexpr double kSlack_s = 5.0;
constexpr double kMicros = 1e-6;
constexpr int kEndRows = 3;  ///< pressure rows averaged at each end of a segment
constexpr double kSecondsPer10Min = 600.0;
constexpr double kSecondsPerMinute = 60.0;

/// The reference scorer's barometric formula (the seed's, in metres).
double reference_altitude_m(double p_hpa) { return 44330.77 * (1.0 - std::pow(p_hpa / 1013.25, 1.0 / 5.25588)); }

struct Want {
  const char* label;
  VerticalState state;
  VerticalVia via;
};
const Want kWant[] = {{"stairs_up", VerticalState::kAscending, VerticalVia::kStairs},
                      {"stairs_down", VerticalState::kDescending, VerticalVia::kStairs},
                      {"elevator_up", VerticalState::kAscending, VerticalVia::kElevator},
                      {"elevator_down", VerticalState::kDescending, VerticalVia::kElevator}};

struct Segment {
  int want = -1;
  double t0 = 0.0, t1 = 0.0;
  bool found = false, direction_found = false;
  double dh_true = 0.0, dh_reported = 0.0;
};

struct AltitudeReport {
  double t_s;
  double altitude_m;
};

}  // namespace

int eval_vertical(Args& args) {
  if (args.help()) return print_help(kHelp);
  std::string json_path;
  args.value("json", json_path);
  const std::vector<std::string> pos = args.positional();
  if (!args.error().empty() || pos.size() != 1) {
    std::fprintf(stderr, "kinema eval vertical: %s\n%s",
                 args.error().empty() ? "give one DIR or FILE" : args.error().c_str(), kHelp);
    return kExitUsage;
  }
  struct stat st {};
  std::vector<std::string> files;
  std::string why_none;
  if (stat(pos[0].c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
    files.push_back(pos[0]);
  } else {
    files = eval::list_recordings(pos[0], &why_none);
  }
  if (files.empty()) {
    std::fprintf(stderr, "kinema eval vertical: %s\n", why_none.c_str());
    return kExitBadInput;
  }
  int per_label_n[4] = {0, 0, 0, 0}, per_label_found[4] = {0, 0, 0, 0};
  int false_alarms = 0;
  double seconds = 0.0;
  std::vector<double> errors;
  std::string files_json = "[";
  int read_files = 0;
  for (const std::string& path : files) {
    std::vector<double> tp, hp;
    std::vector<Segment> segs;
    std::string cur_label;
    bool have_cur = false;
    Segment cur;
    const auto close = [&] {
      if (have_cur && cur.want >= 0) segs.push_back(cur);
    };
    const eval::EngineRun run = eval::run_engine(path, [&](const log::LogRow& row) {
      if (row.has_pressure) {
        tp.push_back(row.t_s);
        hp.push_back(reference_altitude_m(row.pressure_hpa));
      }
      if (!have_cur || row.label != cur_label) {
        close();
        cur_label = std::string(row.label);
        have_cur = true;
        cur = Segment{};
        for (int i = 0; i < 4; ++i) {
          if (cur_label == kWant[i].label) cur.want = i;
        }
        cur.t0 = row.t_s;
      }
      cur.t1 = row.t_s;
    });
    close();
    if (!run.ok) {
      std::fprintf(stderr, "kinema eval vertical: %s: skipped (%s)\n", path.c_str(), run.error.c_str());
      continue;
    }
    ++read_files;
    // Altitude reports: VERTICAL, FLOOR and END, by time (stable, as the reference sorts).
    std::vector<AltitudeReport> alts;
    std::vector<const Event*> moves;
    for (const Event& e : run.events) {
      if (e.cls == EventClass::kVertical) {
        alts.push_back({e.t_us * kMicros, e.vertical.altitude_m});
        if (e.vertical.state != VerticalState::kLevel) moves.push_back(&e);
      } else if (e.cls == EventClass::kFloor) {
        alts.push_back({e.t_us * kMicros, e.floor.altitude_m});
      }
    }
    if (run.has_altitude) alts.push_back({run.end_t_us * kMicros, run.end_altitude_m});
    std::stable_sort(alts.begin(), alts.end(), [](const AltitudeReport& a, const AltitudeReport& b) { return a.t_s < b.t_s; });
    std::printf("== %s\n", path.c_str());
    std::string segs_json = "[";
    for (Segment& s : segs) {
      const Want& w = kWant[s.want];
      const double lo = s.t0 - kSlack_s, hi = s.t1 + kSlack_s;
      for (const Event* e : moves) {
        const double t = e->t_us * kMicros;
        if (t < lo || t > hi || e->vertical.state != w.state) continue;
        s.direction_found = true;
        if (e->vertical.via == w.via) s.found = true;
      }
      const bool have_p = !tp.empty();
      if (have_p) {
        const long n = static_cast<long>(tp.size());
        const long i0 = std::lower_bound(tp.begin(), tp.end(), s.t0) - tp.begin();
        const long i1 = std::min<long>((std::upper_bound(tp.begin(), tp.end(), s.t1) - tp.begin()) - 1, n - 1);
        double a = 0.0, b = 0.0;
        int na = 0, nb = 0;
        for (long i = std::max<long>(i1 - (kEndRows - 1), 0); i <= i1; ++i, ++nb) b += hp[i];
        for (long i = i0; i < std::min<long>(i0 + kEndRows, n); ++i, ++na) a += hp[i];
        s.dh_true = (nb ? b / nb : 0.0) - (na ? a / na : 0.0);
      }
      const AltitudeReport* first = nullptr;
      const AltitudeReport* last = nullptr;
      for (const AltitudeReport& r : alts) {
        if (r.t_s < lo || r.t_s > hi) continue;
        if (first == nullptr) first = &r;
        last = &r;
      }
      s.dh_reported = first ? last->altitude_m - first->altitude_m : 0.0;
      ++per_label_n[s.want];
      per_label_found[s.want] += s.found;
      if (have_p && !alts.empty()) errors.push_back(s.dh_reported - s.dh_true);
      std::printf("  %-14s %8.1f-%8.1fs found=%-5s dir=%-5s dh_true=%.2f dh_rep=%.2f\n", w.label, s.t0, s.t1,
                  s.found ? "True" : "False", s.direction_found ? "True" : "False", s.dh_true, s.dh_reported);
      JsonLine j(nullptr);
      j.str("label", w.label).num("start", s.t0, 2).num("end", s.t1, 2).boolean("found", s.found)
          .boolean("direction_found", s.direction_found).num("dh_true_m", s.dh_true, 2)
          .num("dh_reported_m", s.dh_reported, 2);
      segs_json += (segs_json.size() > 1 ? "," : "") + j.text() + "}";
    }
    int file_false = 0;
    std::string false_times = "[";
    for (const Event* e : moves) {
      const double t = e->t_us * kMicros;
      const bool inside = std::any_of(segs.begin(), segs.end(),
                                      [&](const Segment& s) { return t >= s.t0 - kSlack_s && t <= s.t1 + kSlack_s; });
      if (inside) continue;
      ++file_false;
      char tmp[32];
      std::snprintf(tmp, sizeof tmp, "%.6f", t);
      false_times += (false_times.size() > 1 ? "," : "") + std::string(tmp);
    }
    std::printf("  false alarms: %d\n", file_false);
    false_alarms += file_false;
    seconds += run.last_t_s - run.first_t_s;
    JsonLine fj(nullptr);
    fj.str("file", path).raw("segments", segs_json + "]").integer("false_alarms", file_false)
        .raw("false_alarm_times", false_times + "]");
    files_json += (files_json.size() > 1 ? "," : "") + fj.text() + "}";
  }
  if (read_files == 0) {
    std::fprintf(stderr, "kinema eval vertical: no recording in %s could be read\n", pos[0].c_str());
    return kExitBadInput;
  }
  int nseg = 0, nfound = 0;
  for (int i = 0; i < 4; ++i) {
    nseg += per_label_n[i];
    nfound += per_label_found[i];
  }
  double mean_abs = 0.0;
  for (double e : errors) mean_abs += std::fabs(e);
  if (!errors.empty()) mean_abs /= static_cast<double>(errors.size());
  const double minutes = seconds / kSecondsPerMinute;
  const double per_10min = seconds > 0.0 ? false_alarms / (seconds / kSecondsPer10Min) : 0.0;
  std::printf("summary: found %d/%d (%.1f%%), per label", nfound, nseg, nseg ? 100.0 * nfound / nseg : 0.0);
  std::string labels_json = "{";
  for (int i = 0; i < 4; ++i) {
    std::printf(" %s %d/%d", kWant[i].label, per_label_found[i], per_label_n[i]);
    labels_json += std::string(i ? "," : "") + json_quote(kWant[i].label) + ":{\"segments\":" +
                   std::to_string(per_label_n[i]) + ",\"found\":" + std::to_string(per_label_found[i]) + "}";
  }
  std::printf(", false alarms %d in %.1f min (%.2f/10 min), mean |altitude error| %.2f m\n", false_alarms, minutes,
              per_10min, mean_abs);
  if (!json_path.empty()) {
    JsonLine sj(nullptr);
    sj.integer("segments", nseg).integer("found", nfound).num("found_pct", nseg ? 100.0 * nfound / nseg : 0.0, 1)
        .raw("per_label", labels_json + "}").integer("false_alarms", false_alarms).num("minutes", minutes, 1)
        .num("false_alarms_per_10min", per_10min, 2).num("altitude_abs_err_m_mean", mean_abs, 2);
    if (!write_text_file(json_path, "{\"files\":" + files_json + "],\"summary\":" + sj.text() + "}}\n",
                         "kinema eval vertical")) {
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace kinema::cli
