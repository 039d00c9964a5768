"""Hover flights under feedback: the error state about the hover attitude, and the flights themselves,
each wing's inputs set at its own wingbeat starts from the estimated averaged state, all flights of a run
advanced together as one system of ODEs (Integrator.stacked). hover.py designs the feedback, says how it reads the
state, and measures the flights.
"""
from __future__ import annotations

import math
import shutil
import tempfile
from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from .integrate import GRID, Integrator, check_envelope, dynamics, kinks, outside_envelope, rotation_vectors
from .craft import Craft, FlightError

if TYPE_CHECKING:
    from .hover import Design


# the error state's components: (dp, dv, dtheta, domega), m, m/s, rad (a rotation vector), rad/s
STATE_NAMES = ("p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "theta_x", "theta_y", "theta_z", "omega_x", "omega_y",
               "omega_z")
ERROR_UNITS = ("m",) * 3 + ("m/s",) * 3 + ("rad",) * 3 + ("rad/s",) * 3


def quaternion_product(a, b) -> np.ndarray:
    """Hamilton's product a b of quaternions (w, x, y, z), in numbers."""
    aw, av, bw, bv = a[0], np.asarray(a[1:]), b[0], np.asarray(b[1:])
    return np.r_[aw * bw - av @ bv, aw * bv + bw * av + np.cross(av, bv)]


def error_state(x: np.ndarray, q_hover) -> np.ndarray:
    """(dp, dv, dtheta, domega): dtheta = 2 vec(q_hover* q), the scalar part made positive (one state,
    in floats: it runs at every wingbeat start of every flight)."""
    x = np.asarray(x, float)
    q = x[6:10]
    qw, qx, qy, qz = (q / math.sqrt(float(q @ q))).tolist()
    hw, hx, hy, hz = (float(c) for c in q_hover)
    # conj(q_hover) q, Hamilton's product
    w = hw * qw + hx * qx + hy * qy + hz * qz
    v = (hw * qx - qw * hx - (hy * qz - hz * qy), hw * qy - qw * hy - (hz * qx - hx * qz),
         hw * qz - qw * hz - (hx * qy - hy * qx))
    sign = 2.0 if w >= 0 else -2.0
    values = x.tolist()
    return np.array(values[0:6] + [sign * v[0], sign * v[1], sign * v[2]] + values[10:13])


def error_states(xs: np.ndarray, q_hover) -> np.ndarray:
    """error_state of each column of xs (13 x n), at once."""
    q = (xs[6:10] / np.linalg.norm(xs[6:10], axis=0)).T
    hover = np.broadcast_to(np.asarray(q_hover, float), q.shape)
    return np.hstack([xs[0:6].T, rotation_vectors(hover, q), xs[10:13].T])


def state_of(e: np.ndarray, q_hover) -> np.ndarray:
    dq = np.r_[1.0, e[6:9] / 2]
    q = quaternion_product(q_hover, dq / np.linalg.norm(dq))
    return np.r_[e[0:6], q, e[9:12]]


