"""doman2009: the catalogue's coverage, verdicts and checks, and the derivation's key results."""
from __future__ import annotations

import math

import pytest
import sympy as sp

from flapsym.derivation.doman2009 import cycle_average, model, numeric, split_cycle
from flapsym.derivation.doman2009 import symbols as s


@pytest.fixture(scope="session")
def catalogue(catalogues):
    return catalogues["doman2009"]


def test_catalogue_covers_every_numbered_equation_and_tables(catalogue):
    ids = set(catalogue.ids())
    missing = [f"eq{i}" for i in range(1, 69) if f"eq{i}" not in ids]
    missing += [t for t in ("table1", "table2", "table3", "table4") if t not in ids]
    assert not missing


def test_no_derived_result_fails(catalogue):
    assert [e.id for e in catalogue.failed] == []


def test_quadrature_checks_within_tolerance(catalogue):
    checked = [e for e in catalogue.entries if e.quadrature is not None]
    assert len(checked) >= 30
    for e in checked:
        assert e.quadrature.points >= 50, e.id
        assert e.quadrature.max_rel_error <= 1e-10, e.id


def test_errata_have_counterexamples(catalogue):
    errata = {e.id: e for e in catalogue.errata}
    assert {"eq9", "eq68"} <= set(errata)
    for e in errata.values():
        ce = e.counterexample
        assert ce and ce["printed"] != ce["derived"]


def test_verdicts_are_from_the_fixed_set(catalogue):
    for e in catalogue.entries:
        assert e.verdict in ("agrees", "erratum", "unreadable", "definition")
        if e.verdict in ("agrees",):
            assert e.symbolic_match is True, e.id


def test_sigma_xi_derived_from_continuity_and_closure():
    sol = split_cycle.solve_sigma_xi()
    om, de = s.omega, s.delta
    assert sp.simplify(sol[s.sigma] - de * om / (om - 2 * de)) == 0
    assert sp.simplify(sol[s.xi] + 2 * sp.pi * de / (om - 2 * de)) == 0


def test_bessel_integral_closed_form():
    assert sp.simplify(cycle_average.bessel_cos_integral() - sp.pi * sp.besselj(1, s.A) / s.A) == 0


def test_paper_results_fall_out_at_unit_amplitude_zero_bias():
    x_r = cycle_average.wing_average("R", keep_sigma=True)[0].subs({s.A: 1, s.eta: 0})
    printed = s.k_L * s.omega_R / 4 * (2 * s.omega_R - s.delta_R + s.sigma)
    assert sp.simplify(x_r - printed) == 0


def test_hover_derivative_of_pitch_by_bob_weight_is_minus_weight():
    from flapsym.derivation.doman2009 import allocation

    E = allocation.effectiveness()
    w0 = allocation.hover_frequency()
    dM_dzeta = E[3, 4].subs(s.omega_0, w0)
    assert sp.simplify(dM_dzeta + s.m * s.g) == 0


P = [3e-9, 3e-9, -1e-3, 8e-3, math.radians(45), 3e-3, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]


@pytest.mark.parametrize("u, name", [
    ((0.0, 0.0, 600.0, 0.0), "omega_L"),
    ((-5.0, 0.0, 600.0, 0.0), "omega_L"),
    ((600.0, 300.0, 600.0, 0.0), "delta_L"),
    ((600.0, 0.0, 600.0, -300.0), "delta_R"),
    ((600.0, float("nan"), 600.0, 0.0), "delta_L"),
    ((600.0, 0.0, float("inf"), 0.0), "omega_R"),
])
def test_bad_inputs_raise_value_error_naming_the_argument(u, name):
    with pytest.raises(ValueError, match=name):
        numeric.evaluate_average_wrench(P, u)


def test_numeric_average_symmetric_hover_has_no_side_force_or_moments():
    X, Y, Z, L, M, N = numeric.evaluate_average_wrench(P, (600.0, 0.0, 600.0, 0.0))
    assert X == pytest.approx(3e-9 * 600.0**2, rel=1e-12)
    for v in (Y, Z, L, M, N):
        assert abs(v) <= 1e-15 * X
