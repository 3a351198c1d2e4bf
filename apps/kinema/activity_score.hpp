// kinema evaluation — activity classification scored row by row, exactly as
// ../shared/tools/score_activity.py defines it: the predicted label of a row
// is the label of the last ACTIVITY event with t at or before the row's t
// (none before the first event: wrong); only rows whose true label is one of
// the scored classes count; rows within `settle` s after a change of the true
// label are left out (a change = a row whose label differs from the previous
// row's; every row of the file counts, also the ones the reader skips for a
// repeated time stamp); accuracy, macro F1 over the classes present in the
// scored rows, confusion matrix (rows truth, columns prediction).
// Also the decision latency: t_emit of the first event reporting the new true
// label after each true change, minus the change's time.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "apps/kinema/replay.hpp"
#include "classifiers/activity_classifier.hpp"
#include "features/activity_features.hpp"

namespace kinema::eval {

/// Every row of a labelled log with a parsable `t`: time and label.
struct TruthRows {
  std::vector<double> t_s;
  std::vector<std::string> label;
  std::string subject, device;  ///< `# subject:`, `# device:`
};
bool read_truth_rows(const std::string& path, TruthRows& out, std::string& error);

/// One ACTIVITY event as the scorer needs it.
struct ActivityMark {
  int64_t t_us = 0, t_emit_us = 0;
  std::string label;
  float confidence = 0.0f;  ///< the event's
};

/// Runs the pipeline with an activity classifier over a recording; the
/// ACTIVITY events in emission order. False with `error` when unreadable.
/// `replay`: how the log is read (cli::ReplayOptions: the gyroscope left out).
bool run_activity(const std::string& path, const ActivityClassifierSettings& settings,
                  std::vector<ActivityMark>& events, std::string& error, const cli::ReplayOptions& replay = {});

/// Every window the features produce over a recording, with the label of the
/// row in force at the window's centre (for training).
struct RecordedWindow {
  int64_t t_centre_us = 0;
  int64_t t_emit_us = 0;        ///< the sample that completed the window
  int64_t stream_start_us = 0;  ///< the features' stream start then
  std::string label;
  float features[ActivityFeatures::kFeatureCount];
};
bool record_windows(const std::string& path, const ActivityFeatureSettings& settings,
                    std::vector<RecordedWindow>& windows, std::string& error, const cli::ReplayOptions& replay = {});

/// The ACTIVITY events an ActivityClassifier with `settings` gives on a
/// recording whose classified windows are `windows` (recorded with the
/// model's feature settings and window stride) and whose model
/// probabilities are `probs` (class_count per window, in order): what
/// run_activity gives, without recomputing the features.
std::vector<ActivityMark> replay_decisions(const ActivityClassifierSettings& settings,
                                           const std::vector<RecordedWindow>& windows, const float* probs);

/// An MLP ensemble's probabilities for a recording's classified windows as
/// the core classifier evaluates it, one member per window
/// (ActivityClassifierSettings::stagger_mlp_members, MlpMemberStagger, from
/// each stream start): member_probs[m], member m's probabilities for every
/// window (class_count per window, in order), the members 0..size-1; what the
/// classifier decides on, class_count per window, into `out`.
void stagger_members(const std::vector<RecordedWindow>& windows, const std::vector<const float*>& member_probs,
                     size_t class_count, float* out);

/// Pooled row-by-row score over files.
class ActivityScore {
 public:
  static constexpr const char* kNone = "(none)";
  explicit ActivityScore(std::vector<std::string> classes) : classes_(std::move(classes)) {}
  void add_file(const TruthRows& truth, std::vector<ActivityMark> events, double settle_s);

  uint64_t rows() const { return rows_; }
  double accuracy() const;
  double macro_f1() const;
  /// Per class present in the scored rows: name, precision, recall, F1, support.
  struct ClassFigures {
    std::string name;
    double precision = 0, recall = 0, f1 = 0;
    uint64_t support = 0;
  };
  std::vector<ClassFigures> per_class() const;
  const std::vector<std::string>& classes() const { return classes_; }
  /// Columns of the confusion matrix: the classes, other predicted labels, "(none)" last.
  std::vector<std::string> columns() const;
  uint64_t count(const std::string& truth, const std::string& predicted) const;
  /// Decision latencies, s, of the changes that were reported; and how many changes there were.
  const std::vector<double>& latencies_s() const { return latencies_s_; }
  uint64_t changes() const { return changes_; }
  double median_latency_s() const;

 private:
  int class_index(const std::string& label) const;
  int column_index(const std::string& label);
  std::vector<std::string> classes_;
  std::vector<std::string> extra_columns_;  ///< predicted labels outside the classes
  std::vector<std::vector<uint64_t>> counts_;  ///< [truth class][column]
  uint64_t rows_ = 0, correct_ = 0, changes_ = 0;
  std::vector<double> latencies_s_;
};

/// Text report (accuracy, macro F1, per class, confusion) and the same as JSON.
std::string format_activity_report(const ActivityScore& s);
std::string activity_score_json(const ActivityScore& s);

}  // namespace kinema::eval
