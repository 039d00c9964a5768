/* Processor-in-the-loop firmware for QEMU's mps2-an386 (Cortex-M4F): one request a line from the host on
 * semihosting stdin, one reply a line on stdout (flapsym/simulator/processor_in_loop.py is the host).
 *
 *   start-up:  ready <vehicle> <stack bytes painted> <name>:<inputs>:<outputs> ...   (echo: *:*)
 *   request:   <name> <repeat> <input>...        each float as the 8 hex digits of its bits
 *   reply:     ok <status> <ticks> <stack bytes> <output>...
 *              error <reason>                    (nothing was called)
 *   request:   quit <code>   ->   reply: bye <code>, then exit(code), which is QEMU's exit code
 *
 * Floats travel as their bits, never as decimal, so both directions are exact. The call runs `repeat`
 * times between two readings of CMSDK timer 0 (25 MHz; under -icount shift=S one instruction takes 2^S
 * ns), and the stack below the caller is painted before and scanned after, so the reply carries the
 * ticks of all the calls and the deepest stack any of them used. Outputs start as PIL_UNTOUCHED: a call
 * failing with a negative status must leave them so. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "processor_in_loop.h"

#ifndef FLAPSYM_SINGLE_PRECISION
#error "the processor-in-the-loop protocol carries floats: build with FLAPSYM_SINGLE_PRECISION"
#endif
typedef char pil_real_is_32_bits[sizeof(flapsym_real) == sizeof(uint32_t) ? 1 : -1];

#define PIL_UNTOUCHED 0x7fa5a5a5u  /* a signalling NaN no arithmetic produces */
#define PIL_LINE 1024
#define PIL_STACK_PAINT 16384u     /* bytes of stack painted below the caller */
#define PIL_STACK_PATTERN 0xc5a3e10fu

/* CMSDK APB timer 0: a 32-bit down-counter at the 25 MHz peripheral clock (SysTick has 24 bits only) */
#define TIMER0_CTRL (*(volatile uint32_t *)0x40000000u)
#define TIMER0_VALUE (*(volatile uint32_t *)0x40000004u)
#define TIMER0_RELOAD (*(volatile uint32_t *)0x40000008u)
#define TIMER0_INT (*(volatile uint32_t *)0x4000000cu) /* reads: wrapped through 0; write 1: clear */

static int nop(const flapsym_real *in, flapsym_real *out)
{
    (void)in;
    (void)out;
    return 0;
}

/* the echo's outputs are its inputs: the host sees the bits the firmware parsed */
static int echo_count;

static int echo(const flapsym_real *in, flapsym_real *out)
{
    memcpy(out, in, (size_t)echo_count * sizeof in[0]);
    return 0;
}

/* in[0] = n: n turns of a two-instruction loop (subs, bne), the instruction counter's known workload */
static int spin(const flapsym_real *in, flapsym_real *out)
{
    uint32_t n = (uint32_t)in[0];
    (void)out;
    if (n > 0u) {
        __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    }
    return 0;
}

static const pil_command builtin[] = {
    {"nop", 0, 0, nop},
    {"echo", -1, -1, echo},
    {"spin", 1, 0, spin},
};

static const pil_command *find(const char *name)
{
    int i;
    for (i = 0; i < (int)(sizeof builtin / sizeof builtin[0]); ++i) {
        if (strcmp(builtin[i].name, name) == 0) {
            return &builtin[i];
        }
    }
    for (i = 0; i < pil_command_count; ++i) {
        if (strcmp(pil_commands[i].name, name) == 0) {
            return &pil_commands[i];
        }
    }
    return NULL;
}

/* exactly 8 hex digits -> the float with those bits; returns 0 on anything else */
static int parse_bits(const char *s, flapsym_real *x)
{
    uint32_t bits = 0u;
    int i;
    for (i = 0; i < 8; ++i) {
        char c = s[i];
        uint32_t d;
        if (c >= '0' && c <= '9') {
            d = (uint32_t)(c - '0');
        } else if (c >= 'a' && c <= 'f') {
            d = (uint32_t)(c - 'a' + 10);
        } else {
            return 0;
        }
        bits = (bits << 4) | d;
    }
    if (s[8] != '\0') {
        return 0;
    }
    memcpy(x, &bits, sizeof bits);
    return 1;
}

static int parse_count(const char *s, unsigned long max, unsigned long *n)
{
    char *end = NULL;
    if (s == NULL || *s < '0' || *s > '9') {
        return 0;
    }
    *n = strtoul(s, &end, 10);
    return *end == '\0' && *n <= max;
}

