/* Instructions per sample of rtm_compensate_f32 on the Cortex-M4 under QEMU
 * with -icount shift=0 (one instruction per ns of virtual time): SysTick on
 * the 25 MHz processor clock then advances one tick per 40 instructions.
 * Prints the SysTick ticks of N calls and of the same loop without the call. */
#include <stdint.h>

#include "rtm.h"

void harness_write(const char *s);

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define N 200000

static volatile float in_u = 0.75f, in_rate = 1500.0f, sink;

static char *dec(char *p, uint32_t v)
{
    char tmp[12];
    int n = 0;
    do tmp[n++] = (char)('0' + v % 10u); while ((v /= 10u) != 0);
    while (n) *p++ = tmp[--n];
    return p;
}

static uint32_t ticks(int with_call)
{
    uint32_t t0, t1;
    int i;
    SYST_CSR = 0;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5; /* enable, processor clock */
    t0 = SYST_CVR;
    if (with_call)
        for (i = 0; i < N; ++i) sink = RTM_F32(in_u, in_rate);
    else
        for (i = 0; i < N; ++i) sink = in_rate;
    t1 = SYST_CVR;
    return (t0 - t1) & 0xFFFFFFu; /* counts down */
}

int main(void)
{
    char line[96], *p = line;
    const uint32_t with = ticks(1), without = ticks(0);
    const char *a = "calls ", *b = " ticks_with_call ", *c = " ticks_without_call ";
    while (*a) *p++ = *a++;
    p = dec(p, N);
    while (*b) *p++ = *b++;
    p = dec(p, with);
    while (*c) *p++ = *c++;
    p = dec(p, without);
    *p++ = '\n';
    *p = 0;
    harness_write(line);
    return 0;
}
