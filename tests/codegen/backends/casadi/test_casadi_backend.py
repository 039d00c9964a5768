"""The CasADi backend: the translator node by node, the saved functions against the SymPy model, AD
against symbolic and finite-difference Jacobians, determinism, loading without flapsym, CasADi's C."""
from __future__ import annotations

import importlib.util
import json
import math
import random
import subprocess
import sys
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable
from pathlib import Path

import casadi as ca
import mpmath
import numpy as np
import pytest
import sympy as sp

from flapsym.derivation import flight as rigid, papers
from flapsym.codegen.backends import casadi as casadi_backend
from flapsym.codegen.backends.casadi import bessel, translator
from flapsym.codegen.backends.casadi.functions import Component, FunctionSpec, Input, Output, build
from flapsym.derivation.doman2009 import exports as doman_exports
from flapsym.codegen.backends.casadi.translator import Translator, UnmappedSymbol, UnsupportedNode
from flapsym.derivation.doman2009 import sampling
from flapsym.derivation.doman2009 import symbols as s
from flapsym.derivation.schenato2003 import exports as schenato_exports
from flapsym.derivation.schenato2003 import sampling as schenato_sampling
from flapsym.derivation.schenato2003 import symbols as sch
from conftest import require_tool

ROOT = Path(__file__).resolve().parents[4]
GENERATED = ROOT / "generated" / "casadi"
# Every function of every paper with CasADi specs, by function name (doman2009_average_wrench, ...).
SPECS = {spec.function_name: spec for paper in papers.names()
         for spec in casadi_backend.specs_of(paper)}
PAPERS = sorted(papers.names())
DIGITS = 30

# The saved functions evaluate the translated closed forms in double: a few ulps per operation on
# expressions of about a thousand operations, with mild cancellation, stays well inside 1e-12 of the
# natural scale (the largest entry of the same unit in the same output) while a wrong term would not.
MODEL_TOLERANCE = 1e-12
# CasADi's AD differentiates the same double computation: the Jacobian carries the rounding of the
# function through one more chain rule, so 1e-10 of the natural scale.
AD_TOLERANCE = 1e-10
# Central differences with a step of 1e-5 of each input's distance to the nearest pole of the averages
# (doman2009: omega - 2 |delta|, the poles at delta = omega / 2; schenato2003: min(rho, 1 - rho), and
# 1 + kappa and 1 for the polynomial and trigonometric kappa and gamma): truncation (h/distance)^2 ~ 1e-10
# and rounding eps/(h/distance) ~ 1e-11, so 1e-7 of the natural scale leaves a wide margin.
FD_TOLERANCE = 1e-7
FD_STEP = 1e-5


# --------------------------------------------------------------------------------------------- translator

x, y, z = sp.symbols("x y z", real=True)
X, Y, Z = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("z")
SYMBOLS = {x: X, y: Y, z: Z}

# (node type under test, expression, point): each claimed node type at a point inside its real domain.
NODE_CASES = [
    (sp.Add, x + y - z, (0.3, -1.7, 2.5)),
    (sp.Mul, x * y / z, (0.3, -1.7, 2.5)),
    (sp.Pow, x**3, (0.7, 0, 0)),
    (sp.Pow, x**-2, (0.7, 0, 0)),
    (sp.Pow, sp.sqrt(x), (0.7, 0, 0)),
    (sp.Pow, 1 / sp.sqrt(x), (0.7, 0, 0)),
    (sp.Pow, x ** sp.Rational(3, 2), (0.7, 0, 0)),
    (sp.Pow, x ** sp.Rational(-5, 2), (0.7, 0, 0)),
    (sp.Pow, x ** sp.Rational(1, 3), (0.7, 0, 0)),
    (sp.Pow, x ** sp.Float(2.25), (0.7, 0, 0)),
    (sp.Pow, x**y, (0.7, 1.3, 0)),
    (sp.sin, sp.sin(x), (0.7, 0, 0)),
    (sp.cos, sp.cos(x), (0.7, 0, 0)),
    (sp.tan, sp.tan(x), (0.7, 0, 0)),
    (sp.asin, sp.asin(x), (0.7, 0, 0)),
    (sp.acos, sp.acos(x), (0.7, 0, 0)),
    (sp.atan, sp.atan(x), (0.7, 0, 0)),
    (sp.sinh, sp.sinh(x), (0.7, 0, 0)),
    (sp.cosh, sp.cosh(x), (0.7, 0, 0)),
    (sp.tanh, sp.tanh(x), (0.7, 0, 0)),
    (sp.exp, sp.exp(x), (0.7, 0, 0)),
    (sp.log, sp.log(x), (0.7, 0, 0)),
    (sp.Abs, sp.Abs(x), (-0.7, 0, 0)),
    (sp.sign, sp.sign(x), (-0.7, 0, 0)),
    (sp.floor, sp.floor(x), (-0.7, 0, 0)),
    (sp.ceiling, sp.ceiling(x), (-0.7, 0, 0)),
    (sp.atan2, sp.atan2(y, x), (-0.7, -0.2, 0)),
    (sp.Min, sp.Min(x, y, z), (0.3, -1.7, 2.5)),
    (sp.Max, sp.Max(x, y, z), (0.3, -1.7, 2.5)),
    (sp.Mod, sp.Mod(x, y), (-2.5, 0.7, 0)),  # SymPy's sign convention: that of the divisor
    (sp.besselj, sp.besselj(1, x), (2.9, 0, 0)),
    (sp.Piecewise, sp.Piecewise((x, x < y), (y**2, True)), (0.3, -1.7, 0)),
    (sp.StrictLessThan, sp.Piecewise((1, x < y), (0, True)), (0.3, 0.3, 0)),
    (sp.LessThan, sp.Piecewise((1, x <= y), (0, True)), (0.3, 0.3, 0)),
    (sp.StrictGreaterThan, sp.Piecewise((1, x > y), (0, True)), (0.3, 0.3, 0)),
    (sp.GreaterThan, sp.Piecewise((1, x >= y), (0, True)), (0.3, 0.3, 0)),
    (sp.Equality, sp.Piecewise((1, sp.Eq(x, y)), (0, True)), (0.3, 0.3, 0)),
    (sp.Unequality, sp.Piecewise((1, sp.Ne(x, y)), (0, True)), (0.3, 0.3, 0)),
    (sp.And, sp.Piecewise((1, (x < y) & (y < z)), (0, True)), (0.3, 0.5, 0.4)),
    (sp.Or, sp.Piecewise((1, (x < y) | (y < z)), (0, True)), (0.3, 0.5, 0.4)),
    (sp.Not, sp.Piecewise((1, sp.Not(x < y)), (0, True)), (0.3, 0.5, 0)),
    (sp.Integer, x + 7, (0.3, 0, 0)),
    (sp.Rational, x + sp.Rational(1, 3), (0.3, 0, 0)),
    (sp.Float, x + sp.Float("0.1"), (0.3, 0, 0)),
    (sp.pi, x + sp.pi, (0.3, 0, 0)),
    (sp.E, x * sp.E, (0.3, 0, 0)),
    (sp.besselj(1, 2), x * sp.besselj(1, 2), (0.3, 0, 0)),  # a special-function value: a constant
]


