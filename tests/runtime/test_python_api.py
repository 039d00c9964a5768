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
from test_casadi_backend import (DIGITS, FLIGHT, MODEL_TOLERANCE, SPECS, _mp_args, natural_scale, random_inputs,
                                 reference, relative_error, saved, spec_inputs)
from test_exports import VALID, _python_values, boundary_cases
from doman2009_reference import average_scale as doman2009_average_scale, lever as doman2009_lever
from schenato2003_reference import half_stroke_rates as schenato2003_half_stroke_rates
from schenato2003_reference import wing_force as schenato2003_wing_force

ROOT = Path(__file__).resolve().parents[2]
DECLARED = {"doman2009": doman2009_exports.exports(), "schenato2003": schenato2003_exports.exports()}
MODULES = {"doman2009": flapsym.doman2009, "schenato2003": flapsym.schenato2003}
FUNCTIONS = [(paper, f.name) for paper, d in sorted(DECLARED.items()) for f in d.functions]
# the flight dynamics take a body and a state: their C is checked against the model in tests/codegen/backends/c/test_c_flight.py,
# and here against the saved CasADi functions (checked against the model in test_casadi_backend.py's
# test_saved_flight_dynamics_match_model)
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


# ------------------------------------------------------------------------------ at the domains' edges

# The C tests' edges (test_c_backend.py's and test_c_schenato2003.py's params() and wing() in double):
# |delta| 1e-9 of omega / 2 short of the split cycle's pole, rho 1e-9 from 0 and 1, A and A_0 at their
# closed bounds (3 and pi/2) and near 0, eta and alpha near their bounds, kappa near -1, |gamma| = 1,
# the extreme frequencies. Each case overrides the functions' valid inputs (test_exports.VALID).
EDGE = 1 - 1e-9
_DOMAN2009_WINGS = [(1e4, EDGE * 1e4 / 2), (1.0, -EDGE / 2), (700.0, EDGE * 350.0), (1e4, 0.0),
                    (2 * math.pi * 30, -EDGE * math.pi * 30)]
_SCHENATO2003_WINGS = [(1e-9, -1 + 1e-3, 1.0), (EDGE, 1.0, -1.0), (0.01, 0.0, 0.0), (0.99, -1 + 1e-3, -1.0),
                       (0.5, 1.0, 1.0)]
EDGE_CASES = {
    "doman2009": [  # (p's edges, u's wings, geometry's edges; b from 0.01 to 0.99 of VALID's R = 0.015)
        ({"A": 3.0}, (0, 1), {"A": 3.0, "b": 0.99 * 0.015}),
        ({"A": 1e-3, "eta": 1.55}, (1, 0), {"A": 1e-3, "alpha": 1e-6}),
        ({"A": 2.5, "eta": -1.55, "alpha": 1e-3}, (2, 3), {"alpha": 1.5707, "eta": -1.55, "b": 0.01 * 0.015}),
        ({"A": 3.0, "alpha": math.pi / 2 - 1e-3}, (3, 2), {"A": 3.0, "eta": 1.55}),
        ({"A": 3.0, "eta": 1.55}, (4, 2), {"A": 2.5}),
    ],
    "schenato2003": [  # (p's edges, u's wings, geometry's edges)
        ({"A_0": math.pi / 2, "T": 1e-3}, (0, 1), {"A_0": math.pi / 2, "T": 1e-3}),
        ({"A_0": 1e-3, "T": 1.0}, (1, 0), {"A_0": 1e-3, "T": 1.0}),
        ({"A_0": math.pi / 2, "T": 1.0}, (2, 3), {"A_0": math.pi / 2}),
        ({"A_0": math.pi / 2}, (4, 0), {"A_0": math.pi / 2, "Q": 0.5}),
        ({"A_0": 1e-3}, (3, 4), {"A_0": 1e-3, "T": 1.0}),
    ],
}
# The C tests' double tolerance (about 5000 units of roundoff: room for the few hundred operations of the
# longest function, not for a wrong term), times kappa for the time-dependent outputs.
EDGE_TOLERANCE = 1e-12


