"""The LaTeX report: it builds to a PDF with nothing undefined or off the page, holds every catalogue id
and erratum, survives catalogue text that would break LaTeX, and its figures repeat byte for byte."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from flapsym.cli import main as cli
from flapsym.codegen.pipeline import Context
from flapsym.runtime import figure_style
from flapsym.codegen.backends.report import emit, equations, figures, schenato2003_figures, text, typeset
from flapsym.codegen.backends.report import doman2009_figures as doman_figs
from flapsym.derivation.catalogue import Catalogue, Check, Entry, Quadrature, Table
from flapsym.derivation.doman2009 import symbols as s
from conftest import require_tool

ROOT = Path(__file__).resolve().parents[4]
TEX_PACKAGES = typeset.DEBIAN_PACKAGES


def _require_tex() -> None:
    require_tool("latexmk", TEX_PACKAGES)
    require_tool("pdflatex", TEX_PACKAGES)


def _pdftotext(pdf: Path) -> str:
    require_tool("pdftotext", "poppler-utils")
    return subprocess.run(["pdftotext", str(pdf), "-"], check=True, capture_output=True, text=True).stdout


# ------------------------------------------------------------------------------- the report of the papers

@pytest.fixture(scope="session")
def rendered(catalogues, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("generated")
    emit(out, Context(catalogues=catalogues), casadi=out / "casadi", stability={}, hover_in_loop={})  # no functions: no flights
    return out / "report"


@pytest.fixture(scope="session")
def made(derived, tmp_path_factory) -> Path:
    """The README's `make report` command, `flapsym report --pdf`, run as written from the root of a copy of
    the project (whose flapsym it imports), on the session's cache (the derivation and the stability
    analysis `derived` stored): it rewrites the copy's generated/report and builds build/report there."""
    from flapsym.runtime import locations
    from project_copy import copy_project

    _require_tex()
    project = copy_project(tmp_path_factory.mktemp("report") / "project")
    env = dict(os.environ, PYTHONPATH=str(project), FLAPSYM_CACHE=str(locations.cache_root()))
    done = subprocess.run([sys.executable, "-m", "flapsym", "report", "--pdf"], cwd=project, env=env,
                          capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr[-3000:]
    return project


@pytest.fixture(scope="session")
def built(made) -> tuple[Path, str]:
    """The PDF `make report` builds (README: build/report/flapsym-derivations.pdf) and its log."""
    pdf = made / "build" / "report" / "flapsym-derivations.pdf"
    return pdf, pdf.with_suffix(".log").read_text(errors="replace")


def test_make_reports_command_rewrites_the_committed_report_as_it_is(made):
    from project_copy import tree_files

    assert tree_files(made / "generated" / "report") == tree_files(ROOT / "generated" / "report")
    readme = (ROOT / "README.md").read_text()
    assert "make report                            # or: .venv/bin/flapsym report --pdf" in readme
    assert "# -> build/report/flapsym-derivations.pdf" in readme
    assert "\t$(BIN)/flapsym report --pdf\n" in (ROOT / "Makefile").read_text()  # make report's recipe


def test_report_builds_without_undefined_references(built):
    pdf, log = built
    assert pdf.stat().st_size > 10_000
    assert not re.findall(r"undefined", log, re.I), "undefined references or citations in the log"
    assert "Rerun to get" not in log  # the log is the last pass's: latexmk ran until references settled


def test_report_text_uses_no_bitmap_font(built):
    """Only Type 1 Computer Modern: a glyph outside OT1 (TS1, T1) would pull in a bitmap font that
    TeX must first generate with METAFONT."""
    pdf, _ = built
    read = pdf.with_suffix(".fls").read_text(errors="replace")
    assert re.findall(r"^INPUT .*\.\d+pk$", read, re.M) == []


def test_nothing_runs_off_the_page(built):
    _, log = built
    widths = [float(w) for w in re.findall(r"^Overfull \\[hv]box \((\d+(?:\.\d+)?)pt too", log, re.M)]
    assert [w for w in widths if w > 20.0] == [], "overfull boxes wider than 20 pt"


def test_pdf_text_has_every_catalogue_id_and_every_erratum(built, catalogues):
    pdf, _ = built
    words = _pdftotext(pdf)
    # the errata table: after the heading (the second "Errata", the first is in the contents), before
    # the first paper's sections
    errata_section = words.split("Errata", 2)[2].split("Conventions", 1)[0]
    errata = [e.id for cat in catalogues.values() for e in cat.errata]
    assert errata  # doman2009 alone has two (eq9, eq68): the check below is never vacuous
    assert [i for i in errata if i not in errata_section] == [], "errata missing from the errata table"
    for paper, cat in catalogues.items():
        assert paper in words
        missing = [e.id for e in cat.entries if e.id not in words]
        assert missing == [], f"{paper}: ids missing from the PDF"


def test_report_sets_every_printed_and_derived_form(rendered, catalogues):
    tex = (rendered / "flapsym-derivations.tex").read_text()
    entries = sum(len(c.entries) for c in catalogues.values())
    forms = sum((e.printed is not None) + (e.derived is not None) for c in catalogues.values() for e in c.entries)
    assert tex.count(r"\subsubsection*{") == entries
    assert tex.count(r"\textbf{Printed.}") + tex.count(r"\textbf{Derived.}") == forms
    for paper, cat in catalogues.items():
        for convention in cat.conventions:
            assert text.escape(convention) in tex


def test_report_sets_every_entry_table(rendered, catalogues):
    """Each entry's tables (schenato2003's operating points, for one) as longtables with every cell."""
    tex = (rendered / "flapsym-derivations.tex").read_text()
    tables = [t for c in catalogues.values() for e in c.entries for t in e.tables]
    assert tables
    for t in tables:
        assert tex.count("{\\normalsize\\textbf{%s}} \\\\\n\\toprule" % text.escape(t.caption)) == 1
        for row in t.rows:
            assert " & ".join(text.escape(c) for c in row) + " \\\\" in tex


def test_figures_repeat_byte_for_byte_across_processes(rendered, catalogues, tmp_path):
    """The session's figures against the same figures drawn in a fresh interpreter with another hash seed."""
    made = sorted(p.name for p in (rendered / "figures").glob("*.pdf"))
    assert {"doman2009-stroke.pdf", "doman2009-wrench.pdf"} <= set(made)
    if "schenato2003" in catalogues:
        assert "schenato2003-mean-wrench.pdf" in made
    script = ("import sys; from pathlib import Path; from flapsym.codegen.backends.report.figures import figures_for; "
              "[figures_for(p, Path(sys.argv[1])) for p in sys.argv[2:]]")
    env = dict(os.environ, PYTHONHASHSEED="12345")
    subprocess.run([sys.executable, "-c", script, str(tmp_path), *sorted(catalogues)], cwd=ROOT, env=env,
                   check=True)
    for name in made:
        data = (rendered / "figures" / name).read_bytes()
        assert (tmp_path / "figures" / name).read_bytes() == data, name
        for stamp in (b"CreationDate", b"Producer", b"Creator", b"Matplotlib", b"ModDate"):
            assert stamp not in data, (name, stamp)


# ------------------------------------------------------------------------------- catalogue text that breaks LaTeX

AWKWARD_ID = "eq_{1}%&#~^\\$"
AWKWARD_TITLE = "x_cp {braces} 100% & more # ~ ^ \\ $ <a|b> --"


def _awkward_catalogue() -> Catalogue:
    x = sp.Symbol("x_cp")
    cat = Catalogue("odd_paper{%&}", conventions=["R_A^B {frames} & 50% of ~all~"])
    cat.add(Entry(id=AWKWARD_ID, title=AWKWARD_TITLE, verdict="erratum", printed=x**2 + 1, derived=x**2,
                  symbolic_match=False,
                  counterexample={"at": {"x_cp": 0.5, "odd{name}%": 2.0}, "printed": [1.25], "derived": [0.25]},
                  quadrature=Quadrature(points=50, max_rel_error=1.5e-16),
                  checks=[Check("a_b {c} & d%", True, "detail #1 ~ ^ \\")],
                  note="note_with_underscores {and} 10% & more",
                  tables=[Table("cells_{x} & 5%", ["f_x/f_z", "a long heading # of many words"],
                                [["0.03575", "omega_0 > 2 pi 150, d < 0.5 " * 4], ["-1e-3", "~^\\ $ <a|b>"]])]))
    cat.add(Entry(id="plain_text_form", title="A printed form given as text", verdict="unreadable",
                  printed="garbled_text {x} & 5%", derived=sp.Integer(0)))
    return cat


def test_latex_breaking_catalogue_text_is_escaped_and_compiles(tmp_path):
    cat = _awkward_catalogue()
    emit(tmp_path / "generated", Context(catalogues={cat.paper: cat}), casadi=tmp_path / "generated" / "casadi",
         stability={}, hover_in_loop={})
    source = tmp_path / "generated" / "report"
    tex = (source / "flapsym-derivations.tex").read_text()
    assert "100\\% \\& more" in tex and "{braces}" not in tex
    assert "cells\\_\\allowbreak{}\\{x\\} \\& 5\\%" in tex and tex.count("\\begin{longtable}") == 3
    assert not (source / "figures").exists()  # a paper without a figure module draws none
    _require_tex()
    pdf = typeset.build_pdf(source, tmp_path / "build")
    log = pdf.with_suffix(".log").read_text(errors="replace")
    assert not re.findall(r"undefined", log, re.I)
    assert typeset.overfull_boxes(log) == []
    assert not re.findall(r"^INPUT .*\.\d+pk$", pdf.with_suffix(".fls").read_text(), re.M)  # no bitmap font
    words = _pdftotext(pdf)
    assert AWKWARD_ID in words  # typewriter: every character back as typed
    assert "plain_text_form" in words
    assert "100% & more" in words
    assert "{braces}" in words
    assert "a long heading # of many words" in words.replace("\n", " ")


def test_escape_leaves_no_tex_special_unescaped():
    bare = text.escape(AWKWARD_TITLE)
    for known in (r"\\ensuremath\{(?:[<>|]|\\\$)\}", r"\\[A-Za-z^~]+\{\}", r"\\[A-Za-z]+", r"\\[{}%#&$_]",
                  r"\{\}"):
        bare = re.sub(known, "", bare)
    assert [ch for ch in "\\{}%#&$_^~<>|" if ch in bare] == []
    assert "--" not in text.escape("a -- b")  # no en dash ligature from a double hyphen
    tt = re.sub(r"\{\\char\d+\}", "", text.typewriter(AWKWARD_ID))
    assert [ch for ch in "\\{}%#&$_^~" if ch in tt] == []


def test_numbers_are_set_for_math_mode():
    assert text.number(1.5e-16) == r"1.5 \times 10^{-16}"
    assert text.number(1e-10) == r"10^{-10}"
    assert text.number(0.0123) == "0.0123"
    assert text.number(float("inf")) == r"\infty"


# ------------------------------------------------------------------------------- breaking long forms

def test_long_sum_is_broken_into_lines_that_fit():
    xs = sp.symbols("x0:40", real=True)
    expr = sum((i + 1) * sp.sin(x) * sp.cos(xs[(i + 1) % 40]) for i, x in enumerate(xs))
    lines = equations.break_lines(expr)
    assert len(lines) > 3
    budget = equations.LINE_BUDGET
    assert all(equations.width(ln) <= budget for ln in lines)
    joined = " ".join(lines)
    for term in expr.args:  # every term is set once, none lost at a break
        assert equations.latex(term).lstrip("- ") in joined


def test_product_with_long_sum_breaks_inside_the_bracket():
    xs = sp.symbols("y0:30", real=True)
    expr = sp.pi / (2 * xs[0]) * sp.Add(*[x**2 * sp.cos(x) for x in xs])
    lines = equations.break_lines(expr)
    assert len(lines) > 1
    assert lines[0].startswith(r"\frac{\pi}{2 y_{0}}")
    assert r"\biggl(" in lines[0] or r"\bigl(" in lines[0]
    assert lines[-1].rstrip().endswith("r)")


def test_wide_matrix_is_listed_entry_by_entry():
    xs = sp.symbols("z0:36", real=True)
    mat = sp.Matrix(6, 6, [sp.Add(*[sp.sin(x) * xs[(k + j) % 36] for j, x in enumerate(xs[:6])]) if k % 7 else 0
                           for k in range(36)])
    form = equations.typeset(mat)
    nonzero = sum(1 for v in mat if v != 0)
    assert len(form.displays) == nonzero
    assert "entries not listed are zero" in form.remark
    assert form.displays[0].lines[0].startswith(r"\bigl[\,\cdot\,\bigr]_{1,2} =")


def test_small_matrix_is_set_whole():
    a, b = sp.symbols("a b")
    form = equations.typeset(sp.Matrix([[a, b], [b, a]]))
    assert len(form.displays) == 1 and r"\begin{matrix}" in form.displays[0].lines[0]


# ------------------------------------------------------------------------------- figures

def test_wing_wrench_averages_match_the_closed_form():
    """The plotted cycle average is Eq 29's closed form; the mean of the plotted instantaneous curve
    must agree with it. Rectangle rule on a periodic curve with kinks at the reversals: error ~1e-6 of
    the peak at 1200 samples, so 1e-5 of the peak."""
    v = doman_figs.ROBOFLY_CLASS
    p, omega0 = v.params(), v.hover_frequency()
    for delta in (0.0, v.split_ratio * omega0):
        _, wrench, mean = doman_figs.wrench_series(omega0, delta, p)
        sampled = wrench[:, :-1].mean(axis=1)  # the last sample repeats the first
        peak = np.abs(wrench).max(axis=1)
        assert np.all(np.abs(sampled - mean) <= 1e-5 * peak)
    _, _, hover = doman_figs.wrench_series(omega0, 0.0, p)
    assert 2 * hover[0] == pytest.approx(v.mass * v.g, rel=1e-12)  # two wings lift the weight at omega_0


def test_vehicle_geometry_follows_the_published_figures():
    v = doman_figs.ROBOFLY_CLASS
    assert v.chord == pytest.approx(2 * 55e-6 / 15e-3)
    p = v.params()
    assert p[s.x_cp] < 0 < p[s.y_cp] < v.wing_length  # chord behind the spar; centre of pressure on the span


def test_figure_bytes_repeat_and_carry_no_stamp(tmp_path):
    with figure_style.style():
        for name in ("a.pdf", "b.pdf"):
            fig = figure_style.new_figure(3, 2)
            fig.subplots().plot([0, 1, 2], [0, 1, 4], label=r"$\omega_0$")
            figure_style.save_pdf(fig, tmp_path / name)
    assert (tmp_path / "a.pdf").read_bytes() == (tmp_path / "b.pdf").read_bytes()


def test_schenato_maps_drawn_from_the_model_interface(tmp_path, monkeypatch):
    """The maps code against the interface of schenato2003.model.pwm_mean_wrench, with a stand-in
    returning a known smooth wrench whose f_x and tau_y change sign at the nominal point."""
    def pwm_mean_wrench(frequency_hz, duty, params=None, harmonics=None):
        df, dd = frequency_hz - 150.0, duty - 0.5
        return 1e-3 * (1 - df**2 / 1e4 - dd**2), 1e-5 * (dd - df / 100), 1e-8 * (dd + df / 100)

    monkeypatch.setattr(schenato2003_figures, "model", SimpleNamespace(pwm_mean_wrench=pwm_mean_wrench))
    made = figures.figures_for("schenato2003", tmp_path)
    assert [f.path for f in made] == ["figures/schenato2003-mean-wrench.pdf"]
    first = (tmp_path / made[0].path).read_bytes()
    figures.figures_for("schenato2003", tmp_path)
    assert (tmp_path / made[0].path).read_bytes() == first
    maps = schenato2003_figures.mean_wrench_maps(pwm_mean_wrench)
    assert maps.shape == (3, schenato2003_figures.DUTIES.size, schenato2003_figures.FREQUENCIES_HZ.size)
    assert maps[1].min() < 0 < maps[1].max()


def test_no_figures_for_a_model_without_report_extras(tmp_path, monkeypatch):
    """A model whose description names no report extras (a model of one's own) gets no figures, and
    nothing is written."""
    monkeypatch.setattr(figures, "model", lambda name: SimpleNamespace(backend=lambda backend: None))
    assert figures.figures_for("schenato2003", tmp_path) == []
    assert not list(tmp_path.iterdir())


# ------------------------------------------------------------------------------- command line

def test_report_pdf_without_tex_names_the_debian_packages(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path))  # no latexmk, no pdflatex
    assert cli.main(["report", "--pdf"]) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "texlive-latex-base" in err and "texlive-latex-recommended" in err and "latexmk" in err
    assert "Traceback" not in err