def _evaluate(expr: sp.Expr, point) -> float:
    fn = ca.Function("f", [X, Y, Z], [Translator(SYMBOLS).matrix(expr)])
    return float(fn(*point))


def _reference(expr: sp.Expr, point) -> float:
    return float(sp.N(expr.subs({x: point[0], y: point[1], z: point[2]}), DIGITS))


@pytest.mark.parametrize("node, expr, point", NODE_CASES, ids=[f"{i}-{getattr(c[0], '__name__', c[0])}"
                                                             for i, c in enumerate(NODE_CASES)])
def test_translator_node_matches_sympy(node, expr, point):
    # 4 ulps of the value: each case is one or two correctly rounded libm operations.
    ref = _reference(expr, point)
    assert _evaluate(expr, point) == pytest.approx(ref, rel=4 * 2.0**-52, abs=1e-300)


def test_node_cases_cover_every_dispatched_type():
    covered = {c[0] for c in NODE_CASES}
    claimed = set(translator._UNARY) | set(translator._RELATIONAL) | {
        sp.Add, sp.Mul, sp.Pow, sp.atan2, sp.Min, sp.Max, sp.Mod, sp.besselj, sp.Piecewise,
        sp.And, sp.Or, sp.Not}
    assert claimed <= covered, claimed - covered


def test_piecewise_conditions_choose_the_right_piece():
    pw = sp.Piecewise((x, x < -1), (y, x <= 1), (z, True))
    for point, expected in (((-2.0, 5.0, 7.0), -2.0), ((1.0, 5.0, 7.0), 5.0), ((1.5, 5.0, 7.0), 7.0)):
        assert _evaluate(pw, point) == expected


def test_piecewise_without_a_true_piece_is_nan_where_no_condition_holds():
    pw = sp.Piecewise((x, x < 0))
    assert math.isnan(_evaluate(pw, (0.5, 0, 0)))
    assert _evaluate(pw, (-0.5, 0, 0)) == -0.5


def test_piecewise_masks_the_branch_not_taken():
    pw = sp.Piecewise((1 / x, x > 0), (sp.log(-x) * 0 + 3, True))
    assert _evaluate(pw, (0.0, 0, 0)) == 3.0


def test_unsupported_node_is_named():
    with pytest.raises(UnsupportedNode, match="gamma"):
        Translator(SYMBOLS)(sp.gamma(x))
    with pytest.raises(UnsupportedNode, match="besselj of order 0"):
        Translator(SYMBOLS)(sp.besselj(0, x))


def test_unmapped_symbol_is_named():
    with pytest.raises(UnmappedSymbol, match="symbol w is not an input"):
        Translator(SYMBOLS)(x + sp.Symbol("w"))


def test_complex_constant_is_refused():
    with pytest.raises(ValueError, match="not a finite real number"):
        Translator(SYMBOLS)(x + sp.sqrt(-2))


def test_equal_subtrees_share_one_node():
    tr = Translator(SYMBOLS)
    assert ca.is_equal(tr(sp.sin(x * y)), tr(sp.sin(x * y)))
    fn = ca.Function("f", [X, Y], [tr(sp.sin(x * y) + sp.cos(sp.sin(x * y)))])
    assert fn.n_instructions() == 2 + 4 + 1  # inputs, product, sin, cos, sum, output


def test_build_refuses_an_output_of_the_wrong_shape():
    pair = Output("pair", lambda: sp.Matrix([x, y, x * y]), (Component("a", "m"), Component("b", "m")),
                  "declared 2x1, built 3x1")
    spec = FunctionSpec("demo", "wrong", (Input("v", (x, y), ("m", "m"), "two lengths"),), (pair,),
                        "a spec whose output shape is wrong", "none")
    with pytest.raises(ValueError, match=r"output pair has shape \(3, 1\), spec says \(2, 1\)"):
        build(spec)


