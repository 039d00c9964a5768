"""The generated C library (generated/c) against the SymPy model evaluated with mpmath.

The library is built with CMake and gcc under -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow
-Werror (float also -Wdouble-promotion), in double and in float, and called through ctypes. Each
function is compared with the model's own expressions (derivation.doman2009.model) at a few hundred
admissible points drawn by hypothesis, boundaries included; the reference is evaluated with mpmath at 40
digits at exactly the binary inputs the C function received.

Tolerance: |C - reference| <= tol * scale * kappa per output, tol = 1e-12 in double (about 5000 units
of roundoff: room for the few hundred operations of the longest function, not for a wrong term) and
1e-5 in float (about 80 units of float roundoff).

Natural scales (a relative error of a component that happens to vanish is meaningless, so each output is
measured against the size of the quantity it belongs to):
- Half-stroke rates: Omega_U = omega - delta, Omega_D = omega (omega - delta) / (omega - 2 delta);
  Omega = max of the two; lever l = |x_cp| + y_cp + w/2 + max|dx| + max|dz|.
- stroke: phi against A + |eta|, phidot against A Omega.
- wrench: forces against F = (k_L + k_D) A^2 sum_W Omega_W^2 (the peak aerodynamic force of the
  wingbeat), moments against F l.
- average_wrench: forces against Fbar = (k_L + k_D) A^2 sum_W omega_W (Omega_U,W + Omega_D,W) / 4 (the
  cycle average of (k_L + k_D) phidot^2), moments against Fbar l.
- average_wrench_jacobian: entry (i, wing W's input) against wing W's own Fbar_W (or Fbar_W l for
  moments) divided by omega_W - 2 |delta_W|, the distance to the split-cycle singularity over which the
  average changes by its own size.
- hover_frequency, params_from_geometry: each output against its own magnitude (no cancellation).
- allocation: E[i][j] against S_i / v_j with S = (k_L + k_D) A^2 omega_0^2 for the force rows (X, Z),
  S l for the moment rows, v = omega_0 for the wing-input columns and l for zeta; E^-1[j][i] against
  c v_j / S_i, c the largest |E^-1[j][i]| S_i / v_j (at least 1): an inverse is accurate relative to its
  own norm.
- kappa: 1, except for the time-dependent outputs, whose phase Omega t has condition number
  Omega (|t| + 2 pi / omega) with respect to t: no evaluation in floating point can do better.
"""
from __future__ import annotations

import math
from functools import lru_cache

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from c_library import GENERATED, build_and_load, status_codes
from codegen.c import doman2009 as iface
from conftest import require_tool
from derivation.doman2009 import model
from derivation.doman2009 import symbols as s

