"""The generated flight dynamics (src/<paper>_flight.c) against the SymPy model evaluated with mpmath.

Built as the other C tests build the library (CMake, -Werror, double and float), called through ctypes at
random admissible points: parameters, a body with a positive definite inertia, wing inputs (doman2009:
and the bob-weight shift zeta), a time within three wingbeats but away from the stroke reversals (where
a rounding of t may pick either side), and a random state with a unit quaternion. The reference is the
declared expression (derivation/<paper>/exports.py) at 30 digits at exactly the binary inputs the C
received.

Tolerance: each row against its natural scale, |C - reference| <= tol * scale, tol = 1e-11 in double
(the rigid body's solve of J domega = ... and the wrench's ~100 operations, kept three digits above
round-off) and 1e-4 in float (t mod T carries a rounding of eps t, moving the phase by Omega eps t ~ 1e-6
over three wingbeats). Scales: dp against |v|; dv against |f| / m + g; dq against |omega|; domega
against ||J^-1|| (|tau| + |omega| ||J omega||), with |f|, |tau| the wrench at the point.
"""
from __future__ import annotations

import math
import random
from functools import lru_cache

import mpmath
import numpy as np
import pytest
import sympy as sp

from c_library import assert_null_pointers_rejected, assert_rejected, shared_precisions, status_codes
from conftest import require_tool
from flapsym.derivation import flight as rigid
from flapsym.derivation import papers
from doman2009_reference import as_real

TOL = {False: 1e-11, True: 1e-4}
POINTS = 15
STATUS = status_codes()


@pytest.fixture(scope="module", params=["doman2009", "schenato2003"])
def case(request, tmp_path_factory):
    require_tool("cmake", "cmake")
    require_tool("gcc", "gcc")
    paper = request.param
    libs = shared_precisions(request, tmp_path_factory, f"{paper}_flight")
    return paper, libs


def _mpmath(expr):
    """Mod(a, b) written as a - b floor(a / b) for mpmath's printer (SymPy issue 30389)."""
    return expr.replace(lambda e: isinstance(e, sp.Mod), lambda e: e.args[0] - e.args[1] * sp.floor(e.args[0] / e.args[1]))


@lru_cache(maxsize=None)
def _reference_of(paper: str, name: str):
    """(inputs, dx/dt, wrench) of the declared function, lambdify-ed once for both precisions."""
    export = papers.exports(paper).function(name)
    if paper == "doman2009":
        from flapsym.derivation.doman2009 import flight as doman_flight
        from flapsym.derivation.doman2009 import model as m

        source = m.wingbeat_wrench() if name == "flight_dynamics" else m.average_wrench()
        wrench_of = doman_flight.about_displaced_centre(source)
    else:
        from flapsym.derivation.schenato2003 import model as m

        wrench_of = m.periodic_wrench() if name == "flight_dynamics" else m.average_wrench()
    return _reference(export, wrench_of)


def _reference(export, wrench_of):
    """The declared dx/dt is derivation.flight.driven_by(wrench): the rigid body's right-hand side with the
    wrench substituted. It is evaluated as that composition, the wrench and the rigid body each lambdify-ed
    for mpmath (the substituted expression is the same, and far slower to lambdify whole)."""
    inputs = [sym for inp in export.inputs for sym in inp.symbols]
    assert sp.Matrix(export.output("xdot").values()) == rigid.driven_by(wrench_of)
    wrench = sp.lambdify(inputs, _mpmath(wrench_of), "mpmath", cse=True)
    body = sp.lambdify([*rigid.FORCE, *rigid.TORQUE, *inputs], rigid.rigid_body_rhs(), "mpmath")

    def xdot(*args):
        return body(*list(wrench(*args)), *args)
    return inputs, xdot, wrench


