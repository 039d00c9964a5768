"""The stability backend: the Floquet analysis of each hovering model's closed loop (simulator/stability.py)
at its first vehicle, flown on the CasADi functions of the same tree, as catalogue entries (the periodic
orbit, the multipliers, the frontier) whose checks hold or stop the regeneration, and as the data the
report's figures draw. It writes nothing of its own: the catalogue and the report emitters, which need it,
carry its entries (the measured numbers stay out of generated/: `flapsym stability --json` has them)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from flapsym.codegen.pipeline import Context, VerificationFailed, emitter

from .entries import LARGEST_FACTOR, entries_of


@dataclass(frozen=True)
class Stability:
    """One model's analysis: its vehicle's name, analyse()'s result and the catalogue entries of it."""
    paper: str
    vehicle: str
    result: dict
    entries: list


@emitter("stability", needs=("casadi",), kept=True)  # about 30 s: `flapsym report` takes the cached one
def emit(out: Path, ctx: Context, casadi: Path) -> dict[str, Stability]:
    """paper -> its Stability, for every model of the run that hovers and whose flight functions are in
    the directory `casadi`; a failed check raises VerificationFailed (nothing is written)."""
    from flapsym.simulator.craft import FlightError, craft
    from flapsym.simulator.stability import StabilityError, analyse

    from ..report.figures import first_vehicle
    from ..report.flight_figures import has_functions

    found = {}
    for paper in sorted(ctx.catalogues):
        if not has_functions(paper, casadi):
            continue
        vehicle = first_vehicle(paper, ctx.vehicles)
        c = craft(paper, vehicle, casadi)
        try:
            result = analyse(c, largest_factor=LARGEST_FACTOR, timed=False)
        except (FlightError, StabilityError) as exc:  # no periodic orbit; a hover that cannot be stabilised
            raise VerificationFailed(f"{paper} ({vehicle.name}): the Floquet analysis failed: {exc}") from None
        entries = entries_of(result, len(c.flight.wings))
        failed = [f"{e.id}: {k.name}" for e in entries for k in e.checks if not k.passed]
        if failed:
            raise VerificationFailed(f"{paper} ({vehicle.name}): the Floquet analysis failed " + "; ".join(failed))
        found[paper] = Stability(paper, vehicle.name, result, entries)
    return found
