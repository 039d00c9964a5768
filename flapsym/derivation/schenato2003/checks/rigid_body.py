"""Section II's rigid body: Eq 1's equations of motion and Eq 15's planar reduction, against the derivation
from Euler-angle rates (rigid_body.py)."""
from __future__ import annotations

import sympy as sp

from .. import printed, pwm, rigid_body
from .. import symbols as s
from ...catalogue import Catalogue
from .common import check, cmp, zero


def add(cat: Catalogue) -> None:
    derived = rigid_body.equations_of_motion()
    shown = printed.eq1_rhs()
    e = cmp(cat, "eq1", "Rigid-body equations of motion", shown, derived,
            note="Stacked (dp/dt, dv/dt, dR/dt row by row, domega/dt). The printed omega-hat is the negative of "
                 "hat(omega) (q -> omega x q): dR/dt = R hat(omega) is derived from Euler-angle rates, so the "
                 "R rows differ. Reconciled by measuring the angular velocity in the left-handed sense "
                 "(omega -> -omega); the translational rows and Euler's equation agree as printed.")
    w = rigid_body.omega_body()
    e.checks.append(check("dR/dt = R hat(omega^b): R^T dR/dt - hat(omega^b) = 0 for R = rot_z rot_y rot_x",
                          rigid_body.attitude_kinematics_residual() == sp.zeros(3, 3)))
    e.checks.append(check("printed omega-hat(omega) = hat(-omega) (left-handed angular velocity)",
                          zero(printed.omega_hat(w) - rigid_body.hat(-w))))
    J = rigid_body.inertia()
    euler_ok = zero(J * (shown[15:18, 0] - derived[15:18, 0]))
    e.checks.append(check("translational rows agree", zero(shown[0:6, 0] - derived[0:6, 0])))
    e.checks.append(check("Euler's equation rows agree (J (printed - derived) = 0)", euler_ok))

    rate, M = rigid_body.planar_reduction()
    th = s.vartheta
    e = cmp(cat, "eq15", "Planar reduction: (m p_x'', m (p_z'' + g), J_y vartheta'') = M (f_x, f_z, tau_y)",
            printed.eq15(), M,
            note="Derived from Eq 1 with R = rot_y(vartheta) (right-handed about y_b), f_y = 0 and Eq 15's omission "
                 "of the drag c v; the torque printed tau_z^b is read as the pitch torque tau_y. The printed "
                 "rotation is rot_y(-vartheta): reconciled by measuring vartheta and the pitch torque about "
                 "x_b x z_b = -y_b (counter-clockwise in the x-z plane), which is also the left-handed sense "
                 "of Eq 1's omega-hat; it contradicts tau = p x f of Eq 3.")
    e.checks.append(check("body rate is dvartheta/dt about y_b (omega^b = vee(R^T dR/dt))",
                          sp.simplify(rate - sp.Symbol("varthetadot", real=True)) == 0))
    e.checks.append(check("printed M(vartheta) = derived M(-vartheta): vartheta and tau_y about -y_b",
                          zero(printed.eq15() - M.subs(th, -th))))
    _, cancelled = pwm.symmetric_wrench()
    e.checks.append(check("symmetric wings: f_y, tau_x, tau_z of Eq 6 cancel (the planar restriction holds)",
                          cancelled == sp.zeros(3, 1)))
