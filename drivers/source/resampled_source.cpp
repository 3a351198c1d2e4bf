#include "drivers/source/resampled_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace kinema::source {

namespace {

constexpr double kUsPerS = 1e6;
/// 1 / Q of the two sections of a 4th-order Butterworth low-pass:
/// 2 cos(pi/8) and 2 cos(3 pi/8) (engine/lowpass.hpp, BiquadLowpass).
constexpr float kButterworth4InvQ[2] = {1.84775907f, 0.76536686f};
/// The filter is redesigned when the measured input interval moves by more than this fraction.
constexpr float kRedesignFraction = 0.01f;


Vec3 hermite(const Vec3& p0, const Vec3& m0, const Vec3& p1, const Vec3& m1, float s, float h_s) {
  const float s2 = s * s, s3 = s2 * s;
  const float h00 = 2.0f * s3 - 3.0f * s2 + 1.0f, h10 = s3 - 2.0f * s2 + s;
  const float h01 = -2.0f * s3 + 3.0f * s2, h11 = s3 - s2;
  return p0 * h00 + m0 * (h10 * h_s) + p1 * h01 + m1 * (h11 * h_s);
}

float seconds(int64_t dt_us) { return static_cast<float>(static_cast<double>(dt_us) / kUsPerS); }

}  // namespace

ResampledSource::ResampledSource(SampleSource& inner, const ResampleSettings& settings)
    : inner_(inner), settings_(settings) {}

void ResampledSource::restart_grid(int64_t t_us) {
  grid_t0_us_ = t_us;
  grid_n_ = 0;
  n_knots_ = 0;
}

void ResampledSource::release_held_until(int64_t t_us) {
  while (!held_.empty() && held_.front().t_us() <= t_us) {
    out_.push_back(held_.front());
    held_.pop_front();
  }
}

void ResampledSource::push_output(int64_t t_us, const Vec3& accel, const Vec3& gyro, bool has_gyro) {
  release_held_until(t_us);
  SourceItem item;
  item.kind = SourceItem::Kind::kImu;
  item.imu.t_us = t_us;
  item.imu.accel_mps2 = accel;
  item.imu.has_gyro = has_gyro;
  if (has_gyro) item.imu.gyro_rps = gyro;
  if (pending_mag_ && t_us >= pending_mag_t_us_) {
    item.imu.has_mag = true;
    item.imu.mag_ut = pending_mag_ut_;
    pending_mag_ = false;
  }
  out_.push_back(item);
}

void ResampledSource::emit_segment(bool last) {
  const Knot& a = knots_[0];
  const Knot& b = knots_[1];
  const float h_s = seconds(b.t_us - a.t_us);
  const double period_us = kUsPerS / settings_.rate_hz;
  for (;;) {
    const int64_t t_us = grid_t0_us_ + std::llround(static_cast<double>(grid_n_) * period_us);
    if (t_us > b.t_us || (t_us == b.t_us && !last)) break;
    const float s = h_s > 0.0f ? seconds(t_us - a.t_us) / h_s : 0.0f;
    push_output(t_us, hermite(a.accel_mps2, tangent_[0].accel_mps2, b.accel_mps2, tangent_[1].accel_mps2, s, h_s),
                hermite(a.gyro_rps, tangent_[0].gyro_rps, b.gyro_rps, tangent_[1].gyro_rps, s, h_s),
                a.has_gyro && b.has_gyro);
    ++grid_n_;
  }
}

void ResampledSource::flush_spline() {
  if (n_knots_ == 1) {  // a lone sample: output sample 0 of its grid sits on it
    knots_[1] = knots_[0];
    tangent_[0] = tangent_[1] = Knot{};
    emit_segment(true);
  } else if (n_knots_ == 2) {
    tangent_[1] = slope(knots_[0], knots_[1]);  // one-sided at the end
    emit_segment(true);
  }
  n_knots_ = 0;
}

ResampledSource::Knot ResampledSource::slope(const Knot& a, const Knot& b) {
  Knot m;
  const float dt_s = seconds(b.t_us - a.t_us);
  if (dt_s <= 0.0f) return m;
  m.accel_mps2 = (b.accel_mps2 - a.accel_mps2) * (1.0f / dt_s);
  m.gyro_rps = (b.gyro_rps - a.gyro_rps) * (1.0f / dt_s);
  return m;
}

void ResampledSource::design_filter(float input_dt_s, const Knot& settle_on) {
  const bool first_design = designed_dt_s_ <= 0.0f;
  designed_dt_s_ = input_dt_s;
  filtering_ = settings_.rate_hz * input_dt_s < 1.0f;
  const float fc_hz = settings_.cutoff_per_rate * settings_.rate_hz;
  for (int i = 0; i < 2; ++i) {
    accel_lp_[i].design(fc_hz, kButterworth4InvQ[i], input_dt_s);
    gyro_lp_[i].design(fc_hz, kButterworth4InvQ[i], input_dt_s);
    // A redesign keeps the state (the interval moved by ~1 %); the first one
    // starts at the signal's level instead of ringing up from zero.
    if (first_design) {
      accel_lp_[i].settle(settle_on.accel_mps2);
      gyro_lp_[i].settle(settle_on.gyro_rps);
    }
  }
}

