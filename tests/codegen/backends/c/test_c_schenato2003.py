"""The generated schenato2003 C functions against the SymPy model evaluated with mpmath.

Built as tests/codegen/backends/c/test_c_backend.py builds the library (CMake, gcc, -std=c99 -Wall -Wextra -Wpedantic
-Wconversion -Wshadow -Werror, float also -Wdouble-promotion), in double and float, called through
ctypes at a few hundred hypothesis points per function, boundaries included, against
derivation.schenato2003.model at 40 digits at exactly the binary inputs the C function received.

Tolerance: as for doman2009, |C - reference| <= tol * scale * kappa per output, tol = 1e-12 in double
and 1e-5 in float.

Natural scales:
- Half-stroke rates Omega_D = 2 A_0 (1 + kappa) / (T rho), Omega_U = 2 A_0 (1 + kappa) / (T (1 - rho));
  Omega = the rate of the half-stroke t falls in (the active one, each wing's own). Not the larger one
  wherever t lies: at the edges rho -> 0 and 1 one half-stroke is 1e9 times faster than the other (in
  these tests) and that much shorter, and its rate (its square for the forces) made the tolerance of
  the whole slow half-stroke larger than what it compared.
- stroke: phi against A_0 (|gamma| + 1 + kappa) (the largest |phi| of the wingbeat), phidot against
  Omega.
- wrench: forces against F sum_W Omega_W^2 (each wing's force in its active half-stroke), torques
  against that times L.
- average_wrench: forces against Fbar = sum_W 4 F A_0^2 (1 + kappa_W)^2 / (T^2 rho_W (1 - rho_W)) (the
  wingbeat mean of F phidot^2), torques against Fbar L.
- average_wrench_jacobian: entry (i, wing W's input) against wing W's own Fbar_W (times L for torques)
  times max(1, A_0 (1 + kappa_W + |gamma_W|)) over the input's reach: min(rho, 1 - rho) for rho (the
  distance to the singular split), 1 + kappa for kappa, 1 / A_0 for gamma (the phase is A_0 gamma).
- input_map: B and B^+ are dimensionless with entries of a few at most on 0 < A_0 <= pi/2: each entry
  against max(1, its magnitude).
- kappa: 1, except for the time-dependent outputs: t mod T carries a rounding of eps (|t| + T), which
  moves the phase by the active Omega times that. At a half-stroke switch the rate jumps; a C result
  within that rounding of the switch may be either side's (schenato2003_reference.references), each
  with its own active rates. The wrench sums the wings: its kappa is theirs, weighted by their forces.

The property tests of stroke and instantaneous_wrench count their meaningful examples (every quantity's
tolerance below its size there, doman2009_reference.meaningful) and assert a floor on them; deliberately
broken functions (MUTANTS) must fail them.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

from c_library import (GENERATED, Mutant, assert_null_pointers_rejected, assert_rejected,
                       assert_unread_fields_unchecked, shared_precisions, checked_fields, log_uniform, status_codes)
from flapsym.derivation.schenato2003 import exports as declared
from conftest import require_tool
from flapsym.derivation.schenato2003 import symbols as s
from doman2009_reference import as_real, meaningful, relative_errors
from schenato2003_reference import half_stroke_rates, reduced_time, references

PAPER = "schenato2003"
PREFIX = f"flapsym_{PAPER}_"
TOL = {False: 1e-12, True: 1e-5}
STATUS = status_codes()
SETTINGS = settings(max_examples=300, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
# a mutant's run stops at its first failing example (no shrinking, no search for a second bug)
MUTANT_SETTINGS = settings(SETTINGS, phases=[Phase.generate], report_multiple_bugs=False)
# the functions of the paper's own header, as declared (test_exports checks that the C interface has
# these names, in this order)
FUNCTIONS = tuple(f.name for f in declared.exports().functions if not f.unit)


@pytest.fixture(scope="session")
def libs(request, tmp_path_factory):
    require_tool("cmake", "cmake")
    require_tool("gcc", "gcc")
    return shared_precisions(request, tmp_path_factory, PAPER)


@pytest.fixture(scope="session")
def compact_libs(request, tmp_path_factory):
    """Built with FLAPSYM_COMPACT_CHECKS: the domain checks from constant tables that -Os builds use."""
    require_tool("cmake", "cmake")
    require_tool("gcc", "gcc")
    return shared_precisions(request, tmp_path_factory, PAPER, "-DFLAPSYM_COMPACT_CHECKS")


@st.composite
def params(draw, single: bool):
    """Lumped models from a 100 mg robofly to a 1 g vehicle (F from 1e-10 to 1e-7 kg m, L 5-30 mm,
    50-300 Hz), with A_0 at its edges (pi/2 and near 0)."""
    p = {"F": draw(log_uniform(1e-10, 1e-7)), "L": draw(log_uniform(5e-3, 3e-2)),
         "A_0": draw(st.one_of(st.floats(0.3, 1.5), st.sampled_from([math.pi / 2, 1e-3, 1.0]))),
         "T": 1 / draw(st.one_of(log_uniform(50.0, 300.0), st.sampled_from([1.0, 1e3]))),
         "K_DC": draw(log_uniform(1e-3, 1.0)), "omega_n": draw(log_uniform(100.0, 5e3)),
         "Q": draw(log_uniform(0.5, 10.0))}
    p = {k: as_real(v, single) for k, v in p.items()}
    assume(p["A_0"] <= as_real(math.pi / 2, single))
    return p


@st.composite
def wing(draw, single: bool):
    """(rho, kappa, gamma): rho over (0, 1) with its edges, kappa from near -1 to 1, gamma to +-1."""
    eps = 2.0**-20 if single else 1e-9
    rho = draw(st.one_of(st.floats(0.05, 0.95), st.sampled_from([0.5, eps, 1 - eps, 0.01, 0.99])))
    kappa = draw(st.one_of(st.floats(-0.9, 1.0), st.sampled_from([0.0, -1 + 1e-3])))
    gamma = draw(st.one_of(st.floats(-1.0, 1.0), st.sampled_from([0.0])))
    return [as_real(rho, single), as_real(kappa, single), as_real(gamma, single)]


def flat(out: dict) -> list[float]:
    vals = []
    for buf in out.values():
        vals += list(buf.values()) if isinstance(buf, dict) else buf
    return vals


def compare(lib, name, inputs, single):
    status, out = lib.call(PREFIX + name, inputs)
    assert status == STATUS["FLAPSYM_OK"], f"{name} returned {status} at {inputs}"
    best = None
    for ref in references(name, inputs, single):
        err = relative_errors(flat(out), ref.values, ref.scales) / ref.kappa
        if best is None or err.max() < best[0].max():
            best = (err, ref)
    err, ref = best
    worst = int(np.argmax(err))
    assert err[worst] <= TOL[single], \
        f"{name} at {inputs}: output {worst} C={flat(out)[worst]!r} model={ref.values[worst]!r} " \
        f"rel.err={err[worst] * ref.kappa:.3e} kappa={ref.kappa:.1f}"
    return ref


# ------------------------------------------------------------------------------------------ the tests

@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_params_from_geometry(libs, single):
    @SETTINGS
    @given(params(single), log_uniform(0.1, 10.0), log_uniform(0.5, 6.0), log_uniform(1e-6, 1e-3))
    def run(p, rho_a, c, area):
        geometry = {"rho_a": as_real(rho_a, single), "C": as_real(c, single), "A_w": as_real(area, single),
                    **{k: p[k] for k in ("L", "A_0", "T", "K_DC", "omega_n", "Q")}}
        compare(libs[single], "params_from_geometry", {"geometry": geometry}, single)

    run()


def stroke_property(lib, single: bool, run_settings=SETTINGS) -> int:
    """stroke against the model at hypothesis points; returns how many examples were meaningful (for
    the candidate reference C matched)."""
    checked = []

    @run_settings
    @given(params(single), wing(single), st.data())
    def run(p, w, data):
        rho, kappa, gamma = w
        T = p["T"]
        t = data.draw(st.one_of(st.floats(-3 * T, 3 * T), st.sampled_from([0.0, rho * T, T, -T, 2 * T + rho * T])))
        ref = compare(lib, "stroke", {"p": p, "rho": rho, "kappa": kappa, "gamma": gamma, "t": as_real(t, single)},
                      single)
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
        T = p["T"]
        t = data.draw(st.one_of(st.floats(-2 * T, 2 * T), st.sampled_from([0.0, left[0] * T, right[0] * T, T])))
        ref = compare(lib, "instantaneous_wrench", {"p": p, "u": left + right, "t": as_real(t, single)}, single)
        checked.append(meaningful(ref, TOL[single]))

    run()
    return sum(checked)


# Of the 300 examples, at least this many must be meaningful. Hypothesis draws constants from the source
# of every local module loaded, so the examples depend on which test files were collected: measured 300
# and 292 for the stroke in double and float, 300 and 286 for the wrench, with this file alone (with the
# faster half-stroke's rate wherever t lies 278, 270, 239, 194), and 300, 279, 300, 271 with the whole
# suite collected; the floors sit under the lower of the two. The rest, in float, have a quantity smaller
# than the rounding of its phase allows.
MEANINGFUL = {"stroke": {False: 285, True: 255}, "instantaneous_wrench": {False: 285, True: 250}}


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_stroke(libs, single):
    checked = stroke_property(libs[single], single)
    assert checked >= MEANINGFUL["stroke"][single], checked


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_wrench(libs, single):
    checked = wrench_property(libs[single], single)
    assert checked >= MEANINGFUL["instantaneous_wrench"][single], checked


# ------------------------------------------------------------------ mutants: tests of the tests above

# A wing is at the edge when one half-stroke is this many times faster than the other (the strategies'
# rho = 1e-9 and 1 - 1e-9, in float 2^-20 and 1 - 2^-20): there the slow half-stroke is nearly the whole
# wingbeat, where the fast one's rate made the tolerance blind.
EDGE = 1e3


def slow_phase(p: dict, rho: float, kappa: float, t: float) -> float | None:
    """How far t is through the slow half-stroke of a wing at the edge (0 at its start, 1 at the switch
    to the fast one); None when the wing is not at the edge, or t is in its fast half-stroke or within
    1e-4 of the slow one of a switch (where C may compute the fast side, which the old tolerance saw)."""
    down, up = half_stroke_rates(p, rho, kappa)
    if max(down, up) < EDGE * min(down, up):
        return None
    tau = float(reduced_time(t, p["T"])) / p["T"]
    phase = (tau - rho) / (1 - rho) if up < down else tau / rho  # the upstroke after rho T, the downstroke before
    return phase if 1e-4 < phase < 1 - 1e-4 else None


def near_a_switch(phase: float | None) -> bool:
    """Whether slow_phase is within a quarter of the slow half-stroke of its start or its end (both are
    switches, from and to the fast half-stroke)."""
    return phase is not None and (phase < 0.25 or phase > 0.75)


def rate_off_in_slow_half_stroke(inputs, out):
    """phidot off by 1e-3 of the slow half-stroke's rate."""
    p = inputs["p"]
    if slow_phase(p, inputs["rho"], inputs["kappa"], inputs["t"]) is not None:
        out["phidot"][0] += 1e-3 * min(half_stroke_rates(p, inputs["rho"], inputs["kappa"]))


