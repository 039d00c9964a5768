"""Where averaging holds: the Floquet multipliers of the flapping hover closed loop, against the averaged
design's prediction, and the slowest wingbeat at which that design still stabilises the vehicle.

The periodic orbit is the fixed point of the wingbeat map (wingbeat_map.py), found by Newton's method
from the averaged equilibrium; the monodromy matrix is the map's Jacobian there (CVODES's forward
sensitivities). With several wing clocks whose starts coincide on the orbit, the map is smooth on either
side of the coincidence but not across (which wing's update comes first sets the other's estimate): both
orders' monodromy matrices are computed, and the loop's growth per wingbeat is that of the linearised
loop switching between them as the starts' times say (switched_growth).

What averaging predicts (derived). In the near-identity coordinates y = x - T W(x, t / T) the flapping
loop's wingbeat map is, to second order, that of the averaged model sampled once per wingbeat; the
estimate (the wingbeat's mean carried half a wingbeat on) is the averaged state at the start to O(T^2)
and the integral's forward Euler step is O(T^2) per wingbeat, so the map is y -> (I + T A_cl) y + O(T^2)
with A_cl the averaged closed loop (A - B K with the integral). Its multipliers are 1 + T lambda_i +
O(T^2), and exp(T lambda_i) is too: they differ by O(T^2) (PREDICTED_ORDER). The map's other entries
(the last estimate, the inputs, another clock's window) are copies of what the loop computes from the
last wingbeat: their multipliers are O(T) small, and the averaged design says nothing of them.

With two wing clocks one more state is slow: their relative timing tau (s), which the averaged model,
whose wrench is each wing's mean over its own stroke, does not have. It moves at O(1): each wingbeat
changes it by the difference of the wings' wingbeat lengths, O(T) for an O(1) input deviation, so
d tau / dt = c^T v along a mode v of A_cl, c the wingbeat lengths' difference through u = u_hover - M K v
divided by T. And it acts at O(1): the wings' relative phase phi = 2 pi tau / T enters the wingbeat only
at second order (T^2 g(phi) per wingbeat: the first-order averages are phase-free), which is T^2 (2 pi / T)
g'(phi) = O(T) per wingbeat and unit tau, O(1) per unit time. As T -> 0 the loop tends to the averaged
closed loop bordered by tau, [[A_cl, b], [c^T, 0]] with b and c of O(1): a mode with c^T v = 0 keeps its
eigenvalue exactly ([v, 0] is an eigenvector), one with c^T v != 0 moves by O(1). So the modes that do not
move the clocks apart keep the difference O(T^2); those that do (the modes steered by the wings' frequency
difference, five of doman2009's lateral ones; never with one clock) differ in exp(T lambda) by O(T): order 1
(COUPLED_ORDER), the order of the largest difference with two clocks (phase_coupled says which modes).
The orders are asymptotic: where T abs(lambda) is not small (about 0.3 for the fastest modes at the
vehicles' own periods) the fit over T..T/4 need not show them; over T/16..T/64 it does.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from itertools import permutations

import numpy as np
from scipy.optimize import linear_sum_assignment

from .craft import Craft, FlightError
from .open_loop import fitted_order
from .wingbeat_map import WingbeatMap

PREDICTED_ORDER = 2  # the multipliers of the modes that do not move the wing clocks apart
COUPLED_ORDER = 1  # those of the modes that do (two clocks)
FACTORS = (1.0, 0.5, 0.25)
# a mode moves the clocks apart where their wingbeat lengths' changes differ by this of T norm(du) / norm(u)
APART = 1e-6
NEWTON_TOLERANCE = 1e-8  # the fixed point's residual per entry, of the state's scales (the integration's floor ~1e-9)
NEWTON_STEPS = 30


class OrbitError(FlightError):
    """Newton's method found no periodic orbit (or the loop's inputs are limited on it)."""


@dataclass(frozen=True)
class Gain:
    """What the wingbeat map needs of a design: w = -K (e, z), u = u_hover + M w."""
    K: np.ndarray
    M: np.ndarray


@dataclass
class Orbit:
    """The periodic orbit: its state, the monodromy matrix and multipliers of each event order, and the
    growth per wingbeat of the loop that switches between the orders as the events' times say."""
    state: np.ndarray
    names: list
    monodromies: dict  # event order -> the map's Jacobian with the starts taken in that order
    multipliers: dict  # event order -> its eigenvalues, by modulus, largest first
    radius: float  # the spectral radius (one order) or the switched loop's growth per wingbeat
    newton_steps: int
    residual: float
    scales: np.ndarray


