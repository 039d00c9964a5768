"""Closed loop: hover held by a linear feedback designed on the averaged model, through the allocation.

schenato2003 only. The feedback is an LQR on the averaged dynamics linearised at hover (the Jacobians by
CasADi's AD of the generated averaged_flight_dynamics), in the error state e = (dp, dv, dtheta, domega)
with q = q_hover (1, dtheta / 2), commanding the virtual input w of Eq 11, mapped to the wing parameters
by the generated pseudo-inverse: u = u_hover + B^+ w. Both wings share the period T, so the inputs
change at each wingbeat start kT, the start of both wings' wingbeats. The feedback reads the averaged
model's state there, estimated from the last wingbeat: its mean (Simpson's rule on every smooth
interval), where the wingbeat's own oscillation averages out, carried half a wingbeat on by the
generated averaged dynamics. Fed the instantaneous state at kT instead, the feedback would hold the
phase of the oscillation there, an O(T) offset, as an error to remove.

doman2009 is not flown here: its wings run at their own frequencies, so each starts its wingbeats at
its own times, and the generated flight_dynamics takes one time t that each wing reduces modulo its own
period from t = 0; a wing whose frequency changes at its own wingbeat start would need its own phase
origin as an input of the generated function.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.linalg import solve_continuous_are

from .integrate import GRID, Integrator, check_envelope, dynamics, kinks, normalised
from .vehicle import Craft, load_function

# Bryson's rule: the error each state may have, and the size of each virtual input (w is per f_0, tau_0)
STATE_SCALE = (1e-4,) * 3 + (1e-2,) * 3 + (0.1,) * 3 + (5.0,) * 3
INTEGRAL_SCALE = 5e-6  # m s, the integral of the position error (its poles near 10 rad/s)
INPUT_SCALE = 0.002  # closed-loop poles below 35 rad/s, far below the wingbeat (800 rad/s)
PERTURBATIONS = ((3e-3, -2e-3, 2e-3, 0, 0, 0, math.radians(5), math.radians(-3), math.radians(4), 2.0, -1.0, 1.0),
                 (-2e-3, 1e-3, -3e-3, 0.02, 0, -0.01, math.radians(-4), math.radians(2), math.radians(-5), -1.0, 2.0, 0.5))
BLOCKS = {"position": slice(0, 3), "velocity": slice(3, 6), "attitude": slice(6, 9), "rate": slice(9, 12)}
FACTORS = (1.0, 0.5, 0.25)
# The residual limit cycle's predicted order in T (derived). The aerodynamic wrench depends on time only,
# not on the state, so its zero-mean part ftilde(q, t / T) = (0, R(q) f~(t) / m, 0, J^-1 tau~(t)) depends
# on the state through q alone, and the first-order near-identity term T W(t / T) has v and omega rows
# only: the second-order correction of the averaged dynamics, the mean of (d ftilde / dx) W, vanishes, and
# the averaged closed loop's equilibrium moves by O(T^2). About it the flapping vehicle oscillates by
# O(T) in v and omega and by O(T^2) in p and q (as in open loop); the feedback reads the averaged state
# (its estimate is O(T^2) off), so it adds no O(T) offset.
PREDICTED = {"position": 2, "velocity": 1, "attitude": 2, "rate": 1}
STATE_NAMES = ("p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "theta_x", "theta_y", "theta_z", "omega_x", "omega_y",
               "omega_z")


def _qmul(a, b):
    aw, av, bw, bv = a[0], np.asarray(a[1:]), b[0], np.asarray(b[1:])
    return np.r_[aw * bw - av @ bv, aw * bv + bw * av + np.cross(av, bv)]


def error_state(x: np.ndarray, q_hover) -> np.ndarray:
    """(dp, dv, dtheta, domega): dtheta = 2 vec(q_hover* q), the scalar part made positive."""
    conj = np.r_[q_hover[0], -np.asarray(q_hover[1:])]
    dq = _qmul(conj, x[6:10] / np.linalg.norm(x[6:10]))
    dq = dq if dq[0] >= 0 else -dq
    return np.r_[x[0:6], 2 * dq[1:], x[10:13]]


def error_states(xs: np.ndarray, q_hover) -> np.ndarray:
    """error_state of each column of xs (13 x n), at once."""
    q = xs[6:10] / np.linalg.norm(xs[6:10], axis=0)
    w0, v0 = q_hover[0], -np.asarray(q_hover[1:], float)[:, None]
    w = w0 * q[0] - (v0 * q[1:]).sum(axis=0)
    v = w0 * q[1:] + q[0] * v0 + np.cross(v0, q[1:], axis=0)
    v = v * np.where(w >= 0, 1.0, -1.0)
    return np.vstack([xs[0:6], 2 * v, xs[10:13]]).T


def state_of(e: np.ndarray, q_hover) -> np.ndarray:
    dq = np.r_[1.0, e[6:9] / 2]
    q = _qmul(q_hover, dq / np.linalg.norm(dq))
    return np.r_[e[0:6], q, e[9:12]]


@dataclass
class Design:
    A: np.ndarray  # 12 x 12, error state
    B: np.ndarray  # 12 x 5, virtual input w
    K: np.ndarray  # w = -K (e, z): z the time integral of the position error
    rank: int
    uncontrollable: list
    poles: np.ndarray


def design(craft: Craft) -> Design:
    """The LQR of the averaged model linearised at hover, commanding w through u = u_hover + B^+ w."""
    f = load_function(craft.paper, "averaged_flight_dynamics")
    x, u = ca.SX.sym("x", 13), ca.SX.sym("u", 6)
    rhs = f(craft.p, craft.body, u, x)
    jac = ca.Function("hover_jacobians", [x, u], [ca.jacobian(rhs, x), ca.jacobian(rhs, u)])
    Ax, Bu = (np.array(m) for m in jac(craft.x_hover, craft.u_hover))
    # e -> x and x -> e at hover, by differences of the exact maps (they are smooth and linear there)
    qh = craft.x_hover[6:10]
    G = np.column_stack([(state_of(d, qh) - state_of(-d, qh)) / 2e-7 for d in np.eye(12) * 1e-7])
    H = np.column_stack([(error_state(craft.x_hover + d, qh) - error_state(craft.x_hover - d, qh)) / 2e-7
                         for d in np.eye(13) * 1e-7])
    _, B_pinv = load_function(craft.paper, "input_map")(craft.p)
    B_pinv = np.array(B_pinv)
    A, B = H @ Ax @ G, H @ Bu @ B_pinv
    C = np.hstack([np.linalg.matrix_power(A, k) @ B for k in range(12)])
    sv = np.linalg.svd(C, compute_uv=True)
    rank = int(np.sum(sv[1] > sv[1][0] * 1e-9))
    uncontrollable = [sv[0][:, k] for k in range(rank, 12)]
    # integral action on position: a constant force error (the batch's +-10 %) leaves no offset
    Aa = np.block([[A, np.zeros((12, 3))], [np.eye(3, 12), np.zeros((3, 3))]])
    Ba = np.vstack([B, np.zeros((3, B.shape[1]))])
    Q = np.diag(np.r_[1 / np.square(STATE_SCALE), [1 / INTEGRAL_SCALE**2] * 3])
    R = np.eye(B.shape[1]) / INPUT_SCALE**2
    P = solve_continuous_are(Aa, Ba, Q, R)
    K = np.linalg.solve(R, Ba.T @ P)
    return Design(A, B, K, rank, uncontrollable, np.linalg.eigvals(Aa - Ba @ K))


def fly_hover(craft: Craft, d: Design, e0, wingbeats: int, integrator: Integrator | None = None,
              force_scale: float = 1.0):
    """The instantaneous model from x = state_of(e0), the inputs set at each wingbeat start from the
    sampled error; force_scale multiplies the force constant F (a parameter error the design ignores).
    Returns (times, error states, the averaged state's error estimated at each wingbeat start)."""
    integrator = integrator or dynamics(craft.paper, averaged=False)
    _, B_pinv = load_function(craft.paper, "input_map")(craft.p)
    B_pinv = np.array(B_pinv)
    p = craft.p.copy()
    p[0] *= force_scale
    qh = craft.x_hover[6:10]
    x = state_of(np.asarray(e0, float), qh)
    T = craft.period
    times, errors = [0.0], [error_state(x, qh)]
    averaged = load_function(craft.paper, "averaged_flight_dynamics")
    estimate, u = x, craft.u_hover
    estimates = [error_state(x, qh)]
    z = np.zeros(3)
    for k in range(wingbeats):
        e_hat = error_state(estimate, qh)
        w = -d.K @ np.r_[e_hat, z]
        z = z + T * e_hat[0:3]
        u = craft.u_hover + B_pinv @ w
        u[[0, 3]] = np.clip(u[[0, 3]], 0.05, 0.95)  # the domain of rho, with room: saturation
        u[[1, 4]] = np.maximum(u[[1, 4]], -0.9)
        edges = kinks(craft, u, k * T, (k + 1) * T)
        integral = np.zeros(13)
        for a, b in zip(edges[:-1], edges[1:]):
            xs = integrator.interval(x, (p, craft.body, u), a, b)
            times.extend(a + g * (b - a) for g in GRID)
            errors.extend(error_states(xs, qh))
            # Simpson's rule on the interval's five points (its start and GRID), where x is smooth
            integral += (b - a) / 12 * (x + 4 * xs[:, 0] + 2 * xs[:, 1] + 4 * xs[:, 2] + xs[:, 3])
            x = normalised(xs[:, -1])
            check_envelope(x, b)
        # what the averaged model's state is at the next wingbeat start: the wingbeat's mean (the
        # oscillation averages out, to O(T^2)) carried half a wingbeat on by the averaged dynamics
        mean = integral / T
        estimate = mean + T / 2 * np.array(averaged(craft.p, craft.body, u, mean)).ravel()
        estimates.append(error_state(estimate, qh))
    return np.array(times), np.array(errors), np.array(estimates)


def summary(times, errors, estimates, period: float, tail_wingbeats: int = 20) -> dict:
    """Per block, the residual limit-cycle amplitude (the largest error over the last `tail_wingbeats`);
    convergence (the averaged state's error at the wingbeat starts, weighted by STATE_SCALE, ends below a
    fifth of its initial size); the settling time (after which that weighted error stays below 5 % of its
    initial size, or twice its final level if that is larger)."""
    late = times >= times[-1] - tail_wingbeats * period
    weighted = np.linalg.norm(estimates / np.asarray(STATE_SCALE), axis=1)
    level = float(weighted[-tail_wingbeats:].max())
    bound = max(0.05 * weighted[0], 2 * level)
    outside = np.nonzero(weighted > bound)[0]
    return {"residual": {n: float(np.linalg.norm(errors[late][:, rows], axis=1).max()) for n, rows in BLOCKS.items()},
            "converged": bool(level < 0.2 * weighted[0]),
            "settling_s": float(outside[-1] + 1) * period if len(outside) else 0.0,
            "final_weighted_error": level, "initial_weighted_error": float(weighted[0])}


def _order(periods, values) -> float:
    return float(np.polyfit(np.log(periods), np.log(values), 1)[0])


def measure(craft: Craft, wingbeats: int = 150, factors=FACTORS, batch: int = 100, batch_wingbeats: int = 60,
            seed: int = 2003, progress=None, perturbations=PERTURBATIONS) -> dict:
    """The design, the nominal perturbations flown at each period of `factors` (the averaged wrench held
    fixed) with each block's residual and its fitted order, and a batch of random perturbations with
    force-constant errors of +-10 % at the nominal period."""
    d = design(craft)
    input_rank = int(np.linalg.matrix_rank(d.B))
    nominal = []
    for i, e0 in enumerate(perturbations):
        runs = []
        for k in factors:
            ck = craft.scaled(k)
            t, e, est = fly_hover(ck, design(ck), e0, int(round(wingbeats / k)))
            runs.append({"period_s": ck.period, **summary(t, e, est, ck.period)})
            if progress:
                progress(f"perturbation {i + 1}, T x {k}")
        periods = [r["period_s"] for r in runs]
        orders = {n: {"fitted_order": _order(periods, [r["residual"][n] for r in runs]),
                      "predicted_order": PREDICTED[n]} for n in BLOCKS}
        nominal.append({"initial_error": list(map(float, e0)), "runs": runs, "orders": orders})
    rng = np.random.default_rng(seed)
    scale = np.r_[[3e-3] * 3, [0.02] * 3, [math.radians(5)] * 3, [2.0] * 3]
    outcomes = []
    for j in range(batch):
        e0 = rng.uniform(-1, 1, 12) * scale
        force = float(rng.uniform(0.9, 1.1))
        try:
            t, e, est = fly_hover(craft, d, e0, batch_wingbeats, force_scale=force)
            outcomes.append({"force_scale": force, **summary(t, e, est, craft.period)})
        except Exception as exc:  # a diverged member of the batch is counted, not fatal
            outcomes.append({"force_scale": force, "converged": False, "diverged": str(exc)})
        if progress and (j + 1) % 10 == 0:
            progress(f"batch {j + 1}/{batch}")
    done = [o for o in outcomes if "residual" in o]
    return {
        "controllability_rank": d.rank, "states": 12, "virtual_inputs": int(d.B.shape[1]), "input_rank": input_rank,
        "uncontrollable_directions": [{n: round(float(v), 3) for n, v in zip(STATE_NAMES, u) if abs(v) > 1e-3}
                                      for u in d.uncontrollable],
        "closed_loop_poles_rad_s": sorted(float(abs(p)) for p in d.poles),
        "gain": d.K.tolist(),
        "nominal": nominal,
        "batch": {"runs": batch, "wingbeats": batch_wingbeats, "force_constant_error": 0.1,
                  "converged": sum(bool(o["converged"]) for o in outcomes),
                  "worst_final_weighted_error": max(o["final_weighted_error"] for o in done) if done else None,
                  "worst_residual": {n: max(o["residual"][n] for o in done) for n in BLOCKS} if done else None,
                  "worst_settling_s": max(o["settling_s"] for o in done) if done else None},
    }
