"""The C backend's generation stages: printer, CSE programs, rewrites, J1 series, reproducibility."""
from __future__ import annotations

import os

import mpmath
import pytest
import sympy as sp

from c_library import GENERATED, ROOT
from flapsym.codegen.backends.c.printer import FlapsymCPrinter, real_literal
from flapsym.codegen.backends.c.program import BodyPrinter, Branch, Let, Program, check_equal
from flapsym.codegen.backends.c.regressor import additive_parts, linear_in_parameters
from flapsym.derivation.doman2009 import bessel_series

x, y, z = sp.symbols("x y z", real=True)


def c(expr) -> str:
    return FlapsymCPrinter().doprint(expr)


def test_pi_is_a_literal_and_never_m_pi():
    assert c(sp.pi * x) == "FLAPSYM_REAL(3.14159265358979323846)*x"
    assert "M_PI" not in c(sp.pi / 2 + sp.sin(sp.pi * x))


def test_numeric_factors_fold_into_one_literal():
    assert c(2 * sp.pi * x * y) == "FLAPSYM_REAL(6.28318530717958647693)*x*y"
    assert c(-x / 3) == "-FLAPSYM_REAL(0.333333333333333333333)*x"


def test_literals_suit_both_precisions():
    # FLAPSYM_REAL(x) pastes an f suffix in float: the literal must be a decimal floating constant
    for v in (sp.Integer(2), sp.Rational(1, 8), sp.Float("1e-5"), sp.Float("2.13"), sp.sqrt(2)):
        text = real_literal(v)
        inner = text[len("FLAPSYM_REAL("):-1]
        assert "." in inner or "e" in inner, text
        assert float(inner) == pytest.approx(float(v), rel=1e-20, abs=0)


def test_functions_are_precision_macros():
    assert c(sp.sin(x) + sp.cos(y)) in ("FLAPSYM_SIN(x) + FLAPSYM_COS(y)", "FLAPSYM_COS(y) + FLAPSYM_SIN(x)")
    assert c(sp.sqrt(x)) == "FLAPSYM_SQRT(x)"
    with pytest.raises(ValueError, match="no C implementation"):
        c(sp.gamma(x))


def test_powers_become_products_not_pow():
    bp = BodyPrinter()
    lines = bp.program(Program((), (x**3 + 1 / y**2, (x + y) ** 2)), ["r[0]", "r[1]"], level=0).lines
    text = "\n".join(lines)
    assert "pow" not in text.lower().replace("flapsym_pow", "")
    assert "x*x*x" in text
    assert "FLAPSYM_REAL(1.0)/(y*y)" in text
    # a non-symbol base gets a temporary: (x + y)**2 is t*t, not (x + y)*(x + y)
    assert "(x + y)*(x + y)" not in text


def test_cse_shares_subexpressions_and_places_them_in_the_case_that_needs_them():
    t = sp.Symbol("t", real=True)
    a, b = sp.symbols("a b", real=True)
    branch = Branch((a,), ((sp.Lt(t, 1), (sp.sin(x * y) * sp.sin(x * y),)), (sp.true, (sp.cos(x * y),))))
    lines = BodyPrinter().program(Program((branch,), (a + sp.sin(x * y),)), ["r[0]"], level=0).lines
    text = "\n".join(lines)
    # x*y is shared by both cases and the result: computed once, before the branch
    assert text.count("x*y") == 1
    assert text.index("x*y") < text.index("if (")
    # cos(x*y) is needed by the downstroke case only: inside it
    assert text.index("FLAPSYM_COS") > text.index("} else {")


