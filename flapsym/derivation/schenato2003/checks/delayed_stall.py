"""The delayed-stall wrench of each wing: Eq 2's force magnitude, the tip positions, Eq 3's sums, Eq 5's
force per wing and its constant F, Eq 6's total wrench component by component."""
from __future__ import annotations

import sympy as sp

from .. import delayed_stall, printed
from .. import symbols as s
from ...catalogue import Catalogue, define
from .common import check, cmp, zero


def add(cat: Catalogue) -> None:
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
            normal = zero(sp.Matrix([n_hat.dot(t_hat), n_hat.dot(r)])) and sp.simplify(n_hat.dot(v_hat) + sp.sin(sp.pi / 4)) == 0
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
    e = cmp(cat, "eq5", "Delayed-stall force of each wing in the body frame (left, then right)", pl, dl,
            note="Derived: f = |f| n with n the wing normal against v = dp/dt. With the stated tip positions the "
                 "y components have the opposite sign (v_y of the left wing is L phidot sin(phi)). Reconciled "
                 "by the swapped tip positions p_l = L (sin, cos, 0), p_r = L (sin, -cos, 0), i.e. y_b pointing "
                 "the other way.")
    sw = both("swapped")
    e.checks.append(check("printed equals the derivation with the swapped tip positions", zero(pl - sw)))
    e.checks.append(check("x and z components agree as printed", zero(sp.Matrix([pl[0] - dl[0], pl[2] - dl[2],
                                                                                pl[3] - dl[3], pl[5] - dl[5]]))))
    cmp(cat, "eq5_F", "The constant F = rho_a C A_w L^2 / 4", printed.eq5_constant(), delayed_stall.lumped_constant(),
        note="Derived as the force per phidot^2 along z_b at alpha = 45 deg: (1/2) sin(pi/4) cos(pi/4) = 1/4.")

    shown, derived = printed.eq6(), delayed_stall.total_wrench()
    swapped = delayed_stall.total_wrench("swapped")
    e = cmp(cat, "eq6", "Total instantaneous wrench of both wings", shown, derived, readable=False,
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
        e = cmp(cat, f"eq6_{name}", f"Eq 6, component {name}", shown[i], derived[i], readable=name != "tau_z",
                note=notes[name])
        if name == "f_x":
            e.checks.append(check("with cos(phi_r) in the right wing's term it agrees", zero(fixed[name] - derived[i])))
        if name == "f_y":
            e.checks.append(check("with sin(phi_r) it equals the swapped-tip derivation", zero(fixed[name] - swapped[i])))
        if name in ("tau_x", "tau_z"):
            e.checks.append(check("printed equals the swapped-tip derivation", zero(shown[i] - swapped[i])))
