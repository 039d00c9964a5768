"""The schenato2003 catalogue: Eqs 1-21, Table I, the quadrant table and the paper's claims, each
printed form against the derivation under the paper's stated conventions."""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from . import (
    averaging, delayed_stall, flight, linearisation, operating_points, periodic_state, printed, pwm, pwm_map, quadrature,
    rigid_body, sampling, thorax, triangle_wave,
)
from . import symbols as s
from ..catalogue import Catalogue, Check, Entry, Quadrature, Table, compare, define, measured_text, simplifies_to_zero

SEED = 2003

CONVENTIONS = [
    "R maps body components to fixed-frame components (v_a = R v_b); angular velocity is the sum of the "
    "right-handed rates of successive rotations, so dR/dt = R hat(omega^b) with hat(w) q = w x q (derived).",
    "Eq 1's drag is -c v per unit mass (c in 1/s) and gravity is -g z_f.",
    "Wing tips as the paper states them: p_l = L (sin phi_l, -cos phi_l, 0), p_r = L (sin phi_r, cos phi_r, 0); "
    "'swapped' names the mirror image (left wing along +y_b) used only to name a reconciling convention.",
    "The chord is along z_b at psi = 0; psi of Eq 4 turns the left wing about +r and the right about -r "
    "(mirror images): the sense for which alpha = arccos(t . v/|v|) is 45 deg with the leading edge leading.",
    "The downstroke is the first rho T of the wingbeat and runs from the top of the stroke to the bottom "
    "(phidot < 0); the upstroke returns in (1 - rho) T.",
    "The thorax is the second-order system with DC gain K_DC, resonance omega_n and quality factor Q: "
    "phi'' + (omega_n/Q) phi' + omega_n^2 phi = K_DC omega_n^2 v (Eq 14's transfer function).",
    "Eq 17's series is one-sided: W_n = (2/T) int w exp(-j n omega_0 t) dt, W_DC = (1/T) int w dt; time runs "
    "from the start of the +V_0 pulse (Eq 16).",
    "Section III's symmetric wings: phi_l = phi_r = phi(t), the thorax output; Eq 18's mean wrench is "
    "(f_z, f_x, tau_y), in the order of Eq 19.",
    "PWM numbers use a blowfly-sized F, L and K_DC V_0 = pi/(4 Q) rad (a 1 rad fundamental at resonance); "
    "see derivation/schenato2003/pwm_map.py.",
]


def check(name: str, passed, detail: str = "", measured: float | None = None) -> Check:
    """A named check; numpy booleans become plain ones (the catalogue is written as JSON). `measured` is a
    round-off-level or integrator figure: printed by verify, never committed."""
    return Check(name, bool(passed), detail, "" if measured is None else measured_text(measured))


def within(name: str, q: Quadrature) -> Check:
    """A check decided by a quadrature-like comparison against its tolerance."""
    return check(name, q.passed, f"relative error within {q.tolerance:.0e}", q.max_rel_error)


def _cmp(cat: Catalogue, id: str, title: str, shown, derived, **kw) -> Entry:
    return cat.add(compare(id, title, shown, derived, sampling.point, seed=SEED, **kw))


def _zero(expr) -> bool:
    """Symbolic proof that expr vanishes; sinc(x) is written sin(x)/x first (x != 0 on the domain)."""
    expr = sp.Matrix(expr) if isinstance(expr, (list, tuple)) else sp.sympify(expr)
    return simplifies_to_zero(expr.replace(sp.sinc, lambda x: sp.sin(x) / x))


def _worst(quads) -> Quadrature:
    quads = list(quads)
    worst = max(quads, key=lambda q: q.max_rel_error)
    return Quadrature(points=min(q.points for q in quads), max_rel_error=worst.max_rel_error)


def _claim(id: str, title: str, holds: bool, *, printed_form=None, derived_form=None, numbers: dict,
           checks: list[Check], note: str, tables: list[Table] | None = None) -> Entry:
    """A claim of the paper decided by computed numbers: agrees when it holds, erratum (with the numbers
    as the counterexample) when it does not. Without explicit forms the numbers stand for them."""
    return Entry(id=id, title=title, verdict="agrees" if holds else "erratum",
                 printed=numbers["printed"] if printed_form is None else printed_form,
                 derived=numbers["derived"] if derived_form is None else derived_form, symbolic_match=None,
                 counterexample=None if holds else {"at": numbers.get("at", {}), "printed": numbers["printed"],
                                                    "derived": numbers["derived"]},
                 checks=checks, note=note, tables=list(tables or []))


# ------------------------------------------------------------------------------------ Section II

def _rigid_body(cat: Catalogue) -> None:
    derived = rigid_body.equations_of_motion()
    shown = printed.eq1_rhs()
    e = _cmp(cat, "eq1", "Rigid-body equations of motion", shown, derived,
             note="Stacked (dp/dt, dv/dt, dR/dt row by row, domega/dt). The printed omega-hat is the negative of "
                  "hat(omega) (q -> omega x q): dR/dt = R hat(omega) is derived from Euler-angle rates, so the "
                  "R rows differ. Reconciled by measuring the angular velocity in the left-handed sense "
                  "(omega -> -omega); the translational rows and Euler's equation agree as printed.")
    w = rigid_body.omega_body()
    e.checks.append(check("dR/dt = R hat(omega^b): R^T dR/dt - hat(omega^b) = 0 for R = rot_z rot_y rot_x",
                          rigid_body.attitude_kinematics_residual() == sp.zeros(3, 3)))
    e.checks.append(check("printed omega-hat(omega) = hat(-omega) (left-handed angular velocity)",
                          _zero(printed.omega_hat(w) - rigid_body.hat(-w))))
    J = rigid_body.inertia()
    euler_ok = _zero(J * (shown[15:18, 0] - derived[15:18, 0]))
    e.checks.append(check("translational rows agree", _zero(shown[0:6, 0] - derived[0:6, 0])))
    e.checks.append(check("Euler's equation rows agree (J (printed - derived) = 0)", euler_ok))

    rate, M = rigid_body.planar_reduction()
    th = s.vartheta
    e = _cmp(cat, "eq15", "Planar reduction: (m p_x'', m (p_z'' + g), J_y vartheta'') = M (f_x, f_z, tau_y)",
             printed.eq15(), M,
             note="Derived from Eq 1 with R = rot_y(vartheta) (right-handed about y_b), f_y = 0 and Eq 15's omission "
                  "of the drag c v; the torque printed tau_z^b is read as the pitch torque tau_y. The printed "
                  "rotation is rot_y(-vartheta): reconciled by measuring vartheta and the pitch torque about "
                  "x_b x z_b = -y_b (counter-clockwise in the x-z plane), which is also the left-handed sense "
                  "of Eq 1's omega-hat; it contradicts tau = p x f of Eq 3.")
    e.checks.append(check("body rate is dvartheta/dt about y_b (omega^b = vee(R^T dR/dt))",
                          sp.simplify(rate - sp.Symbol("varthetadot", real=True)) == 0))
    e.checks.append(check("printed M(vartheta) = derived M(-vartheta): vartheta and tau_y about -y_b",
                          _zero(printed.eq15() - M.subs(th, -th))))
    _, cancelled = pwm.symmetric_wrench()
    e.checks.append(check("symmetric wings: f_y, tau_x, tau_z of Eq 6 cancel (the planar restriction holds)",
                          cancelled == sp.zeros(3, 1)))


