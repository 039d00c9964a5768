"""Rigid-body flight dynamics (Eq 1) and the planar reduction of Section III (Eq 15).

The body frame B is attached at the centre of mass; R maps body components to fixed-frame components
(v_a = R v_b, as the paper states). Angular velocity is derived from its physical meaning: the sum of
the right-handed rates of successive elementary rotations, so nothing about the hat map is assumed.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .symbols import (
    J_xx, J_xy, J_xz, J_yy, J_yz, J_zz, R_ENTRIES, c, f_x, f_y, f_z, g, m, omega_x, omega_y, omega_z,
    tau_x, tau_y, tau_z, v_x, v_y, v_z, vartheta,
)

E = (sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1]))


def hat(w: sp.Matrix) -> sp.Matrix:
    """The matrix of q -> w x q, read off the cross product (not typed)."""
    q = sp.Matrix(sp.symbols("q_1:4", real=True))
    return w.cross(q).jacobian(q)


def vee(M: sp.Matrix) -> sp.Matrix:
    """Inverse of hat on skew-symmetric matrices."""
    return sp.Matrix([M[2, 1], M[0, 2], M[1, 0]])


def rotation(axis: int, angle: sp.Expr) -> sp.Matrix:
    """Right-handed active rotation about a body axis (Rodrigues: I + sin K + (1 - cos) K^2)."""
    K = hat(E[axis])
    return sp.eye(3) + sp.sin(angle) * K + (1 - sp.cos(angle)) * K * K


ANGLES = sp.symbols("yaw pitch roll", real=True)
RATES = sp.symbols("yawdot pitchdot rolldot", real=True)


def euler_angles() -> tuple[sp.Symbol, sp.Symbol, sp.Symbol]:
    return ANGLES


def time_derivative(expr: sp.Matrix) -> sp.Matrix:
    """d/dt through the Euler angles (chain rule with their rates)."""
    return sum((expr.diff(a) * r for a, r in zip(ANGLES, RATES)), sp.zeros(*expr.shape))


def reduce_trig(expr: sp.Expr) -> sp.Expr:
    """Normal form of a polynomial in sin and cos of the Euler angles modulo sin^2 + cos^2 = 1."""
    S = sp.symbols("S_1:4")
    Cs = sp.symbols("C_1:4")
    e = sp.expand(expr).subs({sp.sin(a): s_ for a, s_ in zip(ANGLES, S)}).subs(
        {sp.cos(a): c_ for a, c_ in zip(ANGLES, Cs)})
    _, rem = sp.reduced(e, [s_**2 + c_**2 - 1 for s_, c_ in zip(S, Cs)], *S, *Cs, *RATES, order="lex")
    back = {s_: sp.sin(a) for a, s_ in zip(ANGLES, S)}
    back.update({c_: sp.cos(a) for a, c_ in zip(ANGLES, Cs)})
    return sp.expand(rem).subs(back)


@lru_cache(maxsize=None)
def attitude() -> sp.Matrix:
    """R = rot_z(yaw) rot_y(pitch) rot_x(roll): a general attitude, to derive the kinematics from."""
    yaw, pitch, roll = euler_angles()
    return rotation(2, yaw) * rotation(1, pitch) * rotation(0, roll)


@lru_cache(maxsize=None)
def body_angular_velocity() -> sp.Matrix:
    """omega^b = R^T omega^a, with omega^a the sum of each elementary rate about its current axis."""
    yaw, pitch, roll = euler_angles()
    Rz, Ry = rotation(2, yaw), rotation(1, pitch)
    yawdot, pitchdot, rolldot = RATES
    omega_a = yawdot * E[2] + pitchdot * (Rz * E[1]) + rolldot * (Rz * Ry * E[0])
    return (attitude().T * omega_a).applyfunc(reduce_trig)


@lru_cache(maxsize=None)
def attitude_kinematics_residual() -> sp.Matrix:
    """R^T dR/dt - hat(omega^b): zero proves dR/dt = R hat(omega^b) with hat(w) q = w x q."""
    R = attitude()
    return (R.T * time_derivative(R) - hat(body_angular_velocity())).applyfunc(reduce_trig)


def omega_body() -> sp.Matrix:
    return sp.Matrix([omega_x, omega_y, omega_z])


def inertia() -> sp.Matrix:
    return sp.Matrix([[J_xx, J_xy, J_xz], [J_xy, J_yy, J_yz], [J_xz, J_yz, J_zz]])


def rotation_symbols() -> sp.Matrix:
    return sp.Matrix(R_ENTRIES)


def force_body() -> sp.Matrix:
    return sp.Matrix([f_x, f_y, f_z])


def torque_body() -> sp.Matrix:
    return sp.Matrix([tau_x, tau_y, tau_z])


@lru_cache(maxsize=None)
def euler_equation() -> sp.Matrix:
    """d omega^b/dt from the angular-momentum balance d/dt(R J omega) = R tau.

    With dR/dt = R hat(omega) (proven above) and R^T R = I, R^T times the balance reads
    hat(omega) J omega + J domega/dt - tau = 0; it is solved for domega/dt."""
    w, J = omega_body(), inertia()
    wdot = sp.Matrix(sp.symbols("wdot_x wdot_y wdot_z", real=True))
    residual = hat(w) * J * w + J * wdot - torque_body()
    coeff = residual.jacobian(wdot)  # the residual is linear in domega/dt: Cramer's rule
    rest = residual.subs({k: 0 for k in wdot})
    return coeff.adjugate() * (-rest) / coeff.det()


@lru_cache(maxsize=None)
def equations_of_motion() -> sp.Matrix:
    """Eq 1's right-hand side, stacked (dp/dt, dv/dt, dR/dt row by row, domega/dt): 18 rows.

    Newton: m dv/dt = R f^b - m c v - m g z_f (drag per unit mass c, as Eq 1 writes it)."""
    v = sp.Matrix([v_x, v_y, v_z])
    R, w = rotation_symbols(), omega_body()
    vdot = R * force_body() / m - c * v - g * E[2]
    Rdot = R * hat(w)
    return sp.Matrix.vstack(v, vdot, Rdot.reshape(9, 1), euler_equation())


# ------------------------------------------------------------------------------------ planar (Eq 15)

@lru_cache(maxsize=None)
def planar_reduction() -> tuple[sp.Expr, sp.Matrix]:
    """Eq 1 restricted to the x-z plane: R = rot_y(vartheta), f_y = 0, no drag (Eq 15 has none).

    Returns (body pitch rate, map) with (m d2p_x, m (d2p_z + g), J_yy domega_y/dt) = map (f_x, f_z, tau_y).
    The body rate follows from the kinematics (omega^b = vee(R^T dR/dt)): it is (0, dvartheta/dt, 0),
    so J_yy d2vartheta/dt2 is the third row; a planar-symmetric body (J_xy = J_yz = 0) makes
    omega x J omega vanish."""
    th, thdot = vartheta, sp.Symbol("varthetadot", real=True)
    R = rotation(1, th)
    w = vee((R.T * R.diff(th) * thdot).applyfunc(sp.trigsimp))
    assert w[0] == 0 and w[2] == 0, w
    J = inertia().subs({J_xy: 0, J_yz: 0})
    trans = R * sp.Matrix([f_x, 0, f_z])  # m d2p/dt2 + m g z_f
    rot = sp.Matrix([0, tau_y, 0]) - hat(w) * J * w  # J domega/dt
    rhs = sp.Matrix([trans[0], trans[2], rot[1]]).applyfunc(sp.expand)
    return w[1], rhs.jacobian(sp.Matrix([f_x, f_z, tau_y]))


def planar_map(angle: sp.Expr = None) -> sp.Matrix:
    """Eq 15's 3x3 map at pitch angle `angle` (default: the symbol vartheta)."""
    _, M = planar_reduction()
    return M if angle is None else M.subs(vartheta, angle)
