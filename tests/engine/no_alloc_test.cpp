// The engine's firmware rule "no heap in the sample path", checked: every
// global operator new and delete of this executable is replaced by a counting
// one, and constructing a Pipeline (and an AttitudeFilter) and feeding it
// 10,000 IMU and barometer samples — with errors, gaps, rest and motion —
// must not allocate once.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <type_traits>

#include "engine/attitude_filter.hpp"
#include "engine/event.hpp"
#include "engine/pipeline.hpp"
#include "tests/engine/test_samples.hpp"

// Events are copied into a fixed queue and out to the caller by value.
static_assert(std::is_trivially_copyable_v<kinema::Event>, "events are copied as plain bytes");
static_assert(sizeof(kinema::Event) <= 32, "an event must fit in 32 bytes (queue RAM)");

namespace {

std::atomic<uint64_t> g_allocations{0};

void* counted_alloc(std::size_t size_bytes, std::size_t align_bytes = 0) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size_bytes == 0) size_bytes = 1;
  if (align_bytes <= alignof(std::max_align_t)) return std::malloc(size_bytes);
  // aligned_alloc wants the size to be a multiple of the alignment.
  const std::size_t rounded = (size_bytes + align_bytes - 1) / align_bytes * align_bytes;
  return std::aligned_alloc(align_bytes, rounded);
}

void* counted_alloc_or_throw(std::size_t size_bytes, std::size_t align_bytes = 0) {
  void* p = counted_alloc(size_bytes, align_bytes);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

// --- replacements of every global allocation function (C++17 set) ----------
void* operator new(std::size_t n) { return counted_alloc_or_throw(n); }
void* operator new[](std::size_t n) { return counted_alloc_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_alloc_or_throw(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_alloc_or_throw(n, static_cast<std::size_t>(a));
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace kinema {
namespace {

uint64_t allocations() { return g_allocations.load(std::memory_order_relaxed); }

TEST(NoAlloc, TheCounterSeesAllocations) {
  // Proves the replacement is in effect, so that zero below means something.
  // Through a volatile pointer: the compiler may elide a plain new/delete pair.
  struct alignas(64) Wide { float v[16]; };
  const uint64_t before = allocations();
  int* volatile one = new int(1);
  delete one;
  double* volatile many = new double[4];
  delete[] many;
  Wide* volatile wide = new Wide;
  delete wide;
  int* volatile quiet = new (std::nothrow) int(2);
  delete quiet;
  EXPECT_EQ(allocations() - before, 4u);
}

TEST(NoAlloc, PipelineSamplePathDoesNotAllocate) {
  constexpr int kImuSamples = 10000;
  constexpr int kImuPerBaro = 4;            // 100 Hz IMU, 25 Hz barometer
  constexpr int64_t kPeriod_us = 10000;
  constexpr int kMoveEvery = 1000;          // alternate still and turning stretches
  constexpr int kBadEvery = 777;            // a refused sample now and then
  constexpr int kHoleAt = 5000;             // one gap long enough to restart the attitude
  constexpr int64_t kHole_us = 2000000;
  constexpr float kTurnRate_rps = 1.0f;
  constexpr float kPressure_hpa = 1000.0f;

  const uint64_t before = allocations();
  Pipeline pipeline;
  AttitudeFilter filter;
  filter.set_sample_period(static_cast<float>(kPeriod_us) * 1e-6f);
  Event events[Pipeline::kQueueCapacity];
  uint64_t polled = 0;
  int64_t t_us = 0;
  for (int i = 0; i < kImuSamples; ++i) {
    if (i == kHoleAt) t_us += kHole_us;
    test::RigidBodyReading r;
    const bool turning = (i / kMoveEvery) % 2 == 1;
    r.rate_rps = {0.0f, 0.0f, turning ? kTurnRate_rps : 0.0f};
    r.q = Quat::from_axis_angle(test::kUp, turning ? kTurnRate_rps * static_cast<float>(t_us) * 1e-6f : 0.0f);
    ImuSample s = test::imu_sample(t_us, r);
    if (i % kBadEvery == kBadEvery - 1) s.accel_mps2.x = std::numeric_limits<float>::quiet_NaN();
    pipeline.push_imu(s);
    filter.update(s.gyro_rps, s.accel_mps2, &s.mag_ut, static_cast<float>(kPeriod_us) * 1e-6f);
    if (i % kImuPerBaro == 0) pipeline.push_baro({t_us + 1, kPressure_hpa - 1e-5f * static_cast<float>(i)});
    polled += pipeline.poll(events, Pipeline::kQueueCapacity);
    t_us += kPeriod_us;
  }
  const uint64_t allocated = allocations() - before;

  EXPECT_EQ(allocated, 0u);
  // The run did take the paths it was meant to.
  EXPECT_GT(polled, 0u);
  EXPECT_GE(pipeline.stats().gaps, 1u);
  EXPECT_GE(pipeline.stats().rejected, 1u);
  EXPECT_EQ(pipeline.stats().baro_samples, static_cast<uint64_t>(kImuSamples / kImuPerBaro));
  EXPECT_TRUE(filter.initialised());
}

}  // namespace
}  // namespace kinema
