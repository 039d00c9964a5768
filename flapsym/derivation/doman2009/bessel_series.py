"""The power series of J1 that every backend evaluates for doman2009's stroke amplitude A (0 < A <= A_MAX).

2 J1(x) / x = sum_k c_k y^k with y = x^2 / 4 and c_k = (-1)^k / (k! (k+1)!) (DLMF 10.2.2); the C backend
prints it by Estrin's scheme in y, the CasADi backend by Horner's rule in x^2 (coefficients c_k / 4^k). The
number of terms is the least N for which every omitted term together (bounded by a geometric series, the
term ratio being y / ((k+1)(k+2)) < 1 from k = 1 on when y <= 9/4) is below the unit roundoff times the
smallest value of 2 J1(x) / x on the declared domain A <= A_MAX (exports.py), which is its value at the
domain's end (it decreases on (0, 3.83)). J1 > 0 on the domain, so the allocation matrix keeps its rank
there.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import mpmath
import sympy as sp

from .exports import A_MAX  # the declared domain of A: 0 < A <= 3 rad

UNIT_ROUNDOFF = {"double": sp.Rational(1, 2**53), "single": sp.Rational(1, 2**24)}


@dataclass(frozen=True)
class Series:
    precision: str
    coefficients: tuple[sp.Rational, ...]  # c_0 .. c_{N-1} of 2 J1(x) / x in y = x^2 / 4
    truncation_bound: float  # relative to 2 J1(x_max) / x_max
    rounding_factor: float  # sum |c_k| y_max^k / (2 J1(x_max) / x_max): the rounding error's amplification


def coefficient(k: int) -> sp.Rational:
    return sp.Rational((-1) ** k, sp.factorial(k) * sp.factorial(k + 1))


@lru_cache(maxsize=None)
def series(precision: str) -> Series:
    u = UNIT_ROUNDOFF[precision]
    y_max = A_MAX**2 / 4
    with mpmath.workdps(40):
        x = mpmath.mpf(int(A_MAX))
        s_min = 2 * mpmath.besselj(1, x) / x
        n = 2
        while True:
            q = mpmath.mpf(y_max) / ((n + 1) * (n + 2))
            tail = abs(mpmath.mpf(coefficient(n)) * mpmath.mpf(y_max) ** n) / (1 - q)
            if tail <= mpmath.mpf(u) * s_min:
                break
            n += 1
        coeffs = tuple(coefficient(k) for k in range(n))
        rounding = sum(abs(mpmath.mpf(c)) * mpmath.mpf(y_max) ** k for k, c in enumerate(coeffs)) / s_min
        bound = float(tail / s_min)
    _check_against_sympy(coeffs)
    return Series(precision, coeffs, bound, float(rounding))


def _check_against_sympy(coeffs: tuple[sp.Rational, ...]) -> None:
    """The coefficients are those of SymPy's own series of besselj(1, x)."""
    x = sp.Symbol("x", positive=True)
    n = len(coeffs)
    ref = sp.series(sp.besselj(1, x), x, 0, 2 * n + 1).removeO()
    ours = sum(c * (x**2 / 4) ** k for k, c in enumerate(coeffs)) * x / 2
    if sp.expand(ref - ours) != 0:
        raise AssertionError("J1 series coefficients differ from SymPy's series of besselj(1, x)")
