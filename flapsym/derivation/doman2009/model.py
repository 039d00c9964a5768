"""The doman2009 model as the code generators consume it: named functions of (p, u, t).

`p` is the lumped parameter vector in the order of the C struct `flapsym_doman2009_params`
(k_L, k_D, x_cp, y_cp, alpha, w, dx_R, dz_R, dx_L, dz_L, A, eta); `u` is (omega_L, delta_L, omega_R,
delta_R); wrench outputs are (X, Y, Z, L, M, N) in the body frame.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import allocation, cycle_average, forces, planform, split_cycle
from .symbols import (
    INPUTS, PARAMS, C_D, C_L, R, b, c, alpha, delta, g, inputs, m, omega, omega_0, phi, phidot, rho, t,
    wingbeat_origin,
)


def stroke() -> tuple[sp.Expr, sp.Expr]:
    """(phi, phidot) of one wing of (omega, delta) at 0 <= t < 2 pi / omega (Eqs 21-22, 26-27)."""
    return split_cycle.stroke(omega, delta, t)


@lru_cache(maxsize=None)
def instantaneous_wrench() -> sp.Matrix:
    """Body-frame (X, Y, Z, L, M, N) of both wings at time t within the wingbeat of each wing.

    Each wing's own period is 2 pi / omega_W; t must already be reduced to [0, 2 pi / omega_W) for the
    wing concerned: both wings start their upstroke at t = 0 (the paper's phasing)."""
    return sp.ImmutableMatrix(_wing_wrench("L") + _wing_wrench("R"))


@lru_cache(maxsize=None)
def periodic_wrench() -> sp.Matrix:
    """instantaneous_wrench() at any time t: each wing's wingbeat repeats with its own period
    2 pi / omega_W, so each wing's part takes t mod 2 pi / omega_W (an upstroke starts at every multiple
    of the period).

    To lambdify it with the "math" or "mpmath" modules, write Mod(a, b) out as a - b floor(a / b) first:
    their printer drops the parentheses of a Mod inside some products (SymPy issue 30389); "numpy"
    prints numpy.mod and is unaffected."""
    return _wrench_from_origins({"L": 0, "R": 0})


@lru_cache(maxsize=None)
def wingbeat_wrench() -> sp.Matrix:
    """periodic_wrench() with each wing's phase counted from its own wingbeat origin t0_W <= t: wing W
    is at (t - t0_W) mod 2 pi / omega_W. In flight a wing's inputs change at its own wingbeat starts,
    which the two wings (at their own frequencies) reach at different times."""
    return _wrench_from_origins({w: wingbeat_origin(w) for w in ("L", "R")})


def _wrench_from_origins(origins: dict) -> sp.ImmutableMatrix:
    total = sp.zeros(6, 1)
    for wing in ("L", "R"):
        w_sym, _ = inputs(wing)
        total += _wing_wrench(wing).xreplace({t: sp.Mod(t - origins[wing], 2 * sp.pi / w_sym, evaluate=False)})
    return sp.ImmutableMatrix(total)


@lru_cache(maxsize=None)
def _wing_wrench(wing: str) -> sp.Matrix:
    """One wing's body-frame wrench at 0 <= t < 2 pi / omega_W: upstroke, then downstroke."""
    w_sym, d_sym = inputs(wing)
    (pu, pd), (ru, rd) = split_cycle.stroke_angle(w_sym, d_sym, t), split_cycle.stroke_rate(w_sym, d_sym, t)
    t1 = split_cycle.upstroke_end(w_sym, d_sym)
    up = forces.body_wrench(wing, "U")
    down = forces.body_wrench(wing, "D")
    return sp.ImmutableMatrix([sp.Piecewise((up[i].subs({phi: pu, phidot: ru}, simultaneous=True), t < t1),
                                            (down[i].subs({phi: pd, phidot: rd}, simultaneous=True), True))
                               for i in range(6)])


def average_wrench() -> sp.Matrix:
    return cycle_average.average_wrench()


def average_wrench_jacobian() -> sp.Matrix:
    """6x4: d(X, Y, Z, L, M, N) / d(omega_L, delta_L, omega_R, delta_R) at any admissible u."""
    return cycle_average.average_wrench_jacobian()


def hover_frequency() -> sp.Expr:
    """omega_0(p, m, g): both wings at delta = 0 lift the weight m g."""
    return allocation.hover_frequency()


def allocation_matrices() -> tuple[sp.Matrix, sp.Matrix]:
    """(E, E^-1): 5x5 hover effectiveness (omega_L, delta_L, omega_R, delta_R, zeta) -> (X, Z, L, M, N),
    in terms of p and omega_0."""
    return allocation.effectiveness(), allocation.effectiveness_inverse()


def lumped_from_geometry() -> dict[sp.Symbol, sp.Expr]:
    """k_L, k_D, x_cp, y_cp from (R, b, c, alpha, rho) with Eq 7's fits; w, offsets, A, eta pass through."""
    from .symbols import k_D, k_L, x_cp, y_cp

    cd, cl = planform.sane_dickinson(alpha)
    kl, kd = planform.lumped_constants()
    xc, yc, _ = planform.centre_of_pressure()
    return {k_L: kl.subs(C_L, cl), k_D: kd.subs(C_D, cd), x_cp: xc, y_cp: yc}


GEOMETRY = (R, b, c, alpha, rho)
__all__ = [
    "PARAMS", "INPUTS", "GEOMETRY", "stroke", "instantaneous_wrench", "average_wrench",
    "average_wrench_jacobian", "hover_frequency", "allocation_matrices", "lumped_from_geometry",
    "omega_0", "m", "g",
]
