"""A C99 printer for flapsym_real code that compiles in double or in float without promotion.

Literals print as FLAPSYM_REAL(1.5) (a float literal `1.5f` under FLAPSYM_SINGLE_PRECISION), pi and
other exact constants as 21-digit literals (strict C99 has no M_PI), functions as FLAPSYM_SIN(x) etc.
(sinf under FLAPSYM_SINGLE_PRECISION), integer powers as products (the caller applies SymPy's
expand-pow optimisation), and the numeric factors of a product folded into one literal. An operand of
a binary operator that is itself a binary operation is parenthesised (`a + (b*c)`, `(x < y)` in a
logical operation: MISRA C:2012 rule 12.1); `operand` does the same for the generator's own C text.
"""
from __future__ import annotations

import mpmath
import sympy as sp
from sympy.codegen.rewriting import create_expand_pow_optimization, optimize
from sympy.printing.c import C99CodePrinter
from sympy.printing.precedence import PRECEDENCE

# SymPy function name -> macro of include/flapsym/real.h
MATH_MACROS = {
    "sin": "FLAPSYM_SIN", "cos": "FLAPSYM_COS", "tan": "FLAPSYM_TAN", "atan2": "FLAPSYM_ATAN2",
    "exp": "FLAPSYM_EXP", "log": "FLAPSYM_LOG", "Abs": "FLAPSYM_FABS", "atan": "FLAPSYM_ATAN",
}

# Static helpers of src/<paper>.c, by the SymPy construct they implement.
HELPERS = {"Mod": "flapsym_wrap", "besselj1": "flapsym_bessel_j1"}

HANDLED = ("besselj", "Mod", "Max", "Piecewise")  # printed by the methods below
LITERAL_DIGITS = 21  # enough that the compiler's correctly rounded conversion is the nearest double


def binary(text: str) -> bool:
    """True when C text is a binary or conditional operation at its top level (outside every parenthesis
    and bracket; a leading sign or `!` is unary, `->` a member access)."""
    depth = 0
    for k, ch in enumerate(text):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif depth == 0 and k > 0 and ch in "+-*/%<>=!&|^?":
            if text.startswith("->", k) or (ch == ">" and text[k - 1] == "-"):
                continue
            return True
    return False


def operand(text: str) -> str:
    """C text as the operand of a binary operator: parenthesised when it is a binary operation itself."""
    return f"({text})" if binary(text) else text


def real_literal(value: sp.Expr) -> str:
    """A decimal C literal (wrapped in FLAPSYM_REAL) for a real number that SymPy can evaluate."""
    value = sp.sympify(value)
    if value.is_Float:
        text = repr(float(value))  # the shortest string that round-trips the double
    else:
        with mpmath.workdps(LITERAL_DIGITS + 10):
            text = mpmath.nstr(mpmath.mpf(sp.N(value, LITERAL_DIGITS + 10)), LITERAL_DIGITS,
                               min_fixed=-4, max_fixed=LITERAL_DIGITS)
    if text.startswith("-"):
        return "-" + real_literal(-value)
    if "e" in text and "." not in text.split("e")[0]:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}.0e{exponent}"
    elif "." not in text and "e" not in text:
        text += ".0"
    if text in ("inf", "nan") or not text[0].isdigit():
        raise ValueError(f"not a finite real literal: {value}")
    return f"FLAPSYM_REAL({text})"


def optimize_reciprocal(expr: sp.Expr) -> sp.Expr:
    """An expression formed here (a quotient) as a program's are printed: integer powers as products."""
    return optimize(expr, [create_expand_pow_optimization(16)])


