"""The hover closed loop's wingbeat map: the state at one wingbeat start to the state at the next, as a
CasADi function of the generated dynamics, so that its Jacobian (the monodromy matrix) comes from CVODES's
forward sensitivities, interval by interval between kinks.

The map is the hover scenario's loop exactly (flights.Flight: the estimate from the starting wing's last
wingbeat mean carried half a wingbeat on, the integral by forward Euler, the inputs through the
allocation), its state taken just after the cycle's last update: e (12, the error state), z (3, the
integral), the last estimate's position error (3, the next Euler step's), u (the wing inputs), and with
several wing clocks, per clock its wingbeat origin relative to now (1) and the integral of x over its
wingbeat so far (13).
Its event order is fixed: the wings' starts are taken in `order`, at their own times. Where two starts
coincide (doman2009's wings on the symmetric orbit), the loop meets them in the order the perturbation
sets: the map is smooth on either side, not across (floquet.py switches between the orders as the loop
does). A start taken out of its time order integrates backwards to it, the smooth continuation of that
side's map.

Kinks and branches: the generated right-hand side picks its branch from t. One builder (`_walk`) is run
numerically first, which fixes the sequence of kinks and events at the base point, then on CasADi
symbols with that sequence replayed: the interval ends are expressions of the inputs and origins, so a
kink that moves with an input moves the interval's end (the saltation term comes from the sensitivity
to the interval's length). Two wings' kinks at the same time leave an interval of zero length, whose
branch t cannot select: the Jacobian is taken at a base point nudged by NUDGE in the inputs (the map is
C^1 there: the wings' contributions add, so the first-order effect of each kink does not depend on their
order), which moves it by O(NUDGE).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

from .craft import Craft, load_function
from .integrate import GRID, INSIDE, TOLERANCE

NUDGE = 1e-7  # relative: how far the inputs are moved to separate coincident kinks (see above)
SLIVER = 1e-5  # of a wingbeat: an interval this short is a nudge's sliver, one midpoint step (_interval)
STATE, WINDOW = 13, 13


@dataclass(frozen=True)
class Layout:
    """Where each block sits in the map's state vector."""
    n_u: int
    others: tuple[int, ...]  # the wing clocks whose origin and window are in the state (all, if several)

    @property
    def size(self) -> int:
        return 18 + self.n_u + (1 + WINDOW) * len(self.others)

    def blocks(self) -> dict[str, slice]:
        out = {"e": slice(0, 12), "z": slice(12, 15), "p_hat": slice(15, 18), "u": slice(18, 18 + self.n_u)}
        at = 18 + self.n_u
        for c in self.others:
            out[f"origin_{c}"] = slice(at, at + 1)
            out[f"window_{c}"] = slice(at + 1, at + 1 + WINDOW)
            at += 1 + WINDOW
        return out

    def names(self) -> list[str]:
        from .hover import STATE_NAMES

        out = list(STATE_NAMES) + ["z_x", "z_y", "z_z", "p_hat_x", "p_hat_y", "p_hat_z"]
        out += [f"u_{i}" for i in range(self.n_u)]
        for c in self.others:
            out += [f"origin_{c}"] + [f"window_{c}_{i}" for i in range(WINDOW)]
        return out


def _qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + bw * ax + ay * bz - az * by,
            aw * by + bw * ay + az * bx - ax * bz, aw * bz + bw * az + ax * by - ay * bx)


def state_of(e, qh):
    """flights.state_of in CasADi operations (numbers or symbols)."""
    n = ca.sqrt(1 + ca.sumsqr(e[6:9]) / 4)
    q = _qmul(qh, (1 / n, e[6] / (2 * n), e[7] / (2 * n), e[8] / (2 * n)))
    return ca.vertcat(e[0:6], *q, e[9:12])


def error_state(x, qh):
    """flights.error_state in CasADi operations, its scalar part taken positive (near hover it is)."""
    q = x[6:10] / ca.norm_2(x[6:10])
    conj = (qh[0], -qh[1], -qh[2], -qh[3])
    d = _qmul(conj, (q[0], q[1], q[2], q[3]))
    return ca.vertcat(x[0:6], 2 * d[1], 2 * d[2], 2 * d[3], x[10:13])


