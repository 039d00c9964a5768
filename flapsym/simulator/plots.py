"""The flight pictures, drawn on a Matplotlib Figure: the report's PDFs (codegen/backends/report/flight_figures.py)
and `flapsym simulate --plots DIR`'s PNGs (build output, never in generated/) are the same drawings.

Every plotted datum goes on a grid of exact powers of two first (runtime.figure_style.on_panel_grid,
on_log_grid; the hover flights' on a coarser one, _hover_grid) and every printed slope is rounded to two
decimals: the integrators' last bits differ between machines, the committed PDFs must not.
"""
from __future__ import annotations

import math
import re
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullLocator

from flapsym.runtime.figure_style import FEEDBACK_BITS, FEEDBACK_FLOOR_BITS, new_figure, on_log_grid, on_panel_grid, style
from flapsym.runtime.models import model
from .flights import Flight, error_states, fly_all
from .hover import FACTORS, PERTURBATIONS, design, summary
from .hover import PREDICTED as RESIDUAL_ORDER
from .open_loop import QUANTITIES, Run, fitted_order
from .craft import Craft, FlightError

# each period as a fraction of the nominal T
PERIOD_NAMES = {1.0: "T", 0.5: "T/2", 0.25: "T/4", 0.125: "T/8"}
# the error state's blocks: name, unit, scale from SI, rows of (dp, dv, dtheta, domega)
PANELS = (("position", "mm", 1e3, slice(0, 3)), ("velocity", "mm/s", 1e3, slice(3, 6)),
          ("attitude", "deg", 180 / math.pi, slice(6, 9)), ("rate", "rad/s", 1.0, slice(9, 12)))
UNITS = {"position": "m", "velocity": "m/s", "attitude": "rad", "rate": "rad/s"}
# open loop's measures: key, marker and line, name in the figure's legend
MEASURES = (("largest", "o-", "largest"), ("drift", "s--", "drift"), ("oscillation", "^-", "oscillation"),
            ("drift_from_transformed_start", "D:", "drift from the transformed start"))
# the margins of a 2 x 2 figure (a fixed layout: constrained layout would draw each figure twice)
GRID_2X2 = dict(left=0.115, right=0.985, bottom=0.09, top=0.98, wspace=0.3, hspace=0.08)
ZOOM_WINGBEATS = 2  # the limit cycle's zoom: the last nominal wingbeats of each hover flight
CYCLE_BLOCKS = ("velocity", "rate")  # the blocks whose residual the oscillation sets within a short flight


def slope(value: float) -> str:
    """A fitted order as printed in a figure: two decimals, so that its last bits never show."""
    return f"{value:.2f}"


def _hover_grid(arrays) -> list[np.ndarray]:
    """A hover panel's linear data on the feedback's coarser grid (runtime.figure_style.FEEDBACK_BITS)."""
    return on_panel_grid(arrays, FEEDBACK_BITS)


def _hover_log_grid(values) -> np.ndarray:
    return on_log_grid(values, FEEDBACK_BITS, FEEDBACK_FLOOR_BITS)


def _period_name(factor: float) -> str:
    return PERIOD_NAMES.get(factor, f"{factor:g} T")


def _log_axis(axis, *values) -> None:
    """Ticks labelled in plain text (%g), no minor ticks: no mathtext and a tenth of the tick artists to
    lay out, most of a log axis's drawing time. Data within two decades get 1, 2, 5 in each decade."""
    shown = np.concatenate([np.ravel(v) for v in values])
    shown = shown[shown > 0]
    narrow = shown.size and math.log10(shown.max() / shown.min()) < 2
    axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0) if narrow else (1.0,)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_locator(NullLocator())


def _period_axis(ax, periods, factors) -> None:
    """A log axis of wingbeat periods ticked at the periods flown, each named as a fraction of T."""
    ax.xaxis.set_major_locator(FixedLocator(list(periods)))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, i: _period_name(factors[i]) if i is not None else ""))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xlabel("wingbeat period")


# ------------------------------------------------------------------------------------------ open loop

