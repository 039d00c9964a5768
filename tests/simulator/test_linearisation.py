"""The hover linearisation (simulator/linearisation.py and the generated hover_linearisation): the
averaged A and B against central differences of the generated averaged dynamics and against the hover
design's, the Python API's against CasADi's, and the wingbeat map's Phi and Gamma by sensitivities
against central differences of the same flights.

Tolerances: the averaged dynamics are smooth, so central differences with steps h = 1e-5 of each
coordinate's size err by O(h^2) ~ 1e-10 plus round-off 1e-16 / h ~ 1e-11 of the matrix's largest entry:
bounded at 1e-7. The hover design takes its error maps by differences of 1e-7 (error ~1e-9): 1e-6. The
wingbeat map's bounds are test_floquet.py's (CVODES at 1e-10; doman2009's map is C^1, not C^2, where
kinks cross).
"""
from __future__ import annotations

import numpy as np
import pytest

from flapsym.runtime import models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator import hover, linearisation
from flapsym.simulator.craft import craft
from flapsym.simulator.flights import error_state, state_of

PAPERS = [n for n in models.flying() if models.model(n).flight.hovers]


@pytest.fixture(scope="module", params=PAPERS)
def vehicle(request):
    return craft(request.param, load(models.model(request.param).default_vehicle))


def _differences(c):
    """(A, B) by central differences of the generated averaged dynamics in the error coordinates."""
    f = c.function("averaged_flight_dynamics")
    qh = c.x_hover[6:10]

    def rate(e, u):
        x = state_of(e, qh)
        xdot = np.array(f(c.p, c.body, u, x)).ravel()
        # de/dt = (de/dx) dx/dt, de/dx by differences of the exact map (smooth there)
        H = np.column_stack([(error_state(x + d, qh) - error_state(x - d, qh)) / 2e-7 for d in np.eye(13) * 1e-7])
        return H @ xdot

    e0, u0 = np.zeros(12), np.asarray(c.u_hover, float)
    h_e = 1e-5
    A = np.column_stack([(rate(e0 + d, u0) - rate(e0 - d, u0)) / (2 * h_e) for d in np.eye(12) * h_e])
    h_u = 1e-5 * np.maximum(np.abs(u0), 1.0)
    B = np.column_stack([(rate(e0, u0 + d) - rate(e0, u0 - d)) / (2 * h) for d, h in zip(np.diag(h_u), h_u)])
    return A, B


def test_the_averaged_linearisation_matches_central_differences(vehicle):
    A, B = linearisation.averaged(vehicle)
    A_d, B_d = _differences(vehicle)
    assert A.shape == (12, 12) and B.shape == (12, len(vehicle.u_hover))
    assert np.max(np.abs(A - A_d)) <= 1e-7 * np.max(np.abs(A))
    assert np.max(np.abs(B - B_d)) <= 1e-7 * np.max(np.abs(B))
    assert np.max(np.abs(B)) > 0 and np.max(np.abs(A)) > 0  # not a zero matrix compared with zero


def test_the_hover_design_is_made_on_the_same_linearisation(vehicle):
    A, B = linearisation.averaged(vehicle)
    d = hover.design(vehicle)
    assert np.max(np.abs(d.A - A)) <= 1e-6 * np.max(np.abs(A))
    assert np.max(np.abs(d.B - B @ d.M)) <= 1e-6 * np.max(np.abs(d.B))


def test_the_python_api_gives_casadis_linearisation(vehicle):
    api = __import__(f"flapsym.{vehicle.paper}", fromlist=["hover_linearisation"])
    A, B = api.hover_linearisation(vehicle.p, vehicle.body)
    A_c, B_c = linearisation.averaged(vehicle)
    # the same expressions printed twice (C and CasADi): round-off apart
    np.testing.assert_allclose(A, A_c, rtol=1e-12, atol=1e-12 * np.max(np.abs(A_c)))
    np.testing.assert_allclose(B, B_c, rtol=1e-12, atol=1e-12 * np.max(np.abs(B_c)))
    with pytest.raises(ValueError, match="body.m"):
        api.hover_linearisation(vehicle.p, np.r_[-1.0, vehicle.body[1:]])


def test_the_wingbeat_map_matches_central_differences(vehicle):
    lin = linearisation.linearise(vehicle)
    m = linearisation.open_loop_map(vehicle)
    xi = linearisation.base_point(m)
    J = m.central_differences(m.nudged(xi))
    b, scales = m.layout.blocks(), m.scales(xi)
    bound = 1e-3 if len(vehicle.flight.wings) > 1 else 1e-6
    for mine, theirs, columns in ((lin.Phi, J[b["e"], b["e"]], b["e"]), (lin.Gamma, J[b["e"], b["u"]], b["u"])):
        # in the Bryson-scaled coordinates (a zero entry such as d omega / d p is integration noise over
        # a small step otherwise): measured 3e-9 and 4e-9 (schenato2003), 2e-7 and 4e-5 (doman2009)
        weigh = scales[columns][None, :] / scales[b["e"]][:, None]
        assert np.max(np.abs(mine - theirs) * weigh) <= bound * np.max(np.abs(mine) * weigh)
    assert lin.Phi.shape == (12, 12) and lin.Gamma.shape == (12, len(vehicle.u_hover))
    assert len(lin.inputs) == len(vehicle.u_hover) == len(set(lin.inputs))  # named, each once
    # one wingbeat of the open loop from hover: Phi is I + T A to first order in T
    T = lin.period
    assert np.max(np.abs(lin.Phi - np.eye(12) - T * lin.A)) < 0.5 * np.max(np.abs(T * lin.A))


@pytest.mark.parametrize("paper", [p for p in PAPERS if len(models.model(p).flight.wings) > 1])
def test_with_two_wing_clocks_apart_the_map_spans_the_longest_wingbeat(paper):
    vehicle = craft(paper, load(models.model(paper).default_vehicle))
    u0 = np.array(vehicle.u_hover, float)
    u0[list(vehicle.flight.wings[0])[:1]] *= 1.02  # the first wing's first input (its frequency) 2 % up
    lin = linearisation.linearise(vehicle, u0=u0)
    assert lin.period == pytest.approx(max(vehicle.wingbeat(u0)), rel=1e-12)
    assert np.all(np.isfinite(lin.Phi)) and np.all(np.isfinite(lin.Gamma))
