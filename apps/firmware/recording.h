/* kinema firmware — a recording compiled into the image: the samples of a
 * labelled log in the order `kinema events` pushes them (apps/kinema/replay.cpp:
 * per row the barometer first, then the IMU; a magnetometer reading in a row
 * of its own rides on the next IMU sample). gen_recording writes the C file
 * that defines these. */
#ifndef KINEMA_FW_RECORDING_H
#define KINEMA_FW_RECORDING_H

#include <stddef.h>
#include <stdint.h>

enum {
  FW_REC_BARO = 1u << 0, /**< pressure_hpa is a barometer sample (pushed first) */
  FW_REC_IMU = 1u << 1,  /**< accel (and gyro/mag per the next bits) is an IMU sample */
  FW_REC_GYRO = 1u << 2,
  FW_REC_MAG = 1u << 3
};

typedef struct fw_record {
  int64_t t_us;
  float accel_mps2[3];
  float gyro_rps[3];
  float mag_ut[3];
  float pressure_hpa;
  uint32_t flags; /**< FW_REC_* */
} fw_record;

extern const fw_record fw_recording[];
extern const size_t fw_recording_count;
/** The log's `# rate_hz:` metadata (0: none), as `kinema events` uses it. */
extern const float fw_recording_rate_hz;
extern const char fw_recording_name[];

#endif