def _point(paper: str, rng: random.Random, single: bool, with_time: bool) -> dict:
    """name -> value of every input symbol, rounded to the precision under test."""
    if paper == "doman2009":
        from flapsym.derivation.doman2009 import sampling, split_cycle
        from flapsym.derivation.doman2009 import symbols as s

        values = sampling.lumped(rng)
        for wing in ("L", "R"):
            om, de = s.inputs(wing)
            values[om], values[de] = sampling.wing_inputs(rng)
        values[s.zeta] = rng.uniform(-0.1, 0.1) * values[s.y_cp]
        length = values[s.y_cp]
        periods = [(2 * math.pi / values[om], float(split_cycle.upstroke_end(om, de).xreplace(
            {om: values[om], de: values[de]}))) for om, de in (s.inputs("L"), s.inputs("R"))]
        T = periods[0][0]
        # each wing's wingbeat origin somewhere in its last wingbeat before t = 0 (the domain is t0_W <= t)
        origins = [rng.uniform(-P, 0.0) for P, _ in periods]
        for wing, t0 in zip("LR", origins):
            values[s.wingbeat_origin(wing)] = t0
        switches = [t0 + k * P + d for (P, t1), t0 in zip(periods, origins) for k in range(int(3 * T / P) + 3)
                    for d in (0.0, t1)]
    else:
        from flapsym.derivation.schenato2003 import sampling
        from flapsym.derivation.schenato2003 import symbols as s

        values = sampling.point(rng)
        T = values[s.T]
        length = values[s.L]
        switches = [k * T + d for k in range(4) for d in (0.0, values[s.rho_l] * T, values[s.rho_r] * T)]
    values.update(rigid.random_body(rng, rng.uniform(2e-5, 2e-3), length))
    values.update(rigid.random_state(rng))
    if with_time:
        while True:  # away from a reversal by 1e-4 of a wingbeat: the branch is not in doubt
            t = rng.uniform(0.0, 3 * T)
            if min(abs(t - sw) for sw in switches) > 1e-4 * T:
                break
        values[s.t] = t
    return {k.name: as_real(v, single) for k, v in values.items()}


def _call_inputs(export, values: dict) -> dict:
    out = {}
    for inp in export.inputs:
        if inp.kind == "record":
            out[inp.name] = {q.name: values[q.name] for q in inp.quantities}
        elif inp.kind == "vector":
            out[inp.name] = [values[q.name] for q in inp.quantities]
        else:
            out[inp.name] = values[inp.name]
    return out


def _scales(values: dict, wrench) -> np.ndarray:
    J = np.array([[values["J_xx"], values["J_xy"], values["J_xz"]], [values["J_xy"], values["J_yy"], values["J_yz"]],
                  [values["J_xz"], values["J_yz"], values["J_zz"]]])
    w = np.array([values[f"omega_{k}"] for k in "xyz"])
    v = np.array([values[f"v_{k}"] for k in "xyz"])
    f, tau = np.linalg.norm(wrench[:3]), np.linalg.norm(wrench[3:])
    rot = np.linalg.norm(np.linalg.inv(J), 2) * (tau + np.linalg.norm(w) * np.linalg.norm(J @ w))
    return np.array([np.linalg.norm(v)] * 3 + [f / values["m"] + values["g"]] * 3 + [np.linalg.norm(w)] * 4 + [rot] * 3)


@pytest.mark.parametrize("name", ["flight_dynamics", "averaged_flight_dynamics"])
@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_flight_dynamics_match_the_model(case, name, single):
    paper, libs = case
    declared = papers.exports(paper)
    export = declared.function(name)
    inputs, xdot, wrench = _reference_of(paper, name)
    rng = random.Random(f"{paper}:{name}:{single}")
    worst = 0.0
    mpmath.mp.dps = 30
    for _ in range(POINTS):
        values = _point(paper, rng, single, name == "flight_dynamics")
        status, out = libs[single].call(f"flapsym_{paper}_{name}", _call_inputs(export, values))
        assert status == STATUS["FLAPSYM_OK"], (name, values)
        args = [mpmath.mpf(values[sym.name]) for sym in inputs]
        ref = np.array([float(v) for v in xdot(*args)], dtype=float).ravel()
        scale = _scales(values, np.array([float(v) for v in wrench(*args)], dtype=float).ravel())
        err = np.abs(np.array(out["xdot"]) - ref) / scale
        worst = max(worst, float(err.max()))
        assert err.max() <= TOL[single], (name, int(np.argmax(err)), out["xdot"], ref.tolist())
    assert worst > 0.0 or not single  # the float build really is float


