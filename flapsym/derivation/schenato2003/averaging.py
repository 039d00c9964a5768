"""Averaging over one wingbeat (Eqs 7-8) and the averaged wrench in closed form (Eqs 9-10).

On each half-stroke the rate r is constant, so dt = dphi / r turns the time integral into an integral
over the stroke angle between the two extremes (the change of variables the paper uses after Eq 18).
The half-strokes are integrated with positive symbols (half amplitude Phi_a, upstroke fraction rho_u,
offset angle c = gamma A_0), which decide |phidot| on each and keep sin(c +- Phi_a) expandable; then
Phi_a = A_0 (1 + kappa), rho_u = 1 - rho and c = gamma A_0 are put back.
"""
from __future__ import annotations

import sympy as sp

from . import cached, delayed_stall, triangle_wave
from .symbols import A_0, Phi_a, T, gamma, kappa, phi, phidot, rho, wing_inputs

OFFSET = sp.Symbol("c_gamma", real=True)  # gamma A_0 while integrating


def cycle_average(expr_down: sp.Expr, expr_up: sp.Expr) -> sp.Expr:
    """(1/T) int_0^T g dt with g = expr_down(phi, phidot) on the downstroke and expr_up on the upstroke."""
    top, bottom = triangle_wave.extremes(Phi_a, OFFSET)
    hs = triangle_wave.half_strokes(positive=True)
    total = 0
    for name, expr, (a, b) in (("down", expr_down, (top, bottom)), ("up", expr_up, (bottom, top))):
        r = hs[name]["rate"]
        g = expr.subs(phidot, r) / r  # dt = dphi / r
        total += sp.integrate(sp.expand(g), (phi, a, b))
    return sp.factor(sp.expand(sp.expand_trig(total)) / T)


def _restore(expr: sp.Expr) -> sp.Expr:
    return expr.subs({Phi_a: A_0 * (1 + kappa), triangle_wave.RHO_U: 1 - rho, OFFSET: gamma * A_0})


@cached
def wing_average_generic(wing: str, convention: str = "stated") -> sp.Matrix:
    """One wing's averaged wrench in the generic (kappa, rho, gamma)."""
    w = delayed_stall.wing_wrench(wing, convention)
    return sp.Matrix([_restore(cycle_average(w[i], w[i])) for i in range(6)])


@cached
def wing_average(wing: str, convention: str = "stated") -> sp.Matrix:
    rho_w, kappa_w, gamma_w = wing_inputs(wing)
    return wing_average_generic(wing, convention).subs({rho: rho_w, kappa: kappa_w, gamma: gamma_w},
                                                       simultaneous=True)


@cached
def average_wrench(convention: str = "stated") -> sp.Matrix:
    """Eqs 9-10 derived: (f_x, f_y, f_z, tau_x, tau_y, tau_z) averaged over the wingbeat, both wings."""
    return wing_average("l", convention) + wing_average("r", convention)
