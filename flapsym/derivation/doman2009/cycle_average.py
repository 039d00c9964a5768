"""Cycle averages (Eqs 28-68) by a change of variable to the wing phase.

On a half-stroke of oscillator frequency Omega the wing phase theta runs over an interval of length pi,
phi = A cos(theta) + eta and phidot = -A Omega sin(theta). Every instantaneous force and moment is
phidot^2 times a polynomial in sin(phi) and cos(phi) (Eq 6 and Tables 3-4), so its time integral over the
half-stroke is A^2 Omega times a combination of three basis integrals in theta, each proven once below.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import forces, split_cycle
from .symbols import A, Omega, eta, inputs, phi, phidot, sigma, theta, u


# ----------------------------------------------------------------------------- the three basis integrals

@lru_cache(maxsize=None)
def bessel_cos_integral() -> sp.Expr:
    """int_{-1}^{1} sqrt(1 - u^2) cos(A u) du = pi J1(A) / A.

    The integrand is even, so the interval folds to [0, 1]; SymPy then evaluates it through Meijer-G
    (plain `integrate` over theta leaves it unevaluated)."""
    f = sp.sqrt(1 - u**2) * sp.cos(A * u)
    assert sp.simplify(f.subs(u, -u) - f) == 0, "integrand not even"
    half = sp.integrate(f, (u, 0, 1), meijerg=True)
    return sp.simplify(2 * half)


@lru_cache(maxsize=None)
def bessel_sin_integral() -> sp.Expr:
    """int_{-1}^{1} sqrt(1 - u^2) sin(A u) du = 0: the integrand is odd (proven, not integrated)."""
    f = sp.sqrt(1 - u**2) * sp.sin(A * u)
    assert sp.simplify(f.subs(u, -u) + f) == 0, "integrand not odd"
    return sp.Integer(0)


@lru_cache(maxsize=None)
def half_stroke_basis() -> dict[str, sp.Expr]:
    """The basis integrals over a half-stroke, identical on [0, pi] and on [pi, 2 pi].

    With u = cos(theta), sin(theta)^2 d(theta) = -sin(theta) du. On [0, pi] sin(theta) = +sqrt(1 - u^2)
    and u runs 1 -> -1; on [pi, 2 pi] sin(theta) = -sqrt(1 - u^2) and u runs -1 -> 1: both give
    int_{-1}^{1} sqrt(1 - u^2) f(u) du. cos(A u + eta) and sin(A u + eta) are expanded in eta.
    """
    jc, js = bessel_cos_integral(), bessel_sin_integral()
    return {
        "1": sp.integrate(sp.sin(theta) ** 2, (theta, 0, sp.pi)),
        "sin": sp.cos(eta) * js + sp.sin(eta) * jc,  # int sin^2(theta) sin(A cos(theta) + eta)
        "cos": sp.cos(eta) * jc - sp.sin(eta) * js,  # int sin^2(theta) cos(A cos(theta) + eta)
    }


# ------------------------------------------------------------------------------------ half-stroke averages

_S, _C = sp.symbols("S_phi C_phi", real=True)


def trig_coefficients(expr: sp.Expr) -> dict[str, sp.Expr]:
    """Write a polynomial in sin(phi), cos(phi) as p0 + p_s sin(phi) + p_c cos(phi), reducing by
    sin^2 + cos^2 = 1. Anything else is refused: the basis above would not cover it."""
    poly_expr = sp.expand(expr).subs({sp.sin(phi): _S, sp.cos(phi): _C})
    if poly_expr.has(phi):
        raise ValueError(f"integrand depends on phi other than through sin(phi), cos(phi): {expr}")
    _, rem = sp.reduced(poly_expr, [_S**2 + _C**2 - 1], _S, _C, order="lex")
    poly = sp.Poly(rem, _C, _S)
    out = {"1": sp.Integer(0), "sin": sp.Integer(0), "cos": sp.Integer(0)}
    for (pc, ps), coeff in poly.terms():
        key = {(0, 0): "1", (0, 1): "sin", (1, 0): "cos"}.get((pc, ps))
        if key is None:
            raise ValueError(f"term sin(phi)^{ps} cos(phi)^{pc} is outside the half-stroke basis")
        out[key] = coeff
    return out


def half_stroke_integral(instantaneous: sp.Expr, frequency: sp.Expr = Omega) -> sp.Expr:
    """int G dt over one half-stroke of the given oscillator frequency, G a function of phi and phidot."""
    per_rate = sp.cancel(instantaneous / phidot**2)
    if per_rate.has(phidot):
        raise ValueError(f"integrand is not phidot^2 times a function of phi: {instantaneous}")
    basis = half_stroke_basis()
    coeffs = trig_coefficients(per_rate)
    # dt = d(theta) / Omega and phidot^2 = A^2 Omega^2 sin(theta)^2
    return A**2 * frequency * sum(coeffs[k] * basis[k] for k in ("1", "sin", "cos"))


@lru_cache(maxsize=None)
def wing_average(wing: str, keep_sigma: bool = False) -> sp.Matrix:
    """Eq 29 for one wing: (X, Y, Z, L, M, N) averaged over one wingbeat of (omega_W, delta_W).

    With keep_sigma the downstroke frequency stays written as omega + sigma, as the paper prints it."""
    w_sym, d_sym = inputs(wing)
    up_freq = w_sym - d_sym
    down_freq = (w_sym + sigma) if keep_sigma else split_cycle.half_stroke_frequencies(w_sym, d_sym)[1]
    up = forces.body_wrench(wing, "U")
    down = forces.body_wrench(wing, "D")
    avg = [
        w_sym / (2 * sp.pi) * (half_stroke_integral(up[i], up_freq) + half_stroke_integral(down[i], down_freq))
        for i in range(6)
    ]
    return sp.ImmutableMatrix(sp.Matrix(avg).applyfunc(sp.factor))


@lru_cache(maxsize=None)
def average_wrench() -> sp.Matrix:
    """Total cycle-averaged body wrench of both wings, as a function of (omega_L, delta_L, omega_R,
    delta_R) and the lumped parameters."""
    return sp.ImmutableMatrix(wing_average("L") + wing_average("R"))


@lru_cache(maxsize=None)
def average_wrench_jacobian() -> sp.Matrix:
    """Eqs 30-33 at any operating point: d(averaged wrench) / d(omega_L, delta_L, omega_R, delta_R).
    Each wing's average depends on its own inputs only, so the Jacobian is built wing by wing."""
    blocks = [wing_average(w).jacobian(sp.Matrix(inputs(w))).applyfunc(sp.factor) for w in ("L", "R")]
    return sp.ImmutableMatrix(sp.Matrix.hstack(*blocks))


