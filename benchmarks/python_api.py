"""The numeric Python API against `lambdify`: points per second of doman2009's and schenato2003's
`average_wrench` and `average_wrench_jacobian` over 10^6 points, in one run, one point a call, and the
time of `import flapsym` plus the first call in a fresh interpreter.

The peer is what a user does without flapsym: `sympy.lambdify` with NumPy (and SciPy for Bessel J1) on
the same SymPy expressions, evaluated on the same arrays; both without common subexpressions (lambdify's
default) and with `cse=True`, the faster of the two counted. Both answers must agree to 1e-10 of each
output's scale, or the run stops. Ours is timed twice: as a user calls it, a batch split over every core
(flapsym/runtime/points.py, THREADS threads), and on one thread (points.THREADS set to 1 for that timer
only), because NumPy evaluates lambdify's arrays on one: the ratio per core is the one the target (at
least 20 times) is judged on, the all-cores ratio is printed beside it. The four timers of a function run
in alternation, every round timing each once in turn, and each keeps its best: this machine's speed
drifts by a quarter over minutes (other work on the host), and alternating puts ours and the peer in the
same spells.

The section is printed; with --write it replaces "## Python API against lambdify" in BENCHMARKS.md (the
rest kept).

    .venv/bin/python benchmarks/python_api.py [POINTS] [--repeats N] [--write]
"""
from __future__ import annotations

import argparse
import contextlib
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import sympy as sp

sys.path.insert(0, str(Path(__file__).resolve().parent))

import flapsym  # noqa: E402
import flapsym.doman2009  # noqa: E402
import flapsym.schenato2003  # noqa: E402
from flapsym.derivation.doman2009 import model as doman2009_model  # noqa: E402
from flapsym.derivation.schenato2003 import model as schenato2003_model  # noqa: E402
from flapsym.runtime import points  # noqa: E402
from sections import publish, section_parser  # noqa: E402

POINTS = 10**6
REPEATS = 5
SMALL_CALLS = 2000  # calls of one point a timed round
AGREE = 1e-10
TARGET = 20.0  # at least this many times lambdify's rate, per core


def alternated(timers: dict, repeats: int) -> dict:
    """{label: best seconds of `repeats` rounds}, every round timing each of `timers` once in turn."""
    best = {label: np.inf for label in timers}
    for _ in range(repeats):
        for label, fn in timers.items():
            start = time.perf_counter()
            fn()
            best[label] = min(best[label], time.perf_counter() - start)
    return best


@contextlib.contextmanager
def threads(n: int):
    """The API's batches split over n threads while the block runs (points.THREADS is read at each call);
    the default is put back after, so only the benchmark's timer runs on one thread."""
    saved = points.THREADS
    points.THREADS = n
    try:
        yield
    finally:
        points.THREADS = saved


def lambdified(expr: sp.Matrix, params, inputs, cse: bool):
    f = sp.lambdify([*params, *inputs], list(expr), modules=["numpy", "scipy"], cse=cse)

    def call(p: np.ndarray, u: np.ndarray) -> np.ndarray:
        values = f(*p, *u.T)
        return np.stack([np.broadcast_to(v, (u.shape[0],)) for v in values], axis=-1)
    return call


def doman2009_points(rng, n: int):
    p = flapsym.Vehicle.shipped("robofly").params()
    omega = rng.uniform(300.0, 500.0, size=(n, 2))
    delta = rng.uniform(-0.2, 0.2, size=(n, 2)) * omega
    return p, np.stack([omega[:, 0], delta[:, 0], omega[:, 1], delta[:, 1]], axis=-1)


def schenato2003_points(rng, n: int):
    p = np.array([1.2e-9, 7.15e-3, 1.05, 1 / 150, 1.0, 2 * np.pi * 150, 3.0])
    rho = rng.uniform(0.3, 0.7, size=(n, 2))
    kappa = rng.uniform(-0.2, 0.2, size=(n, 2))
    gamma = rng.uniform(-0.2, 0.2, size=(n, 2))
    return p, np.stack([rho[:, 0], kappa[:, 0], gamma[:, 0], rho[:, 1], kappa[:, 1], gamma[:, 1]], axis=-1)


CASES = {
    "doman2009": (flapsym.doman2009, doman2009_model, doman2009_points),
    "schenato2003": (flapsym.schenato2003, schenato2003_model, schenato2003_points),
}


