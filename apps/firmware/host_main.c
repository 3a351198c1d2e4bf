/* kinema firmware — the replay's host twin: same replay.c, same recording,
 * same C API, built for the host; output on stdout. */
#include <stdio.h>

#include "apps/firmware/platform.h"

int fw_replay(void);

const char fw_tick_unit[] = "none";

void fw_write(const char* text) { fputs(text, stdout); }
uint32_t fw_ticks_now(void) { return 0; }
uint32_t fw_ticks_since(uint32_t start) {
  (void)start;
  return 0;
}
size_t fw_stack_used(void) { return 0; }
uint32_t fw_calibrate(uint32_t* insns) {
  *insns = 0;
  return 0;
}

int main(void) { return fw_replay(); }
