"""schenato2003: the catalogue's coverage, verdicts and checks, and the derivation's key results."""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy import integrate

from flapsym.derivation.schenato2003 import linearisation, model, periodic_state, pwm, pwm_map, rigid_body
from flapsym.derivation.schenato2003 import symbols as s

# Numerical comparisons below use 1e-10 relative (the catalogue's quadrature tolerance): double-precision
# quadrature of these smooth integrands reaches ~1e-13.
TOL = 1e-10
NUMERIC_CLAIMS = {"fz_maximum", "time_constant", "quadrant_table", "pi_local_invertibility", "phase_plane_area",
                  "settling_within_a_cycle", "lift_quality_factor"}


@pytest.fixture(scope="session")
def catalogue():
    from flapsym.derivation.schenato2003.verification import build_catalogue

    return build_catalogue()


def test_catalogue_covers_equations_tables_and_claims(catalogue):
    ids = set(catalogue.ids())
    wanted = {f"eq{i}" for i in range(1, 22)} | {"table1", "quadrant_table"} | NUMERIC_CLAIMS
    wanted |= {f"eq6_{c}" for c in s.WRENCH_NAMES} | {"input_map", "input_map_pinv", "pseudo_inverse", "steady_state",
                                                      "pwm_mean_wrench"}
    assert sorted(wanted - ids) == []


def test_no_derived_result_fails(catalogue):
    assert [(e.id, [c.name for c in e.checks if not c.passed]) for e in catalogue.failed] == []


def test_quadrature_checks_within_tolerance(catalogue):
    checked = [e for e in catalogue.entries if e.quadrature is not None]
    assert len(checked) >= 12
    for e in checked:
        assert e.quadrature.points >= 50, e.id
        assert e.quadrature.max_rel_error <= TOL, (e.id, e.quadrature.max_rel_error)


def test_errata_have_counterexamples(catalogue):
    errata = {e.id: e for e in catalogue.errata}
    expected = {"eq1", "eq5", "eq6_f_x", "eq6_f_y", "eq6_tau_x", "eq11", "eq12", "eq13_input", "eq15", "table1",
                "eq18", "pseudo_inverse", "quadrant_table", "pi_local_invertibility", "phase_plane_area",
                "settling_within_a_cycle", "lift_quality_factor"}
    assert sorted(expected - set(errata)) == []
    for e in errata.values():
        ce = e.counterexample
        assert ce and ce["printed"] != ce["derived"], e.id


def test_verdicts_are_from_the_fixed_set_and_agreement_is_proven(catalogue):
    for e in catalogue.entries:
        assert e.verdict in ("agrees", "erratum", "unreadable", "definition")
        if e.verdict == "agrees" and e.id not in NUMERIC_CLAIMS:
            assert e.symbolic_match is True, e.id
        if e.verdict == "unreadable":
            assert e.printed is not None and e.note, e.id  # the best reading and what was read


def test_agreements_the_derivation_reproduces(catalogue):
    for eid in ("eq5_F", "eq6_f_z", "eq6_tau_y", "eq14", "eq20", "eq21", "fz_maximum", "time_constant"):
        assert catalogue[eid].verdict == "agrees", eid


def test_input_map_is_the_jacobian_of_the_averaged_wrench_not_typed():
    J = model.average_wrench().jacobian(sp.Matrix(s.INPUTS)).subs(s.HOVER)
    f0 = 32 * s.F * s.A_0**2 / s.T**2
    tau0 = f0 * s.L * s.A_0
    rows = [J[0, :] / f0, J[2, :] / f0, J[3, :] / tau0, J[4, :] / tau0, J[5, :] / tau0]
    assert sp.simplify(sp.Matrix.vstack(*rows) - model.input_map()) == sp.zeros(5, 6)
    assert sp.simplify(J[1, :]) == sp.zeros(1, 6)  # f_y cannot be set
    assert linearisation.unsettable_components() == ["f_y"]


