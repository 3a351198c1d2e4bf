// kinema — low-pass filters: a second-order section for a Vec3 stream, the
// second-order Butterworth built on it, and first-order scalar ones.
//
// Butterworth2's cut-off comes from a time constant as in Laidig & Seel, "VQF:
// Highly accurate IMU orientation estimation with bias estimation and magnetic
// disturbance rejection", Information Fusion 91 (2023), eq. (10):
// f_c = sqrt(2) / (2 pi tau).
// For the first tau seconds the output is the running mean of the input, so
// the filter starts at the signal's level instead of ringing up from zero.
#pragma once
#include <cmath>
#include <cstdint>

#include "engine/fast_math.hpp"
#include "engine/vec3.hpp"

namespace kinema {

/// One second-order low-pass section for a Vec3 stream: the bilinear
/// transform of H(s) = 1 / (s^2 + s / Q + 1) (cut-off pre-warped), run in
/// direct form II transposed. 1 / Q = sqrt(2) is a second-order Butterworth;
/// an order-2n Butterworth is n such sections, one per conjugate pole pair,
/// with 1 / Q = 2 cos((2k - 1) pi / 4n), k = 1..n (its poles lie evenly on
/// the unit circle of the s-plane's left half).
struct BiquadLowpass {
  float b0 = 1.0f, b1 = 0.0f, b2 = 0.0f, a1 = 0.0f, a2 = 0.0f;
  Vec3 s1, s2;  ///< the direct form's state

  /// Coefficients for cut-off fc_hz at sampling interval dt_s; the state is kept.
  void design(float fc_hz, float inv_q, float dt_s) {
    constexpr float kPi = fast::kPi;
    // Below Nyquist the pre-warped argument stays under pi/2.
    const float warp_rad = kPi * fc_hz * dt_s;
    const float c = fast::tan_first_quadrant(warp_rad < 0.49f * kPi ? warp_rad : 0.49f * kPi);
    const float d = c * c + inv_q * c + 1.0f;
    b0 = c * c / d;
    b1 = 2.0f * b0;
    b2 = b0;
    a1 = 2.0f * (c * c - 1.0f) / d;
    a2 = (1.0f - inv_q * c + c * c) / d;
  }
  /// The state of a section that has seen the constant input x for ever
  /// (unit DC gain: its output is x), so it starts at a level without ringing.
  void settle(const Vec3& x) {
    s1 = x * (1.0f - b0);
    s2 = x * (b2 - a2);
  }
  void clear() { s1 = s2 = Vec3{}; }
  Vec3 update(const Vec3& x) {
    const Vec3 y = x * b0 + s1;
    s1 = x * b1 - y * a1 + s2;
    s2 = x * b2 - y * a2;
    return y;
  }
};

class Butterworth2 {
 public:
  /// tau_s <= 0 makes the filter a pass-through.
  void configure(float tau_s, float dt_s) {
    tau_s_ = tau_s;
    if (tau_s <= 0.0f || dt_s <= 0.0f) {
      passthrough_ = true;
      return;
    }
    passthrough_ = false;
    const float fc_hz = std::sqrt(2.0f) / (2.0f * fast::kPi * tau_s);
    section_.design(fc_hz, std::sqrt(2.0f), dt_s);
    init_samples_needed_ = static_cast<int>(tau_s / dt_s) + 1;
    reset();
  }

  void reset() {
    init_count_ = 0;
    sum_ = Vec3{};
    y_ = Vec3{};
    section_.clear();
  }

  Vec3 update(const Vec3& x) {
    if (passthrough_) return y_ = x;
    if (init_count_ < init_samples_needed_) {
      sum_ += x;
      ++init_count_;
      y_ = sum_ * (1.0f / static_cast<float>(init_count_));
      if (init_count_ == init_samples_needed_) section_.settle(y_);
      return y_;
    }
    return y_ = section_.update(x);
  }

  const Vec3& value() const { return y_; }
  bool settled() const { return passthrough_ || init_count_ >= init_samples_needed_; }

 private:
  float tau_s_ = 0.0f;
  bool passthrough_ = true;
  BiquadLowpass section_;
  int init_samples_needed_ = 0, init_count_ = 0;
  Vec3 sum_, y_;
};

/// Gain of a first-order low-pass with time constant tau_s sampled every
/// dt_s: 1 - exp(-dt / tau); tau_s <= 0 passes the input through.
inline float lowpass_gain(float tau_s, float dt_s) {
  return tau_s > 0.0f ? 1.0f - std::exp(-dt_s / tau_s) : 1.0f;
}

/// First-order low-pass (exponential smoothing) of a scalar, gain from tau.
struct Lowpass1 {
  float k = 1.0f;  ///< 1 - exp(-dt / tau)
  float y = 0.0f;
  bool started = false;
  void configure(float tau_s, float dt_s) { k = lowpass_gain(tau_s, dt_s); }
  float update(float x) {
    if (!started) { y = x; started = true; } else { y += k * (x - y); }
    return y;
  }
  void reset() { started = false; y = 0.0f; }
};

/// First-order low-pass of a scalar that starts as the running mean of its
/// inputs: the gain is 1/n while that is larger than the low-pass's, so the
/// level does not rest on a first sample alone (a mean of n samples has 1/n
/// of their variance), then the low-pass's own. update(x) uses the
/// configured gain; update(x, k) takes one per input (irregular readings).
struct MeanStartLowpass1 {
  float k = 1.0f;          ///< 1 - exp(-dt / tau)
  float y = 0.0f;
  uint32_t n = 0;          ///< inputs averaged while it is the running mean
  bool averaging = true;
  void configure(float tau_s, float dt_s) { k = lowpass_gain(tau_s, dt_s); }
  float update(float x) { return update(x, k); }
  float update(float x, float gain) {
    if (averaging) {
      ++n;
      const float mean_gain = 1.0f / static_cast<float>(n);
      if (mean_gain > gain) gain = mean_gain; else averaging = false;
    }
    y += gain * (x - y);
    return y;
  }
  /// The gain the latest update(x) gave its input (the configured one once
  /// the running mean has handed over).
  float gain() const { return averaging && n > 0 ? 1.0f / static_cast<float>(n) : k; }
  /// Starts the running mean again from the next input, which replaces the
  /// level; the configured gain stays.
  void restart() { n = 0; averaging = true; }
  /// Forgets the inputs; the configured gain stays.
  void reset() { y = 0.0f; restart(); }
};

}  // namespace kinema