def test_build_names_inputs_and_outputs():
    spec = FunctionSpec("demo", "norm", (Input("v", (x, y), ("m", "m"), "two lengths"),),
                        (Output("r", lambda: sp.sqrt(x**2 + y**2), (Component("r", "m"),), "length"),),
                        "Euclidean length", "none")
    fn = build(spec)
    assert (fn.name(), fn.name_in(), fn.name_out()) == ("demo_norm", ["v"], ["r"])
    assert float(fn(v=[3.0, 4.0])["r"]) == 5.0


# ----------------------------------------------------------------------------------------- J1 series

def test_besselj1_series_accurate_to_double_on_its_domain():
    # The truncation bound is half an ulp; Horner's rounding with the series' mild cancellation at
    # |x| = 3 (sum of |terms| / |J1| ~ 12) stays below 2e-15 relative.
    fn = ca.Function("j1", [X], [bessel.besselj1(X)])
    xs = np.concatenate([np.linspace(-bessel.X_MAX, bessel.X_MAX, 4001),
                         np.geomspace(1e-200, bessel.X_MAX, 400)])
    values = np.array(fn(xs[None, :])).ravel()
    with mpmath.workdps(DIGITS):
        worst = max(abs(v - float(mpmath.besselj(1, xv))) / abs(float(mpmath.besselj(1, xv)))
                    for v, xv in zip(values, xs) if xv != 0)
    assert worst < 2e-15
    assert float(fn(0.0)) == 0.0


def test_besselj1_series_is_nan_outside_its_domain():
    fn = ca.Function("j1", [X], [bessel.besselj1(X)])
    assert math.isnan(float(fn(bessel.X_MAX * (1 + 1e-12))))
    assert math.isnan(float(fn(-4.0)))


def test_besselj1_term_count_is_the_least_that_meets_the_bound():
    last = abs(bessel._coefficient(bessel.TERMS - 1)) * bessel.X_MAX ** (2 * (bessel.TERMS - 1))
    assert last >= bessel.HALF_ULP * float(mpmath.besselj(1, bessel.X_MAX)) / (bessel.X_MAX / 2)


# ------------------------------------------------------------------------ saved functions vs the model

@lru_cache(maxsize=None)
def saved(name: str) -> ca.Function:
    path = GENERATED / SPECS[name].file_name
    if not path.exists():
        pytest.fail(f"{path} missing: run `flapsym regenerate`")
    return ca.Function.load(str(path))


@lru_cache(maxsize=None)
def reference(name: str):
    """mpmath evaluators of the model's expressions, one per output, over all the inputs' symbols."""
    spec = SPECS[name]
    args = [sym for port in spec.inputs for sym in port.symbols]
    matrices = []
    for out in spec.outputs:
        expr = out.expression()
        matrices.append(expr if isinstance(expr, sp.MatrixBase) else sp.Matrix([[expr]]))
    # t mod T written out: SymPy's Python printer drops the parentheses of a Mod inside some products
    # (a*t % T/b, which Python reads as ((a*t) % T)/b; SymPy issue 30389)
    return [sp.lambdify(args, m.replace(sp.Mod, lambda a, b: a - b * sp.floor(a / b)), "mpmath") for m in matrices]


@dataclass(frozen=True)
class Points:
    """Admissible points of one paper's functions, and how to difference its wrench there."""

    inputs: Callable[[random.Random], dict[str, list[float]]]  # a value of every input its functions take
    input_steps: Callable[[dict], np.ndarray]  # central-difference steps in u (see FD_STEP)
    periods: Callable[[dict], list[float]]  # each wing's wingbeat
    switch_times: Callable[[dict], list[float]]  # each wing's half-stroke switch within its wingbeat
    time_step: Callable[[dict], float]  # a central-difference step in t: FD_STEP over the fastest phase rate


def doman2009_inputs(rng: random.Random) -> dict[str, list[float]]:
    """An admissible value of every input of every doman2009 function."""
    params = sampling.lumped(rng)
    params[s.A] = rng.uniform(0.05, bessel.X_MAX)  # the whole domain of the J1 series
    u = [*sampling.wing_inputs(rng), *sampling.wing_inputs(rng)]
    period = 2 * math.pi / min(u[0], u[2])  # t over a few wingbeats of the slower wing, before and after 0
    values = {"p": [params[sym] for sym in s.PARAMS], "u": u, "t": [rng.uniform(-2.0, 6.0) * period],
              "m": [math.exp(rng.uniform(math.log(2e-5), math.log(2e-3)))], "g": [9.80665],
              "omega_0": [sampling.wing_inputs(rng)[0]], "omega": [u[0]], "delta": [u[1]]}
    # from a generator of its own, so the other inputs' draws stay as they were
    geo = {**sampling.geometry(random.Random(repr(u))), **params}
    return {**values, "geometry": [geo[q.symbol] for q in doman_exports.GEOMETRY.fields],
            "body": _body(values["m"][0], params[s.y_cp], repr(u))}


def _body(mass: float, length: float, seed: str) -> list[float]:
    """A positive definite body of the sampled mass (the hover linearisation's), from a generator of its
    own so that the other inputs' draws stay as they were."""
    body = rigid.random_body(random.Random("body" + seed), mass, length)
    return [body[q.symbol] for q in rigid.BODY.fields]


def _doman2009_wings(values):
    u = values["u"]
    return (u[0], u[1]), (u[2], u[3])


