"""Triangle-wave wing kinematics (Eq 4), derived from the stated definitions.

The wing moves at a constant rate on each half-stroke; the downstroke lasts rho T and runs from the
top phi = gamma A_0 + A_0 (1 + kappa) to the bottom gamma A_0 - A_0 (1 + kappa); the upstroke returns
in (1 - rho) T. Rotation is instantaneous at the reversals (psi = +-45 deg), theta = 0.
"""
from __future__ import annotations

import sympy as sp

from . import cached
from .symbols import A_0, Phi_a, T, gamma, kappa, rho, t

RHO_U = sp.Symbol("rho_u", positive=True)  # 1 - rho, the upstroke fraction, positive on the domain


def extremes(amplitude: sp.Expr = None, offset: sp.Expr = None) -> tuple[sp.Expr, sp.Expr]:
    """(top, bottom) of the stroke."""
    amplitude = A_0 * (1 + kappa) if amplitude is None else amplitude
    offset = gamma * A_0 if offset is None else offset
    return offset + amplitude, offset - amplitude


@cached
def half_strokes(positive: bool = False) -> dict[str, dict[str, sp.Expr]]:
    """Each half-stroke's line phi = start + rate (t - t_start), its rate and its time span.

    The rates are solved from the end conditions. With `positive`, the half amplitude is the positive
    symbol Phi_a and 1 - rho the positive symbol rho_u, so that the signs of the rates are decided."""
    amp = Phi_a if positive else A_0 * (1 + kappa)
    up_frac = RHO_U if positive else 1 - rho
    top, bottom = extremes(amp)
    r_d, r_u = sp.symbols("r_d r_u", real=True)
    t_switch = rho * T
    down_line = top + r_d * t
    up_line = bottom + r_u * (t - t_switch)
    rate_d = sp.solve(sp.Eq(down_line.subs(t, t_switch), bottom), r_d)[0]
    rate_u = sp.solve(sp.Eq(up_line.subs(t, t_switch + up_frac * T), top), r_u)[0]
    rate_d, rate_u = sp.factor(rate_d), sp.factor(rate_u)
    return {
        "down": {"phi": down_line.subs(r_d, rate_d), "rate": rate_d, "start": sp.Integer(0), "end": t_switch},
        "up": {"phi": up_line.subs(r_u, rate_u), "rate": rate_u, "start": t_switch,
               "end": sp.factor(t_switch + up_frac * T)},
    }


@cached
def stroke() -> tuple[sp.Piecewise, sp.Piecewise]:
    """(phi, phidot) of one wing of (kappa, rho, gamma) on 0 <= t < T (Eq 4)."""
    hs = half_strokes()
    phi_t = sp.Piecewise((hs["down"]["phi"], t <= rho * T), (hs["up"]["phi"], True))
    rate_t = sp.Piecewise((hs["down"]["rate"], t <= rho * T), (hs["up"]["rate"], True))
    return phi_t, rate_t


def rotation_angle() -> sp.Expr:
    """psi(t) = 45 deg sign(rho T - t) (Eq 4), in radians."""
    return sp.pi / 4 * sp.sign(rho * T - t)


def rate_signs() -> dict[str, int]:
    """sign(phidot) on each half-stroke, decided from the positive-symbol form."""
    out = {}
    for name, h in half_strokes(positive=True).items():
        sgn = sp.sign(h["rate"])
        if sgn not in (1, -1):
            raise RuntimeError(f"sign of the {name}stroke rate undecided: {h['rate']}")
        out[name] = int(sgn)
    return out
