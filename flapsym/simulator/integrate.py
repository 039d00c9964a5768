"""Integration of the generated dynamics between kinks.

The instantaneous right-hand side is smooth only between the wings' stroke reversals and wingbeat ends
(doman2009: continuous there but its rate's slope jumps; schenato2003: the stroke rate itself jumps), so
each integration runs from one kink to the next, with CasADi's CVODES (Adams, absolute and relative
tolerance `tol`) on that interval in the reduced time s = (t - a) / h in [0, 1]. Inside an interval the
generated function picks its branch from t; at the interval's own ends it is evaluated a millionth of a
millionth of the interval inside (t = a + clamp(s h, 1e-12 h, (1 - 1e-12) h)), so that an end never selects
the neighbouring half-stroke.

One flight's intervals (the open loop, `fly`) are integrated one at a time. The hover flights of a group
advance together, each step the next interval of every flight, each in its own reduced time, as one
system of 13 n states (Integrator.stacked, at tolerance tol / sqrt(n): every flight's local error test at
least as strict as alone). That is for CasADi's cost: it times every evaluation of the right-hand side
with two reads of the process's CPU clock, a system call of about 2 us here, several times the evaluation
itself; stacked, that is paid once per evaluation of all n flights.

Where a C compiler is found, CasADi compiles the interval's right-hand side (its `jit` with the shell
compiler, -O2) before the first interval: about ten times faster per evaluation than CasADi's virtual
machine, the same arithmetic; for a group of COMPILED_STACK flights or more, also the loop over the
flights' right-hand sides (the same arithmetic again).
"""
from __future__ import annotations

import math
import os
import shutil
import tempfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

from .craft import Craft, FlightError, load_function

TOLERANCE = 1e-10  # CVODES abstol and reltol
GRID = (0.25, 0.5, 0.75, 1.0)  # sample points within each interval (fractions of it)
INSIDE = 1e-12  # how far inside its interval an end is evaluated, as a fraction of the interval
COMPILED_STACK = 16  # from this many flights at once, the loop over their right-hand sides is compiled too
ENVELOPE = {"position": 10.0, "speed": 100.0, "rate": 1e4}  # m, m/s, rad/s: beyond, the run has diverged


def kinks(craft: Craft, u: np.ndarray, t0: float, t1: float, origins=(0.0, 0.0)) -> list[float]:
    """The times in (t0, t1) where either wing reverses or starts a wingbeat, sorted, with t0 and t1
    (each wingbeat clock's period, origin and kinks from the model's flight description)."""
    u = np.asarray(u, float).tolist()  # floats: the same values, without NumPy's per-operation cost
    marks = craft.flight.reversals(craft.p, u, origins)
    times = {t0, t1}
    for period, origin, offsets in marks:
        k = math.floor((t0 - origin) / period)
        while origin + k * period < t1:
            for d in offsets:
                t = origin + k * period + d
                if t0 < t < t1:
                    times.add(t)
            k += 1
    out = sorted(times)
    # drop slivers that round-off makes of coincident kinks
    return [t for i, t in enumerate(out) if i == 0 or t - out[i - 1] > 1e-12 * (t1 - t0 + abs(t))]