def trajectories(fig, run: Run, q_hover) -> None:
    """The flapping (solid) against the averaged (dashed) model at one period: each block of the error
    state about hover (the attitude as its rotation vector from the hover attitude) against time."""
    flapping, averaged = error_states(run.states.T, q_hover), error_states(run.averaged.T, q_hover)
    t = on_panel_grid([run.times * 1e3])[0]
    axes = fig.subplots(2, 2, sharex=True, gridspec_kw=dict(left=0.09, right=0.985, bottom=0.1, top=0.9,
                                                           wspace=0.25, hspace=0.1))
    for ax, (name, unit, scale, rows) in zip(axes.flat, PANELS):
        lines = on_panel_grid([x[:, k] * scale for x in (flapping, averaged) for k in range(rows.start, rows.stop)])
        for k in range(3):
            ax.plot(t, lines[k], color=f"C{k}", linewidth=0.7)
            ax.plot(t, lines[3 + k], color=f"C{k}", linestyle="--", linewidth=1.1)
        ax.set_ylabel(f"{name} ({unit})")
    for ax in axes[1]:
        ax.set_xlabel("time (ms)")
    handles = [Line2D([], [], color=f"C{k}", label=c) for k, c in enumerate("xyz")]
    handles += [Line2D([], [], color="0.3", linewidth=0.7, label="flapping"),
                Line2D([], [], color="0.3", linestyle="--", label="averaged")]
    fig.legend(handles=handles, loc="upper center", ncols=5, bbox_to_anchor=(0.5, 1.0))


LEGEND_SHARE = 0.5  # of a convergence panel's height, its slopes' legend with the title and margins


def _room_below(ax, shown, periods) -> None:
    """The log y-limits: the data with a 5 % margin, the bottom lowered until every value at the two
    longest periods lies above the lower-right legend (the lines rise with T, the corner is theirs)."""
    values = np.concatenate([np.ravel(v) for v in shown])
    right = np.concatenate([np.asarray(v)[np.asarray(periods) >= sorted(periods)[-2]] for v in shown])
    lo, hi = np.log10(values[values > 0].min()), np.log10(values.max())
    top = hi + 0.05 * (hi - lo)
    bottom = min(lo - 0.05 * (hi - lo), (np.log10(right[right > 0].min()) - LEGEND_SHARE * top) / (1 - LEGEND_SHARE))
    ax.set_ylim(10.0 ** bottom, 10.0 ** top)


def convergence(fig, m: dict) -> None:
    """Per quantity, its largest deviation, drift, oscillation and drift from the transformed start
    against T on log-log axes, each with its fitted slope and the order averaging predicts."""
    periods = on_log_grid(np.asarray(m["periods_s"]) * 1e3)
    factors = [round(p / m["periods_s"][0], 6) for p in m["periods_s"]]  # 0.5, not 0.5 + an ulp
    # the measures named once above the panels; each panel's legend gives their slopes only, small
    # enough for the corner below the lines (they rise with T)
    axes = fig.subplots(2, 2, sharex=True, gridspec_kw={**GRID_2X2, "top": 0.91})
    for ax, q in zip(axes.flat, QUANTITIES):
        shown = []
        for measure, marker, _ in MEASURES:
            v = m["measures"][f"{q}_{measure}"]
            shown.append(on_log_grid(v["values"]))
            ax.loglog(periods, shown[-1], marker, markersize=3.5,
                      label=f"{slope(v['fitted_order'])} ({v['predicted_order']})")
        ax.set_ylabel(f"{q} deviation ({UNITS[q]})")
        ax.legend(loc="lower right", title="slope (predicted)", title_fontsize=7, fontsize=7, labelspacing=0.25,
                  borderpad=0.3)
        _room_below(ax, shown, periods)
        _log_axis(ax.yaxis, *shown)
        _period_axis(ax, periods, factors)
    for ax in axes[0]:
        ax.set_xlabel("")
    fig.legend(handles=[Line2D([], [], color=f"C{k}", linestyle=marker.lstrip("osD^"), marker=marker[0],
                               markersize=3.5, label=name) for k, (_, marker, name) in enumerate(MEASURES)],
               loc="upper center", ncols=len(MEASURES), bbox_to_anchor=(0.5, 1.0))


# ------------------------------------------------------------------------------------------ hover

@dataclass
class HoverTrace:
    """One hover flight: its period (a fraction `factor` of the nominal), the error state at every sample
    and each block's residual limit cycle (hover.summary: the largest error over the last 20 wingbeats)."""
    factor: float
    period: float
    nominal_period: float
    times: np.ndarray
    errors: np.ndarray
    residual: dict
    label: str = ""  # the legend's (the period's name if empty)


