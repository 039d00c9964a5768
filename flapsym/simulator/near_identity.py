"""The near-identity transform of first-order averaging, x = y + w(y, t), at fixed states, from the
generated functions.

Write the flapping dynamics x' = f(x, t) (flight_dynamics) as fbar(x) + ftilde(x, t), fbar the averaged
dynamics (averaged_flight_dynamics). Each wingbeat clock of the flight description (reversals: a period P,
an origin, its kinks) drives a zero-mean part ftilde_c(x, s) of its own, P-periodic in the clock's phase s,
and ftilde is their sum (each wing's wrench depends on its own phase only). The transform's w is the sum
of each clock's zero-mean antiderivative in its phase, dw_c/ds = ftilde_c:

    w_c(x, s) = int_0^s ftilde_c(x, r) dr - (1/P) int_0^P (P - r) ftilde_c(x, r) dr,

the second term the mean over the period of the first (exchange the order of the two integrals). At a
wingbeat start, w_c(x, 0) = -(1/P) int_0^P (P - r) ftilde_c(x, r) dr, and the averaged model's start that
follows the flapping vehicle to second order is y(0) = x(0) - w(x(0), 0) (open_loop.py says why).

Clocks of the same period and origin tick as one, their kinks together; its zero-mean part is then
f - fbar itself. When the periods differ, a clock's part is f with every other clock held at a phase of
its own (its origin input moved along with t), less fbar, less that difference's mean over the clock's
period: what the held clocks add there, their zero-mean parts at the held phases.

The integrals: Gauss-Legendre with NODES points on each smooth piece between the clock's kinks (f is
analytic within one, not across), at the fixed state.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .craft import Craft
from .integrate import dynamics, normalised

NODES = 24  # per smooth piece: on both shipped models the integrals reach round-off by 16


@dataclass(frozen=True)
class Clock:
    """One wingbeat clock: its period and origin, the kinks within a period (offsets, 0 first), and which
    entries of the flight description's reversals tick on it."""
    period: float
    origin: float
    kinks: tuple[float, ...]
    members: tuple[int, ...]

    def pieces(self) -> list[tuple[float, float]]:
        """The smooth pieces of one period, in its phase."""
        edges = list(self.kinks) + [self.period]
        return list(zip(edges[:-1], edges[1:]))

    @property
    def held_phase(self) -> float:
        """Where the clock is held while another one runs: the middle of its first piece, off every kink."""
        a, b = self.pieces()[0]
        return (a + b) / 2


def clocks(craft: Craft, u, origins=None) -> list[Clock]:
    """The wingbeat clocks at the inputs u, those of one period and origin joined."""
    origins = (0.0,) * len(craft.wings) if origins is None else tuple(origins)
    joined: dict[tuple[float, float], list] = {}
    for i, (period, origin, offsets) in enumerate(craft.flight.reversals(craft.p, list(map(float, u)), origins)):
        kinks, members = joined.setdefault((float(period), float(origin)), [set(), []])
        kinks.update(float(d) for d in offsets if 0.0 <= d < period)
        members.append(i)
    return [Clock(period, origin, tuple(sorted(kinks | {0.0})), tuple(members))
            for (period, origin), (kinks, members) in joined.items()]


