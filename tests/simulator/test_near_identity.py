"""The near-identity term w(x, t) of first-order averaging (simulator/near_identity.py) against its two
defining properties, which fix it: its time derivative is the zero-mean part f - fbar of the generated
functions, and its mean over a period is zero. doman2009 at its open-loop inputs (both wings on one
clock) and with the wings at different frequencies (two clocks, each one's part told apart by holding the
other), schenato2003 on its one clock.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from flapsym.runtime import models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator import integrate, near_identity
from flapsym.simulator.craft import craft

# the right wing at 4/3 the left's frequency: a common period of 3 left wingbeats, 4 right ones
APART = (0.0, 0.2, 1 / 3, -0.1, 0.0)
CASES = [("doman2009", None, 1), ("doman2009", APART, 2), ("schenato2003", None, 1)]


def _case(paper, offset):
    c = craft(paper, load(models.model(paper).default_vehicle))
    u = c.inputs(c.flight.open_loop_offset if offset is None else offset)
    x = c.x_hover.copy()
    x[3:6], x[10:13] = (0.1, -0.2, 0.3), (1.0, -2.0, 3.0)  # moving and turning: w at a state not hover's
    x[6:10] = integrate.normalised(x + np.r_[[0] * 6, 0.1, 0.2, -0.1, 0.05, [0] * 3])[6:10]
    return c, u, x


def _zero_mean_part(c, u, x, t):
    f = integrate.dynamics(c, averaged=False).function
    fbar = integrate.dynamics(c, averaged=True).function
    origins = (0.0,) * len(c.wings)
    return np.array(f(*c.timed_inputs(c.p, u, origins), t, x)).ravel() - np.array(fbar(c.p, c.body, u, x)).ravel()


@pytest.mark.parametrize("paper, offset, n_clocks", CASES)
def test_w_is_the_antiderivative_of_the_zero_mean_part(paper, offset, n_clocks):
    c, u, x = _case(paper, offset)
    assert len(near_identity.clocks(c, u)) == n_clocks
    beat = c.wingbeat(u)[0]
    for t in (0.3 * beat, 0.77 * beat, 1.6 * beat, 2.9 * beat):  # off every kink
        h = 1e-6 * beat
        ahead, behind = near_identity.oscillation(c, u, [x, x], [t + h, t - h])
        want = _zero_mean_part(c, u, x, t)
        # the central difference's O(h^2), ~1e-11, and the round-off of w over h, ~1e-9 of the rates
        assert np.abs((ahead - behind) / (2 * h) - want).max() <= 1e-7 * np.abs(want).max(), t


@pytest.mark.parametrize("paper, offset, n_clocks", CASES)
def test_w_has_zero_mean_and_moves_velocity_and_rate_only(paper, offset, n_clocks):
    c, u, x = _case(paper, offset)
    common = 3 * c.wingbeat(u)[0] if n_clocks == 2 else c.wingbeat(u)[0]
    edges = integrate.kinks(c, u, 0.0, common)
    nodes, weights = np.polynomial.legendre.leggauss(24)
    a, b = np.array(edges[:-1])[:, None], np.array(edges[1:])[:, None]
    t, wt = ((a + b) / 2 + (b - a) / 2 * nodes).ravel(), ((b - a) / 2 * weights).ravel()
    w = near_identity.oscillation(c, u, np.tile(x, (len(t), 1)), t)
    size = np.abs(w).max(axis=0)
    assert np.all(size[0:3] == 0) and np.all(size[6:10] == 0)  # ftilde forces v and omega only
    assert np.all(np.abs(wt @ w / common) <= 1e-12 * size.max())
    # at t = 0, what the transformed start takes off: -(1/P) int_0^P (P - s) ftilde(x, s) ds over the
    # common period P, ftilde straight from the generated functions (the clocks' parts summed)
    ftilde = np.array([_zero_mean_part(c, u, x, s) for s in t])
    want = -((wt * (common - t)) @ ftilde) / common
    assert np.abs(near_identity.oscillation(c, u, [x], 0.0)[0] - want).max() <= 1e-12 * np.abs(want).max()
    assert np.abs(near_identity.transformed_start(c, u, x) - (x - want)).max() <= 1e-12 * np.abs(want).max()


def test_wingbeat_starts_are_either_clocks():
    c, u, _ = _case("doman2009", APART)
    left, right = (2 * math.pi / u[0], 2 * math.pi / u[2])
    times = np.array([0.0, left, right, 2 * right, 0.5 * left, 3 * left - 1e-14])
    assert near_identity.wingbeat_start(c, u, times).tolist() == [True, True, True, True, False, True]
