"""flapsym.simulate: the LQR flown as the simulator flies it, a controller of one's own, the histories'
shapes and units, the files they are saved to, and each bad argument refused by name.

All on schenato2003 (the faster model) over a few tens of wingbeats: each flight below takes well under
a second. Equalities are exact where the same arithmetic runs (the same flight alone in its group);
where the command flies a flight among others (its CVODES tolerance shared over the group, 1e-10 /
sqrt(n)), the figures agree to about 1e-9 relative and are compared at 1e-6.
"""
from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import flapsym
from flapsym.runtime import models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator import flights, histories, hover
from flapsym.simulator.craft import craft

PAPER = "schenato2003"


@pytest.fixture(scope="module")
def mfi():
    return craft(PAPER, load(models.model(PAPER).default_vehicle))


@pytest.fixture(scope="module")
def lqr_flight():
    return flapsym.simulate(PAPER, wingbeats=30)


def test_the_lqr_flies_as_the_simulator_flies_it(mfi, lqr_flight):
    """The default is the simulator's LQR from the command's first nominal perturbation: the same
    samples, to the bit, as flights.fly_hover, and the same summary as hover.summary of them."""
    t, e, est, starts = flights.fly_hover(mfi, hover.design(mfi), hover.PERTURBATIONS[0], 30)
    run = lqr_flight
    assert np.array_equal(run.time, t) and np.array_equal(run.error, e)
    assert np.array_equal(run.estimate, est) and np.array_equal(run.starts, starts)
    expected = hover.summary(t, e, est, starts, mfi.period, state_scale=mfi.weights["state"])
    assert {k: run.summary[k] for k in expected} == expected
    assert run.summary["diverged"] is None and run.summary["initial_error"] == list(hover.PERTURBATIONS[0])


def test_a_seed_flies_the_commands_batch_member(mfi):
    """seed=2003 draws the initial error and force errors the command's batch (seed 2003) draws for its
    first member: a batch of one is that flight alone, so every figure is the same to the bit."""
    m = hover.measure(mfi, factors=(1.0,), batch=1, batch_wingbeats=20, perturbations=())
    run = flapsym.simulate(PAPER, wingbeats=20, seed=2003)
    assert run.summary["residual"] == m["batch"]["worst_residual"]
    assert run.summary["settling_s"] == m["batch"]["worst_settling_s"]
    assert run.summary["final_weighted_error"] == m["batch"]["worst_final_weighted_error"]
    assert run.summary["force_scale"] != [1.0] and 0.9 <= run.summary["force_scale"][0] <= 1.1


def test_the_lqr_reimplemented_by_a_user_flies_the_same_flight(lqr_flight):
    """u = u_hover + M (-K (e, z)) from hover_design, as a callable: the same flight to the bit (the
    simulator applies a controller's inputs as it applies its own)."""
    d = flapsym.hover_design(PAPER)

    def lqr(t, estimate, integral, starting):
        return d.u_hover + d.allocation @ (-d.gain @ np.concatenate([estimate, integral]))

    run = flapsym.simulate(PAPER, wingbeats=30, controller=lqr)
    assert np.array_equal(run.state, lqr_flight.state) and np.array_equal(run.inputs, lqr_flight.inputs)
    assert run.summary["residual"] == lqr_flight.summary["residual"]
    assert run.summary["controller"] == "your own (lqr)"


