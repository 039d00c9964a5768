"""The stability backend's catalogue entries: the committed catalogues and report carry them after each
model's own, with verdicts only; a check that fails (a loop that no longer hovers, sensitivities that
disagree) fails the entry and stops the emitter; the fitted-order table says where the predicted order
holds."""
from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from flapsym.codegen import pipeline
from flapsym.codegen.backends import stability
from flapsym.codegen.backends.stability.entries import entries_of
from flapsym.runtime import locations, models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator.craft import craft
from flapsym.simulator.stability import analyse

ROOT = Path(__file__).resolve().parents[4]
CATALOGUE = ROOT / "generated" / "catalogue"
FUNCTIONS = locations.generated_data() / "casadi"
HOVERING = [p for p in models.flying() if models.model(p).flight.hovers]
ONE_CLOCK = next(p for p in HOVERING if len(models.model(p).flight.wings) == 1)
IDS = ["floquet_orbit", "floquet_multipliers", "floquet_frontier"]


@pytest.fixture(scope="module")
def result():
    c = craft(ONE_CLOCK, load(models.model(ONE_CLOCK).default_vehicle), FUNCTIONS)
    return analyse(c, largest_factor=stability.LARGEST_FACTOR, timed=False)


def test_the_committed_catalogues_end_with_the_floquet_entries_without_measured_figures():
    for paper in HOVERING:
        entries = json.loads((CATALOGUE / f"{paper}.json").read_text())["equations"]
        assert [e["id"] for e in entries[-3:]] == IDS
        for e in entries[-3:]:
            assert not e["failed"] and e["checks"]
            assert all(set(c) == {"name", "passed", "detail"} for c in e["checks"])  # no "measured"


def test_the_entries_pass_at_the_vehicle_and_the_order_table_says_where_the_prediction_holds(result):
    entries = entries_of(result, 1)
    assert [e.id for e in entries] == IDS and not any(e.failed for e in entries)
    (table,) = entries[1].tables
    # the single clock's fastest modes are pre-asymptotic at T (3.05 over T..T/4), asymptotic below (2.03)
    assert [row[0] for row in table.rows] == ["all", "all"]
    assert [row[2:] for row in table.rows] == [["2", "no"], ["2", "yes"]]
    assert len(entries[2].checks) == 1 and entries[2].checks[0].passed  # the confirming flights


def test_the_committed_order_tables_hold_the_derived_orders_below_T_16():
    """Each committed fitted-order table says 'yes' over T/16..T/64 for every kind of mode (two clocks: all,
    those keeping the clocks together, those moving them apart, with their predicted orders 1, 2, 1)."""
    for paper in HOVERING:
        (entry,) = [e for e in json.loads((CATALOGUE / f"{paper}.json").read_text())["equations"]
                    if e["id"] == "floquet_multipliers"]
        (table,) = entry["tables"]
        rows = [r for r in table["rows"] if r[1] == "T/16, T/32, T/64"]
        two = len(models.model(paper).flight.wings) == 2
        assert [r[2] for r in rows] == (["1", "2", "1"] if two else ["2"]) and all(r[3] == "yes" for r in rows)


def test_a_loop_that_no_longer_hovers_or_disagreeing_sensitivities_fail_their_entries(result):
    unstable = copy.deepcopy(result)
    unstable["growth_per_wingbeat"] = 1.02
    assert entries_of(unstable, 1)[1].failed and not entries_of(unstable, 1)[0].failed
    disagreeing = copy.deepcopy(result)
    disagreeing["jacobian_cost"]["largest_difference"] = 2e-6
    assert entries_of(disagreeing, 1)[0].failed
    assert not entries_of(disagreeing, 2)[0].failed  # two clocks: the map is C^1 only, bound 1e-3
    same_side = copy.deepcopy(result)
    for f in same_side["confirming_flights"]:
        f["converges"] = True
    assert entries_of(same_side, 1)[2].failed


def test_a_failed_check_stops_the_emitter(result, monkeypatch, tmp_path):
    import flapsym.simulator.stability as simulator_stability

    unstable = copy.deepcopy(result)
    unstable["growth_per_wingbeat"] = 1.02
    monkeypatch.setattr(simulator_stability, "analyse", lambda *a, **k: unstable)
    ctx = pipeline.Context(catalogues={ONE_CLOCK: None}, vehicles={})
    with pytest.raises(pipeline.VerificationFailed, match="floquet_multipliers"):
        stability.emit(tmp_path, ctx, FUNCTIONS)
    assert not any(tmp_path.iterdir())  # it writes nothing of its own