@dataclass
class Flight:
    """One hover flight: its vehicle, design, initial error, length and parameter error, and what it flew:
    the samples (every GRID point), the averaged state's error estimated at each wingbeat start, the times
    of those starts, and why it stopped if it diverged."""
    craft: Craft
    design: Design
    e0: np.ndarray
    wingbeats: int
    force_scale: object = 1.0
    failure: str | None = None
    sample_rate: float | None = None  # Hz: the state sampled at k / sample_rate (None: at the kinks only)

    def __post_init__(self):
        c = self.craft
        self.p = c.with_force_error(np.broadcast_to(self.force_scale, len(c.force_constants)))
        self.qh = c.x_hover[6:10]
        self.x = state_of(np.asarray(self.e0, float), self.qh)
        self.t = 0.0
        self.t_end = self.wingbeats * c.period
        self.z = np.zeros(3)
        self.samples, self.sample_times = [self.x[:, None]], [np.zeros(1)]
        self.estimates, self.starts = [error_state(self.x, self.qh)], [0.0]
        self.intervals = []  # (a, the Simpson integral of x over [a, b]) since the oldest wing's origin
        self.origins = [0.0] * len(c.wings)
        self.u = np.array(c.u_hover, float)
        self.u, limited = self.feedback(self.estimates[0], self.z, range(len(c.wings)), 0.0)
        # at each start: the inputs set, the integral the feedback read, whether the actuators limited them
        self.commands = [(self.u.copy(), self.z.copy(), limited)]
        self.done = False
        self._segment()

    def feedback(self, e_hat: np.ndarray, z: np.ndarray, starting, t: float) -> tuple[np.ndarray, bool]:
        """The inputs when the wings `starting` begin a wingbeat at t, and whether they were limited: the
        design's feedback on the estimated error e_hat and the integral z (a subclass flies another)."""
        return _command(self.craft, self.design, self.u, e_hat, z, starting)

    def wingbeat_start(self) -> float:
        """The next wingbeat start of either wing (a subclass's controller may keep the wings' clock)."""
        return min(o + n for o, n in zip(self.origins, self.lengths))

    def ending(self, t: float) -> list[int]:
        """The wings whose wingbeat ends at t (to round-off)."""
        return [w for w, (o, n) in enumerate(zip(self.origins, self.lengths)) if o + n <= t * (1 + 1e-12)]

    def started(self, starting, t: float) -> list[int]:
        """The wings whose wingbeat starts at t, given those whose wingbeat ended then (`starting`)."""
        return list(starting)

    def sampled(self, t: float, x: np.ndarray) -> None:
        """The state at an edge of the integration (a subclass feeds its controller's samples here)."""

    def extra_edges(self, a: float, b: float) -> list[float]:
        """Times in (a, b) the integration must stop at besides the kinks: with a sample rate, the sample
        times k / sample_rate (the feedback's estimate then integrates over those finer intervals)."""
        if not self.sample_rate:
            return []
        first = math.floor(a * self.sample_rate) + 1
        times = (k / self.sample_rate for k in range(first, math.ceil(b * self.sample_rate) + 1))
        return [t for t in times if a < t < b]

    def _segment(self) -> None:
        """The kinks up to the next wingbeat start of either wing (or the end of the run)."""
        self.lengths = self.craft.wingbeat(self.u)
        self.next_start = self.wingbeat_start()
        end = min(self.next_start, self.t_end)
        edges = kinks(self.craft, self.u, self.t, end, self.origins)
        extra = self.extra_edges(self.t, end)
        if extra:
            edges = sorted(set(edges) | set(extra))
            edges = [t for i, t in enumerate(edges) if i == 0 or t - edges[i - 1] > 1e-12 * (end - self.t + abs(t))]
        self.edges = edges[1:]
        # the integrator's parameters but the interval's start and length: fixed until the next start
        inputs = self.craft.timed_inputs(self.p, self.u, self.origins)
        self.inputs = np.concatenate([np.asarray(v, float).ravel() for v in inputs])

    def take(self, xs: np.ndarray, times: np.ndarray, integral: np.ndarray, x_end: np.ndarray):
        """Take the integrated interval: its samples (13 x len(GRID)) at `times`, the Simpson integral of x
        over it, its normalised end state. At a wingbeat start, returns the mean of the starting wing's
        last wingbeat, whose averaged rate start() then needs (None elsewhere)."""
        a, b = self.t, self.edges.pop(0)
        self.samples.append(xs)
        self.sample_times.append(times)
        self.intervals.append((a, integral))
        self.x, self.t = x_end, b
        self.sampled(b, x_end)
        if self.edges:
            return None
        if b >= self.t_end * (1 - 1e-12):
            self.done = True
            return None
        nxt = b
        self._starting = self.ending(nxt)
        # the averaged model's state at this start: the starting wing's last wingbeat's mean (its
        # oscillation averages out, to O(T^2)) carried half a wingbeat on by the averaged dynamics
        t0 = self.origins[self._starting[0]]
        self._mean = sum(i for a_, i in self.intervals if a_ >= t0 - 1e-12 * nxt) / (nxt - t0)
        return self._mean

    def start(self, rate: np.ndarray) -> None:
        """At the wingbeat start take() reached, with `rate` the averaged dynamics at (the design's model,
        the inputs, the mean take() returned): estimate the averaged state, set the starting wings' inputs."""
        nxt, starting = self.t, self._starting
        t0 = self.origins[starting[0]]
        estimate = self._mean + (nxt - t0) / 2 * rate
        e_hat = error_state(estimate, self.qh)
        z = self.z + (nxt - self.starts[-1]) * self.estimates[-1][0:3]  # the integral, forward Euler
        self.u, limited = self.feedback(e_hat, z, starting, nxt)
        self.commands.append((np.array(self.u, float), z, limited))
        if not limited:  # anti-windup: the integral is held while an input is limited
            self.z = z
        for w in self.started(starting, nxt):
            self.origins[w] = nxt
        oldest = min(self.origins)
        self.intervals = [i for i in self.intervals if i[0] >= oldest - 1e-12 * nxt]
        self.estimates.append(e_hat)
        self.starts.append(nxt)
        self._segment()

    def record(self):
        """(times, error states, the averaged state's error estimated at each wingbeat start, the starts)."""
        xs = np.hstack(self.samples)
        return (np.concatenate(self.sample_times), error_states(xs, self.qh), np.array(self.estimates),
                np.array(self.starts))