def test_each_wing_takes_its_own_inputs_at_its_own_starts():
    """doman2009's wings start at their own times: the controller is told which start, and only their
    inputs (and the bob-weight, no wing's) change there, whatever it returns for the other wing; the
    LQR re-implemented so still flies the simulator's flight to the bit."""
    d = flapsym.hover_design("doman2009")
    told = []

    def lqr(t, estimate, integral, starting):
        told.append(starting)
        return d.u_hover + d.allocation @ (-d.gain @ np.concatenate([estimate, integral]))

    e0 = np.zeros(12)
    e0[11] = 2.0  # a yaw rate: the allocation answers with differential frequency, the wings drift apart
    own = flapsym.simulate("doman2009", wingbeats=10, initial_error=e0)
    run = flapsym.simulate("doman2009", wingbeats=10, initial_error=e0, controller=lqr)
    assert np.array_equal(run.state, own.state) and np.array_equal(run.inputs, own.inputs)
    assert told[0] == (0, 1) and {(0,), (1,)} <= set(told) and len(told) == len(run.starts)
    at = run.inputs[run.start_index]
    for k, starting in enumerate(told[1:], 1):
        for wing, rows in enumerate(d.wings):
            if wing not in starting:
                assert np.array_equal(at[k, list(rows)], at[k - 1, list(rows)]), (k, starting)


def test_a_proportional_controller_flies_with_the_documented_histories():
    """A state feedback without integral action: called at every wingbeat start with (t, estimate,
    integral, starting); the histories hold what it was given and what it set, with the declared
    columns and units. With the force constants 5 % off it keeps a vertical offset the LQR's integral
    removes (what integral action is for: an assertion that fails if the error is not flown)."""
    d = flapsym.hover_design(PAPER)
    calls = []

    def law(estimate):
        return d.u_hover + d.allocation @ (-d.gain[:, :12] @ estimate)

    def proportional(t, estimate, integral, starting):
        calls.append((t, estimate, integral, starting))
        return law(estimate)

    run = flapsym.simulate(PAPER, wingbeats=60, controller=proportional, force_constant_errors=0.05)
    n, m = len(run.time), len(run.starts)
    assert run.state.shape == (n, 13) and run.error.shape == (n, 12) and run.inputs.shape == (n, 6)
    assert run.estimate.shape == (m, 12) and run.integral.shape == (m, 3) and run.limited.shape == (m, 1)
    assert m == 60 and len(calls) == m  # schenato2003's wings share T: one start per wingbeat
    assert run.columns["state"][:3] == (("p_x", "m"), ("p_y", "m"), ("p_z", "m"))
    assert run.columns["state"][6] == ("q_w", "1") and run.columns["state"][12] == ("omega_z", "rad/s")
    assert [c for c, _ in run.columns["inputs"]] == ["rho_l", "kappa_l", "gamma_l", "rho_r", "kappa_r", "gamma_r"]
    assert run.columns["error"][6] == ("theta_x", "rad") and run.columns["integral"][0] == ("z_x", "m s")
    # each call: at a start, given the estimate and integral recorded there; it set the inputs in force
    for k, (t, estimate, integral, starting) in enumerate(calls):
        assert t == run.starts[k] and starting == (0,)
        assert np.array_equal(estimate, run.estimate[k]) and np.array_equal(integral, run.integral[k])
        assert math.isclose(run.time[run.start_index[k]], t, rel_tol=1e-12, abs_tol=1e-15)
        assert np.array_equal(run.inputs[run.start_index[k]], law(estimate))
    assert not run.limited.any() and np.all(np.diff(run.time) > 0)
    assert run.time[-1] == pytest.approx(60 * run.design.period, rel=1e-12)
    # the offset: proportional feedback holds about 1 mm of height error, the LQR's integral about 0.1 mm
    lqr = flapsym.simulate(PAPER, wingbeats=60, force_constant_errors=0.05)
    assert abs(run.error[-1, 2]) > 5e-4 and abs(lqr.error[-1, 2]) < 2e-4
    assert run.summary["force_scale"] == [1.05]