def _doman2009_steps(values) -> np.ndarray:
    margins = [w - 2 * abs(d) for w, d in _doman2009_wings(values)]
    return FD_STEP * np.array([margins[0], margins[0], margins[1], margins[1]])


def _doman2009_phase_rate(values) -> float:
    """The phase runs at omega - delta on the upstroke, omega (omega - delta) / (omega - 2 delta) on the
    downstroke."""
    return max(max(w - d, w * (w - d) / (w - 2 * d)) for w, d in _doman2009_wings(values))


DOMAN2009 = Points(
    inputs=doman2009_inputs, input_steps=_doman2009_steps,
    periods=lambda v: [2 * math.pi / w for w, _ in _doman2009_wings(v)],
    switch_times=lambda v: [math.pi / (w - d) for w, d in _doman2009_wings(v)],
    time_step=lambda v: FD_STEP / _doman2009_phase_rate(v),
)


def schenato2003_inputs(rng: random.Random) -> dict[str, list[float]]:
    """An admissible value of every input of every schenato2003 function."""
    params = {**schenato_sampling.lumped(rng), **schenato_sampling.thorax(rng)}
    u = [*schenato_sampling.wing(rng), *schenato_sampling.wing(rng)]  # (rho, kappa, gamma) of each wing
    params[sch.A_0] = rng.uniform(0.05, math.pi / 2)  # A_0's whole declared domain
    geometry = {sch.rho_a: rng.uniform(0.5, 2.0), sch.C: rng.uniform(1.0, 5.0), sch.A_w: rng.uniform(1e-5, 1e-4),
                **params}
    return {"p": [params[sym] for sym in sch.PARAMS], "u": u, "t": [rng.uniform(-2.0, 6.0) * params[sch.T]],
            "m": [math.exp(rng.uniform(math.log(2e-5), math.log(2e-3)))], "g": [9.80665],
            "rho": [u[0]], "kappa": [u[1]], "gamma": [u[2]],
            "geometry": [geometry[q.symbol] for q in schenato_exports.GEOMETRY.fields],
            "body": _body(2e-4, params[sch.L], repr(u))}


def _schenato2003_wings(values):
    u = values["u"]
    return (u[0], u[1], u[2]), (u[3], u[4], u[5])


def _schenato2003_steps(values) -> np.ndarray:
    return FD_STEP * np.array([d for rho, kappa, _ in _schenato2003_wings(values)
                               for d in (min(rho, 1 - rho), 1 + kappa, 1.0)])


def _schenato2003_phase_rate(values) -> float:
    """|phidot| = 2 A_0 (1 + kappa) / (rho T) on the downstroke, / ((1 - rho) T) on the upstroke."""
    a_0, period = values["p"][sch.PARAMS.index(sch.A_0)], values["p"][sch.PARAMS.index(sch.T)]
    return max(2 * a_0 * (1 + kappa) / (min(rho, 1 - rho) * period)
               for rho, kappa, _ in _schenato2003_wings(values))


SCHENATO2003 = Points(
    inputs=schenato2003_inputs, input_steps=_schenato2003_steps,
    periods=lambda v: [v["p"][sch.PARAMS.index(sch.T)]] * 2,
    switch_times=lambda v: [w[0] * v["p"][sch.PARAMS.index(sch.T)] for w in _schenato2003_wings(v)],
    time_step=lambda v: FD_STEP / _schenato2003_phase_rate(v),
)

# paper -> its admissible points and finite-difference steps
SAMPLERS = {"doman2009": DOMAN2009, "schenato2003": SCHENATO2003}


def test_every_paper_has_a_sampler():
    assert sorted(SAMPLERS) == PAPERS


def random_inputs(paper: str, rng: random.Random) -> dict[str, list[float]]:
    return SAMPLERS[paper].inputs(rng)


def natural_scale(out, ref: np.ndarray) -> np.ndarray:
    """Per entry: the largest |entry| of the same physical unit (row unit, column unit) in that output."""
    rows = [c.unit for c in out.rows]
    cols = [c.unit for c in out.cols] or [""]
    scale = np.zeros_like(ref)
    for i, j in np.ndindex(ref.shape):
        same_unit = np.outer([r == rows[i] for r in rows], [c == cols[j] for c in cols])
        scale[i, j] = np.max(np.abs(ref[same_unit]))
    return scale


def relative_error(out, value: np.ndarray, ref: np.ndarray) -> float:
    """Largest |value - ref| over the natural scale; a unit group that is zero in the model (such as
    d(forces)/d(zeta)) must be exactly zero."""
    scale, error = natural_scale(out, ref), np.abs(value - ref)
    if np.any(error[scale == 0] != 0):
        return math.inf
    return float(np.max(np.where(scale > 0, error / np.where(scale > 0, scale, 1.0), 0.0)))


def _mp_args(spec, values):
    return [mpmath.mpf(v) for port in spec.inputs for v in values[port.name]]


# the flight dynamics take a state and a body, at tests/codegen/backends/c/test_c_flight.py's points:
# test_saved_flight_dynamics_match_model checks them against the model there
FLIGHT = {f"{p}_{n}" for p in PAPERS for n in ("flight_dynamics", "averaged_flight_dynamics")}


