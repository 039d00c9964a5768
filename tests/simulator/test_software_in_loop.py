"""Software in the loop: hover flown with the generated C controller (double, through the Python API)
against the simulator's own controller flown on the same samples."""
from __future__ import annotations

import numpy as np
import pytest

from flapsym.runtime.hover_controller import HoverController
from flapsym.runtime.models import model
from flapsym.runtime.vehicle_files import load
from flapsym.simulator import flights, hover
from flapsym.simulator.craft import craft
from flapsym.simulator.software_in_loop import GeneratedFlight

VEHICLES = {"doman2009": "robofly", "schenato2003": "mfi"}
RATE = 2000.0  # Hz
# The two differ only in the estimate's quadrature (Simpson's rule on each sample interval there; here
# the parabola through each sample and the two before, carried on to the start) and the gains' round-off
# (1e-10): measured at 2 kHz over 60 wingbeats, about 1e-3 (doman2009) and 1e-3 (schenato2003) of a
# block's largest error. Bound: 1e-2 of it.
RELATIVE = 1e-2


@pytest.fixture(scope="module", params=sorted(VEHICLES))
def both(request):
    paper = request.param
    c = craft(paper, load(model(paper).default_vehicle))
    d = hover.design(c)
    e0 = np.asarray(hover.PERTURBATIONS[0])
    python = flights.Flight(c, d, e0, 60, sample_rate=RATE)
    generated = GeneratedFlight(c, d, e0, 60, sample_rate=RATE, controller=HoverController(VEHICLES[paper]))
    flights.fly_all([python, generated])
    return c, python, generated


def test_the_generated_controller_flies_as_the_simulators(both):
    c, python, generated = both
    assert python.failure is None and generated.failure is None
    (tp, ep, _, sp_), (tg, eg, _, sg) = python.record(), generated.record()
    # the same wingbeat starts, to the small difference in the wings' frequencies (measured 3e-5 T)
    assert len(sp_) == len(sg) and np.allclose(sp_, sg, rtol=0, atol=1e-3 * c.period)
    for name, rows in hover.BLOCKS.items():
        at = np.column_stack([np.interp(tp, tg, eg[:, j]) for j in range(rows.start, rows.stop)])
        largest = np.linalg.norm(ep[:, rows], axis=1).max()
        assert np.linalg.norm(at - ep[:, rows], axis=1).max() <= RELATIVE * largest, name


def test_a_different_gain_is_caught(both):
    """The comparison can fail: the simulator's controller with its gain 5 % off parts from the C."""
    c, _, generated = both
    d = hover.design(c)
    d.K = d.K * 1.05
    off = flights.Flight(c, d, np.asarray(hover.PERTURBATIONS[0]), 60, sample_rate=RATE)
    flights.fly_all([off])
    (tp, ep, _, _), (tg, eg, _, _) = off.record(), generated.record()
    worst = 0.0
    for rows in hover.BLOCKS.values():
        at = np.column_stack([np.interp(tp, tg, eg[:, j]) for j in range(rows.start, rows.stop)])
        worst = max(worst, np.linalg.norm(at - ep[:, rows], axis=1).max() / np.linalg.norm(ep[:, rows], axis=1).max())
    assert worst > RELATIVE


def test_the_batch_with_force_errors_converges_with_the_generated_controller():
    paper = "schenato2003"
    c = craft(paper, load(model(paper).default_vehicle))
    m = hover.measure(c, wingbeats=60, batch=6, controller=lambda: HoverController(VEHICLES[paper]),
                      sample_rate=RATE)
    assert m["batch"]["converged"] == 6 and m["batch"]["diverged"] == 0
    assert [len(n["runs"]) for n in m["nominal"]] == [1, 1] and all(not n["orders"] for n in m["nominal"])