@dataclass
class Integrator:
    """dx/dt of one generated function, integrated over one smooth interval and sampled on GRID: one
    flight's interval (interval(), the open loop) or several flights' intervals at once as one system
    (stacked(), the hover flights)."""
    function: ca.Function
    timed: bool
    tol: float = TOLERANCE
    compiled: bool = shutil.which("gcc") is not None or shutil.which("cc") is not None

    def __post_init__(self):
        f = self.function
        sizes = [f.size1_in(i) for i in range(f.n_in())]
        x = ca.SX.sym("x", 13)
        a, h, s = ca.SX.sym("a"), ca.SX.sym("h"), ca.SX.sym("s")
        args = [ca.SX.sym(f.name_in(i), sizes[i]) for i in range(f.n_in() - 1 - int(self.timed))]
        if self.timed:
            t = a + ca.fmin(ca.fmax(s * h, INSIDE * h), (1 - INSIDE) * h)
            rhs = f(*args, t, x)
        else:
            rhs = f(*args, x)
        params = ca.vertcat(*args, a, h)
        self._ode = {"x": x, "p": params, "ode": h * rhs, "t": s}
        self.n_params = int(params.numel())
        self._solver = None
        self._rhs = None
        self._stacks = {}
        self._compiled = set()

    def _options(self, n: int = 1) -> dict:
        tol = self.tol / math.sqrt(n)
        return {"abstol": tol, "reltol": tol, "linear_multistep_method": "adams",
                "nonlinear_solver_iteration": "functional", "max_num_steps": 100000}

    def _jit(self) -> dict:
        return ({"jit": True, "compiler": "shell", "jit_cleanup": False,
                 "jit_options": {"flags": ["-O2"], "verbose": False, "cleanup": False}} if self.compiled else {})

    def _built(self, build):
        # CasADi writes the JIT's C source and objects into the working directory: build in a temporary one
        here = os.getcwd()
        os.chdir(_scratch())
        try:
            return build()
        finally:
            os.chdir(here)

    def interval(self, x, inputs, a: float, b: float) -> np.ndarray:
        """13 x len(GRID): the state at a + GRID (b - a), from x at a."""
        if self._solver is None:  # built (and compiled) on first use
            self._solver = self._built(lambda: ca.integrator(
                f"{self.function.name()}_interval", "cvodes", self._ode, 0.0, list(GRID),
                {**self._options(), **self._jit()}))
        params = np.concatenate([np.asarray(v, float).ravel() for v in inputs] + [[a, b - a]])
        return np.array(self._solver(x0=x, p=params)["xf"])

    def stacked(self, X: np.ndarray, P: np.ndarray) -> np.ndarray:
        """interval() of each column of X (13 x n) with the parameters of that column of P (the inputs,
        then a and b - a): 13 x n len(GRID), column block k the states of column k.

        The n intervals, each in its own reduced time s in [0, 1], are integrated together as one system
        of 13 n states: CasADi times every right-hand-side evaluation of CVODES with two reads of the
        process's CPU clock (a system call, about 2 us each here, several times the evaluation itself),
        paid once per evaluation of all n instead of once per interval's. CVODES tests the local error
        in the weighted RMS norm of the whole system; at tolerance tol / sqrt(n) that norm is the root of
        the sum of the n flights' squared norms at tol, so the test bounds each flight's own norm by 1:
        every flight passes the test it would pass integrated alone, at each step of the common step sequence (which the
        hardest flight of the n sets: a flight's last digits depend on the flights it is flown with, and
        on nothing else)."""
        n = X.shape[1]
        if n not in self._stacks:
            self._stacks[n] = self._built(lambda: self._stack(n))
        out = self._stacks[n](x0=np.asarray(X, float).T.ravel(), p=np.asarray(P, float).T.ravel())["xf"]
        return np.array(out).reshape(n, 13, len(GRID)).transpose(1, 0, 2).reshape(13, n * len(GRID))

    def prepare(self, n: int) -> None:
        """Compile the right-hand side of the stack of n flights as one loop over them, if n is at least
        COMPILED_STACK: CasADi's own loop over a mapped function costs about a fifth of the integration.
        The same arithmetic (the interval's compiled right-hand side, called in a compiled loop instead of
        CasADi's): stacked() gives the same numbers with or without it."""
        if self.compiled and n >= COMPILED_STACK and n not in self._compiled:
            self._compiled.add(n)
            self._stacks[n] = self._built(lambda: self._stack(n, compiled=True))

    def _stack(self, n: int, compiled: bool = False) -> ca.Function:
        if self._rhs is None:  # the interval's right-hand side dx/ds, compiled once
            o = self._ode
            # (CasADi derives it when it builds each system, for a Jacobian that functional iteration never
            # evaluates: those derivatives are left to its virtual machine, not compiled each time)
            self._rhs = ca.Function(f"{self.function.name()}_rhs", [o["t"], o["x"], o["p"]], [o["ode"]],
                                    {**self._jit(), "der_options": {"jit": False}})
        x, p, s = ca.MX.sym("x", 13 * n), ca.MX.sym("p", self.n_params * n), ca.MX.sym("s")
        rhs = self._rhs.map(n) if n > 1 else self._rhs
        if compiled:
            xs, ps, ss = ca.MX.sym("x", 13, n), ca.MX.sym("p", self.n_params, n), ca.MX.sym("s")
            rhs = ca.Function(f"{self.function.name()}_rhs{n}", [ss, xs, ps], [rhs(ss, xs, ps)],
                              {**self._jit(), "der_options": {"jit": False}})
        ode = ca.vec(rhs(s, ca.reshape(x, 13, n), ca.reshape(p, self.n_params, n)))
        return ca.integrator(f"{self.function.name()}_stack{n}", "cvodes", {"x": x, "p": p, "ode": ode, "t": s},
                             0.0, list(GRID), self._options(n))


_GIVEN_SCRATCH: list[str] = []  # a directory the parent process made for this one, and removes itself


