"""A paper's C interface from its declaration (derivation/<paper>/exports.py): records become structs,
inputs arguments, outputs output parameters. What is the C's own, a hand-shaped program, the
size-optimised build's program and notes on how it computes, is attached to a declared function by its
name as a `Recipe`; a function without one is computed from its outputs' expressions (with CSE)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import sympy as sp

from flapsym.derivation.exports import Export, Input, PaperExports, Record
from flapsym.derivation.exports import Output as DeclaredOutput

from .interface import ArrayIn, Function, Output, PaperInterface, ScalarIn, Struct, StructIn
from .program import Program


@dataclass(frozen=True)
class Recipe:
    """The C's own way of computing a declared function: its program (proven equal to the declared
    outputs where it is built), an optional program for the size-optimised build, and notes on the method."""
    program: Callable[[], Program]
    compact_program: Callable[[], Program | None] | None = None
    notes: tuple[str, ...] = ()


def struct(paper: str, record: Record) -> Struct:
    return Struct(f"flapsym_{paper}_{record.name}", record.summary, record.fields)


def argument(paper: str, inp: Input):
    if inp.kind == "record":
        return StructIn(inp.name, struct(paper, inp.record))
    if inp.kind == "scalar":
        return ScalarIn(inp.quantities[0])
    return ArrayIn(inp.name, inp.quantities, inp.summary)


def output(paper: str, out: DeclaredOutput) -> Output:
    kind = "struct" if out.kind == "record" else out.kind
    return Output(out.name, out.values(), out.unit, out.summary, kind=kind,
                  struct=struct(paper, out.record) if out.record is not None else None,
                  row_names=tuple(c.name for c in out.rows) if out.kind == "array" else (),
                  col_names=tuple(c.name for c in out.cols))


def generic_program(export: Export) -> Program:
    """Every output's expressions in order, printed with CSE, each with the factors common to its terms
    taken out first (`factor_terms`): CSE shares whole subexpressions, never part of a product, so a sum
    of long products that share most of their factors (a Jacobian's entries) costs far fewer
    multiplications factored."""
    return Program((), tuple(sp.factor_terms(v) for out in export.outputs for v in out.values()))


def function(paper: str, export: Export, recipe: Recipe | None) -> Function:
    program = recipe.program() if recipe else generic_program(export)
    compact = recipe.compact_program() if recipe and recipe.compact_program else None
    return Function(export.name, export.summary, export.equations,
                    tuple(argument(paper, i) for i in export.inputs),
                    tuple(output(paper, o) for o in export.outputs), program,
                    notes=export.notes + (recipe.notes if recipe else ()), compact_program=compact)


def _records(functions) -> list[Record]:
    used = []
    for f in functions:
        for r in [i.record for i in f.inputs] + [o.record for o in f.outputs]:
            if r is not None and r not in used:
                used.append(r)
    return used


def units(declared: PaperExports) -> list[str]:
    """The paper's groups of functions, its own ("") first."""
    out = [""]
    for f in declared.functions:
        if f.unit not in out:
            out.append(f.unit)
    return out


def interface(declared: PaperExports, recipes: dict[str, Recipe], unit: str = "") -> PaperInterface:
    """The C interface of one group of a paper's functions. The paper's own group defines every record
    that no other group alone uses; another group's header includes the paper's and defines the rest."""
    unknown = set(recipes) - {f.name for f in declared.functions}
    if unknown:
        raise ValueError(f"{declared.paper}: C recipes for undeclared functions {sorted(unknown)}")
    mine = [f for f in declared.functions if f.unit == unit]
    others = [f for f in declared.functions if f.unit != unit]
    if unit:
        own = set(map(id, _records([f for f in declared.functions if not f.unit])))
        records = [r for r in _records(mine) if id(r) not in own]
        includes = (f"flapsym/{declared.paper}.h",)
    else:
        elsewhere = set(map(id, _records(others))) - set(map(id, _records(mine)))
        records = [r for r in declared.records if id(r) not in elsewhere]
        includes = ()
    return PaperInterface(declared.paper, declared.citation, declared.summary,
                          tuple(struct(declared.paper, r) for r in records),
                          tuple(function(declared.paper, f, recipes.get(f.name)) for f in mine),
                          notes=declared.notes, unit=unit, includes=includes)

