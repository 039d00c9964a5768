"""`flapsym stability`: where averaging holds for one vehicle: the Floquet multipliers of the flapping hover
closed loop against the averaged design's, and the slowest wingbeat at which that design still hovers.

Exit codes: 0 ok; 1 the analysis failed on the vehicle (no periodic orbit found, the loop limited on it);
2 bad input (paper, vehicle file, a period outside the declared domains, an averaged hover that cannot be
held). Nothing is written unless the analysis succeeds.
"""
from __future__ import annotations

import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

from flapsym.runtime import locations, models


def _factor(text: str) -> float:
    import argparse

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--largest-factor must be a number, got {text!r}") from None
    if not (math.isfinite(value) and 1.0 < value <= 64.0):
        raise argparse.ArgumentTypeError(f"--largest-factor must be within (1, 64], got {text}")
    return value


def _period(text: str) -> float:
    import argparse

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--period must be a number of seconds, got {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"--period must be a finite wingbeat period > 0 s, got {text}")
    return value


def add_parser(sub) -> None:
    hovering = [n for n in models.flying() if models.model(n).flight.hovers]
    s = sub.add_parser("stability", help="Floquet stability of the flapping hover loop and the slowest wingbeat that hovers")
    s.add_argument("--paper", required=True, choices=hovering)
    s.add_argument("--vehicle", metavar="FILE", help="vehicle file (default: the model's own, "
                   + ", ".join(f"{n}: {locations.shown(models.model(n).default_vehicle)}" for n in hovering) + ")")
    s.add_argument("--functions", metavar="DIR", help="the generated CasADi functions (default: generated/casadi)")
    s.add_argument("--period", type=_period, metavar="S",
                   help="analyse at this wingbeat period instead of the vehicle's (its force constants scaled "
                        "with the period squared, the averaged wrench fixed); within 1/16 to 16 x the vehicle's")
    s.add_argument("--largest-factor", type=_factor, default=16.0, metavar="K",
                   help="search the frontier up to K x the vehicle's wingbeat period (default 16; at most 64)")
    s.add_argument("--no-flights", action="store_true", help="skip the flights that confirm the frontier")
    s.add_argument("--json", metavar="FILE", help="write every number to full precision as JSON")
    s.add_argument("--plots", metavar="DIR", help="write the multipliers' and the radius' plots (PNG) into DIR")
    s.add_argument("--quiet", action="store_true")
    s.set_defaults(func=cmd_stability)


def cmd_stability(args) -> int:
    from flapsym.simulator.craft import FlightError, craft
    from flapsym.simulator.stability import StabilityError, analyse, check_period

    from .simulate import vehicle_of

    vehicle, path = vehicle_of(args, "stability")
    if vehicle is None:
        return 2
    if args.functions and not Path(args.functions).is_dir():
        print(f"flapsym stability: --functions {args.functions}: no such directory", file=sys.stderr)
        return 2
    started = time.perf_counter()
    say = (lambda m: None) if args.quiet else (lambda m: print(f"  {m} ...", file=sys.stderr, flush=True))
    try:
        c = craft(args.paper, vehicle, args.functions)
        if args.period is not None:
            factor = args.period / c.period
            if not 1 / 16 <= factor <= 16:
                raise StabilityError(f"--period {args.period:g} s is {factor:.4g} x the vehicle's wingbeat period "
                                     f"{c.period:.6g} s; allowed: 1/16 to 16 x ({c.period / 16:.6g} to {c.period * 16:.6g} s)")
            check_period(c, factor)
            c = c.scaled(factor)
        result = analyse(c, largest_factor=args.largest_factor, confirm=not args.no_flights, progress=say)
    except StabilityError as exc:
        print(f"flapsym stability: {exc}", file=sys.stderr)
        return 2
    except FlightError as exc:
        print(f"flapsym stability: {exc}", file=sys.stderr)
        return 1
    result["vehicle_file"] = path.stem
    result["elapsed_s"] = round(time.perf_counter() - started, 2)
    if not args.quiet:
        _print(result)
    if args.json:
        _write(Path(args.json), json.dumps(result, indent=2) + "\n")
    if args.plots:
        from flapsym.simulator.stability_plots import stability_plots

        stability_plots(Path(args.plots), result)
    return 0


def _write(path: Path, text: str) -> None:
    """Whole or not at all: a temporary file beside it, renamed over it."""
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".", prefix=f".{path.name}.")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def _print(r: dict) -> None:
    print(f"{r['paper']}, {r['vehicle']}: the hover closed loop at T = {r['period_s'] * 1e3:.4g} ms")
    o = r["orbit"]
    print(f"  periodic orbit in {o['newton_steps']} Newton steps; growth per wingbeat {o['growth_per_wingbeat']:.6f}")
    if len(o["by_order"]) > 1:
        for b in o["by_order"]:
            print(f"    starts taken in the order {tuple(b['order'])} every wingbeat: spectral radius {b['spectral_radius']:.6f}")
    a = r["against_averaging"]
    print("  largest |multiplier - exp(T lambda)|: " + ", ".join(
        f"{x['factor']:g} T: {x['largest_difference']:.3g}" for x in a["runs"]))
    f = a["fitted_order"]
    print(f"  fitted order: {f['issue_periods']:.2f} over T..T/4, {f['asymptotic']:.2f} over T/16..T/64 "
          f"(predicted {f['predicted']})")
    if len(f["by_modes"]) > 1:
        for kind, words in (("phase_free", "the modes that keep the wing clocks together"),
                            ("phase_coupled", "those that move them apart")):
            g = f["by_modes"][kind]
            print(f"    {words}: {g['issue_periods']:.2f} over T..T/4, {g['asymptotic']:.2f} over T/16..T/64 "
                  f"(predicted {g['predicted']})")
    for kind, fr in r["frontier"].items():
        edge = fr["frontier"]
        if edge is None:
            print(f"  gain {kind}: the radius stays below 1 up to {fr['largest_factor']:g} T")
        else:
            print(f"  gain {kind}: the radius reaches 1 at {edge['factor']:.4g} T = {edge['period_s'] * 1e3:.4g} ms "
                  f"({edge['frequency_hz']:.4g} Hz)")
    for fl in r["confirming_flights"]:
        verdict = ("converges" if fl["converges"] else f"diverges ({fl['diverged']})" if fl.get("diverged")
                   else "does not settle onto the orbit")
        growth = f", successive starts' difference x{fl['growth_per_wingbeat']:.4f} a wingbeat" if fl.get("growth_per_wingbeat") else ""
        print(f"  flown at {fl['factor']:.4g} T with the fixed gain: {verdict}{growth}")
    j = r["jacobian_cost"]
    print(f"  monodromy matrix ({j['state_size']} x {j['state_size']}): sensitivities {j['sensitivities_s'] * 1e3:.1f} ms, "
          f"central differences {j['central_differences_s'] * 1e3:.1f} ms ({j['ratio']:.1f} x), "
          f"largest difference {j['largest_difference']:.2g}")
    print(f"  elapsed {r['elapsed_s']} s")