def spec_inputs(spec, values: dict, seed: str) -> dict[str, list[float]]:
    """Every input of spec by name: the paper's sample, or for the flight dynamics tests/codegen/backends/c/test_c_flight.py's."""
    if spec.function_name not in FLIGHT:
        return values[spec.paper]
    import test_c_flight
    from flapsym.derivation import papers

    export = papers.exports(spec.paper).function(spec.name)
    point = test_c_flight._point(spec.paper, random.Random(seed), False, spec.name == "flight_dynamics")
    call = test_c_flight._call_inputs(export, point)
    return {k: list(v.values()) if isinstance(v, dict) else (list(v) if isinstance(v, list) else [v])
            for k, v in call.items()}


@pytest.mark.parametrize("name", sorted(set(SPECS) - FLIGHT))
def test_saved_function_matches_model(name):
    spec, fn = SPECS[name], saved(name)
    assert fn.name_in() == [p.name for p in spec.inputs]
    assert fn.name_out() == [o.name for o in spec.outputs]
    rng = random.Random(f"casadi-{name}")
    worst = 0.0
    for _ in range(25):
        values = random_inputs(spec.paper, rng)
        got = fn(**{port.name: values[port.name] for port in spec.inputs})
        with mpmath.workdps(DIGITS):
            refs = [np.array(r(*_mp_args(spec, values)).tolist(), dtype=float) for r in reference(name)]
        for out, ref in zip(spec.outputs, refs):
            value = np.array(got[out.name]).reshape(ref.shape)
            worst = max(worst, relative_error(out, value, ref))
    assert worst <= MODEL_TOLERANCE, f"{name}: max relative error {worst:.2e}"


# As the C flight dynamics (test_c_flight.py): each row against its natural scale (dp against |v|, dv
# against |f| / m + g, dq against |omega|, domega against ||J^-1|| (|tau| + |omega| ||J omega||)), the
# rigid body's solve of J domega = ... and the wrench's ~100 operations kept three digits above round-off.
FLIGHT_TOLERANCE = 1e-11


@pytest.mark.parametrize("name", sorted(FLIGHT))
def test_saved_flight_dynamics_match_model(name):
    """generated/casadi/*_flight_dynamics.casadi at test_c_flight.py's points (a positive definite body, a
    unit quaternion, t within three wingbeats and away from the stroke reversals) against the declared
    expression, the wrench composed with the rigid body (test_c_flight._reference_of), at 30 digits."""
    import test_c_flight

    spec, fn = SPECS[name], saved(name)
    assert fn.name_in() == [p.name for p in spec.inputs]
    assert fn.name_out() == [o.name for o in spec.outputs]
    export = papers.exports(spec.paper).function(spec.name)
    inputs, xdot, wrench = test_c_flight._reference_of(spec.paper, spec.name)
    rng = random.Random(f"casadi-{name}")
    worst, nudged = 0.0, 0.0
    for _ in range(10):
        values = test_c_flight._point(spec.paper, rng, False, spec.name == "flight_dynamics")
        call = test_c_flight._call_inputs(export, values)
        got = np.array(fn(**{port.name: list(call[port.name].values()) if isinstance(call[port.name], dict)
                             else call[port.name] for port in spec.inputs})["xdot"]).ravel()
        with mpmath.workdps(DIGITS):
            args = [mpmath.mpf(values[sym.name]) for sym in inputs]
            ref = np.array([float(v) for v in xdot(*args)], dtype=float).ravel()
            scale = test_c_flight._scales(values, np.array([float(v) for v in wrench(*args)], dtype=float).ravel())
        worst = max(worst, float(np.max(np.abs(got - ref) / scale)))
        # the negative control: an error of 1e-9 of a row's scale would be caught
        nudged = max(nudged, float(np.max(np.abs(got + 1e-9 * scale - ref) / scale)))
    assert worst <= FLIGHT_TOLERANCE, f"{name}: max relative error {worst:.2e}"
    assert nudged > FLIGHT_TOLERANCE


@pytest.mark.parametrize("paper", PAPERS)
def test_instantaneous_wrench_takes_each_wings_time_modulo_its_period(paper):
    """Against the C tests' reference, which reduces t per wing in mpmath and evaluates the one-wingbeat
    model there (not the Mod of the expression the function is built from): t from two wingbeats before
    0 to six after. The tolerance is MODEL_TOLERANCE times the reference's condition number in t (the
    phase is t times a rate, so t mod T carries |t| eps of rounding)."""
    from doman2009_reference import reference as doman_reference
    from schenato2003_reference import reference as schenato_reference

    fn, names = saved(f"{paper}_instantaneous_wrench"), {"doman2009": s.PARAMS, "schenato2003": sch.PARAMS}[paper]
    rng = random.Random(f"casadi-periodic-{paper}")
    worst = 0.0
    for _ in range(25):
        values = random_inputs(paper, rng)
        inputs = {"p": {q.name: v for q, v in zip(names, values["p"])}, "u": values["u"], "t": values["t"][0]}
        ref = (doman_reference if paper == "doman2009" else schenato_reference)("instantaneous_wrench", inputs)
        got = np.array(fn(values["p"], values["u"], values["t"][0])).ravel()
        errors = np.abs(got - np.array(ref.values, dtype=float)) / np.array(ref.scales)
        worst = max(worst, float(np.max(errors)) / ref.kappa)
    assert worst <= MODEL_TOLERANCE, f"max relative error {worst:.2e} (over the condition number)"


