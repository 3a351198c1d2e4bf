// kinema CLI — the trainer's search for decision settings (`kinema train
// activity --class-weights / --min-windows`): per-class class weights or
// minimum durations for ActivityClassifier's decision, chosen by coordinate
// ascent over integer steps per class to maximise a score (the trainer's
// row-by-row macro F1 on out-of-fold predictions). Host side only: the core
// reads the chosen values from the model (ActivityModel::class_weights,
// ActivityModel::min_windows).
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace kinema::cli {

/// Decision settings chosen on out-of-fold rows.
struct Tuning {
  std::vector<float> class_weights;  ///< one per class; empty: none
  std::vector<uint8_t> min_windows;  ///< one per class, classified windows; empty: none
};

/// One search: what a class's integer step means, and its range.
struct TuningSearch {
  const char* name;  ///< as reported ("class weights", "min windows")
  int lo, hi;        ///< each class's step range; 0 = the decision without it
  Tuning (*of)(const std::vector<int>& steps);
  std::string (*text)(const Tuning&);  ///< the chosen values, each after a space
};

/// Class weights: e^(step x 0.1), steps -15..15 (see decision_tuning.cpp).
extern const TuningSearch kWeightSearch;
/// Minimum durations: step = classified windows, 0..10.
extern const TuningSearch kHoldSearch;

/// The steps (one per class, from 0) that maximise `score`, by coordinate
/// ascent (at most a few passes over the classes); a change is kept only if
/// it raises the score.
Tuning choose_tuning(const TuningSearch& search, size_t class_count,
                     const std::function<double(const Tuning&)>& score);

}  // namespace kinema::cli
