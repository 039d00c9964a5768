"""The hover loop's wingbeat map and its Floquet analysis (simulator/wingbeat_map.py, floquet.py).

Tolerances: CVODES runs at 1e-10 (absolute and relative), the state's Bryson scales are at least 1e-4,
so two integrations of the same wingbeat agree to about 1e-6 of the scales; the map and the simulator's
flight integrate the same intervals and must agree over four wingbeats to 1e-5 of the scales. Central differences (steps
1e-3 of the scales) carry an error O(step^2) plus O(tolerance / step): measured 2.7e-8 (schenato2003) and
2.1e-4 (doman2009: its map is C^1 but not C^2 where kinks cross), bounded here at 1e-6 and 1e-3 of the
Jacobian's largest entry.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from flapsym.runtime import models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator import floquet, hover
from flapsym.simulator.craft import craft
from flapsym.simulator.flights import Flight, error_state, fly_all
from flapsym.simulator.wingbeat_map import WingbeatMap

PAPERS = [n for n in models.flying() if models.model(n).flight.hovers]


@pytest.fixture(scope="module", params=PAPERS)
def loop(request):
    c = craft(request.param, load(models.model(request.param).default_vehicle))
    d = hover.design(c)
    gain = floquet.Gain(d.K, d.M)
    return c, d, gain, floquet.periodic_orbit(c, gain)


def test_the_orbit_is_a_fixed_point_with_the_loop_not_limited(loop):
    c, _, gain, o = loop
    m = WingbeatMap(c, gain, floquet.orders(c)[0])
    assert np.max(np.abs(m(o.state) - o.state) / o.scales) < 1e-7
    u = o.state[m.layout.blocks()["u"]]
    assert np.array_equal(c.saturated(u), u)
    assert o.radius < 1.0  # the vehicles' own designs hover at their own period


def test_sensitivities_match_central_differences(loop):
    c, _, gain, o = loop
    bound = 1e-3 if len(c.flight.wings) > 1 else 1e-6
    for order, J in o.monodromies.items():
        m = WingbeatMap(c, gain, order)
        Jc = m.central_differences(m.nudged(o.state))
        assert np.max(np.abs(J - Jc)) / np.max(np.abs(J)) < bound


class _Logged(Flight):
    """A hover flight that logs its error state and inputs after each wingbeat start."""

    def start(self, rate):
        super().start(rate)
        self.log.append((error_state(self.x, self.qh), self.u.copy()))


def test_the_map_is_the_simulators_hover_loop():
    # one wing clock: every start is the map's, so the map's iterates are the flight's wingbeat starts
    paper = next(p for p in PAPERS if len(models.model(p).flight.wings) == 1)
    c = craft(paper, load(models.model(paper).default_vehicle))
    d = hover.design(c)
    gain = floquet.Gain(d.K, d.M)
    o = floquet.periodic_orbit(c, gain)
    m = WingbeatMap(c, gain, (0,))
    b = m.layout.blocks()
    xi = o.state + o.scales * np.linspace(-1e-3, 1e-3, len(o.state))
    f = _Logged.__new__(_Logged)
    f.log = []
    _Logged.__init__(f, c, replace(d, K=gain.K, M=gain.M), xi[b["e"]], 5)
    f.u, f.z = xi[b["u"]].copy(), xi[b["z"]].copy()
    f.estimates[-1] = np.r_[xi[b["p_hat"]], np.zeros(9)]
    f._segment()
    fly_all([f])
    assert f.failure is None and len(f.log) >= 4
    for e, u in f.log[:4]:
        xi = m(xi)
        # a wingbeat's integrations agree to ~1e-6 of the scales; the inputs' difference (below) feeds
        # back over the four wingbeats: measured 1.3e-6
        assert np.max(np.abs(e - xi[b["e"]]) / o.scales[b["e"]]) < 1e-5
        # the inputs are the gain times the estimate: its 1e-6 of the state's scales, amplified by the gain
        # (the inputs' Bryson scales over the states', ~30), measured 2.7e-5 of the inputs' scales
        assert np.max(np.abs(u - xi[b["u"]]) / o.scales[b["u"]]) < 1e-4


def test_multipliers_approach_exp_T_lambda_at_the_predicted_order():
    # the derived order (floquet.py's docstring) is asymptotic: fitted where T |lambda| is small (T/4 to
    # T/16: measured 2.16 for schenato2003; over T..T/4 the fastest modes' T |lambda| ~ 0.3 give 3.05)
    paper = next(p for p in PAPERS if len(models.model(p).flight.wings) == 1)
    c = craft(paper, load(models.model(paper).default_vehicle))
    result = floquet.against_averaging(c, hover.design(c), factors=(0.25, 0.125, 0.0625))
    assert abs(result["fitted_order"] - floquet.PREDICTED_ORDER) < 0.2
    assert result["runs"][-1]["largest_difference"] < result["runs"][0]["largest_difference"] / 10


def test_the_frontier_is_confirmed_by_flights():
    paper = next(p for p in PAPERS if len(models.model(p).flight.wings) == 1)
    c = craft(paper, load(models.model(paper).default_vehicle))
    d = hover.design(c)
    fixed = floquet.frontier(c, d, "fixed", largest_factor=8.0)["frontier"]
    redesigned = floquet.frontier(c, d, "redesigned", largest_factor=8.0)["frontier"]
    assert fixed is not None and redesigned is not None
    assert abs(fixed["radius"] - 1.0) < 1e-3
    assert redesigned["factor"] > fixed["factor"]  # a gain designed for the sampled loop holds longer
    below = floquet.confirm(c, d, fixed["factor"] * 0.9, 200)
    above = floquet.confirm(c, d, fixed["factor"] * 1.1, 200)
    assert below["converges"] and not above["converges"]


def test_the_switched_loop_of_two_clocks():
    paper = next((p for p in PAPERS if len(models.model(p).flight.wings) > 1), None)
    if paper is None:
        pytest.skip("no model with two wing clocks")
    c = craft(paper, load(models.model(paper).default_vehicle))
    d = hover.design(c)
    o = floquet.periodic_orbit(c, floquet.Gain(d.K, d.M))
    assert len(o.monodromies) == 2
    radii = [float(abs(mu[0])) for mu in o.multipliers.values()]
    # each order's map alone and the loop that switches between them: all below 1 at the vehicle's T,
    # and the switched growth within 5 % of the single orders' (measured 0.9651 against 0.9626, 0.9624)
    assert max(radii) < 1.0 and o.radius < 1.0
    assert abs(o.radius - max(radii)) < 0.05


def test_the_sampled_lqr_tends_to_the_continuous_design():
    paper = PAPERS[0]
    c = craft(paper, load(models.model(paper).default_vehicle))
    d = hover.design(c)
    K = floquet.sampled_lqr(c.scaled(1 / 64), d)
    assert np.max(np.abs(K - d.K)) / np.max(np.abs(d.K)) < 0.05


def test_the_event_sequence_alone_is_the_whole_walks(loop):
    """The Jacobian's event sequence is found by a walk that stops at the last clock's start (its own
    kinks follow from its inputs): the same sequence as the whole walk's, at the orbit, nudged and moved."""
    import casadi as ca

    c, _, gain, o = loop
    for order in floquet.orders(c):
        m = WingbeatMap(c, gain, order)
        for xi in (o.state, m.nudged(o.state), o.state * (1 + 1e-3)):
            assert m._plan(xi) == m._walk(ca.DM(xi), None)[1]
