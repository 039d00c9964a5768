"""The PWM drive (Eqs 16-17), the steady-state Fourier coefficients of Table I, and Eq 18's integrand.

Eq 17 writes a periodic w(t) as W_DC + sum_n |W_n| cos(n omega_0 t + Theta(W_n)), i.e. the one-sided
series w = W_DC + Re sum_n W_n exp(j n omega_0 t), whose coefficients are
W_n = (2/T) int_0^T w exp(-j n omega_0 t) dt and W_DC = (1/T) int_0^T w dt. The steady state of the
linear filter for a harmonic input is found from the ansatz X exp(j w t) in the defining ODE.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import delayed_stall, thorax
from .symbols import V_0, d, n, omega_0, phi, phi_l, phi_r, phidot, phidot_l, phidot_r, t

PERIOD = 2 * sp.pi / omega_0


def square_wave() -> sp.Piecewise:
    """Eq 16: v = V_0 sign(d T - t) on 0 <= t < T."""
    return sp.Piecewise((V_0, t < d * PERIOD), (-V_0, True))


def _tidy_exp(expr: sp.Expr) -> sp.Expr:
    return sp.simplify(sp.factor(sp.expand(sp.simplify(expr.rewrite(sp.exp)))))


@lru_cache(maxsize=None)
def square_wave_coefficients() -> tuple[sp.Expr, sp.Expr]:
    """(V_DC, V_n) of Eq 17's one-sided series, integrated piece by piece."""
    pieces = ((V_0, 0, d * PERIOD), (-V_0, d * PERIOD, PERIOD))
    dc = sum(sp.integrate(val, (t, a, b)) for val, a, b in pieces) / PERIOD
    vn = 2 / PERIOD * sum(sp.integrate(val * sp.exp(-sp.I * n * omega_0 * t), (t, a, b)) for val, a, b in pieces)
    return sp.factor(sp.simplify(dc)), _tidy_exp(vn)


def square_wave_coefficient_closed() -> sp.Expr:
    """V_n in polar form, 4 V_0 sin(pi n d) exp(-j pi n d) / (pi n); proven equal to the integral."""
    form = 4 * V_0 * sp.sin(sp.pi * n * d) * sp.exp(-sp.I * sp.pi * n * d) / (sp.pi * n)
    diff = sp.simplify((square_wave_coefficients()[1] - form).rewrite(sp.exp))
    assert diff == 0, diff
    return form


@lru_cache(maxsize=None)
def centred_two_sided_coefficient() -> sp.Expr:
    """c_n of the two-sided series sum_{n in Z} c_n exp(j n omega_0 t) with time measured from the centre
    of the +V_0 pulse: the convention that makes a real coefficient of the printed shape."""
    half = d * PERIOD / 2
    pieces = ((V_0, -half, half), (-V_0, half, PERIOD - half))
    cn = sum(sp.integrate(val * sp.exp(-sp.I * n * omega_0 * t), (t, a, b)) for val, a, b in pieces) / PERIOD
    return _tidy_exp(cn)


@lru_cache(maxsize=None)
def harmonic_response() -> sp.Expr:
    """Steady-state amplitude X of phi for the input v = exp(j w t): X exp(j w t) solves the ODE."""
    X = sp.Symbol("X")
    w = thorax.OMEGA
    ansatz = X * sp.exp(sp.I * w * t)
    res = thorax.filter_ode(ansatz, ansatz.diff(t), ansatz.diff(t, 2), sp.exp(sp.I * w * t))
    return sp.factor(sp.solve(sp.simplify(res / sp.exp(sp.I * w * t)), X)[0])


def harmonic(expr: sp.Expr, frequency: sp.Expr) -> sp.Expr:
    return expr.subs(thorax.OMEGA, frequency)


@lru_cache(maxsize=None)
def table1() -> sp.Matrix:
    """Table I derived (Eq 17's convention): rows DC and n-th harmonic; columns v, phi, phidot.

    The DC input sees the static gain (the X of w = 0); a harmonic sees X(n omega_0) for phi and
    j n omega_0 X(n omega_0) for phidot (the derivative of X exp(j n omega_0 t))."""
    vdc, vn = square_wave_coefficients()
    X = harmonic_response()
    x_n = harmonic(X, n * omega_0)
    return sp.Matrix([[vdc, vdc * harmonic(X, 0), 0],
                      [vn, vn * x_n, vn * sp.I * n * omega_0 * x_n]])


@lru_cache(maxsize=None)
def symmetric_wrench() -> sp.Matrix:
    """Eq 18's integrand derived: the body wrench (f_z, f_x, tau_y) of Eq 6 with both wings at the same
    phi(t); the other three components cancel (returned second, all zero)."""
    W = delayed_stall.total_wrench().subs({phi_l: phi, phi_r: phi, phidot_l: phidot, phidot_r: phidot},
                                          simultaneous=True).applyfunc(sp.factor)
    kept = sp.Matrix([W[2], W[0], W[4]])
    cancelled = sp.Matrix([W[1], W[3], W[5]])
    return kept, cancelled
