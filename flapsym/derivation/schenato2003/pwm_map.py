"""The map Pi of Eq 19: drive (V_0, d, omega_0) -> mean wrench (f_z, f_x, tau_y) of the PWM-driven
thorax (Eq 18, Figs 4-6), evaluated on the exact periodic steady state, and the paper's claims about it.

The nominal drive is the paper's (150 Hz, d = 0.5, omega_n = 2 pi 150 rad/s, Q = 3). The paper gives
no F, L, K_DC or V_0: flapsym takes a blowfly-sized F = rho_a C A_w L^2 / 4 (rho_a = 1.2 kg/m^3,
C = 3.5, A_w = 25 mm^2, L = 7 mm) and K_DC V_0 = pi / (4 Q) rad, for which the stroke's fundamental at
resonance has amplitude 1 rad (the A_0 = 1 rad scale of Section II). Signs and ranks below do not
depend on F and L; the catalogue checks that the frequency where the duty slopes change sign does not
depend on K_DC V_0 either.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy import integrate, optimize

from . import periodic_state as ps
from . import pwm
from .symbols import F, L, phi, phidot

NOMINAL_HZ = 150.0
NOMINAL_DUTY = 0.5
NOMINAL = {"F": 0.25 * 1.2 * 3.5 * 25e-6 * 7e-3**2, "L": 7e-3, "omega_n": 2 * math.pi * 150.0, "Q": 3.0,
           "V_0": 100.0, "K_DC": math.pi / (4 * 3.0 * 100.0)}
PARAM_NAMES = ("F", "L", "K_DC", "omega_n", "Q", "V_0")


def checked_params(params: dict | None) -> dict:
    """Nominal values overridden by `params` (a mapping of PARAM_NAMES); each finite and > 0."""
    out = dict(NOMINAL)
    for key, value in (params or {}).items():
        if key not in PARAM_NAMES:
            raise ValueError(f"params: unknown name {key!r}; allowed: {', '.join(PARAM_NAMES)}")
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"params[{key!r}] must be a real number, got {value!r}") from None
        if not math.isfinite(v) or v <= 0:
            raise ValueError(f"params[{key!r}] must be finite and > 0, got {value!r}")
        out[key] = v
    if out["Q"] <= 0.5:
        raise ValueError(f"params['Q'] must be > 0.5 (underdamped thorax), got {out['Q']!r}")
    return out


def check_drive(frequency_hz, duty) -> tuple[float, float]:
    try:
        f, dd = float(frequency_hz), float(duty)
    except (TypeError, ValueError):
        raise ValueError(f"frequency_hz and duty must be real numbers, got {frequency_hz!r}, {duty!r}") from None
    if not math.isfinite(f) or f <= 0:
        raise ValueError(f"frequency_hz must be finite and > 0 Hz, got {frequency_hz!r}")
    if not math.isfinite(dd) or not 0.0 < dd < 1.0:
        raise ValueError(f"duty must be in the open interval (0, 1), got {duty!r}")
    return f, dd


@lru_cache(maxsize=None)
def _integrand():
    kept, _ = pwm.symmetric_wrench()
    return sp.lambdify((phi, phidot, F, L), list(kept), "numpy")


def _setup(params: dict, frequency_hz: float, duty: float, V_0: float | None = None):
    th = ps.Thorax(params["omega_n"], params["Q"], params["K_DC"])
    drive = ps.Drive(params["V_0"] if V_0 is None else V_0, duty, 2 * math.pi * frequency_hz)
    return th, drive


def integrand(params: dict):
    f = _integrand()
    Fv, Lv = params["F"], params["L"]
    return lambda p, q: np.asarray(np.broadcast_arrays(*f(p, q, Fv, Lv)))


def mean_wrench(frequency_hz: float, duty: float, params: dict | None = None, V_0: float | None = None) -> np.ndarray:
    """(f_z, f_x, tau_y) averaged over the drive period, on the exact periodic steady state."""
    p = checked_params(params)
    th, drive = _setup(p, frequency_hz, duty, V_0)
    return ps.cycle_integral(ps.cycle(th, drive), integrand(p)) / drive.period


def mean_wrench_adaptive(frequency_hz: float, duty: float, params: dict | None = None) -> np.ndarray:
    """The same mean by adaptive quadrature (scipy quad_vec) over each input piece, not told where
    phidot vanishes: an independent check of the Gauss-Legendre route."""
    p = checked_params(params)
    th, drive = _setup(p, frequency_hz, duty)
    f = integrand(p)
    total = np.zeros(3)
    for piece in ps.cycle(th, drive):
        def g(tt, piece=piece):
            x = piece.state(np.array([tt]))
            return f(x[:, 0], x[:, 1])[:, 0]
        total += integrate.quad_vec(g, piece.t0, piece.t1, epsabs=0.0, epsrel=1e-13, limit=2000)[0]
    return total / drive.period


def mean_lift_exact(frequency_hz: float, duty: float, params: dict | None = None) -> float:
    """f_z in closed form: 2F/T sum over pieces of delta^T W(h) delta, where phidot = e2^T e^{A s} delta on
    a piece and W(h) = int_0^h e^{A^T s} e2 e2^T e^{A s} ds solves the Lyapunov identity
    A^T W + W A = e^{A^T h} e2 e2^T e^{A h} - e2 e2^T (differentiate the integrand, integrate over s)."""
    p = checked_params(params)
    th, drive = _setup(p, frequency_hz, duty)
    A = th.A
    C = np.array([[0.0, 0.0], [0.0, 1.0]])
    # A^T W + W A for symmetric W = [[w0, w1], [w1, w2]], as a 3x3 map on (w0, w1, w2)
    K = np.array([[2 * A[0, 0], 2 * A[1, 0], 0.0],
                  [A[0, 1], A[0, 0] + A[1, 1], A[1, 0]],
                  [0.0, 2 * A[0, 1], 2 * A[1, 1]]])
    total = 0.0
    for piece in ps.cycle(th, drive):
        E = th.exp(np.array(piece.t1 - piece.t0))
        R = E.T @ C @ E - C
        w0, w1, w2 = np.linalg.solve(K, np.array([R[0, 0], R[0, 1], R[1, 1]]))
        W = np.array([[w0, w1], [w1, w2]])
        delta = piece.x0 - th.equilibrium(piece.u)
        total += delta @ W @ delta
    return 2 * p["F"] * total / drive.period


def mean_wrench_fourier(frequency_hz: float, duty: float, harmonics: int, params: dict | None = None) -> np.ndarray:
    """(f_z, f_x, tau_y) on Eq 17's series truncated after `harmonics` terms of Table I; the zeros of the
    truncated phidot are bracketed on a fine grid and refined, then Gauss-Legendre on each piece."""
    p = checked_params(params)
    th, drive = _setup(p, frequency_hz, duty)
    T = drive.period

    def rate(tt):
        return ps.fourier_state(th, drive, harmonics, tt)[:, 1]

    grid = np.linspace(0.0, T, 64 * harmonics + 2001)
    r = rate(grid)
    idx = np.nonzero(np.sign(r[:-1]) * np.sign(r[1:]) < 0)[0]
    lo, hi, r_lo = grid[idx], grid[idx + 1], r[idx]
    for _ in range(60):  # bisection of every bracket at once, to below 1e-15 T
        mid = (lo + hi) / 2
        r_mid = rate(mid)
        left = np.sign(r_mid) == np.sign(r_lo)
        lo, r_lo = np.where(left, mid, lo), np.where(left, r_mid, r_lo)
        hi = np.where(left, hi, mid)
    cuts = np.r_[0.0, (lo + hi) / 2, T]
    # the truncated series oscillates up to `harmonics` times per period: subdivide accordingly
    edges = [np.linspace(a, b, max(1, int(math.ceil(harmonics * (b - a) / T))) + 1) for a, b in zip(cuts[:-1], cuts[1:])]
    panels = np.concatenate([np.column_stack([e[:-1], e[1:]]) for e in edges])
    x_gl, w_gl = ps.gauss_legendre(ps.GAUSS_NODES)
    half = (panels[:, 1] - panels[:, 0]) / 2
    nodes = (half[:, None] * x_gl + (panels[:, 0] + panels[:, 1])[:, None] / 2).ravel()
    x = ps.fourier_state(th, drive, harmonics, nodes)
    vals = integrand(p)(x[:, 0], x[:, 1]).reshape(3, len(panels), ps.GAUSS_NODES)
    return np.einsum("kpn,n,p->k", vals, w_gl, half) / T


# ------------------------------------------------------------------------------------ the claims

def duty_slopes(frequency_hz: float, params: dict | None = None, eps: float = 1e-3) -> np.ndarray:
    """d(f_z, f_x, tau_y)/dd at d = 1/2 by Richardson-extrapolated central differences."""
    def cd(h):
        return (mean_wrench(frequency_hz, 0.5 + h, params) - mean_wrench(frequency_hz, 0.5 - h, params)) / (2 * h)
    return (4 * cd(eps / 2) - cd(eps)) / 3


def sign_change_frequency(component: int, lo: float, hi: float, params: dict | None = None) -> float:
    """Frequency (Hz) in (lo, hi) where the duty slope of component (1: f_x, 2: tau_y) changes sign."""
    return optimize.brentq(lambda f: duty_slopes(f, params)[component], lo, hi, xtol=1e-6)


def reversal_at_switch_frequency(lo: float = 140.0, hi: float = 150.0, params: dict | None = None) -> float:
    """Frequency (Hz) at which the symmetric drive (d = 1/2) switches exactly at the stroke reversals:
    phidot = 0 at t = 0 in the periodic steady state. A property of the linear filter alone."""
    p = checked_params(params)

    def rate_at_switch(f):
        th, drive = _setup(p, f, 0.5)
        return ps.periodic_initial_state(th, drive)[1]

    return optimize.brentq(rate_at_switch, lo, hi, xtol=1e-9)


def quadrant_signs(df_hz: float, dd: float, params: dict | None = None) -> dict[tuple[str, str], tuple[int, int, np.ndarray]]:
    """Signs of (f_x, tau_y) at (150 +- df_hz, 0.5 +- dd), keyed like the paper's rows ('>'/'<' for
    omega_0 against 2 pi 150, '>'/'<' for d against 0.5)."""
    out = {}
    for fs, fsign in ((">", 1), ("<", -1)):
        for ds, dsign in ((">", 1), ("<", -1)):
            w = mean_wrench(NOMINAL_HZ + fsign * df_hz, NOMINAL_DUTY + dsign * dd, params)
            out[(fs, ds)] = (int(np.sign(w[1])), int(np.sign(w[2])), w)
    return out


def lift_maximum(params: dict | None = None) -> dict:
    """The maximum of the exact mean lift over frequency at d = 1/2, and the curvature in d there."""
    res = optimize.minimize_scalar(lambda f: -mean_lift_exact(f, 0.5, params), bracket=(145.0, 150.0, 155.0),
                                   tol=1e-9)
    f_star = float(res.x)
    top = mean_lift_exact(f_star, 0.5, params)
    nominal = mean_lift_exact(NOMINAL_HZ, 0.5, params)
    h = 1e-3
    d2 = (mean_lift_exact(NOMINAL_HZ, 0.5 + h, params) - 2 * nominal + mean_lift_exact(NOMINAL_HZ, 0.5 - h, params)) / h**2
    hf = 1e-2
    df = (mean_lift_exact(NOMINAL_HZ + hf, 0.5, params) - mean_lift_exact(NOMINAL_HZ - hf, 0.5, params)) / (2 * hf)
    dd = (mean_lift_exact(NOMINAL_HZ, 0.5 + h, params) - mean_lift_exact(NOMINAL_HZ, 0.5 - h, params)) / (2 * h)
    f2 = (mean_lift_exact(NOMINAL_HZ + hf, 0.5, params) - 2 * nominal + mean_lift_exact(NOMINAL_HZ - hf, 0.5, params)) / hf**2
    return {"f_star_hz": f_star, "lift_at_max": top, "lift_at_nominal": nominal, "d2_duty": d2, "d2_freq": f2,
            "slope_freq": df, "slope_duty": dd}


def pi_jacobian(params: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """d(f_z, f_x, tau_y)/d(V_0, d, omega_0) at the nominal drive, Richardson central differences; also
    its columns scaled by the nominal input sizes (V_0, 1, omega_0) and rows by (f_z, f_z, L f_z)."""
    p = checked_params(params)
    V0, w0 = p["V_0"], 2 * math.pi * NOMINAL_HZ

    def at(dv=0.0, dd=0.0, dw=0.0):
        return mean_wrench((w0 + dw) / (2 * math.pi), NOMINAL_DUTY + dd, p, V_0=V0 + dv)

    def cd(step, key):
        hs = {"v": (step * V0, 0, 0), "d": (0, step, 0), "w": (0, 0, step * w0)}[key]
        plus, minus = at(*hs), at(*(-x for x in hs))
        return (plus - minus) / (2 * max(hs, key=abs))

    cols = []
    for key in ("v", "d", "w"):
        h = 1e-3
        cols.append((4 * cd(h / 2, key) - cd(h, key)) / 3)
    J = np.column_stack(cols)
    fz = at()[0]
    scaled = np.diag([1 / fz, 1 / fz, 1 / (p["L"] * fz)]) @ J @ np.diag([V0, 1.0, w0])
    return J, scaled


def settling(frequency_hz: float, duty_from: float, duty_to: float, cycles: int = 6,
             params: dict | None = None) -> list[np.ndarray]:
    """Mean wrench of each wingbeat after the duty switches at t = 0 from duty_from to duty_to (Fig 6)."""
    p = checked_params(params)
    th, old = _setup(p, frequency_hz, duty_from)
    _, new = _setup(p, frequency_hz, duty_to)
    x = ps.periodic_initial_state(th, old)
    out = []
    for k in range(cycles):
        pieces = ps.cycle(th, new, x0=x, start=k * new.period)
        out.append(ps.cycle_integral(pieces, integrand(p)) / new.period)
        x = pieces[-1].end_state()
    return out


def phase_plane_area(frequency_hz: float, duty: float, params: dict | None = None, samples: int = 20001) -> float:
    """Area enclosed by the steady-state loop in the (phi, phidot) plane, by the shoelace formula."""
    p = checked_params(params)
    th, drive = _setup(p, frequency_hz, duty)
    pieces = ps.cycle(th, drive)
    tt = np.linspace(0.0, drive.period, samples)
    x = np.concatenate([pc.state(tt[(tt >= pc.t0) & (tt < pc.t1)]) for pc in pieces])
    xs, ys = x[:, 0], x[:, 1]
    return 0.5 * abs(np.dot(xs, np.roll(ys, -1)) - np.dot(ys, np.roll(xs, -1)))