def test_report_emitter_is_registered():
    from flapsym.codegen.pipeline import EMITTERS, load_backends

    load_backends()
    assert "report" in EMITTERS


def test_relation_breaks_on_either_side():
    xs = sp.symbols("w0:30", real=True)
    lines = equations.break_lines(sp.Eq(sp.Symbol("F"), sp.Add(*[x**2 * sp.sin(x) for x in xs])))
    assert len(lines) > 1 and lines[0].startswith("F = ")
    assert all(equations.width(ln) <= equations.LINE_BUDGET for ln in lines)


def _with_other_measurements(catalogues, factor: float):
    """A deep copy of the catalogues as another machine would measure them: every quadrature error and
    every measured figure changed, every verdict the same."""
    import copy

    other = copy.deepcopy(catalogues)
    for cat in other.values():
        for e in cat.entries:
            if e.quadrature is not None:
                e.quadrature.max_rel_error *= factor
            for c in e.checks:
                if c.measured:
                    c.measured = f"{factor:.3e} x {c.measured}"
    return other


_AS_MEASURED: dict[str, str] = {}  # the .tex of the catalogues as measured here, rendered once


@settings(max_examples=3, deadline=None)  # each example copies and renders both catalogues (about a minute)
@given(st.floats(min_value=0.0, max_value=1.0, exclude_min=True))
def test_committed_catalogue_and_report_hold_no_measured_figure(catalogues, factor):
    """What a machine measures (round-off, integrator error) changes nothing committed: the catalogue JSON
    and the report's .tex are the same for any measured errors within the tolerances."""
    import json

    from flapsym.codegen.backends.report import document

    other = _with_other_measurements(catalogues, factor)
    for paper in catalogues:
        assert json.dumps(other[paper].to_json()) == json.dumps(catalogues[paper].to_json())
    if "tex" not in _AS_MEASURED:
        _AS_MEASURED["tex"] = document.render(catalogues, {})
    assert document.render(other, {}) == _AS_MEASURED["tex"]


