"""doman2009 figures: the split-cycle stroke over one wingbeat, and one wing's body wrench with its
cycle average, at a RoboFly-class vehicle hovering.

The vehicle comes from a vehicle file (vehicles/robofly.toml by default), whose every value carries its
unit and its source; the caption names the values that are assumed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import sympy as sp

from flapsym.derivation.doman2009 import allocation, cycle_average, forces, model, numeric, vehicle_values
from flapsym.derivation.doman2009 import symbols as s
from flapsym.runtime import locations, vehicle_files
from flapsym.runtime.figure_style import new_figure, on_grid, save_pdf
from flapsym.runtime.vehicle_files import VehicleFile

from .figures import ReportFigure, first_vehicle
from .text import number

SAMPLES = 1201  # per wingbeat: the kinks at the stroke reversals fall within one sample


@dataclass(frozen=True)
class DrawnVehicle:
    """A doman2009 vehicle file (vehicles/*.toml) as the figures use it, in SI units."""

    source: VehicleFile
    split_ratio: float = 0.15  # delta / omega_0 of the split-cycle example

    def __getattr__(self, key: str) -> float:
        aliases = {"mass": "mass", "g": "gravity", "wing_length": "wing_length", "chord": "max_chord",
                   "wing_break": "wing_break", "rho": "air_density", "fuselage_width": "hinge_width"}
        if key in aliases:
            return self.source.values[aliases[key]]
        raise AttributeError(key)

    def params(self) -> dict[sp.Symbol, float]:
        """The lumped parameter vector p from the file's geometry (Eqs 5, 7-9) and layout."""
        p = vehicle_values.parameters(self.source)
        return {sym: float(p[str(sym)]) for sym in s.PARAMS}

    def hover_frequency(self) -> float:
        """omega_0 in rad/s: both wings at delta = 0 lift the weight (allocation.hover_frequency)."""
        p = self.params()
        return float(allocation.hover_frequency().subs({s.k_L: p[s.k_L], s.A: p[s.A], s.m: self.mass,
                                                        s.g: self.g}))


ROBOFLY_CLASS = DrawnVehicle(vehicle_files.load(locations.VEHICLES / "robofly.toml"))


@lru_cache(maxsize=None)
def _stroke_function():
    phi, rate = model.stroke()
    return sp.lambdify((s.t, s.omega, s.delta, s.A, s.eta), [phi, rate], "numpy")


@lru_cache(maxsize=None)
def _wrench_functions():
    """Right wing: the instantaneous wrench on each stroke in (phi, phidot, p), and the average."""
    args = (s.phi, s.phidot) + tuple(s.PARAMS)
    up = sp.lambdify(args, list(forces.body_wrench("R", "U")), "numpy")
    down = sp.lambdify(args, list(forces.body_wrench("R", "D")), "numpy")
    average = sp.lambdify((s.omega_R, s.delta_R) + tuple(s.PARAMS), list(cycle_average.wing_average("R")),
                          "scipy")
    return up, down, average


def stroke_series(omega: float, delta: float, p: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, phi, phidot) over one wingbeat [0, 2 pi / omega]."""
    numeric.check("stroke", p=[p[k] for k in s.PARAMS], omega=omega, delta=delta, t=0.0)
    t = np.linspace(0.0, 2 * math.pi / omega, SAMPLES)
    phi, rate = _stroke_function()(t, omega, delta, p[s.A], p[s.eta])
    return t, on_grid(phi), on_grid(rate)


def wrench_series(omega: float, delta: float, p: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, wrench 6 x n, average 6) of the right wing over one wingbeat: X, Y, Z in N, L, M, N in N m."""
    t, phi, rate = stroke_series(omega, delta, p)
    up, down, average = _wrench_functions()
    pv = [p[k] for k in s.PARAMS]
    upstroke = t < math.pi / (omega - delta)
    rows = []
    for u_val, d_val in zip(up(phi, rate, *pv), down(phi, rate, *pv)):
        rows.append(np.where(upstroke, np.broadcast_to(u_val, t.shape), np.broadcast_to(d_val, t.shape)))
    mean = np.array([float(v) for v in average(omega, delta, *pv)])
    return t, np.array([on_grid(r) for r in rows]), np.array([on_grid(v) for v in mean])


def _cases(vehicle: DrawnVehicle) -> list[tuple[float, str]]:
    omega0 = vehicle.hover_frequency()
    return [(0.0, r"$\delta = 0$"), (vehicle.split_ratio * omega0,
                                     r"$\delta = %g\,\omega_0$" % vehicle.split_ratio)]


def _vehicle_caption(vehicle: DrawnVehicle, omega0: float) -> str:
    v = vehicle.source
    assumed = [k.replace("_", " ") for k, src in sorted(v.sources.items())
               if src.startswith("assumed") and not k.startswith("hover_")]  # the controller's weights: its section
    return (r"%s vehicle (vehicles/%s): $m = %s$\,mg, $R = %s$\,mm, $c = %s$\,mm, $b = %s$\,mm, "
            r"$\alpha = %s^\circ$, $\rho = %s$\,kg/m$^3$, $w = %s$\,mm, $A = %s$\,rad, $\eta = %s$\,rad "
            r"(assumed: %s); hover at $\omega_0 = %s$\,rad/s ($%s$\,Hz)."
            % (v.name, v.file.replace("_", r"\_"), number(v.values["mass"] * 1e6), number(v.values["wing_length"] * 1e3),
               number(v.values["max_chord"] * 1e3), number(v.values["wing_break"] * 1e3),
               number(v.values["angle_of_attack"]), number(v.values["air_density"]),
               number(v.values["hinge_width"] * 1e3), number(v.values["stroke_amplitude"]),
               number(v.values["stroke_bias"]), ", ".join(assumed) or "nothing",
               number(omega0), number(omega0 / (2 * math.pi))))


def stroke_figure(vehicle: DrawnVehicle, path: Path) -> None:
    p, omega0 = vehicle.params(), vehicle.hover_frequency()
    fig = new_figure(6.3, 2.6)
    ax_phi, ax_rate = fig.subplots(1, 2)
    for (delta, name), style in zip(_cases(vehicle), ("-", "--")):
        t, phi, rate = stroke_series(omega0, delta, p)
        ax_phi.plot(t * 1e3, phi, style, label=name)
        ax_rate.plot(t * 1e3, rate * 1e-3, style, label=name)
        if delta:
            t1 = math.pi / (omega0 - delta) * 1e3
            for ax in (ax_phi, ax_rate):
                ax.axvline(t1, color="0.5", linewidth=0.6, linestyle=":")
    ax_phi.set_ylabel(r"stroke angle $\phi$ (rad)")
    ax_rate.set_ylabel(r"stroke rate $\dot\phi$ (krad/s)")
    for ax in (ax_phi, ax_rate):
        ax.set_xlabel(r"time $t$ (ms)")
        ax.legend(loc="best")
    save_pdf(fig, path)


_COMPONENTS = (("X", "force (mN)", 1e3), ("Y", "force (mN)", 1e3), ("Z", "force (mN)", 1e3),
               ("L", r"moment ($\mu$N m)", 1e6), ("M", r"moment ($\mu$N m)", 1e6), ("N", r"moment ($\mu$N m)", 1e6))


def wrench_figure(vehicle: DrawnVehicle, path: Path) -> None:
    p, omega0 = vehicle.params(), vehicle.hover_frequency()
    fig = new_figure(6.3, 4.4)
    axes = fig.subplots(2, 3, sharex=True).ravel()
    for k, (delta, name) in enumerate(_cases(vehicle)):
        t, wrench, mean = wrench_series(omega0, delta, p)
        colour = f"C{k}"
        for ax, row, avg, (comp, unit, scale) in zip(axes, wrench, mean, _COMPONENTS):
            ax.plot(t * 1e3, row * scale, color=colour, label=name)
            ax.axhline(avg * scale, color=colour, linestyle="--", linewidth=0.9, label=f"average, {name}")
            ax.set_title(f"${comp}$", fontsize=9)
            ax.set_ylabel(unit)
    for ax in axes[3:]:
        ax.set_xlabel(r"time $t$ (ms)")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside upper center", ncols=4)
    save_pdf(fig, path)


def figures(paper: str, out_dir: Path, vehicle_files: dict | None = None) -> list[ReportFigure]:
    """The figures at the model's first vehicle of the run (by file name), else its default vehicle file."""
    vehicle = DrawnVehicle(first_vehicle(paper, vehicle_files))
    omega0 = vehicle.hover_frequency()
    stroke_path, wrench_path = f"figures/{paper}-stroke.pdf", f"figures/{paper}-wrench.pdf"
    stroke_figure(vehicle, out_dir / stroke_path)
    wrench_figure(vehicle, out_dir / wrench_path)
    about = _vehicle_caption(vehicle, omega0)
    split = number(vehicle.split_ratio)
    return [
        ReportFigure(stroke_path,
                     r"Split-cycle stroke (Eqs 21--22) and rate (Eqs 26--27) over one wingbeat at the hover "
                     r"frequency, symmetric ($\delta = 0$) and split ($\delta = %s\,\omega_0$: a slower "
                     r"upstroke ending at the dotted line, a faster downstroke, the same period). " % split
                     + about),
        ReportFigure(wrench_path,
                     r"Instantaneous body-frame forces and moments of the right wing (Table 3, Eqs 15--16 with "
                     r"$L = k_L\dot\phi^2$, $D = k_D\dot\phi^2$) over one wingbeat, and their cycle averages "
                     r"(Eq 29, dashed), for $\delta = 0$ and $\delta = %s\,\omega_0$. " % split + about),
    ]