def test_doman2009_hover_trim_lifts_the_weight():
    rng = random.Random("casadi-hover")
    for _ in range(10):
        values = random_inputs("doman2009", rng)
        trim = saved("doman2009_hover_trim")(p=values["p"], m=values["m"], g=values["g"])
        wrench = np.array(saved("doman2009_average_wrench")(values["p"], trim["u"])).ravel()
        assert wrench[0] == pytest.approx(values["m"][0] * values["g"][0], rel=1e-13)
        omega_0 = float(trim["omega_0"])
        assert np.array(trim["u"]).ravel().tolist() == [omega_0, 0.0, omega_0, 0.0]


# ---------------------------------------------------------------------------- AD against the model

def _ad_jacobian(fn: ca.Function, wrt: str) -> ca.Function:
    sym = {name: ca.SX.sym(name, fn.size1_in(i)) for i, name in enumerate(fn.name_in())}
    out = fn(**sym)[fn.name_out()[0]]
    return ca.Function("ad_jacobian", [sym[n] for n in fn.name_in()], [ca.densify(ca.jacobian(out, sym[wrt]))],
                       fn.name_in(), ["jac"])


@pytest.mark.parametrize("paper", PAPERS)
def test_ad_jacobian_of_average_wrench_matches_symbolic_jacobian(paper):
    jac = _ad_jacobian(saved(f"{paper}_average_wrench"), "u")
    spec = SPECS[f"{paper}_average_wrench_jacobian"]
    rng = random.Random(f"casadi-ad-{paper}")
    worst = 0.0
    for _ in range(25):
        values = random_inputs(paper, rng)
        got = np.array(jac(p=values["p"], u=values["u"])["jac"])
        with mpmath.workdps(DIGITS):
            ref = np.array(reference(spec.function_name)[0](*_mp_args(spec, values)).tolist(), dtype=float)
        worst = max(worst, relative_error(spec.outputs[0], got, ref))
    assert worst <= AD_TOLERANCE, f"max relative error {worst:.2e}"


def _central_differences(f, x0: np.ndarray, steps: np.ndarray) -> np.ndarray:
    cols = []
    for j, h in enumerate(steps):
        e = np.zeros_like(x0)
        e[j] = h
        cols.append((f(x0 + e) - f(x0 - e)) / (2 * h))
    return np.column_stack(cols)


@pytest.mark.parametrize("paper", PAPERS)
def test_ad_jacobian_of_average_wrench_matches_central_differences(paper):
    fn = saved(f"{paper}_average_wrench")
    jac = _ad_jacobian(fn, "u")
    out = SPECS[f"{paper}_average_wrench_jacobian"].outputs[0]
    rng = random.Random(f"casadi-fd-{paper}")
    worst = 0.0
    for _ in range(25):
        values = random_inputs(paper, rng)
        u0 = np.array(values["u"])
        steps = SAMPLERS[paper].input_steps(values)
        fd = _central_differences(lambda u: np.array(fn(values["p"], u)).ravel(), u0, steps)
        ad = np.array(jac(p=values["p"], u=u0)["jac"])
        worst = max(worst, relative_error(out, fd, ad))
    assert worst <= FD_TOLERANCE, f"max relative error {worst:.2e}"


@pytest.mark.parametrize("paper", PAPERS)
def test_ad_derivatives_of_instantaneous_wrench_match_central_differences(paper):
    fn = saved(f"{paper}_instantaneous_wrench")
    by_t = SPECS[f"{paper}_instantaneous_wrench"].outputs[0]
    by_u = SPECS[f"{paper}_average_wrench_jacobian"].outputs[0]
    points = SAMPLERS[paper]
    jac_u, jac_t = _ad_jacobian(fn, "u"), _ad_jacobian(fn, "t")
    rng = random.Random(f"casadi-fd-t-{paper}")
    worst, checked = 0.0, 0
    while checked < 25:
        values = random_inputs(paper, rng)
        p, u0, t0 = values["p"], np.array(values["u"]), values["t"][0]
        if any(min(tau, abs(tau - t1), period - tau) < 0.01 * period for period, t1 in
               zip(points.periods(values), points.switch_times(values)) for tau in [t0 % period]):
            continue  # the derivative jumps where a half-stroke ends: differences across it mean nothing
        checked += 1
        # Steps in t are FD_STEP over the fastest phase rate, and in u ten times finer than for the
        # averages (the phase depends on u through t times the rate).
        fd_u = _central_differences(lambda u: np.array(fn(p, u, t0)).ravel(), u0, 0.1 * points.input_steps(values))
        fd_t = _central_differences(lambda t: np.array(fn(p, u0, t[0])).ravel(), np.array([t0]),
                                    np.array([points.time_step(values)]))
        ad_u, ad_t = np.array(jac_u(p=p, u=u0, t=t0)["jac"]), np.array(jac_t(p=p, u=u0, t=t0)["jac"])
        worst = max(worst, relative_error(by_u, fd_u, ad_u), relative_error(by_t, fd_t, ad_t))
    assert worst <= FD_TOLERANCE, f"max relative error {worst:.2e}"


