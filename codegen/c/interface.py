"""The C interface of one paper's model, as data: structs, arguments with their domains, functions.

A paper's backend module (codegen/c/doman2009.py, ...) builds a `PaperInterface` from its model; the
printer, the templates and the tests all read the same description, so a rule written once here is
checked in C, documented in the header and exercised by the bad-input tests.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp


@dataclass(frozen=True)
class Domain:
    """lo < x < hi (or <= where closed); None means unbounded. Bounds may use other arguments' symbols
    (delta's bounds are +-omega/2). Every value must also be finite."""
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


FINITE = Domain()
POSITIVE = Domain(lo=sp.Integer(0))


def _plain(expr: sp.Expr) -> str:
    return sp.sstr(expr).replace("**", "^")


@dataclass(frozen=True)
class Quantity:
    """One real number of the interface: a struct field, a scalar argument or an array element."""
    symbol: sp.Symbol
    unit: str
    meaning: str
    domain: Domain = FINITE

    @property
    def name(self) -> str:
        return self.symbol.name


@dataclass(frozen=True)
class Struct:
    """A C struct of flapsym_real fields, in order."""
    c_name: str
    summary: str
    fields: tuple[Quantity, ...]

    def field(self, symbol: sp.Symbol) -> Quantity:
        return next(f for f in self.fields if f.symbol == symbol)


# ------------------------------------------------------------------------------------------ arguments

@dataclass(frozen=True)
class StructIn:
    """`const <struct> *name`: its fields are read as the symbols of the struct."""
    name: str
    struct: Struct


@dataclass(frozen=True)
class ScalarIn:
    """`flapsym_real name`, passed by value."""
    quantity: Quantity

    @property
    def name(self) -> str:
        return self.quantity.name


@dataclass(frozen=True)
class ArrayIn:
    """`const flapsym_real name[n]`, element k is elements[k]."""
    name: str
    elements: tuple[Quantity, ...]
    summary: str


Argument = StructIn | ScalarIn | ArrayIn


@dataclass(frozen=True)
class Output:
    """One result: a scalar (`flapsym_real *name`), an array (`flapsym_real name[rows*cols]`, row-major)
    or a struct (`<struct> *name`, one value per field). `values` are the model's expressions."""
    name: str
    values: sp.Matrix
    unit: str
    summary: str
    kind: str = "array"  # "scalar", "array" or "struct"
    struct: Struct | None = None
    row_names: tuple[str, ...] = ()
    col_names: tuple[str, ...] = ()

    @property
    def size(self) -> int:
        return self.values.rows * self.values.cols


@dataclass
class Function:
    """One generated C function: `int <prefix>_<name>(args..., outputs...)`.

    `program` computes the outputs (codegen.c.program.Program), with its singularity guards."""
    name: str
    summary: str
    equations: str
    args: tuple[Argument, ...]
    outputs: tuple[Output, ...]
    program: object
    notes: tuple[str, ...] = ()
    # a program with less code for the size-optimised build (FLAPSYM_COMPACT_CHECKS), same results
    compact_program: object | None = None


@dataclass
class PaperInterface:
    """Everything generated for one paper: `include/flapsym/<paper>.h` and `src/<paper>.c`."""
    paper: str
    citation: str
    summary: str
    structs: tuple[Struct, ...]
    functions: tuple[Function, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def prefix(self) -> str:
        return f"flapsym_{self.paper}"
