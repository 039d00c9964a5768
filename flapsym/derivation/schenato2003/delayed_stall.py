"""The delayed-stall force of one wing (Eqs 2, 5), the wing geometry, and the total wrench (Eqs 3, 6).

Geometry as the paper states it: the wing bases coincide with the centre of mass, the stroke plane is
the x_b-y_b plane, theta = 0, and the centre of pressure sits at p = L r, r the unit span axis. The
paper prints p_l = L (sin phi_l, -cos phi_l, 0) and p_r = L (sin phi_r, cos phi_r, 0) ("stated");
its Eqs 5-6 follow from the mirror image ("swapped", left wing along +y_b), kept to name that
convention where it reconciles a printed form.

The chord: at psi = 0 it points along z_b (wing edge-on to the stroke); psi of Eq 4 turns it about the
span axis, the left wing about +r and the right, its mirror image, about -r. The sense is not assumed:
it is the one for which alpha = arccos(t . v/|v|) comes out 45 degrees with the leading edge leading.
"""
from __future__ import annotations

import sympy as sp

from . import cached
from .symbols import A_w, C, F, L, alpha, phi, phidot, rho_a, sigma, wing_state

Z = sp.Matrix([0, 0, 1])
CONVENTIONS = {"stated": {"l": -1, "r": 1}, "swapped": {"l": 1, "r": -1}}  # sign of r_y at phi = 0


def span_axis(wing: str, convention: str = "stated", angle: sp.Expr = phi) -> sp.Matrix:
    ys = CONVENTIONS[convention][wing]
    return sp.Matrix([sp.sin(angle), ys * sp.cos(angle), 0])


def tip_position(wing: str, convention: str = "stated", angle: sp.Expr = phi) -> sp.Matrix:
    return L * span_axis(wing, convention, angle)


def tip_velocity(wing: str, convention: str = "stated") -> sp.Matrix:
    """v = dp/dt = L phidot dr/dphi (the stroke is the only motion: theta = 0, bases fixed)."""
    return L * phidot * span_axis(wing, convention).diff(phi)


_S, _C = sp.symbols("S_phi C_phi", real=True)


def _reduce(expr: sp.Expr) -> sp.Expr:
    """Normal form of a polynomial in sin(phi), cos(phi) modulo sin^2 + cos^2 = 1 (cheaper than trigsimp)."""
    e = sp.expand(expr).subs({sp.sin(phi): _S, sp.cos(phi): _C})
    _, rem = sp.reduced(e, [_S**2 + _C**2 - 1], _S, _C)
    return sp.expand(rem).subs({_S: sp.sin(phi), _C: sp.cos(phi)})


def _rotate(v: sp.Matrix, axis: sp.Matrix, angle: sp.Expr) -> sp.Matrix:
    """Rodrigues' rotation of v about the unit axis."""
    return v * sp.cos(angle) + axis.cross(v) * sp.sin(angle) + axis * axis.dot(v) * (1 - sp.cos(angle))


@cached
def stroke_geometry(wing: str, sgn: int, convention: str = "stated") -> dict:
    """Unit vectors of one wing on a stroke where sign(phidot) = sgn (psi = 45 deg sign(rho T - t):
    the downstroke, sgn = -1, has psi = +pi/4; the upstroke, sgn = +1, psi = -pi/4)."""
    r = span_axis(wing, convention)
    speed = sp.Symbol("speed", positive=True)  # |phidot|
    v_hat = (tip_velocity(wing, convention).subs(phidot, sgn * speed) / (L * speed)).applyfunc(sp.cancel)
    psi = -sgn * sp.pi / 4
    out = {}
    for sense in (1, -1):
        chord = _rotate(Z, sense * r, psi).applyfunc(_reduce)
        cos_alpha = _reduce(chord.dot(v_hat))
        if cos_alpha.is_positive:  # the leading edge leads: alpha < pi/2
            out = {"r": r, "v_hat": v_hat, "chord": chord, "alpha": sp.acos(cos_alpha), "sense": sense}
    if not out:
        raise RuntimeError(f"no rotation sense gives a leading chord for wing {wing}")
    # normal to the wing, against the velocity: -v_hat with its chord and span parts removed
    t_hat = out["chord"]
    raw = -(v_hat - _reduce(v_hat.dot(t_hat)) * t_hat - _reduce(v_hat.dot(r)) * r).applyfunc(_reduce)
    out["normal"] = (raw / sp.sqrt(_reduce(raw.dot(raw)))).applyfunc(_reduce)
    return out