def rate_sign_wrong_near_switch(inputs, out):
    """phidot of the wrong sign within a quarter of the slow half-stroke of either of its switches."""
    if near_a_switch(slow_phase(inputs["p"], inputs["rho"], inputs["kappa"], inputs["t"])):
        out["phidot"][0] = -out["phidot"][0]


def left_force_off_in_slow_half_stroke(inputs, out):
    """f_x off by 1e-3 of the left wing's force F phidot^2 in its slow half-stroke."""
    p, (rho, kappa) = inputs["p"], inputs["u"][:2]
    if slow_phase(p, rho, kappa, inputs["t"]) is not None:
        out["wrench"][0] += 1e-3 * p["F"] * min(half_stroke_rates(p, rho, kappa)) ** 2


def lateral_force_sign_wrong_near_switch(inputs, out):
    """f_y of the wrong sign within a quarter of the left wing's slow half-stroke of either of its
    switches."""
    if near_a_switch(slow_phase(inputs["p"], *inputs["u"][:2], inputs["t"])):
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
def test_average_wrench(libs, single):
    @SETTINGS
    @given(params(single), wing(single), wing(single))
    def run(p, left, right):
        compare(libs[single], "average_wrench", {"p": p, "u": left + right}, single)

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_average_wrench_jacobian(libs, single):
    @SETTINGS
    @given(params(single), wing(single), wing(single))
    def run(p, left, right):
        compare(libs[single], "average_wrench_jacobian", {"p": p, "u": left + right}, single)

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_input_map(libs, single):
    @SETTINGS
    @given(params(single))
    def run(p):
        compare(libs[single], "input_map", {"p": p}, single)

    run()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_hover_trim(libs, single):
    @SETTINGS
    @given(params(single), st.floats(2e-5, 2e-3), st.floats(1.0, 25.0))
    def run(p, m, g):
        compare(libs[single], "hover_trim", {"p": p, "m": as_real(m, single), "g": as_real(g, single)}, single)

    run()


