"""The actuator-thorax-wing filter (Eqs 13-14) and its free response (Eqs 20-21).

Section III characterises the filter by its DC gain K_DC, resonant frequency omega_n and quality
factor Q; the standard second-order system with those three numbers is
    phi'' + (omega_n / Q) phi' + omega_n^2 phi = K_DC omega_n^2 v,
whose static deflection is K_DC v. Everything below is derived from that equation.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .symbols import K_DC, Q, omega_n, s

OMEGA = sp.Symbol("omega", positive=True)  # a real frequency, for s = j omega


def filter_ode(x: sp.Expr, xdot: sp.Expr, xddot: sp.Expr, v: sp.Expr) -> sp.Expr:
    """Residual of the defining second-order equation."""
    return xddot + omega_n / Q * xdot + omega_n**2 * x - K_DC * omega_n**2 * v


@lru_cache(maxsize=None)
def state_space() -> tuple[sp.Matrix, sp.Matrix]:
    """(A, b) of d/dt (phi, phidot) = A (phi, phidot) + b v, read off the ODE solved for phi''."""
    x, xd, xdd, v = sp.symbols("x xd xdd v", real=True)
    acc = sp.solve(filter_ode(x, xd, xdd, v), xdd)[0]
    rhs = sp.Matrix([xd, acc])
    return rhs.jacobian(sp.Matrix([x, xd])), rhs.jacobian(sp.Matrix([v]))


@lru_cache(maxsize=None)
def transfer_functions() -> sp.Matrix:
    """(Phi/V, Phidot/V) = (s I - A)^-1 b, from the Laplace transform at zero initial state (Eq 14)."""
    A, b = state_space()
    return ((s * sp.eye(2) - A).inv() * b).applyfunc(sp.factor)


@lru_cache(maxsize=None)
def characteristics() -> dict[str, sp.Expr]:
    """DC gain, the gain at resonance |F(j omega_n)| (= K_DC Q for this Q) and the velocity peak."""
    Fs, Fdot = transfer_functions()
    at_wn = Fs.subs(s, sp.I * omega_n)
    mag2 = sp.simplify(sp.expand_complex(Fdot.subs(s, sp.I * OMEGA) * sp.conjugate(Fdot.subs(s, sp.I * OMEGA))))
    peak = sp.solve(sp.diff(mag2, OMEGA), OMEGA)
    return {"dc_gain": sp.simplify(Fs.subs(s, 0)), "resonant_gain": sp.simplify(sp.Abs(at_wn)),
            "velocity_gain_squared": mag2, "velocity_peak": peak}


@lru_cache(maxsize=None)
def free_response_matrix() -> sp.Matrix:
    """Eq 20: the transient Delta x = x - x' obeys the unforced system (superposition), matrix A."""
    A, _ = state_space()
    return A


@lru_cache(maxsize=None)
def eigenvalues() -> list[sp.Expr]:
    """Roots of det(lambda I - A) = 0 (Eq 21), ordered (+ root, - root)."""
    lam = sp.Symbol("lambda")
    roots = sp.solve((lam * sp.eye(2) - free_response_matrix()).det(), lam)
    return sorted((sp.simplify(r) for r in roots), key=lambda r: sp.default_sort_key(r))


def underdamped_eigenvalues() -> tuple[sp.Expr, sp.Expr]:
    """Real part and imaginary part magnitude for Q > 1/2: -omega_n/(2Q) +- j omega_n sqrt(4Q^2 - 1)/(2Q)."""
    lam = sp.Symbol("lambda")
    char = sp.expand((lam * sp.eye(2) - free_response_matrix()).det())
    a, b = sp.symbols("a b", real=True)
    # lambda = a + j b: real and imaginary parts of the characteristic polynomial vanish
    poly = sp.expand(char.subs(lam, a + sp.I * b))
    sol = sp.solve([sp.re(poly), sp.im(poly)], [a, b], dict=True)
    complex_pair = [x for x in sol if x[b] != 0]
    re = sp.simplify(complex_pair[0][a])
    im = sp.factor(sp.sqrt(sp.factor(complex_pair[0][b] ** 2)))
    return re, im


def time_constant() -> sp.Expr:
    """1 / |Re lambda| of the underdamped filter: the transient's envelope is exp(-t / tau)."""
    re, _ = underdamped_eigenvalues()
    return sp.simplify(-1 / re)
