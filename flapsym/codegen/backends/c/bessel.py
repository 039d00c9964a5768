"""J1 of a runtime argument for C: the series of derivation/doman2009/bessel_series.py by Estrin's scheme."""
from __future__ import annotations

from flapsym.derivation.doman2009 import bessel_series

from .printer import real_literal


def _estrin(coefficients) -> tuple[list[str], str]:
    """Estrin's scheme for sum_k c_k y^k: pairs c_k + c_{k+1} y, then pairs of those with y^2, y^4, ...
    The tree is ceil(log2 N) levels deep, where Horner's chain is N multiply-adds long, so the evaluation
    waits far less on each previous rounding. Returns (the powers' declarations, the sum)."""
    def plus(a: str, b: str, power: str) -> str:
        return f"({a} - ({b[1:]}*{power}))" if b.startswith("-") else f"({a} + ({b}*{power}))"

    terms = [plus(real_literal(a), real_literal(b), "y") for a, b in zip(coefficients[::2], coefficients[1::2])]
    if len(coefficients) % 2:
        terms.append(real_literal(coefficients[-1]))
    powers, power, level = [], "y", 1
    while len(terms) > 1:
        level *= 2
        powers.append(f"const flapsym_real y{level} = {power}*{power};")
        power = f"y{level}"
        pairs = [plus(a, b, power) for a, b in zip(terms[::2], terms[1::2])]
        terms = pairs + ([terms[-1]] if len(terms) % 2 else [])
    text = terms[0]
    return powers, text[1:-1] if text.startswith("(") and text.endswith(")") else text


def bessel_context() -> dict:
    """What the templates print of flapsym_bessel_j1, in double and in float: the terms by Estrin's scheme
    and the bounds the comment states."""
    out = {"x_max": int(bessel_series.A_MAX)}
    for precision, key in (("double", "double"), ("single", "single")):
        sr = bessel_series.series(precision)
        powers, text = _estrin(sr.coefficients)
        n = len(sr.coefficients)
        out[key] = {"terms": n, "bound": f"{sr.truncation_bound:.1e}", "rounding": f"{sr.rounding_factor:.1f}",
                    "powers": powers, "sum": text,
                    # term k meets ceil(log2 N) additions and, through its multiplications and the squarings
                    # that formed its powers, k further roundings
                    "steps": n - 1 + (n - 1).bit_length()}
    return out
