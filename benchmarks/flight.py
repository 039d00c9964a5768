"""Benchmark of the flight simulator: wingbeats per second of the instantaneous 6-DOF model on the generated
functions (simulator: CasADi's CVODES on generated/casadi/<paper>_flight_dynamics.casadi, interval by
interval between kinks) against the approach a user takes without flapsym: SciPy's solve_ivp (DOP853) on a
lambdify-ed right-hand side of the same SymPy model (derivation/<paper>/flight.py, lambdify with cse,
NumPy), at the same tolerance, given the same help (split at the same kinks, the same evaluation inside
each interval, the same quaternion projection at its end), from the same state and inputs, over the same
wingbeats. Both final states are compared, and the run stops (exit 1, nothing written) if they differ by
more than the bound agreement_bound derives from the tolerance; then the time of `flapsym simulate` for
each scenario, a fresh process each.

The section is printed; with --write it replaces "## Flight simulation" in BENCHMARKS.md (the rest kept).

    python benchmarks/flight.py [--write] [--wingbeats N] [--no-simulate]
"""
from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from flapsym.simulator import integrate  # noqa: E402
from flapsym.runtime.models import model  # noqa: E402
from flapsym.simulator.craft import craft  # noqa: E402
from flapsym.runtime.vehicle_files import load  # noqa: E402
from flapsym.derivation import papers  # noqa: E402
from sections import publish, section_parser  # noqa: E402

PAPERS = ("doman2009", "schenato2003")
TARGET = 20.0  # the issue's: at least 20 times the peer's wingbeats per second
ROUNDS = 3
WINGBEATS = 50  # both sides; the peer's doman2009 flight then takes 7-22 s a round (2.3-6.9 wingbeats/s measured)
# More steps than the two solvers take together in a wingbeat (CVODES about 280 in doman2009 and 90 in
# schenato2003, DOP853 about 45 and 13: its evaluations a wingbeat over its 12 a step).
STEPS_PER_WINGBEAT = 1000


def agreement_bound(tol: float, wingbeats: int) -> float:
    """How far the two final states may differ, relative, per block: each solver keeps each step's local
    error within tol, and the bound adds up every step's of both, as if the flight amplified none."""
    return tol * STEPS_PER_WINGBEAT * wingbeats


def peer_rhs(paper: str):
    """The SymPy model's dx/dt lambdify-ed as a user would: f(t, x, p, body, u[, t0_L, t0_R]) -> 13
    values (doman2009's wings also take their wingbeat origins)."""
    export = papers.exports(paper).function("flight_dynamics")
    groups = [list(i.symbols) for i in export.inputs]  # p, body, u, [t0_L, t0_R,] t, x
    fn = sp.lambdify([groups[-2][0], groups[-1], *groups[:-2]],
                     list(export.output("xdot").values()), "numpy", cse=True)
    return fn


def fly_peer(c, fn, x0, u, t_end: float, tol: float) -> tuple[np.ndarray, int]:
    """solve_ivp (DOP853, rtol = atol = tol) from kink to kink; the ends evaluated just inside."""
    edges = integrate.kinks(c, u, 0.0, t_end)
    x, evaluations = np.asarray(x0, float), 0
    rest = [list(np.asarray(v, float).ravel()) for v in c.timed_inputs(c.p, u, (0.0, 0.0))]
    for a, b in zip(edges[:-1], edges[1:]):
        lo, hi = a + integrate.INSIDE * (b - a), b - integrate.INSIDE * (b - a)

        def rhs(t, y):
            return np.array(fn(min(max(t, lo), hi), y, *rest), dtype=float)

        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=tol, atol=tol)
        if not sol.success:
            raise RuntimeError(sol.message)
        evaluations += sol.nfev
        x = integrate.normalised(sol.y[:, -1])
    return x, evaluations


def measure(paper: str, wingbeats: int, tol: float) -> dict:
    c = craft(paper, load(model(paper).default_vehicle))
    u = c.inputs(c.flight.open_loop_offset)
    ours = integrate.dynamics(c, averaged=False, tol=tol)
    integrate.fly(c, ours, c.x_hover, u, c.period)  # warm
    t0 = time.perf_counter()
    fn = peer_rhs(paper)
    lambdify_s = time.perf_counter() - t0
    # the process's CPU time (the machine is shared: wall time would count other processes' work), each
    # side's best of ROUNDS rounds, the two sides in alternation
    ours_s, peer_s = [], []
    for _ in range(ROUNDS):
        start = time.process_time()
        _, xs = integrate.fly(c, ours, c.x_hover, u, wingbeats * c.period)
        ours_s.append(time.process_time() - start)
        start = time.process_time()
        x_peer, nfev = fly_peer(c, fn, c.x_hover, u, wingbeats * c.period, tol)
        peer_s.append(time.process_time() - start)
    ours_rate, peer_rate = wingbeats / min(ours_s), wingbeats / min(peer_s)
    x_ours = xs[-1]
    blocks = {"position": slice(0, 3), "velocity": slice(3, 6), "quaternion": slice(6, 10), "rate": slice(10, 13)}
    agreement = {k: float(np.linalg.norm(x_ours[r] - x_peer[r]) / max(np.linalg.norm(x_peer[r]), 1e-300))
                 for k, r in blocks.items()}
    return {"paper": paper, "vehicle": c.name, "period_ms": c.period * 1e3, "ours": ours_rate, "peer": peer_rate,
            "ratio": ours_rate / peer_rate, "wingbeats": wingbeats,
            "peer_evaluations_per_wingbeat": nfev / wingbeats, "lambdify_s": lambdify_s,
            "agreement": agreement, "tol": tol, "bound": agreement_bound(tol, wingbeats)}