def orders(craft: Craft) -> list[tuple[int, ...]]:
    """The event orders of the wing clocks (one for a single clock)."""
    return list(permutations(range(len(craft.flight.wings))))


def event_times(m: WingbeatMap, xi) -> np.ndarray:
    """Each clock's next start after the map's sampling instant, s (its origin plus its wingbeat)."""
    b = m.layout.blocks()
    u = [float(v) for v in np.asarray(xi)[b["u"]]]
    lengths = m.craft.flight.wingbeats(m.p, u)
    return np.array([(float(xi[b[f"origin_{c}"]][0]) if m.layout.others else 0.0) + float(lengths[c])
                     for c in range(len(lengths))])


def time_order(times, slopes=None) -> tuple[int, ...]:
    """The clocks by their next start; where starts coincide (to 1e-12 of a wingbeat), by `slopes` (the
    first-order change of each start along a perturbation)."""
    return _orderer(times)(slopes)


def _orderer(times):
    """time_order(times, slopes) as a function of slopes alone: the starts' rounding done once (the
    switched loop orders its starts 8000 times at the same times)."""
    times = np.asarray(times, float)
    tie = 1e-12 * float(np.max(np.abs(times)))
    first = [round(float(t) / tie) if tie else 0.0 for t in times]

    def order(slopes=None) -> tuple[int, ...]:
        keys = [(first[c], 0.0 if slopes is None else float(slopes[c]), c) for c in range(len(first))]
        return tuple(c for *_, c in sorted(keys))
    return order


def periodic_orbit(craft: Craft, gain, start: np.ndarray | None = None) -> Orbit:
    """Newton's method on xi = F(xi), from the averaged equilibrium (or `start`), each step on the map
    of the order in which the iterate's next starts come."""
    maps = {order: WingbeatMap(craft, gain, order) for order in orders(craft)}
    m0 = next(iter(maps.values()))
    blocks = m0.layout.blocks()
    if start is None:
        start = np.zeros(m0.layout.size)
        start[blocks["u"]] = craft.u_hover
    xi = np.array(start, float)
    scales = m0.scales(xi)
    n = len(xi)
    for step in range(1, NEWTON_STEPS + 1):
        m = maps[time_order(event_times(m0, xi))]
        r = m(xi) - xi
        if not np.all(np.isfinite(r)):
            raise OrbitError(f"the wingbeat map left its domain at Newton step {step} (T = {craft.period:.6g} s)")
        residual = float(np.max(np.abs(r) / scales))
        if residual < NEWTON_TOLERANCE:
            break
        xi = xi + np.linalg.solve(m.jacobian(xi) - np.eye(n), -r)
    else:
        raise OrbitError(f"Newton's method found no periodic orbit in {NEWTON_STEPS} steps at T = {craft.period:.6g} s "
                         f"(residual {residual:.3g} of the state's scales)")
    u = xi[blocks["u"]]
    if np.any(craft.saturated(u) != u):
        raise OrbitError(f"the inputs are limited on the periodic orbit at T = {craft.period:.6g} s")
    J = {order: mk.jacobian(xi) for order, mk in maps.items()}
    mu = {order: _by_modulus(np.linalg.eigvals(Jk)) for order, Jk in J.items()}
    if len(J) == 1:
        growth = float(np.abs(next(iter(mu.values()))[0]))
    else:
        growth = switched_growth(m0, xi, J, scales)
    return Orbit(xi, m0.layout.names(), J, mu, growth, step, residual, scales)


def _by_modulus(mu: np.ndarray) -> np.ndarray:
    return mu[np.argsort(-np.abs(mu), kind="stable")]


SWITCHED_WINGBEATS = 2000  # iterations of the switched linearisation (its growth's last digits settle by ~1e3)


