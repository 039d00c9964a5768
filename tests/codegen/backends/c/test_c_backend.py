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
  Omega = the rate of the half-stroke t falls in (the active one; near a switch, within the rounding of
  t mod 2 pi / omega, the larger of the two, as C may compute either side); lever
  l = |x_cp| + y_cp + w/2 + max|dx| + max|dz|. Not the larger rate wherever t lies: at the edge
  delta -> omega/2 the downstroke is omega / (omega - 2 delta) times faster (1e9 in these tests) and
  lasts that much less, and its rate (its square for the forces) made the tolerance of the whole slow
  upstroke larger than what it compared.
- stroke: phi against A + |eta|, phidot against A Omega.
- wrench: forces against F = (k_L + k_D) A^2 sum_W Omega_W^2 (each wing's peak force in its active
  half-stroke), moments against F l.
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
- kappa: 1, except for the time-dependent outputs: t mod 2 pi / omega is rounded to eps (|t| + 2 pi /
  omega), which moves the phase by the active rate Omega times that (condition number
  Omega (|t| + 2 pi / omega)): no evaluation in floating point can do better. The wrench is the sum of
  the wings' parts, so its kappa is the wings' own, weighted by their forces F_W.

Each property test of a time-dependent function counts its meaningful examples, those whose tolerance of
every quantity (angle, rate; forces, moments) is below that quantity's size there (doman2009_reference.
meaningful), and asserts a floor on them; deliberately broken functions (MUTANTS) must fail them.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

from c_library import (GENERATED, Mutant, assert_null_pointers_rejected, assert_rejected,
                       assert_unread_fields_unchecked, shared_precisions, checked_fields, log_uniform, status_codes)
from flapsym.derivation.doman2009 import exports as declared
from conftest import require_tool
from flapsym.derivation.doman2009 import symbols as s
from doman2009_reference import as_real, meaningful, rates, reduced_time, reference, relative_errors

