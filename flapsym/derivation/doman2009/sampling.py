"""Random admissible points at realistic insect-robot scales, for counterexamples and quadrature.

Ranges span RoboFly- to hawkmoth-class wings: lengths 5-50 mm, flapping 30-800 Hz, split-cycle
parameters up to 45 % of omega (the domain is |delta| < omega / 2), amplitudes 0.3-1.5 rad.
"""
from __future__ import annotations

import math
import random

import sympy as sp

from . import forces
from . import symbols as s


def _log_uniform(rng: random.Random, lo: float, hi: float) -> float:
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


def geometry(rng: random.Random) -> dict:
    R = _log_uniform(rng, 5e-3, 5e-2)
    alpha = math.radians(rng.uniform(10.0, 80.0))
    return {s.R: R, s.b: rng.uniform(0.1, 0.9) * R, s.c: rng.uniform(0.1, 0.6) * R,
            s.rho: rng.uniform(0.9, 1.3), s.alpha: alpha, s.alpha_deg: math.degrees(alpha)}


def lumped(rng: random.Random, R: float | None = None) -> dict:
    R = R if R is not None else _log_uniform(rng, 5e-3, 5e-2)
    k = _log_uniform(rng, 1e-11, 1e-7)
    return {
        s.k_L: k, s.k_D: k * rng.uniform(0.5, 2.0),
        s.x_cp: -rng.uniform(0.02, 0.3) * R, s.y_cp: rng.uniform(0.3, 0.8) * R,
        s.w: rng.uniform(0.05, 0.5) * R,
        s.dx_R: rng.uniform(-0.3, 0.3) * R, s.dz_R: rng.uniform(-0.3, 0.3) * R,
        s.dx_L: rng.uniform(-0.3, 0.3) * R, s.dz_L: rng.uniform(-0.3, 0.3) * R,
        s.A: rng.uniform(0.3, 1.5), s.eta: rng.uniform(-0.5, 0.5),
        s.alpha: math.radians(rng.uniform(10.0, 80.0)),
    }


def wing_inputs(rng: random.Random) -> tuple[float, float]:
    omega = _log_uniform(rng, 2 * math.pi * 30, 2 * math.pi * 800)
    return omega, rng.uniform(-0.45, 0.45) * omega


def point(rng: random.Random) -> dict:
    """Values for every symbol of the paper, mutually consistent (sigma, xi follow from omega, delta)."""
    p = geometry(rng)
    p.update(lumped(rng, p[s.R]))
    om, de = wing_inputs(rng)
    p.update({s.omega: om, s.delta: de, s.sigma: de * om / (om - 2 * de), s.xi: -2 * math.pi * de / (om - 2 * de)})
    for wing in ("L", "R"):
        w_sym, d_sym = s.inputs(wing)
        p[w_sym], p[d_sym] = wing_inputs(rng)
    p[s.t] = rng.uniform(0.0, 2 * math.pi / om)
    p[s.phi] = rng.uniform(-1.5, 1.5)
    p[s.phidot] = rng.uniform(-1.0, 1.0) * om
    p[s.Omega] = om * rng.uniform(0.6, 1.6)
    p[s.theta] = rng.uniform(0.0, 2 * math.pi)
    p[s.C_L] = rng.uniform(0.2, 1.8)
    p[s.C_D] = rng.uniform(0.2, 3.4)
    p[s.I_A] = _log_uniform(rng, 1e-12, 1e-8)
    p[s.y_WP] = rng.uniform(0.0, 1.0) * p[s.R]
    p[s.m] = _log_uniform(rng, 2e-5, 2e-3)
    p[s.g] = 9.80665
    p[s.omega_0] = om
    p[s.zeta] = rng.uniform(-0.1, 0.1) * p[s.R]
    p[forces.Lift] = p[s.k_L] * p[s.phidot] ** 2
    p[forces.Drag] = p[s.k_D] * p[s.phidot] ** 2
    for wing, sig in SIGMAS.items():
        w_sym, d_sym = s.inputs(wing)
        p[sig] = p[d_sym] * p[w_sym] / (p[w_sym] - 2 * p[d_sym])
    return p


# Per-wing sigma as the paper writes it (sigma_RW, sigma_LW), tied to each wing's (omega, delta).
SIGMAS = {"R": sp.Symbol("sigma_R", real=True), "L": sp.Symbol("sigma_L", real=True)}
XIS = {"R": sp.Symbol("xi_R", real=True), "L": sp.Symbol("xi_L", real=True)}