def _nodes(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on each interval [a_k, b_k]: arrays of (len(a), NODES)."""
    xi, eta = np.polynomial.legendre.leggauss(NODES)
    a, b = np.asarray(a, float)[:, None], np.asarray(b, float)[:, None]
    return (a + b) / 2 + (b - a) / 2 * xi, (b - a) / 2 * eta


class _Rates:
    """f - fbar of one clock at (state, phase) pairs, the other clocks held: one mapped call of each
    generated function for all the pairs."""

    def __init__(self, craft: Craft, u, all_clocks: list[Clock], clock: Clock):
        self.craft, self.u, self.clock = craft, np.asarray(u, float), clock
        self.held = [c for c in all_clocks if c is not clock]
        n_origins = craft.flight.origin_inputs
        if self.held and n_origins < sum(len(c.members) for c in all_clocks):
            raise ValueError(f"model {craft.paper}: wingbeat clocks of different periods, but flight_dynamics "
                             "takes no origin for each: one clock's part cannot be told from the others'")
        self.flapping = dynamics(craft, averaged=False).function
        self.averaged = dynamics(craft, averaged=True).function

    def __call__(self, states: np.ndarray, phases: np.ndarray) -> np.ndarray:
        """(n, 13): f(x_k, t_k) - fbar(x_k), t_k the time at which the clock's phase is phases[k]."""
        n = len(phases)
        t = self.clock.origin + np.asarray(phases, float)
        origins = np.zeros((self.craft.flight.origin_inputs, n))
        if len(origins):  # a model without origin inputs counts its one clock from t = 0
            for i in self.clock.members:
                origins[i] = self.clock.origin
            for c in self.held:  # origin t - s: phase s whatever t is (t - origin >= 0, as the functions require)
                for i in c.members:
                    origins[i] = t - c.held_phase
        inputs = (self.craft.p, self.craft.body, self.u, *origins[:, None, :])
        f = np.array(self.flapping.map(n)(*inputs, t[None, :], states.T))
        fbar = np.array(self.averaged.map(n)(self.craft.p, self.craft.body, self.u, states.T))
        return (f - fbar).T


def oscillation(craft: Craft, u, states, times, origins=None) -> np.ndarray:
    """w(x_k, t_k) of each state x_k (rows of `states`) at the time t_k, the inputs u held and the wings'
    wingbeats counted from `origins` (default: all from t = 0, as open loop flies them): (n, 13)."""
    states = np.atleast_2d(np.asarray(states, float))
    times = np.broadcast_to(np.asarray(times, float), (len(states),))
    every = clocks(craft, u, origins)
    total = np.zeros_like(states)
    for clock in every:
        rates = _Rates(craft, u, every, clock)
        P, pieces = clock.period, np.array(clock.pieces())
        s, weight = (v.ravel() for v in _nodes(pieces[:, 0], pieces[:, 1]))
        m = len(s)
        g = rates(np.repeat(states, m, axis=0), np.tile(s, len(states))).reshape(len(states), m, 13)
        # round-off for a clock of its own (fbar is its mean); with others held, their parts at the held phases
        mean = np.einsum("j,kjr->kr", weight, g) / P
        w = -np.einsum("j,kjr->kr", weight * (P - s), g - mean[:, None, :]) / P
        # and int_0^phase of the zero-mean part: each piece below the phase, the last cut at it
        phase = np.mod(times - clock.origin, P)
        k, i = np.nonzero(pieces[None, :, 0] < phase[:, None])
        if len(k):
            cut, cut_weight = _nodes(pieces[i, 0], np.minimum(pieces[i, 1], phase[k]))
            part = rates(np.repeat(states[k], NODES, axis=0), cut.ravel()).reshape(len(k), NODES, 13)
            np.add.at(w, k, np.einsum("kj,kjr->kr", cut_weight, part - mean[k][:, None, :]))
        total += w
    return total


def transformed_start(craft: Craft, u, x0, origins=None) -> np.ndarray:
    """The averaged model's start for the flapping vehicle's x0 at t = 0: x0 - w(x0, 0), q normalised."""
    return normalised(np.asarray(x0, float) - oscillation(craft, u, [x0], 0.0, origins)[0])


def wingbeat_start(craft: Craft, u, times, origins=None) -> np.ndarray:
    """Whether each time is a wingbeat start of some clock at the inputs u (to 1e-9 of its period)."""
    times = np.asarray(times, float)
    out = np.zeros(times.shape, bool)
    for c in clocks(craft, u, origins):
        beats = (times - c.origin) / c.period
        out |= np.isclose(beats, np.round(beats), rtol=0.0, atol=1e-9)
    return out
