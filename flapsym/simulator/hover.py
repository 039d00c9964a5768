"""Closed loop: hover held by a linear feedback designed on the averaged model, through the allocation.

The feedback is an LQR on the averaged dynamics linearised at hover (the Jacobians by CasADi's AD of the
generated averaged_flight_dynamics), in the error state e = (dp, dv, dtheta, domega) with
q = q_hover (1, dtheta / 2), commanding a virtual input w mapped to the wing parameters by the generated
allocation: u = u_hover + M w. schenato2003: w of Eq 11 (per f_0, tau_0), M = B^+ (input_map).
doman2009: w = (dX, dZ, L, M, N) per the weight m g and m g y_cp, M = E^-1 (allocation, with the
bob-weight) times those scales; Y has no input of its own.

The inputs are wingbeat parameters, so each wing's change only at the start of its own wingbeat
(Craft.wings): schenato2003's wings share the period T, so all six at kT; doman2009's wings run at their
own frequencies, so each wing's (omega_W, delta_W) at its own starts, counted in the generated
flight_dynamics from its own wingbeat origin t0_W; the bob-weight zeta at either wing's start. At each
start the feedback reads the averaged model's state, estimated from the starting wing's last wingbeat:
its mean (Simpson's rule on every smooth interval), where that wingbeat's oscillation averages out,
carried half a wingbeat on by the generated averaged dynamics. Fed the instantaneous state instead, the
feedback would hold the phase of the oscillation there, an O(T) offset, as an error to remove.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.linalg import solve_continuous_are

from .flights import STATE_NAMES, Flight, error_state, fly_groups, state_of
from .open_loop import fitted_order
from .craft import Craft, FlightError
from .histories import factor_label, of_flight

# Bryson's rule: the error each state may have (m, m/s, rad, rad/s), of the integral of the position error
# (m s), and the size of each virtual input: the vehicle file's (Craft.weights)
PERTURBATIONS = ((3e-3, -2e-3, 2e-3, 0, 0, 0, math.radians(5), math.radians(-3), math.radians(4), 2.0, -1.0, 1.0),
                 (-2e-3, 1e-3, -3e-3, 0.02, 0, -0.01, math.radians(-4), math.radians(2), math.radians(-5), -1.0, 2.0, 0.5))
BLOCKS = {"position": slice(0, 3), "velocity": slice(3, 6), "attitude": slice(6, 9), "rate": slice(9, 12)}
FACTORS = (1.0, 0.5, 0.25)
# the batch's run length: a few settling times, the model's FlightDescription.batch_wingbeats
# The residual limit cycle's predicted order in T (derived). The aerodynamic wrench depends on time only,
# not on the state, so its zero-mean part ftilde(q, t / T) = (0, R(q) f~(t) / m, 0, J^-1 tau~(t)) depends
# on the state through q alone, and the first-order near-identity term T W(t / T) has v and omega rows
# only: the second-order correction of the averaged dynamics, the mean of (d ftilde / dx) W, vanishes, and
# the averaged closed loop's equilibrium moves by O(T^2). About it the flapping vehicle oscillates by
# O(T) in v and omega and by O(T^2) in p and q (as in open loop); the feedback reads the averaged state
# (its estimate is O(T^2) off), so it adds no O(T) offset. doman2009 alike: its wrench too depends on
# time and the inputs only, and with the wings at their own periods ftilde is the sum of two zero-mean
# periodic terms, each of the same orders; their relative phase sets the constant, not the order.
PREDICTED = {"position": 2, "velocity": 1, "attitude": 2, "rate": 1}

@dataclass
class Design:
    A: np.ndarray  # 12 x 12, error state
    B: np.ndarray  # 12 x n_w, virtual input w
    K: np.ndarray  # w = -K (e, z): z the time integral of the position error
    M: np.ndarray  # u = u_hover + M w: the generated allocation
    rank: int
    uncontrollable: list
    poles: np.ndarray
    held: list  # states the LQR cannot move (outside the controllable subspace): held where they are
    modes: np.ndarray | None = None  # each pole's eigenvector of the closed loop in (e, z), a column each


def allocation_map(craft: Craft) -> np.ndarray:
    """M of u = u_hover + M w, from the generated allocation of the craft's model."""
    return craft.flight.allocation_map(craft.function, craft.p, craft.u_hover, craft.body)


