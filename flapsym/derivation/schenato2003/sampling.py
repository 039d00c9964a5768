"""Random admissible points at insect-robot scales, for counterexamples and quadrature.

Wingbeats of 30-800 Hz, centre-of-pressure distances 2-40 mm, stroke amplitudes 0.3-1.2 rad with
|kappa| <= 0.4 and |gamma| <= 0.3, downstroke fractions 0.2-0.8; thoraxes resonating at 30-800 Hz with
Q from 0.6 to 10 (underdamped), driven at 0.6-1.6 times resonance with duty cycles 0.05-0.95 and a
stroke of up to 1.5 rad.
"""
from __future__ import annotations

import math
import random

import numpy as np

from . import symbols as s


def _log_uniform(rng: random.Random, lo: float, hi: float) -> float:
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


def lumped(rng: random.Random) -> dict:
    return {s.F: _log_uniform(rng, 1e-11, 1e-7), s.L: _log_uniform(rng, 2e-3, 4e-2),
            s.A_0: rng.uniform(0.3, 1.2), s.T: 1.0 / _log_uniform(rng, 30.0, 800.0)}


def wing(rng: random.Random) -> tuple[float, float, float]:
    """(rho, kappa, gamma) of one wing."""
    return rng.uniform(0.2, 0.8), rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3)


def rotation(rng: random.Random) -> np.ndarray:
    """A uniformly random rotation matrix (unit quaternion from four normal deviates)."""
    q = np.array([rng.gauss(0, 1) for _ in range(4)])
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def thorax(rng: random.Random) -> dict:
    """omega_n, Q, K_DC, V_0 with K_DC V_0 giving a fundamental stroke of 0.2-1.5 rad at resonance."""
    Q = rng.uniform(0.6, 10.0)
    V0 = rng.uniform(10.0, 300.0)
    amp = rng.uniform(0.2, 1.5)
    return {s.omega_n: 2 * math.pi * _log_uniform(rng, 30.0, 800.0), s.Q: Q, s.V_0: V0,
            s.K_DC: amp * math.pi / (4 * max(Q, 1.0) * V0)}


def drive(rng: random.Random, omega_n: float) -> dict:
    return {s.omega_0: omega_n * rng.uniform(0.6, 1.6), s.d: rng.uniform(0.05, 0.95)}


def point(rng: random.Random) -> dict:
    """Values for every symbol of the paper, mutually consistent (R a rotation, J positive definite)."""
    p = lumped(rng)
    om = 2 * math.pi / p[s.T]
    for w in s.WINGS:
        for sym, val in zip(s.wing_inputs(w), wing(rng)):
            p[sym] = val
    p[s.rho], p[s.kappa], p[s.gamma] = wing(rng)
    p[s.Phi_a] = p[s.A_0] * (1 + p[s.kappa])
    p[s.t] = rng.uniform(0.0, p[s.T])
    for sym in (s.phi, s.phi_l, s.phi_r):
        p[sym] = rng.uniform(-1.5, 1.5)
    for sym in (s.phidot, s.phidot_l, s.phidot_r):
        p[sym] = rng.choice((-1, 1)) * rng.uniform(0.1, 4.0) * om
    p[s.sigma] = rng.choice((-1, 1))
    p.update({s.rho_a: rng.uniform(0.9, 1.3), s.C: rng.uniform(2.0, 5.0), s.A_w: _log_uniform(rng, 5e-6, 5e-4),
              s.alpha: math.radians(rng.uniform(10.0, 80.0))})
    # rigid body
    p.update({s.m: _log_uniform(rng, 2e-5, 2e-3), s.c: rng.uniform(0.0, 10.0), s.g: 9.80665,
              s.vartheta: rng.uniform(-math.pi, math.pi)})
    for sym in (s.p_x, s.p_y, s.p_z, s.v_x, s.v_y, s.v_z):
        p[sym] = rng.uniform(-1.0, 1.0)
    for sym in (s.omega_x, s.omega_y, s.omega_z):
        p[sym] = rng.uniform(-50.0, 50.0)
    scale = p[s.m] * p[s.L] ** 2
    for sym in (s.f_x, s.f_y, s.f_z):
        p[sym] = rng.uniform(-1.0, 1.0) * p[s.m] * 9.81
    for sym in (s.tau_x, s.tau_y, s.tau_z):
        p[sym] = rng.uniform(-1.0, 1.0) * p[s.m] * 9.81 * p[s.L]
    p.update({s.J_xx: scale * rng.uniform(1.0, 2.0), s.J_yy: scale * rng.uniform(1.0, 2.0),
              s.J_zz: scale * rng.uniform(1.0, 2.0), s.J_xy: scale * rng.uniform(-0.2, 0.2),
              s.J_xz: scale * rng.uniform(-0.2, 0.2), s.J_yz: scale * rng.uniform(-0.2, 0.2)})
    R = rotation(rng)
    for i in range(3):
        for j in range(3):
            p[s.R_ENTRIES[i][j]] = float(R[i, j])
    # linearisation, thorax, drive
    p[s.f_0] = 32 * p[s.F] * p[s.A_0] ** 2 / p[s.T] ** 2
    p[s.tau_0] = p[s.f_0] * p[s.L] * p[s.A_0]
    for w in s.W:
        p[w] = rng.uniform(-0.2, 0.2)
    th = thorax(rng)
    p.update(th)
    p.update(drive(rng, th[s.omega_n]))
    p[s.n] = rng.randint(1, 20)
    p[s.s] = th[s.omega_n] * rng.uniform(0.1, 3.0)  # a real Laplace point: rational identities in s
    return p
