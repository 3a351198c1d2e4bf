// kinema — second-order Butterworth low-pass filter for a Vec3 stream.
//
// Cut-off from a time constant as in Laidig & Seel, "VQF: Highly accurate IMU
// orientation estimation with bias estimation and magnetic disturbance
// rejection", Information Fusion 91 (2023), eq. (10): f_c = sqrt(2) / (2 pi tau).
// For the first tau seconds the output is the running mean of the input, so
// the filter starts at the signal's level instead of ringing up from zero.
#pragma once
#include <cmath>
#include <cstdint>

#include "engine/fast_math.hpp"
#include "engine/vec3.hpp"

namespace kinema {

class Butterworth2 {
 public:
  /// tau_s <= 0 makes the filter a pass-through.
  void configure(float tau_s, float dt_s) {
    tau_s_ = tau_s;
    if (tau_s <= 0.0f || dt_s <= 0.0f) { passthrough_ = true; return; }
    passthrough_ = false;
    constexpr float kPi = fast::kPi;
    const float fc_hz = std::sqrt(2.0f) / (2.0f * kPi * tau_s);
    // Bilinear transform with pre-warping of the analog prototype; below
    // Nyquist the argument stays under pi/2.
    const float warp_rad = kPi * fc_hz * dt_s;
    const float c = fast::tan_first_quadrant(warp_rad < 0.49f * kPi ? warp_rad : 0.49f * kPi);
    const float d = c * c + std::sqrt(2.0f) * c + 1.0f;
    b0_ = c * c / d;
    b1_ = 2.0f * b0_;
    b2_ = b0_;
    a1_ = 2.0f * (c * c - 1.0f) / d;
    a2_ = (1.0f - std::sqrt(2.0f) * c + c * c) / d;
    init_samples_needed_ = static_cast<int>(tau_s / dt_s) + 1;
    reset();
  }
  void reset() {
    init_count_ = 0;
    sum_ = Vec3{};
    y_ = Vec3{};
    s1_ = s2_ = Vec3{};
  }
  Vec3 update(const Vec3& x) {
    if (passthrough_) return y_ = x;
    if (init_count_ < init_samples_needed_) {
      sum_ += x;
      ++init_count_;
      y_ = sum_ * (1.0f / static_cast<float>(init_count_));
      if (init_count_ == init_samples_needed_) {
        // Steady state of the direct form II transposed for a constant input y_.
        s1_ = y_ * (1.0f - b0_);
        s2_ = y_ * (b2_ - a2_);
      }
      return y_;
    }
    // Direct form II transposed.
    const Vec3 y = x * b0_ + s1_;
    s1_ = x * b1_ - y * a1_ + s2_;
    s2_ = x * b2_ - y * a2_;
    return y_ = y;
  }
  const Vec3& value() const { return y_; }
  bool settled() const { return passthrough_ || init_count_ >= init_samples_needed_; }

 private:
  float tau_s_ = 0.0f;
  bool passthrough_ = true;
  float b0_ = 1.0f, b1_ = 0.0f, b2_ = 0.0f, a1_ = 0.0f, a2_ = 0.0f;
  int init_samples_needed_ = 0, init_count_ = 0;
  Vec3 sum_, y_, s1_, s2_;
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
