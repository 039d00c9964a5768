"""The thorax's response to the PWM drive, numerically exact: piecewise matrix exponentials.

The input is constant on each piece of the wingbeat, so the state there is x(tau) = x_eq + e^{A tau}
(x_k - x_eq) with x_eq = -A^-1 b u the equilibrium of that piece. The periodic steady state starts from
the x_0 that returns to itself after one period: x_0 = M x_0 + m with (M, m) the product of the two
pieces' augmented exponentials exp([[A, b u], [0, 0]] tau), solved as (I - M) x_0 = m.

A and b are those of `thorax.state_space()`, lambdified: the numbers follow the derivation. The filter
must be underdamped (Q > 1/2) so that e^{A tau} has the closed form used for fast evaluation:
e^{-a tau} (cos(b tau) I + sin(b tau)/b (A + a I)), a = omega_n/(2Q), b = omega_n sqrt(1 - 1/(4Q^2)).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import mpmath
import numpy as np
import sympy as sp

from . import pwm, thorax
from .symbols import K_DC, Q, V_0, d, n, omega_0, omega_n

GAUSS_NODES = 48  # per piece between switches and zeros of phidot: the integrand is analytic there


# 2x2 determinant and inverse written out: LAPACK calls on tiny matrices cost more than they compute
# (and far more when its threads compete for a loaded machine).
def _det2(M: np.ndarray) -> float:
    return float(M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0])


def _inv2(M: np.ndarray) -> np.ndarray:
    return np.array([[M[1, 1], -M[0, 1]], [-M[1, 0], M[0, 0]]]) / _det2(M)


@lru_cache(maxsize=None)
def gauss_legendre(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(nodes)


@lru_cache(maxsize=None)
def _matrices():
    A, b = thorax.state_space()
    return sp.lambdify((omega_n, Q, K_DC), (A, b), "numpy")


@dataclass(frozen=True)
class Thorax:
    omega_n: float
    Q: float
    K_DC: float

    def __post_init__(self):
        for name in ("omega_n", "Q", "K_DC"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if self.Q <= 0.5:
            raise ValueError(f"Q must be > 0.5 (an underdamped, resonant thorax), got {self.Q!r}")

    @cached_property
    def A(self) -> np.ndarray:
        return np.asarray(_matrices()(self.omega_n, self.Q, self.K_DC)[0], dtype=float)

    @cached_property
    def b(self) -> np.ndarray:
        return np.asarray(_matrices()(self.omega_n, self.Q, self.K_DC)[1], dtype=float).reshape(2)

    @cached_property
    def decay(self) -> float:
        return float(-np.trace(self.A) / 2)

    @cached_property
    def damped_frequency(self) -> float:
        return math.sqrt(_det2(self.A) - self.decay**2)

    @cached_property
    def A_inv(self) -> np.ndarray:
        return _inv2(self.A)

    def exp(self, tau: np.ndarray) -> np.ndarray:
        """e^{A tau} for an array of tau: shape (..., 2, 2), closed form."""
        tau = np.asarray(tau, dtype=float)
        a, w = self.decay, self.damped_frequency
        M = self.A + a * np.eye(2)
        env = np.exp(-a * tau)[..., None, None]
        return env * (np.cos(w * tau)[..., None, None] * np.eye(2) + (np.sin(w * tau) / w)[..., None, None] * M)

    def equilibrium(self, u: float) -> np.ndarray:
        return -self.A_inv @ (self.b * u)

    def propagator(self, u: float, tau: float) -> np.ndarray:
        """3x3 exp([[A, b u], [0, 0]] tau) by mpmath's general expm at 30 digits, for cross-checks."""
        with mpmath.workdps(30):
            M = mpmath.zeros(3, 3)
            for i in range(2):
                for j in range(2):
                    M[i, j] = mpmath.mpf(float(self.A[i, j])) * tau
                M[i, 2] = mpmath.mpf(float(self.b[i])) * u * tau
            E = mpmath.expm(M)
            return np.array([[float(E[i, j]) for j in range(3)] for i in range(3)])


@dataclass
class Piece:
    """Constant input u on [t0, t1), starting from state x0."""
    t0: float
    t1: float
    u: float
    x0: np.ndarray
    thorax: Thorax = field(repr=False)

    def state(self, tt: np.ndarray) -> np.ndarray:
        """(..., 2) state at absolute times tt inside the piece."""
        xe = self.thorax.equilibrium(self.u)
        E = self.thorax.exp(np.asarray(tt) - self.t0)
        return xe + E @ (self.x0 - xe)

    def end_state(self) -> np.ndarray:
        return self.state(np.array(self.t1))

    def rate_zeros(self) -> list[float]:
        """Times where phidot = 0: phidot(tau) = e^{-a tau} (c1 cos(w tau) + c2 sin(w tau))."""
        th = self.thorax
        delta = self.x0 - th.equilibrium(self.u)
        a, w = th.decay, th.damped_frequency
        c1 = delta[1]
        c2 = ((th.A + a * np.eye(2)) @ delta)[1] / w
        if c1 == 0 and c2 == 0:
            return []
        base = math.atan2(c2, c1) + math.pi / 2  # zeros at w tau = base + k pi
        span = self.t1 - self.t0
        out = []
        k = math.ceil((-base) / math.pi)
        while True:
            tau = (base + k * math.pi) / w
            if tau >= span:
                break
            if tau > 0:
                out.append(self.t0 + tau)
            k += 1
        return out