def test_verify_json_carries_the_measured_errors(catalogues):
    doc = catalogues["doman2009"].to_json(measured=True)
    quads = [e["quadrature"] for e in doc["equations"] if e["quadrature"]]
    assert quads and all(0.0 <= q["max_rel_error"] <= q["tolerance"] for q in quads)
    committed = catalogues["doman2009"].to_json()
    assert all("max_rel_error" not in e["quadrature"] for e in committed["equations"] if e["quadrature"])


def test_plotted_data_lie_on_a_machine_independent_grid():
    """A last-bit difference (one ulp, as another libm gives) lands on the same grid point, and the
    symmetric zeros at round-off level become exact zeros."""
    values = np.array([1.2345678901234e-3, -7.5e-4, 3.1e-19])
    nudged = values * (1 + 2.2e-16)
    assert np.array_equal(figure_style.on_grid(values), figure_style.on_grid(nudged))
    assert figure_style.on_grid(values)[2] == 0.0
    assert abs(figure_style.on_grid(values)[0] - values[0]) <= 1e-9


def test_report_lists_every_declared_function(rendered):
    """The report's table of exported functions reads the same declaration as the C and CasADi backends."""
    from flapsym.derivation import papers

    tex = (rendered / "flapsym-derivations.tex").read_text()
    for paper in papers.names():
        section = tex.split(r"\subsection{Exported functions}")[1 + sorted(papers.names()).index(paper)]
        # a name may break after an underscore: the break points do not count
        section = section.split(r"\end{longtable}")[0].replace(r"{\char95}\allowbreak{}", r"{\char95}")
        for f in papers.exports(paper).functions:
            assert text.typewriter(f.name) in section and text.escape(f.summary) in section, (paper, f.name)