def hover_traces(craft: Craft, wingbeats: int, factors=FACTORS, e0=PERTURBATIONS[0]) -> list[HoverTrace]:
    """The perturbation e0 flown under the hover feedback at each period of `factors` for `wingbeats`
    nominal wingbeats, all flights together (as hover.measure flies them)."""
    scaled = [craft.scaled(k) for k in factors]
    flights = fly_all([Flight(ck, design(ck), np.asarray(e0, float), int(round(wingbeats / k)))
                       for k, ck in zip(factors, scaled)])
    failed = [f.failure for f in flights if f.failure]
    if failed:
        raise FlightError(f"a hover flight diverged: {failed[0]}")
    out = []
    for k, f in zip(factors, flights):
        times, errors, estimates, starts = f.record()
        s = summary(times, errors, estimates, starts, f.craft.period, state_scale=f.craft.weights["state"])
        out.append(HoverTrace(k, f.craft.period, craft.period, times, errors, s["residual"]))
    return out


def _largest_per_wingbeat(trace: HoverTrace, rows: slice) -> tuple[np.ndarray, np.ndarray]:
    """(the end of each nominal wingbeat, the largest error norm of the block over it): the transient
    without its oscillation's every sample (thousands of wingbeats at T/4)."""
    norm = np.linalg.norm(trace.errors[:, rows], axis=1)
    beats = int(round(trace.times[-1] / trace.nominal_period))
    # a sample at a wingbeat start (on a bin's edge, give or take an ulp) counts in the wingbeat it starts
    which = np.minimum(np.floor(trace.times / trace.nominal_period + 1e-6).astype(int), beats - 1)
    largest = np.full(beats, -np.inf)
    np.maximum.at(largest, which, norm)
    return np.arange(1, beats + 1) * trace.nominal_period, largest


def hover_transient(fig, traces: list[HoverTrace]) -> None:
    """Each block's error norm (the largest over each nominal wingbeat) against time, at each period."""
    axes = fig.subplots(2, 2, sharex=True, gridspec_kw=GRID_2X2)
    for ax, (name, unit, scale, rows) in zip(axes.flat, PANELS):
        shown = []
        for i, tr in enumerate(traces):
            t, largest = _largest_per_wingbeat(tr, rows)
            shown.append(_hover_log_grid(largest * scale))
            ax.semilogy(_hover_grid([t])[0], shown[-1], color=f"C{i}", label=tr.label or _period_name(tr.factor),
                        linestyle="--" if tr.label and i else "-")  # two runs of one flight: the second dashed
        ax.set_ylabel(f"|{name} error| ({unit})")
        _log_axis(ax.yaxis, *shown)
    axes[0, 0].legend(loc="upper right")
    for ax in axes[1]:
        ax.set_xlabel("time (s)")


def limit_cycle(fig, traces: list[HoverTrace]) -> None:
    """The residual limit cycle: the velocity and rate error norms over the flights' last nominal
    wingbeats at each period, and each block's residual against T with its fitted slope."""
    axes = fig.subplots(1, 3, gridspec_kw=dict(left=0.075, right=0.99, bottom=0.17, top=0.97, wspace=0.38))
    for ax, name in zip(axes[:2], CYCLE_BLOCKS):
        _, unit, scale, rows = next(p for p in PANELS if p[0] == name)
        top = 0.0
        for i, tr in enumerate(traces):
            # from the wingbeat start ZOOM_WINGBEATS before the end, included whatever its last bit
            late = tr.times >= tr.times[-1] - (ZOOM_WINGBEATS + 1e-6) * tr.nominal_period
            t = (tr.times[late] - tr.times[-1]) * 1e3
            norm = np.linalg.norm(tr.errors[late][:, rows], axis=1) * scale
            t, norm = _hover_grid([t])[0], _hover_grid([norm])[0]
            ax.plot(t, norm, color=f"C{i}", linewidth=0.8, label=_period_name(tr.factor))
            top = max(top, float(norm.max()))
        ax.set_ylim(0.0, 1.35 * top)  # room for the legend above the cycles
        ax.set_ylabel(f"|{name} error| ({unit})")
        ax.set_xlabel("time before the end (ms)")
    axes[0].legend(loc="upper center", ncols=3)
    ax = axes[2]
    periods = [tr.period for tr in traces]
    at = on_log_grid(np.asarray(periods) * 1e3)
    shown = []
    for name, marker in zip(CYCLE_BLOCKS, "os"):
        values = [tr.residual[name] for tr in traces]
        shown.append(on_log_grid(values, FEEDBACK_BITS))
        ax.loglog(at, shown[-1], marker + "-", markersize=3.5,
                  label=f"{name} ({UNITS[name]}): {slope(fitted_order(periods, values))} ({RESIDUAL_ORDER[name]})")
    ax.set_ylabel("residual limit cycle")
    ax.legend(loc="center", title="slope (predicted)", title_fontsize=7)  # between the two blocks' decades
    _log_axis(ax.yaxis, *shown)
    _period_axis(ax, at, [tr.factor for tr in traces])


