"""What a sine and cosine cost here, by implementation: glibc's libm (what the generated C and every peer
call), SLEEF, the well-kept portable alternative (Debian `libsleef-dev`; reported as skipped when it is
not installed), and an in-line sine and cosine written for benchmarks/c_analysis.py's `inline_trig`
variant (INLINE_TRIG below; the generator does not print it), at the arguments the C benchmark's
schenato2003 functions take.

Why: `sin` and `cos` are most of the time of several headline functions in every generator's code
(BENCHMARKS.md, "What the C library's sine and cosine leave"), so a faster one would move the targets
that ours and the peers' code share. Arguments: A_0 (1 + kappa) and A_0 gamma with A_0 in [0.3, 1.5] and
|kappa|, |gamma| <= 0.3 (benchmarks/c_backend.py's schenato2003 points), 4096 of them, each call's results
summed (so none is dropped); the timers alternate, best of 300 rounds on the thread's CPU-time clock.
Each one's largest error against glibc's long-double sinl and cosl, in units of the last place of the
double result: at those arguments, over 10^6 uniform in [-4, 4] and over 10^5 uniform in |x| < 2^19.

The module also holds the two textual variants of a generated source that concern sine and cosine,
for c_analysis.py and folded.py: `without_trig` and `inline_trig`.

    python benchmarks/sine_cosine.py
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

# An in-line sine and cosine (not in the generated C): x = k pi/2 + r with pi/2 split in three parts (the
# first two of 33 bits, so k times each is exact for |k| < 2^20), r then within pi/4 up to rounding; sin
# and cos of r by Taylor polynomials (the first term left out is below 1e-19 of the result), chosen and
# signed by the quadrant, cos(x) being sin's quadrant plus one; glibc's call for |x| >= 2^19. By
# branches: computing both polynomials and selecting by multiplication measured slower still (176
# against 110 ns for schenato2003's averaged wrench).
INLINE_TRIG = r"""
static double flapsym_trig_sin_r(double r)
{
    const double z = r*r;
    return r + ((r*z)*(-1.0/6.0 + z*(1.0/120.0 + z*(-1.0/5040.0 + z*(1.0/362880.0 + z*(-1.0/39916800.0
        + z*(1.0/6227020800.0 + z*(-1.0/1307674368000.0 + z*(1.0/355687428096000.0)))))))));
}
static double flapsym_trig_cos_r(double r)
{
    const double z = r*r;
    return 1.0 - (0.5*z) + ((z*z)*(1.0/24.0 + z*(-1.0/720.0 + z*(1.0/40320.0 + z*(-1.0/3628800.0
        + z*(1.0/479001600.0 + z*(-1.0/87178291200.0 + z*(1.0/20922789888000.0
        + z*(-1.0/6402373705728000.0)))))))));
}
/* sin(x + shift pi/2) for shift 0 (sine) or 1 (cosine) */
static double flapsym_trig(double x, long shift)
{
    const double shifter = 6755399441055744.0; /* 1.5 2^52: adding it rounds to an integer */
    double k, r, v;
    long q;
    if (!(fabs(x) < 524288.0)) {
        return (shift == 0) ? sin(x) : cos(x);
    }
    k = ((x*0x1.45f306dc9c883p-1) + shifter) - shifter;
    r = ((x - (k*0x1.921fb54400000p+0)) - (k*0x1.0b4611a600000p-34)) - (k*0x1.3198a2e037073p-69);
    q = (long)k + shift;
    v = ((q & 1) != 0) ? flapsym_trig_cos_r(r) : flapsym_trig_sin_r(r);
    return ((q & 2) != 0) ? -v : v;
}
static double flapsym_inline_sin(double x) { return flapsym_trig(x, 0); }
static double flapsym_inline_cos(double x) { return flapsym_trig(x, 1); }
"""


def without_trig(src: str) -> str:
    """Every FLAPSYM_SIN(x) and FLAPSYM_COS(x) of a generated source made x: the same data flow without
    the C library's sine and cosine."""
    if "FLAPSYM_SIN(" not in src:
        raise ValueError("no sin call found")
    return src.replace("FLAPSYM_SIN(", "(").replace("FLAPSYM_COS(", "(")


def inline_trig(src: str) -> str:
    """Every FLAPSYM_SIN and FLAPSYM_COS call of a generated source made an INLINE_TRIG one (double builds
    only), the functions after its last #include."""
    at = list(re.finditer(r"^#include [^\n]*\n", src, re.M))[-1].end()
    return (src[:at] + INLINE_TRIG + src[at:]).replace("FLAPSYM_SIN(", "flapsym_inline_sin(").replace(
        "FLAPSYM_COS(", "flapsym_inline_cos(")


SLEEF_HEADER = "sleef.h"
# (title, label, body setting *s and *c from x, whether its cosine counts for the error)
GLIBC = (("glibc sin", "glibc_sin", "*s = sin(x); *c = 0.0;", False),
         ("glibc sincos", "glibc_sincos", "sincos(x, s, c);", True),
         ("in line (INLINE_TRIG)", "in_line", "*s = flapsym_inline_sin(x); *c = flapsym_inline_cos(x);", True))
SLEEF = (("SLEEF sincos, 1.0-ulp", "sleef_u10", "Sleef_double2 r = Sleef_sincos_u10(x); *s = r.x; *c = r.y;", True),
         ("SLEEF sincos, 3.5-ulp", "sleef_u35", "Sleef_double2 r = Sleef_sincos_u35(x); *s = r.x; *c = r.y;", True))
