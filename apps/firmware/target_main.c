/* kinema firmware — the Cortex-M4F side of platform.h: output and exit by
 * ARM semihosting (QEMU -semihosting-config enable=on), time by SysTick. */
#include <stddef.h>
#include <stdint.h>

#include "apps/firmware/platform.h"

int fw_replay(void);
void fw_fault(void);

/* Semihosting operations (ARM "Semihosting for AArch32 and AArch64", v3). */
#define SYS_WRITE0 0x04
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026

static int semihost(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static void fw_exit(int code) {
  const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
  semihost(SYS_EXIT_EXTENDED, block);
  for (;;) {
  }
}

void fw_write(const char* text) { semihost(SYS_WRITE0, text); }

void fw_fault(void) {
  fw_write("FAIL fault\n");
  fw_exit(3);
}

/* SysTick on the processor clock, free-running over its 24 bits. Under QEMU
 * with -icount shift=0 one instruction takes 1 ns and the AN386's 25 MHz
 * clock ticks every 40 ns: a tick is 40 instructions (QEMU is not cycle
 * accurate; on silicon a tick is a cycle at the core clock). */
#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define SYST_ENABLE_PROCESSOR_CLOCK 0x5u
#define SYST_MAX 0x00FFFFFFu

const char fw_tick_unit[] = "systick";

uint32_t fw_ticks_now(void) { return SYST_CVR; }
uint32_t fw_ticks_since(uint32_t start) { return (start - SYST_CVR) & SYST_MAX; }

/* Calibration: a loop of known length (2 instructions per turn) timed with
 * the same ticks, so that the report can turn ticks into instructions. */
#define FW_CALIB_TURNS 100000u
#define FW_CALIB_INSNS_PER_TURN 2u

uint32_t fw_calibrate(uint32_t* insns) {
  uint32_t n = FW_CALIB_TURNS;
  const uint32_t start = fw_ticks_now();
  __asm__ volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n) : : "cc");
  *insns = FW_CALIB_TURNS * FW_CALIB_INSNS_PER_TURN;
  return fw_ticks_since(start);
}

int main(void) {
  SYST_RVR = SYST_MAX;
  SYST_CVR = 0u;
  SYST_CSR = SYST_ENABLE_PROCESSOR_CLOCK;
  fw_exit(fw_replay());
  return 0;
}
