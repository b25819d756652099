/* Bare-metal start-up for the Cortex-M4F of QEMU's mps2-an386: vector table,
 * reset handler that enables the FPU, and ARM semihosting (bkpt 0xAB) for
 * output and exit. No C library: the image is loaded by QEMU (-kernel), so
 * .data is already in place; .bss is zeroed here. */
#include <stdint.h>

extern uint32_t __bss_start__, __bss_end__, __stack_top__;
int main(void);
void harness_write(const char *s);
void Reset_Handler(void);
void Fault_Handler(void);

/* Semihosting call: operation in r0, parameter block in r1, result in r0
 * (ARM "Semihosting for AArch32 and AArch64", M-profile uses BKPT 0xAB). */
static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
#define ADP_Stopped_ApplicationExit 0x20026
#define ADP_Stopped_RunTimeErrorUnknown 0x20023

void harness_write(const char *s) { semihost(SYS_WRITE0, s); }

static void harness_exit(int status)
{
    semihost(SYS_EXIT, (const void *)(uintptr_t)(status == 0 ? ADP_Stopped_ApplicationExit
                                                               : ADP_Stopped_RunTimeErrorUnknown));
    for (;;) {
    }
}

void Fault_Handler(void)
{
    harness_write("fault\n");
    harness_exit(1);
}

void Reset_Handler(void)
{
    volatile uint32_t *p;
    /* CPACR (0xE000ED88): full access to CP10/CP11, the FPU, before any
     * floating-point instruction (ARMv7-M ARM B3.2.20). */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (p = &__bss_start__; p < &__bss_end__; ++p) *p = 0;
    harness_exit(main());
}

/* Initial stack pointer, reset, NMI, HardFault, MemManage, BusFault, UsageFault. */
__attribute__((section(".vectors"), used)) static const uintptr_t vectors[7] = {
    (uintptr_t)&__stack_top__,      (uintptr_t)Reset_Handler, (uintptr_t)Fault_Handler,
    (uintptr_t)Fault_Handler,       (uintptr_t)Fault_Handler, (uintptr_t)Fault_Handler,
    (uintptr_t)Fault_Handler};
