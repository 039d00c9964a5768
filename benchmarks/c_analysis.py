"""Where the time of our generated C goes, against the peers: variants of our C source, each a small textual
change that the generator could make, timed beside ours and the peers by benchmarks/c_backend.py's
harness in one run per paper (no generator change; nothing written).

Arithmetic variants (every check removed, as `without_checks`, then):
- `phase_floor`: the time within the wingbeat as t - P floor(t / P), as wrenfold and SymForce compute it,
  instead of fmod (flapsym_wrap); where the period is 2 pi / omega, floor(t omega / (2 pi)) as wrenfold
  writes it, with no division before the floor;
- `inline`: the half-stroke subroutine (doman2009) forced in line (always_inline), as the peers have it;
- `phase_floor_inline`: both.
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

TWO_PI = "FLAPSYM_REAL(6.28318530717958647693)"
INV_TWO_PI = "FLAPSYM_REAL(0.159154943091895335768883763372514362)"


def phase_floor(src: str) -> str:
    src = src.replace(f"flapsym_wrap(t, {TWO_PI}/omega)",
                      f"(t - ({TWO_PI}/omega)*floor(t*omega*{INV_TWO_PI}))")
    src, n = re.subn(r"(static flapsym_real flapsym_wrap\(flapsym_real t, flapsym_real period\)\n\{\n).*?(\n\})",
                     r"\1    return t - period*floor(t/period);\2", src, flags=re.S)
    if n != 1:
        raise ValueError("flapsym_wrap not found")
    return "#include <math.h>\n" + src


def inline(src: str) -> str:
    return src.replace("static void flapsym_half_stroke(",
                       "static inline __attribute__((always_inline)) void flapsym_half_stroke(")


def drop(status: str):
    return lambda src: re.sub(rf"^ *if \([^\n]*\) \{{\n *return FLAPSYM_ERR_{status};\n *\}}\n", "", src, flags=re.M)


EXTRA = (("phase_floor", lambda s: phase_floor(cb.without_checks(s))),
         ("inline", lambda s: inline(cb.without_checks(s))),
         ("phase_floor_inline", lambda s: inline(phase_floor(cb.without_checks(s)))),
         ("no_range", drop("RANGE")), ("no_null", drop("NULL")))


def main() -> int:
    cb.VARIANTS = cb.VARIANTS + EXTRA
    print(f"load average {cb.load_average()}")
    with tempfile.TemporaryDirectory(prefix="flapsym-analysis-") as tmp:
        results = {"doman2009": cb.time_c(cb.doman_bench(cb.sample_points(random.Random(2009))), Path(tmp)),
                   "schenato2003": cb.time_c(cb.schenato_bench(cb.schenato_points(random.Random(2003))), Path(tmp))}
    print(f"load average {cb.load_average()}")
    labels = [label for label, _ in EXTRA]
    print("| function | fastest peer, ns | ours, no checks | " + " | ".join(labels[:3])
          + " | ours, validated | " + " | ".join(labels[3:]) + " |")
    print("| --- | --- | ---: | " + " | ".join("---:" for _ in labels[:3]) + " | ---: | "
          + " | ".join("---:" for _ in labels[3:]) + " |")
    for paper, timing in results.items():
        for name, t in timing.items():
            label, fastest = t.fastest()
            v = t.variants
            print(f"| `{paper}` `{name}` | {cb.peer_report.title(label)} {fastest:.1f} | {t.unchecked:.1f} | "
                  + " | ".join(f"{v[k]:.1f}" for k in labels[:3]) + f" | {t.ours:.1f} | "
                  + " | ".join(f"{v[k]:.1f}" for k in labels[3:]) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
