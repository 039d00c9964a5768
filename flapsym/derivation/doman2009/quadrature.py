"""Numerical quadrature of the instantaneous model against the closed forms (scipy.integrate.quad).

Every check draws its points with a fixed seed and reports the largest error relative to the output's
natural scale: for a force, (k_L + k_D) A^2 omega^2 of the wing(s) concerned; for a moment, that times
the lever scale |x_cp| + y_cp + w/2 + |dx| + |dz|; for a derivative, the same divided by omega. Outputs
that vanish identically (Y at eta = 0) have no relative error of their own, hence the natural scale.
"""
from __future__ import annotations

import math
import random
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy import integrate

from . import allocation, cycle_average, forces, planform, sampling, split_cycle
from . import symbols as s
from ..catalogue import Quadrature, max_relative_error

POINTS = 50
QUAD = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 200}  # 1e-12 is double precision's practical floor

LUMPED = (s.k_L, s.k_D, s.x_cp, s.y_cp, s.alpha, s.w, s.dx_R, s.dz_R, s.dx_L, s.dz_L, s.A, s.eta)


def _quad(f, a: float, b: float) -> float:
    return integrate.quad(f, a, b, **QUAD)[0]


def _rng(name: str) -> random.Random:
    return random.Random(f"doman2009:{name}")


# -------------------------------------------------------------------------------------- span integrals

def span_integrals(points: int = POINTS) -> dict[str, Quadrature]:
    """I_A (Eqs 3-4) and the centre-of-pressure integrals (Eqs 8-9) over the piecewise-linear chord."""
    ia = sp.lambdify((s.R, s.b, s.c), planform.area_moment(), "math")
    xc, yc, _ = planform.centre_of_pressure()
    xcf = sp.lambdify((s.R, s.b, s.c), xc, "math")
    ycf = sp.lambdify((s.R, s.b, s.c), yc, "math")
    err = {"I_A": [], "x_cp": [], "y_cp": []}
    rng = _rng("span")
    for _ in range(points):
        g = sampling.geometry(rng)
        R, b, c = g[s.R], g[s.b], g[s.c]

        def chord(y):
            return c * y / b if y <= b else c * (R - y) / (R - b)

        q2 = _quad(lambda y: y**2 * chord(y), 0.0, b) + _quad(lambda y: y**2 * chord(y), b, R)
        q3 = _quad(lambda y: y**3 * chord(y), 0.0, b) + _quad(lambda y: y**3 * chord(y), b, R)
        qx = -(_quad(lambda y: y**2 * chord(y) ** 2 / 2, 0.0, b) + _quad(lambda y: y**2 * chord(y) ** 2 / 2, b, R))
        err["I_A"].append((ia(R, b, c), q2, abs(q2)))
        err["y_cp"].append((ycf(R, b, c), q3 / q2, R))
        err["x_cp"].append((xcf(R, b, c), qx / q2, c))
    return {k: Quadrature(points, max_relative_error(v)) for k, v in err.items()}


# ---------------------------------------------------------------------------- the definite integrals

def definite_integrals(points: int = POINTS) -> dict[str, Quadrature]:
    """Eqs 34-39: each I_k in time against its closed form; scale pi / omega (the half-period)."""
    closed = {k: sp.lambdify((s.omega, s.delta), v, "scipy") for k, v in cycle_average.definite_integrals().items()}
    integrands = {
        k: (sp.lambdify((s.t, s.omega, s.delta), f, "math"),
            sp.lambdify((s.omega, s.delta), lo, "math"), sp.lambdify((s.omega, s.delta), hi, "math"))
        for k, (f, lo, hi) in cycle_average.definite_integrands().items()
    }
    rng = _rng("I1-I6")
    err = {k: [] for k in closed}
    for _ in range(points):
        om, de = sampling.wing_inputs(rng)
        for k, (f, lo, hi) in integrands.items():
            q = _quad(lambda tt: f(tt, om, de), lo(om, de), hi(om, de))
            err[k].append((float(closed[k](om, de)), q, math.pi / om))
    return {k: Quadrature(points, max_relative_error(v)) for k, v in err.items()}


# ------------------------------------------------------------------------------------ cycle averages

