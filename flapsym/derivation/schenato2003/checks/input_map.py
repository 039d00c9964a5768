"""The input map B about symmetric hover (Eqs 11-12), its pseudo-inverse B^+ against the printed
B^dagger, and the hover trim."""
from __future__ import annotations

import sympy as sp

from .. import linearisation, printed
from .. import symbols as s
from ...catalogue import Catalogue, Entry, define
from .common import check, cmp, zero


def add(cat: Catalogue, quad: dict) -> None:
    B = linearisation.input_map()
    Bp = printed.eq11().jacobian(sp.Matrix(s.INPUTS))
    e = cmp(cat, "eq11", "Input map B: w = B (nu - nu_hover)", Bp, B,
            note="Derived B is the hover Jacobian of the averaged wrench, rows (f_x, f_z, tau_x, tau_y, tau_z) over "
                 "(f_0, f_0, tau_0, tau_0, tau_0) of Eq 12. It differs from Eq 11: sinc(A_0) for sinc(A_0/4) in "
                 "w_1; w_3's coefficient is (sin A_0 + A_0 cos A_0)/(2 A_0^2), w_4's sin(A_0)/(2 A_0) and w_5's "
                 "1/A_0 (the torques scale with A_0^2, tau_0 with A_0^3). Signs: under the stated tip positions "
                 "w_3 has the printed sign and w_5 the opposite; under the swapped ones the reverse, so no sign "
                 "convention reconciles B.")
    e.quadrature = quad["input_map"]
    Bs = linearisation.input_map("swapped")
    at = {s.A_0: 1}
    sign = lambda x: int(sp.sign(x.subs(at)))  # noqa: E731
    facts = (sign(B[2, 1]) == sign(Bp[2, 1]), sign(B[4, 0]) != sign(Bp[4, 0]),
             sign(Bs[2, 1]) != sign(Bp[2, 1]), sign(Bs[4, 0]) == sign(Bp[4, 0]))
    e.checks.append(check("signs of w_3 and w_5 against the printed ones under each tip convention (A_0 = 1)",
                          all(facts), f"stated: w_3 same, w_5 opposite; swapped: w_3 opposite, w_5 same -> {facts}"))
    f0p, t0p = printed.eq12_scales()
    e = cmp(cat, "eq12", "Linearised wrench about symmetric hover", printed.eq12(), linearisation.first_order_wrench(),
            note="Derived: hover wrench plus hover Jacobian times (nu - nu_hover); differs from Eq 12 with Eq 11's w "
                 "as B does. Eq 12 holds with the derived B: f - f_0 z = f_0 (w_1, 0, w_2), tau = tau_0 (w_3, w_4, w_5).")
    hover = linearisation.hover_wrench()
    e.checks.append(check("f_0 = 32 F A_0^2 / T^2 is the derived hover lift", zero(hover[2] - f0p)))
    e.checks.append(check("hover wrench has no other component", zero(sp.Matrix([hover[i] for i in (0, 1, 3, 4, 5)]))))
    lin = linearisation.first_order_wrench()
    w = B * sp.Matrix([v - s.HOVER[v] for v in s.INPUTS])
    eq12_derived = sp.Matrix([f0p * w[0], 0, f0p + f0p * w[1], t0p * w[2], t0p * w[3], t0p * w[4]])
    e.checks.append(check("Eq 12's shape holds with the derived B", zero(lin - eq12_derived)))

    Bplus = linearisation.input_map_pinv()
    unsettable = linearisation.unsettable_components()
    e = cat.add(define("input_map", "The 5x6 map B derived (Jacobian of the averaged wrench at hover)", B,
                       note="Rows w_1..w_5 = (f_x/f_0, (f_z - f_0)/f_0, tau_x/tau_0, tau_y/tau_0, tau_z/tau_0); columns "
                            "(rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r). The component no wing parameter moves "
                            f"to first order: {', '.join(unsettable)} (its Jacobian row vanishes at hover)."))
    e.quadrature = quad["input_map"]
    e.checks.append(check("rank B = 5 (the five virtual inputs are independent)", B.rank(simplify=True) == 5))
    e.checks.append(check("B B^+ = I_5 (symbolic)", (B * Bplus).applyfunc(sp.simplify) == sp.eye(5)))
    e.checks.append(check("f_y is the one component that cannot be set", unsettable == ["f_y"]))
    cat.add(define("input_map_pinv", "Pseudo-inverse B^+ = B^T (B B^T)^-1", Bplus))
    BtB = sp.simplify((B.T * B).det())
    singular = BtB == 0  # then the printed left inverse does not exist
    cat.add(Entry(
        id="pseudo_inverse", title="B^dagger = (B^T B)^-1 B^T as printed", verdict="erratum" if singular else "agrees",
        printed="(B^T B)^-1 B^T", derived="B^T (B B^T)^-1", symbolic_match=not singular,
        counterexample=None if not singular else {
            "at": {"A_0": 1.0}, "printed": f"det(B^T B) = {sp.sstr(BtB)}: B^T B (6x6, rank 5) has no inverse",
            "derived": f"det(B B^T) = {float(sp.simplify((B * B.T).det()).subs(s.A_0, 1)):.6g} != 0"},
        checks=[check("rank B^T B = 5 < 6 (a 6x6 product of a rank-5 map)", (B.T * B).rank(simplify=True) == 5,
                      sp.sstr(BtB))],
        note="For a 5x6 B of full row rank the right inverse is B^T (B B^T)^-1; (B^T B)^-1 B^T is the left inverse "
             "of a tall matrix."))
    cat.add(define("hover_trim", "Hover: f_0 = m g fixes the period T for a given A_0",
                   sp.sqrt(32 * s.F * s.A_0**2 / (s.m * s.g)),
                   note="Solved from 32 F A_0^2 / T^2 = m g for T > 0."))
