/* The C API from C: a C99 program that includes only apps/embedded/kinema.h
 * and checks the contract a firmware engineer relies on — storage sizing and
 * refusals, defaults, rest detection on a still device, refused samples and
 * their ERROR events, the barometer, callbacks, the state, queue overflow,
 * reset — and, on a synthetic walk, that the step counter and the STEP
 * events agree. Exit status 0 when every check passes. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "apps/embedded/kinema.h"

#define STORAGE_WORDS 4096 /* 32 KiB: far more than any configuration needs */
#define RATE_HZ 100.0f
#define PERIOD_US 10000
#define GRAVITY_MPS2 9.80665f
#define PRESSURE_HPA 1000.0f
/* ISA pressure altitude of 1000 hPa, m (the seed's formula). */
#define ALTITUDE_1000HPA_M 110.88f
#define QUEUE_CAPACITY 64
#define PI_F 3.14159265f

static uint64_t storage[STORAGE_WORDS];
static int failures = 0;

#define CHECK(cond)                                                  \
  do {                                                               \
    if (!(cond)) {                                                   \
      printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);         \
      ++failures;                                                    \
    }                                                                \
  } while (0)

static kinema_imu_sample flat_sample(int64_t t_us) {
  kinema_imu_sample s;
  memset(&s, 0, sizeof s);
  s.t_us = t_us;
  s.accel_mps2[2] = GRAVITY_MPS2;
  s.mag_ut[1] = 30.0f;
  s.mag_ut[2] = -40.0f;
  s.has_gyro = 1;
  s.has_mag = 1;
  return s;
}

static size_t count_class(const kinema_event* ev, size_t n, uint32_t cls) {
  size_t c = 0;
  for (size_t i = 0; i < n; ++i) c += ev[i].cls == cls;
  return c;
}

static kinema_engine* create_default(void) {
  kinema_config cfg;
  kinema_config_init(&cfg);
  cfg.imu_rate_hz = RATE_HZ;
  return kinema_create(storage, sizeof storage, &cfg);
}

static void test_creation(void) {
  kinema_config cfg;
  kinema_config_init(&cfg);
  CHECK(cfg.api_version == KINEMA_API_VERSION);
  CHECK(kinema_api_version() >> 16 == KINEMA_API_VERSION_MAJOR);
  CHECK(cfg.use_magnetometer == 1 && cfg.emit_rest_motion == 1 && cfg.imu_rate_hz == 0.0f);
  CHECK(cfg.activity_model == NULL);
  CHECK(cfg.reference_pressure_hpa > 1013.0f && cfg.reference_pressure_hpa < 1014.0f);
  CHECK(kinema_storage_size() > 0 && kinema_storage_size() <= sizeof storage);
  CHECK(kinema_create(NULL, sizeof storage, &cfg) == NULL);
  CHECK(kinema_create(storage, kinema_storage_size() - 1, &cfg) == NULL);
  CHECK(kinema_create((char*)storage + 1, sizeof storage - 8, &cfg) == NULL);
  cfg.api_version = (uint32_t)(KINEMA_API_VERSION_MAJOR + 1) << 16;
  CHECK(kinema_create(storage, sizeof storage, &cfg) == NULL);
  kinema_engine* k = kinema_create(storage, sizeof storage, NULL);
  CHECK(k != NULL);
  kinema_destroy(k);
  kinema_destroy(NULL);
}

static void test_still_device(void) {
  kinema_engine* k = create_default();
  CHECK(k != NULL);
  if (k == NULL) return;
  kinema_event ev[QUEUE_CAPACITY];
  size_t n = 0;
  const int seconds = 3;
  for (int i = 0; i < seconds * (int)RATE_HZ; ++i) {
    kinema_imu_sample s = flat_sample((int64_t)i * PERIOD_US);
    CHECK(kinema_push_imu(k, &s) == 1);
    n += kinema_poll(k, ev + n, QUEUE_CAPACITY - n);
  }
  CHECK(count_class(ev, n, KINEMA_EVENT_REST) == 1);
  for (size_t i = 0; i < n; ++i) CHECK(ev[i].t_emit_us >= ev[i].t_us);
  kinema_state st;
  kinema_get_state(k, &st);
  CHECK(st.at_rest == 1);
  CHECK(st.imu_samples == (uint32_t)(seconds * (int)RATE_HZ));
  const float norm = sqrtf(st.attitude_q[0] * st.attitude_q[0] + st.attitude_q[1] * st.attitude_q[1] +
                           st.attitude_q[2] * st.attitude_q[2] + st.attitude_q[3] * st.attitude_q[3]);
  CHECK(fabsf(norm - 1.0f) < 1e-4f);
  CHECK(fabsf(st.gravity_device_mps2[2] - GRAVITY_MPS2) < 0.05f);
  float q[4];
  kinema_attitude(k, q);
  CHECK(q[0] == st.attitude_q[0] && q[3] == st.attitude_q[3]);
  CHECK(st.has_altitude == 0);

  /* Refused samples: non-finite, then time going backwards. */
  kinema_imu_sample bad = flat_sample((int64_t)seconds * 1000000);
  bad.gyro_rps[0] = NAN;
  CHECK(kinema_push_imu(k, &bad) == 0);
  kinema_imu_sample old = flat_sample(0);
  CHECK(kinema_push_imu(k, &old) == 0);
  n = kinema_poll(k, ev, QUEUE_CAPACITY);
  CHECK(n == 2);
  CHECK(ev[0].cls == KINEMA_EVENT_ERROR && ev[0].u.error.code == KINEMA_ERROR_NON_FINITE &&
        ev[0].u.error.sensor == KINEMA_SENSOR_IMU);
  CHECK(ev[1].cls == KINEMA_EVENT_ERROR && ev[1].u.error.code == KINEMA_ERROR_TIME_BACKWARDS);

  /* The barometer. */
  if (kinema_build_features() & KINEMA_FEATURE_BARO) {
    CHECK(kinema_push_baro(k, (int64_t)seconds * 1000000 + 1, PRESSURE_HPA) == 1);
    CHECK(kinema_push_baro(k, (int64_t)seconds * 1000000 + 2, 5000.0f) == 0);
    kinema_get_state(k, &st);
    CHECK(st.has_altitude == 1 && st.baro_samples == 1);
    CHECK(fabsf(st.altitude_m - ALTITUDE_1000HPA_M) < 0.5f);
  }

  /* Reset: counters gone, the engine still works. */
  kinema_reset(k);
  kinema_get_state(k, &st);
  CHECK(st.imu_samples == 0 && st.rejected == 0 && st.step_count == 0 && st.has_altitude == 0);
  CHECK(kinema_poll(k, ev, QUEUE_CAPACITY) == 0);
  kinema_imu_sample again = flat_sample(0);
  CHECK(kinema_push_imu(k, &again) == 1);
  kinema_destroy(k);
}

