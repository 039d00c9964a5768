"""Flight dynamics of a rigid flapping vehicle: Newton-Euler with a unit-quaternion attitude, driven by a
paper's body wrench (instantaneous or cycle-averaged).

Shared by both papers. It reuses Schenato's Eq 1 as derived in derivation/schenato2003/rigid_body.py
(dp/dt = v, m dv/dt = R f^b - m g z_f, dR/dt = R hat(omega^b), J domega^b/dt = tau^b - omega^b x J omega^b)
and replaces the nine entries of R by a quaternion q = (q_w, q_x, q_y, q_z) (Hamilton's product, R maps
body to fixed components: v_f = q v_b q*). The quaternion form is proven to be Eq 1: R(q) of the
kinematics dq/dt = q (0, omega^b) / 2 satisfies R^T dR/dt = hat(omega^b) on |q| = 1.

State x (13): p (fixed frame, m), v (fixed frame, m/s), q (1), omega^b (body frame, rad/s). Fixed frame
z_f points up (gravity -g z_f, as Eq 1). No aerodynamic damping of the body (c = 0): neither paper gives
one for its vehicle, and the averaging argument needs none. R(q) is written as the homogeneous form over
|q|^2, a rotation for any q != 0, so the round-off drift of |q| never skews the force direction.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .exports import FINITE, POSITIVE, Domain, Quantity, Record
from .schenato2003 import rigid_body
from .schenato2003 import symbols as ss

# --------------------------------------------------------------------------------------------- symbols

q_w, q_x, q_y, q_z = (sp.Symbol(f"q_{k}", real=True) for k in "wxyz")
POSITION = (ss.p_x, ss.p_y, ss.p_z)
VELOCITY = (ss.v_x, ss.v_y, ss.v_z)
QUATERNION = (q_w, q_x, q_y, q_z)
RATE = (ss.omega_x, ss.omega_y, ss.omega_z)
STATE = POSITION + VELOCITY + QUATERNION + RATE
INERTIA = (ss.J_xx, ss.J_yy, ss.J_zz, ss.J_xy, ss.J_xz, ss.J_yz)
# m and g: the same SymPy symbols as each paper's own (same name, real and positive)
m, g = ss.m, ss.g
FORCE = (ss.f_x, ss.f_y, ss.f_z)
TORQUE = (ss.tau_x, ss.tau_y, ss.tau_z)

_UNITS = {**{s.name: "m" for s in POSITION}, **{s.name: "m/s" for s in VELOCITY},
          **{s.name: "1" for s in QUATERNION}, **{s.name: "rad/s" for s in RATE}}
_MEANINGS = {
    "p_x": "position of the centre of mass, x_f (fixed frame, z_f up)",
    "p_y": "position of the centre of mass, y_f", "p_z": "position of the centre of mass, z_f (up)",
    "v_x": "velocity of the centre of mass, x_f", "v_y": "velocity of the centre of mass, y_f",
    "v_z": "velocity of the centre of mass, z_f",
    "q_w": "attitude quaternion, scalar part (body to fixed, Hamilton)",
    "q_x": "attitude quaternion, x part", "q_y": "attitude quaternion, y part", "q_z": "attitude quaternion, z part",
    "omega_x": "body angular velocity, x_b component", "omega_y": "body angular velocity, y_b component",
    "omega_z": "body angular velocity, z_b component",
}
STATE_QUANTITIES = tuple(Quantity(s, _UNITS[s.name], _MEANINGS[s.name]) for s in STATE)
_DIAGONAL = Domain(sp.Integer(0), why="a principal moment of a body is positive")
BODY_FIELDS = (
    Quantity(m, "kg", "vehicle mass", POSITIVE),
    Quantity(g, "m/s^2", "gravitational acceleration, along -z_f", POSITIVE),
    Quantity(ss.J_xx, "kg m^2", "body inertia about the centre of mass, xx", _DIAGONAL),
    Quantity(ss.J_yy, "kg m^2", "body inertia, yy", _DIAGONAL),
    Quantity(ss.J_zz, "kg m^2", "body inertia, zz", _DIAGONAL),
    Quantity(ss.J_xy, "kg m^2", "body product of inertia, xy", FINITE),
    Quantity(ss.J_xz, "kg m^2", "body product of inertia, xz", FINITE),
    Quantity(ss.J_yz, "kg m^2", "body product of inertia, yz", FINITE),
)
BODY = Record("body", "the rigid vehicle: mass, gravity and the inertia tensor about the centre of mass (body "
              "axes)", BODY_FIELDS)


def state_names() -> tuple[str, ...]:
    return tuple(s.name for s in STATE)


_RATE_UNITS = {"m": "m/s", "m/s": "m/s^2", "1": "1/s", "rad/s": "rad/s^2"}


def state_rate_components():
    """The rows of dx/dt, named after the state with a leading d, with their units."""
    from .exports import Component

    return tuple(Component(f"d{q.name}", _RATE_UNITS[q.unit]) for q in STATE_QUANTITIES)


# ------------------------------------------------------------------------------------------ quaternions

def quaternion_product(a, b) -> sp.Matrix:
    """Hamilton's product a b of quaternions (w, x, y, z)."""
    aw, av = a[0], sp.Matrix(a[1:4])
    bw, bv = b[0], sp.Matrix(b[1:4])
    return sp.Matrix([aw * bw - av.dot(bv), *(aw * bv + bw * av + av.cross(bv))])


