"""Numerical checks of the closed forms (scipy quadrature and ODE integration).

Every check draws its points with a fixed seed and reports the largest error relative to the output's
natural scale: for one wing's averaged force, that wing's mean F phidot^2 = 4 F A_0^2 (1 + kappa)^2 /
(T^2 rho (1 - rho)); for a torque, L times that; for a derivative by rho, kappa or gamma, the same over
rho (1 - rho), (1 + kappa) or 1/A_0; for B, max(1, 1/A_0) (its largest entries); for the thorax's
Fourier coefficients and states, the largest |phi| and |phidot| over the cycle; for the PWM mean wrench,
the mean lift f_z (forces) and L f_z (torque).
"""
from __future__ import annotations

import math
import random
import warnings
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy import integrate

from . import averaging, delayed_stall, linearisation, periodic_state, pwm_map, sampling, triangle_wave
from . import symbols as s
from ..catalogue import Quadrature, max_relative_error

POINTS = 50
QUAD = {"epsabs": 0.0, "epsrel": 1e-12, "norm": "max", "limit": 400}  # 1e-12: double precision's floor
GEOMETRY = (s.F, s.L, s.A_0, s.T, s.rho, s.kappa, s.gamma)


def _rng(name: str) -> random.Random:
    return random.Random(f"schenato2003:{name}")


# ---------------------------------------------------------------------------- the averaged wrench

@lru_cache(maxsize=None)
def _half_stroke_integrands(wing: str):
    """For each half-stroke: the instantaneous wrench along the stroke line and its partial derivatives
    by (rho, kappa, gamma), lambdified in (t, F, L, A_0, T, rho, kappa, gamma)."""
    out = {}
    for name, h in triangle_wave.half_strokes().items():
        g = delayed_stall.along(delayed_stall.wing_wrench(wing), h["phi"], h["rate"])
        args = (s.t,) + GEOMETRY
        out[name] = (sp.lambdify(args, list(g), "numpy"),
                     {v: sp.lambdify(args, list(g.diff(v)), "numpy") for v in (s.rho, s.kappa, s.gamma)})
    return out


def _wing_scales(p: dict) -> np.ndarray:
    sf = 4 * p[s.F] * p[s.A_0] ** 2 * (1 + p[s.kappa]) ** 2 / (p[s.T] ** 2 * p[s.rho] * (1 - p[s.rho]))
    return np.array([sf] * 3 + [sf * p[s.L]] * 3)


def _geometry_point(rng: random.Random) -> dict:
    p = sampling.lumped(rng)
    p[s.rho], p[s.kappa], p[s.gamma] = sampling.wing(rng)
    return p


def _average_by_quadrature(fns: dict, args: list, scales: np.ndarray, T: float, rho: float) -> np.ndarray:
    inv = 1.0 / scales
    down = integrate.quad_vec(lambda tt: np.asarray(fns["down"](tt, *args), float) * inv, 0.0, rho * T, **QUAD)[0]
    up = integrate.quad_vec(lambda tt: np.asarray(fns["up"](tt, *args), float) * inv, rho * T, T, **QUAD)[0]
    return (down + up) / inv / T


def averages(points: int = POINTS) -> dict[tuple[str, int], Quadrature]:
    """Eqs 9-10 derived, each wing's six components, against quadrature of Eq 6 in time."""
    rng = _rng("averages")
    err: dict = {}
    for wing in s.WINGS:
        closed = sp.lambdify(GEOMETRY, list(averaging.wing_average_generic(wing)), "numpy")
        fns = {k: v[0] for k, v in _half_stroke_integrands(wing).items()}
        for _ in range(points):
            p = _geometry_point(rng)
            args = [p[v] for v in GEOMETRY]
            scales = _wing_scales(p)
            q = _average_by_quadrature(fns, args, scales, p[s.T], p[s.rho])
            ref = closed(*args)
            for i in range(6):
                err.setdefault((wing, i), []).append((float(ref[i]), q[i], scales[i]))
    return {k: Quadrature(points, max_relative_error(v)) for k, v in err.items()}