def test_allocation_matrix_is_the_ad_jacobian_at_hover():
    """E from the allocation function equals CasADi's AD of the averaged wrench with the bob-weight
    (dz -> dz - zeta) at the hover trim: two functions, one model."""
    average, hover = saved("doman2009_average_wrench"), saved("doman2009_hover_trim")
    alloc = saved("doman2009_allocation")
    out = SPECS["doman2009_allocation"].outputs[0]
    rng = random.Random("casadi-alloc")
    for _ in range(10):
        values = random_inputs("doman2009", rng)
        p = ca.DM(values["p"])
        trim = hover(p=p, m=values["m"], g=values["g"])
        v = ca.SX.sym("v", 5)
        shifted = ca.SX(p)
        for i in (s.PARAMS.index(s.dz_R), s.PARAMS.index(s.dz_L)):
            shifted[i] = shifted[i] - v[4]
        w = average(shifted, v[:4])
        rows = ca.vertcat(*[w[i] for i in (0, 2, 3, 4, 5)])
        ad = np.array(ca.Function("E", [v], [ca.densify(ca.jacobian(rows, v))])(ca.vertcat(trim["u"], 0)))
        E = np.array(alloc(p=p, omega_0=trim["omega_0"])["E"])
        assert relative_error(out, ad, E) <= AD_TOLERANCE
        E_inv = np.array(alloc(p=p, omega_0=trim["omega_0"])["E_inv"])
        assert np.max(np.abs(E_inv @ E - np.eye(5))) <= 1e-9  # E is well conditioned at these points


def test_schenato2003_hover_trim_lifts_the_weight():
    rng = random.Random("casadi-schenato-hover")
    for _ in range(10):
        values = random_inputs("schenato2003", rng)
        trim = saved("schenato2003_hover_trim")(p=values["p"], m=values["m"], g=values["g"])
        p_hover, u_hover = np.array(trim["p_hover"]).ravel(), np.array(trim["u"]).ravel()
        wrench = np.array(saved("schenato2003_average_wrench")(p_hover, u_hover)).ravel()
        # the lift 32 F A_0^2 / T^2 at T = sqrt(32 F A_0^2 / (m g)): a few roundings
        assert wrench[2] == pytest.approx(values["m"][0] * values["g"][0], rel=1e-13)
        assert u_hover.tolist() == [0.5, 0.0, 0.0, 0.5, 0.0, 0.0]
        period = sch.PARAMS.index(sch.T)
        assert p_hover[period] == float(trim["T"])
        assert np.delete(p_hover, period).tolist() == np.delete(values["p"], period).tolist()


def test_schenato2003_input_map_is_the_normalised_ad_jacobian_at_hover():
    """B from the input-map function equals CasADi's AD of the averaged wrench at symmetric hover, rows
    (f_x, f_z, tau_x, tau_y, tau_z) over Eq 12's f_0 (the hover lift) and tau_0 = f_0 L A_0; the f_y row,
    which no wing parameter moves, is zero; B B^+ = I."""
    average, input_map = saved("schenato2003_average_wrench"), saved("schenato2003_input_map")
    out = SPECS["schenato2003_input_map"].outputs[0]
    jac = _ad_jacobian(average, "u")
    hover = [float(sch.HOVER[v]) for v in sch.INPUTS]
    rng = random.Random("casadi-schenato-input-map")
    for _ in range(10):
        p = random_inputs("schenato2003", rng)["p"]
        J = np.array(jac(p=p, u=hover)["jac"])
        f_0 = float(average(p, hover)[2])
        tau_0 = f_0 * p[sch.PARAMS.index(sch.L)] * p[sch.PARAMS.index(sch.A_0)]
        ad = np.vstack([J[0] / f_0, J[2] / f_0, J[3:] / tau_0])
        res = input_map(p=p)
        B, B_pinv = np.array(res["B"]), np.array(res["B_pinv"])
        assert relative_error(out, ad, B) <= AD_TOLERANCE
        assert np.max(np.abs(J[1])) <= 1e-15 * f_0
        assert np.max(np.abs(B @ B_pinv - np.eye(5))) <= 1e-13  # B is well conditioned for A_0 <= 1.2


def test_schenato2003_input_map_keeps_full_rank_on_its_declared_domain():
    """A_0's declared domain (0, pi/2] ends before B loses rank, at the first zero of A_0 cos A_0 + sin A_0."""
    from scipy.optimize import brentq

    edge = brentq(lambda a: a * math.cos(a) + math.sin(a), 1.6, 3.0, xtol=1e-15)
    spec = SPECS["schenato2003_input_map"]
    a0 = sch.PARAMS.index(sch.A_0)
    assert spec.inputs[0].domains[a0] == "0 < A_0 <= pi/2" and math.pi / 2 < edge
    input_map = saved("schenato2003_input_map")
    p = [1e-5, 0.01, 1.0, 0.005, 1.0, 900.0, 3.0]

    def smallest(a):
        sv = np.linalg.svd(np.array(input_map(p=p[:a0] + [a] + p[a0 + 1:])["B"]), compute_uv=False)
        return sv[-1] / sv[0]

    assert smallest(edge) <= 1e-14
    assert smallest(math.pi / 2) > 1e-2


# ------------------------------------------------------------------------------ files and portability

def test_saved_files_are_deterministic_across_hash_seeds(derived):
    """Emitted by the session's regeneration (conftest.py: the cached derivation of today's sources, else
    cold under seed 4242) and compared byte for byte with the committed files, which `flapsym regenerate`
    wrote under Python's random seed; the wheel's cold regeneration in test_install, under seed 97, writes
    them too."""
    out = derived.tree / "casadi"
    committed = sorted(p.name for p in GENERATED.iterdir())
    assert sorted(p.name for p in out.iterdir()) == committed
    for name in committed:
        assert (out / name).read_bytes() == (GENERATED / name).read_bytes(), name


def test_readme_lists_every_function_signature():
    text = (GENERATED / "README.md").read_text()
    for spec in SPECS.values():
        signature = ", ".join(f"{p.name}[{len(p.symbols)}]" for p in spec.inputs)
        assert f"`{spec.function_name}({signature}) -> (" in text, spec.function_name
        assert f"`{spec.file_name}`" in text


