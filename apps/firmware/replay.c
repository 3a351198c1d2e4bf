/* kinema firmware — replays the compiled-in recording through the C API and
 * prints every event, one per line, then the final state and the measured
 * cost. The same file runs in the Cortex-M4F image under QEMU and in its host
 * twin, so the firmware test compares like with like.
 *
 * Line format (integers only: newlib-nano's printf has no floats, and the
 * comparison wants exact text):
 *   RECORDING name=walk_pocket records=2500 period_us=10000
 *   EV <CLASS> t_us=<int> t_emit_us=<int> [<field>=<int> ...]
 *   END imu_samples=<n> baro_samples=<n> rejected=<n> gaps=<n> steps=<n> events=<n> q_e4=<w>,<x>,<y>,<z>
 *   COST storage_bytes=<n> stack_bytes=<n> tick_unit=<u> ticks_per_imu_sample_e2=<100 x mean> ticks_max=<n>
 *   CALIB insns=<n> ticks=<n>     (a loop of known length, to turn ticks into instructions)
 *   DONE
 * Scaled fields carry their scale in the name (cadence_dspm: 0.1 step/min). */
#include <stddef.h>
#include <stdint.h>

#include "apps/embedded/kinema.h"
#include "apps/firmware/platform.h"
#include "apps/firmware/recording.h"

int fw_replay(void);

/* Events per poll: small, the queue holds 64 and we poll after every sample. */
#define FW_POLL_BATCH 8
#define FW_LINE_BYTES 192
#define FW_MICROS_PER_SECOND 1000000.0f

typedef struct line_buf {
  char text[FW_LINE_BYTES];
  size_t len;
} line_buf;

static void put_str(line_buf* b, const char* s) {
  while (*s != '\0' && b->len + 1 < FW_LINE_BYTES) b->text[b->len++] = *s++;
  b->text[b->len] = '\0';
}

static void put_int(line_buf* b, int64_t v) {
  char digits[24];
  size_t n = 0;
  /* Negate through uint64 so that INT64_MIN prints too. */
  uint64_t u = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
  do {
    digits[n++] = (char)('0' + (int)(u % 10u));
    u /= 10u;
  } while (u != 0u);
  if (v < 0) put_str(b, "-");
  while (n > 0 && b->len + 1 < FW_LINE_BYTES) b->text[b->len++] = digits[--n];
  b->text[b->len] = '\0';
}

static void put_field(line_buf* b, const char* name, int64_t v) {
  put_str(b, " ");
  put_str(b, name);
  put_str(b, "=");
  put_int(b, v);
}

/* x * scale rounded to the nearest integer, without libm. */
static int64_t scaled(float x, float scale) {
  const float y = x * scale;
  return (int64_t)(y >= 0.0f ? y + 0.5f : y - 0.5f);
}

static const char* class_name(uint32_t cls) {
  static const char* const names[] = {"GAP",  "REST",     "MOTION",   "ERROR", "STEP",
                                      "ACTIVITY", "GESTURE", "VERTICAL", "FLOOR"};
  return cls < sizeof names / sizeof names[0] ? names[cls] : "UNKNOWN";
}

static void print_event(const kinema_event* e) {
  line_buf b = {{0}, 0};
  put_str(&b, "EV ");
  put_str(&b, class_name(e->cls));
  put_field(&b, "t_us", e->t_us);
  put_field(&b, "t_emit_us", e->t_emit_us);
  switch (e->cls) {
    case KINEMA_EVENT_GAP:
      put_field(&b, "sensor", e->u.gap.sensor);
      put_field(&b, "duration_us", e->u.gap.duration_us);
      break;
    case KINEMA_EVENT_ERROR:
      put_field(&b, "sensor", e->u.error.sensor);
      put_field(&b, "code", e->u.error.code);
      put_field(&b, "count", e->u.error.count);
      break;
    case KINEMA_EVENT_STEP:
      put_field(&b, "count", e->u.step.count);
      put_field(&b, "cadence_dspm", scaled(e->u.step.cadence_spm, 10.0f));
      break;
    case KINEMA_EVENT_GESTURE:
      put_field(&b, "kind", e->u.gesture.kind);
      put_field(&b, "direction", e->u.gesture.direction);
      put_field(&b, "duration_ms", e->u.gesture.duration_ms);
      put_field(&b, "intensity_cmps2", scaled(e->u.gesture.intensity_mps2, 100.0f));
      break;
    case KINEMA_EVENT_VERTICAL:
      put_field(&b, "state", e->u.vertical.state);
      put_field(&b, "via", e->u.vertical.via);
      put_field(&b, "speed_mmps", e->u.vertical.vertical_speed_mmps);
      put_field(&b, "altitude_cm", scaled(e->u.vertical.altitude_m, 100.0f));
      break;
    case KINEMA_EVENT_FLOOR:
      put_field(&b, "delta", e->u.floor.delta);
      put_field(&b, "via", e->u.floor.via);
      put_field(&b, "altitude_cm", scaled(e->u.floor.altitude_m, 100.0f));
      break;
    case KINEMA_EVENT_ACTIVITY:
      put_field(&b, "label", e->u.activity.label);
      put_field(&b, "confidence_pm", scaled(e->u.activity.confidence, 1000.0f));
      break;
    default:
      break;
  }
  put_str(&b, "\n");
  fw_write(b.text);
}

