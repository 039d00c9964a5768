"""schenato2003: the catalogue's coverage, verdicts and checks, and the derivation's key results."""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy import integrate

from flapsym.derivation.schenato2003 import linearisation, model, numeric, periodic_state, pwm, pwm_map, rigid_body
from flapsym.derivation.schenato2003 import symbols as s

# Numerical comparisons below use 1e-10 relative (the catalogue's quadrature tolerance): double-precision
# quadrature of these smooth integrands reaches ~1e-13.
TOL = 1e-10
NUMERIC_CLAIMS = {"fz_maximum", "time_constant", "quadrant_table", "operating_quadrants",
                  "pi_local_invertibility", "phase_plane_area",
                  "settling_within_a_cycle", "lift_quality_factor"}


@pytest.fixture(scope="session")
def catalogue(catalogues):
    return catalogues["schenato2003"]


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
                "eq18", "pseudo_inverse", "quadrant_table", "operating_quadrants", "pi_local_invertibility",
                "phase_plane_area", "settling_within_a_cycle", "lift_quality_factor"}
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
    fx, fy, fz, tx, ty, tz = numeric.evaluate_average_wrench(P, (0.5, 0.0, 0.0, 0.5, 0.0, 0.0))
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
    closed = np.array(numeric.evaluate_average_wrench(P, u))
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
        numeric.evaluate_average_wrench(P, u)


@pytest.mark.parametrize("index, value, name", [(0, 0.0, "F"), (3, -1.0, "T"), (1, float("nan"), "L"),
                                               (2, "x", "A_0"), (2, 2.0, "A_0")])
def test_bad_params_raise_value_error_naming_the_parameter(index, value, name):
    p = list(P)
    p[index] = value
    with pytest.raises(ValueError, match=name):
        numeric.evaluate_average_wrench(p, (0.5, 0.0, 0.0, 0.5, 0.0, 0.0))


def test_fields_the_average_does_not_read_are_not_checked():
    """As in the C: the thorax's K_DC, omega_n, Q do not enter the averaged wrench, so they are not read."""
    for thorax in ([float("nan"), float("inf"), float("nan")], [-1.0, -1.0, -1.0]):  # not finite; outside
        p = P[:4] + thorax  # K_DC, omega_n, Q
        for u in ((0.5, 0.0, 0.0, 0.5, 0.0, 0.0), (0.37, 0.12, 0.07, 0.61, -0.15, -0.04)):
            # unread, they change nothing: the same value as with the valid P, to the bit
            assert numeric.evaluate_average_wrench(p, u) == numeric.evaluate_average_wrench(P, u)
        fz = numeric.evaluate_average_wrench(p, (0.5, 0.0, 0.0, 0.5, 0.0, 0.0))[2]
        assert fz == pytest.approx(32 * P[0] * P[2] ** 2 / P[3] ** 2, rel=1e-12)  # as test_symmetric_hover_lift_only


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
        numeric.evaluate_stroke(0.0, 1.2, 0.0, 0.0, 1.0, 0.01)
    with pytest.raises(ValueError, match="T"):
        numeric.evaluate_stroke(0.0, 0.5, 0.0, 0.0, 1.0, 0.0)


def test_stroke_spans_the_stated_extremes():
    top = numeric.evaluate_stroke(0.2, 0.4, 0.1, 0.0, 1.0, 0.01)
    bottom = numeric.evaluate_stroke(0.2, 0.4, 0.1, 0.004, 1.0, 0.01)
    assert top[0] == pytest.approx(0.1 + 1.2, rel=1e-14)
    assert bottom[0] == pytest.approx(0.1 - 1.2, rel=1e-14)
    assert top[1] == pytest.approx(-2 * 1.2 / 0.004, rel=1e-14)  # downstroke rate


# ------------------------------------------------------------------- Section IV at the paper's operating points

