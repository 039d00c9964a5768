"""Split-cycle constant-period frequency modulation (Eqs 19-27), with amplitude A and bias eta.

The paper drives each wing with phi = cos(.) (A = 1 rad, eta = 0); flapsym keeps phi = A cos(.) + eta
so that the paper's results are the special case A = 1, eta = 0.
"""
from __future__ import annotations

import sympy as sp

from .symbols import A, delta, eta, omega, sigma, t, xi


def period(w: sp.Expr = omega) -> sp.Expr:
    """The constant wingbeat period 2 pi / omega."""
    return 2 * sp.pi / w


def upstroke_end(w: sp.Expr = omega, d: sp.Expr = delta) -> sp.Expr:
    """t1 = pi / (omega - delta): the upstroke is half a cycle of the slowed oscillator (Eq 21)."""
    return sp.pi / (w - d)


def solve_sigma_xi() -> dict[sp.Symbol, sp.Expr]:
    """Derive sigma and xi (Eqs 23-24) from the two requirements the paper states:
    the phase is continuous where the frequency changes (Eq 25: it reaches pi at t1), and the cycle
    ends at the unmodulated period (the phase reaches 2 pi at t = 2 pi / omega)."""
    phase = (omega + sigma) * t + xi
    eqs = [sp.Eq(phase.subs(t, upstroke_end()), sp.pi), sp.Eq(phase.subs(t, period()), 2 * sp.pi)]
    sol = sp.solve(eqs, [sigma, xi], dict=True)
    assert len(sol) == 1, sol
    return {k: sp.factor(v) for k, v in sol[0].items()}


def sigma_of(w: sp.Expr = omega, d: sp.Expr = delta) -> sp.Expr:
    return solve_sigma_xi()[sigma].subs({omega: w, delta: d}, simultaneous=True)


def xi_of(w: sp.Expr = omega, d: sp.Expr = delta) -> sp.Expr:
    return solve_sigma_xi()[xi].subs({omega: w, delta: d}, simultaneous=True)


def half_stroke_frequencies(w: sp.Expr = omega, d: sp.Expr = delta) -> tuple[sp.Expr, sp.Expr]:
    """(omega - delta, omega + sigma): the oscillator frequency on the upstroke and on the downstroke."""
    return w - d, sp.factor(w + sigma_of(w, d))


def phases(w: sp.Expr = omega, d: sp.Expr = delta, time: sp.Expr = t) -> tuple[sp.Expr, sp.Expr]:
    """Wing phase theta(t) on the upstroke and on the downstroke (arguments of Eqs 21-22)."""
    return (w - d) * time, (w + sigma_of(w, d)) * time + xi_of(w, d)


def stroke_angle(w: sp.Expr = omega, d: sp.Expr = delta, time: sp.Expr = t) -> tuple[sp.Expr, sp.Expr]:
    """Eqs 21-22 generalised: phi_U(t), phi_D(t) = A cos(theta) + eta."""
    up, down = phases(w, d, time)
    return A * sp.cos(up) + eta, A * sp.cos(down) + eta


def stroke_rate(w: sp.Expr = omega, d: sp.Expr = delta, time: sp.Expr = t) -> tuple[sp.Expr, sp.Expr]:
    """Eqs 26-27 generalised: the time derivatives of Eqs 21-22."""
    up, down = stroke_angle(w, d, time)
    return sp.diff(up, time), sp.diff(down, time)


def stroke(w: sp.Expr = omega, d: sp.Expr = delta, time: sp.Expr = t) -> tuple[sp.Piecewise, sp.Piecewise]:
    """(phi, phidot) over one wingbeat, 0 <= t < 2 pi / omega, as piecewise functions of t."""
    (pu, pd), (ru, rd) = stroke_angle(w, d, time), stroke_rate(w, d, time)
    t1 = upstroke_end(w, d)
    return sp.Piecewise((pu, time < t1), (pd, True)), sp.Piecewise((ru, time < t1), (rd, True))


def printed() -> dict[str, sp.Expr]:
    """Eqs 19-27 as printed (A = 1, eta = 0)."""
    s = delta * omega / (omega - 2 * delta)
    x = -2 * sp.pi * delta / (omega - 2 * delta)
    return {
        "eq19": sp.cos(omega * t),
        "eq20": -omega * sp.sin(omega * t),
        "eq21": sp.cos((omega - delta) * t),
        "eq22": sp.cos((omega + s) * t + x),
        "eq23": s,
        "eq24": x,
        "eq25": (omega + s) * sp.pi / (omega - delta) + x,
        "eq26": -(omega - delta) * sp.sin((omega - delta) * t),
        "eq27": -(omega + s) * sp.sin((omega + s) * t + x),
    }