# ------------------------------------------------------------------------------ the paper's I1 ... I6

def definite_integrals() -> dict[str, sp.Expr]:
    """Eqs 34-39 derived at the paper's A = 1, eta = 0, in time, through the wing phase."""
    up, down = split_cycle.half_stroke_frequencies()
    basis = {k: v.subs({A: 1, eta: 0}) for k, v in half_stroke_basis().items()}
    return {
        "I1": sp.simplify(basis["1"] / up),
        "I2": sp.simplify(basis["sin"] / up),
        "I3": sp.simplify(basis["cos"] / up),
        "I4": sp.simplify(basis["1"] / down),
        "I5": sp.simplify(basis["sin"] / down),
        "I6": sp.simplify(basis["cos"] / down),
    }


def definite_integrands() -> dict[str, tuple[sp.Expr, sp.Expr, sp.Expr]]:
    """The integrands and limits of Eqs 34-39 in time, as the paper defines them (for quadrature)."""
    th_u, th_d = split_cycle.phases()
    t1, period = split_cycle.upstroke_end(), split_cycle.period()
    return {
        "I1": (sp.sin(th_u) ** 2, 0, t1),
        "I2": (sp.sin(th_u) ** 2 * sp.sin(sp.cos(th_u)), 0, t1),
        "I3": (sp.sin(th_u) ** 2 * sp.cos(sp.cos(th_u)), 0, t1),
        "I4": (sp.sin(th_d) ** 2, t1, period),
        "I5": (sp.sin(th_d) ** 2 * sp.sin(sp.cos(th_d)), t1, period),
        "I6": (sp.sin(th_d) ** 2 * sp.cos(sp.cos(th_d)), t1, period),
    }




# ---------------------------------------------------------- the paper's integrals, evaluated as printed

def time_integral(integral: sp.Integral, frequencies: dict) -> sp.Expr:
    """Evaluate a printed half-stroke integral in t (A = 1, eta = 0) through the wing phase.

    `frequencies` maps (omega_W, delta_W) -> (sigma_W, xi_W) symbols used in the printed downstroke
    phase (omega_W + sigma_W) t + xi_W; the limits must be one of the two half-strokes of that wing."""
    (var, lo, hi), = integral.limits
    f = integral.function
    for (w_sym, d_sym), (sig, xi_sym) in frequencies.items():
        t1, period = sp.pi / (w_sym - d_sym), 2 * sp.pi / w_sym
        if sp.simplify(lo) == 0 and sp.simplify(hi - t1) == 0:
            freq, t_of_theta = w_sym - d_sym, theta / (w_sym - d_sym)
        elif sp.simplify(lo - t1) == 0 and sp.simplify(hi - period) == 0:
            freq, t_of_theta = w_sym + sig, (theta - xi_sym) / (w_sym + sig)
        else:
            continue
        g = sp.expand(f.subs(var, t_of_theta))
        if g.has(var) or not g.has(theta) and g != 0:
            continue
        per = sp.cancel(g / sp.sin(theta) ** 2).subs(sp.cos(theta), phi)
        if per.has(theta):
            raise ValueError(f"integrand is not sin^2(theta) F(cos(theta)): {f}")
        basis = {k: v.subs({A: 1, eta: 0}) for k, v in half_stroke_basis().items()}
        coeffs = trig_coefficients(per)
        return sum(coeffs[k] * basis[k] for k in ("1", "sin", "cos")) / freq
    raise ValueError(f"limits ({lo}, {hi}) are not a half-stroke of any wing")


def evaluate_time_integrals(expr: sp.Expr, frequencies: dict) -> sp.Expr:
    return expr.replace(lambda e: isinstance(e, sp.Integral), lambda e: time_integral(e, frequencies))