def _leibniz_jacobian(wing: str, p: dict) -> dict:
    """d(average)/d(rho, kappa, gamma) by quadrature of the differentiated integrand; the switch rho T
    moves with rho, so Leibniz's rule adds (g_down - g_up) at t = rho T (phidot jumps there)."""
    fns = _half_stroke_integrands(wing)
    args = [p[v] for v in GEOMETRY]
    T, rho = p[s.T], p[s.rho]
    base = _wing_scales(p)
    col_scale = {s.rho: base / (rho * (1 - rho)), s.kappa: base / (1 + p[s.kappa]), s.gamma: base * p[s.A_0]}
    out = {}
    for v in (s.rho, s.kappa, s.gamma):
        part = {k: fns[k][1][v] for k in fns}
        q = _average_by_quadrature(part, args, col_scale[v], T, rho)
        if v is s.rho:
            jump = np.asarray(fns["down"][0](rho * T, *args), float) - np.asarray(fns["up"][0](rho * T, *args), float)
            q = q + jump
        out[v] = (q, col_scale[v])
    return out


def jacobian(points: int = POINTS) -> Quadrature:
    """The symbolic 6x6 Jacobian of the averaged wrench at random nu against Leibniz quadrature."""
    rng = _rng("jacobian")
    pairs = []
    for wing in s.WINGS:
        closed = sp.lambdify(GEOMETRY, averaging.wing_average_generic(wing).jacobian(
            sp.Matrix([s.rho, s.kappa, s.gamma])).tolist(), "numpy")
        for _ in range(points):
            p = _geometry_point(rng)
            ref = np.asarray(closed(*[p[v] for v in GEOMETRY]), float)
            for j, (v, (q, sc)) in enumerate(_leibniz_jacobian(wing, p).items()):
                pairs.extend((ref[i, j], q[i], sc[i]) for i in range(6))
    return Quadrature(points, max_relative_error(pairs))


def input_map(points: int = POINTS) -> Quadrature:
    """B (5x6) at hover against Leibniz quadrature of the instantaneous wrench, normalised by f_0, tau_0."""
    B = sp.lambdify((s.F, s.L, s.A_0, s.T), linearisation.input_map().tolist(), "numpy")
    rows = [s.WRENCH_NAMES.index(r) for r in linearisation.ROWS]
    rng = _rng("input_map")
    pairs = []
    for _ in range(points):
        p = sampling.lumped(rng)
        p.update({s.rho: 0.5, s.kappa: 0.0, s.gamma: 0.0})
        f0 = 32 * p[s.F] * p[s.A_0] ** 2 / p[s.T] ** 2
        norm = [f0, f0, f0 * p[s.L] * p[s.A_0], f0 * p[s.L] * p[s.A_0], f0 * p[s.L] * p[s.A_0]]
        ref = np.asarray(B(p[s.F], p[s.L], p[s.A_0], p[s.T]), float)
        scale = max(1.0, 1.0 / p[s.A_0])
        for k, wing in enumerate(s.WINGS):
            jac = _leibniz_jacobian(wing, p)
            for j, v in enumerate((s.rho, s.kappa, s.gamma)):
                q = jac[v][0]
                for r, i in enumerate(rows):
                    pairs.append((ref[r, 3 * k + j], q[i] / norm[r], scale))
    return Quadrature(points, max_relative_error(pairs))


# ------------------------------------------------------------------------------ thorax and PWM drive

def _thorax_point(rng: random.Random):
    th = sampling.thorax(rng)
    dr = sampling.drive(rng, th[s.omega_n])
    thorax = periodic_state.Thorax(th[s.omega_n], th[s.Q], th[s.K_DC])
    drive = periodic_state.Drive(th[s.V_0], dr[s.d], dr[s.omega_0])
    return thorax, drive


def _state_scales(pieces) -> np.ndarray:
    x = np.concatenate([pc.state(np.linspace(pc.t0, pc.t1, 400)) for pc in pieces])
    return np.max(np.abs(x), axis=0)