def test_input_map_is_the_averaged_jacobian_at_hover_over_f_0_and_tau_0(libs):
    """B from input_map equals the rows (f_x, f_z, tau_x, tau_y, tau_z) of average_wrench_jacobian at
    u_hover over f_0 = 32 F A_0^2 / T^2 and tau_0 = f_0 L A_0: two C functions, one derivation, and
    B B^+ = I."""
    lib = libs[False]
    p = valid_inputs()["input_map"]["p"]
    B = np.array(lib.call(PREFIX + "input_map", {"p": p})[1]["B"]).reshape(5, 6)
    B_pinv = np.array(lib.call(PREFIX + "input_map", {"p": p})[1]["B_pinv"]).reshape(6, 5)
    J = np.array(lib.call(PREFIX + "average_wrench_jacobian", {"p": p, "u": [0.5, 0, 0, 0.5, 0, 0]})[1]["dwrench_du"])
    J = J.reshape(6, 6)
    f_0 = 32 * p["F"] * p["A_0"] ** 2 / p["T"] ** 2
    tau_0 = f_0 * p["L"] * p["A_0"]
    scaled = np.vstack([J[0] / f_0, J[2] / f_0, J[3] / tau_0, J[4] / tau_0, J[5] / tau_0])
    assert np.max(np.abs(scaled - B)) <= 1e-13
    assert np.max(np.abs(B @ B_pinv - np.eye(5))) <= 1e-14


