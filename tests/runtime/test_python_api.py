"""The numeric Python API (flapsym.doman2009, flapsym.schenato2003, flapsym.Vehicle): the generated C at
many points against the SymPy model, the declared domains applied exactly as the C applies them,
broadcasting, and no SymPy at numeric use."""
from __future__ import annotations

import inspect
import json
import math
import platform
import random
import re
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

import flapsym
import flapsym.doman2009
import flapsym.schenato2003
from flapsym.runtime import native_sources, points
from flapsym.codegen.backends.python import kernels as python_kernels
from flapsym.derivation.doman2009 import exports as doman2009_exports
from flapsym.derivation.schenato2003 import exports as schenato2003_exports
from test_casadi_backend import (DIGITS, FLIGHT, MODEL_TOLERANCE, SPECS, _mp_args, random_inputs, reference,
                                 relative_error, saved, spec_inputs)
from test_exports import VALID, _python_values, boundary_cases

ROOT = Path(__file__).resolve().parents[2]
DECLARED = {"doman2009": doman2009_exports.exports(), "schenato2003": schenato2003_exports.exports()}
MODULES = {"doman2009": flapsym.doman2009, "schenato2003": flapsym.schenato2003}
FUNCTIONS = [(paper, f.name) for paper, d in sorted(DECLARED.items()) for f in d.functions]
# the flight dynamics take a body and a state: their C is checked against the model in tests/codegen/backends/c/test_c_flight.py,
# and here against the saved CasADi functions (checked against the model in tests/simulator/test_flight.py)
MODEL_FUNCTIONS = [(p, n) for p, n in FUNCTIONS if f"{p}_{n}" not in FLIGHT]
POINTS = 25


def _stacked(paper: str, name: str, samples: list[dict]) -> dict[str, np.ndarray]:
    """Each input of one function over the samples (one point each), stacked into arrays along the first axis."""
    out = {}
    for inp in DECLARED[paper].function(name).inputs:
        column = np.array([s[inp.name] for s in samples], dtype=float)
        out[inp.name] = column[:, 0] if inp.kind == "scalar" else column
    return out


def test_every_declared_function_is_in_the_api_with_the_declared_inputs():
    for paper, declared in DECLARED.items():
        module = MODULES[paper]
        for f in declared.functions:
            fn = getattr(module, f.name)
            assert list(inspect.signature(fn).parameters) == [i.name for i in f.inputs], f.name
            assert "Parameters" in fn.__doc__ and "Returns" in fn.__doc__


@pytest.mark.parametrize("paper,name", [(p, n) for p, n in FUNCTIONS if f"{p}_{n}" in FLIGHT])
def test_flight_dynamics_match_the_saved_casadi_functions(paper, name):
    spec = SPECS[f"{paper}_{name}"]
    fn = saved(spec.function_name)
    samples = [spec_inputs(spec, {}, f"python-api-{name}-{k}") for k in range(POINTS)]
    got = getattr(MODULES[paper], name)(**_stacked(paper, name, samples))
    for k, values in enumerate(samples):
        want = np.array(fn(**{port.name: values[port.name] for port in spec.inputs})["xdot"]).ravel()
        scale = np.maximum(np.abs(want), np.max(np.abs(want)) * 1e-3)
        assert np.max(np.abs(got[k] - want) / scale) <= 1e-10, (name, k)  # two double programs of one model


@pytest.mark.parametrize("paper,name", MODEL_FUNCTIONS)
def test_api_matches_the_model_at_many_points_in_one_call(paper, name):
    """25 random admissible points stacked into arrays and evaluated in one call, against mpmath on the
    SymPy model (the C and CasADi tests' reference, at the same tolerance and for the same reason)."""
    spec = SPECS[f"{paper}_{name}"]
    rng = random.Random(f"python-api-{paper}-{name}")
    samples = [random_inputs(paper, rng) for _ in range(POINTS)]
    got = getattr(MODULES[paper], name)(**_stacked(paper, name, samples))
    got = got if isinstance(got, tuple) else (got,)
    worst = 0.0
    for k, values in enumerate(samples):
        with mpmath.workdps(DIGITS):
            refs = [np.array(r(*_mp_args(spec, values)).tolist(), dtype=float) for r in reference(spec.function_name)]
        for out, ref, value in zip(spec.outputs, refs, got):
            assert value.shape[0] == POINTS
            worst = max(worst, relative_error(out, np.asarray(value[k], dtype=float).reshape(ref.shape), ref))
    assert worst <= MODEL_TOLERANCE, f"{paper}.{name}: max relative error {worst:.2e}"


