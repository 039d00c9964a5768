"""The report's flight section: per paper, the flapping vehicle against its averaged model, flown by the
simulator (simulator) on the CasADi functions of the tree being written, drawn by simulator/plots.py.

The runs are short, so that a cold `flapsym regenerate` stays quick (about 15 s of CPU for both papers):
open loop over OPEN_LOOP_WINGBEATS nominal wingbeats at T to T/8 (the averaged model from the common
and from the transformed start); hover from the first nominal perturbation only, at T, T/2, T/4, over
the model's report_hover_wingbeats, and no batch. `flapsym simulate` flies the full scenarios. The text
says what is flown and what averaging predicts, never what was measured: another machine's integrator
differs in the last bits.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from flapsym.runtime.figure_style import save_pdf, style
from flapsym.runtime.models import flying, model

from .figures import ReportFigure, first_vehicle
from .text import number

OPEN_LOOP_WINGBEATS = 10
# the hover flights' length is the model's (FlightDescription.report_hover_wingbeats): long enough for
# velocity and rate to settle into their limit cycle; position and attitude need 150 (`flapsym simulate`)
FIGURES = ("trajectories", "convergence", "hover-transient", "hover-limit-cycle")


@dataclass(frozen=True)
class FlightSection:
    """One paper's part of the flight section: what is flown (LaTeX) and its figures."""

    paper: str
    scenario: str
    figures: list[ReportFigure]


def has_functions(paper: str, functions: Path) -> bool:
    return paper in flying() and model(paper).flight.hovers and all((functions / f"{paper}_{name}.casadi").exists()
                                   for name in ("flight_dynamics", "averaged_flight_dynamics"))


def _vehicle(paper: str, vehicles: dict | None):
    return first_vehicle(paper, vehicles)


def fly(paper: str, vehicles: dict | None, functions: Path):
    """(craft, open-loop measurement, hover traces) of the paper's vehicle on the functions in `functions`."""
    from flapsym.simulator import open_loop
    from flapsym.simulator.plots import hover_traces
    from flapsym.simulator.craft import craft

    c = craft(paper, _vehicle(paper, vehicles), functions)
    m = open_loop.measure(c, wingbeats=OPEN_LOOP_WINGBEATS)
    traces = hover_traces(c, model(paper).flight.report_hover_wingbeats)
    return c, m, traces


def draw(paper: str, out_dir: Path, c, m: dict, traces) -> list[str]:
    """The four PDFs below out_dir/figures; their paths relative to out_dir."""
    from flapsym.simulator import plots

    paths = []
    with style():
        for name in FIGURES:
            paths.append(f"figures/{paper}-flight-{name}.pdf")
            save_pdf(plots.draw(name, c, m, traces), out_dir / paths[-1])
    return paths


def _tuple(values, scale: float = 1.0) -> str:
    return "(" + ", ".join(number(v * scale) for v in values) + ")"


def _offsets(paper: str) -> str:
    return model(paper).flight.open_loop_offset_tex(number)


def _orders(column: int) -> str:
    """The open-loop orders of one measure (open_loop.PREDICTED's column), as words."""
    from flapsym.simulator.open_loop import PREDICTED, QUANTITIES

    by_order: dict[int, list[str]] = {}
    for q in QUANTITIES:
        by_order.setdefault(PREDICTED[q][column], []).append(q)
    if len(by_order) == 1:
        return f"{next(iter(by_order))} for all four"
    return ", ".join(f"{order} in {' and '.join(qs)}" for order, qs in sorted(by_order.items(), reverse=True))


def section(paper: str, out_dir: Path, vehicles: dict | None, functions: Path) -> FlightSection | None:
    """The paper's flight part, its figures written below out_dir; None without its flight functions."""
    if not has_functions(paper, functions):
        return None
    c, m, traces = fly(paper, vehicles, functions)
    return flight_section(paper, out_dir, _vehicle(paper, vehicles), c, m, traces)