def batches(n: int, repeats: int) -> list[dict]:
    """Each function over n points: best seconds of ours on every core and on one thread, of lambdify and
    lambdify with cse, and the largest difference of ours from either (of each output's scale)."""
    rng = np.random.default_rng(2026)
    out = []
    for paper, (api, model, sample) in CASES.items():
        p, u = sample(rng, n)
        for name, expr in (("average_wrench", model.average_wrench()),
                           ("average_wrench_jacobian", model.average_wrench_jacobian())):
            ours = getattr(api, name)
            got = ours(p, u).reshape(n, -1)
            with threads(1):
                if not np.array_equal(ours(p, u).reshape(n, -1), got):
                    raise AssertionError(f"{paper}.{name}: one thread and {points.THREADS} give other bits")

            def one_thread(ours=ours):
                with threads(1):
                    ours(p, u)
            timers = {"ours": lambda ours=ours: ours(p, u), "ours_one": one_thread}
            worst = 0.0
            for cse in (False, True):
                f = lambdified(sp.Matrix(expr), model.PARAMS, model.INPUTS, cse)
                ref = f(p, u)
                scale = np.max(np.abs(ref), axis=0)
                error = float(np.max(np.abs(got - ref) / np.where(scale > 0, scale, 1.0)))
                if not error <= AGREE:
                    raise SystemExit(f"{paper}.{name}: flapsym and lambdify (cse={cse}) differ by {error:.1e} of "
                                     f"the scale (bound {AGREE:g}); nothing written")
                worst = max(worst, error)
                timers[cse] = lambda f=f: f(p, u)
            t = alternated(timers, repeats)
            peer = min(t[False], t[True])
            row = {"paper": paper, "name": name, "ours": t["ours"], "ours_one": t["ours_one"],
                   "lambdify": t[False], "lambdify_cse": t[True], "ratio_core": peer / t["ours_one"],
                   "ratio_all": peer / t["ours"], "agreement": worst}
            out.append(row)
            print(f"{paper + '.' + name:40s} {n / row['ours'] / 1e6:10.2f} {n / row['ours_one'] / 1e6:10.2f} "
                  f"{n / row['lambdify'] / 1e6:10.3f} {n / row['lambdify_cse'] / 1e6:10.3f} "
                  f"{row['ratio_core']:9.1f}x {row['ratio_all']:9.1f}x", flush=True)
    return out


def one_point(repeats: int) -> list[dict]:
    """Microseconds a call at one point (no batch, so no threads), ours and lambdify with cse."""
    rng = np.random.default_rng(2027)
    out = []
    for paper, (api, model, sample) in CASES.items():
        p, u = sample(rng, 1)
        one = u[0]
        # the peer at its fastest for one point: NumPy scalars in, one array of the outputs out
        f = sp.lambdify([*model.PARAMS, *model.INPUTS], list(sp.Matrix(model.average_wrench())),
                        modules=["numpy", "scipy"], cse=True)
        ours = api.average_wrench
        times = alternated({"ours": lambda: [ours(p, one) for _ in range(SMALL_CALLS)],
                            "lambdify": lambda: [np.array(f(*p, *one)) for _ in range(SMALL_CALLS)]}, repeats)
        us = {k: t / SMALL_CALLS * 1e6 for k, t in times.items()}
        out.append({"paper": paper, "ours_us": us["ours"], "lambdify_us": us["lambdify"]})
        print(f"  {paper}.average_wrench: flapsym {us['ours']:.1f}, lambdify cse {us['lambdify']:.1f} "
              f"(ratio {us['lambdify'] / us['ours']:.2f})", flush=True)
    return out


def first_call_seconds(repeats: int) -> tuple[float, float]:
    """(import flapsym + the first average_wrench, measured inside; the whole interpreter run)."""
    script = ("import time; t0 = time.perf_counter()\n"
              "import sys, flapsym.doman2009 as d\n"
              "d.average_wrench([4e-9, 3.8e-9, -2.3e-3, 9.6e-3, 0.785, 3e-3, 0, 0, 0, 0, 1.0, 0], [384.0, 0, 384.0, 0])\n"
              "assert 'sympy' not in sys.modules\n"
              "print(time.perf_counter() - t0)\n")
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
        runs.append((float(out.stdout), time.perf_counter() - start))
    return min(r[0] for r in runs), min(r[1] for r in runs)


def machine() -> str:
    cpu, flags = platform.processor() or platform.machine(), set()
    if Path("/proc/cpuinfo").exists():
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
            elif line.startswith("flags"):
                flags = set(line.split(":", 1)[1].split())
    simd = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else None
    return f"{cpu}{f' ({simd})' if simd else ''}, {os.cpu_count()} cores"


def load_average() -> str:
    return f"{', '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min)"


