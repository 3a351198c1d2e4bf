// kinema training (host) — an activity model owned on the host: the arrays
// behind an ActivityModel view, the model file (text, `.kam`) that carries
// the label set verbatim and the feature configuration, and the C++ constant
// data a firmware build compiles in (`kinema export-model`).
//
// Model file, one record per line, '#' lines are comments (kept verbatim):
//   kinema-activity-model 1
//   kind forest|boost|mlp
//   features VERSION COUNT RATE_HZ WINDOW_S HOP_S [SPECTRUM_DECIMATION]
//                            (the last written only when above 1; a file
//                            without it reads as 1)
//   labels N LABEL...
//   decision CONFIRM_WINDOWS [STRIDE_HOPS] (optional; the classifier's
//                            confirm_windows and the features' window_stride_hops)
//   prior P...               (optional, with transitions) class shares of the
//                            training windows, one per label
//   transitions A...         (optional) label x label transition probabilities
//                            per classified window, row-major
//   evidence E               (optional) the filter's evidence exponent
//   class_weights W...       (optional) one weight per label on the window
//                            probabilities (ActivityModel::class_weights)
//   min_windows N...         (optional) one hold per label, classified windows
//                            (ActivityModel::min_windows)
//   lead_in P...             (optional) one per label: the index of its
//                            lead-in class, -1 none (ActivityModel::lead_in);
//                            a file without it: none
//   trees T NODES            (forest, boost) then `offsets O...`, for boost
//                            `classes C...`, then NODES lines `node F R V`
//   mlp L SIZE...            (mlp) then `activation ALPHA BETA`, optionally
//                            `members K` (an ensemble of K nets; a file
//                            without it holds one), `input_scale ...`,
//                            `output_scale ...`, `weights ...` (K nets' arrays
//                            one after another)
//   end
// Floats are written with 9 significant digits, which float round-trips.
#pragma once
#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "classifiers/activity_model.hpp"

namespace kinema::training {

class HostActivityModel {
 public:
  HostActivityModel() = default;
  HostActivityModel(const HostActivityModel&) = delete;
  HostActivityModel& operator=(const HostActivityModel&) = delete;

  ActivityModelKind kind = ActivityModelKind::kForest;
  ActivityFeatureConfig features;
  std::vector<std::string> labels;
  std::vector<uint32_t> tree_offsets;
  std::vector<ActivityTreeNode> nodes;
  std::vector<uint16_t> tree_class;
  std::vector<uint16_t> layer_sizes;
  std::vector<float> weights, input_scale, output_scale;
  float activation_alpha = 0.0f, activation_beta = 0.0f;
  uint8_t confirm_windows = 0;  ///< ActivityModel::confirm_windows
  uint8_t window_stride_hops = 0;  ///< ActivityModel::window_stride_hops
  std::vector<float> class_prior;  ///< ActivityModel::class_prior (empty: none)
  std::vector<float> transitions;  ///< ActivityModel::transitions (empty: none)
  float evidence_exponent = 0.0f;  ///< ActivityModel::evidence_exponent
  std::vector<float> class_weights;  ///< ActivityModel::class_weights (empty: none)
  std::vector<uint8_t> min_windows;  ///< ActivityModel::min_windows (empty: none)
  uint8_t mlp_members = 0;  ///< ActivityModel::mlp_members (0: one net)
  std::vector<int8_t> lead_in;  ///< ActivityModel::lead_in (empty: none)
  std::vector<std::string> comments;  ///< '#' lines: provenance, CV figures

  /// The core view of the arrays above; valid while this object lives and
  /// is not changed (call again after a change).
  const ActivityModel& view();

 private:
  std::vector<const char*> label_ptrs_;
  ActivityModel view_;
};

/// Reads a model file; nullptr with `error` set when it is not one or does not
/// pass activity_model_valid for the current features.
std::unique_ptr<HostActivityModel> load_activity_model(const std::string& path, std::string& error);
/// The same from an open stream; `name` stands for the file in `error`.
std::unique_ptr<HostActivityModel> load_activity_model(std::istream& in, const std::string& name, std::string& error);
bool save_activity_model(HostActivityModel& model, const std::string& path, std::string& error);
/// C++ source defining `NAMESPACE::kModel` (a constexpr-initialised
/// kinema::ActivityModel) and its arrays; for firmware and the default model.
std::string activity_model_source(HostActivityModel& model, const std::string& name_space,
                                  const std::string& origin);

}  // namespace kinema::training