def flight_section(paper: str, out_dir: Path, vehicle, c, m: dict, traces) -> FlightSection:
    """The figures of the flights flown (fly()) drawn below out_dir, and the text: the scenario and the
    captions, from the scenario's constants and the vehicle alone (never from what the flights measured)."""
    import inspect

    from flapsym.simulator.hover import PERTURBATIONS, PREDICTED, summary
    from flapsym.simulator.integrate import TOLERANCE
    from flapsym.simulator.plots import CYCLE_BLOCKS, ZOOM_WINGBEATS

    paths = draw(paper, out_dir, c, m, traces)
    v = vehicle
    period = number(c.period * 1e3, 3)
    e0 = PERTURBATIONS[0]
    tail = inspect.signature(summary).parameters["tail_wingbeats"].default
    scenario = (
        r"The %s vehicle (\texttt{vehicles/%s}) at its hover trim, wingbeat period $T = %s$\,ms; both models "
        r"integrated by CVODES (Adams, absolute and relative tolerance $%s$) from one kink to the next. "
        r"Open loop: from rest at the hover attitude, the hover inputs plus %s, over %d nominal wingbeats; the "
        r"averaged model flown once more from the transformed start $x(0) - w(x(0), 0)$, $w(x, t)$ the "
        r"zero-mean antiderivative in $t$ of the flapping part $\tilde f = f - \bar f$ of the dynamics at the "
        r"fixed state (each wingbeat clock's own, summed; Gauss--Legendre between kinks). "
        r"Hover: from the perturbation $\delta p = %s$\,mm, $\delta v = 0$, $\delta\theta = %s^\circ$, "
        r"$\delta\omega = %s$\,rad/s, under the LQR of the averaged model linearised at hover (with "
        r"integral action on position), through %s, over %d nominal wingbeats."
        % (v.name, v.file.replace("_", r"\_"), period, number(TOLERANCE), _offsets(paper), OPEN_LOOP_WINGBEATS,
           _tuple(e0[0:3], 1e3), _tuple(e0[6:9], 180 / math.pi), _tuple(e0[9:12]), model(paper).flight.allocation_tex,
           model(paper).flight.report_hover_wingbeats))
    captions = [
        r"\texttt{%s}, open loop at $T = %s$\,ms: the flapping vehicle (\texttt{flight\_dynamics}, solid) "
        r"against its averaged model (\texttt{averaged\_flight\_dynamics}, dashed), from the same state with "
        r"the same inputs; the state about hover, the attitude as the rotation vector from the hover "
        r"attitude, its $x$, $y$, $z$ components by colour. The flapping path oscillates about the averaged "
        r"one within each wingbeat, and its wingbeat mean, which starts $O(T)$ away, drifts from it."
        % (paper, period),
        r"\texttt{%s}, open loop: the deviation of the flapping vehicle from its averaged model at $T$, "
        r"$T/2$, $T/4$, $T/8$ (the averaged wrench held fixed), over the same time: the largest over the run, "
        r"the drift (the largest at the wingbeat starts) and the oscillation about the drift's trend; and the "
        r"drift from the transformed start, the averaged model started at $x(0) - w(x(0), 0)$ against the "
        r"flapping state less its oscillation, $x - w(x, t)$, at the wingbeat starts. Each panel's legend gives, "
        r"in the order of the measures above, the least-squares slope on its axes and, in brackets, the order "
        r"averaging predicts "
        r"(\texttt{simulator/open\_loop.py}): for the largest deviation %s, for the drift %s, for the "
        r"oscillation %s, for the drift from the transformed start %s. The drifts, read at the wingbeat "
        r"starts only, are the least precise over a run this short."
        % (paper, _orders(0), _orders(1), _orders(2), _orders(3)),
        r"\texttt{%s}, hover: the flights from the perturbation at $T$, $T/2$, $T/4$ (the averaged wrench "
        r"held fixed), the feedback designed on the averaged model at each period; each block's error "
        r"norm, the largest over each nominal wingbeat. The transient is the averaged closed loop's; what "
        r"remains is the limit cycle the flapping drives, smaller at the shorter periods." % paper,
        r"\texttt{%s}, hover: the residual limit cycle of those flights. Left, the %s error norms over "
        r"their last %d nominal wingbeats; right, the residual (the largest error over each flight's last "
        r"%d wingbeats) against $T$, with its least-squares slope and, in brackets, the predicted order "
        r"(\texttt{simulator/hover.py}). Position and attitude, predicted order %s, are still "
        r"settling after a flight this short; \texttt{flapsym simulate -{}-scenario hover} measures their "
        r"orders over 150 wingbeats."
        % (paper, " and ".join(CYCLE_BLOCKS), ZOOM_WINGBEATS, tail, PREDICTED["position"]),
    ]
    return FlightSection(paper, scenario, [ReportFigure(p, cap) for p, cap in zip(paths, captions)])
