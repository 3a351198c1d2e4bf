#include "classifiers/activity_classifier.hpp"

#include <cmath>
#include <cstdint>

#include "engine/positive_finite.hpp"

namespace kinema {
namespace {
constexpr float kUsPerS = 1e6f;
constexpr int kMaxHoldWindows = UINT8_MAX;  ///< the longest ActivityModel::min_windows (uint8_t)
}  // namespace

// How far class c's probability is above the best other class's.
float ActivityClassifier::margin(const float* p, int k, int c) {
  float other = -1.0f;
  for (int j = 0; j < k; ++j) {
    if (j != c && p[j] > other) other = p[j];
  }
  return p[c] - other;
}

float ActivityClassifier::crossing_fraction(const float* previous, const float* now, int k, int c) {
  const float m0 = margin(previous, k, c), m1 = margin(now, k, c);
  if (!(m1 > m0) || m0 > 0.0f) return 0.5f;
  const float f = -m0 / (m1 - m0);
  return f > 1.0f ? 1.0f : f;
}

void MlpMemberStagger::configure(int members, int class_count) {
  members_ = members < 1 ? 1 : (members > kMaxMlpMembers ? kMaxMlpMembers : members);
  class_count_ = class_count < 0 ? 0 : (class_count > kMaxActivityClasses ? kMaxActivityClasses : class_count);
  reset();
}

void MlpMemberStagger::reset() {
  next_ = 0;
  seen_ = 0;
}

void MlpMemberStagger::put(const float* member_probs, float* mean) {
  for (int c = 0; c < class_count_; ++c) latest_[next_][c] = member_probs[c];
  // Round robin from member 0: the members seen are 0 .. seen_ - 1.
  if (seen_ < members_) ++seen_;
  next_ = (next_ + 1) % members_;
  const float inv = 1.0f / static_cast<float>(seen_);
  for (int c = 0; c < class_count_; ++c) {
    float sum = 0.0f;
    for (int e = 0; e < seen_; ++e) sum += latest_[e][c];
    mean[c] = sum * inv;
  }
}

ActivityClassifier::ActivityClassifier(const ActivityClassifierSettings& settings) { configure(settings); }

void ActivityClassifier::configure(const ActivityClassifierSettings& settings) {
  settings_ = settings;
  if (settings_.smoothing_windows < 1) settings_.smoothing_windows = 1;
  if (settings_.smoothing_windows > kMaxSmoothingWindows) settings_.smoothing_windows = kMaxSmoothingWindows;
  model_ = nullptr;
  const ActivityModel* m = settings.model;
  if (m != nullptr && m->features.version == kActivityFeatureVersion &&
      activity_model_valid(*m, ActivityFeatures::kFeatureCount) &&
      ActivityFeatures::fits(m->features.rate_hz, m->features.window_s, m->features.hop_s,
                             activity_spectrum_decimation(m->features))) {
    model_ = m;
    ActivityFeatureSettings fs;
    fs.rate_hz = m->features.rate_hz;
    fs.window_s = m->features.window_s;
    fs.hop_s = m->features.hop_s;
    fs.spectrum_decimation = activity_spectrum_decimation(m->features);
    if (settings_.window_stride_hops <= 0) settings_.window_stride_hops = m->window_stride_hops;
    if (settings_.window_stride_hops <= 0) settings_.window_stride_hops = 1;
    fs.window_stride_hops = settings_.window_stride_hops;
    features_.configure(fs);
    if (settings_.confirm_windows <= 0) settings_.confirm_windows = m->confirm_windows;
    filter_ = settings_.use_transitions && m->transitions != nullptr;
    class_weights_ = settings_.class_weights != nullptr ? settings_.class_weights : m->class_weights;
    min_windows_ = settings_.min_windows != nullptr ? settings_.min_windows : m->min_windows;
    lead_in_ = settings_.use_lead_in ? m->lead_in : nullptr;
    stagger_ = settings_.stagger_mlp_members && m->kind == ActivityModelKind::kMlp && activity_mlp_members(*m) > 1;
    stagger_state_.configure(static_cast<int>(activity_mlp_members(*m)), m->class_count);
  } else {
    stagger_ = false;
    filter_ = false;
    class_weights_ = nullptr;
    min_windows_ = nullptr;
    lead_in_ = nullptr;
  }
  evidence_exponent_ = settings_.evidence_exponent > 0.0f ? settings_.evidence_exponent
                       : model_ != nullptr && model_->evidence_exponent > 0.0f ? model_->evidence_exponent
                                                                              : 1.0f;
  if (settings_.confirm_windows <= 0) settings_.confirm_windows = kDefaultConfirmWindows;
  // Time between two classified windows.
  hop_us_ = static_cast<int64_t>(features_.hop_ticks()) * features_.settings().window_stride_hops *
            static_cast<int64_t>(features_.tick_period_s() * kUsPerS + 0.5f);
  // A moving average over S windows lags its input by (S - 1) / 2 hops.
  smoothing_delay_us_ = (settings_.smoothing_windows - 1) * hop_us_ / 2;
  reset();
}

void ActivityClassifier::reset() {
  features_.reset();
  restart_decision();
}

void ActivityClassifier::restart_decision() {
  history_head_ = 0;
  history_fill_ = 0;
  for (float& p : smoothed_) p = 0.0f;
  for (float& p : previous_smoothed_) p = 0.0f;
  for (int c = 0; c < kMaxActivityClasses; ++c) {
    belief_[c] = filter_ && c < model_->class_count ? model_->class_prior[c] : 0.0f;
  }
  window_best_ = kNone;
  window_run_start_us_ = 0;
  last_event_t_us_ = INT64_MIN;
  current_ = kNone;
  windows_in_force_ = 0;
  current_confidence_ = 0.0f;
  candidate_ = kNone;
  run_ = 0;
  run_confidence_sum_ = 0.0f;
  run_start_us_ = 0;
  run_centre_us_ = 0;
  last_report_us_ = 0;
  windows_ = 0;
  stagger_state_.reset();
}

// The pipeline reports holes of 5 sample periods, which bursty phones (spsw)
// produce all the time; the features interpolate across holes up to
// ActivityFeatureSettings::max_interval_s and restart beyond (on_imu below
// notices), so a gap by itself changes nothing here.
void ActivityClassifier::on_gap(int64_t /*t_us*/) {}

const char* ActivityClassifier::label(int index) const {
  if (model_ == nullptr || index < 0 || index >= model_->class_count) return nullptr;
  return model_->labels[index];
}

void ActivityClassifier::on_imu(const ImuFrame& frame, EventSink& sink) {
  if (model_ == nullptr) return;
  const bool completed = features_.on_imu(frame);
  if (features_.stream_start_us() != stream_start_us_) {
    // The features restarted (first frame, or a hole too long to bridge).
    restart_decision();
    stream_start_us_ = features_.stream_start_us();
  }
  if (completed) {
    const ActivityWindow& w = features_.window();
    if (stagger_) {
      float member_probs[kMaxActivityClasses];
      activity_mlp_member_predict(*model_, static_cast<uint32_t>(stagger_state_.next_member()), w.features,
                                  member_probs);
      stagger_state_.put(member_probs, history_[history_head_]);
    } else {
      activity_model_predict(*model_, w.features, history_[history_head_]);
    }
    decide_slot(w.t_centre_us, frame.sample->t_us, sink);
  }
}

void ActivityClassifier::on_baro(const BaroSample& sample, float altitude_m, EventSink& /*sink*/) {
  if (model_ == nullptr) return;
  features_.on_baro(sample.t_us, altitude_m);
}

void ActivityClassifier::emit(int64_t t_us, int64_t t_emit_us, int label, float confidence, EventSink& sink) {
  Event e;
  e.cls = EventClass::kActivity;
  e.t_us = t_us;
  e.t_emit_us = t_emit_us;
  e.activity.label = static_cast<uint16_t>(label);
  e.activity.confidence = confidence;
  sink.emit(e);
  last_report_us_ = t_emit_us;
  last_event_t_us_ = t_us;
}

void ActivityClassifier::decide(const float* model_probs, int64_t t_centre_us, int64_t t_emit_us,
                                int64_t stream_start_us, EventSink& sink) {
  if (model_ == nullptr) return;
  if (stream_start_us != stream_start_us_) {
    // A replay's new stream (on_imu has already restarted for its own).
    restart_decision();
    stream_start_us_ = stream_start_us;
  }
  for (int c = 0; c < model_->class_count; ++c) history_[history_head_][c] = model_probs[c];
  decide_slot(t_centre_us, t_emit_us, sink);
}

// The decision on the model's probabilities in history_[history_head_].
void ActivityClassifier::decide_slot(int64_t t_centre_us, int64_t t_emit_us, EventSink& sink) {
  const int k = model_->class_count;
  ++windows_;
  if (windows_in_force_ < kMaxHoldWindows) ++windows_in_force_;  // saturates: holds are uint8_t
  float* slot = history_[history_head_];
  if (class_weights_ != nullptr) {
    float sum = 0.0f;
    for (int c = 0; c < k; ++c) {
      slot[c] *= class_weights_[c];
      sum += slot[c];
    }
    if (sum > 0.0f) {
      const float inv = 1.0f / sum;
      for (int c = 0; c < k; ++c) slot[c] *= inv;
    }
  }
  history_head_ = (history_head_ + 1) % settings_.smoothing_windows;
  if (history_fill_ < settings_.smoothing_windows) ++history_fill_;
  for (int c = 0; c < k; ++c) {
    previous_smoothed_[c] = smoothed_[c];
    smoothed_[c] = 0.0f;
  }
  for (int h = 0; h < history_fill_; ++h) {
    for (int c = 0; c < k; ++c) smoothed_[c] += history_[h][c];
  }
  int best = 0;
  for (int c = 0; c < k; ++c) {
    smoothed_[c] /= static_cast<float>(history_fill_);
    if (smoothed_[c] > smoothed_[best]) best = c;
  }
  // Where this window's activity is judged to start if it wins (see header):
  // between the previous window's centre and this one's, where its
  // probability overtook the others'.
  const int64_t previous_centre_us = t_centre_us - hop_us_ - smoothing_delay_us_;
  const auto boundary = [&](const float* previous, const float* now, int c) {
    if (windows_ == 1) return t_centre_us - hop_us_ / 2 - smoothing_delay_us_;
    return previous_centre_us + static_cast<int64_t>(crossing_fraction(previous, now, k, c) * static_cast<float>(hop_us_));
  };
  if (best != window_best_) {
    window_run_start_us_ = current_ == kNone ? stream_start_us_ : boundary(previous_smoothed_, smoothed_, best);
    window_best_ = best;
  }
  const float* decided = probabilities();
  if (filter_) {
    for (int c = 0; c < k; ++c) previous_belief_[c] = belief_[c];
    filter_step();
    best = 0;
    for (int c = 1; c < k; ++c) {
      if (belief_[c] > belief_[best]) best = c;
    }
  }
  const float* decided_before = filter_ ? previous_belief_ : previous_smoothed_;
  // Periodic reports: dated no later than any change still to come can be.
  const int64_t report_us = t_centre_us - hop_us_ / 2 - smoothing_delay_us_;
  if (best == current_) {
    candidate_ = kNone;
    run_ = 0;
    current_confidence_ = decided[best];
    const float interval_s = settings_.report_interval_s;
    if (interval_s > 0.0f && static_cast<float>(t_emit_us - last_report_us_) >= interval_s * kUsPerS) {
      emit(report_us < last_event_t_us_ ? last_event_t_us_ : report_us, t_emit_us, current_, current_confidence_, sink);
    }
    return;
  }
  if (best != candidate_) {
    candidate_ = best;
    run_ = 0;
    run_confidence_sum_ = 0.0f;
    run_start_us_ = current_ == kNone ? stream_start_us_ : boundary(decided_before, decided, best);
    // The filter lags the windows: their own run of this class began earlier,
    // though not before the last event (events stay in time order).
    if (best == window_best_ && window_run_start_us_ < run_start_us_) run_start_us_ = window_run_start_us_;
    if (run_start_us_ < last_event_t_us_) run_start_us_ = last_event_t_us_;
    run_centre_us_ = t_centre_us - smoothing_delay_us_;
  }
  ++run_;
  run_confidence_sum_ += decided[best];
  const bool held = min_windows_ != nullptr && current_ != kNone && windows_in_force_ < min_windows_[current_];
  if (run_ >= settings_.confirm_windows && !held) {
    const int lead_in = current_ == kNone && lead_in_ != nullptr ? lead_in_[best] : ActivityModel::kNoLeadIn;
    if (lead_in != ActivityModel::kNoLeadIn) {
      // The stream's first activity is a transition: the stream began in the
      // state it leaves, up to where the windows saw the transition.
      emit(run_start_us_, t_emit_us, lead_in, decided[lead_in], sink);
      if (run_centre_us_ > run_start_us_) run_start_us_ = run_centre_us_;
    }
    current_ = best;
    windows_in_force_ = 0;
    current_confidence_ = run_confidence_sum_ / static_cast<float>(run_);
    candidate_ = kNone;
    run_ = 0;
    emit(run_start_us_, t_emit_us, current_, current_confidence_, sink);
  }
}

// One step of the forward recursion: belief <- normalise(A^T belief .*
// (p / prior)^exponent), p the smoothed window probabilities floored at
// evidence_floor.
void ActivityClassifier::filter_step() {
  const int k = model_->class_count;
  const float* a = model_->transitions;
  float predicted[kMaxActivityClasses] = {};
  for (int i = 0; i < k; ++i) {
    const float b = belief_[i];
    const float* row = a + i * k;
    for (int j = 0; j < k; ++j) predicted[j] += b * row[j];
  }
  float sum = 0.0f;
  for (int j = 0; j < k; ++j) {
    const float p = smoothed_[j] < settings_.evidence_floor ? settings_.evidence_floor : smoothed_[j];
    float likelihood = p / model_->class_prior[j];
    // x^e as exp(e ln x): expf and logf are linked anyway, powf would add
    // about 1.9 KB of flash on the M4F (newlib).
    if (evidence_exponent_ != 1.0f) likelihood = std::exp(evidence_exponent_ * std::log(likelihood));
    belief_[j] = predicted[j] * likelihood;
    sum += belief_[j];
  }
  if (!positive_finite(sum)) {
    // Only a zero floor with a zero-probability row can get here: start over.
    for (int j = 0; j < k; ++j) belief_[j] = model_->class_prior[j];
    return;
  }
  const float inv = 1.0f / sum;
  for (int j = 0; j < k; ++j) belief_[j] *= inv;
}

}  // namespace kinema
