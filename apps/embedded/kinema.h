/* kinema — C API for firmware and other non-C++ callers.
 *
 * C99 (also valid C++). One engine per caller-provided block of memory; the
 * library never calls malloc, never throws, and does bounded work per sample.
 *
 *   static uint64_t storage[KINEMA_FW_STORAGE_WORDS];  // 8-byte aligned
 *   if (kinema_storage_size() > sizeof storage) { ... configuration error ... }
 *   kinema_config cfg;
 *   kinema_config_init(&cfg);
 *   cfg.imu_rate_hz = 100.0f;
 *   kinema_engine* k = kinema_create(storage, sizeof storage, &cfg);
 *
 *   // sensor interrupt or FIFO task, in time order per sensor:
 *   kinema_push_imu(k, &sample);
 *   kinema_push_baro(k, t_us, pressure_hpa);
 *
 *   // same task, after a batch (before the queue fills: 64 events unless
 *   // built with another KINEMA_EVENT_QUEUE_CAPACITY):
 *   kinema_event ev[16];
 *   size_t n;
 *   while ((n = kinema_poll(k, ev, 16)) > 0) { ... }
 *
 * Or kinema_set_callback(): events are then delivered from inside the push
 * call that produced them, in the caller's context.
 *
 * Threading: an engine is not thread-safe; call every function of one engine
 * from one context (or guard it). Different engines are independent.
 *
 * Units: time int64 microseconds in the caller's time base (monotonic per
 * sensor), acceleration m/s^2 including gravity (+9.81 on z lying flat),
 * rotation rate rad/s, magnetic field microtesla, pressure hPa, device frame
 * right-handed as Android's. Attitudes are device -> East-North-Up quaternions
 * [w, x, y, z].
 *
 * Versioning: KINEMA_API_VERSION_MAJOR changes when a call, a struct layout or
 * a constant changes incompatibly; MINOR when something is added.
 * kinema_api_version() returns what the library was built with; a caller
 * checks that its header's MAJOR matches (kinema_create refuses a config
 * initialised from a header of another MAJOR).
 */
#ifndef KINEMA_H
#define KINEMA_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define KINEMA_API_VERSION_MAJOR 1
#define KINEMA_API_VERSION_MINOR 1
/** (MAJOR << 16) | MINOR */
#define KINEMA_API_VERSION ((KINEMA_API_VERSION_MAJOR << 16) | KINEMA_API_VERSION_MINOR)

/** Alignment the storage given to kinema_create must have, bytes. */
#define KINEMA_STORAGE_ALIGN 8

/** The library's KINEMA_API_VERSION. */
uint32_t kinema_api_version(void);

/* --- build configuration ------------------------------------------------ */

/** Bits of kinema_build_features(): what this library was compiled with (the
 *  KINEMA_WITH_* CMake options). A detector that is configured but not yet
 *  part of the engine simply emits nothing. */
#define KINEMA_FEATURE_STEPS    (1u << 0)
#define KINEMA_FEATURE_GESTURES (1u << 1)
#define KINEMA_FEATURE_VERTICAL (1u << 2)
#define KINEMA_FEATURE_ACTIVITY (1u << 3)
#define KINEMA_FEATURE_MAG      (1u << 4) /**< magnetometer readings are used */
#define KINEMA_FEATURE_BARO     (1u << 5) /**< kinema_push_baro is available */
/** The attitude filter runs (API 1.1). Without it (an accelerometer-only
 *  pedometer build) the attitude is the identity, the gyroscope is ignored,
 *  gyro_bias_rps is zero and there are no REST / MOTION events. */
#define KINEMA_FEATURE_ATTITUDE (1u << 6)
uint32_t kinema_build_features(void);

/* --- creation ----------------------------------------------------------- */

/** An activity model in flash: the `kinema::ActivityModel` constant that
 *  `kinema export-model` writes as C++ source. C code gets its address from a
 *  one-line C++ file (kinema_engine.hpp: kinema_activity_model_of). */
typedef struct kinema_activity_model kinema_activity_model;