# ------------------------------------------------------------------------------------------ --plots

SIZES = {"trajectories": (6.3, 4.4), "convergence": (6.3, 4.7), "hover-transient": (6.3, 4.2),
         "hover-limit-cycle": (6.3, 2.4)}
DRAWINGS = {"trajectories": lambda fig, c, m, traces: trajectories(fig, m["runs"][0], c.x_hover[6:10]),
            "convergence": lambda fig, c, m, traces: convergence(fig, m),
            "hover-transient": lambda fig, c, m, traces: hover_transient(fig, traces),
            "hover-limit-cycle": lambda fig, c, m, traces: limit_cycle(fig, traces)}


def draw(name: str, craft: Craft, m: dict | None = None, traces: list[HoverTrace] | None = None):
    """The figure `name` (a key of DRAWINGS) of an open-loop measurement m or hover traces, in the
    report's style: the caller saves it (PDF for the report, PNG for --plots) within style()."""
    fig = new_figure(*SIZES[name], layout=None)
    DRAWINGS[name](fig, craft, m, traces)
    return fig


# what each --plots figure shows, in its title after the paper and the vehicle
SCENARIO_TITLES = {"trajectories": "open loop at T, the flapping (solid) against the averaged model (dashed)",
                   "convergence": "open loop, each deviation against the wingbeat period",
                   "hover-transient": "hover under the LQR, the first nominal perturbation at T, T/2, T/4",
                   "hover-limit-cycle": "hover under the LQR, the residual limit cycle at T, T/2, T/4",
                   "hover-processor": "hover under the generated controller, on the host (double) and the "
                                      "Cortex-M4 (float)"}


def save_png(fig, path: Path, craft: Craft, stem: str, name: str) -> None:
    """The figure as a PNG titled with the paper (its model and citation), the vehicle and the scenario,
    the title above the drawing (the report's PDFs, captioned by the report, have none)."""
    vehicle = f"{craft.name} ({stem}.toml)" if stem else craft.name
    citation = textwrap.fill(model(craft.paper).citation, 110)
    fig.suptitle(f"{craft.paper}, {vehicle}: {SCENARIO_TITLES[name]}\n{citation}", y=1.0, va="bottom", fontsize=7.5)
    fig.savefig(path, dpi=150, bbox_inches="tight", pad_inches=0.05)  # the canvas grown to hold the title


def _pngs(directory: Path, craft: Craft, names, m=None, traces=None, stem: str = "") -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    with style():
        for name in names:
            paths.append(directory / png_name(craft, stem, name))
            save_png(draw(name, craft, m, traces), paths[-1], craft, stem, name)
    return paths


def png_name(craft: Craft, stem: str, name: str) -> str:
    """<paper>-<vehicle file's stem>-<name>.png: two papers' or vehicles' runs into one directory do not
    overwrite each other (the stem defaults to the vehicle's name, lower case)."""
    vehicle = stem or re.sub(r"[^a-z0-9]+", "-", craft.name.lower()).strip("-")
    return f"{craft.paper}-{vehicle}-{name}.png"


def processor_plots(directory: Path, craft: Craft, traces: list[HoverTrace], stem: str = "") -> list[Path]:
    """<paper>-<vehicle>-hover-processor.png: the hover transient with the generated controller on the
    host (double) and on the Cortex-M4 (float), hover_on_processor.fly's traces."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / png_name(craft, stem, "hover-processor")
    with style():
        fig = new_figure(*SIZES["hover-transient"], layout=None)
        hover_transient(fig, traces)
        save_png(fig, path, craft, stem, "hover-processor")
    return [path]


def open_loop_plots(directory: Path, craft: Craft, m: dict, stem: str = "") -> list[Path]:
    """<paper>-<vehicle>-trajectories.png: the instantaneous against the averaged model at the nominal period;
    -convergence.png: each deviation against T on log-log axes with its fitted slope, the drift from
    the common start and from the transformed one among them."""
    return _pngs(directory, craft, ("trajectories", "convergence"), m=m, stem=stem)


def hover_plots(directory: Path, craft: Craft, wingbeats: int = 150, stem: str = "") -> list[Path]:
    """<paper>-<vehicle>-hover-transient.png, -hover-limit-cycle.png: the first nominal perturbation flown at T, T/2, T/4
    for `wingbeats` nominal wingbeats."""
    return _pngs(directory, craft, ("hover-transient", "hover-limit-cycle"), traces=hover_traces(craft, wingbeats),
                 stem=stem)
