"""The Floquet analysis as catalogue entries: what each check asks, with the tolerance it is decided on, and
the verdict; the measured figure of each check goes to `measured` (verify's kind of output, never into
generated/). A verdict is committed only where it stands far from its threshold on every machine (the
integration at 1e-10 moves the figures by about 1e-6 of their size)."""
from __future__ import annotations

from flapsym.derivation.catalogue import Check, Entry, Table
from flapsym.simulator.floquet import NEWTON_TOLERANCE
from flapsym.simulator.stability import SPANS

LARGEST_FACTOR = 8.0  # the frontier searched up to 8 T (the shipped vehicles' are below 3 T)
ORDER_MARGIN = 0.2  # how near the fitted order must come to the predicted one (the issue's)
# sensitivities against central differences of the same map (test_floquet.py's bounds): the differences
# carry O(step^2) + O(tolerance / step); with two wing clocks the map is C^1, not C^2, where kinks cross
AGREEMENT = {1: 1e-6, 2: 1e-3}


def _text(x: float) -> str:
    return f"{x:.3g}"


def entries_of(result: dict, clocks: int) -> list[Entry]:
    """The entries of one vehicle's analysis (simulator/stability.analyse's result)."""
    return [_orbit(result, clocks), _multipliers(result), _frontier(result)]


def _orbit(r: dict, clocks: int) -> Entry:
    o, j = r["orbit"], r["jacobian_cost"]
    bound = AGREEMENT[min(clocks, 2)]
    return Entry(
        "floquet_orbit", "The periodic orbit of the flapping hover loop and its monodromy matrix", "definition",
        checks=[Check("Newton's method on the wingbeat map, from the averaged equilibrium, finds its fixed point "
                      "with the loop's inputs inside their limits", o["residual"] <= NEWTON_TOLERANCE,
                      "residual within 1e-8 of the state's scales in at most 30 steps",
                      f"{o['newton_steps']} steps, residual {o['residual']:.2e}"),
                Check("the monodromy matrix by CVODES's forward sensitivities equals central differences of the "
                      "same map", j["largest_difference"] <= bound,
                      f"steps of 1e-3 of each entry's scale; within {bound:.0e} of the matrix's largest entry",
                      f"{j['largest_difference']:.2e}")],
        note=f"Not in the papers. The hover loop of the flight section from one wingbeat start to the next "
             f"(simulator/wingbeat_map.py) at the {r['vehicle']} vehicle's period; its state: "
             f"{len(r['map']['state'])} entries; event orders: {len(r['map']['event_orders'])}.")


MODES = {None: "all", "phase_free": "keeping the wing clocks together", "phase_coupled": "moving them apart"}


def _period(factor: float) -> str:
    """A period as a fraction of the vehicle's: T, T/2, ..."""
    return "T" if factor == 1.0 else f"T/{1 / factor:g}"


def _multipliers(r: dict) -> Entry:
    runs = r["against_averaging"]["runs"]
    diffs = [run["largest_difference"] for run in runs]
    orders = r["against_averaging"]["fitted_order"]
    falls = all(b < a for a, b in zip(diffs, diffs[1:]))
    spans = [(key, ", ".join(_period(run["factor"]) for run in runs[at])) for key, at in SPANS.items()]
    kinds = [None] + (list(orders["by_modes"]) if len(orders["by_modes"]) > 1 else [])
    rows = []
    for kind in kinds:
        fit = orders if kind is None else orders["by_modes"][kind]
        rows += [[MODES[kind], span, str(fit["predicted"]),
                  "yes" if abs(fit[key] - fit["predicted"]) <= ORDER_MARGIN else "no"] for key, span in spans]
    return Entry(
        "floquet_multipliers", "The Floquet multipliers against the averaged design's exp(T lambda)", "definition",
        checks=[Check("the averaged design stabilises the flapping vehicle at its own wingbeat: the loop's growth "
                      "per wingbeat is below 1", r["growth_per_wingbeat"] < 1.0,
                      "the spectral radius, or with coinciding wing starts the growth of the loop switching "
                      "between their orders", _text(r["growth_per_wingbeat"])),
                Check("the multipliers approach exp(T lambda) of the averaged closed loop's poles: their largest "
                      f"difference falls at each halving of T from T to {_period(runs[-1]['factor'])}", falls,
                      "the multipliers paired with exp(T lambda) by least total distance, first those of the "
                      "modes that keep the wing clocks together", ", ".join(f"{d:.2e}" for d in diffs))],
        tables=[Table("Fitted order of the largest difference in T, against the order derived in "
                      "simulator/floquet.py (2; 1 for modes that move two wing clocks apart)",
                      ["modes", "periods", "predicted", f"within {ORDER_MARGIN}"], rows)],
        note="Not in the papers. The predicted orders are asymptotic: at the vehicle's own period the fastest "
             "modes' T |lambda| is about 0.3, so the fit over T..T/4 need not show them. With two wing clocks "
             "their relative timing is a slow state the averaged model has not; it moves and acts at O(1), so "
             "the modes that move the clocks apart tend to other poles and differ from exp(T lambda) by O(T) "
             "(simulator/floquet.py). `flapsym stability --json` gives the orders and multipliers to full "
             "precision.")


def _frontier(r: dict) -> Entry:
    checks, rows = [], []
    for kind, words in (("fixed", "the averaged design's gain held fixed"),
                        ("redesigned", "the gain redesigned at each period")):
        edge = r["frontier"][kind]["frontier"]
        rows.append([words, f"below {LARGEST_FACTOR:g} T (the figure)" if edge else f"beyond {LARGEST_FACTOR:g} T"])
    flights = r["confirming_flights"]
    if flights:
        slower, faster = (f for f in sorted(flights, key=lambda f: f["factor"]))
        checks.append(Check("flights of the instantaneous model confirm the fixed gain's frontier: at 0.9 times its "
                            "period the loop converges, at 1.1 times it does not", slower["converges"] and
                            not faster["converges"], "200 wingbeats each, from a tenth of the hover scenario's "
                            "first perturbation; converged when the wingbeat starts' successive differences fall a "
                            "hundredfold", f"{slower['converges']}, {faster['converges']}"))
    return Entry(
        "floquet_frontier", "The slowest wingbeat at which the averaged design still hovers", "definition",
        checks=checks, tables=[Table("Where the growth per wingbeat reaches 1 (force constants scaled with T^2, "
                                     "the averaged wrench fixed; a grid of four points a doubling from T, then the "
                                     "secant on the crossing)", ["gain", "frontier"], rows)],
        note="Not in the papers. The growth per wingbeat against the wingbeat period; the report's figure draws "
             "it, `flapsym stability --json` gives the frontier's period to full precision.")
