/* The generated hover controllers' refusals and limits, checked in C: each bad call returns its status
 * and leaves the controller's memory and the outputs byte for byte as they were. Built with both
 * vehicles' controllers, in either precision, under ASan and UBSan by test_c_hover.py; prints one line
 * per failed check and exits 1 if any failed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flapsym/mfi_hover.h"
#include "flapsym/robofly_hover.h"

static int failures = 0;

static void expect(const char *what, int got, int want)
{
    if (got != want) {
        printf("FAIL %s: status %d, expected %d\n", what, got, want);
        failures++;
    }
}

static void same(const char *what, const void *a, const void *b, size_t n)
{
    if (memcmp(a, b, n) != 0) {
        printf("FAIL %s: written although refused\n", what);
        failures++;
    }
}

#define NAN_REAL ((flapsym_real)NAN)
#define INF_REAL ((flapsym_real)INFINITY)

/* The battery for one vehicle: P is its prefix (flapsym_<vehicle>_hover), N its number of inputs, Q its
 * hover quaternion. */
#define CHECKS(P, N, QW, QX, QY, QZ)                                                                     \
    do {                                                                                                 \
        P c;                                                                                             \
        P saved;                                                                                         \
        flapsym_real x[13] = {0, 0, 0, 0, 0, 0, QW, QX, QY, QZ, 0, 0, 0};                                \
        flapsym_real bad[13];                                                                            \
        flapsym_real u[N];                                                                               \
        flapsym_real u_saved[N];                                                                         \
        flapsym_real t;                                                                                  \
        int k;                                                                                           \
        int status;                                                                                      \
        memset(&c, 0, sizeof c);                                                                         \
        expect(#P " init(NULL)", P##_init(NULL), FLAPSYM_ERR_NULL);                                      \
        expect(#P " sample before init", P##_sample(&c, 0, x), FLAPSYM_ERR_TAG);                         \
        expect(#P " update before init", P##_update(&c, 0, u), FLAPSYM_ERR_TAG);                         \
        expect(#P " next_start before init", P##_next_start(&c, &t), FLAPSYM_ERR_TAG);                   \
        expect(#P " init", P##_init(&c), FLAPSYM_OK);                                                    \
        expect(#P " origins before the first update", P##_origins(&c, u), FLAPSYM_ERR_NO_SAMPLE);        \
        for (k = 0; k < N; ++k) {                                                                        \
            u[k] = (flapsym_real)12345;                                                                  \
        }                                                                                                \
        memcpy(u_saved, u, sizeof u);                                                                    \
        memcpy(&saved, &c, sizeof c);                                                                    \
        expect(#P " update before any sample", P##_update(&c, 0, u), FLAPSYM_ERR_NO_SAMPLE);             \
        expect(#P " next_start before any sample", P##_next_start(&c, &t), FLAPSYM_ERR_NO_SAMPLE);       \
        expect(#P " sample(NULL x)", P##_sample(&c, 0, NULL), FLAPSYM_ERR_NULL);                         \
        expect(#P " sample(NULL c)", P##_sample(NULL, 0, x), FLAPSYM_ERR_NULL);                          \
        expect(#P " update(NULL u)", P##_update(&c, 0, NULL), FLAPSYM_ERR_NULL);                         \
        expect(#P " next_start(NULL t)", P##_next_start(&c, NULL), FLAPSYM_ERR_NULL);                    \
        for (k = 0; k < 13; ++k) {                                                                       \
            memcpy(bad, x, sizeof x);                                                                    \
            bad[k] = (k % 2 == 0) ? NAN_REAL : -INF_REAL;                                                \
            expect(#P " sample with a NaN or infinite x[k]", P##_sample(&c, 0, bad), FLAPSYM_ERR_NONFINITE); \
        }                                                                                                \
        expect(#P " sample at t = inf", P##_sample(&c, INF_REAL, x), FLAPSYM_ERR_NONFINITE);            \
        memcpy(bad, x, sizeof x);                                                                        \
        bad[6] = bad[7] = bad[8] = bad[9] = 0;                                                           \
        expect(#P " sample with q = 0", P##_sample(&c, 0, bad), FLAPSYM_ERR_DOMAIN);                    \
        same(#P " memory after refused calls", &c, &saved, sizeof c);                                    \
        same(#P " u after refused updates", u, u_saved, sizeof u);                                       \
        expect(#P " sample at 0", P##_sample(&c, 0, x), FLAPSYM_OK);                                     \
        memcpy(&saved, &c, sizeof c);                                                                    \
        expect(#P " sample going back in time", P##_sample(&c, (flapsym_real)-1e-3, x), FLAPSYM_ERR_TIME); \
        expect(#P " update before the last sample", P##_update(&c, (flapsym_real)-1e-3, u), FLAPSYM_ERR_TIME); \
        expect(#P " update at t = NaN", P##_update(&c, NAN_REAL, u), FLAPSYM_ERR_NONFINITE);           \
        same(#P " memory after refused calls (sampled)", &c, &saved, sizeof c);                          \
        same(#P " u after refused updates (sampled)", u, u_saved, sizeof u);                             \
        expect(#P " first update", P##_update(&c, 0, u), FLAPSYM_OK);                                    \
        expect(#P " next_start", P##_next_start(&c, &t), FLAPSYM_OK);                                   \
        expect(#P " origins(NULL)", P##_origins(&c, NULL), FLAPSYM_ERR_NULL);                            \
        if (!(t > 0)) {                                                                                  \
            printf("FAIL " #P " next start %g not after the first update\n", (double)t);                \
            failures++;                                                                                  \
        }                                                                                                \
        memcpy(&saved, &c, sizeof c);                                                                    \
        memcpy(u_saved, u, sizeof u);                                                                    \
        expect(#P " update mid-wingbeat", P##_update(&c, t / 2, u), FLAPSYM_ERR_NOT_DUE);               \
        expect(#P " sample before the last update", P##_sample(&c, (flapsym_real)-1e-6, x), FLAPSYM_ERR_TIME); \
        same(#P " memory after a refused update", &c, &saved, sizeof c);                                 \
        same(#P " u after a refused update", u, u_saved, sizeof u);                                      \
        /* a large position error: the inputs are limited, the integral held */                        \
        memcpy(bad, x, sizeof x);                                                                        \
        bad[0] = bad[1] = bad[2] = (flapsym_real)0.5;                                                    \
        expect(#P " sample far off", P##_sample(&c, t / 2, bad), FLAPSYM_OK);                            \
        expect(#P " sample far off, at the start", P##_sample(&c, t, bad), FLAPSYM_OK);                  \
        memcpy(&saved, &c, sizeof c);                                                                    \
        status = P##_update(&c, t, u);                                                                   \
        expect(#P " update far off is limited", status, FLAPSYM_LIMITED);                                \
        same(#P " the integral held while limited", c.integral, saved.integral, sizeof c.integral);      \
        for (k = 0; k < N; ++k) {                                                                        \
            if (!isfinite(u[k])) {                                                                       \
                printf("FAIL " #P " limited input %d not finite\n", k);                                 \
                failures++;                                                                              \
            }                                                                                            \
        }                                                                                                \
    } while (0)

int main(void)
{
    union {
        flapsym_robofly_hover robofly;
        flapsym_mfi_hover mfi;
    } other;
    flapsym_real level[13] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0};
    flapsym_real inputs[6];

    CHECKS(flapsym_robofly_hover, 5, (flapsym_real)0.70710678118654752, 0, (flapsym_real)-0.70710678118654752, 0);
    CHECKS(flapsym_mfi_hover, 6, 1, 0, 0, 0);
    /* one vehicle's memory passed to another's controller: refused by the tag */
    expect("mfi memory to robofly", flapsym_mfi_hover_init(&other.mfi), FLAPSYM_OK);
    expect("mfi memory to robofly's sample", flapsym_robofly_hover_sample(&other.robofly, 0, level), FLAPSYM_ERR_TAG);
    expect("mfi memory to robofly's update", flapsym_robofly_hover_update(&other.robofly, 0, inputs), FLAPSYM_ERR_TAG);
    expect("robofly memory to mfi", flapsym_robofly_hover_init(&other.robofly), FLAPSYM_OK);
    expect("robofly memory to mfi's sample", flapsym_mfi_hover_sample(&other.mfi, 0, level), FLAPSYM_ERR_TAG);
    if (failures == 0) {
        printf("all checks passed\n");
    }
    return failures == 0 ? 0 : 1;
}