def _delayed_stall(cat: Catalogue) -> None:
    e = cat.add(define("eq2", "Delayed-stall force magnitude |f| = rho_a C sin(alpha) A_w |v|^2 / 2",
                       delayed_stall.force_magnitude(), printed=printed.eq2_magnitude(),
                       note="Adopted as stated (quasi-steady delayed stall, C_D = C sin(alpha)); |v| = L |phidot| of "
                            "the centre of pressure."))
    for wing in s.WINGS:
        for sgn, stroke in ((-1, "downstroke"), (1, "upstroke")):
            geo = delayed_stall.stroke_geometry(wing, sgn)
            n_hat, t_hat, r, v_hat = geo["normal"], geo["chord"], geo["r"], geo["v_hat"]
            e.checks.append(check(f"{wing} wing {stroke}: alpha = arccos(t . v/|v|) = pi/4 from psi of Eq 4",
                                  geo["alpha"] == sp.pi / 4))
            normal = _zero(sp.Matrix([n_hat.dot(t_hat), n_hat.dot(r)])) and sp.simplify(n_hat.dot(v_hat) + sp.sin(sp.pi / 4)) == 0
            e.checks.append(check(f"{wing} wing {stroke}: force normal to the wing, against the velocity", normal))
    e.checks.append(check("lift is upward: f_z = F phidot^2 > 0 on both wings",
                          all(sp.simplify(delayed_stall.wing_force(w)[2] - s.F * s.phidot**2) == 0 for w in s.WINGS)))
    cat.add(define("tip_positions", "Centres of pressure p_l, p_r in the body frame (text before Eq 5)",
                   sp.Matrix.hstack(*[delayed_stall.tip_position(w, angle=s.wing_state(w)[0]) for w in s.WINGS]),
                   note="As stated: p_l = L (sin phi_l, -cos phi_l, 0), p_r = L (sin phi_r, cos phi_r, 0); the wing "
                        "bases at the centre of mass and the stroke plane the x_b-y_b plane."))
    cat.add(define("eq3", "Total force and torque: sum of the wings' forces and of p x f",
                   delayed_stall.total_wrench(),
                   note="Definition (the wing bases are at the centre of mass); derived form: Eq 6 below."))
    def both(convention):
        return sp.Matrix.vstack(*[delayed_stall.along(delayed_stall.wing_force(w, convention), *s.wing_state(w))
                                  for w in s.WINGS])

    pl = sp.Matrix.vstack(printed.eq5("l"), printed.eq5("r"))
    dl = both("stated")
    e = _cmp(cat, "eq5", "Delayed-stall force of each wing in the body frame (left, then right)", pl, dl,
             note="Derived: f = |f| n with n the wing normal against v = dp/dt. With the stated tip positions the "
                  "y components have the opposite sign (v_y of the left wing is L phidot sin(phi)). Reconciled "
                  "by the swapped tip positions p_l = L (sin, cos, 0), p_r = L (sin, -cos, 0), i.e. y_b pointing "
                  "the other way.")
    sw = both("swapped")
    e.checks.append(check("printed equals the derivation with the swapped tip positions", _zero(pl - sw)))
    e.checks.append(check("x and z components agree as printed", _zero(sp.Matrix([pl[0] - dl[0], pl[2] - dl[2],
                                                                                 pl[3] - dl[3], pl[5] - dl[5]]))))
    _cmp(cat, "eq5_F", "The constant F = rho_a C A_w L^2 / 4", printed.eq5_constant(), delayed_stall.lumped_constant(),
         note="Derived as the force per phidot^2 along z_b at alpha = 45 deg: (1/2) sin(pi/4) cos(pi/4) = 1/4.")

    shown, derived = printed.eq6(), delayed_stall.total_wrench()
    swapped = delayed_stall.total_wrench("swapped")
    e = _cmp(cat, "eq6", "Total instantaneous wrench of both wings", shown, derived, readable=False,
             note="Best reading of a garbled extraction: tau_z reads '|phidot_l| |phidot_l| - |phidot_r| |phidot_r|', "
                  "read as phidot_l |phidot_l| - phidot_r |phidot_r|. Component by component below.")
    ql, qr = s.phidot_l * sp.Abs(s.phidot_l), s.phidot_r * sp.Abs(s.phidot_r)
    fixed = {  # the printed component with the right wing's angle where the extraction shows the left's
        "f_x": s.F * (-ql * sp.cos(s.phi_l) - qr * sp.cos(s.phi_r)),
        "f_y": s.F * (ql * sp.sin(s.phi_l) - qr * sp.sin(s.phi_r)),
    }
    notes = {
        "f_x": "The right wing's term reads cos(phi_l); with cos(phi_r) it agrees (under either tip convention).",
        "f_y": "The right wing's term reads sin(phi_l); with sin(phi_r) it equals the derivation with the swapped tip "
               "positions (under the stated ones the sign is opposite).",
        "f_z": "",
        "tau_x": "Opposite sign under the stated tip positions; reconciled by the swapped ones.",
        "tau_y": "",
        "tau_z": "Garbled (best reading phidot_l |phidot_l| - phidot_r |phidot_r|); opposite sign under the stated tip "
                 "positions, reconciled by the swapped ones.",
    }
    for i, name in enumerate(s.WRENCH_NAMES):
        e = _cmp(cat, f"eq6_{name}", f"Eq 6, component {name}", shown[i], derived[i], readable=name != "tau_z",
                 note=notes[name])
        if name == "f_x":
            e.checks.append(check("with cos(phi_r) in the right wing's term it agrees", _zero(fixed[name] - derived[i])))
        if name == "f_y":
            e.checks.append(check("with sin(phi_r) it equals the swapped-tip derivation", _zero(fixed[name] - swapped[i])))
        if name in ("tau_x", "tau_z"):
            e.checks.append(check("printed equals the swapped-tip derivation", _zero(shown[i] - swapped[i])))


def _kinematics(cat: Catalogue) -> None:
    hs = triangle_wave.half_strokes()
    derived = sp.Matrix([hs["down"]["phi"], hs["up"]["phi"]])
    e = _cmp(cat, "eq4", "Triangle-wave stroke angle (downstroke line, upstroke line)", printed.eq4(), derived,
             readable=False,
             note="Derived from constant rates, the downstroke lasting rho T from gamma A_0 + A_0 (1 + kappa) to "
                  "gamma A_0 - A_0 (1 + kappa), and the return in (1 - rho) T. The extraction adds a stray case "
                  "'0, 0 <= t <= T' to phi (the theta = 0 line run into it); the best reading drops it.")
    top, bottom = triangle_wave.extremes()
    e.checks.append(check("phi(0) = phi(T) = top, phi(rho T) = bottom (continuous, periodic)", _zero(sp.Matrix([
        hs["down"]["phi"].subs(s.t, 0) - top, hs["down"]["phi"].subs(s.t, s.rho * s.T) - bottom,
        hs["up"]["phi"].subs(s.t, s.rho * s.T) - bottom, hs["up"]["phi"].subs(s.t, s.T) - top]))))
    e.checks.append(check("downstroke rate < 0, upstroke rate > 0 (for kappa > -1, 0 < rho < 1)",
                          triangle_wave.rate_signs() == {"down": -1, "up": 1}))
    cat.add(define("eq4_rotation", "Rotation and deviation angles psi(t) = 45 deg sign(rho T - t), theta = 0",
                   sp.Matrix([triangle_wave.rotation_angle(), 0]),
                   note="Definitions; psi fixes the chord's pitch on each half-stroke (see eq2's checks)."))