def _normalised(x):
    return ca.vertcat(x[0:6], x[6:10] / ca.norm_2(x[6:10]), x[10:13])


@lru_cache(maxsize=None)
def _solver(functions: str, paper: str, tol: float) -> ca.Function:
    """CVODES on one smooth interval in the reduced time s in [0, 1], the interval's start a and length h
    as parameters, one instance per generated function and tolerance (the maps of every period share it).
    Not compiled: CasADi's JIT would make the Jacobian about six times faster here, but it compiles the
    derivative integrators again for every map built (`flapsym stability` took 5 min instead of 8 s)."""
    f = load_function(Path(functions), paper, "flight_dynamics")
    sizes = [f.size1_in(i) for i in range(f.n_in() - 2)]
    args = [ca.SX.sym(f.name_in(i), n) for i, n in enumerate(sizes)]
    x, a, h, s = ca.SX.sym("x", STATE), ca.SX.sym("a"), ca.SX.sym("h"), ca.SX.sym("s")
    # the branch from a point inside the interval (h may be negative: a start taken out of order)
    t = a + h * ca.fmin(ca.fmax(s, INSIDE), 1 - INSIDE)
    ode = {"x": x, "p": ca.vertcat(*args, a, h), "t": s, "ode": h * f(*args, t, x)}
    opts = {"abstol": tol, "reltol": tol, "max_num_steps": 100000, "fsens_err_con": True,
            "linear_multistep_method": "adams", "nonlinear_solver_iteration": "functional"}
    return ca.integrator(f"{f.name()}_map_interval", "cvodes", ode, 0.0, list(GRID), opts)