SETS = ("args", "4", "2^19")  # the error's argument sets, as printed

PROGRAM = r"""
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <time.h>
%(include)s
%(inline)s
#define N 4096
typedef void (*sincos_fn)(double x, double *s, double *c);
static double xs[N];
static volatile double sink;
static double now(void) { struct timespec t; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static unsigned long long state = 2003u;
static double uniform(double a, double b) { state = state * 6364136223846793005ull + 1442695040888963407ull;
    return a + (b - a) * (double)(state >> 11) / 9007199254740992.0; }
static double ulps(double got, long double exact) { double e = (double)exact; double u = nextafter(fabs(e), INFINITY) - fabs(e); return (double)fabsl(got - exact) / u; }
%(functions)s
static const sincos_fn fns[] = {%(pointers)s};
static const char *const names[] = {%(names)s};
static const int with_cos[] = {%(with_cos)s};
__attribute__((noinline)) static double timed(sincos_fn f) { double s = 0; int i; for (i = 0; i < N; ++i) { double a, b; f(xs[i], &a, &b); s += a + b; } return s; }
static double worst(sincos_fn f, int cosine, int set) {
    double w = 0; int i; const int n = (set == 0) ? N : (set == 1) ? 1000000 : 100000;
    for (i = 0; i < n; ++i) { double x = (set == 0) ? xs[i] : (set == 1) ? uniform(-4.0, 4.0) : uniform(-524287.0, 524287.0), a, b, e;
        f(x, &a, &b); e = ulps(a, sinl((long double)x)); if (e > w) w = e;
        if (cosine) { e = ulps(b, cosl((long double)x)); if (e > w) w = e; } }
    return w; }
int main(void) {
    const int n = (int)(sizeof fns / sizeof fns[0]);
    double best[8];
    int i, k, j, set;
    for (i = 0; i < N; ++i) { double a0 = uniform(0.3, 1.5); xs[i] = (i & 1) ? a0 * (1.0 + uniform(-0.3, 0.3)) : a0 * uniform(-0.3, 0.3); }
    for (j = 0; j < n; ++j) best[j] = 1e30;
    for (k = 0; k < 300; ++k) for (j = 0; j < n; ++j) { double t0 = now(); sink = timed(fns[j]); t0 = now() - t0; if (t0 < best[j]) best[j] = t0; }
    for (j = 0; j < n; ++j) printf("time %%s %%.2f\n", names[j], best[j] / N * 1e9);
    for (j = 0; j < n; ++j) for (set = 0; set < 3; ++set) printf("ulps%%d %%s %%.2f\n", set, names[j], worst(fns[j], with_cos[j], set));
    return 0;
}
"""


def source(implementations) -> str:
    functions = "\n".join(f"static void {label}(double x, double *s, double *c) {{ {body} }}"
                          for _, label, body, _ in implementations)
    sleef = any(label.startswith("sleef") for _, label, _, _ in implementations)
    return PROGRAM % {"include": "#include <sleef.h>" if sleef else "", "inline": INLINE_TRIG,
                      "functions": functions, "pointers": ", ".join(label for _, label, _, _ in implementations),
                      "names": ", ".join(f'"{label}"' for _, label, _, _ in implementations),
                      "with_cos": ", ".join("1" if cos else "0" for *_, cos in implementations)}


def sleef_include() -> Path | None:
    for d in (Path("/usr/include"), Path(f"/usr/include/{os.uname().machine}-linux-gnu")):
        if (d / SLEEF_HEADER).exists():
            return d
    return None


def main() -> int:
    if shutil.which("gcc") is None:
        print("skipped: gcc not installed")
        return 0
    include = sleef_include()
    implementations = GLIBC + (SLEEF if include is not None else ())
    with tempfile.TemporaryDirectory(prefix="flapsym-trig-") as tmp:
        c, exe = Path(tmp) / "trig.c", Path(tmp) / "trig"
        c.write_text(source(implementations))
        cmd = ["gcc", "-O2", "-std=c99", str(c), "-o", str(exe)]
        if include is not None:
            cmd[1:1] = ["-I", str(include)]
            cmd += ["-lsleef"]
        subprocess.run(cmd + ["-lm"], check=True)
        out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    times, errors = {}, {}
    for line in out.splitlines():
        kind, label, value = line.split()
        if kind == "time":
            times[label] = float(value)
        else:
            errors[label, SETS[int(kind.removeprefix("ulps"))]] = float(value)
    print(f"load average {os.getloadavg()[0]:.2f} (1 min) on {os.cpu_count()} cores; ns per call, best of 300 "
          "rounds; largest error in ulp at the arguments, for |x| <= 4 and for |x| < 2^19")
    print(f"{'function':28} {'ns':>7} {'to glibc sincos':>16} {'args':>7} {'|x|<=4':>7} {'|x|<2^19':>9}")
    for title, label, _, cosine in GLIBC + SLEEF:
        if label not in times:
            print(f"{title:28} skipped: libsleef-dev not installed")
            continue
        errs = " ".join(f"{errors[label, s]:{w}.2f}" for s, w in zip(SETS, (7, 7, 9)))
        print(f"{title:28} {times[label]:7.2f} {times[label] / times['glibc_sincos']:16.2f} {errs}"
              + ("" if cosine else "  (sine only)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
