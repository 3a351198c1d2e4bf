// kinema — activity classifier: ActivityFeatures windows through an
// ActivityModel, with hysteresis, as ACTIVITY events.
//
// Each window's class probabilities are scaled by the model's class weights
// when it has them (renormalised: the trainer chooses them for macro F1) and
// averaged over the last `smoothing_windows` windows; when the model carries
// a transition matrix (learned from the training labels: how long each
// activity lasts and which follows which), they then drive a forward filter
// (the HMM forward recursion, one K x K step per classified window, with the
// probabilities divided by the class prior as scaled likelihoods: Bourlard &
// Morgan, "Connectionist Speech Recognition", 1994), whose belief is what is
// decided on; a class other than the reported one must then win
// `confirm_windows` windows in a row before it is reported (against
// flicker), and, when the model gives minimum durations, not before the
// reported class has been in force for its min_windows. The event's `t`
// is when the new activity is judged to have started: between the centres
// of the last window of the old activity and the first the new one won (a
// hop times the window stride apart), where the new class's margin over the
// others crossed zero, linearly interpolated (the midpoint for 0/1 votes),
// moved back by the smoothing's own delay; when the windows' own most
// probable class had already been the new one for longer (the filter waits
// for evidence to pile up), from the first window of that run; never before
// the previous event; the very first
// activity after a start or a hole the features cannot bridge is dated to the first sample, since its
// windows cover the stream from there — unless the model gives that class a
// lead-in (ActivityModel::lead_in: the class is a transition, and the stream
// began in the state it leaves): then the lead-in is reported from the first
// sample and the class from the centre of the first window of its run (with
// confirm_windows 1, the deciding window). `t_emit` is the sample that completed
// the deciding window, so t_emit - t is the decision latency.
//
// Core rules: fixed-size state, no heap; the model is not owned (flash data
// or a host loader's arrays) and must outlive the classifier.
#pragma once
#include <cstdint>

#include "classifiers/activity_model.hpp"
#include "engine/detector.hpp"
#include "features/activity_features.hpp"

namespace kinema {

/// An MLP ensemble evaluated one member per classified window (act14): the
/// member whose turn it is (windows since the stream start, mod K) is
/// evaluated and its output kept, and the window's probabilities are the mean
/// of every member's latest output — over the members evaluated since the
/// stream start while fewer than K have been. One net per window, the cost of
/// a single net, and still the ensemble's variance reduction, over outputs at
/// most K - 1 windows old. Fixed size: kMaxMlpMembers x kMaxActivityClasses
/// floats.
class MlpMemberStagger {
 public:
  /// members: 1 to kMaxMlpMembers; class_count: 1 to kMaxActivityClasses.
  void configure(int members, int class_count);
  /// A new stream: no member evaluated yet, member 0's turn.
  void reset();
  /// The member to evaluate for the next window.
  int next_member() const { return next_; }
  /// Keeps next_member()'s probabilities for this window (class_count
  /// values), passes the turn on and writes the mean of the latest outputs
  /// into `mean` (class_count values).
  void put(const float* member_probs, float* mean);

 private:
  float latest_[kMaxMlpMembers][kMaxActivityClasses] = {};
  int members_ = 1;
  int class_count_ = 0;
  int next_ = 0;
  int seen_ = 0;  ///< members evaluated since the stream start (0..members_)
};

struct ActivityClassifierSettings {
  /// The model; nullptr (or a model that does not fit the features: another
  /// feature version or count, an index out of its arrays, or a rate, window
  /// and hop ActivityFeatures::fits does not take as they are) = no events.
  /// Default nullptr.
  const ActivityModel* model = nullptr;
  /// Windows in a row a new activity must win before it is reported; 0 = the
  /// model's choice (ActivityModel::confirm_windows), kDefaultConfirmWindows
  /// when the model gives none; otherwise 1-255 (a model's uint8). Default 0.
  int confirm_windows = 0;
  /// Windows whose class probabilities are averaged (1 = none), at most
  /// kMaxSmoothingWindows. Default 1.
  int smoothing_windows = 1;
  /// A window is classified every this many hops; 0 = the model's choice
  /// (ActivityModel::window_stride_hops), 1 when the model gives none;
  /// otherwise 1-255 (a model's uint8). Default 0.
  int window_stride_hops = 0;
  /// Also emit the current activity every this many seconds (0 = only on
  /// changes), s: 0.1-3600 (the range `kinema events --activity-every`
  /// takes; a report comes with a classified window, so it is at least one
  /// window stride apart). Default 0.
  float report_interval_s = 0.0f;
  /// Decide on the forward filter's belief when the model has a transition
  /// matrix (false: on the window probabilities alone). Default true.
  bool use_transitions = true;
  /// Exponent on each window's scaled likelihoods in the filter; 0 = the
  /// model's (ActivityModel::evidence_exponent), 1 when it gives none.
  /// Default 0.
  float evidence_exponent = 0.0f;
  /// Smallest window probability the filter takes at face value: a forest of
  /// 25 trees resolves 0.04, and one window's zero vote must not veto a class
  /// for good. Default 0.01.
  float evidence_floor = 0.01f;
  /// class_count multiplicative weights on each window's class probabilities
  /// (then renormalised), in place of the model's ActivityModel::class_weights;
  /// nullptr = the model's (none when it has none). Not owned. Default nullptr.
  const float* class_weights = nullptr;
  /// class_count minimum durations in classified windows, in place of the
  /// model's ActivityModel::min_windows; nullptr = the model's (none when it
  /// has none). Not owned. Default nullptr.
  const uint8_t* min_windows = nullptr;
  /// An MLP ensemble (ActivityModel::mlp_members > 1) evaluates one member
  /// per classified window, in turn, and decides on the mean of every
  /// member's latest output (MlpMemberStagger: the cost of one net per
  /// window); false: every member at every window. The trainer's
  /// cross-validation scores both (`mlp xK staggered` and `mlp xK`).
  /// Default true.
  bool stagger_mlp_members = true;
  /// When the first activity after a stream start (or a hole the features
  /// cannot bridge) is a class the model gives a lead-in
  /// (ActivityModel::lead_in), report the lead-in from the first sample
  /// (confidence: its probability in the deciding window, mostly low: that
  /// window already holds the transition) and then the class from the centre
  /// of the first window of its run, both with the deciding sample's t_emit;
  /// false: the class from the first sample, as for a model without
  /// lead-ins. Default true.
  bool use_lead_in = true;
};

class ActivityClassifier final : public Detector {
 public:
  static constexpr int kMaxSmoothingWindows = 8;
  static constexpr int kDefaultConfirmWindows = 2;  ///< for a model that names no confirm_windows
  static constexpr int kNone = -1;

