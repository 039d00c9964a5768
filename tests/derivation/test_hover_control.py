"""The hover controller's design at regenerate time (derivation/hover_control.py): mpmath from exact
Jacobians, against the simulator's SciPy design of the same weights, and the pieces on their own."""
from __future__ import annotations

import mpmath
import numpy as np
import pytest
import sympy as sp
from scipy.linalg import solve_continuous_are

from flapsym.derivation import hover_control as hc
from flapsym.runtime.models import model
from flapsym.runtime.vehicle_files import hover_weights, load
from flapsym.simulator import craft as crafts, flights, hover

PAPERS = ("doman2009", "schenato2003")


@pytest.fixture(scope="module", params=PAPERS)
def designed(request):
    paper = request.param
    m = model(paper)
    v = load(m.default_vehicle)
    plant = m.load("hover_plant")(v)
    return paper, plant, hc.design(plant, hover_weights(v, m.flight.virtual_inputs)), crafts.craft(paper, v)


def test_the_gain_is_the_simulators_lqr_of_the_same_weights(designed):
    """SciPy's Riccati solution (LAPACK, doubles) and the Jacobians by CasADi's AD of the generated
    averaged dynamics: the same gain to 1e-7 of its largest entry (measured 2e-10 and 3e-13: SciPy's
    round-off through the Riccati equation's conditioning; the mpmath one is good to ~40 digits)."""
    paper, plant, d, c = designed
    K = np.array(hc.doubles(d.K))
    reference = hover.design(c)
    assert np.abs(K - reference.K).max() <= 1e-7 * np.abs(K).max()
    gain = np.array(hc.doubles(d.gain))
    assert np.abs(gain - reference.M @ reference.K).max() <= 1e-7 * np.abs(gain).max()
    assert d.rank == reference.rank == 12 and list(d.held) == []


def test_the_riccati_solution_holds_and_the_closed_loop_is_stable(designed):
    _, _, d, _ = designed
    assert d.riccati_residual < mpmath.mpf(10) ** -40
    assert all(mpmath.re(p) < 0 for p in d.poles) and len(d.poles) == 15
    # the poles are the eigenvalues of the augmented closed loop in doubles, to 1e-9 of their size
    A, B, K = (np.array(hc.doubles(m)) for m in (d.A, d.B, d.K))
    Aa = np.block([[A, np.zeros((12, 3))], [np.eye(3, 12), np.zeros((3, 3))]])
    Ba = np.vstack([B, np.zeros((3, B.shape[1]))])
    eig = np.sort_complex(np.linalg.eigvals(Aa - Ba @ K))
    mp = np.sort_complex(np.array([complex(p) for p in d.poles]))
    assert np.abs(eig - mp).max() <= 1e-9 * np.abs(mp).max()


def test_structural_zeros_are_exact_zeros(designed):
    """An entry the exact system decouples (e.g. doman2009's lift X from the lateral position) is 0, not
    round-off: the printed constants do not depend on how a machine rounds."""
    _, _, d, _ = designed
    K = np.array(hc.doubles(d.K))
    assert (K == 0).sum() >= K.size // 2
    nonzero = np.abs(K[K != 0])
    assert nonzero.min() > 1e-12 * nonzero.max()


@pytest.mark.parametrize("q_hover", [(1, 0, 0, 0), (sp.sqrt(2) / 2, 0, -sp.sqrt(2) / 2, 0)])
def test_error_maps_are_the_simulators_by_differences(q_hover):
    G, H = hc.error_maps(tuple(sp.sympify(q) for q in q_hover))
    assert H * G == sp.eye(12)
    qh = np.array([float(q) for q in q_hover])
    x_hover = np.r_[np.zeros(6), qh, np.zeros(3)]
    Gd = np.column_stack([(flights.state_of(e, qh) - flights.state_of(-e, qh)) / 2e-6 for e in np.eye(12) * 1e-6])
    Hd = np.column_stack([(flights.error_state(x_hover + e, qh) - flights.error_state(x_hover - e, qh)) / 2e-6
                          for e in np.eye(13) * 1e-6])
    # central differences of smooth maps at step 1e-6: truncation ~1e-12, round-off ~1e-10
    assert np.abs(np.array(G, float) - Gd).max() < 1e-8
    assert np.abs(np.array(H, float) - Hd).max() < 1e-8


def test_care_matches_scipy_and_an_uncontrollable_mode_is_found():
    rng = np.random.default_rng(7)
    A = rng.normal(size=(4, 4))
    B = rng.normal(size=(4, 2))
    with mpmath.workdps(hc.DIGITS):
        P = hc.care(mpmath.matrix(A.tolist()), mpmath.matrix(B.tolist()))
    reference = solve_continuous_are(A, B, np.eye(4), np.eye(2))
    assert np.abs(np.array(hc.doubles(P)) - reference).max() < 1e-9 * np.abs(reference).max()
    # a state no input reaches: rank 3 of 4, the complement along it
    A2 = np.diag([-1.0, -2.0, -3.0, 0.5])
    B2 = np.array([[1.0], [1.0], [1.0], [0.0]])
    with mpmath.workdps(hc.DIGITS):
        rank, _, V_unc = hc.controllable_subspace(mpmath.matrix(A2.tolist()), mpmath.matrix(B2.tolist()))
    assert rank == 3 and abs(abs(V_unc[3, 0]) - 1) < 1e-30
