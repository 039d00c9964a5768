"""`flapsym stability`: its output, and bad input refused with a clear message and exit status 1 or 2,
never a traceback, nothing written."""
from __future__ import annotations

import json

import numpy as np
import pytest

from flapsym.cli import main as cli
from flapsym.runtime import models
from flapsym.simulator import floquet, hover

PAPER = next(p for p in models.flying() if models.model(p).flight.hovers and len(models.model(p).flight.wings) == 1)
OTHER = next(p for p in models.flying() if p != PAPER)


def test_stability_writes_json_and_plots(tmp_path, capsys):
    out, plots = tmp_path / "s.json", tmp_path / "plots"
    assert cli.main(["stability", "--paper", PAPER, "--no-flights", "--json", str(out), "--plots", str(plots)]) == 0
    r = json.loads(out.read_text())
    assert r["growth_per_wingbeat"] < 1.0
    assert r["frontier"]["fixed"]["frontier"]["factor"] > 1.0
    assert abs(r["against_averaging"]["fitted_order"]["asymptotic"] - floquet.PREDICTED_ORDER) < 0.2
    assert len(r["orbit"]["state"]) == len(r["map"]["state"])
    stem = models.model(PAPER).default_vehicle.stem
    assert sorted(p.name for p in plots.iterdir()) == [f"{PAPER}-{stem}-multipliers.png", f"{PAPER}-{stem}-radius.png"]
    text = capsys.readouterr().out
    assert "the radius reaches 1 at" in text and "central differences" in text


def _refused(tmp_path, capsys, argv, code, words):
    out = tmp_path / "s.json"
    assert cli.main(["stability", *argv, "--json", str(out), "--plots", str(tmp_path / "plots")]) == code
    err = capsys.readouterr().err
    assert "Traceback" not in err and all(w in err for w in words), err
    assert not out.exists() and not (tmp_path / "plots").exists()


def test_bad_input_is_refused(tmp_path, capsys):
    other = str(models.model(OTHER).default_vehicle)
    _refused(tmp_path, capsys, ["--paper", PAPER, "--vehicle", other], 2, ["--paper"])
    _refused(tmp_path, capsys, ["--paper", PAPER, "--vehicle", str(tmp_path / "none.toml")], 2, ["none.toml"])
    _refused(tmp_path, capsys, ["--paper", PAPER, "--period", "-1"], 2, ["--period", "> 0"])
    _refused(tmp_path, capsys, ["--paper", PAPER, "--period", "10"], 2, ["--period", "1/16 to 16"])
    _refused(tmp_path, capsys, ["--paper", PAPER, "--largest-factor", "100"], 2, ["--largest-factor", "(1, 64]"])


def test_an_averaged_hover_that_cannot_be_held(tmp_path, capsys, monkeypatch):
    real = hover.design

    def uncontrollable(c):
        d = real(c)
        d.rank, d.held = 11, ["theta_z"]
        return d

    monkeypatch.setattr("flapsym.simulator.stability.lqr", uncontrollable)
    _refused(tmp_path, capsys, ["--paper", PAPER], 2, ["not controllable", "theta_z"])


def test_no_periodic_orbit(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(floquet, "NEWTON_STEPS", 1)
    _refused(tmp_path, capsys, ["--paper", PAPER, "--no-flights"], 1, ["no periodic orbit"])


def test_the_orbit_state_names_its_entries():
    from flapsym.simulator.wingbeat_map import Layout

    lay = Layout(5, (0, 1))
    assert len(lay.names()) == lay.size and lay.names()[:3] == ["p_x", "p_y", "p_z"]
    assert np.all(np.diff([s.start for s in lay.blocks().values()]) > 0)
