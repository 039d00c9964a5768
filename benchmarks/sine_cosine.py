"""What a call of sine and cosine costs here, by library: glibc's libm (what the generated C and every peer
call) against SLEEF, the well-kept portable alternative (Debian `libsleef-dev`; reported as skipped
when it is not installed), at the arguments the C benchmark's schenato2003 functions take.

Why: `sin` and `cos` are most of the time of several headline functions in every generator's code
(BENCHMARKS.md, "What the C library's sine and cosine leave"), so a faster function from a library would
move the targets that ours and the peers' code share. Arguments: A_0 (1 + kappa) and A_0 gamma with
A_0 in [0.3, 1.5] and |kappa|, |gamma| <= 0.3 (benchmarks/c_backend.py's schenato2003 points), 4096 of them,
each call's results summed (so none is dropped); the timers alternate, best of 300 rounds on the
thread's CPU-time clock. Each SLEEF function's largest error against glibc's long-double sinl/cosl is
printed in units of the last place of the double result.

    python benchmarks/sine_cosine.py
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SLEEF_HEADER = "sleef.h"
SLEEF = (("SLEEF sincos, 1.0-ulp", "sleef_u10", "Sleef_sincos_u10"),
         ("SLEEF sincos, 3.5-ulp", "sleef_u35", "Sleef_sincos_u35"))

PROGRAM = r"""
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <time.h>
%(include)s
#define N 4096
static double xs[N];
static volatile double sink;
static double now(void) { struct timespec t; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static unsigned long long state = 2003u;
static double uniform(double a, double b) { state = state * 6364136223846793005ull + 1442695040888963407ull;
    return a + (b - a) * (double)(state >> 11) / 9007199254740992.0; }
__attribute__((noinline)) static double glibc_sin(void) { double s = 0; int i; for (i = 0; i < N; ++i) s += sin(xs[i]); return s; }
__attribute__((noinline)) static double glibc_sincos(void) { double s = 0; int i; for (i = 0; i < N; ++i) { double a, b; sincos(xs[i], &a, &b); s += a + b; } return s; }
%(functions)s
static double ulps(long double got, long double exact) { double e = (double)exact; double ulp = nextafter(fabs(e), INFINITY) - fabs(e); return (double)fabsl(got - exact) / ulp; }
int main(void) {
    int i, k, j;
    double (*f[])(void) = {glibc_sin, glibc_sincos%(pointers)s};
    const char *names[] = {"glibc_sin", "glibc_sincos"%(names)s};
    const int n = (int)(sizeof f / sizeof f[0]);
    double best[8];
    for (i = 0; i < N; ++i) { double a0 = uniform(0.3, 1.5); xs[i] = (i & 1) ? a0 * (1.0 + uniform(-0.3, 0.3)) : a0 * uniform(-0.3, 0.3); }
    for (j = 0; j < n; ++j) best[j] = 1e30;
    for (k = 0; k < 300; ++k) for (j = 0; j < n; ++j) { double t0 = now(); sink = f[j](); t0 = now() - t0; if (t0 < best[j]) best[j] = t0; }
    for (j = 0; j < n; ++j) printf("time %%s %%.2f\n", names[j], best[j] / N * 1e9);
%(accuracy)s
    return 0;
}
"""


def sleef_include() -> Path | None:
    for d in (Path("/usr/include"), Path(f"/usr/include/{os.uname().machine}-linux-gnu")):
        if (d / SLEEF_HEADER).exists():
            return d
    return None


def source(with_sleef: bool) -> str:
    if not with_sleef:
        return PROGRAM % {"include": "", "functions": "", "pointers": "", "names": "", "accuracy": ""}
    functions = "\n".join(
        f"__attribute__((noinline)) static double {label}(void) {{ double s = 0; int i; for (i = 0; i < N; ++i) "
        f"{{ Sleef_double2 r = {fn}(xs[i]); s += r.x + r.y; }} return s; }}" for _, label, fn in SLEEF)
    accuracy = "\n".join(
        f'    {{ double worst = 0; for (i = 0; i < N; ++i) {{ Sleef_double2 r = {fn}(xs[i]); long double x = xs[i];'
        f' double e = ulps(r.x, sinl(x)), c = ulps(r.y, cosl(x)); if (e > worst) worst = e; if (c > worst) worst = c; }}'
        f' printf("ulps {label} %.2f\\n", worst); }}' for _, label, fn in SLEEF)
    return PROGRAM % {"include": "#include <sleef.h>", "functions": functions,
                      "pointers": "".join(f", {label}" for _, label, _ in SLEEF),
                      "names": "".join(f', "{label}"' for _, label, _ in SLEEF), "accuracy": accuracy}


def main() -> int:
    if shutil.which("gcc") is None:
        print("skipped: gcc not installed")
        return 0
    include = sleef_include()
    with tempfile.TemporaryDirectory(prefix="flapsym-trig-") as tmp:
        c, exe = Path(tmp) / "trig.c", Path(tmp) / "trig"
        c.write_text(source(include is not None))
        cmd = ["gcc", "-O2", "-std=c99", str(c), "-o", str(exe)]
        if include is not None:
            cmd[1:1] = ["-I", str(include)]
            cmd += ["-lsleef"]
        subprocess.run(cmd + ["-lm"], check=True)
        out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    times = {}
    errors = {}
    for line in out.splitlines():
        kind, label, value = line.split()
        (times if kind == "time" else errors)[label] = float(value)
    print(f"load average {os.getloadavg()[0]:.2f} (1 min) on {os.cpu_count()} cores; ns per call, best of 300 rounds")
    print(f"{'function':28} {'ns':>7} {'to glibc sincos':>16} {'max error, ulp':>15}")
    rows = [("glibc sin", "glibc_sin"), ("glibc sincos", "glibc_sincos")] + [(t, label) for t, label, _ in SLEEF]
    for title, label in rows:
        if label not in times:
            print(f"{title:28} skipped: libsleef-dev not installed")
            continue
        err = f"{errors[label]:15.2f}" if label in errors else f"{'(libm)':>15}"
        print(f"{title:28} {times[label]:7.2f} {times[label] / times['glibc_sincos']:16.2f} {err}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
