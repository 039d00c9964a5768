"""The equation catalogue: per paper equation, the printed form, the derived form and each check's verdict.

An entry is built by `compare` (printed against derived) or `define` (the paper states a definition
that flapsym adopts). Quadrature and other named checks are attached afterwards by the paper package.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable

import sympy as sp

VERDICTS = ("agrees", "erratum", "unreadable", "definition")

# Relative tolerance of every quadrature check (issue 2): double-precision quadrature reaches ~1e-13 on
# these smooth integrands, so 1e-10 leaves three digits of margin while still catching any wrong term.
QUADRATURE_TOLERANCE = 1e-10

# What a machine measures (a quadrature's largest error, an integrator's residual) differs between
# machines at round-off level, so it is kept apart: `measured` fields go to `verify`'s output and its
# --json, never into the committed catalogue or report, which hold the verdicts against stated tolerances.

# A printed form is declared different from the derived one when they differ at a random admissible point
# by more than this, relative to their size; agreement is then proven symbolically, never numerically.
NUMERIC_SCREEN = 1e-9


@dataclass
class Check:
    """One named check of an entry: what was checked, whether it held, and the numbers that decide it.
    `detail` holds only machine-independent figures; `measured` the machine's own (verify output only)."""

    name: str
    passed: bool
    detail: str = ""
    measured: str = ""

    def to_json(self, measured: bool = False) -> dict:
        out = {"name": self.name, "passed": self.passed, "detail": self.detail}
        if measured:
            out["measured"] = self.measured
        return out


@dataclass
class Quadrature:
    points: int
    max_rel_error: float
    tolerance: float = QUADRATURE_TOLERANCE

    @property
    def passed(self) -> bool:
        return math.isfinite(self.max_rel_error) and self.max_rel_error <= self.tolerance

    def to_json(self, measured: bool = False) -> dict:
        out = {"points": self.points, "tolerance": self.tolerance, "passed": bool(self.passed)}
        if measured:
            out["max_rel_error"] = float(self.max_rel_error)
        return out


@dataclass
class Table:
    """Figures an entry is decided on, set as a table in the report: a caption, the column heads and rows
    of text (rounded or worded so that every machine writes the same)."""

    caption: str
    header: list[str]
    rows: list[list[str]]

    def __post_init__(self) -> None:
        if any(len(r) != len(self.header) for r in self.rows):
            raise ValueError(f"table {self.caption!r}: every row needs {len(self.header)} cells")

    def to_json(self) -> dict:
        return {"caption": self.caption, "header": list(self.header), "rows": [list(r) for r in self.rows]}


def measured_text(x: float) -> str:
    """A measured error or residual as `verify` prints it (never written into generated/)."""
    return f"{x:.2e}"


@dataclass
class Entry:
    id: str
    title: str
    verdict: str
    printed: Any = None  # SymPy object as the paper prints it (best reading where garbled)
    derived: Any = None  # SymPy object flapsym derives
    symbolic_match: bool | None = None
    counterexample: dict | None = None
    quadrature: Quadrature | None = None
    checks: list[Check] = field(default_factory=list)
    note: str = ""
    tables: list[Table] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"entry {self.id}: verdict {self.verdict!r} not in {VERDICTS}")

    @property
    def failed(self) -> bool:
        """A derived result that fails a check is a failure; an erratum in the paper is a finding."""
        if self.quadrature is not None and not self.quadrature.passed:
            return True
        return any(not c.passed for c in self.checks)

    def to_json(self, measured: bool = False) -> dict:
        """The entry as committed (machine-independent), or with measured=True as `verify --json` writes it."""
        out = {
            "id": self.id,
            "title": self.title,
            "verdict": self.verdict,
            "symbolic_match": self.symbolic_match,
            "printed": _text(self.printed),
            "derived": _text(self.derived),
            "printed_latex": _latex(self.printed),
            "derived_latex": _latex(self.derived),
            "counterexample": self.counterexample,
            "quadrature": None if self.quadrature is None else self.quadrature.to_json(measured),
            "checks": [c.to_json(measured) for c in self.checks],
            "failed": self.failed,
            "note": self.note,
        }
        if self.tables:  # only entries that have tables carry the key
            out["tables"] = [t.to_json() for t in self.tables]
        return out


@dataclass
class Catalogue:
    paper: str
    entries: list[Entry] = field(default_factory=list)
    conventions: list[str] = field(default_factory=list)

    def add(self, entry: Entry) -> Entry:
        if any(e.id == entry.id for e in self.entries):
            raise ValueError(f"{self.paper}: duplicate catalogue id {entry.id}")
        self.entries.append(entry)
        return entry

    def __getitem__(self, key: str) -> Entry:
        for e in self.entries:
            if e.id == key:
                return e
        raise KeyError(key)

    def ids(self) -> list[str]:
        return [e.id for e in self.entries]

    @property
    def failed(self) -> list[Entry]:
        return [e for e in self.entries if e.failed]

    @property
    def errata(self) -> list[Entry]:
        return [e for e in self.entries if e.verdict == "erratum"]

    def to_json(self, measured: bool = False) -> dict:
        return {
            "paper": self.paper,
            "conventions": list(self.conventions),
            "equations": [e.to_json(measured) for e in self.entries],
        }


