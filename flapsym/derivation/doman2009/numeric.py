"""doman2009 evaluated numerically by SymPy's lambdify, its inputs refused as the declared functions refuse
them: the reference the tests and the figures compare the generated code with."""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .. import exports as declared
from .exports import exports
from .model import INPUTS, PARAMS, average_wrench


def check(function: str, **values) -> None:
    """Refuse what the generated C refuses for doman2009's declared `function` (exports.check)."""
    declared.check(exports(), function, **values)


@lru_cache(maxsize=None)
def _average_function():
    return sp.lambdify(tuple(INPUTS) + tuple(PARAMS), list(average_wrench()), "scipy")


def evaluate_average_wrench(p, u) -> list[float]:
    """Numeric (X, Y, Z, L, M, N) for parameter vector p and inputs u = (omega_L, delta_L, omega_R, delta_R)."""
    check("average_wrench", p=p, u=u)
    return [float(v) for v in _average_function()(*[float(x) for x in u], *[float(x) for x in p])]