@pytest.mark.parametrize("paper", sorted(DECLARED))
def test_api_refuses_what_the_c_refuses_and_names_it(paper):
    """Each quantity's NaN, infinities and the doubles at and either side of its bounds: the API raises a
    ValueError naming the function and the field exactly when the declared domain (the C's check) refuses."""
    checked = 0
    for f in DECLARED[paper].functions:
        from flapsym.derivation.exports import domain_table
        from flapsym.runtime import validation

        table = domain_table(f)
        for what, inputs in boundary_cases(f, VALID[paper][f.name]):
            values = _python_values(f, inputs)
            refused = bool(validation.refused(table, values)[0].any())
            call = getattr(MODULES[paper], f.name)
            if refused:
                field = what.split(" ")[0].split(".")[-1]
                with pytest.raises(ValueError, match=rf"{paper}\.{f.name}: .*{field}"):
                    call(**values)
            else:
                try:
                    call(**values)
                except ValueError as exc:  # a result the C refuses (an overflow, a singular matrix)
                    assert "the C library refused" in str(exc), f"{f.name}: {what}: {exc}"
            checked += 1
    assert checked > 100


def test_one_bad_point_among_many_is_named_and_nothing_is_returned():
    p = np.array([VALID["doman2009"]["average_wrench"]["p"][q.name] for q in doman2009_exports.PARAMS.fields])
    u = np.tile(VALID["doman2009"]["average_wrench"]["u"], (4, 3, 1))
    u[2, 1, 3] = np.nan
    with pytest.raises(ValueError, match=r"u\.delta_R = nan at point \(2, 1\) is not finite"):
        flapsym.doman2009.average_wrench(p, u)
    with pytest.raises(ValueError, match=r"u must hold 4 values \(omega_L, delta_L, omega_R, delta_R\)"):
        flapsym.doman2009.average_wrench(p, u[..., :3])
    with pytest.raises(ValueError, match="u must hold real numbers"):
        flapsym.doman2009.average_wrench(p, [["a", 1, 2, 3]])


def test_inputs_broadcast_like_numpy_operands():
    valid = VALID["doman2009"]["instantaneous_wrench"]
    p = np.array([valid["p"][q.name] for q in doman2009_exports.PARAMS.fields])
    u = np.array(valid["u"]) * np.linspace(0.9, 1.1, 3)[:, None]  # (3, 4)
    t = np.linspace(0.0, 0.02, 5)[:, None, None] + np.zeros((1, 3, 1))  # (5, 3, 1) -> points (5, 3, 1)
    got = flapsym.doman2009.instantaneous_wrench(p, u, t[..., 0])
    assert got.shape == (5, 3, 6)
    for i in range(5):
        for j in range(3):
            one = flapsym.doman2009.instantaneous_wrench(p, u[j], float(t[i, j, 0]))
            assert one.shape == (6,)
            np.testing.assert_array_equal(got[i, j], one)  # the same C at the same point: bit for bit
    phi, phidot = flapsym.doman2009.stroke(p, 700.0, 50.0, np.linspace(0, 0.01, 7))
    assert phi.shape == phidot.shape == (7,)
    omega_0, trim = flapsym.doman2009.hover_trim(p, 1e-4, 9.81)
    assert np.ndim(omega_0) == 0 and trim.shape == (4,)