@dataclass
class Drive:
    """The PWM drive of Eq 16 at frequency omega_0 (rad/s), duty d and amplitude V_0."""
    V_0: float
    d: float
    omega_0: float

    @property
    def period(self) -> float:
        return 2 * math.pi / self.omega_0

    def levels(self) -> list[tuple[float, float, float]]:
        T = self.period
        return [(0.0, self.d * T, self.V_0), (self.d * T, T, -self.V_0)]


def periodic_initial_state(th: Thorax, drive: Drive) -> np.ndarray:
    """x_0 with x(T) = x_0: one period maps (x, 1) by the product of the pieces' augmented exponentials
    exp([[A, b u], [0, 0]] h) = [[e^{A h}, (I - e^{A h}) x_eq], [0, 1]]; its fixed point solves
    (I - M) x_0 = m."""
    M = np.eye(3)
    for t0, t1, u in drive.levels():
        E = th.exp(np.array(t1 - t0))
        P = np.eye(3)
        P[:2, :2] = E
        P[:2, 2] = (np.eye(2) - E) @ th.equilibrium(u)
        M = P @ M
    return _inv2(np.eye(2) - M[:2, :2]) @ M[:2, 2]


def cycle(th: Thorax, drive: Drive, x0: np.ndarray | None = None, start: float = 0.0) -> list[Piece]:
    """The pieces of one wingbeat from state x0 (default: the periodic steady state)."""
    x = periodic_initial_state(th, drive) if x0 is None else np.asarray(x0, dtype=float)
    pieces = []
    for t0, t1, u in drive.levels():
        p = Piece(start + t0, start + t1, u, x, th)
        pieces.append(p)
        x = p.end_state()
    return pieces


def cycle_integral(pieces: list[Piece], integrand, nodes: int = GAUSS_NODES) -> np.ndarray:
    """int over the cycle of integrand(phi, phidot) (vector-valued), Gauss-Legendre on each analytic
    sub-piece between the input switches and the zeros of phidot (where |phidot| has its kink)."""
    gl_x, gl_w = gauss_legendre(nodes)
    total = 0.0
    for p in pieces:
        cuts = [p.t0] + p.rate_zeros() + [p.t1]
        for a, b in zip(cuts[:-1], cuts[1:]):
            tt = (b - a) / 2 * gl_x + (a + b) / 2
            x = p.state(tt)
            vals = np.asarray(integrand(x[:, 0], x[:, 1]))
            total = total + (b - a) / 2 * (vals @ gl_w)
    return np.asarray(total)


# ------------------------------------------------------------------------- the Fourier route (Table I)

@lru_cache(maxsize=None)
def _table1_functions():
    tab = pwm.table1()
    args = (n, omega_0, d, V_0, K_DC, omega_n, Q)
    return sp.lambdify(args, [tab[0, 1], tab[1, 1], tab[1, 2]], "numpy")


def fourier_coefficients(th: Thorax, drive: Drive, harmonics: int) -> tuple[float, np.ndarray, np.ndarray]:
    """(Phi_DC, Phi_n, Phidot_n) for n = 1..harmonics from the derived Table I."""
    nn = np.arange(1, harmonics + 1, dtype=float)
    dc, ph, pd = _table1_functions()(nn, drive.omega_0, drive.d, drive.V_0, th.K_DC, th.omega_n, th.Q)
    return float(np.real(dc if np.ndim(dc) == 0 else dc[0])), np.asarray(ph, complex), np.asarray(pd, complex)


def fourier_state(th: Thorax, drive: Drive, harmonics: int, tt: np.ndarray) -> np.ndarray:
    """(phi, phidot) of Eq 17's series truncated after `harmonics` terms, at times tt: shape (len, 2)."""
    dc, ph, pd = fourier_coefficients(th, drive, harmonics)
    tt = np.asarray(tt, dtype=float)
    # exp(j n w t) for n = 1..N as running products of exp(j w t): N multiplications instead of N
    # exponentials, with a rounding drift of about N eps, far below the truncation error studied
    base = np.exp(1j * drive.omega_0 * tt)
    e = np.cumprod(np.broadcast_to(base[:, None], (tt.size, harmonics)), axis=1)
    # elementwise sums, not a BLAS product: a threaded BLAS call leaves its workers spinning, which
    # costs more on a shared machine than the product saves
    return np.stack([dc + np.real(e * ph).sum(axis=1), np.real(e * pd).sum(axis=1)], axis=-1)