def fly_all(flights: list[Flight], integrator: Integrator | None = None, progress=None) -> list[Flight]:
    """Fly every flight at once: each step integrates each unfinished flight's next smooth interval (each
    between its own kinks, in its own reduced time), all integrated together as one system
    (Integrator.stacked: each flight's local error test at least as strict as its own). A flight that
    diverges stops and keeps its reason. progress(fraction of the flights' total time flown), now and then."""
    if not flights:
        return flights
    integrator = integrator or dynamics(flights[0].craft, averaged=False)
    integrator.prepare(len(flights))
    averaged = _Columns(flights[0].craft.function("averaged_flight_dynamics"))
    total, step = sum(f.t_end for f in flights), 0
    while True:
        active = [k for k, f in enumerate(flights) if not f.done]
        if not active:
            return flights
        step += 1
        if progress is not None and step % 50 == 0:
            progress(sum(f.t_end if f.done else f.t for f in flights) / total)
        X = np.column_stack([flights[k].x for k in active])
        a = np.array([flights[k].t for k in active])
        h = np.array([flights[k].edges[0] for k in active]) - a
        P = np.vstack([np.column_stack([flights[k].inputs for k in active]), a, h])
        xs = integrator.stacked(X, P).reshape(13, len(active), len(GRID))
        # Simpson's rule on each interval's five points (its start and GRID), where x is smooth
        integrals = h / 12 * (X + 4 * xs[:, :, 0] + 2 * xs[:, :, 1] + 4 * xs[:, :, 2] + xs[:, :, 3])
        ends = xs[:, :, -1].copy()
        ends[6:10] /= np.sqrt(np.sum(ends[6:10] ** 2, axis=0))  # normalised(): round-off drift of |q|
        times = a[:, None] + h[:, None] * np.asarray(GRID)
        outside = outside_envelope(ends)
        starting, means = [], []
        for j, k in enumerate(active):
            f = flights[k]
            if outside[j]:
                try:
                    check_envelope(ends[:, j], a[j] + h[j])
                except FlightError as exc:
                    f.failure, f.done = str(exc), True
                    continue
            mean = f.take(xs[:, j, :], times[j], integrals[:, j], ends[:, j])
            if mean is not None:
                starting.append(f)
                means.append(mean)
        if starting:  # the averaged dynamics of every flight at a wingbeat start, in one call
            rates = averaged.at([(f.craft.p, f.craft.body, f.u, m) for f, m in zip(starting, means)])
            for f, rate in zip(starting, rates):
                f.start(rate)


def fly_groups(groups: list[list[Flight]], jobs: int = 1, progress=None) -> list[list[Flight]]:
    """fly_all of each group of flights. With jobs > 1, up to jobs - 1 groups (the first ones) are each
    flown by a process of its own while this one flies the rest: a fresh interpreter (spawned, not
    forked), which builds its own integrator from the same generated function, and sends back the flights
    it has flown. Each group is one fly_all in either case, and a group's numbers depend on its flights
    only, so they are the same whatever jobs is. progress(fraction of the work of all groups, as
    wingbeats flown), now and then."""
    work = [sum(f.t_end / f.craft.period for f in g) for g in groups]
    total = sum(work) or 1.0
    done = [0.0] * len(groups)

    def report(k):
        def at(x):
            done[k] = x
            if progress is not None:
                progress(sum(w * d for w, d in zip(work, done)) / total)
        return at

    remote = {}
    scratch = []  # the workers' JIT directories: made and removed here, so a killed worker leaves none
    if jobs > 1 and len(groups) > 1:
        import multiprocessing

        context = multiprocessing.get_context("spawn")
        for k in range(min(jobs - 1, len(groups) - 1)):
            mine, theirs = context.Pipe(duplex=False)
            scratch.append(tempfile.mkdtemp(prefix="flapsym-flight-"))
            worker = context.Process(target=_fly_group, args=(theirs, groups[k], scratch[-1]), daemon=True)
            worker.start()
            theirs.close()
            remote[k] = (worker, mine)
    flown = {}

    def listen(block: bool) -> None:
        for k, (worker, pipe) in list(remote.items()):
            while k not in flown and pipe.poll(0.2 if block else 0):
                try:
                    kind, value = pipe.recv()
                except EOFError:
                    raise RuntimeError(f"the process flying flight group {k} stopped "
                                       f"(exit code {worker.exitcode})") from None
                if kind == "progress":
                    report(k)(value)
                elif kind == "error":
                    raise RuntimeError(f"the process flying flight group {k} failed:\n{value}")
                else:
                    flown[k] = value
                    report(k)(1.0)
                    worker.join()

    try:
        for k, group in enumerate(groups):
            if k not in remote:
                own = report(k)
                fly_all(group, progress=lambda x, own=own: (own(x), listen(False)))
                own(1.0)
        while len(flown) < len(remote):
            listen(True)
    finally:
        for worker, pipe in remote.values():
            if worker.is_alive():
                worker.terminate()
            worker.join()
            pipe.close()
        for path in scratch:
            shutil.rmtree(path, ignore_errors=True)
    for k, theirs in flown.items():  # the flown state into the caller's flights (their craft and design kept)
        for f, g in zip(groups[k], theirs):
            f.__dict__.update({name: v for name, v in g.__dict__.items() if name not in ("craft", "design")})
    return groups