def table1(points: int = POINTS) -> Quadrature:
    """Table I derived: (2/T) int x exp(-j n omega_0 t) dt of the exact periodic state against
    V_n F(j n omega_0) and V_n Fdot(j n omega_0), and the DC row, for random n in 1..20. The state is
    analytic on each input piece; composite Gauss-Legendre with 2n + 4 panels of 48 nodes per piece
    resolves the n oscillations of the kernel to double precision."""
    rng = _rng("table1")
    x_gl, w_gl = periodic_state.gauss_legendre(48)
    pairs = []
    for _ in range(points):
        th, dr = _thorax_point(rng)
        nh = rng.randint(1, 20)
        pieces = periodic_state.cycle(th, dr)
        T, w0 = dr.period, dr.omega_0
        scale = _state_scales(pieces)
        dc, ph, pd = periodic_state.fourier_coefficients(th, dr, nh)
        coef, mean = np.zeros(2, complex), np.zeros(2)
        for pc in pieces:
            edges = np.linspace(pc.t0, pc.t1, 2 * nh + 5)
            half = (edges[1:] - edges[:-1]) / 2
            tt = (half[:, None] * x_gl + (edges[1:] + edges[:-1])[:, None] / 2).ravel()
            wts = (half[:, None] * w_gl).ravel()
            x = pc.state(tt)
            coef += (np.exp(-1j * nh * w0 * tt) * wts) @ x
            mean += wts @ x
        coef *= 2 / T
        mean /= T
        pairs += [(0.0, abs(coef[0] - ph[-1]), scale[0]), (0.0, abs(coef[1] - pd[-1]), scale[1]),
                  (dc, mean[0], scale[0]), (0.0, mean[1], scale[1])]
    return Quadrature(points, max_relative_error(pairs))


def square_wave(points: int = POINTS) -> Quadrature:
    """The square wave's one-sided coefficients (Eq 17 convention) against quadrature; scale V_0."""
    from . import pwm

    vdc, _ = pwm.square_wave_coefficients()
    vn = pwm.square_wave_coefficient_closed()
    args = (s.n, s.omega_0, s.d, s.V_0)
    fdc, fvn = sp.lambdify(args, vdc, "numpy"), sp.lambdify(args, vn, "numpy")
    rng = _rng("square_wave")
    pairs = []
    for _ in range(points):
        th, dr = _thorax_point(rng)
        nh = rng.randint(1, 20)
        T = dr.period
        acc = np.zeros(3)
        for t0, t1, u in dr.levels():
            f = lambda tt, u=u: np.array([u * math.cos(nh * dr.omega_0 * tt), -u * math.sin(nh * dr.omega_0 * tt), u])
            acc += integrate.quad_vec(f, t0, t1, **QUAD)[0]
        ref = complex(fvn(nh, dr.omega_0, dr.d, dr.V_0))
        pairs += [(0.0, abs(2 / T * complex(acc[0], acc[1]) - ref), dr.V_0),
                  (float(fdc(nh, dr.omega_0, dr.d, dr.V_0)), acc[2] / T, dr.V_0)]
    return Quadrature(points, max_relative_error(pairs))


def _ode_cycle(th, dr, pieces, Fv: float, Lv: float):
    """Integrate the filter and the three wrench integrals through one period with DOP853 from the
    periodic initial state: returns the state at each switch and the mean wrench."""
    A, b = th.A, th.b
    scale = _state_scales(pieces)

    def rhs(tt, y, u):
        q = y[1]
        return [q, A[1, 0] * y[0] + A[1, 1] * q + b[1] * u,
                2 * Fv * q * q, -2 * Fv * q * abs(q) * math.cos(y[0]), -2 * Fv * Lv * q * q * math.sin(y[0])]

    fz_scale = 2 * Fv * scale[1] ** 2
    atol = np.r_[scale * 1e-15, [fz_scale * dr.period * 1e-16] * 2, [fz_scale * Lv * dr.period * 1e-16]]
    def reversal(tt, y, u):  # phidot = 0: |phidot| has a kink there, so each integration stops at it
        return y[1]

    reversal.terminal = True
    y = np.r_[pieces[0].x0, 0.0, 0.0, 0.0]
    ends = []
    for t0, t1, u in dr.levels():
        # integrate up to each stroke reversal (located by the integrator itself, not from the closed
        # form) and restart there: no step straddles the kink, so the error no longer depends on where
        # the adaptive steps happen to fall (which differs between machines at round-off level)
        while True:
            # the next reversal crosses zero against the way phidot is heading now
            heading = y[1] if y[1] != 0.0 else rhs(t0, y, u)[1]
            reversal.direction = -1.0 if heading > 0 else 1.0
            sol = integrate.solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=1e-13, atol=atol, args=(u,),
                                      events=reversal)
            if sol.status == 1:
                t0, y = float(sol.t_events[0][0]), sol.y_events[0][0].copy()
                y[1] = 0.0
                continue
            y = sol.y[:, -1]
            break
        ends.append(y[:2].copy())
    return ends, y[2:] / dr.period, scale


