"""SymPy expression -> CasADi SX, by walking the expression tree node by node.

Every node type the translator accepts has one handler below; anything else raises UnsupportedNode
naming the node's type. Numeric subtrees (pi, E, Rational, besselj(1, 2), ...) become double
constants evaluated by SymPy at 30 digits and rounded once. Equal SymPy subtrees map to one SX node, so
shared subexpressions stay shared and the construction order (hence the saved file) is deterministic.
"""
from __future__ import annotations

from typing import Callable, Mapping

import casadi as ca
import sympy as sp

from .bessel import besselj1

CONSTANT_DIGITS = 30


class UnsupportedNode(TypeError):
    """A SymPy node the translator has no CasADi counterpart for."""


class UnmappedSymbol(KeyError):
    """A free symbol of the expression that is not among the function's inputs."""

    def __str__(self) -> str:
        return self.args[0]


def _fold(op: Callable[[ca.SX, ca.SX], ca.SX], items: list[ca.SX]) -> ca.SX:
    acc = items[0]
    for item in items[1:]:
        acc = op(acc, item)
    return acc


def _integer_power(b: ca.SX, n: int) -> ca.SX:
    """b**n; a negative n as one division (CasADi's x**-1 is 1/x, its x**-n a constpow of -n)."""
    if n < 0:
        return 1 / _integer_power(b, -n)
    return b if n == 1 else b**n


_UNARY: dict[type, Callable[[ca.SX], ca.SX]] = {
    sp.sin: ca.sin, sp.cos: ca.cos, sp.tan: ca.tan,
    sp.asin: ca.asin, sp.acos: ca.acos, sp.atan: ca.atan,
    sp.sinh: ca.sinh, sp.cosh: ca.cosh, sp.tanh: ca.tanh,
    sp.exp: ca.exp, sp.log: ca.log, sp.Abs: ca.fabs, sp.sign: ca.sign,
    sp.floor: ca.floor, sp.ceiling: ca.ceil,
}

_RELATIONAL: dict[type, Callable[[ca.SX, ca.SX], ca.SX]] = {
    sp.StrictLessThan: ca.lt, sp.LessThan: ca.le,
    sp.StrictGreaterThan: ca.gt, sp.GreaterThan: ca.ge,
    sp.Equality: ca.eq, sp.Unequality: ca.ne,
}