def test_builds_share_the_steps_their_programs_share():
    # allocation: the two builds take E's entries from different programs, then eliminate alike; the
    # elimination, its guards and the stores are printed once, after the per-build entries
    src = (GENERATED / "src" / "doman2009.c").read_text()
    body = src[src.index("int flapsym_doman2009_allocation("):]
    body = body[:body.index("\n}\n")]
    assert body.count("#if FLAPSYM_COMPACT") == body.count("#endif")
    assert body.count("/* the nonzero entries of E */") == 2
    assert body.count("const flapsym_real q0 = ") == 1
    assert body.count("return FLAPSYM_ERR_SINGULAR;") == 3
    head = body[:body.index("const flapsym_real q0 = ")]
    assert head.rstrip().endswith("\n    ".join(f"flapsym_real {v}{k};" for k in range(3) for v in ("guard", "scale")))
    assert "flapsym_average_coefficients(p, " in head.split("#else")[0]
    assert "flapsym_average_coefficients(p, " not in head.split("#else")[1]


def test_check_equal_rejects_a_wrong_program():
    good = Program((Let((z,), (x + y,)),), (z * z,))
    check_equal(good, [(x + y) ** 2], "good")
    with pytest.raises(AssertionError):
        check_equal(Program((Let((z,), (x - y,)),), (z * z,)), [(x + y) ** 2], "wrong")


def test_additive_parts_and_linear_form():
    u1, u2, p1, p2 = sp.symbols("u1 u2 p1 p2", real=True)
    f = p1 * u1**2 + p2 * u1 + p1 * p2 * u2 / (u2 + 1)
    parts = additive_parts([f], [(u1,), (u2,)], [[(u1, 0)], [(u2, 0)]])
    assert sp.simplify(parts[0][0] - (p1 * u1**2 + p2 * u1)) == 0
    with pytest.raises(ValueError, match="not a sum"):
        additive_parts([u1 * u2], [(u1,), (u2,)], [[(u1, 0)], [(u2, 0)]])
    # two outputs sharing one basis function u1^2 + 2 u1: one basis function, not two monomials
    form = linear_in_parameters([p1 * (u1**2 + 2 * u1), p2 * (u1**2 + 2 * u1)], (u1,))
    assert len(form.basis) == 1
    assert sp.expand(form.coefficients[0, 0] * form.basis[0] - p1 * (u1**2 + 2 * u1)) == 0


def test_bessel_series_meets_its_stated_bounds():
    """Truncation below the unit roundoff, checked against mpmath's J1 at 40 digits over (0, 3]."""
    for precision, u in (("double", 2.0**-53), ("single", 2.0**-24)):
        series = bessel_series.series(precision)
        assert series.truncation_bound <= u
        worst = 0.0
        with mpmath.workdps(40):
            for k in range(1, 301):
                xv = mpmath.mpf(3) * k / 300
                y4 = xv * xv / 4
                s = sum(mpmath.mpf(cf) * y4**j for j, cf in enumerate(series.coefficients))
                exact = 2 * mpmath.besselj(1, xv) / xv
                worst = max(worst, float(abs(s - exact) / exact))
        assert worst <= u, (precision, worst)


def test_output_is_byte_identical_under_different_hash_seeds(derived):
    """Rendered in a fresh interpreter (the papers' libraries, their units and each vehicle's folded one):
    the c/ of the session's regeneration (conftest.py: the cached derivation of today's sources, else cold
    under seed 4242) equals generated/c file for file (so generated/c is also current, as `flapsym
    regenerate --check` requires). Another hash seed for certain: the wheel's cold regeneration in
    test_install, under seed 97 and another machine's floating point, writes the whole committed tree."""
    out = derived.tree / "c"
    fresh = sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file())
    assert fresh == sorted(p.relative_to(GENERATED) for p in GENERATED.rglob("*") if p.is_file())
    for rel in fresh:
        assert (out / rel).read_bytes() == (GENERATED / rel).read_bytes(), f"{rel} differs"


def test_generated_files_name_their_source_and_no_machine():
    for path in GENERATED.rglob("*"):
        if path.is_file():
            text = path.read_text()
            assert "Generated by flapsym" in text.splitlines()[0], path
            for leak in (str(ROOT), "/tmp/", "/home/", os.uname().nodename):
                assert leak not in text, (path, leak)