class FlapsymCPrinter(C99CodePrinter):
    """Prints one expression; `helpers_used` collects the static helpers it called for."""

    printmethod = "_flapsym_ccode"

    def __init__(self, settings=None):
        super().__init__(settings or {})
        self.known_functions = dict(MATH_MACROS)
        self.helpers_used: set[str] = set()

    def _print(self, expr, **kwargs):
        # any constant subexpression (2*pi, sqrt(2), sin(1)) becomes one literal, folded here in 21 digits
        if isinstance(expr, sp.Expr) and expr.is_number and not expr.is_Integer:
            return real_literal(expr)
        if isinstance(expr, sp.Function) and type(expr).__name__ not in self.known_functions \
                and type(expr).__name__ not in HANDLED:
            raise ValueError(f"no C implementation for the function {type(expr).__name__} in {expr}")
        return super()._print(expr, **kwargs)

    # -- numbers: one literal each, never M_PI or pow
    def _print_Integer(self, expr):
        return real_literal(expr)

    def _print_Rational(self, expr):
        return real_literal(expr)

    def _print_Float(self, expr):
        return real_literal(expr)

    def _print_NumberSymbol(self, expr):
        return real_literal(expr)

    _print_Pi = _print_NumberSymbol
    _print_Exp1 = _print_NumberSymbol

    def _print_Infinity(self, expr):
        raise ValueError("infinity in a generated expression")

    _print_NegativeInfinity = _print_Infinity
    _print_NaN = _print_Infinity
    _print_ComplexInfinity = _print_Infinity

    # -- products and powers
    def _print_Mul(self, expr):
        coeff = sp.Integer(1)
        num, den = [], []
        for arg in expr.args:
            if arg.is_number:
                coeff *= arg
            elif arg.is_Pow and arg.exp.is_Rational and arg.exp.is_negative:
                den.append(arg.base if arg.exp == -1 else sp.Pow(arg.base, -arg.exp, evaluate=False))
            else:
                num.append(arg)
        sign = ""
        if coeff.is_negative:
            sign, coeff = "-", -coeff
        prec = PRECEDENCE["Mul"]
        factors = [] if coeff == 1 and num else [self._print(coeff)]
        factors += [self.parenthesize(a, prec) for a in num]
        text = "*".join(factors)
        if len(den) == 1:
            text += "/" + self.parenthesize(den[0], prec + 1)
        elif den:
            text += "/(" + "*".join(self.parenthesize(d, prec) for d in den) + ")"
        return sign + text

    def _print_Pow(self, expr):
        base, exp = expr.base, expr.exp
        if exp == sp.Rational(1, 2):
            return f"FLAPSYM_SQRT({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"FLAPSYM_REAL(1.0)/FLAPSYM_SQRT({self._print(base)})"
        if exp == -1:
            return f"FLAPSYM_REAL(1.0)/{self.parenthesize(base, PRECEDENCE['Mul'] + 1)}"
        if exp.is_Integer and exp > 1:
            # expand-pow left this one (its base is not a symbol): still no pow() call
            return "*".join([self.parenthesize(base, PRECEDENCE["Mul"])] * int(exp))
        if exp.is_Integer and exp < -1:
            return "FLAPSYM_REAL(1.0)/(" + "*".join([self.parenthesize(base, PRECEDENCE["Mul"])] * int(-exp)) + ")"
        return f"FLAPSYM_POW({self._print(base)}, {self._print(exp)})"

    def _print_Add(self, expr, order=None):
        # lead with a positive term where there is one: omega - delta, not -delta + omega (a negation)
        terms = list(self._as_ordered_terms(expr, order=order))
        positive = [t for t in terms if not t.could_extract_minus_sign()]
        if positive and terms[0].could_extract_minus_sign():
            terms.remove(positive[0])
            terms.insert(0, positive[0])
        prec = PRECEDENCE["Add"]
        text = operand(self.parenthesize(terms[0], prec))
        for t in terms[1:]:
            if t.could_extract_minus_sign():
                text += " - " + operand(self.parenthesize(-t, prec))
            else:
                text += " + " + operand(self.parenthesize(t, prec))
        return text

    def _print_Relational(self, expr):
        return f"{operand(self._print(expr.lhs))} {expr.rel_op} {operand(self._print(expr.rhs))}"

    def _print_And(self, expr):
        return " && ".join(operand(self._print(a)) for a in expr.args)

    def _print_Or(self, expr):
        return " || ".join(operand(self._print(a)) for a in expr.args)

    def _print_UnevaluatedExpr(self, expr):
        return self.parenthesize(expr.args[0], PRECEDENCE["Mul"]) if expr.args[0].is_Add else self._print(expr.args[0])

    # -- helpers and functions
    def _print_Mod(self, expr):
        # the helper takes the quotient a/b as well, simplified: (omega/(2 pi)) t is a product where
        # t/(2 pi/omega) would wait for a division
        self.helpers_used.add("Mod")
        a, b = (e.replace(lambda x: isinstance(x, sp.UnevaluatedExpr), lambda x: x.args[0]) for e in expr.args)
        quotient = optimize_reciprocal(a / b)  # without expand-pow's unevaluated products
        return f"{HELPERS['Mod']}({self._print(expr.args[0])}, {self._print(expr.args[1])}, {self._print(quotient)})"

    def _print_besselj(self, expr):
        order, arg = expr.args
        if order != 1:
            raise ValueError(f"only J1 is implemented in C, got {expr}")
        self.helpers_used.add("besselj1")
        return f"{HELPERS['besselj1']}({self._print(arg)})"

    def _print_Function(self, expr):
        name = type(expr).__name__
        if name not in self.known_functions:
            raise ValueError(f"no C implementation for the function {name} in {expr}")
        return super()._print_Function(expr)

    def _print_Max(self, expr):
        args = [self._print(a) for a in expr.args]
        text = args[-1]
        for a in reversed(args[:-1]):
            text = f"FLAPSYM_FMAX({a}, {text})"
        return text

    def _print_Piecewise(self, expr):
        raise ValueError("Piecewise must be lifted into branches before printing")

    def _print_Symbol(self, expr):
        return expr.name