/** Settings a product sets; everything else has the engine's defaults. */
typedef struct kinema_config {
  /** KINEMA_API_VERSION of the header the caller was compiled with; set by
   *  kinema_config_init. */
  uint32_t api_version;
  /** Nominal IMU rate, Hz; 0 (or any value that is not a positive finite
   *  rate) = measure it from the stream. Default 0. */
  float imu_rate_hz;
  /** Pressure at which the altitude is zero, hPa: positive and finite (a
   *  QNH, or a reading at a known point, 100-1200); any other value is the
   *  default. Default 1013.25 (ISA). */
  float reference_pressure_hpa;
  /** Use magnetometer readings (9-axis attitude); 0 = heading free (6-axis).
   *  Ignored in a build without KINEMA_FEATURE_MAG. Default 1. */
  uint8_t use_magnetometer;
  /** Emit REST and MOTION events. Default 1. */
  uint8_t emit_rest_motion;
  /** The activity model; NULL = no ACTIVITY events. Ignored in a build
   *  without KINEMA_FEATURE_ACTIVITY. Default NULL. */
  const kinema_activity_model* activity_model;
} kinema_config;

/** Fills *config with the defaults. */
void kinema_config_init(kinema_config* config);

/** Bytes of storage one engine needs (at most a few KiB; see the README's
 *  "Firmware" section for the figure of each configuration). */
size_t kinema_storage_size(void);

typedef struct kinema_engine kinema_engine;

/** Builds an engine inside storage (KINEMA_STORAGE_ALIGN-aligned, at least
 *  kinema_storage_size() bytes) and returns it, or NULL when storage is NULL,
 *  too small or misaligned, or config comes from another API MAJOR.
 *  config NULL = defaults. The storage belongs to the engine until
 *  kinema_destroy. */
kinema_engine* kinema_create(void* storage, size_t storage_size, const kinema_config* config);

/** Ends the engine; its storage may then be reused. NULL is ignored. */
void kinema_destroy(kinema_engine* engine);

/** Forgets the motion (attitude, events, counters, detector state) but keeps
 *  the configuration, the callback and the learned gyroscope bias. */
void kinema_reset(kinema_engine* engine);

/* --- samples ------------------------------------------------------------ */

typedef struct kinema_imu_sample {
  int64_t t_us;
  float accel_mps2[3]; /**< device frame, gravity included */
  float gyro_rps[3];   /**< valid if has_gyro */
  float mag_ut[3];     /**< valid if has_mag */
  uint8_t has_gyro;    /**< 0 for accelerometer-only devices */
  uint8_t has_mag;
} kinema_imu_sample;

/** Feeds one IMU sample. Returns 1 when accepted, 0 when refused (non-finite,
 *  implausible, stamped further than 2^62 us from 0, or not after the
 *  previous IMU sample: an ERROR event says which). */
int kinema_push_imu(kinema_engine* engine, const kinema_imu_sample* sample);

/** Feeds one barometer sample; 1 accepted, 0 refused (or a build without
 *  KINEMA_FEATURE_BARO, which ignores it). */
int kinema_push_baro(kinema_engine* engine, int64_t t_us, float pressure_hpa);

/* --- events ------------------------------------------------------------- */

/** Event classes; the values are those of the JSON stream's order. */
enum {
  KINEMA_EVENT_GAP = 0,      /**< a sensor stream had a hole */
  KINEMA_EVENT_REST = 1,     /**< the device came to rest */
  KINEMA_EVENT_MOTION = 2,   /**< it moved again */
  KINEMA_EVENT_ERROR = 3,    /**< bad input (sample refused) or queue overflow */
  KINEMA_EVENT_STEP = 4,
  KINEMA_EVENT_ACTIVITY = 5,
  KINEMA_EVENT_GESTURE = 6,
  KINEMA_EVENT_VERTICAL = 7,
  KINEMA_EVENT_FLOOR = 8
};
enum { KINEMA_SENSOR_IMU = 0, KINEMA_SENSOR_MAG = 1, KINEMA_SENSOR_BARO = 2 };
enum {
  KINEMA_ERROR_NON_FINITE = 0,
  KINEMA_ERROR_TIME_BACKWARDS = 1,
  KINEMA_ERROR_OUT_OF_RANGE = 2,
  KINEMA_ERROR_QUEUE_OVERFLOW = 3 /**< count = events dropped */
};
enum { KINEMA_GESTURE_SHAKE = 0, KINEMA_GESTURE_FLICK = 1 };
/** Flick direction: device axis and sign. */
enum {
  KINEMA_DIR_POS_X = 0, KINEMA_DIR_NEG_X = 1, KINEMA_DIR_POS_Y = 2,
  KINEMA_DIR_NEG_Y = 3, KINEMA_DIR_POS_Z = 4, KINEMA_DIR_NEG_Z = 5
};
enum { KINEMA_VERTICAL_LEVEL = 0, KINEMA_VERTICAL_ASCENDING = 1, KINEMA_VERTICAL_DESCENDING = 2 };
enum { KINEMA_VIA_UNKNOWN = 0, KINEMA_VIA_STAIRS = 1, KINEMA_VIA_ELEVATOR = 2 };