PAPER = "doman2009"
PREFIX = f"flapsym_{PAPER}_"
TOL = {False: 1e-12, True: 1e-5}
STATUS = status_codes()
SETTINGS = settings(max_examples=300, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
# a mutant's run stops at its first failing example (no shrinking, no search for a second bug)
MUTANT_SETTINGS = settings(SETTINGS, phases=[Phase.generate], report_multiple_bugs=False)


@pytest.fixture(scope="session")
def libs(request, tmp_path_factory):
    require_tool("cmake", "cmake")
    require_tool("gcc", "gcc")
    return shared_precisions(request, tmp_path_factory, PAPER)


# ------------------------------------------------------------------------------- admissible points


@pytest.fixture(scope="session")
def compact_libs(request, tmp_path_factory):
    """Built with FLAPSYM_COMPACT_CHECKS, as -Os builds are: checks from constant tables, and the programs
    of the size-optimised build."""
    require_tool("cmake", "cmake")
    require_tool("gcc", "gcc")
    return shared_precisions(request, tmp_path_factory, PAPER, "-DFLAPSYM_COMPACT_CHECKS")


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


def flat(out: dict) -> list[float]:
    """A call's outputs in C order (struct fields in order; allocation: E then E^-1)."""
    vals = []
    for buf in out.values():
        vals += list(buf.values()) if isinstance(buf, dict) else buf
    return vals


def compare(lib, name, inputs, single) -> object:
    """Call name at inputs, compare every output with the model; returns the Reference."""
    status, out = lib.call(PREFIX + name, inputs)
    assert status == STATUS["FLAPSYM_OK"], f"{name} returned {status} at {inputs}"
    ref = reference(name, inputs, single)
    err = relative_errors(flat(out), ref.values, ref.scales)
    worst = int(np.argmax(err))
    assert err[worst] <= TOL[single] * ref.kappa, \
        f"{name} at {inputs}: output {worst} C={flat(out)[worst]!r} model={ref.values[worst]!r} rel.err={err[worst]:.3e}"
    return ref


def call_ok(lib, name, inputs):
    status, out = lib.call(PREFIX + name, inputs)
    assert status == STATUS["FLAPSYM_OK"], f"{name} returned {status} at {inputs}"
    return out


# ------------------------------------------------------------------------------------------ the tests

@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_params_from_geometry(libs, single):
    @SETTINGS
    @given(st.data())
    def run(data):
        R = data.draw(log_uniform(5e-3, 5e-2))
        g = {"R": R, "b": data.draw(st.floats(0.01, 0.99)) * R, "c": data.draw(st.floats(0.1, 0.6)) * R,
             "alpha": data.draw(st.one_of(st.floats(1e-3, math.pi / 2 - 1e-3), st.sampled_from([1e-6, 1.5707]))),
             "rho": data.draw(st.floats(0.9, 1.3)), "w": data.draw(st.floats(0.05, 0.5)) * R,
             "dx_R": 1e-3, "dz_R": -2e-3, "dx_L": 3e-4, "dz_L": 0.0,
             "A": data.draw(st.floats(1e-3, 3.0)), "eta": data.draw(st.floats(-1.5, 1.5))}
        compare(libs[single], "params_from_geometry", {"geometry": {k: as_real(v, single) for k, v in g.items()}},
                single)

    run()


def stroke_property(lib, single: bool, run_settings=SETTINGS) -> int:
    """stroke against the model at hypothesis points; returns how many examples were meaningful."""
    checked = []

    @run_settings
    @given(params(single), wing(single), st.data())
    def run(p, w_in, data):
        omega, delta = w_in
        period, t1 = 2 * math.pi / omega, math.pi / (omega - delta)
        t = data.draw(st.one_of(st.floats(-3 * period, 3 * period),
                                st.sampled_from([0.0, t1, period, -period, 2 * t1, 5 * period])))
        ref = compare(lib, "stroke", {"p": p, "omega": omega, "delta": delta, "t": as_real(t, single)}, single)
        checked.append(meaningful(ref, TOL[single]))

    run()
    return sum(checked)


def wrench_property(lib, single: bool, run_settings=SETTINGS) -> int:
    """instantaneous_wrench against the model at hypothesis points; returns how many examples were
    meaningful."""
    checked = []

    @run_settings
    @given(params(single), wing(single), wing(single), st.data())
    def run(p, left, right, data):
        (om_L, de_L), (om_R, de_R) = left, right
        period = 2 * math.pi / min(om_L, om_R)
        t = data.draw(st.one_of(st.floats(-2 * period, 2 * period),
                                st.sampled_from([0.0, math.pi / (om_L - de_L), 2 * math.pi / om_R])))
        ref = compare(lib, "instantaneous_wrench", {"p": p, "u": [om_L, de_L, om_R, de_R], "t": as_real(t, single)},
                      single)
        checked.append(meaningful(ref, TOL[single]))

    run()
    return sum(checked)


# Of the 300 examples, at least this many must be meaningful. Hypothesis draws constants from the source
# of every local module loaded, so the examples depend on which test files were collected: measured 89 and
# 84 for the stroke in double and float, 86 and 79 for the wrench, with this file alone (with the faster
# half-stroke's rate wherever t lies 79, 74, 75, 63), and 111, 99, 100, 65 with the whole suite collected.
# The floors sit about 15 % under the lower of the two; the mutants below are what tells the old scaling
# from the new. Most of the rest are at t = 0 or a switch, which the strategies draw on purpose and where
# the rate and the forces vanish (at the edge a switch also takes the larger rate, as C may compute either side).
MEANINGFUL = {"stroke": {False: 75, True: 70}, "instantaneous_wrench": {False: 73, True: 55}}


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_stroke(libs, single):
    checked = stroke_property(libs[single], single)
    assert checked >= MEANINGFUL["stroke"][single], checked


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_wrench(libs, single):
    checked = wrench_property(libs[single], single)
    assert checked >= MEANINGFUL["instantaneous_wrench"][single], checked


# ------------------------------------------------------------------ mutants: tests of the tests above

# A wing is at the edge when its fast half-stroke is this many times faster than its slow one (the
# strategies' delta = (1 - 1e-9) omega / 2, in float (1 - 2^-20) omega / 2; test_c_embedded's 0.999,
# 1000 times; the strategies' other deltas, up to 0.9 omega / 2, give 10 at most): there the slow
# half-stroke is the upstroke, nearly the whole wingbeat, where the fast one's rate made the tolerance blind.
EDGE = 1e2


def slow_phase(omega: float, delta: float, t: float) -> float | None:
    """How far t is through the slow upstroke of a wing at the edge (0 at its start, 1 at the switch to
    the fast downstroke); None when the wing is not at the edge, or t is in its downstroke or within
    1e-4 of the upstroke of a switch (where C may compute the fast side, which the old tolerance saw)."""
    up, down = rates(omega, delta)
    if down < EDGE * up:
        return None
    phase = float(reduced_time(t, omega)) * (omega - delta) / math.pi
    return phase if 1e-4 < phase < 1 - 1e-4 else None


def near_a_switch(phase: float | None) -> bool:
    """Whether slow_phase is within a quarter of the slow half-stroke of its start or its end (both are
    switches, from and to the fast half-stroke)."""
    return phase is not None and (phase < 0.25 or phase > 0.75)


def rate_off_in_slow_half_stroke(inputs, out):
    """phidot off by 1e-3 of the slow half-stroke's rate amplitude."""
    if slow_phase(inputs["omega"], inputs["delta"], inputs["t"]) is not None:
        out["phidot"][0] += 1e-3 * inputs["p"]["A"] * (inputs["omega"] - inputs["delta"])


def rate_sign_wrong_near_switch(inputs, out):
    """phidot of the wrong sign within a quarter of the slow half-stroke of either of its switches."""
    if near_a_switch(slow_phase(inputs["omega"], inputs["delta"], inputs["t"])):
        out["phidot"][0] = -out["phidot"][0]


def left_force_off_in_slow_half_stroke(inputs, out):
    """X off by 1e-3 of the left wing's peak force of its slow half-stroke."""
    p, (om, de) = inputs["p"], inputs["u"][:2]
    if slow_phase(om, de, inputs["t"]) is not None:
        out["wrench"][0] += 1e-3 * (p["k_L"] + p["k_D"]) * p["A"] ** 2 * (om - de) ** 2


def lateral_force_sign_wrong_near_switch(inputs, out):
    """Y of the wrong sign within a quarter of the left wing's slow half-stroke of either of its
    switches."""
    if near_a_switch(slow_phase(*inputs["u"][:2], inputs["t"])):
        out["wrench"][1] = -out["wrench"][1]


MUTANTS = {"stroke": [rate_off_in_slow_half_stroke, rate_sign_wrong_near_switch],
           "instantaneous_wrench": [left_force_off_in_slow_half_stroke, lateral_force_sign_wrong_near_switch]}
PROPERTIES = {"stroke": stroke_property, "instantaneous_wrench": wrench_property}


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name, wrong", [(n, w) for n, ws in MUTANTS.items() for w in ws],
                         ids=[w.__name__ for ws in MUTANTS.values() for w in ws])
