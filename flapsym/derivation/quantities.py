"""A paper's symbol table: every symbol with its SymPy assumptions, its unit and its meaning."""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Quantity:
    symbol: sp.Symbol
    unit: str
    meaning: str


class SymbolTable(dict):
    """name -> Quantity; `define` makes a real symbol (unless told otherwise) and records it."""

    def define(self, name: str, unit: str, meaning: str, **assumptions) -> sp.Symbol:
        if name in self:
            raise ValueError(f"symbol {name} defined twice")
        assumptions.setdefault("real", True)
        symbol = sp.Symbol(name, **assumptions)
        self[name] = Quantity(symbol, unit, meaning)
        return symbol
