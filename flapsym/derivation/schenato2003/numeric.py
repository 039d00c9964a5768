"""schenato2003 evaluated numerically by SymPy's lambdify, its inputs refused as the declared functions refuse
them: the reference the tests and the figures compare the generated code with."""
from __future__ import annotations

import math
from functools import lru_cache

import sympy as sp

from .. import exports as declared
from .exports import exports
from .model import average_wrench, stroke
from .symbols import A_0, INPUTS, PARAMS, T, gamma, kappa, rho, t


def check(function: str, **values) -> None:
    """Refuse what the generated C refuses for schenato2003's declared `function` (exports.check)."""
    declared.check(exports(), function, **values)


@lru_cache(maxsize=None)
def _average_function():
    return sp.lambdify(tuple(INPUTS) + tuple(PARAMS), list(average_wrench()), "math")


def evaluate_average_wrench(p, u) -> list[float]:
    """Numeric (f_x, f_y, f_z, tau_x, tau_y, tau_z) for parameters p and wing parameters u."""
    check("average_wrench", p=p, u=u)
    return [float(v) for v in _average_function()(*[float(x) for x in u], *[float(x) for x in p])]


@lru_cache(maxsize=None)
def _stroke_function():
    ph, rate = stroke()
    return sp.lambdify((t, kappa, rho, gamma, A_0, T), [ph, rate], "math")


def evaluate_stroke(kappa_value: float, rho_value: float, gamma_value: float, time: float, A_0_value: float,
                    T_value: float) -> tuple[float, float]:
    """(phi, phidot) of one wing at time t, taken modulo the period T. Checked as the declared `stroke`
    checks its inputs (p's other fields, which it does not read, are not needed)."""
    from .exports import PARAMS as RECORD

    p = [{"A_0": A_0_value, "T": T_value}.get(q.name, 1.0) for q in RECORD.fields]
    check("stroke", p=p, rho=rho_value, kappa=kappa_value, gamma=gamma_value, t=time)
    period = float(T_value)
    tt = math.fmod(float(time), period)
    tt += period if tt < 0 else 0.0
    ph, rate = _stroke_function()(tt, float(kappa_value), float(rho_value), float(gamma_value), float(A_0_value), period)
    return float(ph), float(rate)
