// Feeds an installed kinema::engine Pipeline a device lying flat and at rest,
// prints the attitude, and fails unless gravity is found straight up.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "engine/attitude.hpp"
#include "engine/pipeline.hpp"

namespace {

constexpr float kGravityMps2 = kinema::kStandardGravity_mps2;
constexpr int64_t kPeriodUs = 10000;  // 100 Hz
constexpr int kSamples = 200;         // 2 s: long enough to settle and reach rest
/// A flat device must come out within this of (0, 0, g), m/s^2.
constexpr float kGravityTolMps2 = 0.05f;

}  // namespace

int main() {
  kinema::PipelineSettings settings;
  settings.imu_rate_hz = 1e6f / static_cast<float>(kPeriodUs);
  kinema::Pipeline pipeline(settings);
  for (int i = 0; i < kSamples; ++i) {
    kinema::ImuSample s;
    s.t_us = i * kPeriodUs;
    s.accel_mps2 = kinema::Vec3{0.0f, 0.0f, kGravityMps2};
    s.has_gyro = true;
    s.gyro_rps = kinema::Vec3{0.0f, 0.0f, 0.0f};
    if (!pipeline.push_imu(s)) {
      std::fprintf(stderr, "sample %d refused\n", i);
      return 1;
    }
  }
  const kinema::Quat q = pipeline.attitude();
  const kinema::Vec3 g = kinema::gravity_in_device(q);
  std::printf("attitude q = [%.6f, %.6f, %.6f, %.6f], gravity = (%.4f, %.4f, %.4f) m/s^2, %llu samples\n",
              q.w, q.x, q.y, q.z, g.x, g.y, g.z,
              static_cast<unsigned long long>(pipeline.stats().imu_samples));
  const bool flat = std::fabs(g.x) < kGravityTolMps2 && std::fabs(g.y) < kGravityTolMps2 &&
                    std::fabs(g.z - kGravityMps2) < kGravityTolMps2;
  if (!flat || pipeline.stats().imu_samples != static_cast<uint64_t>(kSamples)) {
    std::fprintf(stderr, "unexpected attitude for a flat device at rest\n");
    return 1;
  }
  return 0;
}