def test_vehicle_gives_values_units_sources_and_the_models_records():
    robofly = flapsym.Vehicle.shipped("robofly")
    assert robofly.paper == "doman2009"
    value, unit, source = robofly["mass"]
    assert (value, unit) == (60e-6, "kg") and "Wood" in source
    committed = json.loads((ROOT / "generated" / "vehicles" / "robofly.json").read_text())
    names = [q.name for q in doman2009_exports.PARAMS.fields]
    # the committed table is rounded to 12 significant digits; the C's sum of products differs by ulps
    np.testing.assert_allclose(robofly.params(), [committed["parameters"][n] for n in names], rtol=1e-11, atol=0)
    omega_0, u = flapsym.doman2009.hover_trim(robofly, robofly.mass, robofly.gravity)
    assert math.isclose(omega_0, committed["hover"]["omega_0_rad_s"], rel_tol=1e-11)
    np.testing.assert_array_equal(flapsym.doman2009.average_wrench(robofly, u),
                                  flapsym.doman2009.average_wrench(robofly.params(), u))
    with pytest.raises(ValueError, match="no shipped vehicle 'nope'; shipped: mfi, robofly"):
        flapsym.Vehicle.shipped("nope")
    with pytest.raises(ValueError, match="is a schenato2003 vehicle"):
        flapsym.doman2009.average_wrench(flapsym.Vehicle.shipped("mfi"), u)


def test_a_vehicles_records_are_worked_out_once_and_cannot_be_changed_through_it():
    robofly = flapsym.Vehicle.shipped("robofly")
    p = robofly.params()
    u = [384.0, 0.0, 384.0, 0.0]
    before = flapsym.doman2009.average_wrench(robofly, u)
    p[0] *= 2.0  # the caller's copy: the vehicle's own record is not this array
    np.testing.assert_array_equal(flapsym.doman2009.average_wrench(robofly, u), before)
    assert robofly.record("p") is robofly.record("p")  # computed once, by the generated params_from_geometry
    with pytest.raises(ValueError, match="read-only"):
        robofly.record("p")[0] = 0.0
    with pytest.raises(ValueError, match="records p, geometry and body, not 'q'"):
        robofly.record("q")


def test_keyword_and_positional_calls_agree():
    robofly = flapsym.Vehicle.shipped("robofly")
    u = np.array([384.0, 10.0, 390.0, -5.0])
    positional = flapsym.doman2009.average_wrench(robofly.params(), u)
    np.testing.assert_array_equal(flapsym.doman2009.average_wrench(u=u, p=robofly), positional)
    np.testing.assert_array_equal(flapsym.doman2009.average_wrench(robofly, u=u), positional)
    with pytest.raises(TypeError, match="missing a required argument: 'u'"):
        flapsym.doman2009.average_wrench(robofly)
    with pytest.raises(TypeError, match="too many positional arguments"):
        flapsym.doman2009.average_wrench(robofly, u, u)


def test_a_bad_vehicle_file_names_the_key_and_range(tmp_path):
    text = (ROOT / "flapsym" / "vehicles" / "robofly.toml").read_text().replace("value = 60e-6", "value = -1.0")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(ValueError, match=r"bad\.toml: key 'mass' = -1 kg is out of range; allowed \(0, 1\) kg"):
        flapsym.Vehicle.load(bad)


def test_numeric_use_imports_no_sympy():
    script = ("import sys, flapsym, flapsym.doman2009 as d, flapsym.schenato2003 as s\n"
              "v = flapsym.Vehicle.shipped('robofly')\n"
              "w0, u = d.hover_trim(v, v.mass, v.gravity)\n"
              "d.average_wrench_jacobian(v, u)\n"
              "s.average_wrench([1e-9, 0.01, 1.0, 0.007, 1.0, 900.0, 3.0], [0.5, 0, 0, 0.5, 0, 0])\n"
              "assert 'sympy' not in sys.modules, 'sympy imported'\n"
              "print('ok')\n")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr


def test_the_compiled_module_matches_the_generated_c():
    """A module compiled from an older generated/ would be noticed at its first use (points._native)."""
    from flapsym import _native
    from flapsym.runtime import native_sources

    built = _native.ffi.string(_native.lib.flapsym_native_digest()).decode()
    assert built == native_sources.digest(ROOT / "generated")
    assert points.generated_tree() == ROOT / "generated"