class Translator:
    """Translates SymPy expressions over the given symbols into SX; reuse one instance for all the
    outputs of a function so that their common subexpressions share nodes."""

    def __init__(self, symbols: Mapping[sp.Symbol, ca.SX]):
        self.symbols = dict(symbols)
        self._done: dict[sp.Basic, ca.SX] = {}

    # ---------------------------------------------------------------------------------------- entry points

    def matrix(self, value: sp.Basic) -> ca.SX:
        """A SymPy Matrix (dense result) or a scalar expression (1x1)."""
        if isinstance(value, sp.MatrixBase):
            rows = [ca.horzcat(*[self(value[i, j]) for j in range(value.cols)]) for i in range(value.rows)]
            return ca.densify(ca.vertcat(*rows))
        return ca.densify(self(value))

    def __call__(self, expr: sp.Basic) -> ca.SX:
        expr = sp.sympify(expr)
        if expr in self._done:
            return self._done[expr]
        out = self._translate(expr)
        self._done[expr] = out
        return out

    # --------------------------------------------------------------------------------------------- dispatch

    def _translate(self, e: sp.Basic) -> ca.SX:
        if isinstance(e, sp.Symbol):
            if e not in self.symbols:
                names = ", ".join(sorted(str(s) for s in self.symbols))
                raise UnmappedSymbol(f"symbol {e} is not an input of this function (inputs: {names})")
            return self.symbols[e]
        if e is sp.true or e is sp.false:
            return ca.SX(1.0 if e is sp.true else 0.0)
        if isinstance(e, sp.Expr) and e.is_number:
            return ca.SX(self._constant(e))
        if isinstance(e, sp.Add):
            return _fold(lambda a, b: a + b, [self(a) for a in e.args])
        if isinstance(e, sp.Mul):
            return self._mul(e)
        if isinstance(e, sp.Pow):
            return self._pow(e.base, e.exp)
        if type(e) in _UNARY:
            return _UNARY[type(e)](self(e.args[0]))
        if isinstance(e, sp.atan2):
            return ca.atan2(self(e.args[0]), self(e.args[1]))
        if isinstance(e, sp.Min):
            return _fold(ca.fmin, [self(a) for a in e.args])
        if isinstance(e, sp.Max):
            return _fold(ca.fmax, [self(a) for a in e.args])
        if isinstance(e, sp.Mod):
            # SymPy's Mod takes the sign of the divisor (C's fmod that of the dividend).
            x, y = self(e.args[0]), self(e.args[1])
            return x - y * ca.floor(x / y)
        if isinstance(e, sp.besselj):
            return self._besselj(e)
        if isinstance(e, sp.Piecewise):
            return self._piecewise(e)
        if type(e) in _RELATIONAL:
            return _RELATIONAL[type(e)](self(e.lhs), self(e.rhs))
        if isinstance(e, sp.And):
            return _fold(ca.logic_and, [self(a) for a in e.args])
        if isinstance(e, sp.Or):
            return _fold(ca.logic_or, [self(a) for a in e.args])
        if isinstance(e, sp.Not):
            return ca.logic_not(self(e.args[0]))
        raise UnsupportedNode(f"cannot translate SymPy node {type(e).__name__} to CasADi: {e}")

    # ---------------------------------------------------------------------------------------------- handlers

    @staticmethod
    def _constant(e: sp.Expr) -> float:
        value = sp.N(e, CONSTANT_DIGITS)
        if value.has(sp.I) or not value.is_finite or not value.is_real:
            raise ValueError(f"constant {e} is not a finite real number (evaluates to {value})")
        return float(value)

    def _mul(self, e: sp.Mul) -> ca.SX:
        """Factors with a negative numeric exponent go to one denominator: x*y/z rounds once per
        operation, where x*y*(1/z) would round the reciprocal too."""
        num, den = [], []
        for factor in e.args:
            if isinstance(factor, sp.Pow) and factor.exp.is_number and factor.exp.is_negative:
                den.append(self._pow(factor.base, -factor.exp))
            else:
                num.append(self(factor))
        top = _fold(lambda a, b: a * b, num) if num else ca.SX(1.0)
        return top / _fold(lambda a, b: a * b, den) if den else top

    def _pow(self, base: sp.Expr, exp: sp.Expr) -> ca.SX:
        b = self(base)
        if exp.is_Integer:
            return _integer_power(b, int(exp))
        if exp.is_Rational and exp.q == 2:
            return _integer_power(ca.sqrt(b), int(exp.p))
        if exp.is_number:
            return ca.constpow(b, ca.SX(self._constant(exp)))
        return b ** self(exp)

    def _besselj(self, e: sp.besselj) -> ca.SX:
        order, arg = e.args
        if order != 1:
            raise UnsupportedNode(f"cannot translate SymPy node besselj of order {order} with a symbolic "
                                  f"argument to CasADi (only J1 is provided): {e}")
        return besselj1(self(arg))

    def _piecewise(self, e: sp.Piecewise) -> ca.SX:
        """Nested if_else from the last piece; where no condition holds SymPy's value is undefined: NaN."""
        *pieces, (last_expr, last_cond) = e.args
        out = self(last_expr) if last_cond is sp.true else ca.if_else(
            self(last_cond), self(last_expr), ca.SX(float("nan")))
        for expr, cond in reversed(pieces):
            out = ca.if_else(self(cond), self(expr), out)
        return out


def to_sx(expr: sp.Basic, symbols: Mapping[sp.Symbol, ca.SX]) -> ca.SX:
    """Translate one expression or Matrix; see Translator."""
    return Translator(symbols).matrix(expr)