static uint32_t stack_pointer(void)
{
    uint32_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

typedef struct {
    int status;
    uint32_t ticks;  /* 0xffffffff: the timer wrapped, the call took 2^32 ticks or more */
    uint32_t stack;  /* deepest stack use below this frame, bytes; PIL_STACK_PAINT: all of the paint */
} measured;

/* Runs the call `repeat` times between two timer readings, with the stack below painted. Not inlined:
 * the callee's frames start at this function's stack pointer. */
__attribute__((noinline)) static measured run(const pil_command *c, unsigned long repeat, const flapsym_real *in,
                                              flapsym_real *out)
{
    measured m;
    volatile uint32_t *top = (volatile uint32_t *)stack_pointer();
    volatile uint32_t *bottom = top - PIL_STACK_PAINT / 4u;
    volatile uint32_t *p;
    uint32_t start, end;
    unsigned long r;
    for (p = bottom; p < top; ++p) {
        *p = PIL_STACK_PATTERN;
    }
    TIMER0_INT = 1u;
    TIMER0_VALUE = 0xffffffffu;
    start = TIMER0_VALUE;
    m.status = 0;
    for (r = 0; r < repeat; ++r) {
        m.status = c->call(in, out);
    }
    end = TIMER0_VALUE;
    m.ticks = (TIMER0_INT & 1u) ? 0xffffffffu : start - end;
    for (p = bottom; p < top && *p == PIL_STACK_PATTERN; ++p) {
    }
    m.stack = (uint32_t)(top - p) * 4u;
    return m;
}

static void put_bits(char *at, flapsym_real x)
{
    static const char digits[] = "0123456789abcdef";
    uint32_t bits;
    int i;
    memcpy(&bits, &x, sizeof bits);
    at[0] = ' ';
    for (i = 0; i < 8; ++i) {
        at[8 - i] = digits[bits & 0xfu];
        bits >>= 4;
    }
}

static void reply_error(const char *what, const char *name)
{
    printf("error %s%s%s\n", what, name ? " " : "", name ? name : "");
}

/* one request line -> one reply line */
static void serve(char *line)
{
    static flapsym_real in[PIL_MAX_VALUES];
    static flapsym_real out[PIL_MAX_VALUES];
    static char reply[64 + 9 * PIL_MAX_VALUES];
    const char *name = strtok(line, " \r\n");
    const char *token;
    const pil_command *c;
    unsigned long repeat = 0, code = 0;
    int n = 0, outputs, i, len;
    uint32_t untouched = PIL_UNTOUCHED;
    measured m;
    if (name == NULL) {
        reply_error("empty request", NULL);
        return;
    }
    if (strcmp(name, "quit") == 0) {
        if (!parse_count(strtok(NULL, " \r\n"), 255ul, &code)) {
            reply_error("quit takes an exit code 0-255", NULL);
            return;
        }
        printf("bye %lu\n", code);
        fflush(stdout);
        exit((int)code);
    }
    c = find(name);
    if (c == NULL) {
        reply_error("unknown command", name);
        return;
    }
    if (!parse_count(strtok(NULL, " \r\n"), 100000000ul, &repeat) || repeat == 0ul) {
        reply_error("repeat count (1-100000000) missing or bad for", name);
        return;
    }
    while ((token = strtok(NULL, " \r\n")) != NULL) {
        if (n == PIL_MAX_VALUES) {
            reply_error("too many inputs for", name);
            return;
        }
        if (!parse_bits(token, &in[n])) {
            reply_error("input not 8 lower-case hex digits for", name);
            return;
        }
        ++n;
    }
    if (c->inputs >= 0 && n != c->inputs) {
        printf("error %s takes %d inputs, got %d\n", name, c->inputs, n);
        return;
    }
    echo_count = n;
    outputs = c->outputs >= 0 ? c->outputs : n;
    for (i = 0; i < outputs; ++i) {
        memcpy(&out[i], &untouched, sizeof untouched);
    }
    m = run(c, repeat, in, out);
    len = snprintf(reply, sizeof reply, "ok %d %lu %lu", m.status, (unsigned long)m.ticks, (unsigned long)m.stack);
    for (i = 0; i < outputs; ++i) {
        put_bits(&reply[len], out[i]);
        len += 9;
    }
    reply[len] = '\0';
    puts(reply);
}

int main(void)
{
    static char line[PIL_LINE];
    int i;
    TIMER0_RELOAD = 0xffffffffu;
    TIMER0_CTRL = 1u;
    printf("ready %s %lu", pil_vehicle, (unsigned long)PIL_STACK_PAINT);
    for (i = 0; i < (int)(sizeof builtin / sizeof builtin[0]); ++i) {
        if (builtin[i].inputs < 0) {
            printf(" %s:*:*", builtin[i].name);
        } else {
            printf(" %s:%d:%d", builtin[i].name, builtin[i].inputs, builtin[i].outputs);
        }
    }
    for (i = 0; i < pil_command_count; ++i) {
        printf(" %s:%d:%d", pil_commands[i].name, pil_commands[i].inputs, pil_commands[i].outputs);
    }
    printf("\n");
    fflush(stdout);
    while (fgets(line, sizeof line, stdin) != NULL) {
        if (strchr(line, '\n') == NULL && !feof(stdin)) {
            int ch;
            while ((ch = getchar()) != '\n' && ch != EOF) {
            }
            reply_error("line too long", NULL);
        } else {
            serve(line);
        }
        fflush(stdout);
    }
    return 2; /* stdin closed without quit */
}