def test_the_histories_round_trip_through_npz_and_csv(tmp_path, lqr_flight):
    run = lqr_flight
    path = run.save(tmp_path / "flight.npz")
    (back,), summary = histories.load(path)
    assert summary == json.loads(json.dumps(run.summary))
    for name, values in run.histories[0].arrays().items():
        assert np.array_equal(back.arrays()[name], values), name
    assert back.columns == run.columns and back.attributes["period_s"] == run.design.period
    with np.load(path, allow_pickle=False) as raw:  # plain NumPy opens it: no pickles, no prefix
        assert raw["state"].shape == run.state.shape and raw["state_units"][0] == "m"
    rows = list(csv.reader((tmp_path / run.save(tmp_path / "flight.csv").name).open()))
    header, body = rows[0], rows[1:]
    assert header[:3] == ["period_s", "time [s]", "state.p_x [m]"] and "inputs.rho_l [1]" in header
    assert len(body) == len(run.time)
    at = {name: header.index(name) for name in ("time [s]", "state.omega_z [rad/s]", "start", "estimate.p_x [m]")}
    assert [float(r[at["time [s]"]]) for r in body] == run.time.tolist()  # repr: every bit kept
    assert [float(r[at["state.omega_z [rad/s]"]]) for r in body] == run.state[:, 12].tolist()
    starts = [i for i, r in enumerate(body) if r[at["start"]] == "1"]
    assert starts == run.start_index.tolist()
    assert [float(body[i][at["estimate.p_x [m]"]]) for i in starts] == run.estimate[:, 0].tolist()
    assert all(body[i][at["estimate.p_x [m]"]] == "" for i in range(len(body)) if i not in starts)


def test_the_open_loop_scenario_gives_each_periods_run():
    run = flapsym.simulate(PAPER, "open-loop", wingbeats=2)
    assert [h.label for h in run.histories] == ["T", "T_2", "T_4", "T_8"]
    assert run.summary["scenario"] == "open-loop" and set(run.summary["measures"]) >= {"position_drift"}
    assert run.state.shape == run.averaged.shape == run.transformed.shape == (len(run.time), 13)
    assert run.histories[0].attributes["period_s"] == run.summary["periods_s"][0]
    with pytest.raises(AttributeError, match="has no 'estimate'"):
        run.estimate


def test_a_diverging_flight_returns_what_it_flew():
    """A controller that trims one wing's stroke shape far off: the vehicle climbs away and leaves the
    10 m envelope within 200 wingbeats; the result says so with its units and keeps the flight."""
    d = flapsym.hover_design(PAPER)

    def lopsided(t, estimate, integral, starting):
        return d.u_hover + np.array([0.0, 0.0, 3.0, 0.0, 0.0, 0.0])

    run = flapsym.simulate(PAPER, wingbeats=200, controller=lopsided)
    said = run.summary["diverged"]
    assert said.startswith("the position left its envelope at t = ") and "m, beyond the 10 m" in said
    assert run.summary["converged"] is False and run.time[-1] == run.summary["flown_s"] < 200 * d.period
    assert np.linalg.norm(run.state[-1, 0:3]) > 9.0