@lru_cache(maxsize=None)
def _wing_integrands(wing: str, extra: tuple = ()):
    """Lambdified instantaneous wrench of one wing on each stroke as functions of (t, omega, delta, p),
    and their partial derivatives with respect to omega, delta and any extra parameters."""
    out = {}
    th_u, th_d = split_cycle.phases()
    for stroke, th in (("U", th_u), ("D", th_d)):
        g = forces.body_wrench(wing, stroke).subs({s.phi: s.A * sp.cos(th) + s.eta,
                                                  s.phidot: sp.diff(s.A * sp.cos(th) + s.eta, s.t)})
        wrt = (s.omega, s.delta) + extra
        args = (s.t, s.omega, s.delta) + LUMPED + tuple(v for v in extra if v not in LUMPED)
        out[stroke] = (sp.lambdify(args, list(g), "math"),
                       {v: sp.lambdify(args, list(g.diff(v)), "math") for v in wrt})
    return out


def _scales(p: dict, wing: str, om: float) -> list[float]:
    dx, dz = s.offsets(wing)
    force = (p[s.k_L] + p[s.k_D]) * p[s.A] ** 2 * om**2
    lever = abs(p[s.x_cp]) + abs(p[s.y_cp]) + p[s.w] / 2 + abs(p[dx]) + abs(p[dz])
    return [force] * 3 + [force * lever] * 3


def _integral_over_wingbeat(fn, om: float, de: float, p: list, scales: list[float]) -> np.ndarray:
    """int_0^T G dt of all six components at once, each divided by its scale so that one relative
    tolerance serves forces and moments alike (quad_vec's error norm is the largest component)."""
    t1, period = math.pi / (om - de), 2 * math.pi / om
    inv = 1.0 / np.asarray(scales)
    opts = {"epsabs": 1e-13 / om, "epsrel": 1e-12, "norm": "max", "limit": 400}
    up = integrate.quad_vec(lambda tt: np.asarray(fn["U"](tt, om, de, *p)) * inv, 0.0, t1, **opts)[0]
    down = integrate.quad_vec(lambda tt: np.asarray(fn["D"](tt, om, de, *p)) * inv, t1, period, **opts)[0]
    return (up + down) / inv


def cycle_averages(points: int = POINTS) -> dict[tuple[str, int], Quadrature]:
    """Each wing's six averaged components (Eq 29) against quadrature of its instantaneous wrench,
    at general amplitude A and bias eta."""
    rng = _rng("averages")
    err: dict[tuple[str, int], list] = {}
    closed = {}
    for wing in ("L", "R"):
        w_sym, d_sym = s.inputs(wing)
        expr = cycle_average.wing_average(wing).subs({w_sym: s.omega, d_sym: s.delta}, simultaneous=True)
        closed[wing] = sp.lambdify((s.omega, s.delta) + LUMPED, list(expr), "scipy")
    for _ in range(points):
        p = sampling.point(rng)
        pv = [p[v] for v in LUMPED]
        for wing in ("L", "R"):
            om, de = sampling.wing_inputs(rng)
            fn = {k: v[0] for k, v in _wing_integrands(wing).items()}
            ref = closed[wing](om, de, *pv)
            scales = _scales(p, wing, om)
            q = om / (2 * math.pi) * _integral_over_wingbeat(fn, om, de, pv, scales)
            for i in range(6):
                err.setdefault((wing, i), []).append((float(ref[i]), q[i], scales[i]))
    return {k: Quadrature(points, max_relative_error(v)) for k, v in err.items()}


def jacobian(points: int = POINTS) -> Quadrature:
    """Eqs 30-33 at any operating point: the symbolic Jacobian of the closed form against quadrature of
    the differentiated instantaneous model. The half-stroke limits move with (omega, delta), but the
    integrand vanishes there (phidot = 0 at each stroke reversal), so Leibniz's rule leaves
    d/du [omega/(2 pi) int G dt] = (d omega/du)/(2 pi) int G dt + omega/(2 pi) int dG/du dt."""
    jac = cycle_average.average_wrench_jacobian()
    args = tuple(s.INPUTS) + LUMPED
    closed = sp.lambdify(args, jac.tolist(), "scipy")
    rng = _rng("jacobian")
    pairs = []
    for _ in range(points):
        p = sampling.point(rng)
        pv = [p[v] for v in LUMPED]
        u = {}
        for wing in ("L", "R"):
            u[wing] = sampling.wing_inputs(rng)
        ref = closed(u["L"][0], u["L"][1], u["R"][0], u["R"][1], *pv)
        for wing, cols in (("L", (0, 1)), ("R", (2, 3))):
            om, de = u[wing]
            fns = _wing_integrands(wing)
            value = {k: v[0] for k, v in fns.items()}
            scales = _scales(p, wing, om)
            for col, var in zip(cols, (s.omega, s.delta)):
                part = {k: fns[k][1][var] for k in fns}
                q = om / (2 * math.pi) * _integral_over_wingbeat(part, om, de, pv, [x / om for x in scales])
                if var is s.omega:
                    q += _integral_over_wingbeat(value, om, de, pv, scales) / (2 * math.pi)
                for i in range(6):
                    pairs.append((float(ref[i][col]), q[i], scales[i] / om))
    return Quadrature(points, max_relative_error(pairs))