def test_functions_load_in_a_python_with_only_casadi(tmp_path):
    """A Python started isolated (-I -S) with nothing on its path but casadi and its one dependency,
    numpy: neither SymPy nor flapsym is importable, yet every function loads and evaluates alike."""
    site = tmp_path / "site"
    site.mkdir()
    for package in ("casadi", "numpy"):
        location = Path(importlib.util.find_spec(package).submodule_search_locations[0])
        (site / package).symlink_to(location)
        libs = location.parent / f"{package}.libs"  # wheels' bundled shared libraries
        if libs.exists():
            (site / libs.name).symlink_to(libs)
    values = {paper: random_inputs(paper, random.Random("casadi-isolated")) for paper in PAPERS}
    script = f"""
import importlib.util, json, sys
sys.path.insert(0, {str(site)!r})
import casadi
assert importlib.util.find_spec("sympy") is None and importlib.util.find_spec("flapsym") is None
out = {{}}
for path, values in json.loads(sys.argv[1]).items():
    fn = casadi.Function.load(path)
    res = fn(**{{n: values[n] for n in fn.name_in()}})
    out[fn.name()] = {{k: casadi.DM(v).full().ravel().tolist() for k, v in res.items()}}
print(json.dumps(out))
"""
    per_spec = {name: spec_inputs(spec, values, "casadi-isolated") for name, spec in SPECS.items()}
    jobs = {str(GENERATED / spec.file_name): per_spec[name] for name, spec in SPECS.items()}
    proc = subprocess.run([sys.executable, "-I", "-S", "-c", script, json.dumps(jobs)],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    isolated = json.loads(proc.stdout)
    for name, spec in SPECS.items():
        here = saved(spec.function_name)(**{p.name: per_spec[name][p.name] for p in spec.inputs})
        for out in spec.outputs:
            assert isolated[spec.function_name][out.name] == np.array(here[out.name]).ravel().tolist()


def test_casadi_c_compiles_and_agrees_with_the_saved_functions(tmp_path):
    """CasADi's own C (build output for the benchmark), compiled and loaded back through
    casadi.external: bit-for-bit the SX virtual machine's values up to libm differences."""
    gcc = require_tool("gcc", "gcc")
    from flapsym.codegen.backends.casadi.c_sources import generate_c

    written = generate_c(tmp_path)
    declared = {spec.function_name for spec in SPECS.values()}
    # beside the declared functions, each hovering vehicle's controller (test_casadi_hover.py)
    assert declared <= set(written) and all(n.endswith(("_hover_estimate", "_hover_feedback"))
                                            for n in set(written) - declared)
    values = {paper: random_inputs(paper, random.Random("casadi-c")) for paper in PAPERS}
    for spec in SPECS.values():
        c_file, header = written[spec.function_name]
        assert header.exists()
        library = tmp_path / f"{spec.function_name}.so"
        subprocess.run([gcc, "-std=c99", "-O2", "-fPIC", "-shared", str(c_file), "-o", str(library), "-lm"],
                       check=True, capture_output=True)
        compiled = ca.external(spec.function_name, str(library))
        given = spec_inputs(spec, values, "casadi-c")
        args = {p.name: given[p.name] for p in spec.inputs}
        c_out, vm_out = compiled(**args), saved(spec.function_name)(**args)
        for out in spec.outputs:
            ref = np.array(vm_out[out.name])
            # the same operations in the same order, compiled: only libm and contraction may differ
            assert np.allclose(np.array(c_out[out.name]), ref, rtol=1e-13, atol=1e-13 * np.max(np.abs(ref)))


def test_allocation_example_agrees_for_small_requests_and_parts_for_large(capsys):
    """examples/casadi_allocation.py: Newton on the averaged model and E^-1 agree to first order (the
    gap between them shrinks in proportion to the request) and part for large requests."""
    import runpy

    rows = {r.size: r for r in runpy.run_path(str(ROOT / "examples" / "casadi_allocation.py"))["main"]()}
    assert rows[1e-4].input_gap < 1e-3
    assert 5 < rows[1e-3].input_gap / rows[1e-4].input_gap < 20  # first order: ten times the request
    assert rows[1e-4].linear_wrench_error < 1e-3
    assert rows[0.3].linear_wrench_error > 0.01
    assert "They part from a request of" in capsys.readouterr().out


def test_schenato2003_example_agrees_with_b_pinv_for_small_requests_and_parts_for_large(capsys):
    """examples/casadi_schenato2003.py: the least-norm wing parameters of the averaged model and B^+ w
    agree to first order (the gap shrinks in proportion to the request) and part for large requests; the
    side force f_y, whose row of the hover Jacobian vanishes, grows with the square of the request."""
    import runpy

    rows = {r.size: r for r in runpy.run_path(str(ROOT / "examples" / "casadi_schenato2003.py"))["main"]()}
    assert rows[1e-4].input_gap < 1e-3
    assert 5 < rows[1e-3].input_gap / rows[1e-4].input_gap < 20  # first order: ten times the request
    assert rows[1e-4].linear_wrench_error < 1e-3
    assert rows[0.3].linear_wrench_error > 0.01
    assert 50 < rows[1e-3].side_force / rows[1e-4].side_force < 200  # second order: a hundred times
    assert all(r.admissible for r in rows.values())
    assert "They part from a request of" in capsys.readouterr().out