def _doman2009_rates(omega: float, delta: float) -> tuple[float, float, float, float]:
    """(period, upstroke end, upstroke rate, downstroke rate) of one wing: the phase runs at omega - delta
    until pi / (omega - delta), at omega (omega - delta) / (omega - 2 delta) after."""
    return (2 * math.pi / omega, math.pi / (omega - delta), omega - delta,
            omega * (omega - delta) / (omega - 2 * delta))


def _schenato2003_rates(p: dict, rho: float, kappa: float) -> tuple[float, float, float, float]:
    """(period, downstroke end, downstroke rate, upstroke rate): |phidot| = 2 A_0 (1 + kappa) / (rho T) on
    the downstroke [0, rho T), / ((1 - rho) T) on the upstroke."""
    down, up = schenato2003_half_stroke_rates(p, rho, kappa)
    return p["T"], rho * p["T"], down, up


def _wings(paper: str, inputs: dict) -> list[tuple[float, float, float, float]]:
    """Each wing's (period, switch, rate before the switch, rate after) at inputs."""
    if paper == "doman2009":
        if "u" not in inputs:
            return [_doman2009_rates(inputs["omega"], inputs["delta"])]
        u = inputs["u"]
        return [_doman2009_rates(u[0], u[1]), _doman2009_rates(u[2], u[3])]
    if "u" not in inputs:
        return [_schenato2003_rates(inputs["p"], inputs["rho"], inputs["kappa"])]
    u = inputs["u"]
    return [_schenato2003_rates(inputs["p"], u[0], u[1]), _schenato2003_rates(inputs["p"], u[3], u[4])]


def _clear(wings, t: float) -> bool:
    """t is clear of every wing's switches by a thousand times the rounding of t mod its period: the
    half-stroke it lies in is not in doubt."""
    for period, switch, _, _ in wings:
        tau = math.fmod(t, period) % period
        if min(tau, abs(tau - switch), period - tau) <= 1e3 * 2.0**-52 * (abs(t) + period):
            return False
    return True


def _edge_times(paper: str, inputs: dict) -> list[float]:
    """The middle of each half-stroke of each wing, in the first wingbeat, three later and one before 0,
    those clear of every wing's switches (at least one of each half-stroke of each wing)."""
    wings, times = _wings(paper, inputs), []
    for period, switch, _, _ in wings:
        for middle in (switch / 2, (switch + period) / 2):
            clear = [t for t in (middle, middle + 3 * period, middle - period) if _clear(wings, t)]
            assert clear, f"no time in the middle of a half-stroke clear of the switches at {inputs}"
            times += clear
    return times


def _local_rates(paper: str, inputs: dict, t: float) -> list[tuple[float, float]]:
    """Each wing's (rate of the half-stroke t lies in, period)."""
    wings = _wings(paper, inputs)
    assert _clear(wings, t), f"t = {t!r} is at a switch of {inputs}"
    return [(before if math.fmod(t, period) % period < switch else after, period)
            for period, switch, before, after in wings]


def _time_scales(paper: str, name: str, inputs: dict, values: list[float]) -> tuple[list[float], float]:
    """The C tests' natural scales and kappa of the time-dependent outputs, with each wing's rate that of the
    half-stroke t lies in (not the faster of the two: at the edges one is 1e9 times the other, and would
    leave the other half-stroke unchecked)."""
    p, t = inputs["p"], inputs["t"]
    rates = _local_rates(paper, inputs, t)
    kappa = max(1.0, max(rate * (abs(t) + period) for rate, period in rates))  # the phase's condition in t
    if paper == "doman2009":
        k = (p["k_L"] + p["k_D"]) * p["A"] ** 2
        if name == "stroke":
            return [p["A"] + abs(p["eta"]), p["A"] * rates[0][0]], kappa
        force = k * sum(rate**2 for rate, _ in rates)
        return [force] * 3 + [force * doman2009_lever(p)] * 3, kappa
    if name == "stroke":
        size = p["A_0"] * (abs(inputs["gamma"]) + 1 + inputs["kappa"])
        return [size, rates[0][0]], max(1.0, rates[0][0] * (abs(t) + p["T"]) / size)
    force = p["F"] * sum(rate**2 for rate, _ in rates)
    return [force] * 3 + [force * p["L"]] * 3, kappa