def _averages(cat: Catalogue, quad: dict) -> None:
    G = sp.Function("G")
    cat.add(define("eq7", "Time-varying system with T-periodic input u(v, t) (Theorem 1)",
                   delayed_stall.total_wrench(),
                   note="Theorem 1's statement is adopted as stated (the paper omits its proof); here u = (phi_l, phi_r) "
                        "enters through the wrench of Eq 6."))
    e = cat.add(define("eq8", "Averaged system f_bar = (1/T) int_0^T f dt",
                       sp.Integral(G(s.t), (s.t, 0, s.T)) / s.T,
                       note="Quadrature: each wing's six averaged components (Eqs 9-10 derived) against the time "
                            "integral of Eq 6 along Eq 4."))
    e.quadrature = _worst(quad["averages"].values())
    avg = averaging.average_wrench()
    swapped = averaging.average_wrench("swapped")
    sinc_true = lambda wing: sp.sinc(s.A_0 * (1 + s.wing_inputs(wing)[1]))  # noqa: E731
    forces = [quad["averages"][(w, i)] for w in s.WINGS for i in range(3)]
    torques = [quad["averages"][(w, i)] for w in s.WINGS for i in range(3, 6)]

    e = _cmp(cat, "eq9", "Averaged force (f_x, f_y)", printed.eq9(), sp.Matrix(avg[0:2]), readable=False,
             note="Best reading of a garbled extraction (four lines, no third row): f_x from lines 1 and 3, f_y from "
                  "lines 2 and 4; the f_z row is lost (eq9_fz). Against the derivation: each sinc(A_0/4) is "
                  "sinc(A_0 (1 + kappa)) of that wing, and f_y's sign is that of the swapped tip positions.")
    e.quadrature = _worst(forces)
    fx_fixed, fy_fixed = printed.eq9(sinc_true)
    e.checks.append(check("with sinc(A_0 (1 + kappa)), the f_x reading equals the derived f_x", _zero(fx_fixed - avg[0])))
    e.checks.append(check("with sinc(A_0 (1 + kappa)), the f_y reading equals the swapped-tip f_y",
                          _zero(fy_fixed - swapped[1])))
    e = cat.add(define("eq9_fz", "Averaged force f_z (row lost in the extraction)", avg[2],
                       note="Derived; at symmetric hover it is 32 F A_0^2 / T^2 = f_0 of Eq 12."))
    e.checks.append(check("f_z at hover equals Eq 12's f_0", _zero(avg[2].subs(s.HOVER) - linearisation.F0)))
    e.quadrature = _worst(forces)

    e = _cmp(cat, "eq10", "Averaged torque (tau_x, tau_y)", printed.eq10(), sp.Matrix(avg[3:5]), readable=False,
             note="Best reading as for Eq 9; tau_z is lost (eq10_tz). Against the derivation: sinc(A_0/4) is "
                  "sinc(A_0 (1 + kappa)); the prefactor is 4 F L A_0^2 / T^2, not 4 F L A_0^3 / T^2; tau_x is the "
                  "difference of the wings' terms (a roll torque), the reading their sum; tau_y is half the reading. "
                  "No sign convention reconciles the magnitudes.")
    e.quadrature = _worst(torques)
    tx_fixed, ty_fixed = printed.eq10(sinc_true)
    e.checks.append(check("with sinc(A_0 (1 + kappa)), the tau_y reading is twice the derived tau_y",
                          _zero(ty_fixed - 2 * avg[4])))
    e = cat.add(define("eq10_tz", "Averaged torque tau_z (row lost in the extraction)", avg[5],
                       note="Derived: the yaw torque from the difference of the wings' downstroke fractions."))
    e.quadrature = _worst(torques)
    e = cat.add(define("jacobian", "Averaged-wrench Jacobian d(f, tau)/d nu at any admissible nu",
                       linearisation.jacobian(),
                       note="Quadrature by Leibniz's rule: the switch rho T moves with rho and phidot jumps there, so "
                            "(g_down - g_up)(rho T) joins the integral of the differentiated wrench."))
    e.quadrature = quad["jacobian"]


