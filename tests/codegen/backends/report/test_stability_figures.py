"""The report's stability figures: drawn from the stability backend's Floquet analysis on the generated functions, the same
bytes as the committed ones, unchanged by noise far above another machine's last bits (the multipliers
move by ~3e-9 when the integration's tolerance goes from 1e-10 to 1e-11; the report's grid is 2^-10 of
the largest value), and set by the report's stability section."""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from flapsym.codegen.backends.stability.entries import LARGEST_FACTOR
from flapsym.runtime import locations, models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator.craft import craft
from flapsym.simulator.stability import analyse
from flapsym.simulator.stability_plots import report_pdfs

ROOT = Path(__file__).resolve().parents[4]
COMMITTED = ROOT / "generated" / "report"
FUNCTIONS = locations.generated_data() / "casadi"
PAPER = next(p for p in models.flying() if models.model(p).flight.hovers and len(models.model(p).flight.wings) == 1)


@pytest.fixture(scope="module")
def data():
    """The analysis the stability backend makes (and the report draws), at the model's own vehicle."""
    return analyse(craft(PAPER, load(models.model(PAPER).default_vehicle), FUNCTIONS), largest_factor=LARGEST_FACTOR,
                   timed=False)


def _drawn(result, out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in report_pdfs(out, result)}


def test_the_figures_are_the_committed_ones_byte_for_byte(data, tmp_path):
    made = _drawn(data, tmp_path)
    assert sorted(made) == [f"{PAPER}-floquet-multipliers.pdf", f"{PAPER}-floquet-radius.pdf"]
    for name, pdf in made.items():
        for stamp in (b"CreationDate", b"Producer", b"ModDate"):
            assert stamp not in pdf
        assert (COMMITTED / "figures" / name).read_bytes() == pdf, f"{name} differs from generated/'s"


def _nudged(result, relative: float, seed: int = 7):
    rng = np.random.default_rng(seed)
    out = copy.deepcopy(result)

    def nudge(v):
        return v * (1 + relative * rng.choice([-1.0, 1.0]))

    for o in out["orbit"]["by_order"]:
        o["multipliers"] = [[nudge(a), nudge(b)] for a, b in o["multipliers"]]
    for r in out["against_averaging"]["runs"]:
        r["predicted"] = [[nudge(a), nudge(b)] for a, b in r["predicted"]]
    for f in out["frontier"].values():
        for p in f["curve"]:
            p["period_s"], p["radius"] = nudge(p["period_s"]), p["radius"] and nudge(p["radius"])
    return out


def test_noise_leaves_the_bytes_and_a_visible_change_does_not(data, tmp_path):
    committed = _drawn(data, tmp_path / "a")
    assert _drawn(_nudged(data, 1e-8), tmp_path / "b") == committed  # a thousand times the tolerance's effect
    changed = _drawn(_nudged(data, 1e-2), tmp_path / "c")
    assert all(changed[name] != committed[name] for name in committed)


def test_the_report_sets_both_papers_figures():
    tex = (COMMITTED / "flapsym-derivations.tex").read_text()
    assert r"\section{Where averaging holds: Floquet stability of the hover loop}" in tex
    for paper in models.flying():
        if models.model(paper).flight.hovers:
            for name in ("multipliers", "radius"):
                assert f"figures/{paper}-floquet-{name}.pdf" in tex
                assert (COMMITTED / "figures" / f"{paper}-floquet-{name}.pdf").exists()