def controllable_subspace(A: np.ndarray, B: np.ndarray) -> tuple[int, np.ndarray, np.ndarray]:
    """(rank, orthonormal basis of the controllable subspace, of its complement) from the SVD of the
    controllability matrix [B, AB, ..., A^(n-1) B]; a singular value below 1e-9 of the largest is zero.
    Columns are scaled first (A^k B grows like the k-th power of the norm of A)."""
    n = A.shape[0]
    blocks = [np.linalg.matrix_power(A, k) @ B for k in range(n)]
    C = np.hstack([b / max(np.linalg.norm(b), 1e-300) for b in blocks])
    U, sv, _ = np.linalg.svd(C)
    rank = int(np.sum(sv > sv[0] * 1e-9))
    return rank, U[:, :rank], U[:, rank:]


def augmented(A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the averaged model with integral action on position: the state (e, z), 15 entries."""
    Aa = np.block([[A, np.zeros((12, 3))], [np.eye(3, 12), np.zeros((3, 3))]])
    return Aa, np.vstack([B, np.zeros((3, B.shape[1]))])


def design(craft: Craft, Q: np.ndarray | None = None, R: np.ndarray | None = None) -> Design:
    """The LQR of the averaged model linearised at hover, commanding w through u = u_hover + M w, on the
    controllable subspace of the model with integral action on position. Q (15 x 15: the error state, then
    the integral) and R (per virtual input) are Bryson's from the craft's weights unless given."""
    scales = craft.weights
    f = craft.function("averaged_flight_dynamics")
    x, u = ca.SX.sym("x", 13), ca.SX.sym("u", len(craft.u_hover))
    rhs = f(craft.p, craft.body, u, x)
    jac = ca.Function("hover_jacobians", [x, u], [ca.jacobian(rhs, x), ca.jacobian(rhs, u)])
    Ax, Bu = (np.array(m) for m in jac(craft.x_hover, craft.u_hover))
    # e -> x and x -> e at hover, by differences of the exact maps (they are smooth and linear there)
    qh = craft.x_hover[6:10]
    G = np.column_stack([(state_of(d, qh) - state_of(-d, qh)) / 2e-7 for d in np.eye(12) * 1e-7])
    H = np.column_stack([(error_state(craft.x_hover + d, qh) - error_state(craft.x_hover - d, qh)) / 2e-7
                         for d in np.eye(13) * 1e-7])
    M = allocation_map(craft)
    A, B = H @ Ax @ G, H @ Bu @ M
    rank, _, V_unc = controllable_subspace(A, B)
    # integral action on position: a constant force error (the batch's +-10 %) leaves no offset
    Aa, Ba = augmented(A, B)
    if Q is None:
        Q = np.diag(np.r_[1 / np.square(scales["state"]), [1 / scales["integral"][0]**2] * 3])
    if R is None:
        R = np.diag(1 / np.square(np.broadcast_to(scales["input"], B.shape[1])))
    _, Vc, _ = controllable_subspace(Aa, Ba)
    # the Riccati equation on the controllable subspace (the rest cannot be moved: held)
    Ac, Bc, Qc = Vc.T @ Aa @ Vc, Vc.T @ Ba, Vc.T @ Q @ Vc
    P = solve_continuous_are(Ac, Bc, Qc, R)
    K = np.linalg.solve(R, Bc.T @ P) @ Vc.T
    held = sorted({STATE_NAMES[i] for v in V_unc.T for i in np.nonzero(np.abs(v) > 1e-3)[0]})
    poles, W = np.linalg.eig(Ac - Bc @ K @ Vc)
    return Design(A, B, K, M, rank, list(V_unc.T), poles, held, Vc @ W)


# the batch's random perturbation: each error state component uniform within +- these (m, m/s, rad, rad/s)
BATCH_SCALE = (3e-3,) * 3 + (0.02,) * 3 + (math.radians(5),) * 3 + (2.0,) * 3
BATCH_FORCE_ERROR = 0.1  # each force constant off by up to 10 % (doman2009: k_L and k_D independently)


def batch_draw(rng: np.random.Generator, force_constants: int) -> tuple[np.ndarray, np.ndarray]:
    """A batch member's initial error state and force-constant scales, drawn in that order from rng (a
    seeded generator gives its members one after another: the API's seed flies the first)."""
    e0 = rng.uniform(-1, 1, 12) * np.asarray(BATCH_SCALE)
    return e0, rng.uniform(1 - BATCH_FORCE_ERROR, 1 + BATCH_FORCE_ERROR, force_constants)


def summary(times, errors, estimates, starts, period: float, state_scale, tail_wingbeats: int = 20) -> dict:
    """Per block, the residual limit-cycle amplitude (the largest error over the last `tail_wingbeats`);
    convergence (the averaged state's error at the wingbeat starts, weighted by the state scales, ends
    below a fifth of its initial size); the settling time (after which that weighted error stays below
    5 % of its initial size, or twice its final level if that is larger; the run's length if it did not
    converge)."""
    tail = times[-1] - tail_wingbeats * period
    late = times >= tail
    weighted = np.linalg.norm(estimates / np.asarray(state_scale), axis=1)
    level = float(weighted[starts >= tail].max())
    bound = max(0.05 * weighted[0], 2 * level)
    outside = np.nonzero(weighted > bound)[0]
    converged = bool(level < 0.2 * weighted[0])
    if not converged:  # not settled within the run
        settled = float(times[-1])
    elif not len(outside):
        settled = 0.0
    else:  # the start after the last one outside the bound; the run's end if it never came back inside
        settled = float(starts[outside[-1] + 1]) if outside[-1] + 1 < len(starts) else float(times[-1])
    return {"residual": {n: float(np.linalg.norm(errors[late][:, rows], axis=1).max()) for n, rows in BLOCKS.items()},
            "converged": converged,
            "settling_s": settled,
            "final_weighted_error": level, "initial_weighted_error": float(weighted[0])}


def measure(craft: Craft, wingbeats: int = 150, factors=FACTORS, batch: int = 100, batch_wingbeats: int | None = None,
            seed: int = 2003, progress=None, perturbations=PERTURBATIONS, jobs: int = 1, controller=None,
            sample_rate: float | None = None, histories: bool = False) -> dict:
    """The design, the nominal perturbations flown at each period of `factors` (the averaged wrench held
    fixed) with each block's residual and its fitted order, and a batch of random perturbations with
    force-constant errors of +-10 % at the nominal period. The nominal flights are flown together, and the
    batch together (fly_all); with jobs > 1 the two groups at once, in two processes (fly_groups: the
    same figures whatever jobs is). progress(what, fraction of the work), now and then.

    With `controller` (a function giving a new controller, e.g. the generated C's HoverController) every
    flight is flown by it instead (software_in_loop.GeneratedFlight), fed samples at `sample_rate` Hz, at
    the nominal period only (its gain is the vehicle's own): no fitted orders. With sample_rate alone,
    this feedback's estimate integrates over the same sample intervals. With `histories`, the result's
    "histories" holds each nominal flight's (histories.History, labelled perturbation<i>_<period>)."""
    d = design(craft)
    if controller is not None:
        from .software_in_loop import GeneratedFlight

        factors = (1.0,)

        def flight(ck, dk, e0, n, force=1.0):
            return GeneratedFlight(ck, dk, e0, n, force, sample_rate=sample_rate, controller=controller())
    else:
        def flight(ck, dk, e0, n, force=1.0):
            return Flight(ck, dk, e0, n, force, sample_rate=sample_rate)
    scales = craft.weights["state"]
    batch_wingbeats = batch_wingbeats or craft.flight.batch_wingbeats
    input_rank = int(np.linalg.matrix_rank(d.B))
    scaled = [craft.scaled(k) for k in factors]
    designs = [design(ck) for ck in scaled]
    flights = [flight(ck, dk, np.asarray(e0, float), int(round(wingbeats / k)))
               for e0 in perturbations for k, ck, dk in zip(factors, scaled, designs)]
    rng = np.random.default_rng(seed)
    members = []
    for _ in range(batch):
        e0, draw = batch_draw(rng, len(craft.force_constants))
        members.append(flight(craft, d, e0, batch_wingbeats, draw))
    what = f"nominal perturbations at T, T/2, T/4 and a batch of {batch}"
    fly_groups([flights, members], jobs, progress=progress and (lambda x: progress(what, x)))
    failed = [f.failure for f in flights if f.failure]
    if failed:
        raise FlightError(f"a nominal hover flight diverged: {failed[0]}")
    nominal = []
    for i, e0 in enumerate(perturbations):
        runs = [{"period_s": f.craft.period, **summary(*f.record(), f.craft.period, state_scale=scales)}
                for f in flights[i * len(factors):(i + 1) * len(factors)]]
        periods = [r["period_s"] for r in runs]
        orders = {n: {"fitted_order": fitted_order(periods, [r["residual"][n] for r in runs]),
                      "predicted_order": PREDICTED[n]} for n in BLOCKS} if len(periods) > 1 else {}
        nominal.append({"initial_error": list(map(float, e0)), "runs": runs, "orders": orders})
    outcomes = []
    for f in members:
        force = float(f.force_scale[0]) if len(f.force_scale) == 1 else list(map(float, f.force_scale))
        if f.failure:  # a diverged member of the batch is counted, not fatal
            outcomes.append({"force_scale": force, "converged": False, "diverged": f.failure})
        else:
            outcomes.append({"force_scale": force, **summary(*f.record(), craft.period, state_scale=scales)})
    done = [o for o in outcomes if "residual" in o]
    result = {
        "controllability_rank": d.rank, "states": 12, "virtual_inputs": int(d.B.shape[1]), "input_rank": input_rank,
        "uncontrollable_directions": [{n: round(float(v), 3) for n, v in zip(STATE_NAMES, u) if abs(v) > 1e-3}
                                      for u in d.uncontrollable],
        "held_states": d.held,
        "closed_loop_poles_rad_s": sorted(float(abs(p)) for p in d.poles),
        "gain": d.K.tolist(),
        "nominal": nominal,
        "batch": {"runs": batch, "wingbeats": batch_wingbeats, "force_constant_error": BATCH_FORCE_ERROR,
                  "converged": sum(bool(o["converged"]) for o in outcomes),
                  "diverged": sum("diverged" in o for o in outcomes),
                  "worst_final_weighted_error": max(o["final_weighted_error"] for o in done) if done else None,
                  "worst_residual": {n: max(o["residual"][n] for o in done) for n in BLOCKS} if done else None,
                  "worst_settling_s": max(o["settling_s"] for o in done) if done else None},
    }
    if histories:  # the nominal flights', in the order flown: each perturbation at each period
        result["histories"] = [
            of_flight(f, f"perturbation{i // len(factors) + 1}_{factor_label(k)}",
                      {"factor": k, "period_s": f.craft.period, "initial_error": list(map(float, f.e0))})
            for i, (f, k) in enumerate(zip(flights, list(factors) * len(perturbations)))]
    return result