def _linearisation(cat: Catalogue, quad: dict) -> None:
    B = linearisation.input_map()
    Bp = printed.eq11().jacobian(sp.Matrix(s.INPUTS))
    e = _cmp(cat, "eq11", "Input map B: w = B (nu - nu_hover)", Bp, B,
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
    e = _cmp(cat, "eq12", "Linearised wrench about symmetric hover", printed.eq12(), linearisation.first_order_wrench(),
             note="Derived: hover wrench plus hover Jacobian times (nu - nu_hover); differs from Eq 12 with Eq 11's w "
                  "as B does. Eq 12 holds with the derived B: f - f_0 z = f_0 (w_1, 0, w_2), tau = tau_0 (w_3, w_4, w_5).")
    hover = linearisation.hover_wrench()
    e.checks.append(check("f_0 = 32 F A_0^2 / T^2 is the derived hover lift", _zero(hover[2] - f0p)))
    e.checks.append(check("hover wrench has no other component", _zero(sp.Matrix([hover[i] for i in (0, 1, 3, 4, 5)]))))
    lin = linearisation.first_order_wrench()
    w = B * sp.Matrix([v - s.HOVER[v] for v in s.INPUTS])
    eq12_derived = sp.Matrix([f0p * w[0], 0, f0p + f0p * w[1], t0p * w[2], t0p * w[3], t0p * w[4]])
    e.checks.append(check("Eq 12's shape holds with the derived B", _zero(lin - eq12_derived)))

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


# ----------------------------------------------------------------------------------- Section III

def _thorax(cat: Catalogue, quad: dict) -> None:
    A, b = thorax.state_space()
    Ap, bp = printed.eq13()
    e = _cmp(cat, "eq13", "Thorax in the time domain: d/dt (phi, phidot) = A (phi, phidot) + b v",
             sp.Matrix.hstack(Ap, bp), sp.Matrix.hstack(A, b), readable=False,
             note="Best reading: the extracted left side is (phidot, phi), read as (phidot, phi''). A agrees; the "
                  "input column does not (eq13_input).")
    e = _cmp(cat, "eq13_input", "Thorax input column b", bp, b,
             note="Printed (0, K_DC): the static deflection would then be K_DC v / omega_n^2, not the DC gain K_DC "
                  "the text, Eq 14 and Table I's DC row use. Reconciled if Eq 13's K_DC stands for "
                  "K_DC omega_n^2 (a scale, not a sign, convention).")
    Fs = thorax.transfer_functions()
    e = _cmp(cat, "eq14", "Transfer functions (Phi/V, Phidot/V) = (F(s), s F(s))", printed.eq14(), Fs,
             note="Derived as (s I - A)^-1 b, the Laplace transform at zero initial state.")
    ch = thorax.characteristics()
    e.checks.append(check("DC gain F(0) = K_DC", ch["dc_gain"] == s.K_DC))
    e.checks.append(check("|F(j omega_n)| = K_DC Q (the quality factor's meaning)", sp.simplify(ch["resonant_gain"] - s.K_DC * s.Q) == 0))
    e.checks.append(check("|Fdot(j omega)| peaks at omega = omega_n exactly", ch["velocity_peak"] == [s.omega_n]))

    e = _cmp(cat, "eq20", "Transient dynamics matrix", printed.eq20(), thorax.free_response_matrix(),
             note="By superposition the difference of two solutions obeys the unforced system.")
    lam = thorax.eigenvalues()
    e = _cmp(cat, "eq21", "Eigenvalues of the transient", printed.eq21(), sp.Matrix(lam),
             note="Roots of det(lambda I - A).")
    re, im = thorax.underdamped_eigenvalues()
    ap_re, ap_im = printed.eq21_approximation()
    im_err = float(abs(im - ap_im).subs({s.Q: 3, s.omega_n: 1}))
    e.checks.append(check("real part -omega_n/(2Q) exact", sp.simplify(re - ap_re) == 0))
    e.checks.append(check("imaginary part ~ omega_n at Q = 3: relative error below 2 %", im_err < 0.02,
                          f"|omega_n sqrt(4Q^2 - 1)/(2Q) - omega_n| / omega_n = {im_err:.4f} at Q = 3"))

    tau = thorax.time_constant()
    Tn = 2 * sp.pi / s.omega_n
    ratio = float((tau / Tn).subs(s.Q, 3))
    f_limit = 150.0 * math.pi / 3.0
    tau_num = float(tau.subs({s.Q: 3, s.omega_n: 2 * math.pi * 150}))
    periods = {f: 1.0 / f for f in (140.0, 150.0, 165.0)}
    holds = ratio < 1
    e = _claim("time_constant", "Time constant 2Q/omega_n = T Q / pi < T since Q = 3 < pi", holds,
               printed_form=printed.time_constant(), derived_form=tau,
               numbers={"printed": "2Q/omega_n < T", "derived": f"tau/T = {ratio:.4f}"},
               checks=[check("tau = 2Q/omega_n = (2 pi/omega_n) Q/pi (symbolic)",
                             _zero(tau - printed.time_constant()) and _zero(tau - Tn * s.Q / sp.pi)),
                       check("tau < T at the resonant period, Q = 3", holds, f"tau = {tau_num * 1e3:.4f} ms, "
                             f"T = {1e3 / 150:.4f} ms, tau/T = Q/pi = {ratio:.4f}")],
               note=(f"Holds at the resonant period. Against the drive period 2 pi/omega_0 it holds only below "
                     f"150 pi/3 = {f_limit:.2f} Hz: " + ", ".join(
                         f"{f:.0f} Hz: tau/T = {tau_num / T:.3f}" for f, T in periods.items())
                     + " (Fig. 6 uses 165 Hz). One period shrinks a transient by exp(-pi/Q) = "
                     f"{math.exp(-math.pi / 3):.3f}."))
    cat.add(e)


def _pwm(cat: Catalogue, quad: dict, pwm_numbers: dict) -> None:
    cat.add(define("eq16", "PWM drive v(t) = V_0 sign(d T - t), T = 2 pi / omega_0", pwm.square_wave(),
                   printed=printed.eq16(), note="Definition.")).quadrature = quad["square_wave"]
    cat.add(define("eq17", "Steady-state Fourier series w = W_DC + sum |W_n| cos(n omega_0 t + Theta(W_n))",
                   sp.Symbol("W_DC") + sp.Sum(sp.Abs(sp.Symbol("W_n")) * sp.cos(s.n * s.omega_0 * s.t + sp.arg(sp.Symbol("W_n"))),
                                              (s.n, 1, sp.oo)),
                   note="Definition; one-sided, so W_n = (2/T) int w exp(-j n omega_0 t) dt."))
    tab, tab_p = pwm.table1(), printed.table1()
    tab_closed = tab.subs(pwm.square_wave_coefficients()[1], pwm.square_wave_coefficient_closed())
    e = _cmp(cat, "table1", "Table I: Fourier coefficients of v, phi, phidot (rows DC, n-th)", tab_p, tab_closed,
             note="Derived: V_n = 4 V_0 sin(pi n d) exp(-j pi n d)/(pi n) in Eq 17's one-sided convention, Phi_n = "
                  "V_n F(j n omega_0), Phidot_n = V_n Fdot(j n omega_0) (steady state of X exp(j w t)). The DC row "
                  "agrees; the printed n-th row 2 sin(pi d n)/(pi n) is the two-sided coefficient c_n of a unit "
                  "square wave with time measured from the centre of the +V_0 pulse: reconciled by those three "
                  "conventions (two-sided series, centred time origin, V_0 = 1).")
    e.quadrature = quad["table1"]
    cn = pwm.centred_two_sided_coefficient()
    e.checks.append(check("printed V_n = c_n (two-sided, centred, V_0 = 1)",
                          _zero((tab_p[1, 0] - cn.subs(s.V_0, 1)).rewrite(sp.exp))))
    e.checks.append(check("phi and phidot columns are V_n times F and Fdot in both forms",
                          _zero(tab_p[1, 1] / tab_p[1, 0] - tab[1, 1] / tab[1, 0])
                          and _zero(tab_p[1, 2] / tab_p[1, 0] - tab[1, 2] / tab[1, 0])))
    e.checks.append(check("DC row agrees", _zero(tab_p[0, :] - tab[0, :])))

    conv = pwm_numbers["convergence"]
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
    for label, extra in pwm_numbers["convergence_random"]:
        e.checks.append(check(f"rates at {label}", abs(extra["rate_phi"] - 2) < 0.25 and abs(extra["rate_phidot"] - 1) < 0.25,
                              f"{extra['rate_phi']:.3f}, {extra['rate_phidot']:.3f}"))

    kept, _ = pwm.symmetric_wrench()
    shown = printed.eq18_integrand()
    e = _cmp(cat, "eq18", "Mean wrench of the PWM drive: integrand of (f_z, f_x, tau_y)", shown, kept,
             note="Compared as integrands (both sides are (1/T) int_0^T of them). The printed left side reads "
                  "(f_x, f_y, tau_y); its rows are those of (f_z, f_x, tau_y). Derived from Eq 6 with phi_l = phi_r: "
                  "twice the printed forces (both wings), and tau_y = -2 F L phidot^2 sin(phi). The sign of tau_y is "
                  "reconciled by the pitch torque about -y_b (as Eq 15's printed rotation has it); the factors 2 and L "
                  "are not conventions (the printed rows are one wing's, and the torque lacks its lever arm).")
    e.checks.append(check("printed = derived / (2, 2, -2 L): one wing, torque about -y_b per unit L",
                          _zero(shown - sp.Matrix([kept[0] / 2, kept[1] / 2, -kept[2] / (2 * s.L)]))))
    e.quadrature = quad["mean_wrench"]

    acc = pwm_numbers["fourier_accuracy"]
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


def _pwm_claims(cat: Catalogue, n: dict) -> None:
    # phase-plane area
    area, fz_area, ty_area = n["area"]
    cat.add(_claim(
        "phase_plane_area", "tau_y is the area of the (phi, phidot) loop divided by T",
        abs(abs(ty_area) - area) <= 1e-6 * area,
        numbers={"at": {"frequency_hz": 150.0, "duty": 0.5},
                 "printed": f"T tau_y/(2 F L) = area = {area:.6g}",
                 "derived": f"area = {area:.6g} = T f_z/(2F) = {fz_area:.6g}; |T tau_y/(2 F L)| "
                            + ("below" if abs(ty_area) < 1e-9 * area else "not below") + " 1e-9 of the area"},
        checks=[check("the shoelace area equals int phidot^2 dt = T f_z/(2F) (relative 1e-6)",
                      abs(area - fz_area) <= 1e-6 * fz_area, f"{area:.6g} vs {fz_area:.6g}",
                      abs(area - fz_area) / fz_area)],
        note="Since dphi = phidot dt, the loop's area int phidot dphi is int phidot^2 dt: the area over T gives f_z "
             "(times 2F), not tau_y, which vanishes at d = 0.5 while the area does not."))

    # quadrant table
    probes = n["quadrants"]
    zero_fx, zero_ty = n["sign_change"]
    rows, ok_all = [], True
    for radius, table in probes.items():
        for key, (sfx, sty, w) in table.items():
            pr = printed.QUADRANTS[key]
            ok_all &= (sfx, sty) == pr
            rows.append(f"(+-{radius[0]:g} Hz, +-{radius[1]:g}) {key}: derived ({sfx:+d}, {sty:+d}), printed ({pr[0]:+d}, {pr[1]:+d})")
    slopes = n["slopes"]
    cat.add(_claim(
        "quadrant_table", "Signs of f_x and tau_y in the four quadrants around (150 Hz, 0.5)", ok_all,
        printed_form=str({f"omega_0 {a} 2 pi 150, d {b} 0.5": v for (a, b), v in printed.QUADRANTS.items()}),
        derived_form="; ".join(rows),
        numbers={"at": {"radii": [list(r) for r in probes]}, "printed": "f_x changes sign across 150 Hz, tau_y does not",
                 "derived": f"d(f_x)/dd at d = 0.5 changes sign at {zero_fx:.3f} Hz and d(tau_y)/dd at "
                            f"{zero_ty:.3f} Hz, not at 150 Hz"},
        checks=[check("f_x and tau_y vanish at d = 0.5 for every frequency (half-wave symmetry)",
                      all(abs(v) <= 1e-9 for v in n["symmetric_values"]),
                      "max |f_x|/f_z, |tau_y|/(L f_z) at d = 0.5, 140-165 Hz, within 1e-9",
                      max(abs(v) for v in n['symmetric_values'])),
                check("the sign-change frequency is bracketed (slopes of opposite sign at 145 and 150 Hz)",
                      slopes[145.0][1] * slopes[150.0][1] < 0 and slopes[145.0][2] * slopes[150.0][2] < 0,
                      f"d(f_x, tau_y)/dd at 145 Hz: {slopes[145.0][1]:.3e}, {slopes[145.0][2]:.3e}; "
                      f"150 Hz: {slopes[150.0][1]:.3e}, {slopes[150.0][2]:.3e}"),
                check("both slopes change sign where the symmetric drive switches at the stroke reversals "
                      "(phidot = 0 at the switch), within 1e-4 Hz",
                      abs(zero_fx - n["reversal_at_switch"]) < 1e-4 and abs(zero_ty - n["reversal_at_switch"]) < 1e-4,
                      f"{zero_fx:.2f}, {zero_ty:.2f} and {n['reversal_at_switch']:.2f} Hz",
                      max(abs(zero_fx - n["reversal_at_switch"]), abs(zero_ty - n["reversal_at_switch"]))),
                check("above 150 Hz the slopes keep the signs (f_x +, tau_y -) at 151, 155, 165 and 200 Hz",
                      all(slopes[f][1] > 0 > slopes[f][2] for f in (151.0, 155.0, 165.0, 200.0)),
                      "; ".join(f"{f:.0f} Hz: {slopes[f][1]:.2e}, {slopes[f][2]:.2e}" for f in (151.0, 155.0, 165.0, 200.0))),
                check("the sign change does not depend on the stroke amplitude (0.2 rad against 1 rad, 1e-4 Hz)",
                      abs(n["sign_change_small_stroke"] - zero_fx) < 1e-4,
                      f"{n['sign_change_small_stroke']:.2f} Hz", abs(n["sign_change_small_stroke"] - zero_fx))],
        note="Derived on the exact steady state. At d = 0.5 the drive has half-wave symmetry, so f_x = tau_y = 0 at "
             "every frequency; near it (f_x, tau_y) ~ (d - 0.5) s(omega_0). Both components of s change sign at "
             f"{zero_fx:.2f} Hz, the frequency at which the switches fall exactly on the stroke reversals (phidot = 0 "
             f"there; at 150 Hz phidot = {n['rate_at_switch_150']:.1f} rad/s at the switch), whatever the stroke "
             "amplitude. From 147.9 Hz up to at least 200 Hz the signs follow d alone (f_x with d - 0.5, tau_y "
             "against it), so across the printed table's frequency line nothing changes. No sign "
             "convention (which flips a whole column) moves a sign change to another frequency. The table also "
             "implies (f_x, tau_y) can take all four sign pairs near the nominal drive; to first order they move "
             "along one line (see pi_local_invertibility)."))

    # f_z maximum
    mx = n["lift_max"]
    rel = 1 - mx["lift_at_nominal"] / mx["lift_at_max"]
    holds = mx["d2_duty"] < 0 and mx["d2_freq"] < 0 and abs(mx["f_star_hz"] - 150.0) < 0.05
    cat.add(_claim(
        "fz_maximum", "f_z is at a maximum at the nominal (150 Hz, 0.5), Q = 3", holds,
        numbers={"printed": "maximum at (150 Hz, 0.5)", "derived": f"maximum at ({mx['f_star_hz']:.3f} Hz, 0.5)"},
        checks=[check("d f_z/dd = 0 at d = 0.5 (f_z is even in d - 0.5)",
                      abs(mx["slope_duty"]) <= 1e-9 * mx["lift_at_nominal"],
                      "|d f_z/dd| within 1e-9 of f_z", abs(mx['slope_duty'] / mx['lift_at_nominal'])),
                check("d^2 f_z/dd^2 < 0 and d^2 f_z/df^2 < 0 at the nominal point", mx["d2_duty"] < 0 and mx["d2_freq"] < 0,
                      f"{mx['d2_duty']:.2e} N, {mx['d2_freq']:.2e} N/Hz^2"),
                check("the maximum over frequency (d = 0.5) is within 0.05 Hz of 150 Hz",
                      abs(mx["f_star_hz"] - 150.0) < 0.05, f"{mx['f_star_hz']:.2f} Hz",
                      mx["f_star_hz"] - 150.0)],
        note=(f"Holds to plotting accuracy: the exact maximum over frequency is at {mx['f_star_hz']:.3f} Hz, where f_z is "
              f"larger than at 150 Hz by {rel:.1e} (relative); the harmonics n >= 3, which peak at 150/n Hz, pull it "
              f"below the fundamental's peak at omega_n. f_z = {mx['lift_at_nominal'] * 1e3:.4f} mN at the nominal "
              "drive with the nominal F and K_DC V_0.")))

    # Pi local invertibility
    J, S = n["pi_jacobian"]
    sv = np.linalg.svd(S, compute_uv=False)
    rank = int(np.sum(sv > 1e-8 * sv[0]))
    cat.add(_claim(
        "pi_local_invertibility", "Pi is locally invertible at the nominal drive (Eq 19)", rank == 3,
        # the symmetry's zeros come out at round-off level, which differs between machines: shown as 0
        derived_form=str(np.array2string(np.where(np.abs(S) < 1e-9 * np.abs(S).max(), 0.0, S), precision=4)),
        numbers={"at": {"V_0": pwm_map.NOMINAL["V_0"], "duty": 0.5, "frequency_hz": 150.0},
                 "printed": "rank 3 (locally invertible)",
                 "derived": f"rank {rank}: singular values of the scaled Jacobian "
                            + ", ".join(f"{v:.3e}" if v > 1e-9 * sv[0] else "below 1e-9 of the largest"
                                        for v in sv)},
        checks=[check("the zero pattern of the half-wave symmetry: f_x, tau_y do not move with V_0 or omega_0, f_z "
                      "not with d", max(abs(S[1, 0]), abs(S[2, 0]), abs(S[1, 2]), abs(S[2, 2]), abs(S[0, 1])) < 1e-8,
                      "each within 1e-8", max(abs(S[1, 0]), abs(S[2, 0]), abs(S[1, 2]), abs(S[2, 2]), abs(S[0, 1]))),
                check("d f_z/d V_0 = 2 f_z/V_0 (f_z is quadratic in V_0)", abs(S[0, 0] - 2) < 1e-6, "within 1e-6",
                      S[0, 0] - 2)],
        note="Jacobian d(f_z, f_x, tau_y)/d(V_0, d, omega_0) by Richardson central differences, columns scaled by "
             "(V_0, 1, omega_0) and rows by (f_z, f_z, L f_z). At d = 0.5 the symmetric drive makes f_x = tau_y = 0 "
             "for every V_0 and omega_0 and f_z even in d - 0.5, so the V_0 and omega_0 columns are both along f_z: "
             "rank 2, and the inverse function theorem does not apply. To first order (f_x, tau_y) moves along the "
             "single direction of d(f_x, tau_y)/dd; other directions need the frequency to move by a few Hz."))

    _operating_points(cat, n)

    # settling (Fig. 6), at every step among the paper's duties at each of its frequencies
    steps = n["settling"]
    counts = {key: (r[1][1], r[2][1]) for key, r in steps.items()}
    worst = max(c or 99 for pair in counts.values() for c in pair)
    holds_at = [key for key, pair in counts.items() if all(c is not None and c <= 1 for c in pair)]
    last = max(r[comp][0][-1] for r in steps.values() for comp in (1, 2))
    spare = all(c is not None and c <= operating_points.SETTLING_CYCLES - 3 for pair in counts.values() for c in pair)
    res_150 = steps[(150.0, 0.5, 0.6)][1][0]
    ratio, expected = res_150[3] / res_150[2], math.exp(-math.pi / 3)

    def settled(c):
        return "never" if c is None else str(c)

    rows = [[f"{f:.0f}", f"{d0:g} -> {d1:g}", ", ".join(f"{x:.2f}" for x in r[1][0][:3]), settled(r[1][1]),
             ", ".join(f"{x:.2f}" for x in r[2][0][:3]), settled(r[2][1]),
             "yes" if (f, d0, d1) in holds_at else "no"] for (f, d0, d1), r in steps.items()]
    cat.add(_claim(
        "settling_within_a_cycle", "Mean forces and torque settle within a cycle (Fig. 6)", worst <= 1,
        numbers={"printed": "steady after 1 cycle",
                 "derived": "wingbeat from which (f_x, tau_y) stay within 5 %: " + "; ".join(
                     f"{f:.0f} Hz: " + ", ".join(f"d {d0:g} -> {d1:g} ({settled(a)}, {settled(b)})"
                                                 for (f_, d0, d1), (a, b) in counts.items() if f_ == f)
                     for f in operating_points.FREQUENCIES_HZ)},
        checks=[check("the transient decays by exp(-pi/Q) per cycle (cycle 3 to 4 residual ratio of f_x at 150 Hz, "
                      "d 0.5 -> 0.6, within 20 % of it)", abs(ratio / expected - 1) < 0.2,
                      f"ratio {ratio:.3f}, exp(-pi/Q) = {expected:.3f}"),
                check(f"every step settles within the {operating_points.SETTLING_CYCLES} wingbeats computed, with at "
                      "least 3 later ones inside the band", spare),
                check("the last wingbeat's mean is within 1e-3 of the step from the new steady mean (the transient "
                      "propagated exactly reaches the periodic state of pwm_map.mean_wrench)", last <= 1e-3,
                      "largest residual over every step and component, within 1e-3", last)],
        note="Each wingbeat's mean wrench after the duty cycle switches at t = 0 (the old periodic state propagated "
             "exactly under the new drive), residual relative to the size of the step; settled = within 5 % from "
             f"then on (over {operating_points.SETTLING_CYCLES} wingbeats). The paper's operating points: every step "
             "among d = 0.4, 0.5, 0.6 at 140, 150 and 165 Hz. The claim holds at "
             + (", ".join(f"{f:.0f} Hz, d {d0:g} -> {d1:g}" for f, d0, d1 in holds_at) if holds_at else "none of them")
             + f"; the slowest component settles from wingbeat {worst}. The transient's envelope falls by "
             "exp(-pi/Q) = 0.35 per period at Q = 3, so one cycle cannot settle it; f_x even has the wrong sign "
             "during the first wingbeat at 150 Hz.",
        tables=[Table("Wingbeat means after the duty step: residual over the step's size after "
                                       "wingbeats 1-3, and the wingbeat from which the mean stays within 5 %",
                      ["frequency (Hz)", "duty step", "f_x residual 1-3", "f_x settled from",
                      "tau_y residual 1-3", "tau_y settled from", "within one cycle"], rows)]))

    # f_0 against Q
    qs = n["lift_vs_q"]
    slope = qs["slope"]
    cat.add(_claim(
        "lift_quality_factor", "The mean lift is inversely proportional to Q^2 (Section III B)", abs(slope + 2) < 0.2,
        numbers={"printed": "f_z ~ Q^-2", "derived": f"f_z ~ Q^{slope:.3f} at Q = 3 (fixed K_DC V_0, 150 Hz, d = 0.5); "
                                                      + ", ".join(f"Q = {q:g}: {v * 1e3:.4f} mN" for q, v in qs["values"])},
        checks=[check("the fundamental dominates: the local exponent is within 0.05 of +2 (|Fdot(j omega_n)|^2 ~ Q^2)",
                      abs(slope - 2) < 0.05, f"{slope:.4f}")],
        note="At resonance |Fdot(j omega_n)| = K_DC Q omega_n, so the fundamental's contribution to the mean of "
             "phidot^2 grows as Q^2: the lift grows with Q, as the paper's own sentence ('a high Q system would be "
             "capable of generating higher forces') says. Only the drive needed for a given lift falls as 1/Q."))


def _sign_text(pair) -> str:
    return "(" + ", ".join("0" if v == 0 else f"{v:+d}" for v in pair) + ")"


def _ratio_text(v: float) -> str:
    # zeros of the half-wave symmetry come out at round-off level, which differs between machines
    return "0" if abs(v) <= operating_points.ZERO else f"{v:.4g}"


def _quadrant_text(key, reference: str = "150") -> str:
    return f"omega_0 {key[0]} 2 pi {reference}, d {key[1]} 0.5"


def _operating_points(cat: Catalogue, n: dict) -> None:
    """The quadrant table at the paper's own operating points (3x3 grid), under candidate conventions."""
    op, table = operating_points, printed.QUADRANTS
    g, switch = n["operating_grid"], n["reversal_at_switch"]
    readings = [op.read(c, g, table) for c in op.conventions(switch)]
    stated = readings[0]  # as stated, quadrants measured from 150 Hz (the catalogue's conventions)
    unreproduced = [k for k in table if not any(r.reproduces(k, table) for r in readings)]
    holds = len(stated.reproduced(table)) == len(table)

    grid_rows = []
    for (f, d), w in g.items():
        key = op.quadrant(f, d, pwm_map.NOMINAL_HZ)
        fx, ty = op.normalised(w)
        where = ("on the line d = 0.5" if d == pwm_map.NOMINAL_DUTY else "on the line 150 Hz") if key is None \
            else _quadrant_text(key)
        grid_rows.append([f"{f:.0f}", f"{d:g}", where, f"{w[0] * 1e3:.4g}", _ratio_text(fx), _ratio_text(ty),
                          _sign_text(op.signs(w)), "no entry" if key is None else _sign_text(table[key])])

    def cell(reading, key):
        pts = reading.points[key]
        if not pts:
            return "no point"
        return ("yes: " if reading.reproduces(key, table) else "no: ") + ", ".join(
            f"{f:.0f} Hz, {d:g} {_sign_text(sg)}" for (f, d), sg in pts)

    conv_rows = [[r.convention.sign_name, r.convention.reference_name] + [cell(r, k) for k in table]
                 + [f"{len(r.reproduced(table))} of {len(table)}"] for r in readings]
    square = [[f"{f:.0f} Hz"] + [_sign_text(op.signs(g[(f, d)])) + "; printed " + (
        "no entry" if op.quadrant(f, d, pwm_map.NOMINAL_HZ) is None
        else _sign_text(table[op.quadrant(f, d, pwm_map.NOMINAL_HZ)])) for d in op.DUTIES] for f in op.FREQUENCIES_HZ]
    full: dict = {}  # sign convention -> the frequencies from which it reproduces the whole table
    for r in readings:
        if len(r.reproduced(table)) == len(table):
            full.setdefault(r.convention.sign_name, []).append(r.convention.reference_name)
    best = max(len(r.reproduced(table)) for r in readings)
    both_and_mirror = {op.SIGN_CONVENTIONS[3][0], op.SIGN_CONVENTIONS[4][0]}

    # the counterexample: an entry no convention reproduces, else one the stated conventions do not
    bad = unreproduced or [k for k in table if not stated.reproduces(k, table)]
    ce = None
    if bad:
        (f, d), sg = stated.points[bad[0]][0]
        fx, ty = op.normalised(g[(f, d)])
        ce = {"at": {"frequency_hz": f, "duty": d},
              "printed": f"(sign f_x, sign tau_y) = {_sign_text(table[bad[0]])} for {_quadrant_text(bad[0])}",
              "derived": f"{_sign_text(sg)}: f_x/f_z = {_ratio_text(fx)}, tau_y/(L f_z) = {_ratio_text(ty)}"}

    sym = [abs(v) for f in op.FREQUENCIES_HZ for v in op.normalised(g[(f, pwm_map.NOMINAL_DUTY)])]
    mirror = max(float(np.max(np.abs(g[(f, round(1 - d, 12))] * np.array([1, -1, -1]) - g[(f, d)]) / g[(f, d)][0]))
                 for f, d in g)
    clear = min(abs(v) for (f, d), w in g.items() if d != pwm_map.NOMINAL_DUTY for v in op.normalised(w))
    s140, s145 = n["slopes_140"], n["slopes"][145.0]
    second = n["tau_y_second_change"]
    row = {f: [op.signs(g[(f, d)]) for d in op.DUTIES] for f in op.FREQUENCIES_HZ}
    like_165 = row[150.0] == row[165.0]
    differ_140 = [name for i, name in enumerate(("f_x", "tau_y"))
                  if any(a[i] != b[i] for a, b in zip(row[140.0], row[150.0]))]
    probes = sorted({pwm_map.NOMINAL_HZ + sg * r[0] for r in n["quadrants"] for sg in (-1, 1)})

    def below(freqs):
        return [f"{f:g} Hz" for f in freqs if f < switch]

    e = Entry(
        id="operating_quadrants",
        title="Signs of f_x and tau_y at the paper's operating points (140, 150, 165 Hz; d = 0.4, 0.5, 0.6)",
        verdict="agrees" if holds else "erratum",
        printed=str({_quadrant_text(k): v for k, v in table.items()}),
        derived="; ".join(f"{f:.0f} Hz, d = {d:g}: {_sign_text(op.signs(w))}" for (f, d), w in g.items()),
        counterexample=None if holds else ce,
        checks=[
            check("f_x and tau_y vanish at d = 0.5 at 140, 150 and 165 Hz (half-wave symmetry), within 1e-12 of f_z "
                  "and L f_z", max(sym) <= op.ZERO, "", max(sym)),
            check("d -> 1 - d reverses f_x and tau_y and keeps f_z at every operating point (half-wave symmetry: "
                  "the d -> 1 - d convention is the one reversing both outputs), within 1e-10 of f_z",
                  mirror <= 1e-10, "", mirror),
            check("off the line d = 0.5, |f_x|/f_z and |tau_y|/(L f_z) are at least 1e-3: every derived sign is "
                  "decided far above round-off", clear >= 1e-3, f"smallest {clear:.3g}"),
            check("d(tau_y)/dd at d = 0.5 changes sign again between 140 and 145 Hz, so at 140 Hz tau_y has the "
                  f"sign it has above the {switch:.2f} Hz change",
                  s140[2] * s145[2] < 0 < s140[2] * n["slopes"][150.0][2], f"at {second:.2f} Hz")],
        note=("The mean wrench on the exact steady state at each of the paper's operating points (the text after "
              "Fig 6 names them), f_z in mN. The lines d = 0.5 and 150 Hz are the printed table's boundaries: it has "
              "no entry there. On d = 0.5 the derivation gives f_x = tau_y = 0 (half-wave symmetry) at every "
              f"frequency; at 150 Hz the signs {'equal' if like_165 else 'differ from'} those at 165 Hz, and those "
              f"at 140 Hz differ from them in {' and '.join(differ_140) or 'nothing'} (tau_y's duty slope changes "
              f"sign at {switch:.2f} Hz and again at {second:.2f} Hz). Each candidate convention is derived "
              "by transforming the model's outputs (the sense of x_b, of the pitch torque) or its input (d -> 1 - d), "
              f"with the quadrants measured from 150 Hz or from {switch:.2f} Hz (where the symmetric drive switches "
              "at the stroke reversals and the duty slopes change sign, see quadrant_table); the last table "
              "gives the entries each reproduces. "
              + (f"All {len(table)} are reproduced by " + "; by ".join(
                  f"'{k}' (quadrants measured from {' or '.join(v)})" for k, v in full.items())
                 + (" (one reading: by the half-wave symmetry d -> 1 - d reverses both outputs, see the checks)."
                    if both_and_mirror <= full.keys() and mirror <= 1e-10 else ".")
                 if full else f"No convention reproduces the whole table (at most {best} entries).")
              + " Printed entries no convention reproduces (errata whatever the convention): "
              + (", ".join(_quadrant_text(k) for k in unreproduced) if unreproduced else "none")
              + f". The verdict is that of the catalogue's stated conventions ({len(stated.reproduced(table))} of "
              f"{len(table)} reproduced); as in eq5 and eq15, a convention that reconciles the printed form is named, "
              "not adopted: the derivation's signs stand and the report shows both. Of the frequencies "
              f"quadrant_table probes ({', '.join(f'{f:g}' for f in probes)} Hz) {' and '.join(below(probes)) or 'none'} "
              f"lie below the sign change; of the operating points, {' and '.join(below(op.FREQUENCIES_HZ)) or 'none'}."),
        tables=[Table("Derived (sign f_x, sign tau_y) on the 3x3 grid, and the printed entry of the point's quadrant "
                      "(omega_0 against 2 pi 150, d against 0.5)",
                      ["frequency"] + [f"d = {d:g}" for d in op.DUTIES], square),
                Table("Mean wrench at the operating points: derived signs (0 below 1e-12) and the printed entry of "
                      "the point's quadrant",
                      ["frequency (Hz)", "duty d", "quadrant", "f_z (mN)", "f_x/f_z", "tau_y/(L f_z)",
                       "derived (sign f_x, sign tau_y)", "printed"], grid_rows),
                Table("The printed entries under each candidate convention: the operating points in the entry's "
                      "quadrant (ref the frequency the convention measures quadrants from) and the signs the "
                      "convention gives there",
                      ["convention", "ref"] + [f"omega_0 {k[0]} ref, d {k[1]} 0.5: printed {_sign_text(v)}"
                                               for k, v in table.items()]
                      + ["entries reproduced"], conv_rows)])
    cat.add(e)


def pwm_numbers() -> dict:
    """The numbers the PWM claims are decided by (nominal parameters of pwm_map)."""
    out: dict = {}
    T = 1 / 150.0
    fz = pwm_map.mean_wrench(150.0, 0.5)
    area = pwm_map.phase_plane_area(150.0, 0.5)
    out["area"] = (area, T * fz[0] / (2 * pwm_map.NOMINAL["F"]), T * fz[2] / (2 * pwm_map.NOMINAL["F"] * pwm_map.NOMINAL["L"]))
    out["quadrants"] = {(1.0, 0.01): pwm_map.quadrant_signs(1.0, 0.01), (5.0, 0.05): pwm_map.quadrant_signs(5.0, 0.05)}
    out["slopes"] = {f: pwm_map.duty_slopes(f) for f in (145.0, 150.0, 151.0, 155.0, 165.0, 200.0)}
    out["sign_change"] = (pwm_map.sign_change_frequency(1, 145.0, 150.0), pwm_map.sign_change_frequency(2, 145.0, 150.0))
    out["reversal_at_switch"] = pwm_map.reversal_at_switch_frequency()
    small = {"K_DC": 0.2 * pwm_map.NOMINAL["K_DC"]}  # a 0.2 rad stroke instead of 1 rad
    out["sign_change_small_stroke"] = pwm_map.sign_change_frequency(1, 145.0, 150.0, small)
    th, dr = pwm_map._setup(pwm_map.checked_params(None), 150.0, 0.5)
    out["rate_at_switch_150"] = float(periodic_state.periodic_initial_state(th, dr)[1])
    sym = []
    for f in (140.0, 150.0, 165.0):
        w = pwm_map.mean_wrench(f, 0.5)
        sym += [w[1] / w[0], w[2] / (pwm_map.NOMINAL["L"] * w[0])]
    out["symmetric_values"] = sym
    out["lift_max"] = pwm_map.lift_maximum()
    out["pi_jacobian"] = pwm_map.pi_jacobian()
    out["settling"] = {(f, d0, d1): operating_points.wingbeats_to_settle(f, d0, d1)
                       for f in operating_points.FREQUENCIES_HZ for d0, d1 in operating_points.DUTY_STEPS}
    out["operating_grid"] = operating_points.grid()
    out["tau_y_second_change"] = pwm_map.sign_change_frequency(2, 140.0, 145.0)
    out["slopes_140"] = pwm_map.duty_slopes(140.0)
    qv = [(q, pwm_map.mean_lift_exact(150.0, 0.5, {"Q": q})) for q in (1.0, 2.0, 3.0, 5.0, 10.0)]
    h = 1e-4
    up = pwm_map.mean_lift_exact(150.0, 0.5, {"Q": 3 * (1 + h)})
    dn = pwm_map.mean_lift_exact(150.0, 0.5, {"Q": 3 * (1 - h)})
    out["lift_vs_q"] = {"values": qv, "slope": (math.log(up) - math.log(dn)) / (math.log(1 + h) - math.log(1 - h))}
    th, dr = pwm_map._setup(pwm_map.checked_params(None), 150.0, 0.5)
    out["convergence"] = quadrature.fourier_convergence(th, periodic_state.Drive(dr.V_0, 0.3, dr.omega_0))
    rnd = []
    rng = quadrature._rng("convergence")
    for k in range(3):
        th_r, dr_r = quadrature._thorax_point(rng)
        rnd.append((f"random point {k + 1} (Q = {th_r.Q:.2f}, d = {dr_r.d:.2f})", quadrature.fourier_convergence(th_r, dr_r)))
    out["convergence_random"] = rnd
    exact = pwm_map.mean_wrench(150.0, 0.3)
    acc = []
    for N in (4, 16, 64, 256):
        approx = pwm_map.mean_wrench_fourier(150.0, 0.3, N)
        acc.append((N, tuple(abs(approx[i] - exact[i]) / (exact[0] * (pwm_map.NOMINAL["L"] if i == 2 else 1))
                             for i in range(3))))
    out["fourier_accuracy"] = acc
    return out


def build_catalogue() -> Catalogue:
    cat = Catalogue("schenato2003", conventions=list(CONVENTIONS))
    quad = quadrature.run()
    numbers = pwm_numbers()
    _rigid_body(cat)
    _delayed_stall(cat)
    _kinematics(cat)
    _averages(cat, quad)
    _linearisation(cat, quad)
    _thorax(cat, quad)
    _pwm(cat, quad, numbers)
    _pwm_claims(cat, numbers)
    for entry in flight.catalogue_entries():
        cat.add(entry)
    order = {f"eq{i}": float(i) for i in range(1, 22)}
    order.update({"eq4_rotation": 4.1, "tip_positions": 2.5, "eq5_F": 5.1, "eq9_fz": 9.1, "eq10_tz": 10.1, "jacobian": 10.2,
                  "input_map": 12.1, "input_map_pinv": 12.2, "pseudo_inverse": 12.3, "hover_trim": 12.4,
                  "eq13_input": 13.1, "table1": 17.1, "steady_state": 17.2, "pwm_mean_wrench": 18.1,
                  "phase_plane_area": 18.2, "quadrant_table": 18.3,
                  "operating_quadrants": 18.35, "fz_maximum": 18.4,
                  "pi_local_invertibility": 19.1, "time_constant": 21.1, "settling_within_a_cycle": 21.2,
                  "lift_quality_factor": 21.3, "flight_dynamics": 1.1, "averaged_flight_dynamics": 1.2})
    for i, name in enumerate(s.WRENCH_NAMES):
        order[f"eq6_{name}"] = 6.1 + i / 100
    cat.entries.sort(key=lambda e: order.get(e.id, 1000.0))
    return cat
