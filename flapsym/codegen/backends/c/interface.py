"""The C interface of one paper's model, as data: structs, arguments with their domains, functions.

A paper's backend module (codegen/backends/c/doman2009.py, ...) builds a `PaperInterface` from the paper's
declaration (derivation/<paper>/exports.py, through codegen/backends/c/declared.py) and its own programs; the
printer, the templates and the tests all read the same description, so a domain declared once is
checked in C, documented in the header and exercised by the bad-input tests.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from flapsym.derivation.exports import Quantity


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

    `program` computes the outputs (codegen.backends.c.program.Program), with its singularity guards."""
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
    """Everything generated for one paper, or one unit of it: `include/flapsym/<stem>.h` and `src/<stem>.c`."""
    paper: str
    citation: str
    summary: str
    structs: tuple[Struct, ...]
    functions: tuple[Function, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)
    model: str = ""  # the paper whose model a vehicle's folded interface (codegen.backends.c.folded) computes
    # a group of the paper's functions with a header and source of its own (`<paper>_<unit>`), which
    # includes the paper's header for the structs defined there
    unit: str = ""
    includes: tuple[str, ...] = ()

    @property
    def prefix(self) -> str:
        return f"flapsym_{self.paper}"

    @property
    def stem(self) -> str:
        """The file name of its header and source, and the tag of its file-local names."""
        return f"{self.paper}_{self.unit}" if self.unit else self.paper
