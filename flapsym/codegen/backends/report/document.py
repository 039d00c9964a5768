"""The report's content: every catalogue in the context turned into what the LaTeX template sets.

All escaping and typesetting happens here; the template (templates/flapsym-derivations.tex.j2)
only lays the prepared pieces out.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jinja2
import sympy as sp

from flapsym.derivation import papers
from flapsym.runtime import models
from flapsym.derivation.catalogue import QUADRATURE_TOLERANCE, Catalogue, Entry

from . import equations
from .figures import ReportFigure
from .text import escape, label, number, typewriter

TEMPLATES = Path(__file__).resolve().parent / "templates"
TEMPLATE = "flapsym-derivations.tex.j2"

VERDICT_COLOURS = {"agrees": "verdictagrees", "erratum": "verdicterratum", "unreadable": "verdictunreadable",
                   "definition": "verdictdefinition"}

VERDICT_MEANINGS = {
    "agrees": "the printed form equals the derived one, proven symbolically",
    "erratum": "the printed form differs from the derived one; a numeric counterexample is given",
    "unreadable": "the extracted text is garbled; its best reading is checked against the derivation",
    "definition": "the paper states it and flapsym adopts it, or flapsym adds it; nothing printed to compare",
}


@dataclass
class Counterexample:
    point: list[tuple[str, str]]  # (symbol in LaTeX, value in LaTeX)
    printed: str
    derived: str


@dataclass
class EntryView:
    id: str  # typewriter-safe
    key: str  # cross-reference label
    title: str
    verdict: str
    colour: str
    failed: bool
    symbolic: str
    forms: list[tuple[str, equations.Form | None, str]]  # ("Printed" | "Derived", typeset form, or text)
    has_printed: bool
    quadrature: dict | None
    checks: list[dict]
    counterexample: Counterexample | None
    note: str
    tables: list[dict] = field(default_factory=list)


@dataclass
class PaperView:
    id: str
    key: str
    citation: str
    conventions: list[str]
    counts: list[tuple[str, int]]
    figures: list[ReportFigure]
    exports: list[dict] = field(default_factory=list)
    entries: list[EntryView] = field(default_factory=list)
    errata: list[EntryView] = field(default_factory=list)


def _symbol_tex(name: str) -> str:
    """A sampled symbol's name as SymPy sets it, or in typewriter when it is not a plain identifier."""
    if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
        return equations.latex(sp.Symbol(name))
    return r"\texttt{%s}" % typewriter(name)


def _values(vals: Any) -> str:
    """Counterexample values as running text: numbers in math mode, a claim's worded value as text."""
    if isinstance(vals, str):
        return escape(vals)
    out = []
    for v in vals if isinstance(vals, (list, tuple)) else [vals]:
        if isinstance(v, str):
            out.append(escape(v))
        elif isinstance(v, (list, tuple)) and len(v) == 2:  # (real, imaginary)
            out.append(f"${number(v[0])} + {number(v[1])}\\,i$")
        else:
            out.append(f"${number(v)}$")
    return ", ".join(out)


def _point_value(v: Any) -> str:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return number(v)
    return r"\text{%s}" % escape(str(v))


def _free_names(entry: Entry) -> set[str]:
    names: set[str] = set()
    for form in (entry.printed, entry.derived):
        if isinstance(form, (sp.Basic, sp.MatrixBase)):
            names |= {str(sym) for sym in form.free_symbols}
    return names


def counterexample(entry: Entry) -> Counterexample | None:
    """The sampled point restricted to the symbols the two forms contain, and both values there."""
    ce = entry.counterexample
    if not ce:
        return None
    at = ce.get("at", {})
    used = _free_names(entry)
    shown = {k: v for k, v in at.items() if k in used} or at
    point = [(_symbol_tex(k), _point_value(v)) for k, v in sorted(shown.items())]
    return Counterexample(point, _values(ce.get("printed", [])), _values(ce.get("derived", [])))


def _form(obj: Any) -> tuple[equations.Form | None, str]:
    if obj is None:
        return None, ""
    if isinstance(obj, str):
        return None, escape(obj)
    return equations.typeset(obj), ""


def _symbolic(entry: Entry) -> str:
    if entry.symbolic_match is True:
        return "Symbolic agreement proven."
    if entry.symbolic_match is False and entry.counterexample:
        return "The forms differ (counterexample below)."
    if entry.symbolic_match is False:
        return "Symbolic agreement not proven."
    return ""


def table_view(table) -> dict:
    """An entry's table for the template: escaped cells and a column spec of ragged-right paragraph
    columns (long cells wrap, never run off the page). Columns whose longest cell fits in a fair share of
    the line get that width; the others share what is left in proportion to their need."""
    n = len(table.header)
    cols = [[table.header[j]] + [r[j] for r in table.rows] for j in range(n)]
    per_char = 0.0105  # of the line, in small type (about 4.7 pt a character against the 455 pt line)
    # a column needs its longest cell (capped) and its heading's longest word: headings wrap
    need = [per_char * max([4, min(max([len(c) for c in col[1:]] + [0]), 40)] + [len(w) for w in col[0].split()])
            for col in cols]
    budget = 0.96 - 0.012 * n  # 0.012: each column's gaps (2 x 3 pt)
    share: dict = {}
    while len(share) < n:
        rest = [j for j in range(n) if j not in share]
        fits = [j for j in rest if need[j] <= budget / len(rest)]
        if not fits:
            for j in rest:
                share[j] = budget * need[j] / sum(need[k] for k in rest)
            break
        for j in fits:
            share[j], budget = need[j], budget - need[j]
    share = [share[j] for j in range(n)]
    spec = "@{}" + "".join(r">{\raggedright\arraybackslash}p{%.3f\linewidth}" % w for w in share) + "@{}"
    return {"caption": escape(table.caption), "spec": spec, "columns": n, "header": [escape(h) for h in table.header],
            "rows": [[escape(c) for c in row] for row in table.rows]}