@pytest.mark.parametrize("name", ["flight_dynamics", "averaged_flight_dynamics"])
def test_bad_inputs_and_singular_bodies_are_refused(case, name):
    paper, libs = case
    lib = libs[False]
    export = papers.exports(paper).function(name)
    values = _point(paper, random.Random("bad"), False, name == "flight_dynamics")
    valid = _call_inputs(export, values)
    fn = f"flapsym_{paper}_{name}"
    nan_state = dict(valid, x=[float("nan")] + valid["x"][1:])
    zero_q = dict(valid, x=valid["x"][:6] + [0.0, 0.0, 0.0, 0.0] + valid["x"][10:])
    bad_mass = dict(valid, body={**valid["body"], "m": -1.0})
    flat_body = dict(valid, body={**valid["body"], "J_xx": 1.0, "J_yy": 1.0, "J_zz": 1.0, "J_xy": 1.0,
                                  "J_xz": 1.0, "J_yz": 1.0})
    cases = [
        ("NaN in the state", nan_state, "FLAPSYM_ERR_NONFINITE"),
        ("zero quaternion", zero_q, "FLAPSYM_ERR_SINGULAR"),
        ("negative mass", bad_mass, "FLAPSYM_ERR_DOMAIN"),
        ("singular inertia", flat_body, "FLAPSYM_ERR_SINGULAR"),
    ]
    if "t0_L" in valid:  # a wing's wingbeat origin after t: its phase would be negative
        cases += [("left wingbeat origin after t", dict(valid, t0_L=valid["t"] + 1e-4), "FLAPSYM_ERR_DOMAIN"),
                  ("right wingbeat origin after t", dict(valid, t0_R=valid["t"] + 1e-4), "FLAPSYM_ERR_DOMAIN"),
                  ("NaN origin", dict(valid, t0_R=float("nan")), "FLAPSYM_ERR_NONFINITE")]
    assert_rejected(lib, fn, valid, cases)
    assert_null_pointers_rejected(lib, fn, valid)


# ------------------------------------------------------------------------------ the hover linearisation

# Each entry against the largest of its unit group at the point (test_casadi_backend.natural_scale): A is
# a few products (g and zeros), B the averaged wrench's derivatives through R(q_hover) / m and J^-1, ~100
# operations and a 3 x 3 solve: 1e-10 in double (three digits above round-off), 1e-4 in float.
LINEARISATION_TOL = {False: 1e-10, True: 1e-4}


@lru_cache(maxsize=None)
def _linearisation_reference(paper: str):
    export = papers.exports(paper).function("hover_linearisation")
    inputs = [sym for inp in export.inputs for sym in inp.symbols]
    outputs = [o.values() for o in export.outputs]
    return export, inputs, sp.lambdify(inputs, outputs, "mpmath", cse=True)


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_hover_linearisation_matches_the_model(case, single):
    from test_casadi_backend import natural_scale

    paper, libs = case
    export, inputs, reference = _linearisation_reference(paper)
    rng = random.Random(f"{paper}:hover_linearisation:{single}")
    worst = 0.0
    mpmath.mp.dps = 30
    for _ in range(POINTS):
        values = _point(paper, rng, single, False)
        status, out = libs[single].call(f"flapsym_{paper}_hover_linearisation", _call_inputs(export, values))
        assert status == STATUS["FLAPSYM_OK"], values
        refs = reference(*[mpmath.mpf(values[sym.name]) for sym in inputs])
        for declared, ref in zip(export.outputs, refs):
            want = np.array(ref.tolist(), dtype=float).reshape(declared.shape)
            got = np.array(out[declared.name], dtype=float).reshape(declared.shape)
            scale = natural_scale(declared, want)
            assert np.all(got[scale == 0] == 0), declared.name  # a structural zero stays exactly zero
            err = np.where(scale > 0, np.abs(got - want) / np.where(scale > 0, scale, 1.0), 0.0)
            worst = max(worst, float(err.max()))
            assert err.max() <= LINEARISATION_TOL[single], (declared.name, np.unravel_index(np.argmax(err), err.shape))
    assert worst > 0.0 or not single  # the float build really is float


def test_hover_linearisation_refuses_bad_bodies(case):
    paper, libs = case
    export = papers.exports(paper).function("hover_linearisation")
    valid = _call_inputs(export, _point(paper, random.Random("bad"), False, False))
    flat_body = dict(valid, body={**valid["body"], "J_xx": 1.0, "J_yy": 1.0, "J_zz": 1.0, "J_xy": 1.0,
                                  "J_xz": 1.0, "J_yz": 1.0})
    cases = [("negative mass", dict(valid, body={**valid["body"], "m": -1.0}), "FLAPSYM_ERR_DOMAIN"),
             ("NaN gravity", dict(valid, body={**valid["body"], "g": float("nan")}), "FLAPSYM_ERR_NONFINITE"),
             ("singular inertia", flat_body, "FLAPSYM_ERR_SINGULAR")]
    fn = f"flapsym_{paper}_hover_linearisation"
    assert_rejected(libs[False], fn, valid, cases)
    assert_null_pointers_rejected(libs[False], fn, valid)