def _wrench_by_ode(frequency_hz: float, cycles_from: list[tuple[float, int]], params: dict | None = None):
    """The thorax ODE (Eq 13 derived: phi'' + omega_n/Q phi' + omega_n^2 phi = K_DC omega_n^2 v) integrated by
    DOP853 from rest through `cycles_from` [(duty, number of cycles), ...], each piece of the square wave on
    its own (v jumps at the switches); returns the mean (f_z, f_x, tau_y) of each wingbeat of the last stage.
    Independent of periodic_state: no matrix exponential, no periodic solve, no Gauss-Legendre."""
    p = pwm_map.checked_params(params)
    wn, Q, K, V0, F, L = p["omega_n"], p["Q"], p["K_DC"], p["V_0"], p["F"], p["L"]
    T = 1.0 / frequency_hz

    def rhs(t, y, v):
        ph, q = y[0], y[1]
        # Eq 6 with phi_l = phi_r (two wings): f_z = 2F q^2, f_x = -2F q|q| cos(phi), tau_y = -2FL q^2 sin(phi)
        return [q, -wn / Q * q - wn**2 * ph + K * wn**2 * v,
                2 * F * q * q, -2 * F * q * abs(q) * math.cos(ph), -2 * F * L * q * q * math.sin(ph)]

    y = np.zeros(5)
    t = 0.0
    means = []
    for duty, n in cycles_from:
        means = []
        for _ in range(n):
            y[2:] = 0.0
            for v, length in ((V0, duty * T), (-V0, (1 - duty) * T)):
                sol = integrate.solve_ivp(rhs, (t, t + length), y, method="DOP853", args=(v,), rtol=1e-12,
                                          atol=[1e-14, 1e-11, 1e-20, 1e-20, 1e-22])
                y, t = sol.y[:, -1].copy(), t + length
            means.append(y[2:] / T)
    return means


def test_ode_wrench_integrand_is_the_derived_one():
    kept, _ = pwm.symmetric_wrench()
    q, ph = s.phidot, s.phi
    typed = sp.Matrix([2 * s.F * q**2, -2 * s.F * q * sp.Abs(q) * sp.cos(ph), -2 * s.F * s.L * q**2 * sp.sin(ph)])
    assert sp.simplify(kept - typed) == sp.zeros(3, 1)


@pytest.fixture(scope="module")
def ode_grid():
    """The mean wrench at the 3x3 operating points by the ODE from rest (40 wingbeats: the transient is
    below 1e-18 of its start at 140 Hz), then one wingbeat integrated."""
    from flapsym.derivation.schenato2003 import operating_points as op

    return {(f, d): _wrench_by_ode(f, [(d, 41)])[-1] for f in op.FREQUENCIES_HZ for d in op.DUTIES}


def test_operating_point_signs_match_an_independent_ode_quadrature(ode_grid, catalogue):
    """The 3x3 grid's signs, from pwm_map and as the entry's grid table shows them, against the ODE's."""
    from flapsym.derivation.schenato2003 import operating_points as op

    L = pwm_map.NOMINAL["L"]
    exact = op.grid()
    shown = {r[0]: r[1:] for r in catalogue["operating_quadrants"].tables[0].rows}
    for (f, d), w in ode_grid.items():
        ode = np.array([w[1] / w[0], w[2] / (L * w[0])])
        mine = np.array(op.normalised(exact[(f, d)]))
        assert abs(w[0] - exact[(f, d)][0]) <= 1e-8 * w[0], (f, d)
        assert np.max(np.abs(ode - mine)) <= 1e-8, (f, d, ode, mine)
        ode_signs = (0, 0) if d == 0.5 else tuple(int(x) for x in np.sign(ode))
        if d != 0.5:  # the signs, decided far above both routes' errors
            assert np.min(np.abs(ode)) > 1e-3
            assert ode_signs == op.signs(exact[(f, d)]), (f, d)
        text = "(" + ", ".join("0" if v == 0 else f"{v:+d}" for v in ode_signs) + ")"
        assert shown[f"{f:.0f} Hz"][op.DUTIES.index(d)].startswith(text + "; printed "), (f, d)


def test_symmetric_duty_column_is_zero(ode_grid, catalogue):
    """d = 0.5: f_x = tau_y = 0 at every frequency by half-wave symmetry, within 1e-12 of f_z (exact route)
    and 1e-8 (the ODE's); the entry shows it as 0 and gives no printed entry there."""
    from flapsym.derivation.schenato2003 import operating_points as op

    L = pwm_map.NOMINAL["L"]
    for f in op.FREQUENCIES_HZ:
        w = pwm_map.mean_wrench(f, 0.5)
        assert abs(w[1]) <= 1e-12 * w[0] and abs(w[2]) <= 1e-12 * L * w[0]
        assert op.signs(w) == (0, 0)
        o = ode_grid[(f, 0.5)]
        assert abs(o[1]) <= 1e-8 * o[0] and abs(o[2]) <= 1e-8 * L * o[0]
    rows = catalogue["operating_quadrants"].tables[1].rows
    half = [r for r in rows if r[1] == "0.5"]
    assert len(half) == 3 and all(r[4:8] == ["0", "0", "(0, 0)", "no entry"] for r in half)


