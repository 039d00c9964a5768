"""Where the time of our generated C goes, against the peers: variants of our C source, each a small textual
change that the generator could make, timed beside ours and the peers by benchmarks/c_backend.py's
harness in one run per paper (no generator change; nothing written).

Arithmetic variant (every check removed, as `without_checks`, then):
- `phase_fmod`: the time within the wingbeat by fmod, as the generator printed it before and as the
  size-optimised build still does, instead of t - P floor(t/P) (flapsym_wrap);
- `no_trig`: every sin and cos call replaced by its argument: what the rest of the arithmetic costs,
  so that ours with no checks minus this is what the C library's sin and cos cost in our functions.
  Every peer calls the same sin and cos (count_operations), so this bounds what any of them could gain.
- `inline_trig`: every sin and cos call made an in-line evaluation (sine_cosine.INLINE_TRIG: the
  argument reduced by pi/2 in three parts, Taylor polynomials of degree 17 and 18 on |r| <= pi/4, the C
  library's call kept for |x| >= 2^19): what an in-line sine and cosine would buy, an option the
  generator does not take. `python benchmarks/sine_cosine.py` times it alone and prints its error.
Validation variants (ours validated, then):
- `no_range`: without the output finiteness test (FLAPSYM_ERR_RANGE);
- `no_null`: without the NULL tests;
- `validated_inline_trig`: with sin and cos in line, as `inline_trig`.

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
from sine_cosine import inline_trig, without_trig  # noqa: E402

FLOOR = "    flapsym_real r = t - (period*FLAPSYM_FLOOR(quotient));\n"
FMOD = "    flapsym_real r = FLAPSYM_FMOD(t, period);\n    (void)quotient;\n"


def phase_fmod(src: str) -> str:
    """The -O2 build's flapsym_wrap by fmod: its floor line replaced, its fix-ups kept (the same for
    fmod's exact remainder)."""
    if src.count(FLOOR) != 1:
        raise ValueError("flapsym_wrap's floor form not found")
    return src.replace(FLOOR, FMOD)


def drop(status: str):
    return lambda src: re.sub(rf"^ *if \([^\n]*\) \{{\n *return FLAPSYM_ERR_{status};\n *\}}\n", "", src, flags=re.M)


EXTRA = (("phase_fmod", lambda s: phase_fmod(cb.without_checks(s))),
         ("no_trig", lambda s: without_trig(cb.without_checks(s))),
         ("inline_trig", lambda s: inline_trig(cb.without_checks(s))),
         ("no_range", drop("RANGE")), ("no_null", drop("NULL")), ("validated_inline_trig", inline_trig))
ARITHMETIC = 3  # how many of EXTRA are arithmetic variants (printed before ours validated)


def main() -> int:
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