@lru_cache(maxsize=None)
def rotation_of_quaternion() -> sp.Matrix:
    """R(q), read off q (0, v) q* / |q|^2 (derived from the product, not typed): body -> fixed."""
    v = sp.Matrix(sp.symbols("v_1:4", real=True))
    q = sp.Matrix(QUATERNION)
    conj = sp.Matrix([q[0], -q[1], -q[2], -q[3]])
    rotated = quaternion_product(quaternion_product(q, [0, *v]), conj)[1:4, 0]
    norm2 = sum(c**2 for c in QUATERNION)
    return (sp.Matrix(rotated).jacobian(v).applyfunc(sp.expand) / norm2)


@lru_cache(maxsize=None)
def quaternion_rate() -> sp.Matrix:
    """dq/dt = q (0, omega^b) / 2."""
    return quaternion_product(QUATERNION, [0, *RATE]) / 2


def _on_unit_sphere(expr: sp.Matrix) -> sp.Matrix:
    """Each entry's numerator reduced modulo |q|^2 - 1 (over its denominator): zero exactly when the
    entry vanishes on the unit sphere."""
    norm2 = sum(c**2 for c in QUATERNION)

    def one(e):
        n, d = sp.fraction(sp.cancel(sp.together(e)))
        _, r = sp.reduced(sp.expand(n), [norm2 - 1], *QUATERNION, order="lex")
        return sp.expand(r) / d
    return sp.Matrix(expr).applyfunc(one)


def _time_derivative(expr: sp.Matrix) -> sp.Matrix:
    """d/dt along the quaternion kinematics (chain rule through q)."""
    rate = quaternion_rate()
    return sum((sp.Matrix(expr).diff(c) * rate[k] for k, c in enumerate(QUATERNION)), sp.zeros(*sp.Matrix(expr).shape))


@lru_cache(maxsize=None)
def kinematics_residual() -> sp.Matrix:
    """R(q)^T dR(q)/dt - hat(omega^b) on |q| = 1: zero proves that dq/dt = q (0, omega) / 2 is Eq 1's
    dR/dt = R hat(omega^b)."""
    R = rotation_of_quaternion()
    return _on_unit_sphere(R.T * _time_derivative(R) - rigid_body.hat(sp.Matrix(RATE)))


@lru_cache(maxsize=None)
def orthogonality_residual() -> tuple[sp.Matrix, sp.Expr]:
    """(R^T R - I, det R - 1) for R(q): zero for every q != 0 (not only on the unit sphere)."""
    R = rotation_of_quaternion()
    return (R.T * R - sp.eye(3)).applyfunc(sp.cancel), sp.cancel(R.det() - 1)


def norm_rate() -> sp.Expr:
    """d|q|^2/dt along the kinematics: zero (the unit sphere is invariant)."""
    return sp.expand(2 * sum(c * r for c, r in zip(QUATERNION, quaternion_rate())))


# ------------------------------------------------------------------------------------ equations of motion

@lru_cache(maxsize=None)
def rigid_body_rhs() -> sp.Matrix:
    """dx/dt (13 rows) in the body wrench symbols f^b, tau^b: Eq 1's rows for p, v and omega^b with R(q)
    in place of R, and the quaternion kinematics in place of dR/dt (c = 0: no body damping)."""
    eom = rigid_body.equations_of_motion().subs(ss.c, 0)
    R = rotation_of_quaternion()
    to_q = {ss.R_ENTRIES[i][j]: R[i, j] for i in range(3) for j in range(3)}
    trans = eom[0:6, 0].xreplace(to_q)
    return sp.ImmutableMatrix(sp.Matrix.vstack(trans, quaternion_rate(), eom[15:18, 0]))


def driven_by(wrench: sp.Matrix) -> sp.Matrix:
    """dx/dt with the body wrench (f_x, f_y, f_z, tau_x, tau_y, tau_z) given by `wrench` (6 rows)."""
    return sp.ImmutableMatrix(rigid_body_rhs().xreplace(dict(zip(FORCE + TORQUE, list(wrench)))))


# ------------------------------------------------------------------------------- balances of the free body

