/* kinema firmware — the size probe: the smallest image that uses the whole C
 * API the way a product does (create in static storage, push IMU and
 * barometer samples, poll, read the state), with no recording and no output,
 * so that `arm-none-eabi-size` of it is what the engine costs in flash and
 * RAM. Samples come from volatile memory so that nothing is optimised away;
 * it is linked, never run. */
#include <stddef.h>
#include <stdint.h>

#include "apps/embedded/kinema.h"
#include "apps/firmware/platform.h"

int main(void);
void fw_fault(void);

#define PROBE_EVENTS 4

volatile kinema_imu_sample probe_sample;
volatile float probe_pressure_hpa;
volatile uint32_t probe_sink;

void fw_fault(void) {
  for (;;) {
  }
}

int main(void) {
  kinema_engine* k = kinema_create(kinema_fw_storage, kinema_fw_storage_size, NULL);
  if (k == NULL) fw_fault();
  kinema_event ev[PROBE_EVENTS];
  for (;;) {
    kinema_imu_sample s;
    s.t_us = probe_sample.t_us;
    for (int a = 0; a < 3; ++a) {
      s.accel_mps2[a] = probe_sample.accel_mps2[a];
      s.gyro_rps[a] = probe_sample.gyro_rps[a];
      s.mag_ut[a] = probe_sample.mag_ut[a];
    }
    s.has_gyro = probe_sample.has_gyro;
    s.has_mag = probe_sample.has_mag;
    kinema_push_imu(k, &s);
    kinema_push_baro(k, s.t_us, probe_pressure_hpa);
    const size_t n = kinema_poll(k, ev, PROBE_EVENTS);
    kinema_state st;
    kinema_get_state(k, &st);
    probe_sink = (uint32_t)n + (n > 0 ? ev[0].cls : 0u) + st.step_count;
    if (probe_sink == 0xFFFFFFFFu) kinema_reset(k);
  }
}
