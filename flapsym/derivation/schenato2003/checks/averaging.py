"""The wingbeat average of the delayed-stall wrench: Theorem 1 (Eqs 7-8), the averaged force and torque
(Eqs 9-10 and their rows lost in the extraction) and the averaged wrench's Jacobian."""
from __future__ import annotations

import sympy as sp

from .. import averaging, delayed_stall, linearisation, printed
from .. import symbols as s
from ...catalogue import Catalogue, define
from .common import check, cmp, worst, zero


def add(cat: Catalogue, quad: dict) -> None:
    G = sp.Function("G")
    cat.add(define("eq7", "Time-varying system with T-periodic input u(v, t) (Theorem 1)",
                   delayed_stall.total_wrench(),
                   note="Theorem 1's statement is adopted as stated (the paper omits its proof); here u = (phi_l, phi_r) "
                        "enters through the wrench of Eq 6."))
    e = cat.add(define("eq8", "Averaged system f_bar = (1/T) int_0^T f dt",
                       sp.Integral(G(s.t), (s.t, 0, s.T)) / s.T,
                       note="Quadrature: each wing's six averaged components (Eqs 9-10 derived) against the time "
                            "integral of Eq 6 along Eq 4."))
    e.quadrature = worst(quad["averages"].values())
    avg = averaging.average_wrench()
    swapped = averaging.average_wrench("swapped")
    sinc_true = lambda wing: sp.sinc(s.A_0 * (1 + s.wing_inputs(wing)[1]))  # noqa: E731
    forces = [quad["averages"][(w, i)] for w in s.WINGS for i in range(3)]
    torques = [quad["averages"][(w, i)] for w in s.WINGS for i in range(3, 6)]

    e = cmp(cat, "eq9", "Averaged force (f_x, f_y)", printed.eq9(), sp.Matrix(avg[0:2]), readable=False,
            note="Best reading of a garbled extraction (four lines, no third row): f_x from lines 1 and 3, f_y from "
                 "lines 2 and 4; the f_z row is lost (eq9_fz). Against the derivation: each sinc(A_0/4) is "
                 "sinc(A_0 (1 + kappa)) of that wing, and f_y's sign is that of the swapped tip positions.")
    e.quadrature = worst(forces)
    fx_fixed, fy_fixed = printed.eq9(sinc_true)
    e.checks.append(check("with sinc(A_0 (1 + kappa)), the f_x reading equals the derived f_x", zero(fx_fixed - avg[0])))
    e.checks.append(check("with sinc(A_0 (1 + kappa)), the f_y reading equals the swapped-tip f_y",
                          zero(fy_fixed - swapped[1])))
    e = cat.add(define("eq9_fz", "Averaged force f_z (row lost in the extraction)", avg[2],
                       note="Derived; at symmetric hover it is 32 F A_0^2 / T^2 = f_0 of Eq 12."))
    e.checks.append(check("f_z at hover equals Eq 12's f_0", zero(avg[2].subs(s.HOVER) - linearisation.F0)))
    e.quadrature = worst(forces)

    e = cmp(cat, "eq10", "Averaged torque (tau_x, tau_y)", printed.eq10(), sp.Matrix(avg[3:5]), readable=False,
            note="Best reading as for Eq 9; tau_z is lost (eq10_tz). Against the derivation: sinc(A_0/4) is "
                 "sinc(A_0 (1 + kappa)); the prefactor is 4 F L A_0^2 / T^2, not 4 F L A_0^3 / T^2; tau_x is the "
                 "difference of the wings' terms (a roll torque), the reading their sum; tau_y is half the reading. "
                 "No sign convention reconciles the magnitudes.")
    e.quadrature = worst(torques)
    tx_fixed, ty_fixed = printed.eq10(sinc_true)
    e.checks.append(check("with sinc(A_0 (1 + kappa)), the tau_y reading is twice the derived tau_y",
                          zero(ty_fixed - 2 * avg[4])))
    e = cat.add(define("eq10_tz", "Averaged torque tau_z (row lost in the extraction)", avg[5],
                       note="Derived: the yaw torque from the difference of the wings' downstroke fractions."))
    e.quadrature = worst(torques)
    e = cat.add(define("jacobian", "Averaged-wrench Jacobian d(f, tau)/d nu at any admissible nu",
                       linearisation.jacobian(),
                       note="Quadrature by Leibniz's rule: the switch rho T moves with rho and phidot jumps there, so "
                            "(g_down - g_up)(rho T) joins the integral of the differentiated wrench."))
    e.quadrature = quad["jacobian"]
