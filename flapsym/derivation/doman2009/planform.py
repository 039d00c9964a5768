"""Blade-element lift and drag on the triangular planform, and its centres of pressure (Eqs 1-10)."""
from __future__ import annotations

import sympy as sp

from .symbols import C_D, C_L, I_A, R, alpha, alpha_deg, b, c, phidot, rho, y_WP

DEG = sp.pi / 180  # one degree in radians: Eq 7's fits are written in degrees


def chord(y: sp.Expr = y_WP) -> sp.Piecewise:
    """Chord rising linearly from the root to c at the break b, then falling to zero at the tip R (Fig. 4)."""
    return sp.Piecewise((c * y / b, y <= b), (c * (R - y) / (R - b), True))


def span_integral(integrand_of_chord, power: int) -> sp.Expr:
    """int_0^R y^power F(c(y)) dy, split at the break where the chord's slope changes."""
    inner = sp.integrate(y_WP**power * integrand_of_chord(c * y_WP / b), (y_WP, 0, b))
    outer = sp.integrate(y_WP**power * integrand_of_chord(c * (R - y_WP) / (R - b)), (y_WP, b, R))
    return sp.factor(sp.cancel(inner + outer))


def elemental_lift_drag() -> tuple[sp.Expr, sp.Expr]:
    """Eqs 1-2: dL/dy and dD/dy at span station y_WP."""
    q = rho / 2 * phidot**2 * y_WP**2 * chord()
    return C_L * q, C_D * q


def area_moment() -> sp.Expr:
    """I_A = int_0^R y^2 c(y) dy, the planform's second moment of area about the root (Eqs 3-4)."""
    return span_integral(lambda ch: ch, 2)


def lift_drag_total() -> tuple[sp.Expr, sp.Expr]:
    """Eqs 3-4: the span integrals of Eqs 1-2, with I_A collected."""
    ia = area_moment()
    lift = sp.factor(rho / 2 * C_L * phidot**2 * span_integral(lambda ch: ch, 2))
    drag = sp.factor(rho / 2 * C_D * phidot**2 * span_integral(lambda ch: ch, 2))
    return lift.subs(ia, I_A), drag.subs(ia, I_A)


def lumped_constants() -> tuple[sp.Expr, sp.Expr]:
    """Eq 5: k_L and k_D, with the planform's I_A substituted."""
    ia = area_moment()
    return rho / 2 * C_L * ia, rho / 2 * C_D * ia


def sane_dickinson(angle_rad: sp.Expr = alpha) -> tuple[sp.Expr, sp.Expr]:
    """Eq 7 (C_D, C_L): the fits take alpha in degrees and their sine and cosine arguments are degrees too."""
    a = angle_rad / DEG
    cd = sp.Float("1.92") - sp.Float("1.55") * sp.cos(DEG * (sp.Float("2.04") * a - sp.Float("9.82")))
    cl = sp.Float("0.225") + sp.Float("1.58") * sp.sin(DEG * (sp.Float("2.13") * a - sp.Float("7.2")))
    return cd, cl


def sane_dickinson_printed() -> tuple[sp.Expr, sp.Expr]:
    """Eq 7 as printed, in alpha_deg with degree-valued trigonometric arguments made explicit."""
    cd = sp.Float("1.92") - sp.Float("1.55") * sp.cos(DEG * (sp.Float("2.04") * alpha_deg - sp.Float("9.82")))
    cl = sp.Float("0.225") + sp.Float("1.58") * sp.sin(DEG * (sp.Float("2.13") * alpha_deg - sp.Float("7.2")))
    return cd, cl


def centre_of_pressure() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Eqs 8-10: the lift-weighted centroid of the blade elements in a planform frame.

    x_WP points in the direction of motion and the spar is the leading edge, so each element's chord
    lies behind it, on [-c(y), 0], with its centre at -c(y)/2: hence x_cp < 0.
    """
    denom = span_integral(lambda ch: ch, 2)
    x = sp.factor(span_integral(lambda ch: -ch**2 / 2, 2) / denom)
    y = sp.factor(span_integral(lambda ch: ch, 3) / denom)
    return x, y, sp.Integer(0)
