/* Start-up for QEMU's mps2-an386 (Cortex-M4F): a vector table whose reset handler turns the FPU on and
 * hands over to newlib's _start (rdimon.specs: semihosting for printf and exit). */
#include <stdint.h>

extern void _start(void);
extern uint32_t __stack_top;

void flapsym_reset(void);
void flapsym_fault(void);

/* Initial stack pointer, reset, and the exception entries up to SysTick. */
__attribute__((section(".isr_vector"), used)) static const uint32_t vectors[16] = {
    (uint32_t)&__stack_top, (uint32_t)flapsym_reset, (uint32_t)flapsym_fault, (uint32_t)flapsym_fault,
    (uint32_t)flapsym_fault, (uint32_t)flapsym_fault, (uint32_t)flapsym_fault, 0, 0, 0, 0,
    (uint32_t)flapsym_fault, (uint32_t)flapsym_fault, 0, (uint32_t)flapsym_fault, (uint32_t)flapsym_fault,
};

void flapsym_reset(void)
{
    /* CPACR (0xE000ED88): full access to CP10 and CP11, the single-precision FPU */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb");
    _start();
    for (;;) {
    }
}

/* A fault stops the program; QEMU's timeout in the test reports it. */
void flapsym_fault(void)
{
    for (;;) {
    }
}
