"""The simulator on the generated functions: averaging measured in open loop, and `flapsym simulate`'s
handling of bad input and of a run that diverges.

The open-loop orders are fitted over T, T/2, T/4, T/8 (20 nominal wingbeats, the averaged wrench held
fixed) and each must lie within 0.2 of the order averaging predicts (OPEN_LOOP_ORDERS, written here from
the argument in simulator/open_loop.py's docstring, not read from the module): 1 for the largest
deviation and the drift of every quantity, 1 for the oscillation of velocity and rate, 2 for that of
position and attitude, 2 for the drift of every quantity from the transformed start. The integrator's tolerance (1e-10) is far below the smallest deviation measured
(1e-7 m), so the fit sees the model, not the integrator.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from flapsym.cli import main as cli
from flapsym.simulator import integrate, open_loop
from flapsym.runtime import models
from flapsym.simulator.craft import craft
from flapsym.runtime.vehicle_files import load

DEFAULT_VEHICLES = {name: models.model(name).default_vehicle for name in models.flying()}

# What averaging predicts (x' = fbar(x) + ftilde(x, t/T), ftilde zero-mean and forcing v and omega only):
# each measure's order in T, written here; the modules' own tables must equal these.
OPEN_LOOP_ORDERS = {
    # oscillation about the path: v and omega gain the integral of ftilde over part of a wingbeat, O(T)
    "velocity_oscillation": 1, "rate_oscillation": 1,
    # ... and p and q integrate that O(T) oscillation once more, O(T^2)
    "position_oscillation": 2, "attitude_oscillation": 2,
    # drift at the wingbeat starts: the path's wingbeat mean starts T W(x(0), 0) off the averaged model's,
    # an O(T) offset of v and omega, which moves p and q by O(T) per unit time
    "position_drift": 1, "velocity_drift": 1, "attitude_drift": 1, "rate_drift": 1,
    # largest deviation: drift and oscillation together, the O(T) drift the larger
    "position_largest": 1, "velocity_largest": 1, "attitude_largest": 1, "rate_largest": 1,
    # drift from the transformed start x(0) - w(x(0), 0), against x - w(x, t) at the starts: ftilde
    # depends on the state through q alone and w has no q rows, so (d ftilde/dx) w = 0, no O(T) mean
    # correction: the averaged path follows y = x - w to O(T^2)
    "position_drift_from_transformed_start": 2, "velocity_drift_from_transformed_start": 2,
    "attitude_drift_from_transformed_start": 2, "rate_drift_from_transformed_start": 2,
}
HOVER_ORDERS = {
    # the residual limit cycle: T W(t/T) has v and omega rows only, so the averaged closed loop's
    # equilibrium moves by O(T^2), and about it v and omega oscillate by O(T) (as in open loop) ...
    "velocity": 1, "rate": 1,
    # ... and p and q by O(T^2), integrating that oscillation
    "position": 2, "attitude": 2,
}

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module", params=["doman2009", "schenato2003"])
def measured(request):
    c = craft(request.param, load(DEFAULT_VEHICLES[request.param]))
    return c, open_loop.measure(c, wingbeats=20)


def test_every_open_loop_order_is_the_predicted_one(measured):
    _, m = measured
    assert sorted(m["measures"]) == sorted(OPEN_LOOP_ORDERS)
    wrong = {k: (round(v["fitted_order"], 2), OPEN_LOOP_ORDERS[k]) for k, v in m["measures"].items()
             if abs(v["fitted_order"] - OPEN_LOOP_ORDERS[k]) > 0.2}
    assert not wrong, wrong
    # what the module reports (and the report prints) is the derived table
    assert {k: v["predicted_order"] for k, v in m["measures"].items()} == OPEN_LOOP_ORDERS
    assert {f"{q}_{measure}": open_loop.PREDICTED[q][col] for q in open_loop.QUANTITIES
            for col, measure in enumerate(open_loop.MEASURES)} == OPEN_LOOP_ORDERS


# At T over 20 wingbeats (this machine; the last digits differ elsewhere), today's drift against the drift
# from the transformed start:
#   doman2009:    0.241 m, 2.20 m/s, 1.456 rad (83 deg), 5.50 rad/s  against
#                 7.46e-3 m, 5.12e-2 m/s, 3.54e-2 rad (2.0 deg), 9.85e-2 rad/s
#   schenato2003: 2.20e-3 m, 5.62e-2 m/s, 0.200 rad, 1.84 rad/s  against
#                 1.19e-3 m, 1.90e-2 m/s, 2.72e-2 rad, 0.494 rad/s
def test_the_transformed_start_drifts_less_at_the_nominal_period(measured):
    _, m = measured
    for q in open_loop.QUANTITIES:
        today, transformed = (m["measures"][f"{q}_{k}"]["values"][0] for k in ("drift", "drift_from_transformed_start"))
        assert transformed < today, (q, transformed, today)


def test_deviations_shrink_with_the_period_and_the_averaged_model_stays_on_its_path(measured):
    c, m = measured
    for v in m["measures"].values():
        assert all(a > b for a, b in zip(v["values"], v["values"][1:]))
    # the averaged model flown from hover at the trim inputs stays at rest (hover is its equilibrium)
    t, x = integrate.fly(c, integrate.dynamics(c, averaged=True), c.x_hover, c.u_hover, 5 * c.period)
    assert np.abs(x[:, 0:6]).max() < 1e-9 and np.abs(x[:, 10:13]).max() < 1e-6


def test_kinks_are_every_reversal_and_wingbeat_start_of_either_wing():
    c = craft("doman2009", load(DEFAULT_VEHICLES["doman2009"]))
    u = c.inputs((0.1, 0.2, 0.0, -0.1, 0.0))  # different frequencies and split cycles
    ks = integrate.kinks(c, u, 0.0, 3 * c.period)
    for om, de in ((u[0], u[1]), (u[2], u[3])):
        beat, up = 2 * np.pi / om, np.pi / (om - de)
        for k in range(3):
            for t in (k * beat, k * beat + up):
                if t < 3 * c.period:
                    assert min(abs(np.array(ks) - t)) < 1e-15
    assert ks == sorted(ks) and ks[0] == 0.0 and ks[-1] == 3 * c.period


def _run(capsys, *argv):
    code = cli.main(["simulate", *argv])
    return code, capsys.readouterr()


def test_simulate_writes_the_figures_of_the_flights_it_flew(tmp_path, capsys):
    """--json: the measures of the same open-loop flights flown here, each order the slope of its values
    and judged against the derived one."""
    out = tmp_path / "run.json"
    code, _ = _run(capsys, "--paper", "schenato2003", "--scenario", "open-loop", "--wingbeats", "4",
                   "--json", str(out), "--quiet")
    assert code == 0
    data = json.loads(out.read_text())
    # the same flights flown here: the same functions and integrator in the same process, so the same
    # figures to the last bit (JSON keeps a double's every digit)
    m = open_loop.measure(craft("schenato2003", load(DEFAULT_VEHICLES["schenato2003"])), wingbeats=4)
    assert (data["paper"], data["scenario"], data["integrator"]["tolerance"]) == ("schenato2003", "open-loop", 1e-10)
    assert (data["periods_s"], data["duration_s"]) == (m["periods_s"], m["duration_s"])
    assert sorted(data["measures"]) == sorted(OPEN_LOOP_ORDERS)
    for k, v in data["measures"].items():
        assert v["values"] == m["measures"][k]["values"] and v["fitted_order"] == m["measures"][k]["fitted_order"], k
        assert all(np.isfinite(x) and x > 0 for x in v["values"]), (k, v["values"])
        # the order is the least-squares slope of log value over log period (here by its formula: other
        # roundings of sums of a few terms of size ~10, so 1e-12), judged against the derived one
        x, y = np.log(data["periods_s"]), np.log(v["values"])
        slope = np.sum((x - x.mean()) * (y - y.mean())) / np.sum((x - x.mean()) ** 2)
        assert abs(v["fitted_order"] - slope) <= 1e-12, (k, v["fitted_order"], slope)
        assert v["predicted_order"] == OPEN_LOOP_ORDERS[k]
        assert v["within_0_2"] == (abs(v["fitted_order"] - OPEN_LOOP_ORDERS[k]) <= 0.2), k


@pytest.mark.parametrize("argv, expect", [
    (["--paper", "nobody2000", "--scenario", "open-loop"], "invalid choice"),
    (["--paper", "doman2009", "--scenario", "loop-the-loop"], "invalid choice"),
    (["--paper", "doman2009", "--scenario", "open-loop", "--wingbeats", "0"], "between 1 and 10000"),
    (["--paper", "doman2009", "--scenario", "open-loop", "--vehicle", str(ROOT / "flapsym" / "vehicles" / "mfi.toml")],
     "key 'paper'"),
])
def test_bad_usage_exits_2(capsys, argv, expect):
    code, out = _run(capsys, *argv)
    assert code == 2 and expect in out.err


def _mfi_with(tmp_path, **values) -> Path:
    lines = (ROOT / "flapsym" / "vehicles" / "mfi.toml").read_text().splitlines()
    for key, value in values.items():
        i = lines.index(f"[{key}]")
        lines[i + 1] = f"value = {value}"
    path = tmp_path / "edited.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_vehicle_without_the_inertia_exits_2_naming_file_and_key(tmp_path, capsys):
    text = (ROOT / "flapsym" / "vehicles" / "mfi.toml").read_text()
    start = text.index("[inertia_zz]")
    cut = text[:start] + text[text.index("[inertia_xy]"):]
    path = tmp_path / "no_inertia.toml"
    path.write_text(cut)
    code, out = _run(capsys, "--paper", "schenato2003", "--scenario", "open-loop", "--vehicle", str(path))
    assert code == 2 and "no_inertia.toml" in out.err and "'inertia_zz'" in out.err and "kg m^2" in out.err


@pytest.mark.parametrize("values, expect", [
    ({"inertia_xx": "-1e-9"}, "out of range"),
    ({"inertia_yy": "nan"}, "must be finite"),
    ({"inertia_xy": "2e-9"}, "not positive definite"),
    ({"inertia_zz": "3e-9"}, "exceeds the sum of the other two"),
])
def test_a_bad_inertia_exits_2(tmp_path, capsys, values, expect):
    code, out = _run(capsys, "--paper", "schenato2003", "--scenario", "open-loop",
                     "--vehicle", str(_mfi_with(tmp_path, **values)))
    assert code == 2 and "edited.toml" in out.err and expect in out.err


def test_a_diverging_run_stops_exits_1_and_writes_no_figure(tmp_path, capsys):
    # an inertia a million times too small: the body rates leave their envelope within a few wingbeats
    path = _mfi_with(tmp_path, inertia_xx="1e-15", inertia_yy="1e-15", inertia_zz="0.34e-15")
    plots, out_json = tmp_path / "plots", tmp_path / "run.json"
    code, out = _run(capsys, "--paper", "schenato2003", "--scenario", "open-loop", "--vehicle", str(path),
                     "--plots", str(plots), "--json", str(out_json), "--quiet")
    assert code == 1 and "diverged" in out.err and "t = " in out.err and "envelope" in out.err
    assert not plots.exists() and not out_json.exists()


@pytest.mark.parametrize("paper", ["schenato2003", "doman2009"])
def test_hover_converges_and_its_limit_cycle_shrinks_at_the_predicted_order(paper):
    """Both nominal perturbations at T, T/2, T/4 (150 nominal wingbeats): each converges and each block's
    residual has the order derived in simulator/hover.py (2 for position and attitude, 1 for velocity
    and rate) within 0.2; three batch members with force-constant errors converge too."""
    from flapsym.simulator import hover

    c = craft(paper, load(DEFAULT_VEHICLES[paper]))
    m = hover.measure(c, batch=3)
    # both linearisations are fully controllable: schenato2003 through its 5 virtual inputs, doman2009
    # through X, Z, L, M, N (Y reached by tilting the lift)
    assert m["controllability_rank"] == 12 and m["uncontrollable_directions"] == [] and m["held_states"] == []
    assert hover.PREDICTED == HOVER_ORDERS
    for n in m["nominal"]:
        assert all(r["converged"] for r in n["runs"]), n["runs"]
        assert sorted(n["orders"]) == sorted(HOVER_ORDERS)
        wrong = {k: v for k, v in n["orders"].items() if abs(v["fitted_order"] - HOVER_ORDERS[k]) > 0.2
                 or v["predicted_order"] != HOVER_ORDERS[k]}
        assert not wrong, wrong
    assert m["batch"]["converged"] == 3


def test_doman2009_wings_change_their_inputs_at_their_own_wingbeat_starts():
    """A lateral perturbation makes the wings' frequencies differ: each wing's inputs then change only at
    its own starts, t0_W + k 2 pi / omega_W, which the two wings reach at different times."""
    from flapsym.simulator import hover

    c = craft("doman2009", load(DEFAULT_VEHICLES["doman2009"]))
    changes = {0: [], 1: []}
    from flapsym.simulator import flights

    original = flights._command

    def spy(craft_, d, u, e_hat, z, starting):
        out, limited = original(craft_, d, u, e_hat, z, starting)
        for w in (0, 1):
            if w not in starting:  # the other wing's (omega_W, delta_W) are kept mid-wingbeat
                assert np.array_equal(out[list(craft_.wings[w])], np.asarray(u)[list(craft_.wings[w])])
        for w in starting:
            changes[w].append(out[list(craft_.wings[w])].copy())
        return out, limited

    e0 = np.zeros(12)
    e0[11] = 2.0  # a rate about z_B: the allocation answers with differential frequency
    flights._command = spy
    try:
        flight = flights.Flight(c, hover.design(c), e0, 10)
        flights.fly_all([flight])
    finally:
        flights._command = original
    t, e, est, starts = flight.record()
    assert flight.failure is None and len(starts) > 10  # more starts than wingbeats: the wings are apart
    assert len(changes[0]) >= 10 and len(changes[1]) >= 10
    assert not np.allclose(flight.origins[0], flight.origins[1], rtol=0, atol=1e-9)


def test_hover_figures_are_the_same_in_one_process_or_two():
    """--jobs 2 flies the nominal flights in a process of its own while this one flies the batch: each
    group is flown as it is alone, so every figure is the same to the last bit."""
    from flapsym.simulator import hover

    c = craft("schenato2003", load(DEFAULT_VEHICLES["schenato2003"]))
    one, two = (hover.measure(c, wingbeats=20, factors=(1.0, 0.5), batch=2, batch_wingbeats=20, jobs=jobs)
                for jobs in (1, 2))
    assert json.dumps(one) == json.dumps(two)


def test_a_killed_worker_leaves_no_directory_behind(tmp_path, monkeypatch):
    """fly_groups makes each worker's JIT directory and removes it itself: a worker killed mid-flight
    (its exit skips atexit) is reported by name, and leaves nothing in the temporary directory."""
    import multiprocessing
    import os
    import signal
    import tempfile
    import threading
    import time

    from flapsym.simulator import hover

    integrate._scratch()  # this process's own directory, removed at its exit: made before, elsewhere
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where fly_groups makes the worker's
    monkeypatch.setenv("TMPDIR", str(tmp_path))  # and where a worker would make its own
    c = craft("schenato2003", load(DEFAULT_VEHICLES["schenato2003"]))
    failure = []

    def measure():
        try:
            hover.measure(c, wingbeats=400, factors=(1.0, 0.5), batch=2, batch_wingbeats=400, jobs=2)
        except RuntimeError as exc:
            failure.append(str(exc))

    flying = threading.Thread(target=measure)
    flying.start()
    deadline, seen = time.monotonic() + 120, None
    while time.monotonic() < deadline:
        workers = multiprocessing.active_children()
        if workers and seen is None:
            seen = time.monotonic()
        made = [p for p in tmp_path.glob("flapsym-flight-*") if any(p.iterdir())]
        # the worker has started compiling into its directory (or, with no C compiler, flies uncompiled)
        if workers and (made or time.monotonic() - seen > 10):
            os.kill(workers[0].pid, signal.SIGKILL)
            break
        time.sleep(0.05)
    else:
        pytest.fail("no worker started in 120 s")
    flying.join(timeout=300)
    assert not flying.is_alive()
    assert failure and "stopped (exit code -9)" in failure[0], failure
    assert not list(tmp_path.glob("flapsym-flight-*"))