def _text(obj: Any) -> str | None:
    if obj is None:
        return None
    if isinstance(obj, str):
        return obj
    if isinstance(obj, sp.MatrixBase):  # one line per matrix: nested rows
        return sp.sstr(obj.tolist(), order="lex")
    return sp.sstr(obj, order="lex")


def _latex(obj: Any) -> str | None:
    if obj is None:
        return None
    if isinstance(obj, str):
        return None
    return sp.latex(obj, order="lex")


# --------------------------------------------------------------------------------------------- comparison

Point = dict  # symbol -> number


def _as_matrix(x: Any) -> sp.Matrix:
    if isinstance(x, sp.MatrixBase):
        return sp.Matrix(x)
    if isinstance(x, (list, tuple)):
        return sp.Matrix(x)
    return sp.Matrix([x])


def _numeric(expr: sp.Matrix, point: Point) -> list[complex]:
    vals = expr.xreplace({k: sp.Float(v, 30) for k, v in point.items()}).evalf(30)
    return [complex(v) for v in vals]


def differs_at(printed: Any, derived: Any, point: Point) -> tuple[bool, list[complex], list[complex]]:
    """Evaluate both forms at one admissible point; True when they differ beyond NUMERIC_SCREEN."""
    p = _numeric(_as_matrix(printed), point)
    d = _numeric(_as_matrix(derived), point)
    scale = max([abs(v) for v in p + d] + [1e-300])
    return any(abs(a - b) > NUMERIC_SCREEN * scale for a, b in zip(p, d)), p, d


def simplifies_to_zero(expr: Any) -> bool:
    """Prove expr == 0 with a cascade of increasingly expensive simplifications."""
    m = _as_matrix(expr)
    for step in (sp.expand, sp.cancel, lambda e: sp.trigsimp(sp.expand_trig(e)), sp.simplify):
        m = m.applyfunc(step)
        if all(v == 0 for v in m):
            return True
    return False


def compare(
    id: str,
    title: str,
    printed: Any,
    derived: Any,
    sample: Callable[[random.Random], Point],
    *,
    readable: bool = True,
    note: str = "",
    seed: int = 2009,
    evaluate: Callable[[Any], Any] | None = None,
) -> Entry:
    """Compare the paper's printed form with the derived one.

    The numeric screen at random admissible points finds a counterexample quickly when they differ;
    when it finds none, agreement must still be proven symbolically (derived - printed -> 0).
    """
    rng = random.Random(f"{id}:{seed}")
    shown = printed
    if evaluate is not None:  # e.g. printed integrals turned into closed form before comparing
        printed = evaluate(printed)
    counterexample = None
    # one random point finds almost every difference; more are drawn only when no proof is found
    for attempt in range(6):
        if attempt == 1:
            if simplifies_to_zero(_as_matrix(derived) - _as_matrix(printed)):
                break
        point = sample(rng)
        bad, p, d = differs_at(printed, derived, point)
        if bad:
            used = _as_matrix(printed).free_symbols | _as_matrix(derived).free_symbols
            counterexample = {
                "at": {str(k): float(v) for k, v in sorted(point.items(), key=lambda kv: str(kv[0])) if k in used},
                "printed": [_real(v) for v in p],
                "derived": [_real(v) for v in d],
            }
            break
    else:
        attempt = 6
    match = counterexample is None and attempt < 6
    checks = []
    if counterexample is None and not match:
        checks.append(Check("symbolic", False, "no counterexample at 6 points, yet no proof of equality"))
    if not readable:
        verdict = "unreadable"
    else:
        verdict = "agrees" if match else "erratum"
    return Entry(
        id=id,
        title=title,
        verdict=verdict,
        printed=shown,
        derived=derived,
        symbolic_match=match,
        counterexample=counterexample,
        checks=checks,
        note=note,
    )


def define(id: str, title: str, derived: Any, *, printed: Any = None, note: str = "") -> Entry:
    """A definition the paper states and flapsym adopts as written (nothing to derive it from)."""
    return Entry(id=id, title=title, verdict="definition", printed=printed, derived=derived, note=note)


def _real(v: complex) -> float | list[float]:
    return float(v.real) if abs(v.imag) <= 1e-30 * max(1.0, abs(v.real)) else [v.real, v.imag]


def max_relative_error(pairs: Iterable[tuple[float, float, float]]) -> float:
    """Largest |closed - quad| / scale over (closed, quad, scale) triples; scale > 0 is the output's natural size."""
    worst = 0.0
    for closed, quad, scale in pairs:
        err = abs(closed - quad) / scale
        if not math.isfinite(err):
            return math.inf
        worst = max(worst, err)
    return worst