typedef struct callback_log {
  size_t events;
  size_t errors;
  int64_t last_t_emit_us;
  int ordered;
} callback_log;

static void on_event(const kinema_event* e, void* context) {
  callback_log* log = (callback_log*)context;
  ++log->events;
  if (e->cls == KINEMA_EVENT_ERROR) ++log->errors;
  if (e->t_emit_us < log->last_t_emit_us) log->ordered = 0;
  log->last_t_emit_us = e->t_emit_us;
}

static void test_callback_and_overflow(void) {
  kinema_engine* k = create_default();
  CHECK(k != NULL);
  if (k == NULL) return;
  callback_log log = {0, 0, 0, 1};
  kinema_set_callback(k, on_event, &log);
  const int refused = 3 * QUEUE_CAPACITY;
  for (int i = 0; i < refused; ++i) {
    kinema_imu_sample s = flat_sample(i);
    s.accel_mps2[0] = INFINITY;
    CHECK(kinema_push_imu(k, &s) == 0);
  }
  CHECK(log.errors == (size_t)refused && log.ordered);
  kinema_event ev[4];
  CHECK(kinema_poll(k, ev, 4) == 0); /* delivered, not queued */

  /* Back to the queue: more than it holds, and nobody polls. */
  kinema_set_callback(k, NULL, NULL);
  for (int i = 0; i < refused; ++i) {
    kinema_imu_sample s = flat_sample(i);
    s.accel_mps2[0] = INFINITY;
    kinema_push_imu(k, &s);
  }
  size_t n = kinema_poll(k, ev, 4);
  CHECK(n == 4);
  CHECK(ev[0].cls == KINEMA_EVENT_ERROR && ev[0].u.error.code == KINEMA_ERROR_QUEUE_OVERFLOW);
  CHECK(ev[0].u.error.count == (uint32_t)(refused - QUEUE_CAPACITY));
  kinema_destroy(k);
}

/* A synthetic walk: the device upright in a pocket, bobbing vertically at a
 * steady cadence with a little sway. Whatever the step detector makes of it,
 * its counter and its STEP events must agree. */
static void test_steps_agree(void) {
  kinema_engine* k = create_default();
  CHECK(k != NULL);
  if (k == NULL) return;
  const float step_hz = 1.8f, bob_mps2 = 2.5f, sway_mps2 = 0.6f;
  const int seconds = 30;
  uint32_t last_count = 0;
  size_t steps = 0;
  kinema_event ev[16];
  for (int i = 0; i < seconds * (int)RATE_HZ; ++i) {
    const float t_s = (float)i / RATE_HZ;
    kinema_imu_sample s = flat_sample((int64_t)i * PERIOD_US);
    s.accel_mps2[2] += bob_mps2 * sinf(2.0f * PI_F * step_hz * t_s);
    s.accel_mps2[0] = sway_mps2 * sinf(PI_F * step_hz * t_s);
    kinema_push_imu(k, &s);
    size_t n;
    while ((n = kinema_poll(k, ev, 16)) > 0) {
      for (size_t j = 0; j < n; ++j) {
        if (ev[j].cls != KINEMA_EVENT_STEP) continue;
        CHECK(ev[j].u.step.count > last_count);
        last_count = ev[j].u.step.count;
        ++steps;
      }
    }
  }
  kinema_state st;
  kinema_get_state(k, &st);
  CHECK(st.step_count == kinema_step_count(k));
  CHECK(st.step_count >= last_count);
  printf("synthetic walk: %u steps counted, %u STEP events (features 0x%02x)\n", (unsigned)st.step_count,
         (unsigned)steps, (unsigned)kinema_build_features());
  kinema_destroy(k);
}

int main(void) {
  test_creation();
  test_still_device();
  test_callback_and_overflow();
  test_steps_agree();
  if (failures == 0) printf("capi_test: all checks passed (storage %u bytes)\n", (unsigned)kinema_storage_size());
  return failures == 0 ? 0 : 1;
}
