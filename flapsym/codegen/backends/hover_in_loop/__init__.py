"""The hover_in_loop backend: each generated hover controller of the tree flown in the loop, built for
the host in double and in float (simulator/host_controller.py: the float build is the Cortex-M4's
arithmetic, without QEMU or the Arm toolchain), on the CasADi functions of the same tree, for the
report's controller figures. It writes nothing of its own; the flights are kept with the cached tree, so
that `flapsym report` takes them instead of flying again."""
from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

from flapsym.codegen.pipeline import Context, VerificationFailed, emitter

SAMPLE_RATE = 2000.0  # Hz: the samples the controller is fed, as `flapsym simulate --controller` has by default
LABELS = ("host, double", "float build")


@dataclass(frozen=True)
class InLoop:
    """One vehicle's hover flown with its controller in double and in float (plots.HoverTrace each)."""
    key: str
    paper: str
    wingbeats: int
    sample_rate: float
    traces: tuple
    libm: tuple  # the C library functions the controller calls, beside sqrt and fabs (exact in IEEE arithmetic)


def libm_calls(source: str) -> tuple[str, ...]:
    """The C library functions a generated source calls, besides sqrt and fabs: where a float build on
    another C library may round differently."""
    from ..c.printer import MATH_MACROS

    return tuple(sorted(name for name, macro in MATH_MACROS.items() if name != "Abs" and f"{macro}(" in source))


@emitter("hover_in_loop", needs=("c", "casadi"), kept=True)
def emit(out: Path, ctx: Context, c, casadi: Path) -> dict[str, InLoop]:
    """vehicle key -> its flights, for every hovering vehicle of the C library whose model's flight
    functions are in `casadi`; a flight that diverges raises VerificationFailed (nothing is written)."""
    from flapsym.runtime.models import model
    from flapsym.simulator.craft import craft
    from flapsym.simulator.flights import fly_all
    from flapsym.simulator.hover import PERTURBATIONS, design
    from flapsym.simulator.host_controller import BuiltController, build
    from flapsym.simulator.plots import HoverTrace
    from flapsym.simulator.software_in_loop import GeneratedFlight

    from ..report.flight_figures import has_functions

    found = {}
    with tempfile.TemporaryDirectory(prefix="flapsym-hover-in-loop-") as work:
        for ctl in sorted(c.controllers, key=lambda k: k.key):
            if not has_functions(ctl.paper, casadi):
                continue
            vehicle = craft(ctl.paper, ctl.vehicle, casadi)
            wingbeats = model(ctl.paper).flight.report_hover_wingbeats
            controllers = [BuiltController(build(Path(work), ctl.key, c.directory, single)) for single in (False, True)]
            flights = [GeneratedFlight(vehicle, design(vehicle), PERTURBATIONS[0], wingbeats, sample_rate=SAMPLE_RATE,
                                       controller=k) for k in controllers]
            fly_all(flights)
            for f in flights:
                if f.failure:
                    raise VerificationFailed(f"{ctl.key}: the hover with its generated controller diverged: {f.failure}")
            traces = []
            for f, label in zip(flights, LABELS):
                t, e, *_ = f.record()
                traces.append(HoverTrace(1.0, vehicle.period, vehicle.period, t, e, {}, label))
            source = (c.directory / "src" / f"{ctl.key}_hover.c").read_text()
            found[ctl.key] = InLoop(ctl.key, ctl.paper, wingbeats, SAMPLE_RATE, tuple(traces), libm_calls(source))
    return found
