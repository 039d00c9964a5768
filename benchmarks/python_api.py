"""The numeric Python API against `lambdify`: points per second of doman2009's and schenato2003's
`average_wrench` and `average_wrench_jacobian` over 10^6 points, in one run, and the time of `import
flapsym` plus the first call in a fresh interpreter.

The peer is what a user does without flapsym: `sympy.lambdify` with NumPy (and SciPy for Bessel J1) on
the same SymPy expressions, evaluated on the same arrays; both without common subexpressions (lambdify's
default) and with `cse=True`, the faster of the two counted. Both answers must agree to 1e-10 of each
output's scale, or the run stops. The three timers of a function run in alternation, REPEATS rounds, and
each keeps its best: this machine's speed drifts by a quarter over minutes (other work on the host), and
alternating puts ours and the peer in the same spells, as benchmarks/c_backend.py's timers are.

    .venv/bin/python benchmarks/python_api.py [POINTS]
"""
from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import sympy as sp

import flapsym
import flapsym.doman2009
import flapsym.schenato2003
from flapsym.derivation.doman2009 import model as doman2009_model
from flapsym.derivation.schenato2003 import model as schenato2003_model

POINTS = int(sys.argv[1]) if len(sys.argv) > 1 else 10**6
REPEATS = 5
SMALL_CALLS = 2000  # calls of one point a timed round
AGREE = 1e-10


def alternated(timers: dict) -> dict:
    """{label: best seconds of REPEATS rounds}, every round timing each of `timers` once in turn."""
    best = {label: np.inf for label in timers}
    for _ in range(REPEATS):
        for label, fn in timers.items():
            start = time.perf_counter()
            fn()
            best[label] = min(best[label], time.perf_counter() - start)
    return best


def lambdified(expr: sp.Matrix, params, inputs, cse: bool):
    f = sp.lambdify([*params, *inputs], list(expr), modules=["numpy", "scipy"], cse=cse)

    def call(p: np.ndarray, u: np.ndarray) -> np.ndarray:
        values = f(*p, *u.T)
        return np.stack([np.broadcast_to(v, (u.shape[0],)) for v in values], axis=-1)
    return call


def doman2009_points(rng):
    p = flapsym.Vehicle.shipped("robofly").params()
    omega = rng.uniform(300.0, 500.0, size=(POINTS, 2))
    delta = rng.uniform(-0.2, 0.2, size=(POINTS, 2)) * omega
    return p, np.stack([omega[:, 0], delta[:, 0], omega[:, 1], delta[:, 1]], axis=-1)


def schenato2003_points(rng):
    p = np.array([1.2e-9, 7.15e-3, 1.05, 1 / 150, 1.0, 2 * np.pi * 150, 3.0])
    rho = rng.uniform(0.3, 0.7, size=(POINTS, 2))
    kappa = rng.uniform(-0.2, 0.2, size=(POINTS, 2))
    gamma = rng.uniform(-0.2, 0.2, size=(POINTS, 2))
    return p, np.stack([rho[:, 0], kappa[:, 0], gamma[:, 0], rho[:, 1], kappa[:, 1], gamma[:, 1]], axis=-1)


CASES = {
    "doman2009": (flapsym.doman2009, doman2009_model, doman2009_points),
    "schenato2003": (flapsym.schenato2003, schenato2003_model, schenato2003_points),
}


def first_call_seconds() -> tuple[float, float]:
    """(import flapsym + the first average_wrench, measured inside; the whole interpreter run)."""
    script = ("import time; t0 = time.perf_counter()\n"
              "import sys, flapsym.doman2009 as d\n"
              "d.average_wrench([4e-9, 3.8e-9, -2.3e-3, 9.6e-3, 0.785, 3e-3, 0, 0, 0, 0, 1.0, 0], [384.0, 0, 384.0, 0])\n"
              "assert 'sympy' not in sys.modules\n"
              "print(time.perf_counter() - t0)\n")
    runs = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
        runs.append((float(out.stdout), time.perf_counter() - start))
    return min(r[0] for r in runs), min(r[1] for r in runs)


def main() -> int:
    rng = np.random.default_rng(2026)
    print(f"{POINTS} points; best of {REPEATS}; flapsym {flapsym.__version__}, numpy {np.__version__}, "
          f"sympy {sp.__version__}")
    print(f"{'function':40s} {'flapsym Mpt/s':>14s} {'lambdify':>10s} {'lambdify cse':>13s} {'ratio':>7s}")
    worst_ratio = np.inf
    for paper, (api, model, sample) in CASES.items():
        p, u = sample(rng)
        for name, expr in (("average_wrench", model.average_wrench()),
                           ("average_wrench_jacobian", model.average_wrench_jacobian())):
            ours = getattr(api, name)
            got = ours(p, u).reshape(POINTS, -1)
            timers = {"ours": lambda: ours(p, u)}
            for cse in (False, True):
                f = lambdified(sp.Matrix(expr), model.PARAMS, model.INPUTS, cse)
                ref = f(p, u)
                scale = np.max(np.abs(ref), axis=0)
                error = np.max(np.abs(got - ref) / np.where(scale > 0, scale, 1.0))
                if error > AGREE:
                    print(f"{paper}.{name}: flapsym and lambdify (cse={cse}) differ by {error:.1e} of the scale",
                          file=sys.stderr)
                    return 1
                timers[cse] = lambda f=f: f(p, u)
            times = alternated(timers)
            t_ours, peers = times["ours"], {cse: times[cse] for cse in (False, True)}
            ratio = min(peers.values()) / t_ours
            worst_ratio = min(worst_ratio, ratio)
            print(f"{paper + '.' + name:40s} {POINTS / t_ours / 1e6:14.2f} {POINTS / peers[False] / 1e6:10.3f} "
                  f"{POINTS / peers[True] / 1e6:13.3f} {ratio:6.1f}x")
    print("one point a call (what an optimiser or a loop does), microseconds a call; no target:")
    for paper, (api, model, sample) in CASES.items():
        p, u = sample(rng)
        one = u[0]
        # the peer at its fastest for one point: NumPy scalars in, one array of the outputs out
        f = sp.lambdify([*model.PARAMS, *model.INPUTS], list(sp.Matrix(model.average_wrench())),
                        modules=["numpy", "scipy"], cse=True)
        ours = api.average_wrench
        times = alternated({"ours": lambda: [ours(p, one) for _ in range(SMALL_CALLS)],
                            "lambdify": lambda: [np.array(f(*p, *one)) for _ in range(SMALL_CALLS)]})
        us = {k: t / SMALL_CALLS * 1e6 for k, t in times.items()}
        print(f"  {paper}.average_wrench: flapsym {us['ours']:.1f}, lambdify cse {us['lambdify']:.1f} "
              f"(ratio {us['lambdify'] / us['ours']:.2f})")
    inside, whole = first_call_seconds()
    print(f"import flapsym + first average_wrench: {inside:.3f} s (whole interpreter run {whole:.3f} s); "
          "target < 1 s")
    print(f"slowest speed-up over the faster lambdify: {worst_ratio:.1f}x (target >= 20x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
