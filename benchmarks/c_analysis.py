"""Where the time of our generated C goes, against the peers: variants of our C source, each a small textual
change that the generator could make, timed beside ours and the peers by benchmarks/c_backend.py's
harness in one run per paper (no generator change; nothing written).

Arithmetic variant (every check removed, as `without_checks`, then):
- `phase_fmod`: the time within the wingbeat by fmod, as the generator printed it before and as the
  size-optimised build still does, instead of t - P floor(t/P) (flapsym_wrap);
- `no_trig`: every sin and cos call replaced by its argument: what the rest of the arithmetic costs,
  so that ours with no checks minus this is what the C library's sin and cos cost in our functions.
  Every peer calls the same sin and cos (count_operations), so this bounds what any of them could gain.
- `inline_trig`: every sin and cos call made an in-line evaluation (INLINE_TRIG: the argument reduced by
  pi/2 in three parts, Taylor polynomials of degree 17 and 18 on |r| <= pi/4, the C library's call kept
  for |x| >= 2^19): what an in-line sine and cosine would buy, an option the generator does not take.
  `python benchmarks/c_analysis.py --trig-accuracy` prints its largest error against long double.
Validation variants (ours validated, then):
- `no_range`: without the output finiteness test (FLAPSYM_ERR_RANGE);
- `no_null`: without the NULL tests.

    python benchmarks/c_analysis.py
"""
from __future__ import annotations

import random
import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import c_backend as cb  # noqa: E402

FLOOR = "    flapsym_real r = t - (period*FLAPSYM_FLOOR(quotient));\n"
FMOD = "    flapsym_real r = FLAPSYM_FMOD(t, period);\n    (void)quotient;\n"


def phase_fmod(src: str) -> str:
    """The -O2 build's flapsym_wrap by fmod: its floor line replaced, its fix-ups kept (the same for
    fmod's exact remainder)."""
    if src.count(FLOOR) != 1:
        raise ValueError("flapsym_wrap's floor form not found")
    return src.replace(FLOOR, FMOD)


def no_trig(src: str) -> str:
    """Every FLAPSYM_SIN(x) and FLAPSYM_COS(x) call made x: the same data flow without the C library."""
    if "FLAPSYM_SIN(" not in src:
        raise ValueError("no sin call found")
    return src.replace("FLAPSYM_SIN(", "(").replace("FLAPSYM_COS(", "(")


# An in-line sine and cosine for the `inline_trig` variant only (not in the generated C): x = k pi/2 + r
# with pi/2 split in three parts (the first two of 33 bits, so k times each is exact for |k| < 2^20), r
# then within pi/4 up to rounding; sin and cos of r by Taylor polynomials (the first term left out is
# below 1e-19 of the result), swapped and signed by k mod 4 (by branches: computing both polynomials
# and selecting by multiplication measured slower still, 176 against 110 ns for schenato2003's wrench).
INLINE_TRIG = r"""
static double flapsym_trig_r(double x, long *quadrant)
{
    const double shifter = 6755399441055744.0; /* 1.5 2^52: adding it rounds to an integer */
    const double k = ((x*0x1.45f306dc9c883p-1) + shifter) - shifter;
    *quadrant = (long)k;
    return ((x - (k*0x1.921fb54400000p+0)) - (k*0x1.0b4611a600000p-34)) - (k*0x1.3198a2e037073p-69);
}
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
static double flapsym_inline_sin(double x)
{
    long q;
    double r, v;
    if (!(fabs(x) < 524288.0)) {
        return sin(x);
    }
    r = flapsym_trig_r(x, &q);
    v = ((q & 1) != 0) ? flapsym_trig_cos_r(r) : flapsym_trig_sin_r(r);
    return ((q & 2) != 0) ? -v : v;
}
static double flapsym_inline_cos(double x)
{
    long q;
    double r, v;
    if (!(fabs(x) < 524288.0)) {
        return cos(x);
    }
    r = flapsym_trig_r(x, &q);
    v = ((q & 1) != 0) ? flapsym_trig_sin_r(r) : flapsym_trig_cos_r(r);
    return (((q + 1) & 2) != 0) ? -v : v;
}
"""


def inline_trig(src: str) -> str:
    """Every FLAPSYM_SIN and FLAPSYM_COS call made an INLINE_TRIG one (double builds only)."""
    includes = list(re.finditer(r"^#include [^\n]*\n", src, re.M))
    at = includes[-1].end()
    return (src[:at] + INLINE_TRIG + src[at:]).replace("FLAPSYM_SIN(", "flapsym_inline_sin(").replace(
        "FLAPSYM_COS(", "flapsym_inline_cos(")


