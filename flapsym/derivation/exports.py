"""What a paper exports, declared once: each function's name, summary and equations, its inputs (symbols,
units, meanings, domains and why), its outputs (names, units, row and column names) and the builder of
each output's SymPy expression.

Each paper declares its functions in `derivation/<paper>/exports.py`; every backend reads that
declaration: the C library (codegen/backends/c), the CasADi functions (codegen/backends/casadi), the report and the
numeric checks in Python (`domain_table` gives them the domains as plain numbers, `runtime.validation`
applies them without SymPy). SymPy only: nothing here imports a backend.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable

import sympy as sp


@dataclass(frozen=True)
class Domain:
    """lo < x < hi (or <= where closed); None means unbounded. Bounds may use other inputs' symbols
    (delta's bounds are +-omega/2), linearly. Every value must also be finite."""
    lo: sp.Expr | None = None
    hi: sp.Expr | None = None
    lo_closed: bool = False
    hi_closed: bool = False
    why: str = ""

    def text(self, name: str) -> str:
        if self.lo is None and self.hi is None:
            return "finite"
        parts = []
        if self.lo is not None:
            parts.append(f"{_plain(self.lo)} {'<=' if self.lo_closed else '<'}")
        parts.append(name)
        if self.hi is not None:
            parts.append(f"{'<=' if self.hi_closed else '<'} {_plain(self.hi)}")
        return " ".join(parts)

    @property
    def depends_on(self) -> set[sp.Symbol]:
        return set().union(*[sp.sympify(b).free_symbols for b in (self.lo, self.hi) if b is not None])


FINITE = Domain()
POSITIVE = Domain(lo=sp.Integer(0))


def _plain(expr: sp.Expr) -> str:
    return sp.sstr(expr).replace("**", "^")


@dataclass(frozen=True)
class Quantity:
    """One real number of the interface: a record's field, a scalar input or a vector's element."""
    symbol: sp.Symbol
    unit: str
    meaning: str
    domain: Domain = FINITE

    @property
    def name(self) -> str:
        return self.symbol.name


@dataclass(frozen=True)
class Record:
    """A named, ordered group of quantities passed as one: a C struct, a CasADi vector, a row of an array."""
    name: str
    summary: str
    fields: tuple[Quantity, ...]

    def field(self, symbol: sp.Symbol) -> Quantity:
        return next(f for f in self.fields if f.symbol == symbol)


@dataclass(frozen=True)
class Input:
    """One argument: a record (`kind` "record"), a vector of quantities ("vector") or one quantity
    ("scalar", named after its symbol)."""
    name: str
    quantities: tuple[Quantity, ...]
    summary: str
    kind: str
    record: Record | None = None

    @property
    def symbols(self) -> tuple[sp.Symbol, ...]:
        return tuple(q.symbol for q in self.quantities)


def record_input(name: str, record: Record, summary: str = "") -> Input:
    return Input(name, record.fields, summary or record.summary, "record", record)


def vector_input(name: str, quantities, summary: str) -> Input:
    return Input(name, tuple(quantities), summary, "vector")


def scalar_input(q: Quantity) -> Input:
    return Input(q.name, (q,), q.meaning, "scalar")


@dataclass(frozen=True)
class Component:
    """A named row or column of an output, with its unit."""
    name: str
    unit: str


@dataclass(frozen=True)
class Output:
    """One result: a scalar, a vector (rows), a matrix (rows x cols, row-major) or a record (one value per
    field). `build()` gives the model's SymPy expression, of shape (len(rows), max(len(cols), 1))."""
    name: str
    build: Callable[[], sp.Basic]
    summary: str
    rows: tuple[Component, ...]
    cols: tuple[Component, ...] = ()
    kind: str = "array"  # "scalar", "array" or "record"
    record: Record | None = None

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.rows), max(len(self.cols), 1)

    @property
    def size(self) -> int:
        return self.shape[0] * self.shape[1]

    def values(self) -> sp.Matrix:
        """The expression as a matrix of the declared shape."""
        value = self.build()
        m = sp.Matrix(value) if isinstance(value, (sp.MatrixBase, list, tuple)) else sp.Matrix([value])
        if m.shape != self.shape:
            raise ValueError(f"output {self.name}: expression of shape {m.shape}, declared {self.shape}")
        return m

    @property
    def unit(self) -> str:
        """The units in a line: "N (X, Y, Z), N m (L, M, N)"; a matrix's entries are row unit over column unit."""
        if not self.cols:
            return _grouped(self.rows)
        col_units = {c.unit for c in self.cols}
        if len(col_units) == 1:
            (cu,) = col_units
            return _grouped([Component(r.name, _ratio(r.unit, cu)) for r in self.rows], " rows")
        return f"row unit over column unit; rows {_grouped(self.rows)}; columns {_grouped(self.cols)}"