def test_a_wrong_function_at_the_edge_fails_the_comparison(libs, single, name, wrong):
    """Each mutant errs only in the slow half-stroke of a wing at the edge, where the tolerance scaled by
    the faster half-stroke's rate exceeded what it compared: the comparison must now fail on it."""
    mutant = Mutant(libs[single], PREFIX + name, wrong)
    with pytest.raises(AssertionError, match="rel.err"):
        PROPERTIES[name](mutant, single, MUTANT_SETTINGS)
    assert mutant.mutated


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("build", ["inline", "compact"])
def test_average_wrench(request, build, single):
    """Both builds: the size-optimised one sums the coefficients' terms from a table."""
    lib = request.getfixturevalue("compact_libs" if build == "compact" else "libs")[single]

    @SETTINGS
    @given(params(single), wing(single), wing(single))
    def run(p, left, right):
        compare(lib, "average_wrench", {"p": p, "u": [*left, *right]}, single)

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("build", ["inline", "compact"])
def test_average_wrench_jacobian(request, build, single):
    """Both builds: the size-optimised one sums the coefficients' terms from a table."""
    lib = request.getfixturevalue("compact_libs" if build == "compact" else "libs")[single]

    @SETTINGS
    @given(params(single), wing(single), wing(single))
    def run(p, left, right):
        compare(lib, "average_wrench_jacobian", {"p": p, "u": [*left, *right]}, single)

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_hover_frequency(libs, single):
    @SETTINGS
    @given(params(single), log_uniform(2e-5, 2e-3), st.sampled_from([9.80665, 1.62, 24.79]))
    def run(p, m, g):
        compare(libs[single], "hover_trim", {"p": p, "m": as_real(m, single), "g": as_real(g, single)}, single)

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("build", ["inline", "compact"])
def test_allocation(request, build, single):
    """Both builds: the size-optimised one takes E's entries from the averages' coefficients."""
    lib = request.getfixturevalue("compact_libs" if build == "compact" else "libs")[single]
    compared = []

    @SETTINGS
    @given(params(single), log_uniform(2 * math.pi * 30, 2 * math.pi * 800))
    def run(p, omega_0):
        inputs = {"p": p, "omega_0": as_real(omega_0, single)}
        # near-singular E (a large inverse) is the singularity test's business; here E is well conditioned
        assume(reference("allocation", inputs).conditioning < (1e3 if not single else 30.0))
        compared.append(compare(lib, "allocation", inputs, single))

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
        with mpmath.workdps(40):
            exact = -mpmath.mpf(float(A)) * mpmath.besselj(1, mpmath.mpf(float(A)))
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
        "instantaneous_wrench": {"p": p, "u": u, "t": 1e-3},
        "average_wrench": {"p": p, "u": u},
        "average_wrench_jacobian": {"p": p, "u": u},
        "hover_trim": {"p": p, "m": 1e-4, "g": 9.81},
        "allocation": {"p": p, "omega_0": 990.0},
    }