def _printed_key(f, d, ref):
    if f == ref or d == 0.5:
        return None
    return (">" if f > ref else "<", ">" if d > 0.5 else "<")


def test_operating_point_verdict_and_convention_counts_are_consistent(ode_grid, catalogue):
    """The counts of the entry's convention table recomputed here from the ODE's wrench, each convention
    applied as what it means physically (axes reversed, the duty of the other half-cycle)."""
    from flapsym.derivation.schenato2003 import printed

    e = catalogue["operating_quadrants"]
    L = pwm_map.NOMINAL["L"]

    def sg(w):
        return tuple(int(x) for x in np.sign([w[1] / w[0], w[2] / (L * w[0])]))

    outputs = {"as stated": (1, 1), "f_x opposite": (-1, 1), "tau_y opposite": (1, -1),
               "f_x and tau_y opposite": (-1, -1)}
    switch = pwm_map.reversal_at_switch_frequency()
    rows = {(r[0], r[1]): r for r in e.tables[2].rows}
    assert len(rows) == 10
    any_reproduces = {k: False for k in printed.QUADRANTS}
    for (name, ref_name), row in rows.items():
        assert ref_name in ("150 Hz", f"{switch:.2f} Hz")
        ref = 150.0 if ref_name == "150 Hz" else switch
        if name.startswith("d the fraction"):
            signs = lambda f, d: sg(ode_grid[(f, round(1 - d, 12))])  # noqa: E731
        else:
            flip = next(v for k, v in sorted(outputs.items(), key=lambda kv: -len(kv[0])) if name.startswith(k))
            signs = lambda f, d, flip=flip: tuple(a * b for a, b in zip(flip, sg(ode_grid[(f, d)])))  # noqa: E731
        count = 0
        for j, (key, pr) in enumerate(printed.QUADRANTS.items()):
            pts = [(f, d) for f, d in ode_grid if _printed_key(f, d, ref) == key]
            ok = bool(pts) and all(signs(f, d) == pr for f, d in pts)
            assert row[2 + j].startswith("yes" if ok else "no"), (name, key)
            count += ok
            any_reproduces[key] |= ok
        assert row[-1] == f"{count} of 4", name
    stated = rows[("as stated", "150 Hz")][-1]
    assert e.verdict == ("agrees" if stated == "4 of 4" else "erratum")
    if e.verdict == "erratum":
        ce = e.counterexample
        assert ce and set(ce["at"]) == {"frequency_hz", "duty"} and ce["printed"] != ce["derived"]
    missing = [k for k, ok in any_reproduces.items() if not ok]
    assert ("no convention reproduces (errata whatever the convention): none" in e.note) == (missing == [])


def test_duty_of_the_other_half_cycle_reverses_f_x_and_tau_y():
    """Half-wave symmetry: v(t; 1 - d) = -v(t + d T; d), so phi -> -phi and f_x, tau_y reverse, f_z stays."""
    rng = np.random.default_rng(14)
    for f, d in zip(rng.uniform(120.0, 190.0, 4), rng.uniform(0.2, 0.8, 4)):
        a, b = pwm_map.mean_wrench(f, d), pwm_map.mean_wrench(f, 1 - d)
        assert np.max(np.abs(a * np.array([1, -1, -1]) - b)) <= 1e-10 * a[0], (f, d)


def test_settling_wingbeats_match_an_ode_from_rest(catalogue):
    """150 Hz, d 0.5 -> 0.4: the first three wingbeats after the step by the ODE (the old periodic state
    reached from rest) against settling(); the entry's row follows from the residuals it shows."""
    from flapsym.derivation.schenato2003 import operating_points as op

    ode = _wrench_by_ode(150.0, [(0.5, 40), (0.4, 3)])
    exact = pwm_map.settling(150.0, 0.5, 0.4, 3)
    for o, x in zip(ode, exact):
        assert np.max(np.abs(o - x)) <= 1e-8 * x[0]
    e = catalogue["settling_within_a_cycle"]
    rows = {(r[0], r[1]): r for r in e.tables[0].rows}
    assert len(rows) == len(op.FREQUENCIES_HZ) * len(op.DUTY_STEPS)
    res = op.wingbeats_to_settle(150.0, 0.5, 0.4)
    row = rows[("150", "0.5 -> 0.4")]
    assert row[2] == ", ".join(f"{x:.2f}" for x in res[1][0][:3]) and row[3] == str(res[1][1])
    assert all(r[6] == ("yes" if r[3] == r[5] == "1" else "no") for r in rows.values())
    assert e.verdict == ("agrees" if all(r[6] == "yes" for r in rows.values()) else "erratum")