def _ratio(num: str, den: str) -> str:
    if den == "1":
        return num
    if num == "1":
        return f"1/{den}" if " " not in den and "/" not in den else f"1/({den})"
    return f"{num}/{den}" if " " not in den and "/" not in den else f"{num}/({den})"


def _grouped(components, suffix: str = "") -> str:
    units: list[str] = []
    for c in components:
        if c.unit not in units:
            units.append(c.unit)
    if len(units) == 1:
        return units[0]
    return ", ".join(f"{u} ({', '.join(c.name for c in components if c.unit == u)}{suffix})" for u in units)


@dataclass(frozen=True)
class Export:
    """One exported function: `name(inputs...) -> outputs`."""
    name: str
    summary: str
    equations: str
    inputs: tuple[Input, ...]
    outputs: tuple[Output, ...]
    notes: tuple[str, ...] = ()
    # the group of functions compiled together ("" the paper's own set; "flight" the flight dynamics, a
    # C source and header of their own so that an application links only the set it uses)
    unit: str = ""

    def input(self, name: str) -> Input:
        return next(i for i in self.inputs if i.name == name)

    def output(self, name: str) -> Output:
        return next(o for o in self.outputs if o.name == name)


@dataclass(frozen=True)
class PaperExports:
    """Everything a paper exports."""
    paper: str
    citation: str
    summary: str
    records: tuple[Record, ...]
    functions: tuple[Export, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)

    def function(self, name: str) -> Export:
        for f in self.functions:
            if f.name == name:
                return f
        raise KeyError(f"{self.paper} exports no function {name!r}; it exports {[f.name for f in self.functions]}")


# ------------------------------------------------------------------------------ what a function reads

@lru_cache(maxsize=None)
def reads(export: Export) -> frozenset[sp.Symbol]:
    """The symbols a function reads, hence checks: every scalar and vector element, and the record fields
    its outputs depend on, with the fields their domains' bounds name (delta's bound needs omega)."""
    used = set().union(*[o.values().free_symbols for o in export.outputs])
    need = set(used)
    for inp in export.inputs:
        if inp.kind == "record":
            for q in inp.quantities:
                if q.symbol in need:
                    need |= q.domain.depends_on
        else:
            need |= set(inp.symbols)
    return frozenset(need)


def checked_fields(export: Export, inp: Input) -> tuple[Quantity, ...]:
    """The quantities of one input that the function checks, in their order."""
    if inp.kind != "record":
        return inp.quantities
    need = reads(export)
    return tuple(q for q in inp.quantities if q.symbol in need)


# ------------------------------------------------------------------------------- domains as plain data

Ref = tuple  # (input name, index within it): where a bound's symbol is found among the inputs


def linear_bound(bound: sp.Expr | None, where: dict[sp.Symbol, Ref]) -> tuple[float, tuple[tuple[Ref, float], ...]] | None:
    """A bound c + sum_k a_k x_k as (c, (((input, index), a_k), ...)) in floats, for checks without SymPy."""
    if bound is None:
        return None
    expr = sp.expand(sp.sympify(bound))
    terms = []
    for sym in sorted(expr.free_symbols, key=lambda s: s.name):
        coeff = expr.coeff(sym)
        if coeff.free_symbols or sp.expand(expr - coeff * sym).has(sym):
            raise ValueError(f"bound {bound} is not linear in {sym}")
        if sym not in where:
            raise ValueError(f"bound {bound} names {sym}, which no input provides")
        terms.append((where[sym], float(coeff)))
    const = expr.subs({s: 0 for s in expr.free_symbols})
    return float(const), tuple(terms)


@lru_cache(maxsize=None)
def domain_table(export: Export) -> list[dict]:
    """Per input, in order: its name, kind and size, and per checked quantity its position, name, unit,
    bounds as plain numbers, closedness, and the domain's text and why. What the C checks, as data."""
    where = {q.symbol: (inp.name, k) for inp in export.inputs for k, q in enumerate(inp.quantities)}
    out = []
    for inp in export.inputs:
        fields = []
        for q in checked_fields(export, inp):
            d = q.domain
            fields.append({
                "index": inp.quantities.index(q), "name": q.name, "unit": q.unit,
                "lo": linear_bound(d.lo, where), "hi": linear_bound(d.hi, where),
                "lo_closed": d.lo_closed, "hi_closed": d.hi_closed, "text": d.text(q.name), "why": d.why,
            })
        out.append({"name": inp.name, "kind": inp.kind, "size": len(inp.quantities),
                    "names": [q.name for q in inp.quantities], "fields": fields})
    return out


def check(declared: PaperExports, function: str, **values) -> None:
    """Refuse, with a ValueError naming the field, its value and its allowed range, what the generated
    C refuses for the declared `function` of `declared`: values (numbers or arrays) by input name."""
    from flapsym.runtime import validation

    validation.check(function, domain_table(declared.function(function)), values)