PAPER = "doman2009"
PREFIX = f"flapsym_{PAPER}_"
TOL = {False: 1e-12, True: 1e-5}
DIGITS = 40
STATUS = status_codes()
SETTINGS = settings(max_examples=300, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@pytest.fixture(scope="session")
def libs(tmp_path_factory):
    require_tool("cmake", "cmake")
    require_tool("gcc", "gcc")
    root = tmp_path_factory.mktemp("c-build")
    return {single: build_and_load(root / ("float" if single else "double"), PAPER, single)
            for single in (False, True)}


# ------------------------------------------------------------------------------- references (mpmath)

def _lambdify(args, exprs):
    return sp.lambdify(args, exprs, modules="mpmath")


@lru_cache(maxsize=None)
def ref_geometry():
    lumped = model.lumped_from_geometry()
    geometry = (s.R, s.b, s.c, s.alpha, s.rho, s.w, s.dx_R, s.dz_R, s.dx_L, s.dz_L, s.A, s.eta)
    return _lambdify(geometry, [lumped.get(q, q) for q in model.PARAMS])


@lru_cache(maxsize=None)
def ref_stroke():
    return _lambdify((s.omega, s.delta, s.t, s.A, s.eta), list(model.stroke()))


@lru_cache(maxsize=None)
def ref_wrench():
    t_L, t_R = sp.symbols("t_L t_R", real=True)

    def retime(pw):  # each Piecewise belongs to one wing: give it that wing's own reduced time
        return pw.xreplace({s.t: t_L if s.omega_L in pw.free_symbols else t_R})

    W = model.instantaneous_wrench().applyfunc(lambda e: e.replace(lambda x: isinstance(x, sp.Piecewise), retime))
    return _lambdify((t_L, t_R, *model.INPUTS, *model.PARAMS), list(W))


@lru_cache(maxsize=None)
def ref_average():
    return _lambdify((*model.INPUTS, *model.PARAMS), list(model.average_wrench()))


@lru_cache(maxsize=None)
def ref_jacobian():
    return _lambdify((*model.INPUTS, *model.PARAMS), list(model.average_wrench_jacobian()))


@lru_cache(maxsize=None)
def ref_hover():
    return _lambdify((s.m, s.g, *model.PARAMS), [model.hover_frequency()])


@lru_cache(maxsize=None)
def ref_allocation():
    E, E_inv = model.allocation_matrices()
    return _lambdify((s.omega_0, *model.PARAMS), list(E) + list(E_inv))


def mp(x: float):
    return mpmath.mpf(float(x))


def reduced_time(t: float, omega: float):
    """t mod 2 pi / omega in [0, period), exactly for the binary t and omega."""
    period = 2 * mpmath.pi / mp(omega)
    r = mpmath.fmod(mp(t), period)
    return r + period if r < 0 else r


# ------------------------------------------------------------------------------- admissible points

def as_real(x: float, single: bool) -> float:
    return float(np.float32(x)) if single else float(x)


def log_uniform(lo: float, hi: float):
    return st.floats(math.log(lo), math.log(hi)).map(math.exp)


@st.composite
def params(draw, single: bool):
    """Lumped models from RoboFly- to hawkmoth-class wings (as derivation.doman2009.sampling), with the
    domain's edges: A at 3 and near 0, eta near +-pi/2, alpha near 0 and pi/2."""
    R = draw(log_uniform(5e-3, 5e-2))
    k = draw(log_uniform(1e-11, 1e-7))
    p = {
        "k_L": k, "k_D": k * draw(st.floats(0.5, 2.0)),
        "x_cp": -draw(st.floats(0.02, 0.3)) * R, "y_cp": draw(st.floats(0.3, 0.8)) * R,
        "alpha": draw(st.one_of(st.floats(math.radians(10), math.radians(80)),
                                st.sampled_from([1e-3, math.pi / 2 - 1e-3]))),
        "w": draw(st.floats(0.05, 0.5)) * R,
        "dx_R": draw(st.floats(-0.3, 0.3)) * R, "dz_R": draw(st.floats(-0.3, 0.3)) * R,
        "dx_L": draw(st.floats(-0.3, 0.3)) * R, "dz_L": draw(st.floats(-0.3, 0.3)) * R,
        "A": draw(st.one_of(st.floats(0.3, 1.5), st.sampled_from([3.0, 2.5, 1e-3]))),
        "eta": draw(st.one_of(st.floats(-0.5, 0.5), st.sampled_from([1.55, -1.55, 0.0]))),
    }
    return {k_: as_real(v, single) for k_, v in p.items()}


@st.composite
def wing(draw, single: bool):
    """(omega, delta): 30-800 Hz and the extremes 1 and 1e4 rad/s; |delta| up to 90 % of omega/2, zero,
    and within a few units of roundoff of the singular edge |delta| = omega/2."""
    omega = as_real(draw(st.one_of(log_uniform(2 * math.pi * 30, 2 * math.pi * 800), st.sampled_from([1.0, 1e4]))),
                    single)
    edge = 1 - (2.0**-20 if single else 1e-9)
    frac = draw(st.one_of(st.floats(-0.9, 0.9), st.sampled_from([0.0, edge, -edge])))
    delta = as_real(frac * omega / 2, single)
    assume(abs(delta) < as_real(omega / 2, single))
    return omega, delta


def rates(omega: float, delta: float) -> tuple[float, float]:
    return omega - delta, omega * (omega - delta) / (omega - 2 * delta)


def lever(p: dict) -> float:
    return abs(p["x_cp"]) + p["y_cp"] + p["w"] / 2 + max(abs(p["dx_L"]), abs(p["dx_R"])) + \
        max(abs(p["dz_L"]), abs(p["dz_R"]))


def pvec(p: dict) -> list:
    return [mp(p[q.name]) for q in model.PARAMS]


def check(got, ref, scale, tol, what):
    got, ref, scale = np.asarray(got, float), np.asarray([float(r) for r in ref]), np.asarray(scale, float)
    err = np.abs(got - ref) / scale
    worst = int(np.argmax(err))
    assert err[worst] <= tol, f"{what}: component {worst} C={got[worst]!r} ref={ref[worst]!r} rel.err={err[worst]:.3e}"


def call_ok(lib, name, inputs):
    status, out = lib.call(PREFIX + name, inputs)
    assert status == STATUS["FLAPSYM_OK"], f"{name} returned {status} at {inputs}"
    return out


# ------------------------------------------------------------------------------------------ the tests

@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_params_from_geometry(libs, single):
    lib = libs[single]

    @SETTINGS
    @given(st.data())
    def run(data):
        R = data.draw(log_uniform(5e-3, 5e-2))
        g = {"R": R, "b": data.draw(st.floats(0.01, 0.99)) * R, "c": data.draw(st.floats(0.1, 0.6)) * R,
             "alpha": data.draw(st.one_of(st.floats(1e-3, math.pi / 2 - 1e-3), st.sampled_from([1e-6, 1.5707]))),
             "rho": data.draw(st.floats(0.9, 1.3)), "w": data.draw(st.floats(0.05, 0.5)) * R,
             "dx_R": 1e-3, "dz_R": -2e-3, "dx_L": 3e-4, "dz_L": 0.0,
             "A": data.draw(st.floats(1e-3, 3.0)), "eta": data.draw(st.floats(-1.5, 1.5))}
        g = {k: as_real(v, single) for k, v in g.items()}
        out = call_ok(lib, "params_from_geometry", {"geometry": g})["p"]
        with mpmath.workdps(DIGITS):
            ref = ref_geometry()(*[mp(g[k]) for k in ("R", "b", "c", "alpha", "rho", "w", "dx_R", "dz_R",
                                                      "dx_L", "dz_L", "A", "eta")])
        got = [out[q.name] for q in model.PARAMS]
        check(got, ref, [max(abs(float(r)), 1e-300) for r in ref], TOL[single], "params_from_geometry")

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_stroke(libs, single):
    lib = libs[single]

    @SETTINGS
    @given(params(single), wing(single), st.data())
    def run(p, w_in, data):
        omega, delta = w_in
        period = 2 * math.pi / omega
        t1 = math.pi / (omega - delta)
        t = as_real(data.draw(st.one_of(st.floats(-3 * period, 3 * period),
                                        st.sampled_from([0.0, t1, period, -period, 2 * t1, 5 * period]))), single)
        out = call_ok(lib, "stroke", {"p": p, "omega": omega, "delta": delta, "t": t})
        with mpmath.workdps(DIGITS):
            ref = ref_stroke()(mp(omega), mp(delta), reduced_time(t, omega), mp(p["A"]), mp(p["eta"]))
        big = max(rates(omega, delta))
        kappa = max(1.0, big * (abs(t) + period))
        check([out["phi"][0], out["phidot"][0]], ref, [p["A"] + abs(p["eta"]), p["A"] * big],
              TOL[single] * kappa, f"stroke at omega={omega}, delta={delta}, t={t}")

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_wrench(libs, single):
    lib = libs[single]

    @SETTINGS
    @given(params(single), wing(single), wing(single), st.data())
    def run(p, left, right, data):
        (om_L, de_L), (om_R, de_R) = left, right
        period = 2 * math.pi / min(om_L, om_R)
        t = as_real(data.draw(st.one_of(st.floats(-2 * period, 2 * period),
                                        st.sampled_from([0.0, math.pi / (om_L - de_L), 2 * math.pi / om_R]))), single)
        u = [om_L, de_L, om_R, de_R]
        out = call_ok(lib, "wrench", {"p": p, "u": u, "t": t})["wrench"]
        with mpmath.workdps(DIGITS):
            ref = ref_wrench()(reduced_time(t, om_L), reduced_time(t, om_R), *[mp(x) for x in u], *pvec(p))
        big = [max(rates(om_L, de_L)), max(rates(om_R, de_R))]
        force = (p["k_L"] + p["k_D"]) * p["A"] ** 2 * sum(b * b for b in big)
        kappa = max(1.0, max(big) * (abs(t) + period))
        check(out, ref, [force] * 3 + [force * lever(p)] * 3, TOL[single] * kappa, f"wrench at u={u}, t={t}")

    run()


def average_scale(p, u):
    """Per wing: the cycle average of (k_L + k_D) phidot^2."""
    per_wing = []
    for om, de in ((u[0], u[1]), (u[2], u[3])):
        up, down = rates(om, de)
        per_wing.append((p["k_L"] + p["k_D"]) * p["A"] ** 2 * om * (up + down) / 4)
    return per_wing


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_average_wrench(libs, single):
    lib = libs[single]

    @SETTINGS
    @given(params(single), wing(single), wing(single))
    def run(p, left, right):
        u = [*left, *right]
        out = call_ok(lib, "average_wrench", {"p": p, "u": u})["wrench"]
        with mpmath.workdps(DIGITS):
            ref = ref_average()(*[mp(x) for x in u], *pvec(p))
        f = sum(average_scale(p, u))
        check(out, ref, [f] * 3 + [f * lever(p)] * 3, TOL[single], f"average_wrench at u={u}")

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_average_wrench_jacobian(libs, single):
    lib = libs[single]

    @SETTINGS
    @given(params(single), wing(single), wing(single))
    def run(p, left, right):
        u = [*left, *right]
        out = call_ok(lib, "average_wrench_jacobian", {"p": p, "u": u})["jacobian"]
        with mpmath.workdps(DIGITS):
            ref = ref_jacobian()(*[mp(x) for x in u], *pvec(p))
        per_wing = average_scale(p, u)
        dist = [u[0] - 2 * abs(u[1]), u[2] - 2 * abs(u[3])]
        scale = [per_wing[j // 2] / dist[j // 2] * (1 if i < 3 else lever(p)) for i in range(6) for j in range(4)]
        check(out, ref, scale, TOL[single], f"average_wrench_jacobian at u={u}")

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_hover_frequency(libs, single):
    lib = libs[single]

    @SETTINGS
    @given(params(single), log_uniform(2e-5, 2e-3), st.sampled_from([9.80665, 1.62, 24.79]))
    def run(p, m, g):
        m, g = as_real(m, single), as_real(g, single)
        out = call_ok(lib, "hover_frequency", {"p": p, "m": m, "g": g})["omega_0"]
        with mpmath.workdps(DIGITS):
            ref = ref_hover()(mp(m), mp(g), *pvec(p))
        check(out, ref, [float(ref[0])], TOL[single], "hover_frequency")

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_allocation(libs, single):
    lib = libs[single]

    compared = []

    @SETTINGS
    @given(params(single), log_uniform(2 * math.pi * 30, 2 * math.pi * 800))
    def run(p, omega_0):
        omega_0 = as_real(omega_0, single)
        status, out = lib.call(PREFIX + "allocation", {"p": p, "omega_0": omega_0})
        with mpmath.workdps(DIGITS):
            ref = ref_allocation()(mp(omega_0), *pvec(p))
        ell = lever(p)
        S = (p["k_L"] + p["k_D"]) * p["A"] ** 2 * omega_0**2
        rows = [S, S, S * ell, S * ell, S * ell]
        cols = [omega_0] * 4 + [ell]
        inv = [float(x) for x in ref[25:]]
        c = max(1.0, max(abs(inv[j * 5 + i]) * rows[i] / cols[j] for i in range(5) for j in range(5)))
        # near-singular E (c large) is the singularity test's business; here E is well conditioned
        assume(c < (1e3 if not single else 30.0))
        assert status == STATUS["FLAPSYM_OK"], f"allocation returned {status}"
        check(out["E"], ref[:25], [rows[i] / cols[j] for i in range(5) for j in range(5)], TOL[single], "E")
        check(out["E_inv"], ref[25:], [c * cols[j] / rows[i] for j in range(5) for i in range(5)],
              TOL[single], "E_inv")
        compared.append(c)

    run()
    assert len(compared) >= 250, len(compared)


def test_bessel_j1_through_the_allocation(libs):
    """E[1][1] = -A k_D omega_0 cos(eta) J1(A): with k_D = omega_0 = 1 and eta = 0 it is -A J1(A), so the
    series for J1 is checked over its whole domain 0 < A <= 3, in double to a few units of roundoff."""
    lib = libs[False]
    base = {"k_L": 1.0, "k_D": 1.0, "x_cp": -0.1, "y_cp": 0.5, "alpha": 0.7, "w": 0.2, "dx_R": 0.0,
            "dz_R": 0.0, "dx_L": 0.0, "dz_L": 0.0, "eta": 0.0}
    worst = 0.0
    for A in np.concatenate([np.linspace(1e-6, 3.0, 600), [3.0, 1e-3, 1e-9]]):
        out = call_ok(lib, "allocation", {"p": {**base, "A": float(A)}, "omega_0": 1.0})
        with mpmath.workdps(DIGITS):
            exact = -mp(A) * mpmath.besselj(1, mp(A))
        worst = max(worst, abs(out["E"][6] - float(exact)) / abs(float(exact)))
    assert worst <= 5e-15, worst


# ----------------------------------------------------------------------------------------- bad inputs

def valid_inputs() -> dict[str, dict]:
    p = {"k_L": 2e-9, "k_D": 3e-9, "x_cp": -1e-3, "y_cp": 8e-3, "alpha": 0.7, "w": 3e-3, "dx_R": 1e-3,
         "dz_R": -1e-3, "dx_L": 5e-4, "dz_L": 2e-3, "A": 1.0, "eta": 0.1}
    geometry = {"R": 0.015, "b": 0.005, "c": 0.004, "alpha": 0.7, "rho": 1.2, "w": 3e-3, "dx_R": 0.0,
                "dz_R": 0.0, "dx_L": 0.0, "dz_L": 0.0, "A": 1.0, "eta": 0.0}
    u = [700.0, 50.0, 710.0, -30.0]
    return {
        "params_from_geometry": {"geometry": geometry},
        "stroke": {"p": p, "omega": 700.0, "delta": 50.0, "t": 1e-3},
        "wrench": {"p": p, "u": u, "t": 1e-3},
        "average_wrench": {"p": p, "u": u},
        "average_wrench_jacobian": {"p": p, "u": u},
        "hover_frequency": {"p": p, "m": 1e-4, "g": 9.81},
        "allocation": {"p": p, "omega_0": 990.0},
    }


def bad_cases(name: str, inputs: dict):
    """(description, inputs with one value replaced, expected status) for NaN, infinities and each
    domain bound of every scalar input (at the bound when it is open, and beyond it)."""
    structs = {"p": iface.PARAMS, "geometry": iface.GEOMETRY}
    slots = []
    for arg, value in inputs.items():
        if isinstance(value, dict):
            slots += [(arg, f.name, f) for f in structs[arg].fields]
        elif isinstance(value, list):
            slots += [(arg, k, q) for k, q in enumerate(iface.U.elements)]
        else:
            slots.append((arg, None, iface.quantity(s.TABLE[arg].symbol)))
    for arg, key, q in slots:
        env = {}
        for a, v in inputs.items():
            if isinstance(v, dict):
                env.update({s.TABLE[k].symbol: x for k, x in v.items()})
            elif isinstance(v, list):
                env.update({e.symbol: x for e, x in zip(iface.U.elements, v)})
            else:
                env[s.TABLE[a].symbol] = v
        bad = [(math.nan, "FLAPSYM_ERR_NONFINITE"), (math.inf, "FLAPSYM_ERR_NONFINITE"),
               (-math.inf, "FLAPSYM_ERR_NONFINITE")]
        for bound, closed, direction in ((q.domain.lo, q.domain.lo_closed, -1), (q.domain.hi, q.domain.hi_closed, 1)):
            if bound is None:
                continue
            b = float(sp.sympify(bound).subs(env))
            if not closed:
                bad.append((b, "FLAPSYM_ERR_DOMAIN"))
            bad.append((b + direction * max(abs(b), 1e-3) * 0.5, "FLAPSYM_ERR_DOMAIN"))
        for v, code in bad:
            new = {a: (dict(x) if isinstance(x, dict) else list(x) if isinstance(x, list) else x)
                   for a, x in inputs.items()}
            if key is None:
                new[arg] = v
            else:
                new[arg][key] = v
            yield f"{name}: {arg}{'' if key is None else f'[{key!r}]'} = {v}", new, code


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name", list(valid_inputs()))
def test_bad_inputs_return_their_code_and_leave_outputs_untouched(libs, single, name):
    lib = libs[single]
    inputs = valid_inputs()[name]
    assert lib.call(PREFIX + name, inputs)[0] == STATUS["FLAPSYM_OK"]
    cases = list(bad_cases(name, inputs))
    assert len(cases) >= 3 * len(inputs)
    for what, new, code in cases:
        status, out = lib.call(PREFIX + name, new, fill=12345.0)
        assert status == STATUS[code], f"{what}: got {status}, expected {code}"
        for buf in out.values():
            vals = buf.values() if isinstance(buf, dict) else buf
            assert all(v == 12345.0 for v in vals), f"{what}: an output was written"


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name", list(valid_inputs()))
def test_null_pointers(libs, single, name):
    lib = libs[single]
    proto = lib.prototypes[PREFIX + name]
    pointers = [pname for t, pname, _ in proto.params if t != "flapsym_real"]
    assert pointers
    for pname in pointers:
        status, out = lib.call(PREFIX + name, valid_inputs()[name], null=pname)
        assert status == STATUS["FLAPSYM_ERR_NULL"], pname
        for k, buf in out.items():
            if k != pname:
                vals = buf.values() if isinstance(buf, dict) else buf
                assert all(v == 12345.0 for v in vals)


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_singular_allocation(libs, single):
    """E is singular where A y_cp + J1(A) (w cos(eta) + (dz_L + dz_R) sin(eta)) = 0: choose dz_R so."""
    lib = libs[single]
    p = dict(valid_inputs()["allocation"]["p"])
    p["eta"] = 0.4
    j1 = float(mpmath.besselj(1, p["A"]))
    p["dz_R"] = -(p["A"] * p["y_cp"] + j1 * p["w"] * math.cos(p["eta"])) / (j1 * math.sin(p["eta"])) - p["dz_L"]
    p = {k: as_real(v, single) for k, v in p.items()}
    status, out = lib.call(PREFIX + "allocation", {"p": p, "omega_0": 990.0})
    assert status == STATUS["FLAPSYM_ERR_SINGULAR"]
    assert all(v == 12345.0 for buf in out.values() for v in buf)


def test_overflow_is_reported(libs):
    """A huge but finite lift constant overflows the forces: FLAPSYM_ERR_RANGE, outputs untouched."""
    lib = libs[False]
    p = dict(valid_inputs()["average_wrench"]["p"], k_L=1e306, k_D=1e306)
    status, out = lib.call(PREFIX + "average_wrench", {"p": p, "u": [1e4, 0.0, 1e4, 0.0]})
    assert status == STATUS["FLAPSYM_ERR_RANGE"]
    assert out["wrench"] == [12345.0] * 6


def test_time_is_taken_modulo_each_wing_period(libs):
    """The wrench at t and at t plus a whole number of both periods agree (the periods commensurate)."""
    lib = libs[False]
    p = valid_inputs()["wrench"]["p"]
    u = [600.0, 40.0, 900.0, -60.0]  # periods 2 pi/600 and 2 pi/900: both divide 2 pi/300
    t = 1.234e-3
    a = call_ok(lib, "wrench", {"p": p, "u": u, "t": t})["wrench"]
    b = call_ok(lib, "wrench", {"p": p, "u": u, "t": t + 7 * 2 * math.pi / 300})["wrench"]
    f = max(abs(x) for x in a[:3])
    assert max(abs(x - y) for x, y in zip(a, b)) <= 1e-9 * f


def test_generated_source_has_no_m_pi_pow_heap_or_file_scope_data():
    import re

    src = re.sub(r"/\*.*?\*/", "", (GENERATED / "src" / f"{PAPER}.c").read_text(), flags=re.S)
    for banned in ("M_PI", "pow(", "powf(", "malloc", "free(", "double", "float"):
        assert banned not in src, banned
    for m in re.finditer(r"^static (.*)$", src, re.M):  # every file-scope static is a function
        assert "(" in m.group(1), m.group(0)
