"""Benchmark of the monodromy matrix (simulator/wingbeat_map.py): CVODES's forward sensitivities against
central differences of the same wingbeat map, at the same accuracy, and `flapsym stability`'s wall time.

For every hovering vehicle, at its periodic orbit (simulator/floquet.py), in one run:
- the reference: the Jacobian by sensitivities at integration tolerance 1e-13;
- ours: sensitivities at the simulator's tolerance (1e-10), its error against the reference (the largest
  entry's difference over the largest entry);
- the peer: central differences of the same map, each of the 2 n points flown with its own sequence of
  kinks and starts (steps 1e-3 of each entry's scale, the most accurate of 1e-2..1e-5 here), at 1e-10,
  1e-11, 1e-12: its error has a floor set by the step (it does not reach ours at any of them); and,
  faster but cruder, the 2 n maps in one CasADi call of the orbit's sequence (wrong where a step
  reorders two coincident kinks);
- "the same accuracy": ours at the loosest tolerance of LOOSER whose error is at most the peer's at 1e-10,
  timed against the peer at 1e-10;
- the best of `--rounds` timed calls each (after an untimed one that builds it), the timers taking turns
  round by round (alternating), and the ratio (target: central differences / sensitivities >= 10);
- `flapsym stability --paper P --quiet` run as a process (target: under a minute).

The section is printed; with --write it replaces "## Floquet: the monodromy matrix by sensitivities" in
BENCHMARKS.md (the rest kept).

    .venv/bin/python benchmarks/floquet.py [--write] [--json FILE] [--rounds N]
"""
from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sections import load_average, machine, publish, timing_parser  # noqa: E402

from flapsym.runtime import vehicle_files  # noqa: E402
from flapsym.runtime.models import flying, model  # noqa: E402
from flapsym.simulator import floquet, hover  # noqa: E402
from flapsym.simulator.craft import craft  # noqa: E402
from flapsym.simulator.wingbeat_map import WingbeatMap  # noqa: E402

TOLERANCES = (1e-10, 1e-11, 1e-12)  # the peer's
LOOSER = (1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 1e-10)  # ours, loosest first, half-decades
REFERENCE_TOLERANCE = 1e-13


def error(J, ref) -> float:
    return float(np.max(np.abs(J - ref)) / np.max(np.abs(ref)))


def alternating(timers: dict, rounds: int) -> dict:
    """name -> (the least seconds of its `rounds` timed calls, its result): each timer called once untimed
    (it builds what it needs), then every round times each once in turn, so that the machine's drift
    (this VM's speed moves with its host's load) falls on all of them alike."""
    results = {name: f() for name, f in timers.items()}
    best = dict.fromkeys(timers, float("inf"))
    for _ in range(rounds):
        for name, f in timers.items():
            started = time.perf_counter()
            results[name] = f()
            best[name] = min(best[name], time.perf_counter() - started)
    return {name: (best[name], results[name]) for name in timers}


def measure(paper: str, rounds: int) -> dict:
    c = craft(paper, vehicle_files.load(model(paper).default_vehicle))
    d = hover.design(c)
    gain = floquet.Gain(d.K, d.M)
    orbit = floquet.periodic_orbit(c, gain)
    order = floquet.orders(c)[0]
    xi = orbit.state
    ref = WingbeatMap(c, gain, order, tol=REFERENCE_TOLERANCE).jacobian(xi)
    ours = WingbeatMap(c, gain, order)
    base = ours.nudged(xi)  # the point the sensitivities are taken at
    maps = {tol: WingbeatMap(c, gain, order, tol=tol) for tol in sorted({*TOLERANCES, *LOOSER})}
    timers = {"ours": lambda: ours.jacobian(xi),
              "one_sequence": lambda: maps[1e-10].central_differences(base, one_sequence=True)}
    timers.update({("peer", tol): (lambda m=maps[tol]: m.central_differences(base)) for tol in TOLERANCES})
    timers.update({("looser", tol): (lambda m=maps[tol]: m.jacobian(xi)) for tol in LOOSER})
    timed = alternating(timers, rounds)
    t_ours, J = timed["ours"]
    peer = [{"tolerance": tol, "seconds": timed["peer", tol][0], "error": error(timed["peer", tol][1], ref)}
            for tol in TOLERANCES]
    t_one, J1 = timed["one_sequence"]
    one = {"seconds": t_one, "error": error(J1, ref)}
    matched = next({"tolerance": tol, "seconds": timed["looser", tol][0], "error": error(timed["looser", tol][1], ref)}
                   for tol in LOOSER if error(timed["looser", tol][1], ref) <= peer[0]["error"])
    started = time.perf_counter()
    subprocess.run([sys.executable, "-m", "flapsym", "stability", "--paper", paper, "--quiet"], check=True)
    wall = time.perf_counter() - started
    return {"paper": paper, "vehicle": c.name, "state_size": len(xi), "sensitivities_s": t_ours,
            "sensitivities_error": error(J, ref), "central_differences": peer,
            "ratio_at_1e-10": peer[0]["seconds"] / t_ours,
            "one_sequence": one, "one_sequence_ratio": t_one / t_ours,
            "same_accuracy": matched, "ratio": peer[0]["seconds"] / matched["seconds"], "stability_s": wall}


def section(results: list[dict], rounds: int) -> str:
    lines = ["## Floquet: the monodromy matrix by sensitivities", "",
             f"`python benchmarks/floquet.py` (best of {rounds} calls each, the timers taking turns round by round; one "
             f"process). Machine: {machine()}; "
             f"load {load_average()}. The Jacobian of the hover loop's wingbeat map at its periodic orbit: "
             "CVODES's forward sensitivities at the simulator's tolerance 1e-10 against central differences "
             "of the same map (error: the largest entry's difference from sensitivities at 1e-13, over the "
             "largest entry). The differences' error has a floor set by their step, far above the "
             "sensitivities'; at the same accuracy: the sensitivities at the loosest tolerance that is as "
             "accurate as the differences at 1e-10. Target: at least 10 x at the same accuracy; "
             "`flapsym stability` under a minute per paper.", "",
             "| paper | state | sensitivities at 1e-10: time, error | central differences: tolerance, time, error "
             "| both at 1e-10 | same accuracy: sensitivities at | ratio | one-sequence differences: time, error, ratio "
             "| `flapsym stability` |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        cd = "; ".join(f"{p['tolerance']:.0e}: {p['seconds'] * 1e3:.0f} ms, {p['error']:.1e}" for p in r["central_differences"])
        same = r["same_accuracy"]
        lines.append(f"| {r['paper']} ({r['vehicle']}) | {r['state_size']} | {r['sensitivities_s'] * 1e3:.0f} ms, "
                     f"{r['sensitivities_error']:.1e} | {cd} | {r['ratio_at_1e-10']:.1f} x | {same['tolerance']:.0e}: "
                     f"{same['seconds'] * 1e3:.0f} ms, {same['error']:.1e} | {r['ratio']:.1f} x "
                     f"| {r['one_sequence']['seconds'] * 1e3:.0f} ms, {r['one_sequence']['error']:.1e}, "
                     f"{r['one_sequence_ratio']:.1f} x | {r['stability_s']:.1f} s |")
    return "\n".join(lines) + "\n"


def parser():
    return timing_parser(__doc__.splitlines()[0], rounds=3, runs=1)


def main() -> None:
    args = parser().parse_args()
    results = [measure(p, args.rounds) for p in flying() if model(p).flight.hovers]
    for r in results:
        print(json.dumps(r))
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    publish(section(results, args.rounds), args.write)


if __name__ == "__main__":
    main()