def pwm_drive(points: int = POINTS) -> dict[str, Quadrature]:
    """At random thoraxes and drives: the periodic state (matrix exponentials) against DOP853 through one
    period; the mean wrench (Gauss-Legendre on the exact state) against the integrals carried by the
    same ODE run; the mean lift against its closed form (Lyapunov identity); the closed-form augmented
    exponential against mpmath's general expm."""
    rng = _rng("pwm")
    err = {"periodic_state": [], "mean_wrench": [], "mean_lift": [], "expm": [], "gauss_nodes": []}
    for _ in range(points):
        th, dr = _thorax_point(rng)
        geo = sampling.lumped(rng)
        params = {"F": geo[s.F], "L": geo[s.L], "K_DC": th.K_DC, "omega_n": th.omega_n, "Q": th.Q, "V_0": dr.V_0}
        pieces = periodic_state.cycle(th, dr)
        ends, ode_mean, scale = _ode_cycle(th, dr, pieces, geo[s.F], geo[s.L])
        for pc, e in zip(pieces, ends):
            x_end = pc.end_state()
            err["periodic_state"] += [(x_end[i], e[i], scale[i]) for i in range(2)]
        f_hz = dr.omega_0 / (2 * math.pi)
        mean = pwm_map.mean_wrench(f_hz, dr.d, params)
        sc = [mean[0], mean[0], mean[0] * geo[s.L]]
        err["mean_wrench"] += [(mean[i], ode_mean[i], sc[i]) for i in range(3)]
        err["mean_lift"].append((pwm_map.mean_lift_exact(f_hz, dr.d, params), mean[0], mean[0]))
        fine = periodic_state.cycle_integral(pieces, pwm_map.integrand(pwm_map.checked_params(params)), nodes=96) / dr.period
        err["gauss_nodes"] += [(mean[i], fine[i], sc[i]) for i in range(3)]
        h = dr.d * dr.period
        # the augmented exponential of the first piece, closed form against mpmath's expm; entries of
        # e^{A h} scale as [[1, 1/omega_n], [omega_n, 1]], the last column as max|x|
        u0 = dr.levels()[0][2]
        E = th.exp(np.array(h))
        closed = np.c_[E, (np.eye(2) - E) @ th.equilibrium(u0)]
        general = th.propagator(u0, h)[:2, :]
        unit = np.array([[1.0, 1.0 / th.omega_n, scale[0]], [th.omega_n, 1.0, scale[1]]])
        err["expm"] += list(zip(closed.ravel(), general.ravel(), unit.ravel()))
    return {k: Quadrature(points, max_relative_error(v)) for k, v in err.items()}


# --------------------------------------------------------------------- Fourier series convergence

HARMONICS = (1, 2, 4, 8, 16, 32, 64, 128, 256, 512)


def fourier_convergence(th, dr, harmonics=HARMONICS, samples: int = 4001) -> dict:
    """Largest error of the truncated series (Eq 17 with Table I) against the exact periodic state, for
    phi and phidot relative to their largest values, and the fitted algebraic rates over the last half."""
    pieces = periodic_state.cycle(th, dr)
    tt = np.unique(np.r_[np.linspace(0.0, dr.period, samples), [pc.t1 for pc in pieces[:-1]]])
    tt = tt[tt < dr.period]
    exact = np.concatenate([pc.state(tt[(tt >= pc.t0) & (tt < pc.t1)]) for pc in pieces])
    scale = np.max(np.abs(exact), axis=0)
    errs = []
    for N in harmonics:
        approx = periodic_state.fourier_state(th, dr, N, tt)
        errs.append(np.max(np.abs(approx - exact), axis=0) / scale)
    errs = np.array(errs)
    half = len(harmonics) // 2
    logn = np.log(np.asarray(harmonics[half:], float))
    rates = [-np.polyfit(logn, np.log(errs[half:, k]), 1)[0] for k in range(2)]
    return {"harmonics": list(harmonics), "phi": errs[:, 0].tolist(), "phidot": errs[:, 1].tolist(),
            "rate_phi": float(rates[0]), "rate_phidot": float(rates[1])}


def run() -> dict:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # round-off warnings on vanishing components: errors are reported
        out = {"averages": averages(), "jacobian": jacobian(), "input_map": input_map(), "table1": table1(),
               "square_wave": square_wave()}
        out.update(pwm_drive())
    return out