def _edge_inputs(paper: str, name: str) -> list[dict]:
    """The function's inputs (as the C tests pass them) at every edge case, and at each of _edge_times."""
    valid, wings = VALID[paper][name], {"doman2009": _DOMAN2009_WINGS, "schenato2003": _SCHENATO2003_WINGS}[paper]
    out = []
    for p_edges, (left, right), geometry_edges in EDGE_CASES[paper]:
        inputs = {k: (dict(v) if isinstance(v, dict) else v) for k, v in valid.items()}
        if "p" in inputs:
            inputs["p"].update(p_edges)
        if "geometry" in inputs:
            inputs["geometry"].update(geometry_edges)
        if "u" in inputs:
            inputs["u"] = [*wings[left], *wings[right]]
        elif name == "stroke":
            inputs.update(dict(zip(("omega", "delta") if paper == "doman2009" else ("rho", "kappa", "gamma"),
                                   wings[left])))
        if "t" in inputs:
            out += [{**inputs, "t": t} for t in _edge_times(paper, inputs)]
        else:
            out.append(inputs)
    return out


def _scales(paper: str, name: str, inputs: dict, values: list[float]) -> tuple[list[float], float, float]:
    """(natural scales, kappa, conditioning of E) of the function's outputs at inputs: the C tests' (their
    docstrings define them; written out here so that the model's values come from the evaluators the test
    above has made already), the time-dependent ones from _time_scales."""
    if "t" in inputs:
        return (*_time_scales(paper, name, inputs, values), 1.0)
    p, u = inputs.get("p"), inputs.get("u")
    if name == "params_from_geometry":  # products and copies: each field against its own size
        return [max(abs(v), 1e-300) for v in values], 1.0, 1.0
    if name == "hover_linearisation":  # each entry against the largest of its unit (the CasADi test's)
        scales, at = [], 0
        for out in DECLARED[paper].function(name).outputs:
            ref = np.array(values[at:at + out.size], dtype=float).reshape(out.shape)
            scales += [max(v, 1e-300) for v in natural_scale(out, ref).ravel()]
            at += out.size
        return scales, 1.0, 1.0
    if paper == "doman2009":
        if name == "average_wrench":
            force = sum(doman2009_average_scale(p, u))
            return [force] * 3 + [force * doman2009_lever(p)] * 3, 1.0, 1.0
        if name == "average_wrench_jacobian":  # each wing's average over its distance to the pole
            per_wing, dist = doman2009_average_scale(p, u), [u[0] - 2 * abs(u[1]), u[2] - 2 * abs(u[3])]
            return [per_wing[j // 2] / dist[j // 2] * (1 if i < 3 else doman2009_lever(p))
                    for i in range(6) for j in range(4)], 1.0, 1.0
        if name == "hover_trim":
            return [values[0]] * 5, 1.0, 1.0
        if name == "allocation":  # E against S_i / v_j, E^-1 relative to its own norm
            ell, omega_0 = doman2009_lever(p), inputs["omega_0"]
            S = (p["k_L"] + p["k_D"]) * p["A"] ** 2 * omega_0**2
            rows, cols = [S, S, S * ell, S * ell, S * ell], [omega_0] * 4 + [ell]
            inverse = values[25:]
            c = max(1.0, max(abs(inverse[j * 5 + i]) * rows[i] / cols[j] for i in range(5) for j in range(5)))
            return ([rows[i] / cols[j] for i in range(5) for j in range(5)]
                    + [c * cols[j] / rows[i] for j in range(5) for i in range(5)]), 1.0, c
    else:
        if name == "average_wrench":
            force = schenato2003_wing_force(p, u, 0) + schenato2003_wing_force(p, u, 1)
            return [force] * 3 + [force * p["L"]] * 3, 1.0, 1.0
        if name == "average_wrench_jacobian":  # each wing's average over the reach of the input
            scales = []
            for i in range(6):
                for j in range(6):
                    rho, kappa, gamma = u[3 * (j // 3):3 * (j // 3) + 3]
                    reach = [min(rho, 1 - rho), 1 + kappa, 1 / p["A_0"]][j % 3]
                    scales.append(schenato2003_wing_force(p, u, j // 3) * (1 if i < 3 else p["L"])
                                  * max(1.0, p["A_0"] * (1 + kappa + abs(gamma))) / reach)
            return scales, 1.0, 1.0
        if name == "input_map":  # entries of a few at most: against the larger of 1 and their own size
            return [max(1.0, abs(v)) for v in values], 1.0, 1.0
        if name == "hover_trim":  # T; u (numbers of order one); p at the hover period
            return [values[0]] + [1.0] * 6 + [max(abs(v), 1e-300) for v in values[7:]], 1.0, 1.0
    raise KeyError(f"{paper}.{name}")


def _edge_reference(paper: str, name: str, inputs: dict):
    """(values, scales, kappa, conditioning) of the model at inputs (the interior test's evaluators, at
    DIGITS digits at exactly these binary inputs)."""
    spec, f = SPECS[f"{paper}_{name}"], DECLARED[paper].function(name)
    ports = {k: (v if isinstance(v, list) else [v]) for k, v in _python_values(f, inputs).items()}
    with mpmath.workdps(DIGITS):
        values = [float(v) for r in reference(spec.function_name) for v in r(*_mp_args(spec, ports))]
    return (values, *_scales(paper, name, inputs, values))


@pytest.mark.parametrize("paper,name", MODEL_FUNCTIONS)
def test_api_matches_the_model_at_the_domains_edges(paper, name):
    """The C tests' edge cases, stacked and evaluated in one call (kernels.c's vectorised loops, or
    points.c's calls of the C library), against the model at 40 digits: each output within
    EDGE_TOLERANCE of its natural scale there (the C tests' scales; the time-dependent ones by the
    rate of the half-stroke t lies in), times kappa."""
    f = DECLARED[paper].function(name)
    cases = _edge_inputs(paper, name)
    references = [_edge_reference(paper, name, c) for c in cases]
    if name == "allocation":  # a near-singular E (a large inverse) is the C singularity test's business
        kept = [k for k, r in enumerate(references) if r[3] < 1e3]
        assert len(kept) >= 3, "too few well-conditioned edge cases"
        cases, references = [cases[k] for k in kept], [references[k] for k in kept]
    values = [_python_values(f, c) for c in cases]
    stacked = {i.name: np.array([v[i.name] for v in values], dtype=float) for i in f.inputs}
    got = getattr(MODULES[paper], name)(**stacked)
    got = got if isinstance(got, tuple) else (got,)
    flat = np.column_stack([np.asarray(g, dtype=float).reshape(len(cases), -1) for g in got])
    worst_nudged = 0.0
    for k, (want, scales, kappa, _) in enumerate(references):
        assert np.all(np.isfinite(flat[k])), (name, cases[k])
        errors = np.abs(flat[k] - want) / np.asarray(scales) / kappa
        # the negative control: the values 1e-9 off (relative) at points like this one are caught
        nudged = np.abs(flat[k] * (1 + 1e-9) - want) / np.asarray(scales) / kappa
        worst_nudged = max(worst_nudged, float(nudged.max()))
        assert errors.max() <= EDGE_TOLERANCE, \
            f"{paper}.{name} at {cases[k]}: output {int(errors.argmax())} rel.err {errors.max():.2e} (over kappa {kappa:.1e})"
    assert worst_nudged > EDGE_TOLERANCE, f"a 1e-9 error would pass: {worst_nudged:.1e}"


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