def test_time_is_taken_modulo_the_period(libs):
    lib = libs[False]
    inputs = valid_inputs()["instantaneous_wrench"]
    a = lib.call(PREFIX + "instantaneous_wrench", inputs)[1]["wrench"]
    b = lib.call(PREFIX + "instantaneous_wrench", {**inputs, "t": inputs["t"] + 5 * inputs["p"]["T"]})[1]["wrench"]
    c = lib.call(PREFIX + "instantaneous_wrench", {**inputs, "t": inputs["t"] - 3 * inputs["p"]["T"]})[1]["wrench"]
    f = max(abs(x) for x in a[:3])
    assert max(abs(x - y) for x, y in zip(a, b)) <= 1e-9 * f
    assert max(abs(x - y) for x, y in zip(a, c)) <= 1e-9 * f


# ----------------------------------------------------------------------------------------- bad inputs

def valid_inputs() -> dict[str, dict]:
    p = {"F": 1.2e-9, "L": 1.1e-2, "A_0": 1.0, "T": 1 / 150.0, "K_DC": 0.05, "omega_n": 2 * math.pi * 150,
         "Q": 3.0}
    u = [0.55, 0.1, -0.05, 0.45, -0.1, 0.08]
    geometry = {"rho_a": 1.225, "C": 3.5, "A_w": 3e-5, "L": 7.15e-3, "A_0": 1.0, "T": 1 / 150.0, "K_DC": 0.05,
                "omega_n": 2 * math.pi * 150, "Q": 3.0}
    return {
        "params_from_geometry": {"geometry": geometry},
        "stroke": {"p": p, "rho": 0.4, "kappa": 0.2, "gamma": 0.1, "t": 1e-3},
        "instantaneous_wrench": {"p": p, "u": u, "t": 2.5e-3},
        "average_wrench": {"p": p, "u": u},
        "average_wrench_jacobian": {"p": p, "u": u},
        "input_map": {"p": p},
        "hover_trim": {"p": p, "m": 1e-4, "g": 9.81},
    }


def bad_cases(name: str, inputs: dict):
    """(description, inputs with one value replaced, expected status): NaN, +-inf and each domain bound
    (at it when open, and beyond it) of every scalar, array element and checked struct field."""
    slots = []
    for arg, value in inputs.items():
        if isinstance(value, dict):
            only = checked_fields(PAPER, name, arg)
            record = declared.GEOMETRY if arg == "geometry" else declared.PARAMS
            slots += [(arg, f.name, f) for f in record.fields if only is None or f.name in only]
        elif isinstance(value, list):
            slots += [(arg, k, q) for k, q in enumerate(declared.U.quantities)]
        else:
            slots.append((arg, None, declared.quantity(s.TABLE[arg].symbol)))
    for arg, key, q in slots:
        bad = [(math.nan, "FLAPSYM_ERR_NONFINITE"), (math.inf, "FLAPSYM_ERR_NONFINITE"),
               (-math.inf, "FLAPSYM_ERR_NONFINITE")]
        for bound, closed, direction in ((q.domain.lo, q.domain.lo_closed, -1), (q.domain.hi, q.domain.hi_closed, 1)):
            if bound is None:
                continue
            b = float(sp.sympify(bound))  # schenato2003's bounds are constants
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


