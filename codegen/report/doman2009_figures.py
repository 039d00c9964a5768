"""doman2009 figures: the split-cycle stroke over one wingbeat, and one wing's body wrench with its
cycle average, at a RoboFly-class vehicle hovering.

The vehicle's figures are published ones (shared/papers/vehicle-data.md): mass 60 mg (Wood 2008),
wing length 15 mm and area 55 mm^2 (RoboBee-class wing); the paper gives neither the break b nor the
chord c of its triangular wing, so b = 0.3 R is assumed and c = 2 area / R follows from the area.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import sympy as sp

from derivation.doman2009 import allocation, cycle_average, forces, model
from derivation.doman2009 import symbols as s

from .figures import ReportFigure, new_figure, save_pdf
from .text import number

SAMPLES = 1201  # per wingbeat: the kinks at the stroke reversals fall within one sample


@dataclass(frozen=True)
class Vehicle:
    """A vehicle in SI units; the chord of the triangular planform follows from its area."""

    mass: float = 60e-6  # kg, RoboFly (Wood 2008)
    wing_length: float = 15e-3  # m, RoboBee-class wing
    wing_area: float = 55e-6  # m^2, RoboBee-class wing
    break_fraction: float = 0.3  # b / R, assumed (not given by the paper)
    alpha: float = math.pi / 4  # rad, the paper's hinge stop
    rho: float = 1.225  # kg/m^3, ISA sea level
    fuselage_width: float = 3e-3  # m, w
    g: float = 9.80665  # m/s^2
    split_ratio: float = 0.15  # delta / omega_0 of the split-cycle example

    @property
    def chord(self) -> float:
        return 2 * self.wing_area / self.wing_length

    def params(self) -> dict[sp.Symbol, float]:
        """The lumped parameter vector p from the geometry (Eqs 5, 7-9), offsets zero, the paper's stroke."""
        geometry = {s.R: self.wing_length, s.b: self.break_fraction * self.wing_length, s.c: self.chord,
                    s.alpha: self.alpha, s.rho: self.rho}
        lumped = {k: float(v.subs(geometry)) for k, v in model.lumped_from_geometry().items()}
        rest = {s.alpha: self.alpha, s.w: self.fuselage_width, s.dx_R: 0.0, s.dz_R: 0.0, s.dx_L: 0.0,
                s.dz_L: 0.0, s.A: 1.0, s.eta: 0.0}
        return {p: float({**lumped, **rest}[p]) for p in s.PARAMS}

    def hover_frequency(self) -> float:
        """omega_0 in rad/s: both wings at delta = 0 lift the weight (allocation.hover_frequency)."""
        p = self.params()
        return float(allocation.hover_frequency().subs({s.k_L: p[s.k_L], s.A: p[s.A], s.m: self.mass,
                                                        s.g: self.g}))


ROBOFLY_CLASS = Vehicle()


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
    model.check_wing_inputs(omega, delta)
    t = np.linspace(0.0, 2 * math.pi / omega, SAMPLES)
    phi, rate = _stroke_function()(t, omega, delta, p[s.A], p[s.eta])
    return t, np.asarray(phi, float), np.asarray(rate, float)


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
    return t, np.array(rows, float), mean


def _cases(vehicle: Vehicle) -> list[tuple[float, str]]:
    omega0 = vehicle.hover_frequency()
    return [(0.0, r"$\delta = 0$"), (vehicle.split_ratio * omega0,
                                     r"$\delta = %g\,\omega_0$" % vehicle.split_ratio)]


def _vehicle_caption(vehicle: Vehicle, omega0: float) -> str:
    return (r"RoboFly-class vehicle: $m = %s$\,mg, $R = %s$\,mm, wing area $%s$\,mm$^2$ (so $c = %s$\,mm), "
            r"$b = %s R$ (assumed), $\alpha = 45^\circ$, $\rho = %s$\,kg/m$^3$, $w = %s$\,mm, zero hinge "
            r"offsets, $A = 1$\,rad, $\eta = 0$; hover at $\omega_0 = %s$\,rad/s ($%s$\,Hz)."
            % (number(vehicle.mass * 1e6), number(vehicle.wing_length * 1e3), number(vehicle.wing_area * 1e6),
               number(vehicle.chord * 1e3), number(vehicle.break_fraction), number(vehicle.rho),
               number(vehicle.fuselage_width * 1e3), number(omega0), number(omega0 / (2 * math.pi))))


def stroke_figure(vehicle: Vehicle, path: Path) -> None:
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


def wrench_figure(vehicle: Vehicle, path: Path) -> None:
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


def figures(out_dir: Path, vehicle: Vehicle = ROBOFLY_CLASS) -> list[ReportFigure]:
    omega0 = vehicle.hover_frequency()
    stroke_path, wrench_path = "figures/doman2009-stroke.pdf", "figures/doman2009-wrench.pdf"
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