def bad_cases(name: str, inputs: dict):
    """(description, inputs with one value replaced, expected status) for NaN, infinities and each
    domain bound of every scalar input (at the bound when it is open, and beyond it), for every struct
    field the header says the function checks."""
    structs = {"p": declared.PARAMS, "geometry": declared.GEOMETRY}
    slots = []
    for arg, value in inputs.items():
        if isinstance(value, dict):
            only = checked_fields(PAPER, name, arg)
            slots += [(arg, f.name, f) for f in structs[arg].fields if only is None or f.name in only]
        elif isinstance(value, list):
            slots += [(arg, k, q) for k, q in enumerate(declared.U.quantities)]
        else:
            slots.append((arg, None, declared.quantity(s.TABLE[arg].symbol)))
    for arg, key, q in slots:
        env = {}
        for a, v in inputs.items():
            if isinstance(v, dict):
                env.update({s.TABLE[k].symbol: x for k, x in v.items()})
            elif isinstance(v, list):
                env.update({e.symbol: x for e, x in zip(declared.U.quantities, v)})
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
@pytest.mark.parametrize("checks", ["inline", "compact"])
def test_bad_inputs_return_their_code_and_leave_outputs_untouched(request, checks, single, name):
    lib = request.getfixturevalue("compact_libs" if checks == "compact" else "libs")[single]
    inputs = valid_inputs()[name]
    cases = list(bad_cases(name, inputs))
    assert len(cases) >= 3 * len(inputs)
    assert_rejected(lib, PREFIX + name, inputs, cases)


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name", ["stroke", "hover_trim"])
def test_fields_a_function_does_not_read_are_not_checked(libs, single, name):
    """As its header says: stroke reads A and eta only, so a NaN elsewhere in p does not matter."""
    assert_unread_fields_unchecked(libs[single], PAPER, name, valid_inputs()[name],
                                   [f.name for f in declared.PARAMS.fields])


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name", list(valid_inputs()))
def test_null_pointers(libs, single, name):
    assert_null_pointers_rejected(libs[single], PREFIX + name, valid_inputs()[name])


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
    p = valid_inputs()["instantaneous_wrench"]["p"]
    u = [600.0, 40.0, 900.0, -60.0]  # periods 2 pi/600 and 2 pi/900: both divide 2 pi/300
    t = 1.234e-3
    a = call_ok(lib, "instantaneous_wrench", {"p": p, "u": u, "t": t})["wrench"]
    b = call_ok(lib, "instantaneous_wrench", {"p": p, "u": u, "t": t + 7 * 2 * math.pi / 300})["wrench"]
    f = max(abs(x) for x in a[:3])
    assert max(abs(x - y) for x, y in zip(a, b)) <= 1e-9 * f


def test_generated_source_has_no_m_pi_pow_heap_or_file_scope_data():
    import re

    src = re.sub(r"/\*.*?\*/", "", (GENERATED / "src" / f"{PAPER}.c").read_text(), flags=re.S)
    for banned in ("M_PI", "pow(", "powf(", "malloc", "free(", "double", "float"):
        assert banned not in src, banned
    # every file-scope static is a function or a read-only table: no state between calls
    for m in re.finditer(r"^static (.*)$", src, re.M):
        assert "(" in m.group(1) or m.group(1).startswith("const "), m.group(0)
    assert not re.search(r"^[ \t]+static (?!const )", src, re.M), "a mutable function-scope static"
