// The firmware rule "no heap after initialisation", checked for the whole
// engine through the C API: every global operator new and (on glibc, outside
// the sanitizers, which own malloc) malloc/calloc/realloc of this executable
// count their calls, and creating an engine in caller storage and feeding it
// simulated walking, shaking, lifting and still stretches — with refused
// samples, a long hole, barometer samples, polling and callbacks, state reads
// and a reset — must not allocate once. (tests/engine/no_alloc_test.cpp does
// the same for the bare pipeline.) That the core throws nothing is enforced
// by its flags (-fno-exceptions) and checked in the firmware image, which
// links no exception support (tests/apps/firmware_qemu_test.sh).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "apps/embedded/kinema.h"
#include "tests/apps/capi_samples.hpp"

namespace {

std::atomic<uint64_t> g_allocations{0};
void count_one() { g_allocations.fetch_add(1, std::memory_order_relaxed); }

void* counted_new(std::size_t size_bytes, std::size_t align_bytes = 0) {
  count_one();
  if (size_bytes == 0) size_bytes = 1;
  if (align_bytes <= alignof(std::max_align_t)) return std::malloc(size_bytes);
  const std::size_t rounded = (size_bytes + align_bytes - 1) / align_bytes * align_bytes;
  return std::aligned_alloc(align_bytes, rounded);
}
void* counted_new_or_throw(std::size_t size_bytes, std::size_t align_bytes = 0) {
  void* p = counted_new(size_bytes, align_bytes);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(std::size_t n) { return counted_new_or_throw(n); }
void* operator new[](std::size_t n) { return counted_new_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_new(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_new(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_new_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new_or_throw(n, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

// malloc itself, by interposition over glibc's (which stays reachable as
// __libc_*). AddressSanitizer replaces malloc too, so there only new counts.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__has_feature)
#define KINEMA_COUNT_MALLOC 1
#elif defined(__GLIBC__) && defined(__has_feature)
#if !__has_feature(address_sanitizer)
#define KINEMA_COUNT_MALLOC 1
#endif
#endif

#ifdef KINEMA_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t count, std::size_t n);
void* __libc_realloc(void* p, std::size_t n);
void* malloc(std::size_t n) noexcept {
  count_one();
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  count_one();
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  count_one();
  return __libc_realloc(p, n);
}
}
#endif

namespace kinema {
namespace {

uint64_t allocations() { return g_allocations.load(std::memory_order_relaxed); }

TEST(CapiNoAlloc, TheCountersSeeAllocations) {
  const uint64_t before = allocations();
  int* volatile one = new int(1);
  delete one;
#ifdef KINEMA_COUNT_MALLOC
  void* volatile raw = std::malloc(16);
  std::free(raw);
  // new goes through malloc here: counted twice.
  EXPECT_GE(allocations() - before, 3u);
#else
  EXPECT_EQ(allocations() - before, 1u);
#endif
}

uint64_t g_called_back = 0;
void on_event(const kinema_event* /*e*/, void* /*context*/) { ++g_called_back; }

TEST(CapiNoAlloc, WholeEngineSamplePathDoesNotAllocate) {
  // Input first (the simulator allocates), then nothing may.
  std::vector<test::CapiInput> input;
  for (const char* scenario : {"still", "walk_pocket", "shake", "lift", "rotate_z"}) {
    std::vector<test::CapiInput> part = test::simulated_input(scenario, 20.0);
    const int64_t offset_us = input.empty() ? 0 : input.back().t_us + 2000000;  // a 2 s hole between parts
    for (test::CapiInput& in : part) {
      in.t_us += offset_us;
      in.imu.t_us += offset_us;
    }
    input.insert(input.end(), part.begin(), part.end());
  }
  ASSERT_GT(input.size(), 5000u);
  constexpr size_t kBadEvery = 997;       // a refused (non-finite) sample now and then
  constexpr size_t kCallbackFrom = 4000;  // switch from polling to the callback here
  constexpr size_t kPollBatch = 16;
  std::vector<uint64_t> storage(kinema_storage_size() / sizeof(uint64_t) + 1);
  kinema_event events[kPollBatch];

  const uint64_t before = allocations();
  kinema_config cfg;
  kinema_config_init(&cfg);
  kinema_engine* k = kinema_create(storage.data(), storage.size() * sizeof(uint64_t), &cfg);
  ASSERT_NE(k, nullptr);
  uint64_t polled = 0;
  kinema_state st;
  for (size_t i = 0; i < input.size(); ++i) {
    const test::CapiInput& in = input[i];
    if (i == kCallbackFrom) kinema_set_callback(k, &on_event, nullptr);
    if (in.has_baro) kinema_push_baro(k, in.t_us, in.pressure_hpa);
    if (in.has_imu) {
      kinema_imu_sample s = in.imu;
      if (i % kBadEvery == kBadEvery - 1) s.accel_mps2[1] = std::numeric_limits<float>::infinity();
      kinema_push_imu(k, &s);
    }
    polled += kinema_poll(k, events, kPollBatch);
    kinema_get_state(k, &st);
  }
  kinema_reset(k);
  kinema_destroy(k);
  const uint64_t allocated = allocations() - before;

  EXPECT_EQ(allocated, 0u);
  // The run took the paths it was meant to.
  EXPECT_GT(polled, 0u);
  EXPECT_GT(g_called_back, 0u);
  EXPECT_GE(st.gaps, 1u);
  EXPECT_GE(st.rejected, 1u);
  EXPECT_GT(st.baro_samples, 0u);
}

}  // namespace
}  // namespace kinema