/** One event (40 bytes): the class, when it happened (t_us), the time of the
 *  sample whose processing emitted it (t_emit_us), and the class's payload. */
typedef struct kinema_event {
  int64_t t_us;
  int64_t t_emit_us;
  uint32_t cls; /**< KINEMA_EVENT_* */
  uint32_t reserved;
  union {
    struct { int64_t duration_us; uint8_t sensor; } gap;
    struct { uint32_t count; uint8_t sensor; uint8_t code; } error;
    struct { uint32_t count; float cadence_spm; } step; /**< count: running total */
    struct { uint8_t kind; uint8_t direction; uint16_t duration_ms; float intensity_mps2; } gesture;
    struct { uint8_t state; uint8_t via; int16_t vertical_speed_mmps; float altitude_m; } vertical;
    struct { int8_t delta; uint8_t via; float altitude_m; } floor;
    struct { uint16_t label; float confidence; } activity; /**< label: index in the model's table */
  } u;
} kinema_event;

/** Moves up to max_events queued events (the queue holds
 *  KINEMA_EVENT_QUEUE_CAPACITY, a build option, 64 by default) into out, oldest
 *  first; returns how many. When the queue overflowed, the first is an ERROR
 *  with code KINEMA_ERROR_QUEUE_OVERFLOW. */
size_t kinema_poll(kinema_engine* engine, kinema_event* out, size_t max_events);

typedef void (*kinema_event_callback)(const kinema_event* event, void* context);
/** With a callback, events are delivered as they happen (from inside the push
 *  call) instead of queued; NULL goes back to the queue. */
void kinema_set_callback(kinema_engine* engine, kinema_event_callback callback, void* context);

/* --- state -------------------------------------------------------------- */

typedef struct kinema_state {
  float attitude_q[4];         /**< device -> ENU, [w, x, y, z] */
  float gravity_device_mps2[3];/**< reaction to gravity in the device frame, in
                                    the attitude of the latest accelerometer
                                    sample (accel minus it: linear acceleration) */
  float gyro_bias_rps[3];      /**< learned gyroscope bias */
  float altitude_m;            /**< barometric altitude; valid if has_altitude */
  uint8_t at_rest;
  uint8_t has_altitude;
  uint8_t mag_disturbed;       /**< the magnetometer is being ignored */
  uint8_t walking;             /**< a regular walk is in progress (steps) */
  uint32_t step_count;         /**< steps since create / reset */
  float cadence_spm;           /**< steps per minute; 0 when not walking */
  float distance_m;            /**< stride-model distance since create / reset */
  /** Latest ACTIVITY event's label and confidence; activity_label is 0xFFFF
   *  before the first. Updated as events are delivered (poll or callback). */
  uint16_t activity_label;
  /** Latest VERTICAL event's state (KINEMA_VERTICAL_*), updated likewise. */
  uint8_t vertical_state;
  uint8_t reserved;
  float activity_confidence;
  int32_t floors;              /**< sum of FLOOR deltas delivered */
  uint32_t imu_samples;        /**< accepted IMU samples */
  uint32_t baro_samples;       /**< accepted barometer samples */
  uint32_t rejected;           /**< refused samples */
  uint32_t gaps;
} kinema_state;

/** Fills *state with the engine's present state. */
void kinema_get_state(const kinema_engine* engine, kinema_state* state);
/** Shortcut: steps since create / reset. */
uint32_t kinema_step_count(const kinema_engine* engine);
/** Shortcut: the attitude, device -> ENU, q_wxyz[0..3] = w, x, y, z. */
void kinema_attitude(const kinema_engine* engine, float q_wxyz[4]);

#ifdef __cplusplus
}
#endif

#endif /* KINEMA_H */