int fw_replay(void) {
  kinema_config cfg;
  kinema_config_init(&cfg);
  cfg.imu_rate_hz = fw_recording_rate_hz;
  cfg.activity_model = kinema_fw_activity_model;
  kinema_engine* k = kinema_create(kinema_fw_storage, kinema_fw_storage_size, &cfg);
  if (k == NULL) {
    fw_write("FAIL kinema_create\n");
    return 1;
  }

  line_buf b = {{0}, 0};
  put_str(&b, "RECORDING name=");
  put_str(&b, fw_recording_name);
  put_field(&b, "records", (int64_t)fw_recording_count);
  put_field(&b, "period_us",
            fw_recording_rate_hz > 0.0f ? scaled(FW_MICROS_PER_SECOND / fw_recording_rate_hz, 1.0f) : 0);
  put_str(&b, "\n");
  fw_write(b.text);

  kinema_event ev[FW_POLL_BATCH];
  uint64_t events = 0, ticks_total = 0;
  uint32_t ticks_max = 0, imu_records = 0;
  for (size_t i = 0; i < fw_recording_count; ++i) {
    const fw_record* r = &fw_recording[i];
    const uint32_t start = fw_ticks_now();
    if (r->flags & FW_REC_BARO) kinema_push_baro(k, r->t_us, r->pressure_hpa);
    if (r->flags & FW_REC_IMU) {
      kinema_imu_sample s;
      s.t_us = r->t_us;
      for (int a = 0; a < 3; ++a) {
        s.accel_mps2[a] = r->accel_mps2[a];
        s.gyro_rps[a] = r->gyro_rps[a];
        s.mag_ut[a] = r->mag_ut[a];
      }
      s.has_gyro = (r->flags & FW_REC_GYRO) ? 1 : 0;
      s.has_mag = (r->flags & FW_REC_MAG) ? 1 : 0;
      kinema_push_imu(k, &s);
    }
    /* Drain into the batch first, print after the clock stops. */
    size_t n = kinema_poll(k, ev, FW_POLL_BATCH);
    const uint32_t ticks = fw_ticks_since(start);
    if (r->flags & FW_REC_IMU) {
      ++imu_records;
      ticks_total += ticks;
      if (ticks > ticks_max) ticks_max = ticks;
    }
    while (n > 0) {
      for (size_t j = 0; j < n; ++j) print_event(&ev[j]);
      events += n;
      n = kinema_poll(k, ev, FW_POLL_BATCH);
    }
  }

  kinema_state st;
  kinema_get_state(k, &st);
  b.len = 0;
  put_str(&b, "END");
  put_field(&b, "imu_samples", st.imu_samples);
  put_field(&b, "baro_samples", st.baro_samples);
  put_field(&b, "rejected", st.rejected);
  put_field(&b, "gaps", st.gaps);
  put_field(&b, "steps", st.step_count);
  put_field(&b, "events", (int64_t)events);
  put_str(&b, " q_e4=");
  for (int a = 0; a < 4; ++a) {
    if (a > 0) put_str(&b, ",");
    put_int(&b, scaled(st.attitude_q[a], 10000.0f));
  }
  put_str(&b, "\n");
  fw_write(b.text);

  b.len = 0;
  put_str(&b, "COST");
  put_field(&b, "storage_bytes", (int64_t)kinema_storage_size());
  put_field(&b, "stack_bytes", (int64_t)fw_stack_used());
  put_str(&b, " tick_unit=");
  put_str(&b, fw_tick_unit);
  put_field(&b, "ticks_per_imu_sample_e2",
            imu_records > 0 ? (int64_t)(ticks_total * 100u / imu_records) : 0);
  put_field(&b, "ticks_max", ticks_max);
  put_str(&b, "\n");
  fw_write(b.text);

  uint32_t calib_insns = 0;
  const uint32_t calib_ticks = fw_calibrate(&calib_insns);
  b.len = 0;
  put_str(&b, "CALIB");
  put_field(&b, "insns", calib_insns);
  put_field(&b, "ticks", calib_ticks);
  put_str(&b, "\n");
  fw_write(b.text);
  kinema_destroy(k);
  fw_write("DONE\n");
  return 0;
}