float ResampledSource::bridge_limit_s() const {
  float interval_s = 0.0f;
  if (n_intervals_ > 0) {
    interval_s = mean_dt_s_;
  } else if (inner_.imu_rate_hz() > 0.0f) {
    interval_s = 1.0f / inner_.imu_rate_hz();
  } else {
    // No interval known yet: the first one is bridged unless it is a hole at
    // any rate, as the engine learns its rate from it.
    return seconds(PipelineStreamSettings{}.attitude_reset_gap_us);
  }
  return std::max(settings_.max_bridge_s, settings_.bridge_periods * interval_s);
}

void ResampledSource::add_input(const ImuSample& s) {
  if (s.has_mag) {
    pending_mag_ = true;
    pending_mag_ut_ = s.mag_ut;
    pending_mag_t_us_ = s.t_us;
  }
  Knot k;
  k.t_us = s.t_us;
  k.accel_mps2 = s.accel_mps2;
  if (s.has_gyro) {
    last_gyro_rps_ = s.gyro_rps;
    last_gyro_t_us_ = s.t_us;
    gyro_seen_ = true;
  }
  k.has_gyro = gyro_seen_ && seconds(s.t_us - last_gyro_t_us_) <= bridge_limit_s();
  k.gyro_rps = last_gyro_rps_;
  const bool first = n_inputs_ == 0;
  const float dt_s = first ? 0.0f : seconds(s.t_us - last_input_t_us_);
  const int64_t last_t_us_before = last_input_t_us_;
  ++n_inputs_;
  last_input_t_us_ = s.t_us;
  // The filter's design interval: the source's nominal one when it knows it,
  // else the running mean of the intervals the spline bridges.
  if (first && inner_.imu_rate_hz() > 0.0f) design_filter(1.0f / inner_.imu_rate_hz(), k);
  const bool hole = !first && dt_s > bridge_limit_s();
  if (!first && !hole && dt_s > 0.0f) {
    ++n_intervals_;
    mean_dt_s_ += (dt_s - mean_dt_s_) / static_cast<float>(n_intervals_);
    // '# rate_hz: 10000' on 100 Hz data put the cut-off at 1/100 of its place:
    // a wrong nominal rate gives way to the measured one.
    nominal_check_.add(s.t_us - last_t_us_before);
    const bool measured_design = inner_.imu_rate_hz() <= 0.0f || nominal_check_.wrong();
    if (measured_design && std::fabs(mean_dt_s_ - designed_dt_s_) > kRedesignFraction * designed_dt_s_) {
      design_filter(mean_dt_s_, k);
    }
  }
  if (first) restart_grid(s.t_us);
  if (filtering_) {
    for (int i = 0; i < 2; ++i) {
      k.accel_mps2 = accel_lp_[i].update(k.accel_mps2);
      k.gyro_rps = gyro_lp_[i].update(k.gyro_rps);
    }
  }
  if (hole) {
    flush_spline();
    restart_grid(s.t_us);
  }
  if (n_knots_ == 0) {
    knots_[0] = k;
    n_knots_ = 1;
  } else if (n_knots_ == 1) {
    knots_[1] = k;
    tangent_[0] = slope(knots_[0], knots_[1]);  // one-sided at the start
    n_knots_ = 2;
  } else {
    // Central difference over the true times of the neighbours.
    tangent_[1] = slope(knots_[0], k);
    emit_segment(false);
    knots_[0] = knots_[1];
    tangent_[0] = tangent_[1];
    knots_[1] = k;
  }
}

bool ResampledSource::next(SourceItem& item) {
  while (out_.empty() && !ended_) {
    SourceItem in;
    if (!inner_.next(in)) {
      ended_ = true;
      flush_spline();
      release_held_until(INT64_MAX);
      break;
    }
    switch (in.kind) {
      case SourceItem::Kind::kImu: {
        ErrorCode refused;
        if (imu_sample_plausible(in.imu, settings_.engine_checks, refused)) {
          add_input(in.imu);
        } else {
          held_.push_back(in);
        }
        break;
      }
      case SourceItem::Kind::kBaro: held_.push_back(in); break;
      case SourceItem::Kind::kIssue: out_.push_back(in); break;
    }
  }
  if (out_.empty()) return false;
  item = std::move(out_.front());
  out_.pop_front();
  stats_.count(item);
  stats_.skipped = inner_.stats().skipped;
  return true;
}

}  // namespace kinema::source
