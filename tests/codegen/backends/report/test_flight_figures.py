"""The report's flight figures: drawn from the simulator's runs on the generated functions, referenced by
the report's flight section, the same bytes as the committed ones, and unchanged by last-bit noise in
the integrated data (another machine's integrator)."""
from __future__ import annotations

import copy
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from flapsym.cli import main as cli
from flapsym.runtime import locations
from flapsym.runtime import figure_style, models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator import open_loop
from flapsym.simulator import plots as simulator_plots
from flapsym.simulator.craft import craft
from flapsym.codegen.backends.report import document, figures, flight_figures
from flapsym.derivation.catalogue import Catalogue

ROOT = Path(__file__).resolve().parents[4]
COMMITTED = ROOT / "generated" / "report"
FUNCTIONS = locations.generated_data() / "casadi"
PAPER = "schenato2003"  # the quicker of the two to fly; regenerate --check covers both


@pytest.fixture(scope="module")
def flown():
    """schenato2003's flights of the report, flown once: (craft, open-loop measurement, hover traces)."""
    return flight_figures.fly(PAPER, None, FUNCTIONS)


@pytest.fixture(scope="module")
def drawn(flown, tmp_path_factory):
    """The section and the directory its figures were drawn into."""
    out = tmp_path_factory.mktemp("report")
    vehicle = flight_figures._vehicle(PAPER, None)
    return flight_figures.flight_section(PAPER, out, vehicle, *flown), out


def _pdfs(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((out / "figures").glob(f"{PAPER}-flight-*.pdf"))}


def test_the_four_figures_are_drawn_without_a_stamp(drawn):
    section, out = drawn
    made = _pdfs(out)
    assert sorted(made) == sorted(f"{PAPER}-flight-{n}.pdf" for n in flight_figures.FIGURES)
    assert [f.path for f in section.figures] == [f"figures/{PAPER}-flight-{n}.pdf" for n in flight_figures.FIGURES]
    for name, data in made.items():
        assert data.startswith(b"%PDF") and 5_000 < len(data) < 200_000, (name, len(data))
        for stamp in (b"CreationDate", b"Producer", b"Creator", b"ModDate"):
            assert stamp not in data, (name, stamp)


def test_the_figures_are_the_committed_ones_byte_for_byte(drawn):
    """Drawn in this process from a fresh flight against what `flapsym regenerate` committed (another
    process, another run of the integrators; on another machine, other last bits)."""
    _, out = drawn
    for name, data in _pdfs(out).items():
        committed = COMMITTED / "figures" / name
        assert committed.exists(), f"{name} is not in generated/: run `flapsym regenerate`"
        assert committed.read_bytes() == data, f"{name} differs from generated/'s: run `flapsym regenerate`"


def _nudged(flown, relative: float):
    """The flights' every float (samples, times, measures, residuals) times 1 + relative * (+-1, in a
    fixed pattern): what another machine's last bits would make of them."""
    c, m, traces = flown
    rng = np.random.default_rng(7)

    def nudge(a):
        a = np.asarray(a, float)
        return a * (1 + relative * rng.choice([-1.0, 1.0], size=a.shape))

    m = copy.deepcopy(m)
    m["runs"] = [replace(r, times=nudge(r.times), states=nudge(r.states), averaged=nudge(r.averaged),
                         transformed=nudge(r.transformed)) for r in m["runs"]]
    m["periods_s"] = list(nudge(m["periods_s"]))
    for v in m["measures"].values():
        v["values"] = list(nudge(v["values"]))
        v["fitted_order"] = float(nudge(v["fitted_order"]))
    traces = [replace(t, period=float(nudge(t.period)), times=nudge(t.times), errors=nudge(t.errors),
                      residual={k: float(nudge(x)) for k, x in t.residual.items()}) for t in traces]
    return c, m, traces


def test_last_bit_noise_leaves_the_pdf_bytes_unchanged(flown, drawn, tmp_path):
    _, out = drawn
    c, m, traces = _nudged(flown, 1e-12)
    flight_figures.draw(PAPER, tmp_path, c, m, traces)
    assert _pdfs(tmp_path) == _pdfs(out)


def test_a_visible_change_changes_the_figures_but_not_the_text(flown, drawn, tmp_path):
    """The comparison above can fail: a change of 1e-3 (far above the plotting grid) shows in every
    figure. The scenario and captions stay: they say what is flown, never what was measured."""
    section, out = drawn
    c, m, traces = _nudged(flown, 1e-3)
    other = flight_figures.flight_section(PAPER, tmp_path, flight_figures._vehicle(PAPER, None), c, m, traces)
    before, after = _pdfs(out), _pdfs(tmp_path)
    assert before.keys() == after.keys() and all(before[k] != after[k] for k in before)
    assert other == section