def hover(points: int = POINTS) -> Quadrature:
    """The closed-form hover frequency against a root of the quadrature-averaged total lift minus weight."""
    from scipy.optimize import brentq

    w0 = sp.lambdify((s.k_L, s.A, s.m, s.g), allocation.hover_frequency(), "math")
    th_u, th_d = split_cycle.phases()
    lift = {}
    for wing in ("L", "R"):
        for stroke, th in (("U", th_u), ("D", th_d)):
            x = forces.body_wrench(wing, stroke)[0].subs({s.phi: s.A * sp.cos(th) + s.eta,
                                                         s.phidot: sp.diff(s.A * sp.cos(th) + s.eta, s.t)})
            lift[wing, stroke] = sp.lambdify((s.t, s.omega, s.delta) + LUMPED, x, "math")
    rng = _rng("hover")
    pairs = []
    for _ in range(points):
        p = sampling.point(rng)
        pv = [p[v] for v in LUMPED]
        weight = p[s.m] * p[s.g]

        def excess(om):
            t1, period = math.pi / om, 2 * math.pi / om
            total = sum(_quad(lambda tt: lift[w, "U"](tt, om, 0.0, *pv), 0.0, t1)
                        + _quad(lambda tt: lift[w, "D"](tt, om, 0.0, *pv), t1, period) for w in ("L", "R"))
            return om / (2 * math.pi) * total - weight

        ref = w0(p[s.k_L], p[s.A], p[s.m], p[s.g])
        root = brentq(excess, 0.5 * ref, 2.0 * ref, xtol=1e-14 * ref, rtol=1e-15, maxiter=200)
        pairs.append((ref, root, ref))
    return Quadrature(points, max_relative_error(pairs))


def effectiveness(points: int = POINTS) -> Quadrature:
    """The 5x5 hover effectiveness against quadrature (Leibniz's rule as in `jacobian`, and for the
    bob-weight the derivative of the instantaneous moments with respect to zeta)."""
    E = allocation.effectiveness()
    closed = sp.lambdify((s.omega_0,) + LUMPED, E.tolist(), "scipy")
    rows = [s.WRENCH_NAMES.index(n) for n in allocation.ALLOCATED_OUTPUTS]
    rng = _rng("effectiveness")
    pairs = []
    for _ in range(points):
        p = sampling.point(rng)
        pv = [p[v] for v in LUMPED]
        om = p[s.omega]
        ref = closed(om, *pv)
        total_scale = [a + b for a, b in zip(_scales(p, "L", om), _scales(p, "R", om))]
        zeta_col = [0.0] * 6
        for wing, cols in (("L", (0, 1)), ("R", (2, 3))):
            fns = _wing_integrands(wing)
            value = {k: v[0] for k, v in fns.items()}
            scales = _scales(p, wing, om)
            for col, var in zip(cols, (s.omega, s.delta)):
                part = {k: fns[k][1][var] for k in fns}
                q = om / (2 * math.pi) * _integral_over_wingbeat(part, om, 0.0, pv, [x / om for x in scales])
                if var is s.omega:
                    q += _integral_over_wingbeat(value, om, 0.0, pv, scales) / (2 * math.pi)
                for r, i in enumerate(rows):
                    pairs.append((float(ref[r][col]), q[i], total_scale[i] / om))
            # zeta lowers both hinges: d/d(zeta) = -d/d(dz_W)
            dz = s.offsets(wing)[1]
            dfn = _wing_integrands(wing, (dz,))
            part = {k: dfn[k][1][dz] for k in dfn}
            lever = abs(p[s.x_cp]) + abs(p[s.y_cp]) + p[s.w] / 2 + abs(p[s.dx_R]) + abs(p[s.dz_R])
            q = om / (2 * math.pi) * _integral_over_wingbeat(part, om, 0.0, pv, [x / lever for x in scales])
            for i in range(6):
                zeta_col[i] -= q[i]
        lever = abs(p[s.x_cp]) + abs(p[s.y_cp]) + p[s.w] / 2 + abs(p[s.dx_R]) + abs(p[s.dz_R])
        for r, i in enumerate(rows):
            # d(moment)/d(zeta) ~ force: the moment scale divided by the lever scale
            pairs.append((float(ref[r][4]), zeta_col[i], total_scale[i] / lever))
    return Quadrature(points, max_relative_error(pairs))
