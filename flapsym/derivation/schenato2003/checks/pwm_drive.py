"""The thorax driven by PWM: the square wave (Eq 16), its Fourier series (Eq 17, Table I), the exact
periodic steady state, the mean wrench of Eq 18 and the map Pi of Eq 19."""
from __future__ import annotations

import sympy as sp

from .. import printed, pwm
from .. import symbols as s
from ...catalogue import Catalogue, define
from .common import check, cmp, within, zero


def add(cat: Catalogue, quad: dict, numbers: dict) -> None:
    cat.add(define("eq16", "PWM drive v(t) = V_0 sign(d T - t), T = 2 pi / omega_0", pwm.square_wave(),
                   printed=printed.eq16(), note="Definition.")).quadrature = quad["square_wave"]
    cat.add(define("eq17", "Steady-state Fourier series w = W_DC + sum |W_n| cos(n omega_0 t + Theta(W_n))",
                   sp.Symbol("W_DC") + sp.Sum(sp.Abs(sp.Symbol("W_n")) * sp.cos(s.n * s.omega_0 * s.t + sp.arg(sp.Symbol("W_n"))),
                                              (s.n, 1, sp.oo)),
                   note="Definition; one-sided, so W_n = (2/T) int w exp(-j n omega_0 t) dt."))
    tab, tab_p = pwm.table1(), printed.table1()
    tab_closed = tab.subs(pwm.square_wave_coefficients()[1], pwm.square_wave_coefficient_closed())
    e = cmp(cat, "table1", "Table I: Fourier coefficients of v, phi, phidot (rows DC, n-th)", tab_p, tab_closed,
            note="Derived: V_n = 4 V_0 sin(pi n d) exp(-j pi n d)/(pi n) in Eq 17's one-sided convention, Phi_n = "
                 "V_n F(j n omega_0), Phidot_n = V_n Fdot(j n omega_0) (steady state of X exp(j w t)). The DC row "
                 "agrees; the printed n-th row 2 sin(pi d n)/(pi n) is the two-sided coefficient c_n of a unit "
                 "square wave with time measured from the centre of the +V_0 pulse: reconciled by those three "
                 "conventions (two-sided series, centred time origin, V_0 = 1).")
    e.quadrature = quad["table1"]
    cn = pwm.centred_two_sided_coefficient()
    e.checks.append(check("printed V_n = c_n (two-sided, centred, V_0 = 1)",
                          zero((tab_p[1, 0] - cn.subs(s.V_0, 1)).rewrite(sp.exp))))
    e.checks.append(check("phi and phidot columns are V_n times F and Fdot in both forms",
                          zero(tab_p[1, 1] / tab_p[1, 0] - tab[1, 1] / tab[1, 0])
                          and zero(tab_p[1, 2] / tab_p[1, 0] - tab[1, 2] / tab[1, 0])))
    e.checks.append(check("DC row agrees", zero(tab_p[0, :] - tab[0, :])))

    conv = numbers["convergence"]
    e = cat.add(define("steady_state", "Exact periodic steady state under the square wave (matrix exponential)",
                       "x_0 = (I - M)^-1 m with (M, m) from exp([[A, b u], [0, 0]] tau) of both pieces",
                       note=("Quadrature: the state at each switch against DOP853 integration of Eq 13 through one "
                             "period (50 random thoraxes and drives). Truncated Fourier series (Table I derived) "
                             "against it at the nominal drive, largest error relative to max|phi|, max|phidot|: "
                             + "; ".join(f"N = {N}: {a:.2e}, {b_:.2e}" for N, a, b_ in
                                         zip(conv["harmonics"], conv["phi"], conv["phidot"]))
                             + f". Fitted rates N^-{conv['rate_phi']:.2f} (phi), N^-{conv['rate_phidot']:.2f} "
                               "(phidot): the square wave's coefficients fall as 1/n, F(j n omega_0) as 1/n^2.")))
    e.quadrature = quad["periodic_state"]
    e.checks.append(within("closed-form exp([[A, b u], [0, 0]] h) equals mpmath's expm at 30 digits (50 points)",
                           quad["expm"]))
    monotone = all(b_ <= a for a, b_ in zip(conv["phi"], conv["phi"][1:])) and \
        all(b_ <= a for a, b_ in zip(conv["phidot"], conv["phidot"][1:]))
    e.checks.append(check("the truncated series' error decreases as N grows", monotone))
    e.checks.append(check("convergence rates ~ N^-2 (phi) and N^-1 (phidot), within 0.25",
                          abs(conv["rate_phi"] - 2) < 0.25 and abs(conv["rate_phidot"] - 1) < 0.25,
                          f"{conv['rate_phi']:.3f}, {conv['rate_phidot']:.3f}"))
    for label, extra in numbers["convergence_random"]:
        e.checks.append(check(f"rates at {label}", abs(extra["rate_phi"] - 2) < 0.25 and abs(extra["rate_phidot"] - 1) < 0.25,
                              f"{extra['rate_phi']:.3f}, {extra['rate_phidot']:.3f}"))

    kept, _ = pwm.symmetric_wrench()
    shown = printed.eq18_integrand()
    e = cmp(cat, "eq18", "Mean wrench of the PWM drive: integrand of (f_z, f_x, tau_y)", shown, kept,
            note="Compared as integrands (both sides are (1/T) int_0^T of them). The printed left side reads "
                 "(f_x, f_y, tau_y); its rows are those of (f_z, f_x, tau_y). Derived from Eq 6 with phi_l = phi_r: "
                 "twice the printed forces (both wings), and tau_y = -2 F L phidot^2 sin(phi). The sign of tau_y is "
                 "reconciled by the pitch torque about -y_b (as Eq 15's printed rotation has it); the factors 2 and L "
                 "are not conventions (the printed rows are one wing's, and the torque lacks its lever arm).")
    e.checks.append(check("printed = derived / (2, 2, -2 L): one wing, torque about -y_b per unit L",
                          zero(shown - sp.Matrix([kept[0] / 2, kept[1] / 2, -kept[2] / (2 * s.L)]))))
    e.quadrature = quad["mean_wrench"]

    acc = numbers["fourier_accuracy"]
    e = cat.add(define("pwm_mean_wrench", "Mean wrench (f_z, f_x, tau_y) of the PWM drive, numerically exact",
                       "(1/T) sum over the analytic pieces of Gauss-Legendre(48) of Eq 18's derived integrand",
                       note=("Quadrature: the Gauss-Legendre means against DOP853 integration carrying the same "
                             "integrals, relative to f_z (forces) and L f_z (torque), each integration stopped and "
                             "restarted at the stroke reversals it locates itself (|phidot| has a kink there), the "
                             "ODE integrator's error (rtol 1e-13) being the limit; 48 against 96 Gauss nodes; f_z "
                             "against its closed form (Lyapunov identity); each within 1e-10 (the errors reached are "
                             "machine-dependent: flapsym verify prints them). "
                             "The pieces are cut at the switch and at the zeros of phidot (known in closed form), so "
                             "|phidot| has no kink inside a piece and Gauss-Legendre converges geometrically. The Fourier "
                             "route of Table I cannot reach 1e-10 in practice: it converges algebraically "
                             "(f_z ~ N^-3 by Parseval); at the nominal drive, relative errors of (f_z, f_x, tau_y/L): "
                             + "; ".join(f"N = {N}: {a:.1e}, {b_:.1e}, {c_:.1e}" for N, (a, b_, c_) in acc)
                             + ".")))
    e.quadrature = quad["mean_wrench"]
    e.checks.append(within("f_z by Gauss-Legendre equals its closed form within 1e-10", quad["mean_lift"]))
    e.checks.append(within("48 and 96 Gauss-Legendre nodes agree within 1e-10 (50 points)", quad["gauss_nodes"]))
    e.checks.append(check("Fourier route converges: f_z error falls by >= 50x per 4x harmonics",
                          all(b_[0] <= a[0] / 50 for (_, a), (_, b_) in zip(acc, acc[1:]))))

    cat.add(define("eq19", "Map Pi: (V_0, d, omega_0) -> (f_z - m g, f_x, tau_y) = (w_1, w_2, w_3)",
                   "pwm_map.mean_wrench", note="Definition; evaluated numerically on the exact steady state."))