def force_magnitude(angle_of_attack: sp.Expr = alpha) -> sp.Expr:
    """Eq 2: |f| = rho_a C_D(alpha) A_w |v|^2 / 2 with C_D = C sin(alpha) and |v| = L |phidot|."""
    return rho_a * C * sp.sin(angle_of_attack) * A_w * (L * sp.Abs(phidot)) ** 2 / 2


@cached
def wing_force_physical(wing: str, convention: str = "stated") -> sp.Matrix:
    """f^w = |f| n for both signs of phidot, joined into one expression.

    Any function of sign(phidot) in {+1, -1} is a + b sign(phidot); b sign(phidot) phidot^2 is then
    b phidot |phidot|."""
    per = {}
    for sgn in (1, -1):
        geo = stroke_geometry(wing, sgn, convention)
        per[sgn] = force_magnitude(geo["alpha"]) * geo["normal"]
    a = (per[1] + per[-1]) / 2
    b = (per[1] - per[-1]) / 2
    joined = a + b * sigma
    # |phidot|^2 = phidot^2, then sigma phidot^2 = phidot |phidot|
    return joined.applyfunc(lambda e: sp.factor(sp.expand(e.subs(sp.Abs(phidot) ** 2, phidot**2))).subs(
        sigma * phidot**2, phidot * sp.Abs(phidot)))


@cached
def lumped_constant() -> sp.Expr:
    """F: the force per phidot^2 along z_b at alpha = 45 deg (the paper's F = rho_a C A_w L^2 / 4)."""
    fz = wing_force_physical("l")[2]
    return sp.cancel(fz / phidot**2)


@cached
def wing_force(wing: str, convention: str = "stated") -> sp.Matrix:
    """Eq 5 for one wing in terms of F, in the generic (phi, phidot)."""
    f = wing_force_physical(wing, convention)
    return f.subs(rho_a, sp.solve(sp.Eq(lumped_constant(), F), rho_a)[0]).applyfunc(sp.factor)


@cached
def wing_torque(wing: str, convention: str = "stated") -> sp.Matrix:
    """p^w x f^w about the centre of mass (Eq 3), generic (phi, phidot)."""
    p = tip_position(wing, convention)
    return p.cross(wing_force(wing, convention)).applyfunc(lambda e: sp.factor(_reduce(e)))


@cached
def wing_wrench(wing: str, convention: str = "stated") -> sp.Matrix:
    """(f_x, f_y, f_z, tau_x, tau_y, tau_z) of one wing, generic (phi, phidot)."""
    return sp.Matrix.vstack(wing_force(wing, convention), wing_torque(wing, convention))


def along(expr: sp.Matrix, angle: sp.Expr, rate: sp.Expr) -> sp.Matrix:
    """A generic (phi, phidot) expression evaluated at the given stroke angle and rate."""
    return expr.subs({phi: angle, phidot: rate}, simultaneous=True)


@cached
def total_wrench(convention: str = "stated") -> sp.Matrix:
    """Eq 6: the body wrench (f_x, f_y, f_z, tau_x, tau_y, tau_z) of both wings, in phi_l, phidot_l, phi_r,
    phidot_r (Eq 3: forces add, torques are p x f of each wing)."""
    total = sp.zeros(6, 1)
    for wing in ("l", "r"):
        total += along(wing_wrench(wing, convention), *wing_state(wing))
    return total.applyfunc(sp.factor)