def _fly_group(pipe, group: list[Flight], scratch: str) -> None:
    """A worker of fly_groups: fly the group (the JIT's files in `scratch`, which fly_groups removes),
    send its progress and then the flights (or the error)."""
    import traceback

    from .integrate import use_scratch

    use_scratch(scratch)

    try:
        fly_all(group, progress=lambda x: pipe.send(("progress", x)))
        pipe.send(("flown", group))
    except Exception:  # the worker's own failure, reported to the process waiting for it
        pipe.send(("error", traceback.format_exc()))
    finally:
        pipe.close()


class _Columns:
    """A generated function evaluated at several points in one call of it mapped over them (each point
    the same arithmetic as a call of its own; a call from Python costs far more than the evaluation), its
    inputs stacked into one (each input converted from NumPy costs as much again)."""

    def __init__(self, function: ca.Function):
        sizes = [function.numel_in(i) for i in range(function.n_in())]
        v = ca.SX.sym("v", sum(sizes))
        self.function = ca.Function(f"{function.name()}_stacked", [v],
                                    [function.call(ca.vertsplit(v, np.cumsum([0] + sizes).tolist()))[0]])
        self._maps = {}

    def at(self, points: list) -> list[np.ndarray]:
        """The function's (first) output at each point, a tuple of its inputs."""
        n = len(points)
        if n not in self._maps:
            self._maps[n] = self.function.map(n)
        stacked = np.column_stack([np.concatenate([np.ravel(a) for a in point]) for point in points])
        return list(np.array(self._maps[n](stacked)).T)


def fly_hover(craft: Craft, d: Design, e0, wingbeats: int, integrator: Integrator | None = None,
              force_scale=1.0):
    """One hover flight from x = state_of(e0) for `wingbeats` nominal wingbeats, each wing's inputs set at
    its own wingbeat starts from the estimated averaged state; force_scale multiplies the force constants
    (a parameter error the design ignores). Returns Flight.record(); raises FlightError if it diverges."""
    (f,) = fly_all([Flight(craft, d, np.asarray(e0, float), wingbeats, force_scale)], integrator)
    if f.failure:
        raise FlightError(f.failure)
    return f.record()


def _command(craft: Craft, d: Design, u: np.ndarray, e_hat: np.ndarray, z: np.ndarray, starting) -> tuple[np.ndarray, bool]:
    """The inputs after the wings `starting` begin a wingbeat: the feedback through the allocation,
    applied as merged() applies any controller's."""
    w = -d.K @ np.concatenate([e_hat, z])
    return merged(craft, u, craft.u_hover + d.M @ w, starting)


def merged(craft: Craft, u: np.ndarray, new: np.ndarray, starting) -> tuple[np.ndarray, bool]:
    """The inputs after the wings `starting` begin a wingbeat with a controller asking for `new`: theirs
    (and the shared ones) from `new`, the other wing's kept until its own start; limited to the actuators'
    ranges, and whether that limited them."""
    out = np.array(u, float)
    for k in [i for wing in starting for i in craft.wings[wing]] + list(craft.shared_inputs):
        out[k] = new[k]
    limited = craft.saturated(out)
    return limited, bool(np.any(limited != out))
