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


ASYMPTOTIC = (1 / 16, 1 / 32, 1 / 64)  # where T |lambda| is small for every mode (floquet.py's derivation)


def test_multipliers_approach_exp_T_lambda_at_the_predicted_order():
    # the derived order is asymptotic: measured 2.03 over T/16..T/64 for schenato2003 (3.05 over T..T/4,
    # where the fastest modes' T |lambda| is about 0.3)
    paper = next(p for p in PAPERS if len(models.model(p).flight.wings) == 1)
    c = craft(paper, load(models.model(paper).default_vehicle))
    result = floquet.against_averaging(c, hover.design(c), factors=ASYMPTOTIC)
    assert result["predicted_order"] == floquet.PREDICTED_ORDER and list(result["by_modes"]) == ["phase_free"]
    assert abs(result["fitted_order"] - floquet.PREDICTED_ORDER) < 0.2
    assert result["runs"][-1]["largest_difference"] < result["runs"][0]["largest_difference"] / 10


def test_with_two_clocks_the_modes_that_move_them_apart_converge_at_order_one():
    """Measured on doman2009's vehicle over T/16..T/64: 1.15 for the modes that move the clocks apart (their
    O(T) term overtakes the O(T^2) one below T/4: 1.51 over T/4..T/16), 2.04 for the others."""
    paper = next(p for p in PAPERS if len(models.model(p).flight.wings) == 2)
    c = craft(paper, load(models.model(paper).default_vehicle))
    d = hover.design(c)
    poles, coupled = floquet.phase_coupled(c, d)
    assert np.allclose(np.sort_complex(poles), np.sort_complex(d.poles), atol=1e-9)
    assert 0 < coupled.sum() < len(coupled)  # the mirror-antisymmetric modes steered by the wings' frequencies
    result = floquet.against_averaging(c, d, factors=ASYMPTOTIC)
    assert result["predicted_order"] == floquet.COUPLED_ORDER
    for kind, fit in result["by_modes"].items():
        assert abs(fit["fitted_order"] - fit["predicted_order"]) < 0.2, (kind, fit)
    # the exponents' error, log(mu) / T - lambda: O(T) for the modes that keep their poles (0.67 rad/s at T/16,
    # 0.16 at T/64), O(1) for those that move the clocks apart (their limit is another pole: 2.1 and 1.7)
    def exponent_error(run, moving: bool) -> float:
        mu = run["matched"][next(iter(run["matched"]))]
        mask = run["coupled"] if moving else ~run["coupled"]
        return float(np.max(np.abs(np.log(mu) / run["period_s"] - run["poles"])[mask]))

    first, last = result["runs"][0], result["runs"][-1]
    assert exponent_error(last, False) < 0.35 * exponent_error(first, False)
    assert exponent_error(last, True) > 0.5 * exponent_error(first, True) > 0.5


def test_the_modes_that_keep_their_poles_are_paired_first():
    """Two nearly equal predictions, one of a mode that moves the clocks apart: the one that keeps its pole
    takes the multiplier beside it, though the other lies as near."""
    predicted = np.array([0.9, 0.9 + 1e-4])
    multipliers = np.array([0.9 + 1.5e-4, 0.95])
    assert np.allclose(floquet.matched(multipliers, predicted, [True, False]), [0.95, 0.9 + 1.5e-4])
    assert np.allclose(floquet.matched(multipliers, predicted), [0.9 + 1.5e-4, 0.95])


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