def test_B_times_its_pseudo_inverse_is_identity():
    B, Bp = model.input_map(), model.input_map_pinv()
    assert (B * Bp).applyfunc(sp.simplify) == sp.eye(5)
    for a0 in (0.3, 1.0, 1.4):
        Bn = np.array(B.subs(s.A_0, a0).evalf(), dtype=float)
        Bpn = np.array(Bp.subs(s.A_0, a0).evalf(), dtype=float)
        assert np.allclose(Bn @ Bpn, np.eye(5), atol=1e-12)
        assert np.allclose(Bpn, np.linalg.pinv(Bn), atol=1e-12)


def test_hat_is_the_cross_product_and_the_printed_one_its_negative():
    w, q = sp.Matrix(sp.symbols("w1:4", real=True)), sp.Matrix(sp.symbols("q1:4", real=True))
    assert sp.expand(rigid_body.hat(w) * q - w.cross(q)) == sp.zeros(3, 1)
    from flapsym.derivation.schenato2003 import printed

    assert sp.expand(printed.omega_hat(w) + rigid_body.hat(w)) == sp.zeros(3, 3)


P = [1.3e-9, 7e-3, 1.0, 1 / 150.0, 2.6e-3, 2 * math.pi * 150.0, 3.0]


def test_symmetric_hover_lift_only():
    fx, fy, fz, tx, ty, tz = model.evaluate_average_wrench(P, (0.5, 0.0, 0.0, 0.5, 0.0, 0.0))
    assert fz == pytest.approx(32 * P[0] * P[2] ** 2 / P[3] ** 2, rel=1e-12)
    for v in (fx, fy):
        assert abs(v) <= 1e-15 * fz
    for v in (tx, ty, tz):
        assert abs(v) <= 1e-15 * fz * P[1]


def test_instantaneous_wrench_averages_to_the_closed_form():
    f = sp.lambdify((s.t,) + tuple(model.INPUTS) + tuple(model.PARAMS), list(model.instantaneous_wrench()), "numpy")
    u = [0.37, 0.12, 0.07, 0.61, -0.15, -0.04]
    T = P[3]
    cuts = [0.0] + sorted([u[0] * T, u[3] * T]) + [T]
    quad = sum(integrate.quad_vec(lambda tt: np.asarray(f(tt, *u, *P), float), a, b, epsabs=0, epsrel=1e-13)[0]
               for a, b in zip(cuts[:-1], cuts[1:])) / T
    closed = np.array(model.evaluate_average_wrench(P, u))
    scale = np.array([closed[2]] * 3 + [closed[2] * P[1]] * 3)
    assert np.max(np.abs(quad - closed) / scale) <= TOL


def test_periodic_state_returns_to_itself_and_matches_table1():
    th = periodic_state.Thorax(2 * math.pi * 150.0, 3.0, 2.6e-3)
    dr = periodic_state.Drive(100.0, 0.37, 2 * math.pi * 160.0)
    pieces = periodic_state.cycle(th, dr)
    x0, xT = pieces[0].x0, pieces[-1].end_state()
    scale = np.max(np.abs(np.concatenate([p.state(np.linspace(p.t0, p.t1, 200)) for p in pieces])), axis=0)
    assert np.max(np.abs(xT - x0) / scale) <= 1e-13
    # the 3rd harmonic of phi from the exact state against Table I (derived), Gauss-Legendre per piece
    xg, wg = np.polynomial.legendre.leggauss(200)
    coef = 0
    for p in pieces:
        tt = (p.t1 - p.t0) / 2 * xg + (p.t0 + p.t1) / 2
        coef += (p.t1 - p.t0) / 2 * np.sum(wg * p.state(tt)[:, 0] * np.exp(-3j * dr.omega_0 * tt))
    coef *= 2 / dr.period
    _, ph, _ = periodic_state.fourier_coefficients(th, dr, 3)
    assert abs(coef - ph[2]) <= TOL * scale[0]


def test_table1_derived_coefficient_is_the_polar_form():
    vdc, vn = pwm.square_wave_coefficients()
    assert sp.simplify(vdc - s.V_0 * (2 * s.d - 1)) == 0
    assert sp.simplify((vn - pwm.square_wave_coefficient_closed()).rewrite(sp.exp)) == 0