@pytest.mark.parametrize("kwargs, said", [
    ({"paper": "nosuch"}, "no model 'nosuch'; the registered models are"),
    ({"scenario": "cruise"}, "scenario must be one of hover, open-loop, got 'cruise'"),
    ({"wingbeats": 0}, "wingbeats must be a whole number from 1 to 10000, got 0"),
    ({"wingbeats": 2.5}, "wingbeats must be a whole number from 1 to 10000, got 2.5"),
    ({"initial_error": [0.0] * 11}, r"initial_error must have shape \(12,\), got shape \(11,\)"),
    ({"initial_error": [0.0] * 6 + [math.nan] + [0.0] * 5}, "initial_error: theta_x = nan is not finite"),
    ({"initial_error": [11.0] + [0.0] * 11},
     "initial_error: |position| = 11 m is outside the envelope: allowed below 10 m"),
    ({"force_constant_errors": 1.5}, r"force_constant_errors: F = 1.5 is outside \(-1, 1\)"),
    ({"force_constant_errors": [0.1, 0.2]}, r"force_constant_errors must have shape \(1,\), got shape \(2,\)"),
    ({"seed": -1}, "seed must be None or a whole number >= 0, got -1"),
    ({"sample_rate": 5.0}, r"sample_rate must be None or within \[10, 1e\+06\] Hz, got 5.0"),
    ({"controller": "lqr"}, "controller must be None .* or a callable"),
    ({"weights": {"hover_position_error": -1.0}}, r"weights\['hover_position_error'\] = -1.0 is outside \(0, inf\) m"),
    ({"weights": {"position": 1.0}}, "weights has no key 'position'; allowed: hover_attitude_error"),
    ({"weights": {"Q": np.eye(12)}}, r"weights\['Q'\] must have shape \(15, 15\), got shape \(12, 12\)"),
    ({"weights": {"R": -np.eye(5)}}, r"weights\['R'\] must be positive definite; its smallest eigenvalue is -1"),
    ({"weights": {"Q": np.eye(15), "hover_rate_error": 1.0}}, "Q replaces the hover_\\*_error scales"),
    ({"vehicle": models.model("doman2009").default_vehicle}, "its key 'paper' is 'doman2009', but paper is"),
    ({"functions": "/nonexistent"}, "functions must be a directory of generated CasADi functions"),
    ({"scenario": "open-loop", "seed": 1}, "seed: for scenario 'hover' only"),
])
def test_a_bad_argument_is_refused_by_name(kwargs, said):
    arguments = {"paper": PAPER, "wingbeats": 2, **kwargs}
    with pytest.raises(ValueError, match=said.replace("|", r"\|") if "|" in said else said):
        flapsym.simulate(arguments.pop("paper"), **arguments)


@pytest.mark.parametrize("returned, said", [
    (lambda u: u[:5], r"the controller's inputs at t = 0 s must be 6 values \(rho_l, .*\), got shape \(5,\)"),
    (lambda u: np.r_[u[:3], math.nan, u[4:]], "the controller's inputs at t = 0 s: u.rho_r = nan is not finite"),
    (lambda u: np.r_[1.2, u[1:]], "u.rho_l = 1.2 is outside its domain; allowed: 0 < rho_l < 1"),
    (lambda u: "up", "the controller's inputs at t = 0 s must be 6 real numbers"),
])
def test_a_controller_asking_for_bad_inputs_is_refused(returned, said):
    d = flapsym.hover_design(PAPER)
    with pytest.raises(ValueError, match=said):
        flapsym.simulate(PAPER, wingbeats=2, controller=lambda t, e, z, starting: returned(d.u_hover.copy()))


def test_weights_override_the_vehicle_files(mfi):
    """A looser position scale gives smaller position gains; Q and R written out as the vehicle file's
    Bryson weights give its gain to the bit. The flight's convergence stays judged on the file's scales."""
    own = flapsym.hover_design(PAPER)
    loose = flapsym.hover_design(PAPER, weights={"hover_position_error": 2 * mfi.weights["state"][0]})
    assert np.linalg.norm(loose.gain[:, 0:3]) < 0.95 * np.linalg.norm(own.gain[:, 0:3])
    s = mfi.weights
    Q = np.diag(np.r_[1 / np.square(s["state"]), [1 / s["integral"][0] ** 2] * 3])
    R = np.diag(1 / np.square(s["input"]))
    assert np.array_equal(flapsym.hover_design(PAPER, weights={"Q": Q, "R": R}).gain, own.gain)
    a = flapsym.simulate(PAPER, wingbeats=5)
    b = flapsym.simulate(PAPER, wingbeats=5, weights={"hover_position_error": 2 * s["state"][0]})
    assert not np.array_equal(a.inputs, b.inputs)
    assert a.summary["initial_weighted_error"] == b.summary["initial_weighted_error"]


def test_import_flapsym_stays_light():
    """flapsym.simulate is there without the simulator (nor NumPy) imported by `import flapsym`."""
    code = ("import sys, flapsym\nassert 'numpy' not in sys.modules and 'flapsym.simulator' not in sys.modules\n"
            "assert callable(flapsym.simulate) and 'flapsym.simulator.api' in sys.modules\n")
    subprocess.run([sys.executable, "-c", code], check=True)
