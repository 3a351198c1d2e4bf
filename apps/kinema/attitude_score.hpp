// kinema evaluation — attitude error against a recording's truth, as BROAD
// defines it (Laidig et al., "BROAD", Data 6(7):72, 2021) and
// ../shared/tools/score_attitude.py implements it: for each IMU row with
// true_moving = 1 and truth present, e = q_est * conj(q_true);
// total = 2 acos|w|, heading = 2 atan|z/w|, inclination = 2 acos sqrt(w^2+z^2);
// RMS over the rows, in degrees.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/pipeline.hpp"
#include "engine/quaternion.hpp"

namespace kinema::eval {

struct AttitudeErrors {
  double total_deg = 0.0, heading_deg = 0.0, inclination_deg = 0.0;
  uint64_t rows = 0;  ///< rows scored
};

class AttitudeErrorAccumulator {
 public:
  void add(const Quat& estimate, const Quat& truth);
  AttitudeErrors rms() const;

 private:
  double sum_total_sq_ = 0.0, sum_heading_sq_ = 0.0, sum_incl_sq_ = 0.0;
  uint64_t n_ = 0;
};

struct TrialScore {
  std::string file;   ///< file name without .csv/.csv.gz
  std::string group;  ///< `# group:` metadata
  AttitudeErrors errors;
  bool ok = false;
  std::string error;  ///< why the file could not be scored
};

/// Runs the pipeline over one recording and scores it. Files without truth
/// come back with ok = false and a reason.
TrialScore score_attitude_file(const std::string& path, const PipelineSettings& base);

/// Recordings (.csv, .csv.gz) in a directory, sorted by name. When there are
/// none, *why_none (if given) says why: the directory cannot be opened (the
/// system's reason) or holds no recording.
std::vector<std::string> list_recordings(const std::string& dir, std::string* why_none = nullptr);

struct GroupMean {
  std::string group;  ///< "all", or a `# group:` value
  int trials = 0;
  double total_deg = 0.0, heading_deg = 0.0, inclination_deg = 0.0;
};

/// Mean over all scored trials, then over each group in order of appearance.
std::vector<GroupMean> group_means(const std::vector<TrialScore>& trials);

}  // namespace kinema::eval
