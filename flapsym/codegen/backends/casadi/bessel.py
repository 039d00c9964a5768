"""Bessel J1 of a symbolic argument as a CasADi expression: CasADi has no Bessel functions.

J1(x) = (x/2) sum_k (-x^2/4)^k / (k! (k+1)!) (DLMF 10.2.2), truncated after TERMS terms and evaluated
by Horner's rule in x^2. On |x| <= X_MAX the series alternates with decreasing terms, so the truncation
error is below the first omitted term; TERMS is the least count that puts that term under half an ulp
of J1 at x = X_MAX, the worst point (the term grows with |x| while J1(x)/x falls). Outside the domain
the expression is NaN rather than a silently inaccurate number.
"""
from __future__ import annotations

from fractions import Fraction
from math import factorial

import casadi as ca
import mpmath

from flapsym.derivation.doman2009.exports import A_MAX  # the declared domain of A, J1's argument

# The stroke amplitude A is the argument in doman2009: the series serves its declared domain.
X_MAX = float(A_MAX)
HALF_ULP = 2.0**-53


def _coefficient(k: int) -> Fraction:
    return Fraction((-1) ** k, 4**k * factorial(k) * factorial(k + 1))


def _term_count() -> int:
    with mpmath.workdps(40):
        j1_over_half_x = mpmath.besselj(1, X_MAX) / (X_MAX / 2)
        k = 1
        while abs(_coefficient(k)) * mpmath.mpf(X_MAX) ** (2 * k) >= HALF_ULP * j1_over_half_x:
            k += 1
        return k


TERMS = _term_count()
# Correctly rounded doubles of the exact rational coefficients, highest power first for Horner.
COEFFICIENTS = tuple(float(_coefficient(k)) for k in reversed(range(TERMS)))


def besselj1(x: ca.SX) -> ca.SX:
    """J1(x) for |x| <= X_MAX, NaN elsewhere."""
    z = x * x
    acc = ca.SX(COEFFICIENTS[0])
    for c in COEFFICIENTS[1:]:
        acc = acc * z + c
    return ca.if_else(ca.fabs(x) <= X_MAX, 0.5 * x * acc, ca.SX(float("nan")))
