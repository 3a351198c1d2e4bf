/* kinema firmware — what the replay needs from the platform it runs on:
 * the Cortex-M4F image (semihosting, SysTick, painted stack) or its host twin
 * (stdio, no timing). */
#ifndef KINEMA_FW_PLATFORM_H
#define KINEMA_FW_PLATFORM_H

#include <stddef.h>
#include <stdint.h>

#include "apps/embedded/kinema.h"

/** Writes a NUL-terminated text to the console. */
void fw_write(const char* text);
/** A 24-bit down-counting tick counter and the ticks elapsed since `start`
 *  (valid below 2^24 ticks); the host twin returns 0. */
uint32_t fw_ticks_now(void);
uint32_t fw_ticks_since(uint32_t start);
/** Times a loop of known length: returns its ticks and sets *insns to its
 *  instruction count (both 0 on the host twin). */
uint32_t fw_calibrate(uint32_t* insns);
/** What one tick is, for the report ("cycles", "insns/40", "none"). */
extern const char fw_tick_unit[];
/** Deepest stack use so far, bytes (0 when unknown). */
size_t fw_stack_used(void);
/** The engine's storage: static, sized by the C++ type (storage.cpp). */
extern unsigned char kinema_fw_storage[];
extern const size_t kinema_fw_storage_size;
/* The activity model compiled into the image (NULL without activity). */
extern const kinema_activity_model* const kinema_fw_activity_model;

#endif
