"""Linearisation about symmetric hover (Eqs 11-12): f_0, the 5x6 map B, its pseudo-inverse.

B is not typed in: it is the Jacobian of the derived averaged wrench at rho = 1/2, kappa = gamma = 0,
with the rows (f_x, f_z) divided by Eq 12's f_0 and (tau_x, tau_y, tau_z) by Eq 12's tau_0, so that
Eq 12 reads f - f_0 z = f_0 (w_1, 0, w_2) and tau = tau_0 (w_3, w_4, w_5) with w = B (nu - nu_hover).
"""
from __future__ import annotations

import sympy as sp

from . import averaging, cached
from .symbols import A_0, F, HOVER, INPUTS, L, T, WRENCH_NAMES

F0 = 32 * F * A_0**2 / T**2  # Eq 12's definitions, adopted as the normalisation of B
TAU0 = 32 * F * L * A_0**3 / T**2
ROWS = ("f_x", "f_z", "tau_x", "tau_y", "tau_z")  # the wrench components w_1 ... w_5 set
SCALES = {"f_x": F0, "f_z": F0, "tau_x": TAU0, "tau_y": TAU0, "tau_z": TAU0}


def _tidy(expr: sp.Expr) -> sp.Expr:
    return sp.factor(sp.expand(expr))


@cached
def jacobian(convention: str = "stated") -> sp.Matrix:
    """6x6: d(averaged wrench)/d nu at any admissible nu."""
    return averaging.average_wrench(convention).jacobian(sp.Matrix(INPUTS))


@cached
def hover_wrench(convention: str = "stated") -> sp.Matrix:
    return averaging.average_wrench(convention).subs(HOVER).applyfunc(_tidy)


@cached
def hover_jacobian(convention: str = "stated") -> sp.Matrix:
    """6x6 Jacobian at symmetric hover."""
    return jacobian(convention).subs(HOVER).applyfunc(_tidy)


@cached
def input_map(convention: str = "stated") -> sp.Matrix:
    """The 5x6 B: rows (f_x, f_z, tau_x, tau_y, tau_z) of the hover Jacobian over f_0 or tau_0."""
    J = hover_jacobian(convention)
    rows = [J[WRENCH_NAMES.index(r), :] / SCALES[r] for r in ROWS]
    return sp.Matrix.vstack(*rows).applyfunc(_tidy)


@cached
def input_map_pinv(convention: str = "stated") -> sp.Matrix:
    """Right inverse B^T (B B^T)^-1: B has full row rank 5, so B B^T is invertible (B^T B is not)."""
    B = input_map(convention)
    return (B.T * (B * B.T).inv()).applyfunc(_tidy)


def unsettable_components(convention: str = "stated") -> list[str]:
    """Wrench components whose row of the hover Jacobian vanishes: no first-order change of nu moves them."""
    J = hover_jacobian(convention)
    return [WRENCH_NAMES[i] for i in range(6) if all(sp.simplify(v) == 0 for v in J[i, :])]


@cached
def first_order_wrench(convention: str = "stated") -> sp.Matrix:
    """Eq 12 derived: hover wrench + hover Jacobian (nu - nu_hover)."""
    dnu = sp.Matrix([v - HOVER[v] for v in INPUTS])
    return (hover_wrench(convention) + hover_jacobian(convention) * dnu).applyfunc(sp.expand)