def test_the_report_has_a_flight_section_that_sets_each_figure(drawn):
    section, _ = drawn
    tex = document.render({PAPER: Catalogue(PAPER)}, {}, [section])
    part = tex.split(r"\section{Flight: the averaged model against the flapping vehicle}")
    assert len(part) == 2, "one flight section"
    flight = part[1]
    assert r"\subsection{\texttt{schenato2003}}" in flight
    for f in section.figures:
        assert r"\includegraphics[width=\linewidth]{%s}" % f.path in flight
        assert r"\caption{%s}" % f.caption in flight
    assert "Flight:" not in document.render({PAPER: Catalogue(PAPER)}, {})  # no flights, no section


def test_the_section_text_carries_no_long_number(drawn):
    """No number with more than four significant digits (a fitted slope, a residual, a timing would)."""
    section, _ = drawn
    text = section.scenario + " ".join(f.caption for f in section.figures)
    long = re.search(r"\d\.?\d{4,}", text)
    assert long is None, long.group(0)
    assert r"T = 7.69$\,ms" in text  # the nominal period of the hover trim, to three digits


def test_no_flight_part_without_the_flight_functions(tmp_path):
    assert flight_figures.section(PAPER, tmp_path, None, tmp_path / "casadi") is None
    assert not (tmp_path / "figures").exists()


def test_the_report_emitter_runs_after_the_casadi_functions_are_written():
    """Whatever order the backends were imported in (this session imported the report first)."""
    from flapsym.codegen.pipeline import emitters, load_backends

    load_backends()
    names = [e.name for e in emitters()]
    assert names[-1] == "report" and names.index("casadi") < names.index("report")


def test_the_plotting_grid_is_exact_and_absorbs_last_bits():
    values = np.array([1.2345678901234e-3, -7.5e-4, 3.1e-19, -2.0e-19])
    for grid in (lambda v: figure_style.on_panel_grid([v])[0], figure_style.on_log_grid):
        once = grid(values)
        assert np.array_equal(grid(values * (1 + 1e-12)), once) and np.array_equal(grid(once), once)
        assert once[2] == 0.0 and once[3] == 0.0 and not np.signbit(once[3])  # round-off: an exact +0
        assert abs(once[0] - values[0]) <= 2**-15 * abs(values[0])
    # one grid for a panel: a line of round-off beside a line of size is zero, not its noise
    small, big = figure_style.on_panel_grid([np.array([1e-17, -3e-18]), np.array([2.0, -1.0])])
    assert np.array_equal(small, [0.0, 0.0]) and np.array_equal(big, [2.0, -1.0])
    # the hover grid on log axes: each value to 11 bits, none finer than 2^-14 of the largest
    hover = figure_style.on_log_grid(np.array([1.0, 0.3, 1e-6]), figure_style.FEEDBACK_BITS, figure_style.FEEDBACK_FLOOR_BITS)
    assert hover[0] == 1.0 and hover[2] == 0.0  # 1e-6: below the floor's step, 2^-13
    assert hover[1] == np.round(0.3 * 2**12) / 2**12 != 0.3  # 0.3 = 0.6 x 2^-1: its own step, 2^(-1-11)


def test_simulate_plots_writes_the_same_drawings_as_png(tmp_path, capsys):
    plots = tmp_path / "plots"
    assert cli.main(["simulate", "--paper", PAPER, "--scenario", "open-loop", "--wingbeats", "2",
                     "--plots", str(plots), "--quiet"]) == 0
    assert cli.main(["simulate", "--paper", PAPER, "--scenario", "hover", "--wingbeats", "3", "--batch", "1",
                     "--plots", str(plots), "--quiet"]) == 0
    made = sorted(p.name for p in plots.iterdir())
    stem = f"{PAPER}-{models.model(PAPER).default_vehicle.stem}"
    assert made == sorted(f"{stem}-{n}.png" for n in flight_figures.FIGURES)
    # the same flights flown here, drawn by the drawing the report's PDFs are (plots.draw) and titled as
    # --plots titles it: each PNG decoded is that drawing pixel for pixel; of flights 1e-3 off, not one is
    c = craft(PAPER, load(models.model(PAPER).default_vehicle))
    here = (c, open_loop.measure(c, wingbeats=2), simulator_plots.hover_traces(c, 3))
    for flights, same in ((here, True), (_nudged(here, 1e-3), False)):
        with figure_style.style():
            for name in flight_figures.FIGURES:
                drawn = tmp_path / f"drawn-{name}.png"
                simulator_plots.save_png(simulator_plots.draw(name, *flights), drawn, c,
                                         models.model(PAPER).default_vehicle.stem, name)
                written, rendered = _pixels(plots / f"{stem}-{name}.png"), _pixels(drawn)
                assert written.shape == rendered.shape and written.shape[0] > 300, (name, written.shape)
                assert np.array_equal(written, rendered) == same, (name, same)


def _pixels(png) -> np.ndarray:
    """A PNG (a path or a file) decoded: its RGBA pixels."""
    from matplotlib import image

    if hasattr(png, "seek"):
        png.seek(0)
    return image.imread(png, format="png")
