"""A paper's declared exports (derivation/<paper>/exports.py) as CasADi functions: named inputs and
outputs over the SymPy model.

`specs(declared)` gives a FunctionSpec per declared function; build() turns one into a casadi.Function
whose inputs are vectors of the declared symbols in order, and whose outputs are the dense translations
of the declared expressions. Units and domains travel with every component so that the README and the
tests read them alike.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import sympy as sp

from flapsym.derivation.exports import Component, PaperExports

from .translator import Translator


@dataclass(frozen=True)
class Input:
    """A vector input: its components are model symbols, in the order of the C backend's struct."""

    name: str
    symbols: tuple[sp.Symbol, ...]
    units: tuple[str, ...]
    doc: str
    domains: tuple[str, ...] = ()  # each component's declared domain, as text

    def __post_init__(self):
        if len(self.symbols) != len(self.units):
            raise ValueError(f"input {self.name}: {len(self.symbols)} symbols but {len(self.units)} units")

    @property
    def components(self) -> tuple[Component, ...]:
        return tuple(Component(str(s), u) for s, u in zip(self.symbols, self.units))


@dataclass(frozen=True)
class Output:
    """A matrix output: rows x cols components; a vector output has the single column `cols=()`."""

    name: str
    expression: Callable[[], sp.Basic]
    rows: tuple[Component, ...]
    doc: str
    cols: tuple[Component, ...] = ()

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.rows), max(len(self.cols), 1)


@dataclass(frozen=True)
class FunctionSpec:
    paper: str
    name: str
    inputs: tuple[Input, ...]
    outputs: tuple[Output, ...]
    doc: str
    source: str  # the paper's equations (and flapsym's extensions) the function evaluates

    @property
    def function_name(self) -> str:
        return f"{self.paper}_{self.name}"

    @property
    def file_name(self) -> str:
        return f"{self.function_name}.casadi"


def specs(declared: PaperExports) -> tuple[FunctionSpec, ...]:
    """One spec per declared function, its inputs and outputs as declared."""
    return tuple(
        FunctionSpec(
            declared.paper, f.name,
            tuple(Input(i.name, i.symbols, tuple(q.unit for q in i.quantities), i.summary,
                        tuple(q.domain.text(q.name) for q in i.quantities)) for i in f.inputs),
            tuple(Output(o.name, o.build, o.rows, o.summary, o.cols) for o in f.outputs),
            " ".join((f.summary,) + f.notes), f.equations)
        for f in declared.functions)


def build(spec: FunctionSpec) -> ca.Function:
    """The casadi.Function of a spec; each input component is its own named SX symbol."""
    mapping: dict[sp.Symbol, ca.SX] = {}
    sx_inputs = []
    for port in spec.inputs:
        elements = [ca.SX.sym(str(s)) for s in port.symbols]
        mapping.update(zip(port.symbols, elements))
        sx_inputs.append(ca.vertcat(*elements))
    translate = Translator(mapping)
    sx_outputs = []
    for out in spec.outputs:
        value = translate.matrix(out.expression())
        if value.shape != out.shape:
            raise ValueError(f"{spec.function_name}: output {out.name} has shape {value.shape}, "
                             f"spec says {out.shape}")
        sx_outputs.append(value)
    return ca.Function(spec.function_name, sx_inputs, sx_outputs,
                       [p.name for p in spec.inputs], [o.name for o in spec.outputs])
