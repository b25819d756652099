/* Runs an exported model (prefix rtm, header rtm.h) over the cases of
 * cases.h (written by the test) and prints every result's bits in hex, one
 * line per case: f32 f64 in_range_f32 in_range_f64 [step_f32 step_f64].
 * The same source runs on the host and on the Cortex-M4 (QEMU): the test
 * compares the two outputs, and both with the C++ twins. */
#include <stdint.h>

#include "cases.h"
#include "rtm.h"

void harness_write(const char *s);

#ifdef RTM_THERMOMETER_SENSOR
#define COMP32 rtm_compensate_sensor_f32
#define COMP64 rtm_compensate_sensor_f64
#define INR32 rtm_in_range_sensor_f32
#define INR64 rtm_in_range_sensor_f64
#define STEP32 rtm_compensate_sensor_step_f32
#define STEP64 rtm_compensate_sensor_step_f64
#else
#define COMP32 rtm_compensate_f32
#define COMP64 rtm_compensate_f64
#define INR32 rtm_in_range_f32
#define INR64 rtm_in_range_f64
#define STEP32 rtm_compensate_step_f32
#define STEP64 rtm_compensate_step_f64
#endif

static char *hex(char *p, uint64_t v, int digits)
{
    int i;
    for (i = digits - 1; i >= 0; --i) *p++ = "0123456789abcdef"[(unsigned)(v >> (4 * i)) & 0xFu];
    return p;
}

static uint32_t bits32(float f)
{
    union { float f; uint32_t u; } x;
    x.f = f;
    return x.u;
}

static uint64_t bits64(double d)
{
    union { double d; uint64_t u; } x;
    x.d = d;
    return x.u;
}

int main(void)
{
    char line[128];
    int i;
#ifdef RTM_HAS_RATE_TERM
    rtm_state_f32 s32;
    rtm_state_f64 s64;
    rtm_state_init_f32(&s32, CASE_DT_S_F32);
    rtm_state_init_f64(&s64, CASE_DT_S);
#endif
    for (i = 0; i < N_CASES; ++i) {
        char *p = line;
        p = hex(p, bits32(COMP32(case_in32[i], case_rate[i])), 8);
        *p++ = ' ';
        p = hex(p, bits64(COMP64(case_in64[i], (double)case_rate[i])), 16);
        *p++ = ' ';
        *p++ = (char)('0' + INR32(case_in32[i]));
        *p++ = ' ';
        *p++ = (char)('0' + INR64(case_in64[i]));
#ifdef RTM_HAS_RATE_TERM
        *p++ = ' ';
        p = hex(p, bits32(STEP32(&s32, case_in32[i], case_rate[i])), 8);
        *p++ = ' ';
        p = hex(p, bits64(STEP64(&s64, case_in64[i], (double)case_rate[i])), 16);
#endif
        *p++ = '\n';
        *p = 0;
        harness_write(line);
    }
    harness_write("done\n");
    return 0;
}