def trig_accuracy() -> int:
    """INLINE_TRIG's largest error in units of the last place, against glibc's long-double sinl and cosl,
    over 10^6 arguments uniform in [-4, 4] and 10^5 in [-2^19, 2^19], and glibc's own sin and cos."""
    program = ("#include <math.h>\n#include <stdio.h>\n" + INLINE_TRIG + r"""
static double ulps(double got, long double exact) { double e = (double)exact; double u = nextafter(fabs(e), INFINITY) - fabs(e); return (double)fabsl(got - exact) / u; }
int main(void) { unsigned long long s = 17u; int i, j; for (j = 0; j < 2; ++j) { double span = j ? 524287.0 : 4.0, w[4] = {0, 0, 0, 0}; int n = j ? 100000 : 1000000;
  for (i = 0; i < n; ++i) { double x, e; s = s * 6364136223846793005ull + 1442695040888963407ull; x = span * (2.0 * (double)(s >> 11) / 9007199254740992.0 - 1.0);
    e = ulps(flapsym_inline_sin(x), sinl(x)); if (e > w[0]) w[0] = e; e = ulps(flapsym_inline_cos(x), cosl(x)); if (e > w[1]) w[1] = e;
    e = ulps(sin(x), sinl(x)); if (e > w[2]) w[2] = e; e = ulps(cos(x), cosl(x)); if (e > w[3]) w[3] = e; }
  printf("|x| <= %g: in-line sin %.2f ulp, cos %.2f ulp; glibc sin %.2f, cos %.2f\n", span, w[0], w[1], w[2], w[3]); } return 0; }
""")
    with tempfile.TemporaryDirectory(prefix="flapsym-trig-") as tmp:
        c, exe = Path(tmp) / "trig.c", Path(tmp) / "trig"
        c.write_text(program)
        cb.run(["gcc", *cb.CFLAGS, str(c), "-o", str(exe), "-lm"])
        print(cb.run([str(exe)]), end="")
    return 0


def drop(status: str):
    return lambda src: re.sub(rf"^ *if \([^\n]*\) \{{\n *return FLAPSYM_ERR_{status};\n *\}}\n", "", src, flags=re.M)


EXTRA = (("phase_fmod", lambda s: phase_fmod(cb.without_checks(s))),
         ("no_trig", lambda s: no_trig(cb.without_checks(s))),
         ("inline_trig", lambda s: inline_trig(cb.without_checks(s))),
         ("no_range", drop("RANGE")), ("no_null", drop("NULL")), ("validated_inline_trig", inline_trig))
ARITHMETIC = 3  # how many of EXTRA are arithmetic variants (printed before ours validated)


def main() -> int:
    if "--trig-accuracy" in sys.argv[1:]:
        return trig_accuracy()
    cb.VARIANTS = cb.VARIANTS + EXTRA
    print(f"load average {cb.load_average()}")
    with tempfile.TemporaryDirectory(prefix="flapsym-analysis-") as tmp:
        results = {"doman2009": cb.time_c(cb.doman_bench(cb.sample_points(random.Random(2009))), Path(tmp)),
                   "schenato2003": cb.time_c(cb.schenato_bench(cb.schenato_points(random.Random(2003))), Path(tmp))}
    print(f"load average {cb.load_average()}")
    labels = [label for label, _ in EXTRA]
    print("| function | fastest peer, ns | ours, no checks | " + " | ".join(labels[:ARITHMETIC])
          + " | ours, validated | " + " | ".join(labels[ARITHMETIC:]) + " |")
    print("| --- | --- | ---: | " + " | ".join("---:" for _ in labels[:ARITHMETIC]) + " | ---: | "
          + " | ".join("---:" for _ in labels[ARITHMETIC:]) + " |")
    for paper, timing in results.items():
        for name, t in timing.items():
            label, fastest = t.fastest()
            v = t.variants
            print(f"| `{paper}` `{name}` | {cb.peer_report.title(label)} {fastest:.1f} | {t.unchecked:.1f} | "
                  + " | ".join(f"{v[k]:.1f}" for k in labels[:ARITHMETIC]) + f" | {t.ours:.1f} | "
                  + " | ".join(f"{v[k]:.1f}" for k in labels[ARITHMETIC:]) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