def test_every_function_is_tested():
    assert set(valid_inputs()) == set(FUNCTIONS)


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name", FUNCTIONS)
@pytest.mark.parametrize("checks", ["inline", "compact"])
def test_bad_inputs_return_their_code_and_leave_outputs_untouched(request, checks, single, name):
    lib = request.getfixturevalue("compact_libs" if checks == "compact" else "libs")[single]
    inputs = valid_inputs()[name]
    cases = list(bad_cases(name, inputs))
    assert len(cases) >= 3 * len(inputs)
    assert_rejected(lib, PREFIX + name, inputs, cases)


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("checks", ["inline", "compact"])
@pytest.mark.parametrize("name", ["instantaneous_wrench", "average_wrench", "average_wrench_jacobian"])
def test_arguments_are_checked_in_order(request, checks, single, name):
    """p before u (the header's order): a p field out of its domain gives FLAPSYM_ERR_DOMAIN even when u
    holds a NaN, and a NaN in p gives FLAPSYM_ERR_NONFINITE even when u is out of its domain."""
    lib = request.getfixturevalue("compact_libs" if checks == "compact" else "libs")[single]
    inputs = valid_inputs()[name]
    bad_u = list(inputs["u"])
    bad_u[1] = math.nan
    assert lib.call(PREFIX + name, {**inputs, "p": {**inputs["p"], "F": -1.0}, "u": bad_u})[0] == \
        STATUS["FLAPSYM_ERR_DOMAIN"]
    bad_u[1] = -2.0  # kappa > -1
    assert lib.call(PREFIX + name, {**inputs, "p": {**inputs["p"], "F": math.nan}, "u": bad_u})[0] == \
        STATUS["FLAPSYM_ERR_NONFINITE"]


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_the_domain_edges_themselves(libs, single):
    """rho at 0 and 1, kappa at -1 and A_0 past pi/2 are rejected; A_0 = pi/2 (closed) is accepted."""
    lib = libs[single]
    base = valid_inputs()
    for k, v in ((0, 0.0), (0, 1.0), (3, 1.0), (1, -1.0), (4, -1.0)):
        u = list(base["average_wrench"]["u"])
        u[k] = v
        assert lib.call(PREFIX + "average_wrench", {**base["average_wrench"], "u": u})[0] == STATUS["FLAPSYM_ERR_DOMAIN"]
    edge = as_real(math.pi / 2, single)
    above = float(np.nextafter(np.float32(edge), np.float32(2))) if single else math.nextafter(edge, 2)
    p = dict(base["input_map"]["p"])
    assert lib.call(PREFIX + "input_map", {"p": {**p, "A_0": edge}})[0] == STATUS["FLAPSYM_OK"]
    assert lib.call(PREFIX + "input_map", {"p": {**p, "A_0": above}})[0] == STATUS["FLAPSYM_ERR_DOMAIN"]


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name", ["stroke", "input_map"])
def test_fields_a_function_does_not_read_are_not_checked(libs, single, name):
    assert_unread_fields_unchecked(libs[single], PAPER, name, valid_inputs()[name],
                                   [f.name for f in declared.PARAMS.fields])


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("name", FUNCTIONS)
def test_null_pointers(libs, single, name):
    assert_null_pointers_rejected(libs[single], PREFIX + name, valid_inputs()[name])


def test_overflow_is_reported(libs):
    lib = libs[False]
    inputs = valid_inputs()["average_wrench"]
    status, out = lib.call(PREFIX + "average_wrench", {**inputs, "p": {**inputs["p"], "F": 1e306, "T": 1e-6}})
    assert status == STATUS["FLAPSYM_ERR_RANGE"]
    assert out["wrench"] == [12345.0] * 6


def test_generated_source_has_no_m_pi_pow_heap_or_file_scope_data():
    import re

    src = re.sub(r"/\*.*?\*/", "", (GENERATED / "src" / f"{PAPER}.c").read_text(), flags=re.S)
    for banned in ("M_PI", "pow(", "powf(", "malloc", "free(", "double", "float"):
        assert banned not in src, banned
    # every file-scope static is a function or a read-only table: no state between calls
    for m in re.finditer(r"^static (.*)$", src, re.M):
        assert "(" in m.group(1) or m.group(1).startswith("const "), m.group(0)
    assert not re.search(r"^[ \t]+static (?!const )", src, re.M), "a mutable function-scope static"
