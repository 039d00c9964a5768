"""Coordinate frames and rotation chains (Tables 1-2), built from elementary axis rotations.

Convention: R_A^B maps a vector's components in frame A to frame B; a frame obtained by turning B about
its own axis k by an angle q has R_A^B = rot_k(q) (the right-handed, active form).
"""
from __future__ import annotations

import sympy as sp

from .symbols import alpha, phi


def rot_x(q: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[1, 0, 0], [0, sp.cos(q), -sp.sin(q)], [0, sp.sin(q), sp.cos(q)]])


def rot_y(q: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[sp.cos(q), 0, sp.sin(q)], [0, 1, 0], [-sp.sin(q), 0, sp.cos(q)]])


def rot_z(q: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[sp.cos(q), -sp.sin(q), 0], [sp.sin(q), sp.cos(q), 0], [0, 0, 1]])


def root_to_body() -> sp.Matrix:
    """R_RWR^B = R_LWR^B: the root frames are parallel to the body frame (Table 1)."""
    return sp.eye(3)


def spar_to_root(wing: str, angle: sp.Expr = phi) -> sp.Matrix:
    """R_WS^WR: the spar turns about x_B, the stroke-plane normal, by +phi (right) or -phi (left).

    At phi = 0 the spar frame has y along the spar (outboard), z towards the posterior (-x_B) and x
    completing it (ventral for the right wing, dorsal for the left): rot_y(-pi/2), and rot_x(pi) more
    for the left wing, whose spar points along -y_B.
    """
    if wing == "R":
        return rot_x(angle) * rot_y(-sp.pi / 2)
    if wing == "L":
        return rot_x(-angle) * rot_x(sp.pi) * rot_y(-sp.pi / 2)
    raise ValueError(f"wing must be 'R' or 'L', got {wing!r}")


def planform_to_spar(wing: str, stroke: str, angle: sp.Expr = alpha) -> sp.Matrix:
    """R_WP^WS: the planform turns about the spar (y) so that x_WP, the leading edge, leads the motion
    and is pitched by alpha towards the anterior: rot_y(alpha) when the wing moves along +x_WS, and
    rot_y(pi - alpha) when it moves along -x_WS.
    """
    if stroke not in ("U", "D"):
        raise ValueError(f"stroke must be 'U' or 'D', got {stroke!r}")
    moves_along_plus_x = motion_sign(wing, stroke) > 0
    return rot_y(angle) if moves_along_plus_x else rot_y(sp.pi - angle)


def motion_sign(wing: str, stroke: str) -> int:
    """Sign of the wing's velocity along x_WS: d(spar axis)/d(phi) is +x_RWS for the right wing and
    -x_LWS for the left; the upstroke has phidot < 0, the downstroke phidot > 0."""
    along = velocity_axis_sign(wing)
    phidot_sign = -1 if stroke == "U" else 1
    return along * phidot_sign


def velocity_axis_sign(wing: str) -> int:
    """Derived, not assumed: the sign s with d(y_WS)/d(phi) = s x_WS, both expressed in the root frame."""
    rot = spar_to_root(wing)
    spar_axis = rot[:, 1]
    x_axis = rot[:, 0]
    d = sp.simplify(spar_axis.diff(phi) - x_axis)
    return 1 if d == sp.zeros(3, 1) else -1


def is_proper_rotation(mat: sp.Matrix) -> tuple[bool, bool]:
    """(orthonormal, det == +1), proven symbolically."""
    ortho = sp.simplify(mat.T * mat - sp.eye(3)) == sp.zeros(3, 3)
    det = sp.simplify(mat.det() - 1) == 0
    return ortho, det


def table2_printed() -> dict[str, sp.Matrix]:
    """Table 2 transcribed as printed."""
    s, c = sp.sin(phi), sp.cos(phi)
    sa, ca = sp.sin(alpha), sp.cos(alpha)
    return {
        "R_R^B": sp.eye(3),
        "R_RWS^RWR": sp.Matrix([[0, 0, -1], [-s, c, 0], [c, s, 0]]),
        "R_LWS^LWR": sp.Matrix([[0, 0, -1], [-s, -c, 0], [-c, s, 0]]),
        "R_RWPU^RWS": sp.Matrix([[-ca, 0, sa], [0, 1, 0], [-sa, 0, -ca]]),
        "R_RWPD^RWS": sp.Matrix([[ca, 0, sa], [0, 1, 0], [-sa, 0, ca]]),
        "R_LWPU^LWS": sp.Matrix([[ca, 0, sa], [0, 1, 0], [-sa, 0, ca]]),
        "R_LWPD^LWS": sp.Matrix([[-ca, 0, sa], [0, 1, 0], [-sa, 0, -ca]]),
    }


def table2_derived() -> dict[str, sp.Matrix]:
    return {
        "R_R^B": root_to_body(),
        "R_RWS^RWR": spar_to_root("R"),
        "R_LWS^LWR": spar_to_root("L"),
        "R_RWPU^RWS": planform_to_spar("R", "U"),
        "R_RWPD^RWS": planform_to_spar("R", "D"),
        "R_LWPU^LWS": planform_to_spar("L", "U"),
        "R_LWPD^LWS": planform_to_spar("L", "D"),
    }


# Table 1's stated sense of each frame axis, as a body-frame direction (for phi = 0 where it matters).
BODY = {"+x_B": (1, 0, 0), "-x_B": (-1, 0, 0), "+y_B": (0, 1, 0), "-y_B": (0, -1, 0),
        "+z_B": (0, 0, 1), "-z_B": (0, 0, -1)}

TABLE1_AXES = {
    # frame: [(axis index, stated sense as printed, body direction it means)]
    "RWS": [(0, "towards ventral side at phi_RW = 0", "+z_B"), (1, "proximal to distal along RW spar", "+y_B"),
            (2, "towards posterior of fuselage", "-x_B")],
    "LWS": [(0, "towards dorsal side at phi_LW = 0", "-z_B"), (1, "proximal to distal along LW spar", "-y_B"),
            (2, "towards posterior of fuselage", "-x_B")],
}


def table1_axis_checks() -> list[tuple[str, bool]]:
    """Each spar frame axis at phi = 0 against Table 1's stated sense, and each planform z axis against
    its stated anterior/posterior sense (its dominant component)."""
    results = []
    for frame, axes in TABLE1_AXES.items():
        rot = root_to_body() * spar_to_root(frame[0]).subs(phi, 0)
        for idx, text, body in axes:
            ok = list(rot[:, idx]) == list(BODY[body])
            results.append((f"{frame} axis {'xyz'[idx]}: {text}", ok))
    planform_z = {("R", "U"): "anterior", ("R", "D"): "posterior", ("L", "U"): "posterior", ("L", "D"): "anterior"}
    for (wing, stroke), sense in planform_z.items():
        z_in_body = (spar_to_root(wing) * planform_to_spar(wing, stroke))[:, 2].subs({phi: 0, alpha: sp.pi / 6})
        # anterior is +x_B; the planform z axis tilts by alpha from the x_B axis
        x_component = z_in_body[0]
        ok = (x_component > 0) == (sense == "anterior")
        results.append((f"{wing}WP{stroke} axis z: {sense}", bool(ok)))
    return results