def entry_view(paper: str, index: int, entry: Entry) -> EntryView:
    printed, printed_text = _form(entry.printed)
    derived, derived_text = _form(entry.derived)
    quad = None
    if entry.quadrature is not None:
        q = entry.quadrature
        quad = {"points": q.points, "tolerance": number(q.tolerance), "passed": q.passed}
    return EntryView(
        id=typewriter(entry.id),
        key=label("entry", paper, index),
        title=escape(entry.title),
        verdict=escape(entry.verdict),
        colour=VERDICT_COLOURS.get(entry.verdict, "black"),
        failed=entry.failed,
        symbolic=_symbolic(entry),
        forms=[(name, form, txt) for name, form, txt in (("Printed", printed, printed_text),
                                                         ("Derived", derived, derived_text)) if form or txt],
        has_printed=bool(printed or printed_text),
        quadrature=quad,
        checks=[{"name": escape(c.name), "passed": c.passed, "detail": escape(c.detail)} for c in entry.checks],
        counterexample=counterexample(entry),
        note=escape(entry.note),
        tables=[table_view(t) for t in entry.tables],
    )


def export_rows(paper: str) -> list[dict]:
    """The functions the paper declares (derivation/<paper>/exports.py), as the C and CasADi export them
    (none for a catalogue whose model is not registered)."""
    if paper not in models.models():
        return []
    rows = []
    for f in papers.exports(paper).functions:
        rows.append({
            # a long name may break after an underscore (averaged_flight_dynamics in its narrow column)
            "name": typewriter(f.name).replace("{\\char95}", "{\\char95}\\allowbreak{}"),
            "inputs": ", ".join(r"\texttt{%s}" % typewriter(i.name + ("" if i.kind == "scalar" else f"[{len(i.quantities)}]"))
                                for i in f.inputs),
            "outputs": ", ".join(r"\texttt{%s}" % typewriter(o.name + ("" if o.kind == "scalar" else f"[{o.size}]"))
                                 for o in f.outputs),
            "summary": escape(f.summary), "equations": escape(f.equations)})
    return rows


def paper_view(paper: str, cat: Catalogue, figures: list[ReportFigure]) -> PaperView:
    counts = [(v, sum(1 for e in cat.entries if e.verdict == v)) for v in VERDICT_COLOURS]
    view = PaperView(
        id=typewriter(paper),
        key=label("paper", paper),
        citation=models.models()[paper].citation_tex if paper in models.models() else "",  # a bare catalogue: none
        conventions=[escape(c) for c in cat.conventions],
        counts=[(escape(v), n) for v, n in counts if n],
        figures=figures,
    )
    view.exports = export_rows(paper)
    view.entries = [entry_view(paper, i, e) for i, e in enumerate(cat.entries)]
    view.errata = [v for v, e in zip(view.entries, cat.entries) if e.verdict == "erratum"]
    return view


def environment() -> jinja2.Environment:
    """Jinja2 with delimiters that read as LaTeX macros and clash with none: \\BLOCK{...}, \\VAR{...},
    \\#{...} (the template itself never writes \\#)."""
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        block_start_string=r"\BLOCK{", block_end_string="}",
        variable_start_string=r"\VAR{", variable_end_string="}",
        comment_start_string=r"\#{", comment_end_string="}",
        trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True, autoescape=False,
        undefined=jinja2.StrictUndefined,
    )


def flight_view(section) -> dict:
    """A paper's part of the flight section (report.flight_figures.FlightSection) for the template."""
    return {"id": typewriter(section.paper), "key": label("flight", section.paper), "scenario": section.scenario,
            "figures": section.figures}


def render(catalogues: dict[str, Catalogue], figures: dict[str, list[ReportFigure]], flights=(), controllers=(),
           stability=(), controller_figures: dict | None = None) -> str:
    """The whole .tex of the report: papers in id order, each with its figures and entries; then the
    flight section, a part per paper in `flights` (none: no section); then the generated hover
    controllers (c.hover_controller.HoverController, by vehicle), each with its figure of
    `controller_figures` (vehicle key -> ReportFigure) if it has one."""
    from .controllers import controller_view

    papers = [paper_view(p, catalogues[p], figures.get(p, [])) for p in sorted(catalogues)]
    errata = [(paper, entry) for paper in papers for entry in paper.errata]
    return environment().get_template(TEMPLATE).render(
        papers=papers,
        errata=errata,
        flights=[flight_view(f) for f in sorted(flights, key=lambda f: f.paper)],
        controllers=[controller_view(c, (controller_figures or {}).get(c.key))
                     for c in sorted(controllers, key=lambda c: c.key)],
        stability=[{"id": typewriter(s.paper), "key": label("stability", s.paper), "figures": s.figures}
                   for s in sorted(stability, key=lambda s: s.paper)],
        verdicts=[(escape(v), VERDICT_COLOURS[v], escape(m)) for v, m in VERDICT_MEANINGS.items()],
        tolerance=number(QUADRATURE_TOLERANCE),
        paper_ids=", ".join(r"\texttt{%s}" % typewriter(p) for p in sorted(catalogues)),
    )