def test_pwm_mean_wrench_fourier_route_converges_to_the_exact_one():
    exact = np.array(model.pwm_mean_wrench(152.0, 0.43))
    errs = [np.abs(np.array(model.pwm_mean_wrench(152.0, 0.43, harmonics=N)) - exact)[0] / exact[0] for N in (8, 32, 128)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-7


def test_pwm_symmetric_drive_has_no_forward_force_or_pitch_torque():
    fz, fx, ty = model.pwm_mean_wrench(157.0, 0.5)
    assert fz > 0
    assert abs(fx) <= 1e-12 * fz and abs(ty) <= 1e-12 * fz * pwm_map.NOMINAL["L"]


@pytest.mark.parametrize("u, name", [
    ((0.0, 0.0, 0.0, 0.5, 0.0, 0.0), "rho_l"),
    ((0.5, 0.0, 0.0, 1.0, 0.0, 0.0), "rho_r"),
    ((0.5, -1.0, 0.0, 0.5, 0.0, 0.0), "kappa_l"),
    ((0.5, 0.0, 0.0, 0.5, -1.5, 0.0), "kappa_r"),
    ((0.5, 0.0, float("nan"), 0.5, 0.0, 0.0), "gamma_l"),
    ((0.5, 0.0, 0.0, 0.5, 0.0, float("inf")), "gamma_r"),
    ((0.5, 0.0, 0.0, 0.5, 0.0), "u must hold 6"),
])
def test_bad_wing_inputs_raise_value_error_naming_the_argument(u, name):
    with pytest.raises(ValueError, match=name):
        model.evaluate_average_wrench(P, u)


@pytest.mark.parametrize("index, value, name", [(0, 0.0, "F"), (3, -1.0, "T"), (1, float("nan"), "L"),
                                               (2, "x", "A_0"), (2, 2.0, "A_0")])
def test_bad_params_raise_value_error_naming_the_parameter(index, value, name):
    p = list(P)
    p[index] = value
    with pytest.raises(ValueError, match=name):
        model.evaluate_average_wrench(p, (0.5, 0.0, 0.0, 0.5, 0.0, 0.0))


def test_fields_the_average_does_not_read_are_not_checked():
    """As in the C: the thorax's K_DC, omega_n, Q do not enter the averaged wrench, so they are not read."""
    p = list(P)
    p[6] = float("nan")
    assert len(model.evaluate_average_wrench(p, (0.5, 0.0, 0.0, 0.5, 0.0, 0.0))) == 6


@pytest.mark.parametrize("kwargs, name", [
    ({"frequency_hz": 0.0, "duty": 0.5}, "frequency_hz"),
    ({"frequency_hz": float("nan"), "duty": 0.5}, "frequency_hz"),
    ({"frequency_hz": 150.0, "duty": 1.0}, "duty"),
    ({"frequency_hz": 150.0, "duty": -0.1}, "duty"),
    ({"frequency_hz": 150.0, "duty": 0.5, "harmonics": 0}, "harmonics"),
    ({"frequency_hz": 150.0, "duty": 0.5, "params": {"Q": 0.4}}, "Q"),
    ({"frequency_hz": 150.0, "duty": 0.5, "params": {"V_0": -1.0}}, "V_0"),
    ({"frequency_hz": 150.0, "duty": 0.5, "params": {"mass": 1.0}}, "unknown name"),
])
def test_bad_pwm_arguments_raise_value_error_naming_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        model.pwm_mean_wrench(**kwargs)


def test_bad_stroke_arguments_raise_value_error():
    with pytest.raises(ValueError, match="rho"):
        model.evaluate_stroke(0.0, 1.2, 0.0, 0.0, 1.0, 0.01)
    with pytest.raises(ValueError, match="T"):
        model.evaluate_stroke(0.0, 0.5, 0.0, 0.0, 1.0, 0.0)


def test_stroke_spans_the_stated_extremes():
    top = model.evaluate_stroke(0.2, 0.4, 0.1, 0.0, 1.0, 0.01)
    bottom = model.evaluate_stroke(0.2, 0.4, 0.1, 0.004, 1.0, 0.01)
    assert top[0] == pytest.approx(0.1 + 1.2, rel=1e-14)
    assert bottom[0] == pytest.approx(0.1 - 1.2, rel=1e-14)
    assert top[1] == pytest.approx(-2 * 1.2 / 0.004, rel=1e-14)  # downstroke rate
