/* kinema firmware — minimal Cortex-M4F start-up for the MPS2 AN386 board
 * (QEMU `-M mps2-an386`): vector table, .data/.bss set-up, FPU on, C++
 * static constructors, stack painting for the high-water mark, then main().
 * Symbols come from mps2_an386.ld. */
#include <stddef.h>
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack, _sstack;
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);
int main(void);
void fw_fault(void);

/* Stack painting: every word below the live stack gets this pattern; the
 * lowest overwritten word is the high-water mark (platform.h fw_stack_used). */
#define FW_STACK_PAINT 0xA5A5A5A5u
/* Bytes left unpainted below the reset handler's own frame. */
#define FW_PAINT_MARGIN 64u

/* Coprocessor Access Control Register: CP10 and CP11 full access = the FPU. */
#define SCB_CPACR (*(volatile uint32_t*)0xE000ED88u)
#define CPACR_FPU_FULL_ACCESS (0xFu << 20)

void Reset_Handler(void) {
  SCB_CPACR |= CPACR_FPU_FULL_ACCESS;
  __asm__ volatile("dsb\n isb" ::: "memory");
  for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0u;
  uint32_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = &_sstack; (uint32_t)p < sp - FW_PAINT_MARGIN; ++p) *p = FW_STACK_PAINT;
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();
  main();
  for (;;) {
  }
}

size_t fw_stack_used(void) {
  const uint32_t* p = &_sstack;
  while (p < &_estack && *p == FW_STACK_PAINT) ++p;
  return (size_t)((const char*)&_estack - (const char*)p);
}

static void Default_Handler(void) { fw_fault(); }

/* The vector table: the initial stack pointer, then Cortex-M4 exceptions
 * 1..15 and the AN386's 32 external interrupts (none used). A struct, so that
 * the stack pointer stays an object pointer (ISO C has no object-to-function
 * pointer conversion). */
#define FW_HANDLERS 47
typedef struct fw_vector_table {
  const void* initial_sp;
  void (*handlers[FW_HANDLERS])(void);
} fw_vector_table;

__attribute__((section(".isr_vector"), used)) const fw_vector_table fw_vectors = {
    &_estack,
    {
        Reset_Handler,
        Default_Handler, /* NMI */
        Default_Handler, /* HardFault */
        Default_Handler, /* MemManage */
        Default_Handler, /* BusFault */
        Default_Handler, /* UsageFault */
        0, 0, 0, 0,
        Default_Handler, /* SVCall */
        Default_Handler, /* DebugMon */
        0,
        Default_Handler, /* PendSV */
        Default_Handler, /* SysTick */
    },
};