def report(n: int, repeats: int, rows: list[dict], small: list[dict], first: tuple[float, float],
           loads: tuple[str, str]) -> str:
    mpts = lambda s: n / s / 1e6  # noqa: E731
    cores = points.THREADS
    lines = ["## Python API against lambdify", "",
             f"Written by `.venv/bin/python benchmarks/python_api.py` ({n:,} points, both sides in the same run; "
             f"also `make benchmark`) on {machine()}, {time.strftime('%Y-%m-%d', time.gmtime())}; Python "
             f"{platform.python_version()}, NumPy {np.__version__}, SymPy {sp.__version__}, flapsym "
             f"{flapsym.__version__}. Load average at the start {loads[0]}; at the end {loads[1]}.", "",
             "Ours: `flapsym.doman2009` / `flapsym.schenato2003`, the generated C through `flapsym._native`, "
             "every point checked against the declared domains; \"all cores\" is the API as a user calls it, "
             f"a batch split over {cores} threads (`flapsym/runtime/points.py`, `THREADS`), \"one thread\" the "
             "same call with `points.THREADS` set to 1 for that timer only (the benchmark's setting; the API's "
             "default is untouched, and both give the same bits, checked). Peer: `sympy.lambdify` with NumPy "
             "and SciPy on the same SymPy expressions, evaluated on the same arrays, without CSE (lambdify's "
             "default) and with `cse=True`; the faster of the two counts. NumPy evaluates lambdify's arrays on "
             "one thread, so the ratio per core (lambdify's time over ours on one thread) is the one the target "
             "(at least 20 times) is judged on; the all-cores ratio is beside it. The run stops, writing "
             f"nothing, unless both agree to {AGREE:g} of each output's scale (the largest difference is in the "
             f"table). Timing: the four timers of a function alternate, every one of {repeats} rounds timing "
             "each once in turn (wall clock), and each keeps its best round.", "",
             f"| function | ours, all {cores} cores [Mpoints/s] | ours, one thread [Mpoints/s] | lambdify "
             "[Mpoints/s] | lambdify, cse [Mpoints/s] | ratio per core | target (>= 20, per core) | ratio, all "
             "cores | agreement |",
             "| --- | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: |"]
    for r in rows:
        ok = r["ratio_core"] >= TARGET
        lines.append(f"| {r['paper']} `{r['name']}` | {mpts(r['ours']):.2f} | {mpts(r['ours_one']):.2f} | "
                     f"{mpts(r['lambdify']):.3f} | {mpts(r['lambdify_cse']):.3f} | {r['ratio_core']:.1f} | "
                     f"{'met' if ok else '**missed**'} | {r['ratio_all']:.1f} | {r['agreement']:.1e} |")
    core = min(rows, key=lambda r: r["ratio_core"])
    every = min(rows, key=lambda r: r["ratio_all"])
    missed = [f"{r['paper']} `{r['name']}` ({r['ratio_core']:.1f})" for r in rows if r["ratio_core"] < TARGET]
    lines += ["", f"Per core, the slowest is {core['paper']} `{core['name']}` at {core['ratio_core']:.1f} times "
              f"lambdify: the target is {'met for every function' if not missed else 'missed by ' + ', '.join(missed)}."
              f" On all {cores} cores the slowest is {every['paper']} `{every['name']}` at {every['ratio_all']:.1f} "
              "times (not the target's measure: it counts our cores against lambdify's one).", "",
              f"One point a call (no target; {SMALL_CALLS} calls a round, the two alternated, best of {repeats}; a "
              "call at one point runs on one thread, with no batch), microseconds a call. The peer here is "
              "lambdify with CSE called on NumPy scalars, its outputs made one array:", "",
              "| function | ours [us] | lambdify, cse [us] | ratio (lambdify / ours) |", "| --- | ---: | ---: | ---: |"]
    for s in small:
        lines.append(f"| {s['paper']} `average_wrench` | {s['ours_us']:.1f} | {s['lambdify_us']:.1f} | "
                     f"{s['lambdify_us'] / s['ours_us']:.2f} |")
    inside, whole = first
    lines += ["", f"`import flapsym` and the first `average_wrench` in a fresh interpreter (best of {repeats}): "
              f"{inside:.3f} s measured inside the process ({whole:.3f} s for the whole interpreter run); target "
              f"under 1 s: {'met' if inside < 1 else 'missed'}. SymPy is not imported (asserted)."]
    return "\n".join(lines) + "\n"


def parser() -> argparse.ArgumentParser:
    parser = section_parser(__doc__.splitlines()[0])
    parser.add_argument("points", nargs="?", type=int, default=POINTS, help=f"points a batch (default {POINTS})")
    parser.add_argument("--repeats", type=int, default=REPEATS, help=f"alternating rounds (default {REPEATS})")
    return parser


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    start = load_average()
    print(f"{args.points} points; best of {args.repeats} alternating rounds; flapsym {flapsym.__version__}, "
          f"numpy {np.__version__}, sympy {sp.__version__}; {points.THREADS} threads")
    print(f"{'function':40s} {'all cores':>10s} {'1 thread':>10s} {'lambdify':>10s} {'lamb. cse':>10s} "
          f"{'per core':>10s} {'all cores':>10s}   (Mpoints/s; ratios)")
    rows = batches(args.points, args.repeats)
    print("one point a call (what an optimiser or a loop does), microseconds a call; no target:")
    small = one_point(args.repeats)
    first = first_call_seconds(args.repeats)
    print(f"import flapsym + first average_wrench: {first[0]:.3f} s (whole interpreter run {first[1]:.3f} s); "
          "target < 1 s")
    core = min(r["ratio_core"] for r in rows)
    print(f"slowest speed-up over the faster lambdify: per core {core:.1f}x (target >= {TARGET:g}x: "
          f"{'met' if core >= TARGET else 'MISSED'}); all cores {min(r['ratio_all'] for r in rows):.1f}x")
    text = report(args.points, args.repeats, rows, small, first, (start, load_average()))
    publish(text, args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