def use_scratch(path: str) -> None:
    """The JIT's files of this process go into `path`, which its caller owns and removes (a worker
    process, whose exit may skip atexit: killed, it would leave a directory of its own behind). Call it
    before any integrator is built."""
    if _scratch.cache_info().currsize:
        raise RuntimeError("use_scratch after the JIT's directory was chosen")
    _GIVEN_SCRATCH[:] = [path]


@lru_cache(maxsize=None)
def _scratch() -> str:
    """One temporary directory per process for the JIT's files, removed at exit (CasADi's own cleanup is off:
    it would run after this directory is gone), or the one use_scratch gave."""
    if _GIVEN_SCRATCH:
        return _GIVEN_SCRATCH[0]
    import atexit

    path = tempfile.mkdtemp(prefix="flapsym-flight-")
    atexit.register(shutil.rmtree, path, True)
    return path


def dynamics(craft: Craft, averaged: bool, tol: float = TOLERANCE) -> Integrator:
    """The integrator of the craft's generated dynamics (from its functions' directory), built (and
    compiled) once per process and directory (however the arguments are spelled: lru_cache alone tells
    dynamics(c, False) from dynamics(c, averaged=False))."""
    return _dynamics(str(Path(craft.functions).resolve()), craft.paper, bool(averaged), float(tol))


@lru_cache(maxsize=None)
def _dynamics(functions: str, paper: str, averaged: bool, tol: float) -> Integrator:
    name = "averaged_flight_dynamics" if averaged else "flight_dynamics"
    return Integrator(load_function(Path(functions), paper, name), timed=not averaged, tol=tol)


def rotation_vectors(qa: np.ndarray, qb: np.ndarray) -> np.ndarray:
    """2 vec(qa* qb) of rows of unit quaternions, its sign that of the scalar part (positive at 0): the
    small rotation from qa to qb, rad."""
    w1, v1 = qa[:, :1], -qa[:, 1:]
    w2, v2 = qb[:, :1], qb[:, 1:]
    w = w1 * w2 - np.sum(v1 * v2, axis=1, keepdims=True)
    v = w1 * v2 + w2 * v1 + np.cross(v1, v2)
    return 2 * v * np.where(w >= 0, 1.0, -1.0)


def normalised(x: np.ndarray) -> np.ndarray:
    """The state with its quaternion projected back onto |q| = 1 (round-off drift only; R(q) in the
    generated functions is normalised anyway)."""
    y = np.array(x, float)
    y[6:10] /= math.sqrt(float(y[6:10] @ y[6:10]))
    return y


_LIMITS = (("position", slice(0, 3), ENVELOPE["position"]), ("speed", slice(3, 6), ENVELOPE["speed"]),
           ("rate", slice(10, 13), ENVELOPE["rate"]))
UNITS = {"position": "m", "speed": "m/s", "rate": "rad/s"}


def outside_envelope(xs: np.ndarray) -> np.ndarray:
    """For each column of xs (13 x n): whether check_envelope would stop it (non-finite or outside)."""
    bad = ~np.all(np.isfinite(xs), axis=0)
    with np.errstate(invalid="ignore", over="ignore"):
        for _, rows, limit in _LIMITS:
            bad |= np.sum(xs[rows] ** 2, axis=0) > limit**2
    return bad


def check_envelope(x: np.ndarray, t: float, t_start: float = 0.0) -> None:
    if not math.isfinite(float(x.sum())):
        raise FlightError(f"the state became non-finite at t = {t:.6g} s")
    for what, rows, limit in _LIMITS:
        size = math.sqrt(float(x[rows] @ x[rows]))
        if size > limit:
            raise FlightError(f"the {what} left its envelope at t = {t:.6g} s: |{what}| = {size:.7g} {UNITS[what]}, "
                              f"beyond the {limit:g} {UNITS[what]} past which a run counts as diverged")


def fly(craft: Craft, integrator: Integrator, x0, u, t_end: float, progress=None):
    """Integrate from x0 at t = 0 to t_end with constant inputs u (both wings' wingbeats from t = 0),
    interval by interval between kinks. Returns (times, states) at every GRID point of every interval
    (t = 0 first)."""
    inputs = craft.timed_inputs(craft.p, u, (0.0, 0.0)) if integrator.timed else (craft.p, craft.body, u)
    edges = kinks(craft, u, 0.0, t_end)
    times, states = [0.0], [np.asarray(x0, float)]
    x = states[0]
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        xs = integrator.interval(x, inputs, a, b)
        times.extend(a + g * (b - a) for g in GRID)
        states.extend(xs.T)
        x = normalised(xs[:, -1])
        states[-1] = x
        check_envelope(x, b)
        if progress is not None:
            progress(b)
    return np.array(times), np.array(states)