def test_a_batch_split_over_threads_gives_the_same_bits_and_names_a_bad_point_in_any_part(monkeypatch):
    valid = VALID["doman2009"]["average_wrench_jacobian"]
    p = np.array([valid["p"][q.name] for q in doman2009_exports.PARAMS.fields])
    n = 4 * points.MIN_POINTS_PER_THREAD + 3
    u = np.array(valid["u"]) * np.linspace(0.8, 1.2, n)[:, None]
    monkeypatch.setattr(points, "THREADS", 1)
    one = flapsym.doman2009.average_wrench_jacobian(p, u)
    monkeypatch.setattr(points, "THREADS", 3)
    points._executor.cache_clear()
    np.testing.assert_array_equal(flapsym.doman2009.average_wrench_jacobian(p, u), one)
    u[n - 2, 2] = -1.0  # omega_R in the last thread's part
    with pytest.raises(ValueError, match=rf"u\.omega_R = -1\.0 at point \({n - 2},\) is outside its domain"):
        flapsym.doman2009.average_wrench_jacobian(p, u)
    points._executor.cache_clear()


VECTORISED = re.findall(r"^int flapsym_(\w+?)_points\(", (ROOT / "generated" / "python" / "kernels.c").read_text(), re.M)


def test_the_averaged_models_have_vectorised_point_loops():
    """The functions a design sweep calls (each paper's averaged wrench and its Jacobian) take the
    vectorised loops of kernels.c, and no function has two loops."""
    assert {f"{p}_{n}" for p in DECLARED for n in ("average_wrench", "average_wrench_jacobian")} <= set(VECTORISED)
    scalar = re.findall(r"^int flapsym_(\w+?)_points\(", (ROOT / "generated" / "python" / "points.c").read_text(), re.M)
    assert not set(scalar) & set(VECTORISED)
    assert sorted(scalar + VECTORISED) == sorted(f"{p}_{n}" for p, n in FUNCTIONS)


def test_the_vectorised_loops_call_glibcs_vector_math():
    """On x86-64 Linux the module links glibc's libmvec (its vector sin and cos are what makes the loops
    fast); a libmvec missing there is a missing tool like the others (conftest.missing)."""
    from conftest import missing

    if not native_sources.vector_math():
        if sys.platform == "linux" and platform.machine() in ("x86_64", "AMD64"):
            missing("glibc's libmvec", "libc6-dev")
        pytest.skip("the loops call glibc's vector math on x86-64 Linux only")
    from flapsym import _native  # noqa: F401

    assert "libmvec" in Path("/proc/self/maps").read_text()


@pytest.mark.parametrize("function", VECTORISED)
def test_a_vectorised_point_has_the_same_bits_alone_and_anywhere_in_a_batch(function):
    """2 BLOCK + 5 points (two whole blocks and a short one) in one call, each equal bit for bit to the same point
    called alone (a short block repeats its last point, so every point takes one vector path), and the
    reversed batch gives the reversed results."""
    paper = next(p for p in DECLARED if function.startswith(p + "_"))
    name = function[len(paper) + 1:]
    rng = random.Random(f"vectorised-{function}")
    samples = [random_inputs(paper, rng) for _ in range(2 * python_kernels.BLOCK + 5)]
    fn = getattr(MODULES[paper], name)

    def outputs(result):
        return result if isinstance(result, tuple) else (result,)

    batch = outputs(fn(**_stacked(paper, name, samples)))
    backwards = outputs(fn(**_stacked(paper, name, samples[::-1])))
    for k, s in enumerate(samples):
        alone = outputs(fn(**_stacked(paper, name, [s])))
        for whole, reverse, one in zip(batch, backwards, alone):
            np.testing.assert_array_equal(whole[k], one[0])
            np.testing.assert_array_equal(reverse[len(samples) - 1 - k], one[0])


@pytest.mark.parametrize("paper,name", MODEL_FUNCTIONS)
def test_one_point_alone_gives_the_bits_it_gets_in_a_batch(paper, name):
    """A call at one point (no batch axis) takes its own short path to the C; it must give the same bits
    as the same point among others, and a scalar output as a 0-d value."""
    rng = random.Random(f"one-point-{paper}-{name}")
    samples = [random_inputs(paper, rng) for _ in range(3)]
    fn = getattr(MODULES[paper], name)

    def outputs(result):
        return result if isinstance(result, tuple) else (result,)

    batch = outputs(fn(**_stacked(paper, name, samples)))
    alone = outputs(fn(**{k: v[1] for k, v in _stacked(paper, name, samples).items()}))
    for whole, one in zip(batch, alone):
        assert np.shape(one) == whole.shape[1:]
        np.testing.assert_array_equal(whole[1], one)


