"""Bessel J1 of a symbolic argument as a CasADi expression: CasADi has no Bessel functions.

The series is derivation/doman2009/bessel_series.py's, the one the C backend prints: J1(x) = (x/2) sum_k
c_k (x^2/4)^k, here with the coefficients of x^2k, c_k / 4^k, by Horner's rule in x^2. Its TERMS terms put
everything omitted below the unit roundoff (half an ulp) of J1(x)/(x/2) at X_MAX, the end of the declared
domain and the worst point (the terms grow with |x| while J1(x)/x falls); the series alternates with
decreasing terms there, so the error is below the first omitted term too. Outside the domain the expression
is NaN rather than a silently inaccurate number.
"""
from __future__ import annotations

from fractions import Fraction

import casadi as ca

from flapsym.derivation.doman2009 import bessel_series

# The stroke amplitude A is the argument in doman2009: the series serves its declared domain.
X_MAX = float(bessel_series.A_MAX)
HALF_ULP = float(bessel_series.UNIT_ROUNDOFF["double"])
TERMS = len(bessel_series.series("double").coefficients)


def _coefficient(k: int) -> Fraction:
    """The coefficient of x^2k: the series' c_k over 4^k, exactly."""
    c = bessel_series.coefficient(k)
    return Fraction(int(c.p), int(c.q) * 4**k)


# Correctly rounded doubles of the exact rational coefficients, highest power first for Horner.
COEFFICIENTS = tuple(float(_coefficient(k)) for k in reversed(range(TERMS)))


def besselj1(x: ca.SX) -> ca.SX:
    """J1(x) for |x| <= X_MAX, NaN elsewhere."""
    z = x * x
    acc = ca.SX(COEFFICIENTS[0])
    for c in COEFFICIENTS[1:]:
        acc = acc * z + c
    return ca.if_else(ca.fabs(x) <= X_MAX, 0.5 * x * acc, ca.SX(float("nan")))
