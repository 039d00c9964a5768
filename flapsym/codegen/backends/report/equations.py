"""Typeset SymPy forms for the report: long sums broken over lines, wide matrices listed entry by entry.

TeX does not break displays. The breaking is done here, on the expression tree, where a break reads well
(between terms, between factors, inside an integrand; SymPy's \\left( ... \\right) pairs cannot span
lines, so broken brackets use fixed sizes): each form becomes one or more displays, each a list of lines
that fit the text width by an estimate of their set width in em (tex_width.py). The template's
`\\fitline` macro shrinks any line the estimate got wrong, so it is scaled down rather than run off the page.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import sympy as sp
from sympy.core.function import _coeff_isneg

from .tex_width import width

# Line budget in em of the body font (10 pt): the text block is 45.5 em wide and \fitline shrinks
# lines wider than 43.5 em; the estimate errs by up to 15 %, so lines aim at 38 em.
LINE_BUDGET = 38.0
# The template indents continuation lines by \qquad.
CONTINUATION_INDENT = 2.0
# A matrix is listed entry by entry when set whole it would need shrinking below this factor.
MIN_MATRIX_SCALE = 0.75
# Taller matrices are set in blocks of rows, so that a display never exceeds about half a page.
MAX_MATRIX_ROWS = 12

_MARK = sp.Symbol("FLAPSYMBODY")  # placeholder for a sub-expression inside a printed wrapper


@dataclass
class Display:
    """One displayed equation: its lines, set with multline when there is more than one."""

    lines: list[str]


@dataclass
class Form:
    """A printed or derived form, ready for the template: the displays, and a remark such as
    'entries not listed are zero'."""

    displays: list[Display] = field(default_factory=list)
    remark: str = ""


# ------------------------------------------------------------------------------------ LaTeX of SymPy

# Each expression's LaTeX, printed once: breaking a formula into lines prints its pieces again and again
# as it measures them (about three times each). SymPy's == is structural (a Float of another precision,
# or an Integer, is another key), so equal expressions print alike.
_PRINTED: dict[Any, str] = {}


def latex(expr: Any) -> str:
    """sympy.latex in the catalogue's term order, with the characters that TeX would take as a comment
    or a parameter escaped (SymPy passes symbol names through unchanged), and integral limits set
    beside the sign rather than above and below it, which keeps broken lines short."""
    try:
        return _PRINTED[expr]
    except KeyError:
        tex = _PRINTED[expr] = _latex(expr)
        return tex
    except TypeError:  # unhashable (a mutable matrix)
        return _latex(expr)


def _latex(expr: Any) -> str:
    tex = sp.latex(expr, order="lex").replace(r"\int\limits", r"\int")
    return re.sub(r"(?<!\\)([%#$])", r"\\\1", tex)


def _wrap(template_expr: sp.Expr) -> tuple[str, str]:
    """The LaTeX before and after the placeholder in a printed wrapper such as an integral."""
    before, _, after = latex(template_expr).partition(latex(_MARK))
    return before, after


# ------------------------------------------------------------------------------------ breaking sums

@dataclass
class Piece:
    """A fragment of a formula after which a line may break; `cont` starts it when it begins a
    continuation line (a product broken between factors continues with a times sign)."""

    text: str
    cont: str = ""


def _bracket_size(inner_tex: str) -> str:
    """Fixed-size delimiters (they may open on one line and close on another): big enough for
    fractions and limits when there are any."""
    return "bigg" if ("\\frac" in inner_tex or "\\limits" in inner_tex) else "big"


def _around(parts: list[Piece], before: str, after: str) -> list[Piece]:
    parts = list(parts)
    parts[0] = Piece(before + parts[0].text, parts[0].cont)
    parts[-1] = Piece(parts[-1].text + after, parts[-1].cont)
    return parts


def _bracketed(expr: sp.Expr, budget: float, suffix: str = "") -> list[Piece]:
    parts = pieces(expr, budget)
    if len(parts) == 1:
        return [Piece(r"\left(" + parts[0].text + r"\right)" + suffix)]
    size = _bracket_size(latex(expr))
    return _around(parts, f"\\{size}l(", f"\\{size}r){suffix}")


def _sum_pieces(expr: sp.Add, budget: float) -> list[Piece]:
    """Terms with their signs in front, as SymPy orders and signs them."""
    out: list[Piece] = []
    for k, term in enumerate(expr.as_ordered_terms(order="lex")):
        negative = _coeff_isneg(term)
        if negative:
            term = -term
        parts = _bracketed(term, budget) if isinstance(term, sp.Add) else pieces(term, budget)
        sign = "- " if negative else ("" if k == 0 else "+ ")
        out += _around(parts, sign, "")
    return out


def _factor_pieces(factor: sp.Expr, budget: float) -> list[Piece]:
    """One factor of a product, bracketed as SymPy would, broken inside when it is long."""
    if isinstance(factor, sp.Add):
        parts = _bracketed(factor, budget)
    elif isinstance(factor, sp.Pow) and isinstance(factor.base, sp.Add) and factor.exp.is_Integer \
            and factor.exp > 0:
        parts = _bracketed(factor.base, budget, "^{%s}" % latex(factor.exp))
    else:
        parts = pieces(factor, budget)
    parts[0] = Piece(parts[0].text, r"\times ")
    return parts


def _product_pieces(expr: sp.Mul, budget: float) -> list[Piece]:
    """A product: the narrow factors over the denominator in front, as one fraction, then the wide
    factors each broken inside. When even that fraction is too wide: the narrow factors, the wide ones,
    then the denominator as a bracket to the power -1."""
    num, den = sp.fraction(expr)
    factors = list(num.as_ordered_factors()) if isinstance(num, sp.Mul) else [num]
    wide = [f for f in factors if width(latex(f)) > budget / 2]
    narrow = [f for f in factors if not any(f is w for w in wide)]
    front = sp.Mul(*narrow) / den
    out: list[Piece] = []
    tail: list[Piece] = []
    if front != 1 and width(latex(front)) <= budget:
        out.append(Piece(latex(front)))
    elif front != 1:
        for f in narrow:
            if f != 1:
                out += _factor_pieces(f, budget)
        if width(latex(1 / den)) <= budget:
            tail.append(Piece(latex(1 / den), r"\times "))
        else:
            tail += _around(_factor_pieces(den, budget) if not isinstance(den, sp.Mul)
                            else _bracketed(den, budget), "", "^{-1}")
            tail[0] = Piece(tail[0].text, r"\times ")
    for f in wide:
        out += _factor_pieces(f, budget)
    out += tail
    out[0] = Piece(out[0].text)
    return out


def pieces(expr: Any, budget: float = LINE_BUDGET) -> list[Piece]:
    """Fragments of expr whose concatenation sets expr; a line may break after any of them.

    Sums break between terms; products between factors and inside wide factors; integrals inside
    their integrand. Anything else, or anything that fits, is one fragment."""
    tex = latex(expr)
    if not isinstance(expr, sp.Basic) or width(tex) <= budget:
        return [Piece(tex)]
    if isinstance(expr, sp.Add):
        return _sum_pieces(expr, budget)
    if isinstance(expr, sp.Mul):
        if _coeff_isneg(expr):
            positive = -expr
            parts = _bracketed(positive, budget) if isinstance(positive, sp.Add) else pieces(positive, budget)
            return _around(parts, "- ", "")
        return _product_pieces(expr, budget)
    if isinstance(expr, sp.Integral):
        before, after = _wrap(sp.Integral(_MARK, *expr.limits))
        body = expr.function
        parts = _bracketed(body, budget) if isinstance(body, sp.Add) else pieces(body, budget)
        return _around(parts, before, after)
    if isinstance(expr, sp.Pow) and isinstance(expr.base, sp.Add) and expr.exp.is_Integer and expr.exp > 0:
        return _bracketed(expr.base, budget, "^{%s}" % latex(expr.exp))
    if isinstance(expr, sp.core.relational.Relational):
        # a = b: break either side; the relation starts the right-hand side
        relation = latex(expr.func(_MARK, _MARK, evaluate=False)).split(latex(_MARK))[1].strip()
        rhs = pieces(expr.rhs, budget)
        return pieces(expr.lhs, budget) + _around(rhs, relation + " ", "")
    return [Piece(tex)]


def break_lines(expr: Any, budget: float = LINE_BUDGET, lead: str = "") -> list[str]:
    """Pack the fragments of expr greedily into lines of at most `budget` em; `lead` (e.g. a label
    'x =') starts the first line. Continuation lines, indented by CONTINUATION_INDENT em in the
    template, get binary spacing when they start with a sign."""
    lines: list[str] = []
    current, filled = lead, False  # filled: the current line holds at least one fragment
    for piece in pieces(expr, budget - max(width(lead), CONTINUATION_INDENT)):
        candidate = (current + " " + piece.text).strip()
        if filled and width(candidate) > budget - (CONTINUATION_INDENT if lines else 0.0):
            lines.append(current.strip())
            current = (piece.cont + piece.text).strip()
        else:
            current = candidate
        filled = True
    lines.append(current.strip())
    return [("{}" + ln) if k > 0 and (ln[:1] in "+-" or ln.startswith("\\times")) else ln
            for k, ln in enumerate(lines)]


# ------------------------------------------------------------------------------------ whole forms

def _matrix_tex(rows: list[list[str]]) -> str:
    body = r" \\ ".join(" & ".join(r) for r in rows)
    return r"\left[\begin{matrix}" + body + r"\end{matrix}\right]"


def _entry_label(i: int, j: int | None) -> str:
    index = f"{i + 1}" if j is None else f"{i + 1},{j + 1}"
    return r"\bigl[\,\cdot\,\bigr]_{" + index + "} = "


def typeset(obj: Any, budget: float = LINE_BUDGET) -> Form:
    """A printed or derived form (SymPy expression or matrix) as displays that fit the page."""
    if isinstance(obj, sp.MatrixBase):
        return _typeset_matrix(sp.Matrix(obj), budget)
    return Form([Display(break_lines(obj, budget))])


def _typeset_matrix(mat: sp.Matrix, budget: float) -> Form:
    rows, cols = mat.shape
    cells = [[latex(mat[i, j]) for j in range(cols)] for i in range(rows)]
    whole = width(_matrix_tex(cells))
    if whole <= budget / MIN_MATRIX_SCALE:
        # fits, perhaps shrunk a little by \fitline; tall ones in blocks of rows
        blocks = -(-rows // MAX_MATRIX_ROWS)
        per = -(-rows // blocks)
        displays = []
        for start in range(0, rows, per):
            lead = "" if blocks == 1 else r"\text{rows %d--%d:}\quad " % (start + 1, min(start + per, rows))
            displays.append(Display([lead + _matrix_tex(cells[start:start + per])]))
        return Form(displays)
    displays = []
    zeros = 0
    for i in range(rows):
        for j in range(cols):
            if mat[i, j] == 0:
                zeros += 1
                continue
            label = _entry_label(i, None if cols == 1 else j)
            displays.append(Display(break_lines(mat[i, j], budget, lead=label)))
    remark = f"The ${rows} \\times {cols}$ matrix entry by entry"
    remark += "; entries not listed are zero." if zeros else "."
    return Form(displays, remark)