  explicit ActivityClassifier(const ActivityClassifierSettings& settings = {});
  void configure(const ActivityClassifierSettings& settings);

  void on_imu(const ImuFrame& frame, EventSink& sink) override;
  void on_baro(const BaroSample& sample, float altitude_m, EventSink& sink) override;
  void on_gap(int64_t t_us) override;
  void reset() override;

  /// False when there is no (usable) model.
  bool enabled() const { return model_ != nullptr; }
  const ActivityModel* model() const { return model_; }
  /// Index of the reported activity, or kNone before the first decision.
  int current() const { return current_; }
  float current_confidence() const { return current_confidence_; }
  /// Label text of a class index, or nullptr.
  const char* label(int index) const;
  /// Windows evaluated since the last reset.
  uint32_t windows() const { return windows_; }
  const ActivityFeatures& features() const { return features_; }
  /// Probabilities decided on for the latest window (the filter's belief
  /// with a transition model, else the smoothed window probabilities),
  /// class_count values.
  const float* probabilities() const { return filter_ ? belief_ : smoothed_; }
  /// Whether the forward filter is in use.
  bool filtering() const { return filter_; }

  /// Where between two windows (0: the previous, 1: this one) class c, which
  /// did not win the previous window's probabilities and wins these, overtook
  /// the best other class: the zero crossing of its margin, linearly
  /// interpolated; 1/2 when the margins give none. k: classes.
  static float crossing_fraction(const float* previous, const float* now, int k, int c);

  /// The decision on one classified window, given the model's probabilities
  /// for it (class_count values), its centre, the sample that completed it and
  /// the features' stream start (a new one restarts the decision): what
  /// on_imu does after the features and the model. Lets a host replay the
  /// decision on stored window probabilities (the trainer's cross-validation
  /// and its search for class weights) without recomputing the features.
  void decide(const float* model_probs, int64_t t_centre_us, int64_t t_emit_us, int64_t stream_start_us,
              EventSink& sink);

 private:
  void decide_slot(int64_t t_centre_us, int64_t t_emit_us, EventSink& sink);
  void filter_step();
  static float margin(const float* p, int k, int c);
  void restart_decision();
  void emit(int64_t t_us, int64_t t_emit_us, int label, float confidence, EventSink& sink);

  ActivityClassifierSettings settings_;
  const ActivityModel* model_ = nullptr;
  const float* class_weights_ = nullptr;  ///< the settings' or the model's; nullptr = none
  const uint8_t* min_windows_ = nullptr;  ///< the settings' or the model's; nullptr = none
  const int8_t* lead_in_ = nullptr;       ///< the model's when use_lead_in; nullptr = none
  ActivityFeatures features_;
  bool stagger_ = false;  ///< one MLP member per window (stagger_mlp_members, an ensemble)
  MlpMemberStagger stagger_state_;
  int64_t hop_us_ = 0;
  int64_t smoothing_delay_us_ = 0;

  float history_[kMaxSmoothingWindows][kMaxActivityClasses];
  int history_head_ = 0;
  int history_fill_ = 0;
  float smoothed_[kMaxActivityClasses];
  float previous_smoothed_[kMaxActivityClasses];  ///< the previous window's (boundary interpolation)
  float previous_belief_[kMaxActivityClasses];
  bool filter_ = false;
  float evidence_exponent_ = 1.0f;
  float belief_[kMaxActivityClasses];
  int window_best_ = kNone;         ///< most probable class of the latest window (smoothed)
  int64_t window_run_start_us_ = 0; ///< where that class's current run of windows began
  int64_t last_event_t_us_ = INT64_MIN;  ///< t of the last event emitted (events stay in time order)

  int current_ = kNone;
  int windows_in_force_ = 0;  ///< windows decided since current_ was reported
  float current_confidence_ = 0.0f;
  int candidate_ = kNone;
  int run_ = 0;
  float run_confidence_sum_ = 0.0f;
  int64_t run_start_us_ = 0;
  int64_t run_centre_us_ = 0;  ///< centre of the run's first window, less the smoothing delay
  int64_t last_report_us_ = 0;
  uint32_t windows_ = 0;
  int64_t stream_start_us_ = INT64_MIN;  ///< features' stream start seen last
};

}  // namespace kinema
