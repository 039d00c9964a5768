"""`flapsym stability` as a function: one vehicle's Floquet analysis (floquet.py) gathered into what the CLI
prints and writes (--json: every number to full precision) and the two figures (--plots).
"""
from __future__ import annotations

import time

import numpy as np

from flapsym.runtime import validation

from . import floquet
from .craft import Craft, FlightError
from .hover import design as lqr
from .open_loop import fitted_order

# the orders' fit: the issue's T, T/2, T/4, and T/16 to T/64, where T abs(lambda) is small for every mode and
# the coupled modes' O(T) term has overtaken their O(T^2) one (floquet.py)
FACTORS = (1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625)
SPANS = {"issue_periods": slice(0, 3), "asymptotic": slice(-3, None)}
CONFIRM_MARGIN = 0.1  # the confirming flights fly at (1 -+ this) x the frontier's period
CONFIRM_WINGBEATS = 200


class StabilityError(ValueError):
    """Bad input: a period outside the declared domains, a vehicle whose averaged hover cannot be held."""


def _complex(values) -> list[list[float]]:
    return [[float(np.real(v)), float(np.imag(v))] for v in values]


def check_period(craft: Craft, factor: float) -> None:
    """The scaled craft's parameters and inputs inside the declared domains of its flight dynamics."""
    ck = craft.scaled(factor)
    entry = craft.declaration
    names = [i["name"] for i in entry["inputs"]]
    given = [ck.p, ck.body, ck.u_hover] + [np.zeros(1)] * ck.flight.origin_inputs + [np.zeros(1), ck.x_hover]
    values = {n: (np.asarray(v, float) if np.size(v) > 1 else float(np.ravel(v)[0])) for n, v in zip(names, given)}
    try:
        validation.check("flight_dynamics", entry["inputs"], values)
    except ValueError as exc:
        raise StabilityError(f"a wingbeat period of {ck.period:.6g} s ({factor:g} x the vehicle's) leaves the "
                             f"declared domains: {exc}") from None


def analyse(craft: Craft, factors=FACTORS, largest_factor: float = 16.0, confirm: bool = True, progress=None,
            timed: bool = True) -> dict:
    """The periodic orbit and its multipliers at the vehicle's period, against exp(T lambda) at each period
    of `factors`, the frontier for both gains, the confirming flights and the Jacobian's cost by
    sensitivities and by central differences (timed=False: their agreement only, each computed once)."""
    say = progress or (lambda message: None)
    for k in (min(factors), largest_factor):
        check_period(craft, k)
    try:
        d = lqr(craft)
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise StabilityError(f"the averaged hover of {craft.name} cannot be stabilised: {exc}") from None
    if d.rank < 12:
        raise StabilityError(f"the averaged hover of {craft.name} is not controllable (rank {d.rank} of 12): "
                             f"held {', '.join(d.held)}")
    say("the periodic orbit and its multipliers at T, T/2, ..., T/64")
    ours = floquet.against_averaging(craft, d, factors)
    o = ours["runs"][0]["orbit"]
    orbit = {"newton_steps": o.newton_steps, "residual": o.residual, "state": dict(zip(o.names, map(float, o.state))),
             "by_order": [{"order": list(k), "multipliers": _complex(mu), "spectral_radius": float(abs(mu[0]))}
                          for k, mu in o.multipliers.items()],
             "growth_per_wingbeat": o.radius}
    runs = [{"factor": r["factor"], "period_s": r["period_s"], "predicted": _complex(r["predicted"]),
             "moves_clocks_apart": [bool(c) for c in r["coupled"]],
             "matched": [_complex(pair) for pair in r["matched"].values()], "growth_per_wingbeat": r["orbit"].radius,
             "largest_difference": r["largest_difference"], "by_modes": r["by_modes"]}
            for r in ours["runs"]]
    periods = [r["period_s"] for r in runs]

    def fits(diffs) -> dict:
        return {span: fitted_order(periods[at], diffs[at]) for span, at in SPANS.items()}

    orders = {**fits([r["largest_difference"] for r in runs]), "predicted": ours["predicted_order"],
              "by_modes": {kind: {**fits([r["by_modes"][kind] for r in runs]), "predicted": v["predicted_order"]}
                           for kind, v in ours["by_modes"].items()}}
    frontiers = {}
    for kind in ("fixed", "redesigned"):
        say(f"the frontier, gain {kind}")
        frontiers[kind] = floquet.frontier(craft, d, kind, largest_factor)
    flights = []
    edge = frontiers["fixed"]["frontier"]
    if confirm and edge is not None:
        for k in (edge["factor"] * (1 - CONFIRM_MARGIN), edge["factor"] * (1 + CONFIRM_MARGIN)):
            say(f"a confirming flight at {k:.3g} T")
            try:
                flights.append(floquet.confirm(craft, d, k, CONFIRM_WINGBEATS))
            except FlightError as exc:
                flights.append({"factor": k, "diverged": str(exc), "converges": False})
    say("the monodromy matrix by sensitivities against central differences")
    return {"paper": craft.paper, "vehicle": craft.name, "period_s": craft.period,
            "map": {"state": list(o.names), "event_orders": [list(k) for k in o.monodromies]},
            "orbit": orbit, "growth_per_wingbeat": o.radius,
            "against_averaging": {"runs": runs, "fitted_order": orders,
                                  "poles_rad_s": _complex(d.poles)},
            "frontier": frontiers, "confirming_flights": flights,
            "jacobian_cost": jacobian_cost(craft, d, o, repeats=3 if timed else 0)}


def best_of(f, repeats: int):
    """(the least seconds of `repeats` calls of f, after one untimed call that builds what it needs, and
    f's last result); no seconds (None) for repeats = 0."""
    out = f()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return (min(times) if times else None), out


def jacobian_cost(craft: Craft, d, o: floquet.Orbit, repeats: int = 3) -> dict:
    """Seconds for the monodromy matrix by forward sensitivities and by central differences of the same
    map at the orbit o (the best of `repeats`, after one untimed call that builds each), and the largest
    difference between the two relative to the matrix's largest entry."""
    from .wingbeat_map import WingbeatMap

    m = WingbeatMap(craft, floquet.Gain(d.K, d.M), floquet.orders(craft)[0])
    base = m.nudged(o.state)
    t_sens, J = best_of(lambda: m.jacobian(o.state), repeats)
    t_cd, Jc = best_of(lambda: m.central_differences(base), repeats)
    return {"sensitivities_s": t_sens, "central_differences_s": t_cd, "ratio": t_cd / t_sens if repeats else None,
            "state_size": len(o.state), "largest_difference": float(np.max(np.abs(J - Jc)) / np.max(np.abs(J)))}
