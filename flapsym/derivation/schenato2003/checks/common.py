"""What every check of schenato2003's catalogue is built with: a named check, a comparison at the paper's
seed, a symbolic proof of zero, the worst of several quadratures, and a claim decided by numbers."""
from __future__ import annotations

import sympy as sp

from .. import sampling
from ...catalogue import Catalogue, Check, Entry, Quadrature, Table, compare, measured_text, simplifies_to_zero

SEED = 2003


def check(name: str, passed, detail: str = "", measured: float | None = None) -> Check:
    """A named check; numpy booleans become plain ones (the catalogue is written as JSON). `measured` is a
    round-off-level or integrator figure: printed by verify, never committed."""
    return Check(name, bool(passed), detail, "" if measured is None else measured_text(measured))


def within(name: str, q: Quadrature) -> Check:
    """A check decided by a quadrature-like comparison against its tolerance."""
    return check(name, q.passed, f"relative error within {q.tolerance:.0e}", q.max_rel_error)


def cmp(cat: Catalogue, id: str, title: str, shown, derived, **kw) -> Entry:
    return cat.add(compare(id, title, shown, derived, sampling.point, seed=SEED, **kw))


def zero(expr) -> bool:
    """Symbolic proof that expr vanishes; sinc(x) is written sin(x)/x first (x != 0 on the domain)."""
    expr = sp.Matrix(expr) if isinstance(expr, (list, tuple)) else sp.sympify(expr)
    return simplifies_to_zero(expr.replace(sp.sinc, lambda x: sp.sin(x) / x))


def worst(quads) -> Quadrature:
    quads = list(quads)
    worst = max(quads, key=lambda q: q.max_rel_error)
    return Quadrature(points=min(q.points for q in quads), max_rel_error=worst.max_rel_error)


def claim(id: str, title: str, holds: bool, *, printed_form=None, derived_form=None, numbers: dict,
          checks: list[Check], note: str, tables: list[Table] | None = None) -> Entry:
    """A claim of the paper decided by computed numbers: agrees when it holds, erratum (with the numbers
    as the counterexample) when it does not. Without explicit forms the numbers stand for them."""
    return Entry(id=id, title=title, verdict="agrees" if holds else "erratum",
                 printed=numbers["printed"] if printed_form is None else printed_form,
                 derived=numbers["derived"] if derived_form is None else derived_form, symbolic_match=None,
                 counterexample=None if holds else {"at": numbers.get("at", {}), "printed": numbers["printed"],
                                                    "derived": numbers["derived"]},
                 checks=checks, note=note, tables=list(tables or []))