def simulate_time(paper: str, scenario: str, *extra: str) -> tuple[float, float]:
    """(wall, CPU) seconds of one `flapsym simulate`: the wall time as a user waits for it, the CPU time
    (user + system of the child and its own children) as it would be on otherwise idle cores."""
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "flapsym.cli.main", "simulate", "--paper", paper, "--scenario", scenario,
                           "--quiet", *extra], cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(done.stderr)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import casadi
    import scipy

    return f"{cpu}; CasADi {casadi.__version__}, SciPy {scipy.__version__}, SymPy {sp.__version__}, NumPy {np.__version__}"


def report(results: list[dict], sims: dict, loads) -> str:
    lines = ["## Flight simulation", "",
             f"Written by `python benchmarks/flight.py` on {time.strftime('%Y-%m-%d', time.gmtime())} on {machine()}. "
             f"Load average at the start {loads[0]}; at the end {loads[1]}.", "",
             "Wingbeats of the instantaneous 6-DOF model simulated per second of the process's CPU time (each "
             f"side's best of {ROUNDS} rounds, the two in alternation; the vehicle files' vehicles at "
             "their hover trim plus the open-loop input offset, from rest at the hover attitude). Ours: "
             "`flapsym.simulator` with CasADi's CVODES (Adams) on the generated "
             "`<paper>_flight_dynamics.casadi`, one integration per interval between kinks. Peer: SciPy "
             "`solve_ivp` (DOP853) on the same SymPy model lambdify-ed (NumPy, cse), given the same kinks, "
             "the same evaluation of each interval's ends just inside it, the same quaternion projection. "
             "Both at absolute and relative tolerance "
             f"{results[0]['tol']:g}, over the same {results[0]['wingbeats']} wingbeats. Agreement is the "
             "relative difference of the two final states, per block of the state; the run stops, writing "
             f"nothing, if a block differs by more than {results[0]['bound']:.0e} (the tolerance times "
             f"{STEPS_PER_WINGBEAT} steps a wingbeat, more than the two solvers take together, times the "
             "wingbeats: every step's local error of both added up, as if the flight amplified none).", "",
             "| paper | T [ms] | ours [wingbeats/s] | peer [wingbeats/s] | ratio | target (>= 20) | peer's "
             "evaluations per wingbeat | agreement (position, velocity, quaternion, rate) |",
             "| --- | ---: | ---: | ---: | ---: | --- | ---: | --- |"]
    for r in results:
        agree = ", ".join(f"{r['agreement'][k]:.1e}" for k in ("position", "velocity", "quaternion", "rate"))
        lines.append(f"| {r['paper']} | {r['period_ms']:.3g} | {r['ours']:.0f} | {r['peer']:.2f} | {r['ratio']:.0f} | "
                     f"{'met' if r['ratio'] >= TARGET else 'missed'} | {r['peer_evaluations_per_wingbeat']:.0f} | "
                     f"{agree} |")
    lines += ["", "The peer's lambdify took " + ", ".join(f"{r['lambdify_s']:.1f} s" for r in results)
              + " (" + ", ".join(r["paper"] for r in results) + "), not counted.", "",
              "`flapsym simulate`, wall and CPU time (a fresh process each, loading and compiling the generated "
              "functions; open loop: all four periods; hover: two perturbations at three periods and the batch "
              "of 100, `--jobs 2` the two groups in two processes; target under a minute each; on a shared "
              "machine the wall time also counts other processes' work):", "",
              "| paper | scenario | wall [s] | CPU [s] |", "| --- | --- | ---: | ---: |"]
    for (paper, scenario, *extra), (wall, cpu) in sims.items():
        lines.append(f"| {paper} | {' '.join([scenario, *extra])} | {wall:.1f} | {cpu:.1f} |")
    return "\n".join(lines) + "\n"


def parser() -> argparse.ArgumentParser:
    parser = section_parser(__doc__.splitlines()[0])
    parser.add_argument("--wingbeats", type=int, default=WINGBEATS,
                        help=f"wingbeats each side flies (default {WINGBEATS})")
    parser.add_argument("--no-simulate", action="store_true",
                        help="skip the `flapsym simulate` times (a quick check of the rest; not with --write)")
    return parser


def main(argv=None) -> int:
    options = parser()
    args = options.parse_args(argv)
    if args.no_simulate and args.write:
        options.error("--no-simulate leaves the section's simulate table out: not with --write")
    loads = [" ".join(f"{x:.2f}" for x in os.getloadavg())]
    results = []
    for paper in PAPERS:
        r = measure(paper, args.wingbeats, integrate.TOLERANCE)
        results.append(r)
        print(f"{paper}: ours {r['ours']:.1f}, peer {r['peer']:.2f} wingbeats/s, ratio {r['ratio']:.1f}; agreement "
              + ", ".join(f"{k} {v:.1e}" for k, v in r["agreement"].items()) + f" (bound {r['bound']:.0e})",
              flush=True)
        if not all(v <= r["bound"] for v in r["agreement"].values()):
            print(f"{paper}: ours and the peer differ by more than {r['bound']:.0e} (relative): nothing written",
                  file=sys.stderr)
            return 1
    from flapsym.cli.simulate import SCENARIOS

    runs = [] if args.no_simulate else \
        [(p, s) for p in PAPERS for s in SCENARIOS] + [(p, "hover", "--jobs", "2") for p in PAPERS]
    sims = {run: simulate_time(*run) for run in runs}
    loads.append(" ".join(f"{x:.2f}" for x in os.getloadavg()))
    text = report(results, sims, loads)
    publish(text, args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