@lru_cache(maxsize=None)
def free_body_balances() -> dict[str, sp.Expr | sp.Matrix]:
    """d/dt of the unforced body's invariants along dx/dt with f = tau = 0: kinetic energy of rotation
    omega^T J omega / 2, angular momentum R J omega in the fixed frame (on |q| = 1), linear momentum
    m v (g = 0) and, with gravity, the energy m |v|^2 / 2 + m g p_z. Each is zero."""
    rhs = rigid_body_rhs().xreplace({s: 0 for s in FORCE + TORQUE})
    x = sp.Matrix(STATE)

    def d(expr):
        return sp.Matrix([sp.Matrix([e]).jacobian(x) * rhs for e in sp.Matrix(expr)]).applyfunc(sp.cancel)

    w = sp.Matrix(RATE)
    J = rigid_body.inertia()
    v = sp.Matrix(VELOCITY)
    R = rotation_of_quaternion()
    return {
        "rotational energy": d([(w.T * J * w)[0] / 2])[0],
        "angular momentum": _on_unit_sphere(d(R * J * w)),
        "linear momentum (g = 0)": d(m * v).subs(g, 0),
        "energy with gravity": d([m * v.dot(v) / 2 + m * g * ss.p_z])[0],
    }


# --------------------------------------------------------------------- checks of a paper's flight dynamics

def random_state(rng, speed: float = 1.0, rate: float = 50.0) -> dict:
    """A state with a random unit quaternion, velocities up to `speed` m/s and rates up to `rate` rad/s."""
    q = [rng.gauss(0.0, 1.0) for _ in range(4)]
    n = sum(c * c for c in q) ** 0.5
    out = {s: rng.uniform(-0.1, 0.1) for s in POSITION}
    out.update({s: rng.uniform(-speed, speed) for s in VELOCITY})
    out.update({s: c / n for s, c in zip(QUATERNION, q)})
    out.update({s: rng.uniform(-rate, rate) for s in RATE})
    return out


def random_body(rng, mass: float, length: float) -> dict:
    """m, g and a positive definite inertia of size m length^2 (diagonally dominant)."""
    scale = mass * length**2
    out = {m: mass, g: 9.80665}
    out.update({J: scale * rng.uniform(1.0, 2.0) for J in INERTIA[:3]})
    out.update({J: scale * rng.uniform(-0.2, 0.2) for J in INERTIA[3:]})
    return out


def frozen_state_average_error(instantaneous: sp.Matrix, averaged: sp.Matrix, time: sp.Symbol, point: dict,
                               period: float, breaks, nodes: int = 24) -> float:
    """Largest |(1/P) int_0^P f(t, x) dt - f_avg(x)| over each row's size max_t |f_i(t, x)|, at the frozen
    state and inputs of `point`. Gauss-Legendre with `nodes` points on each piece between consecutive
    `breaks` (the kinks: stroke reversals, wingbeat ends), where the integrand is analytic."""
    import numpy as np

    inst, avg_expr = sp.Matrix(instantaneous), sp.Matrix(averaged)
    syms = sorted((inst.free_symbols | avg_expr.free_symbols) - {time}, key=lambda q: q.name)
    args = [float(point[q]) for q in syms]
    f = sp.lambdify([time, *syms], inst, "numpy", cse=True)
    avg = np.asarray(sp.lambdify(syms, avg_expr, "scipy", cse=True)(*args), dtype=float).ravel()
    x, w = np.polynomial.legendre.leggauss(nodes)
    edges = sorted(set([0.0, float(period)] + [float(b) for b in breaks if 0.0 < b < period]))
    total = np.zeros(len(avg))
    size = np.zeros(len(avg))
    for a, b in zip(edges[:-1], edges[1:]):
        ts = (a + b) / 2 + (b - a) / 2 * x
        vals = np.array([np.asarray(f(tt, *args), dtype=float).ravel() for tt in ts])
        total += (b - a) / 2 * (w @ vals)
        size = np.maximum(size, np.abs(vals).max(axis=0))
    size = np.where(size > 0, size, 1.0)
    return float(np.max(np.abs(total / period - avg) / size))


def rigid_body_checks() -> list:
    """The paper-independent checks of the rigid body, as catalogue Checks (each a symbolic proof)."""
    from .catalogue import Check

    ortho, det = orthogonality_residual()
    balances = free_body_balances()
    checks = [
        Check("dq/dt = q (0, omega^b)/2 is Eq 1's dR/dt = R hat(omega^b): R(q)^T dR/dt - hat(omega^b) = 0 on |q| = 1",
              kinematics_residual() == sp.zeros(3, 3), "symbolic"),
        Check("R(q) = (q (0, v) q*) / |q|^2 is a rotation for every q != 0: R^T R = I, det R = 1",
              ortho == sp.zeros(3, 3) and det == 0, "symbolic"),
        Check("|q|^2 is constant along the kinematics", norm_rate() == 0, "symbolic"),
    ]
    for name, value in balances.items():
        zero = value == 0 if not isinstance(value, sp.MatrixBase) else value == sp.zeros(*value.shape)
        checks.append(Check(f"unforced body: d/dt of the {name} is zero", bool(zero), "symbolic"))
    return checks


def hover_residual(averaged: sp.Matrix, hover: dict, quaternion) -> sp.Matrix:
    """The averaged dx/dt at rest at the hover attitude and trim inputs (`hover`: symbol -> value)."""
    at_rest = {q: 0 for q in POSITION + VELOCITY + RATE}
    at_rest.update(dict(zip(QUATERNION, quaternion)))
    return sp.Matrix(averaged).xreplace(hover).xreplace(at_rest).applyfunc(sp.simplify)