@dataclass
class WingbeatMap:
    """The wingbeat map of a craft under a design (hover.Design), its wings' starts taken in `order`
    (a permutation of the wing clocks, the reference wing last)."""
    craft: Craft
    design: object
    order: tuple[int, ...]
    tol: float = TOLERANCE
    p: np.ndarray = None

    def __post_init__(self):
        c = self.craft
        self.p = np.array(c.p if self.p is None else self.p, float)
        clocks = len(c.flight.wings)
        self.layout = Layout(len(c.u_hover), tuple(range(clocks)) if clocks > 1 else ())
        self.qh = [float(v) for v in c.x_hover[6:10]]
        self.K, self.M = np.asarray(self.design.K), np.asarray(self.design.M)
        self._averaged = c.function("averaged_flight_dynamics")
        self._dynamics = c.function("flight_dynamics")
        self._built = {}

    def solver(self) -> ca.Function:
        """The integrator of one smooth interval (shared by every map of the same generated function)."""
        return _solver(str(Path(self.craft.functions).resolve()), self.craft.paper, float(self.tol))

    def blocks(self, xi) -> dict:
        return {k: xi[s] for k, s in self.layout.blocks().items()}

    # -- the walk over one cycle of events, numerically (recording its decisions) or symbolically (replaying)
    def _walk(self, xi, plan: list | None, plan_only: bool = False):
        """(the map's value, the event sequence): recorded at numbers (plan None) or replayed on symbols;
        plan_only stops once the last clock's sequence is known (its own interval need not be flown:
        its kinks follow from the inputs it starts with)."""
        c, fd, lay = self.craft, self.craft.flight, self.layout
        record = plan is None
        plan = [] if record else list(plan)
        b = self.blocks(xi)
        x = state_of(b["e"], self.qh)
        z, p_hat = b["z"], b["p_hat"]
        u = [b["u"][i] for i in range(lay.n_u)]
        n_clocks = len(fd.wings)
        origins = [0.0] * n_clocks
        windows = [ca.DM.zeros(WINDOW) if record else ca.MX.zeros(WINDOW) for _ in range(n_clocks)]
        for k in lay.others:
            origins[k] = b[f"origin_{k}"][0]
            windows[k] = b[f"window_{k}"]
        t, last_start = 0.0, 0.0
        for clock in self.order:
            end = origins[clock] + fd.wingbeats(self.p, u)[clock]
            # the kinks of every clock between now and this start, in time order (recorded, then replayed)
            if record:
                keys = self._kinks(u, origins, float(t), float(end))
            else:
                keys, short = plan.pop(0)
            marks = fd.reversals(self.p, u, origins)
            times = [marks[k][1] + n * marks[k][0] + marks[k][2][d] for k, n, d in keys] + [end]
            if record:  # which intervals are a nudge's sliver between two coincident kinks
                bounds = [float(t)] + [float(v) for v in times]
                short = tuple(abs(q - p_) < SLIVER * float(fd.wingbeats(self.p, u)[clock])
                              for p_, q in zip(bounds, bounds[1:]))
                plan.append((keys, short))
                if plan_only and len(plan) == len(self.order):
                    return None, plan
            for b_, sliver in zip(times, short):
                x, integral = self._interval(x, u, origins, t, b_, sliver)
                for k in range(n_clocks):
                    windows[k] = windows[k] + integral
                t = b_
            # the start of `clock`: the estimate, the integral's step, its inputs (flights.Flight.start)
            length = t - origins[clock]
            mean = windows[clock] / length
            rate = self._averaged(self.p, c.body, ca.vertcat(*u), mean)
            e_hat = error_state(mean + length / 2 * rate, self.qh)
            z = z + (t - last_start) * p_hat
            w = -ca.mtimes(ca.DM(self.K), ca.vertcat(e_hat, z))
            new = ca.DM(c.u_hover) + ca.mtimes(ca.DM(self.M), w)
            for i in list(fd.wings[clock]) + list(fd.shared_inputs):
                u[i] = new[i]
            p_hat, last_start = e_hat[0:3], t
            origins[clock], windows[clock] = t, (ca.DM.zeros(WINDOW) if record else ca.MX.zeros(WINDOW))
        parts = [error_state(x, self.qh), z, p_hat, ca.vertcat(*u)]
        for k in lay.others:
            parts += [origins[k] - t, windows[k]]
        return ca.vertcat(*parts), plan

    def _kinks(self, u, origins, a: float, b: float) -> list[tuple[int, int, int]]:
        """(clock, wingbeat index from its origin, offset index) of each kink strictly between a and b
        (either direction), in the order they are met; an offset of 0 is a start (never its own clock's
        in-cycle start: that is the event)."""
        fd = self.craft.flight
        uf = [float(v) for v in u]
        marks = fd.reversals(self.p, uf, [float(o) for o in origins])
        lo, hi = min(a, b), max(a, b)
        found = []
        for k, (period, origin, offsets) in enumerate(marks):
            n0 = math.floor((lo - origin) / period) - 1
            for n in range(n0, n0 + 4):
                for d, off in enumerate(offsets):
                    time = origin + n * period + off
                    if lo < time < hi and not (n == 0 and d == 0):
                        found.append((time, (k, n, d)))
        found.sort(key=lambda item: item[0], reverse=b < a)
        return [key for _, key in found]

    def _interval(self, x, u, origins, a, b, sliver: bool = False):
        """x at b from x at a with the inputs u, and the Simpson integral of x over [a, b]; a sliver (an
        interval a nudge leaves between coincident kinks, SLIVER of a wingbeat or less) by one midpoint
        step, exact to O(h^3) ~ 1e-20 of the state there and without CVODES's set-up, which costs more
        than the integration of a whole interval with sensitivities."""
        fd = self.craft.flight
        if sliver:
            h, mid = b - a, a + (b - a) / 2  # the midpoint lies inside: the right-hand side's branch
            args = (ca.DM(self.p), ca.DM(self.craft.body), ca.vertcat(*u), *origins[:fd.origin_inputs])
            half = x + h / 2 * self._dynamics(*args, mid, x)
            return _normalised(x + h * self._dynamics(*args, mid, half)), h * half
        params = ca.vertcat(ca.DM(self.p), ca.DM(self.craft.body), *u, *origins[:fd.origin_inputs], a, b - a)
        xs = self.solver()(x0=x, p=params)["xf"]
        h = b - a
        integral = h / 12 * (x + 4 * xs[:, 0] + 2 * xs[:, 1] + 4 * xs[:, 2] + xs[:, 3])
        return _normalised(xs[:, 3]), integral

    # -- what floquet.py uses
    def __call__(self, xi) -> np.ndarray:
        """The map at xi (numbers)."""
        out, _ = self._walk(ca.DM(np.asarray(xi, float)), None)
        return np.array(out).ravel()

    def _plan(self, xi) -> list:
        """The event sequence of the base point xi (the numeric walk's record)."""
        return self._walk(ca.DM(np.asarray(xi, float)), None, plan_only=True)[1]

    def _symbolic(self, plan) -> tuple:
        """(the state's symbol, the map's expression) with the event sequence `plan` replayed."""
        sym = ca.MX.sym("xi", self.layout.size)
        return sym, self._walk(sym, plan)[0]

    def values(self, xi, count: int) -> ca.Function:
        """The map alone, mapped over `count` states (columns), its event sequence that of xi."""
        plan = self._plan(xi)
        key = (repr(plan), count)
        if key not in self._built:  # a graph is built once per event sequence, not per call
            sym, out = self._symbolic(plan)
            self._built[key] = ca.Function("wingbeat_map_values", [sym], [out]).map(count)
        return self._built[key]

    def function(self, xi) -> ca.Function:
        """The map and its Jacobian as a CasADi function of the state, its event sequence that of xi."""
        plan = self._plan(xi)
        key = repr(plan)
        if key not in self._built:
            sym, out = self._symbolic(plan)
            # forward mode, one direction per state entry: CVODES's forward sensitivities
            jac = ca.jtimes(out, sym, ca.MX.eye(self.layout.size), False)
            self._built[key] = ca.Function("wingbeat_map", [sym], [out, jac])
        return self._built[key]

    def nudged(self, xi) -> np.ndarray:
        """xi with its inputs moved by NUDGE (relative, alternating signs): coincident kinks apart."""
        xi = np.array(xi, float)
        s = self.layout.blocks()["u"]
        u = xi[s]
        scale = np.maximum(np.abs(u), np.max(np.abs(u)) * 1e-3)
        xi[s] = u + NUDGE * scale * (-1.0) ** np.arange(len(u)) * (1 + np.arange(len(u)) / len(u))
        return xi

    def jacobian(self, xi) -> np.ndarray:
        """The map's Jacobian at xi (taken at xi nudged), by forward sensitivities."""
        base = self.nudged(xi)
        return np.array(self.function(base)(base)[1])

    def central_differences(self, xi, step: float = 1e-3, one_sequence: bool = False) -> np.ndarray:
        """The Jacobian by central differences of the map (steps of `step` times each entry's scale: 1e-3
        is the most accurate of 1e-2..1e-5 at the integration's 1e-10), each point's map with its own
        event sequence; one_sequence: the 2 n maps in one call of the base point's sequence (faster, but
        wrong where a step reorders two coincident kinks: the sequence is not that point's)."""
        xi = np.asarray(xi, float)
        n = len(xi)
        d = step * self.scales(xi)
        points = np.hstack([xi[:, None] + np.diag(d), xi[:, None] - np.diag(d)])
        if one_sequence:
            values = np.array(self.values(xi, 2 * n)(points))
        else:
            values = np.column_stack([self(points[:, j]) for j in range(2 * n)])
        return (values[:, :n] - values[:, n:]) / (2 * d)

    def scales(self, xi) -> np.ndarray:
        """A size per state entry for difference steps and comparisons: the design's Bryson scales, a
        wingbeat for an origin, a wingbeat times the state's scales for a window."""
        w = self.craft.weights
        state = np.asarray(w["state"], float)
        out = np.empty(len(xi))
        blocks = self.layout.blocks()
        out[blocks["e"]] = state
        out[blocks["z"]] = w["integral"][0]
        out[blocks["p_hat"]] = state[0:3]
        # an input's scale: what the virtual inputs' Bryson scales move it by through the allocation
        out[blocks["u"]] = np.linalg.norm(self.M * np.broadcast_to(np.asarray(w["input"], float), self.M.shape[1]), axis=1)
        x_scale = np.r_[state[0:6], [state[6]] * 4, state[9:12]]
        for k in self.layout.others:
            out[blocks[f"origin_{k}"]] = self.craft.period * 1e-3
            out[blocks[f"window_{k}"]] = x_scale * self.craft.period
        return out
