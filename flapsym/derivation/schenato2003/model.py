"""The schenato2003 model as the code generators consume it: named functions of (p, u, t).

`p` is the lumped parameter vector PARAMS = (F, L, A_0, T, K_DC, omega_n, Q), in the order of the C
struct `flapsym_schenato2003_params` (units in `symbols.py`); `u` is INPUTS = (rho_l, kappa_l, gamma_l,
rho_r, kappa_r, gamma_r), the paper's six wing parameters. Every wrench is (f_x, f_y, f_z, tau_x,
tau_y, tau_z) in the body frame, about the centre of mass, with the tip positions as the paper states
them (p_l = L (sin phi_l, -cos phi_l, 0), p_r = L (sin phi_r, cos phi_r, 0)).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import averaging, delayed_stall, linearisation, pwm_map, rigid_body, triangle_wave
from .symbols import (
    A_0, F, HOVER, INPUTS, PARAMS, T, WRENCH_NAMES, g, gamma, kappa, m, phidot, rho, t, wing_inputs,
)

PWM_OUTPUTS = ("f_z", "f_x", "tau_y")


def stroke() -> tuple[sp.Piecewise, sp.Piecewise]:
    """(phi, phidot) of one wing of (kappa, rho, gamma) for 0 <= t < T (Eq 4): the downstroke on
    t <= rho T, the upstroke after."""
    return triangle_wave.stroke()


@lru_cache(maxsize=None)
def instantaneous_wrench() -> sp.Matrix:
    """Body wrench (f_x, f_y, f_z, tau_x, tau_y, tau_z) of both wings at time t in [0, T) (Eqs 4-6).

    Each component is a sum of one Piecewise per wing (its own rho_w T switch). |phidot| is resolved on
    each half-stroke (negative on the downstroke, positive on the upstroke), so no Abs remains."""
    signs = triangle_wave.rate_signs()
    total = sp.zeros(6, 1)
    for wing in ("l", "r"):
        rho_w, kappa_w, gamma_w = wing_inputs(wing)
        own = {rho: rho_w, kappa: kappa_w, gamma: gamma_w}
        hs = triangle_wave.half_strokes()
        pieces = {}
        for name in ("down", "up"):
            w = delayed_stall.wing_wrench(wing).subs(sp.Abs(phidot), signs[name] * phidot)
            pieces[name] = delayed_stall.along(w, hs[name]["phi"], hs[name]["rate"]).subs(own, simultaneous=True)
        for i in range(6):
            total[i] += sp.Piecewise((pieces["down"][i], t <= rho_w * T), (pieces["up"][i], True))
    return total


@lru_cache(maxsize=None)
def periodic_wrench() -> sp.Matrix:
    """instantaneous_wrench() at any time t: the wingbeat repeats with period T (a downstroke starts at
    every multiple of T), so it takes t mod T.

    To lambdify it with the "math" or "mpmath" modules, write Mod(a, b) out as a - b floor(a / b) first:
    their printer drops the parentheses of a Mod inside some products (SymPy issue 30389); "numpy"
    prints numpy.mod and is unaffected."""
    return sp.ImmutableMatrix(instantaneous_wrench().xreplace({t: sp.Mod(t, T, evaluate=False)}))


def average_wrench() -> sp.Matrix:
    """Eqs 9-10 derived: the wingbeat-averaged (f_x, f_y, f_z, tau_x, tau_y, tau_z); the paper's
    w_1..w_5 are (f_x/f_0, (f_z - f_0)/f_0, tau_x/tau_0, tau_y/tau_0, tau_z/tau_0) to first order."""
    return averaging.average_wrench()


def average_wrench_jacobian() -> sp.Matrix:
    """6x6: d(average wrench)/d(rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r) at any admissible u."""
    return linearisation.jacobian()


def input_map() -> sp.Matrix:
    """The 5x6 B of Eq 11 derived at symmetric hover (rho = 1/2, kappa = gamma = 0): rows
    (f_x, f_z, tau_x, tau_y, tau_z) of the hover Jacobian over (f_0, f_0, tau_0, tau_0, tau_0)."""
    return linearisation.input_map()


def input_map_pinv() -> sp.Matrix:
    """6x5 right inverse B^T (B B^T)^-1 of input_map()."""
    return linearisation.input_map_pinv()


def rigid_body_rhs() -> tuple[tuple[sp.Symbol, ...], sp.Matrix]:
    """Eq 1 as derived: the state (p, v, R row by row, omega^b) and d/dt of it, 18 rows, in the body
    wrench (f_x, f_y, f_z, tau_x, tau_y, tau_z), m, c, g and the inertia J (dR/dt = R hat(omega^b))."""
    from . import symbols as s

    state = (s.p_x, s.p_y, s.p_z, s.v_x, s.v_y, s.v_z) + tuple(x for row in s.R_ENTRIES for x in row) + (
        s.omega_x, s.omega_y, s.omega_z)
    return state, rigid_body.equations_of_motion()


def planar_map() -> sp.Matrix:
    """Eq 15 as derived: (m p_x'', m (p_z'' + g), J_yy vartheta'') = M(vartheta) (f_x, f_z, tau_y), with
    vartheta right-handed about y_b."""
    return rigid_body.planar_map()


def hover_period() -> sp.Expr:
    """T at which the symmetric-hover lift f_0 = 32 F A_0^2 / T^2 equals m g."""
    return sp.sqrt(32 * F * A_0**2 / (m * g))


__all__ = [
    "PARAMS", "INPUTS", "WRENCH_NAMES", "PWM_OUTPUTS", "HOVER", "stroke", "instantaneous_wrench",
    "average_wrench", "average_wrench_jacobian", "input_map", "input_map_pinv", "hover_period",
    "rigid_body_rhs", "planar_map",
    "pwm_mean_wrench", "evaluate_average_wrench", "evaluate_stroke", "check",
]


def pwm_mean_wrench(frequency_hz: float, duty: float, params: dict | None = None,
                    harmonics: int | None = None) -> tuple[float, float, float]:
    """Mean (f_z, f_x, tau_y) of the thorax-filtered PWM drive (Eq 18, Figs 4-5), both wings symmetric.

    `params` maps any of F, L, K_DC, omega_n, Q, V_0 to a value (the rest are pwm_map.NOMINAL: the
    paper's omega_n = 2 pi 150 rad/s and Q = 3). harmonics=None uses the exact periodic steady state
    (matrix exponentials; about 1e-14 relative); an integer N uses Eq 17's series truncated after N
    terms of Table I (error ~ N^-3 in f_z)."""
    f, dd = pwm_map.check_drive(frequency_hz, duty)
    if harmonics is None:
        w = pwm_map.mean_wrench(f, dd, params)
    else:
        if isinstance(harmonics, bool) or not isinstance(harmonics, int) or harmonics < 1:
            raise ValueError(f"harmonics must be None or an integer >= 1, got {harmonics!r}")
        w = pwm_map.mean_wrench_fourier(f, dd, harmonics, params)
    return float(w[0]), float(w[1]), float(w[2])
