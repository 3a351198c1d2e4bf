#include "apps/kinema/attitude_score.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <dirent.h>

#include "apps/kinema/replay.hpp"
#include "drivers/log/labelled_log.hpp"

namespace kinema::eval {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
/// Guards the heading ratio z/w when the error is a half turn.
constexpr double kMinW = 1e-12;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string stem(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  for (const char* ext : {".csv.gz", ".csv"}) {
    if (ends_with(name, ext)) return name.substr(0, name.size() - std::string(ext).size());
  }
  return name;
}

}  // namespace

void AttitudeErrorAccumulator::add(const Quat& estimate, const Quat& truth) {
  // In double: the error angles of a good filter are near the float resolution of acos.
  double a[4] = {estimate.w, estimate.x, estimate.y, estimate.z};
  double b[4] = {truth.w, -truth.x, -truth.y, -truth.z};
  const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
  const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
  for (int i = 0; i < 4; ++i) {
    a[i] /= na;
    b[i] /= nb;
  }
  const double w = std::fabs(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3]);
  const double z = std::fabs(a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
  const double total = 2.0 * std::acos(std::min(1.0, w));
  const double heading = 2.0 * std::atan(z / std::max(w, kMinW));
  const double incl = 2.0 * std::acos(std::min(1.0, std::sqrt(w * w + z * z)));
  sum_total_sq_ += total * total;
  sum_heading_sq_ += heading * heading;
  sum_incl_sq_ += incl * incl;
  ++n_;
}

AttitudeErrors AttitudeErrorAccumulator::rms() const {
  AttitudeErrors e;
  e.rows = n_;
  if (n_ == 0) {
    e.total_deg = e.heading_deg = e.inclination_deg = std::nan("");
    return e;
  }
  const double n = static_cast<double>(n_);
  e.total_deg = std::sqrt(sum_total_sq_ / n) * kDegPerRad;
  e.heading_deg = std::sqrt(sum_heading_sq_ / n) * kDegPerRad;
  e.inclination_deg = std::sqrt(sum_incl_sq_ / n) * kDegPerRad;
  return e;
}

TrialScore score_attitude_file(const std::string& path, const PipelineSettings& base) {
  TrialScore score;
  score.file = stem(path);
  log::LabelledLogReader reader;
  reader.set_diagnostic_sink([](const std::string&) {});  // counted; summary below
  if (!reader.open(path)) {
    score.error = reader.error();
    return score;
  }
  score.group = reader.meta("group");
  if (!reader.has_truth()) {
    score.error = "no true_q* columns";
    return score;
  }
  Pipeline pipeline(cli::settings_for(reader, base));
  AttitudeErrorAccumulator acc;
  cli::ReplayHooks hooks;
  hooks.on_row = [&](const log::LogRow& row, bool) {
    if (row.has_accel && row.has_truth && row.true_moving == 1) acc.add(pipeline.attitude(), row.true_q);
  };
  cli::replay(reader, pipeline, hooks);
  cli::report_skipped_rows(reader);
  if (!reader.error().empty()) {
    score.error = reader.error();
    return score;
  }
  score.errors = acc.rms();
  score.ok = score.errors.rows > 0;
  if (!score.ok) score.error = "no rows with true_moving = 1 and truth";
  return score;
}

std::vector<std::string> list_recordings(const std::string& dir, std::string* why_none) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) {
    if (why_none != nullptr) *why_none = "cannot open " + dir + " (" + std::strerror(errno) + ")";
    return out;
  }
  while (const dirent* ent = readdir(d)) {
    const std::string name = ent->d_name;
    if (ends_with(name, ".csv") || ends_with(name, ".csv.gz")) out.push_back(dir + "/" + name);
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  if (out.empty() && why_none != nullptr) *why_none = "no recordings (.csv, .csv.gz) in " + dir;
  return out;
}

std::vector<GroupMean> group_means(const std::vector<TrialScore>& trials) {
  std::vector<GroupMean> means(1);
  means[0].group = "all";
  for (const TrialScore& t : trials) {
    if (!t.ok) continue;
    auto it = std::find_if(means.begin() + 1, means.end(),
                           [&](const GroupMean& g) { return g.group == t.group; });
    if (it == means.end() && !t.group.empty()) {
      means.push_back(GroupMean{t.group, 0, 0, 0, 0});
      it = means.end() - 1;
    }
    for (GroupMean* g : {&means[0], it == means.end() ? nullptr : &*it}) {
      if (g == nullptr) continue;
      ++g->trials;
      g->total_deg += t.errors.total_deg;
      g->heading_deg += t.errors.heading_deg;
      g->inclination_deg += t.errors.inclination_deg;
    }
  }
  for (GroupMean& g : means) {
    if (g.trials == 0) continue;
    g.total_deg /= g.trials;
    g.heading_deg /= g.trials;
    g.inclination_deg /= g.trials;
  }
  return means;
}

}  // namespace kinema::eval