def switched_growth(m: WingbeatMap, xi, J: dict, scales, seed: int = 28) -> float:
    """The growth per wingbeat of the linearised loop about the orbit when its starts coincide there: each
    wingbeat the perturbation v is mapped by the monodromy matrix of the order its starts come in (the
    starts' first-order times along v), the mean of log norm(v) (in the state's scales) over the second half
    of SWITCHED_WINGBEATS, from a few random v (the largest). With one order, the spectral radius."""
    n = len(xi)
    times = event_times(m, xi)
    steps = np.asarray(scales) * 1e-6
    slopes = np.column_stack([(event_times(m, xi + d) - event_times(m, xi - d)) / (2 * h)
                              for d, h in ((np.eye(n)[j] * steps[j], steps[j]) for j in range(n))])
    rng = np.random.default_rng(seed)
    best = -np.inf
    order = _orderer(times)
    scales = np.asarray(scales, float)
    for _ in range(4):
        v = rng.standard_normal(n) * scales
        logs = []
        for _ in range(SWITCHED_WINGBEATS):
            v = J[order(slopes @ v)] @ v
            w = v / scales
            size = math.sqrt(float(w.dot(w)))  # np.linalg.norm's own sum, without its checks
            logs.append(math.log(size))
            v /= size
        best = max(best, float(np.mean(logs[len(logs) // 2:])))
    return math.exp(best)


def averaged_multipliers(craft: Craft, poles) -> np.ndarray:
    """exp(T lambda) of the averaged closed loop's poles at the craft's wingbeat period."""
    return np.exp(craft.period * np.asarray(poles, complex))


def phase_coupled(craft: Craft, design) -> tuple[np.ndarray, np.ndarray]:
    """(poles, coupled): each averaged pole, and whether its mode moves the wing clocks apart (c^T v != 0 in
    the module's derivation: the wingbeat lengths' change along u = u_hover - M K v differs between the
    clocks by more than APART of T norm(du) / norm(u)). Never with one clock."""
    poles, V = design.poles, design.modes
    coupled = np.zeros(len(poles), bool)
    if len(craft.flight.wings) < 2:
        return poles, coupled
    u0 = np.asarray(craft.u_hover, float)

    def change(direction: np.ndarray) -> np.ndarray:
        """The wingbeat lengths' derivative along `direction` of the inputs (central differences: smooth)."""
        size = float(np.linalg.norm(direction))
        if size == 0.0:
            return np.zeros(len(craft.flight.wings))
        h = 1e-6 * float(np.linalg.norm(u0)) / size
        ahead, behind = (np.array(craft.flight.wingbeats(craft.p, u0 + s * h * direction)) for s in (1, -1))
        return (ahead - behind) / (2 * h)

    for i, v in enumerate(V.T):
        du = -(design.M @ (design.K @ v))
        dT = change(du.real) + 1j * change(du.imag)
        # against what a wingbeat's length moves by for an input change of that size (T norm(du) / norm(u))
        scale = craft.period * float(np.linalg.norm(du) / np.linalg.norm(u0))
        coupled[i] = float(np.max(np.abs(dT - dT[0]))) > APART * scale
    return poles, coupled


def matched(multipliers, predicted, coupled=None) -> np.ndarray:
    """For each predicted multiplier, the map's multiplier paired with it: a least-distance assignment over
    all of the map's (the loop's own modes, which the averaged model has not, are left unpaired), first of
    the modes that keep their eigenvalue (not `coupled`), then of those that move the clocks apart among
    the rest (their limit is not the averaged pole: paired by proximity they would take a nearly equal
    pole of the others, as doman2009's nearly mirror-equal lateral and longitudinal poles are)."""
    predicted, multipliers = np.asarray(predicted), np.asarray(multipliers)
    coupled = np.zeros(len(predicted), bool) if coupled is None else np.asarray(coupled, bool)
    out = np.empty(len(predicted), complex)
    free = np.flatnonzero(~coupled)
    cols = _assigned(predicted[free], multipliers)
    out[free] = multipliers[cols]
    if coupled.any():
        rest = np.setdiff1d(np.arange(len(multipliers)), cols)
        out[coupled] = multipliers[rest[_assigned(predicted[coupled], multipliers[rest])]]
    return out


def _assigned(predicted, multipliers) -> np.ndarray:
    cost = np.abs(np.asarray(predicted)[:, None] - np.asarray(multipliers)[None, :])
    rows, cols = linear_sum_assignment(cost)
    return cols[np.argsort(rows)]


MODES = ("phase_free", "phase_coupled")  # the modes that do not move the wing clocks apart, those that do


def against_averaging(craft: Craft, design, factors=FACTORS) -> dict:
    """The multipliers at each period of `factors` (the averaged wrench held fixed) beside exp(T lambda),
    the largest difference per period (of all modes, and of each kind of MODES) and its fitted order, with
    the predicted one (COUPLED_ORDER where some mode moves the clocks apart, else PREDICTED_ORDER)."""
    from .hover import design as lqr

    runs = []
    for k in factors:
        ck = craft.scaled(k)
        d = lqr(ck) if k != 1.0 else design
        poles, coupled = phase_coupled(ck, d)
        predicted = averaged_multipliers(ck, poles)
        o = periodic_orbit(ck, Gain(d.K, d.M))
        pairs = {order: matched(mu, predicted, coupled) for order, mu in o.multipliers.items()}
        by_modes = {}
        for kind, mask in zip(MODES, (~coupled, coupled)):
            if mask.any():
                by_modes[kind] = max(float(np.max(np.abs(pair[mask] - predicted[mask]))) for pair in pairs.values())
        runs.append({"factor": k, "period_s": ck.period, "poles": poles, "predicted": predicted,
                     "coupled": coupled, "orbit": o, "matched": pairs, "largest_difference": max(by_modes.values()),
                     "by_modes": by_modes})
    periods = [r["period_s"] for r in runs]
    predicted_orders = {"phase_free": PREDICTED_ORDER, "phase_coupled": COUPLED_ORDER}
    kinds = [kind for kind in MODES if all(kind in r["by_modes"] for r in runs)]
    fits = {kind: fitted_order(periods, [r["by_modes"][kind] for r in runs]) if len(runs) > 1 else None
            for kind in kinds}
    return {"runs": runs, "fitted_order": fitted_order(periods, [r["largest_difference"] for r in runs])
            if len(runs) > 1 else None,
            "predicted_order": COUPLED_ORDER if "phase_coupled" in kinds else PREDICTED_ORDER,
            "by_modes": {kind: {"fitted_order": fits[kind], "predicted_order": predicted_orders[kind]}
                         for kind in kinds}}


def radius(craft: Craft, gain, start=None) -> tuple[float, np.ndarray]:
    """The loop's growth per wingbeat at the craft's period and the orbit's state (a continuation start
    for a nearby period)."""
    o = periodic_orbit(craft, gain, start)
    return o.radius, o.state


def frontier_gain(craft: Craft, design, kind: str) -> Gain:
    """A gain of the frontier at the craft's period: "fixed", the nominal design's K (the allocation M is
    the vehicle's at that period: the averaged loop is then the same at every T), or "redesigned", the
    discrete-time LQR of the averaged model updated once a wingbeat."""
    from .hover import allocation_map

    return Gain(design.K if kind == "fixed" else sampled_lqr(craft, design), allocation_map(craft))


def sampled_lqr(craft: Craft, design) -> np.ndarray:
    """The LQR of the averaged model (with the integral of position) held over one wingbeat: the exact
    discretisation of its dynamics and of the design's quadratic cost (Van Loan), solved as a discrete
    Riccati equation; the continuous design is its limit as T -> 0."""
    from scipy.linalg import expm, solve_discrete_are

    from .hover import augmented

    w = craft.weights
    Aa, Ba = augmented(design.A, design.B)
    n, m = Ba.shape
    Q = np.diag(np.r_[1 / np.square(w["state"]), [1 / w["integral"][0] ** 2] * 3])
    R = np.diag(1 / np.square(np.broadcast_to(w["input"], m)))
    T = craft.period
    # Van Loan's block exponential: the discrete (Phi, Gamma) and the cost's (Qd, Nd, Rd) over [0, T]
    C = np.zeros((2 * (n + m), 2 * (n + m)))
    F = np.block([[Aa, Ba], [np.zeros((m, n + m))]])
    W = np.block([[Q, np.zeros((n, m))], [np.zeros((m, n)), R]])
    C[:n + m, :n + m], C[:n + m, n + m:], C[n + m:, n + m:] = -F.T, W, F
    E = expm(C * T)
    Phi_full = E[n + m:, n + m:]
    cost = Phi_full.T @ E[:n + m, n + m:]
    cost = (cost + cost.T) / 2
    Phi, Gamma = Phi_full[:n, :n], Phi_full[:n, n:]
    Qd, Nd, Rd = cost[:n, :n], cost[:n, n:], cost[n:, n:]
    P = solve_discrete_are(Phi, Gamma, Qd, Rd, s=Nd)
    return np.linalg.solve(Rd + Gamma.T @ P @ Gamma, Gamma.T @ P @ Phi + Nd.T)


# The bracket's width at which the secant stops, relative: the switched loop's growth (the mean over
# SWITCHED_WINGBEATS) is resolved to about 1e-4, so narrower brackets only follow its noise (doman2009's
# radius is not monotone below 1e-5 of the period: the secant ran its 20 steps without converging).
FRONTIER_RESOLUTION = 1e-4


def frontier(craft: Craft, design, gain_kind: str, largest_factor: float = 64.0) -> dict:
    """The spectral radius against the wingbeat period from the vehicle's T (force constants scaled with
    T^2: the averaged wrench fixed) up to where it reaches 1, for one gain kind of frontier_gain: the radius on
    a geometric grid of factors (four a doubling), then the crossing by the secant method on log(radius)
    between the last factor below 1 and the first above. No crossing below `largest_factor`: reported as
    such."""
    curve, starts = [], None
    below = above = None
    k = 1.0
    while k <= largest_factor:
        ck = craft.scaled(k)
        try:
            r, starts = radius(ck, frontier_gain(ck, design, gain_kind), starts)
        except OrbitError as exc:
            curve.append({"factor": k, "period_s": ck.period, "radius": None, "no_orbit": str(exc)})
            above = above or (k, None)
            break
        curve.append({"factor": k, "period_s": ck.period, "radius": r})
        if r >= 1.0:
            above = (k, r, starts)
            break
        below = (k, r, starts)
        k *= 2 ** 0.25
    result = {"gain": gain_kind, "curve": curve, "largest_factor": largest_factor}
    if above is None or above[1] is None or below is None:
        result["frontier"] = None
        return result
    (k0, r0, s0), (k1, r1, _) = below, above
    for _ in range(20):  # secant on log radius in log factor, kept inside the bracket
        x0, x1, y0, y1 = math.log(k0), math.log(k1), math.log(r0), math.log(r1)
        k = math.exp(x0 - y0 * (x1 - x0) / (y1 - y0))
        k = min(max(k, k0 + 0.05 * (k1 - k0)), k1 - 0.05 * (k1 - k0))
        ck = craft.scaled(k)
        r, s = radius(ck, frontier_gain(ck, design, gain_kind), s0)
        if r < 1.0:
            k0, r0, s0 = k, r, s
        else:
            k1, r1 = k, r
        if abs(math.log(r)) < 1e-6 or (k1 - k0) < FRONTIER_RESOLUTION * k1:
            break
    curve.append({"factor": k, "period_s": craft.period * k, "radius": r})
    curve.sort(key=lambda p: p["factor"])
    result["frontier"] = {"factor": k, "period_s": craft.period * k, "frequency_hz": 1 / (craft.period * k),
                          "radius": r}
    return result


def confirm(craft: Craft, design, factor: float, wingbeats: int) -> dict:
    """Fly the instantaneous model at `factor` x the nominal period with the fixed gain from a small
    perturbation of the averaged equilibrium: the rate per wingbeat at which successive wingbeat starts'
    states approach each other (the orbit's slowest multiplier, if the loop converges to it) or part."""
    from .flights import Flight, fly_all
    from .hover import PERTURBATIONS
    from .hover import design as lqr

    ck = craft.scaled(factor)
    d = replace(lqr(ck), K=design.K)  # frontier_gain(ck, design, "fixed"): the period's own allocation
    e0 = np.asarray(PERTURBATIONS[0], float) * 0.1
    (f,) = fly_all([Flight(ck, d, e0, wingbeats)])
    est = np.array(f.estimates)
    steps = np.linalg.norm(np.diff(est, axis=0) / np.asarray(ck.weights["state"]), axis=1)
    tenth = max(len(steps) // 10, 1)
    late = steps[len(steps) // 2:]
    late = late[late > 0]
    rate = float(np.polyfit(np.arange(len(late)), np.log(late), 1)[0]) if len(late) > 2 else float("nan")
    # converged: the wingbeat starts' states settle onto the orbit (their successive differences fall a
    # hundredfold); a loop that parts from it either leaves the envelope or ends limited, not settled
    settled = f.failure is None and float(np.mean(steps[-tenth:])) < 1e-2 * float(np.mean(steps[:tenth]))
    return {"factor": factor, "period_s": ck.period, "wingbeats": wingbeats, "diverged": f.failure,
            "growth_per_wingbeat": math.exp(rate) if math.isfinite(rate) else None, "converges": settled}