def test_parameters_shared_or_per_point_are_checked_alike():
    """Parameters shared by every point are checked once, per-point parameters at each point: a bad
    field is named either way, and nothing is returned."""
    valid = VALID["doman2009"]["average_wrench"]
    p = np.array([valid["p"][q.name] for q in doman2009_exports.PARAMS.fields])
    u = np.tile(valid["u"], (5, 1))
    bad = p.copy()
    bad[0] = -1.0  # k_L
    with pytest.raises(ValueError, match=r"p\.k_L = -1\.0 .*outside its domain"):
        flapsym.doman2009.average_wrench(bad, u)
    per_point = np.tile(p, (5, 1))
    per_point[3, 0] = np.nan
    with pytest.raises(ValueError, match=r"p\.k_L = nan at point \(3,\) is not finite"):
        flapsym.doman2009.average_wrench(per_point, u)
    np.testing.assert_array_equal(flapsym.doman2009.average_wrench(np.tile(p, (5, 1)), u),
                                  flapsym.doman2009.average_wrench(p, u))


@pytest.mark.parametrize("threads", [1, 2])
def test_a_result_the_c_refuses_in_a_batch_is_located_and_nothing_is_returned(monkeypatch, threads):
    """A batch keeps no statuses (the C only counts its refusals), so a point whose inputs are in the
    domain but whose result is not finite is found by a second call: the message names that point and
    its status. rho_l = 5e-324 > 0 is admissible, and 1/((1 - rho_l) rho_l) overflows."""
    monkeypatch.setattr(points, "THREADS", threads)
    p = np.array([1.2e-9, 7.15e-3, 1.05, 1 / 150, 1.0, 2 * np.pi * 150, 3.0])
    n = 3 * points.MIN_POINTS_PER_THREAD + 7
    u = np.tile([0.5, 0.1, 0.05, 0.45, -0.1, 0.0], (n, 1))
    flapsym.schenato2003.average_wrench(p, u)
    at = n - 5  # in the last thread's part
    u[at, 0] = 5e-324
    with pytest.raises(ValueError, match=rf"refused point \({at},\): a result is not finite \(overflow\) \(status -5\)"):
        flapsym.schenato2003.average_wrench(p, u)
    points._executor.cache_clear()


@pytest.mark.parametrize("function", VECTORISED + re.findall(
    r"^int flapsym_(\w+?)_points\(", (ROOT / "generated" / "python" / "points.c").read_text(), re.M)[:3])
def test_a_point_loop_without_statuses_counts_what_it_refuses_and_writes_the_same_outputs(function):
    """status may be NULL (a batch's first pass): the loop returns the same count of refused points and
    writes the same bits at the points it accepts as with the statuses kept."""
    paper = next(p for p in DECLARED if function.startswith(p + "_"))
    name = function[len(paper) + 1:]
    f = points.Paper(paper).functions[name]
    rng = random.Random(f"null-status-{function}")
    samples = [random_inputs(paper, rng) for _ in range(2 * python_kernels.BLOCK + 3)]
    stacked = _stacked(paper, name, samples)
    bad = {1, 20, 2 * python_kernels.BLOCK + 2}  # one point in each block refused: a NaN in the first input
    first = f.input_names[0]
    for k in bad:
        stacked[first][k] = np.nan if stacked[first].ndim == 1 else stacked[first][k] * np.nan
    arrays = [np.asarray(stacked[i], dtype=float) for i in f.input_names]
    n = len(samples)
    results = []
    for status in (np.full(n, 7, np.intc), None):  # the API's own call of the loop, statuses kept or not
        out = [np.zeros((n, *row)) for _, row in f._plan[2]]
        results.append((f._run(n, (n,), arrays, out, status), out, status))
    (kept, out_kept, status), (counted, out_counted, _) = results
    assert kept == counted == len(bad)
    assert set(np.flatnonzero(status)) == bad
    good = [k for k in range(n) if k not in bad]
    for a, b in zip(out_kept, out_counted):
        np.testing.assert_array_equal(a[good], b[good])
