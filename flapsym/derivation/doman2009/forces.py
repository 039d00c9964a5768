"""Forces, centres of pressure and moments in the body frame (Eqs 11-18, Tables 3-4)."""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import frames
from .symbols import alpha, k_D, k_L, offsets, phi, phidot, w, x_cp, y_cp

# Lift and drag magnitudes of one wing at one instant (Eq 6 gives them as k phidot^2); kept as symbols
# so that Table 3 and Eqs 15-18 read as in the paper.
Lift = sp.Symbol("L", nonnegative=True)
Drag = sp.Symbol("D", nonnegative=True)


def lift_direction(wing: str, stroke: str) -> sp.Matrix:
    """Unit vector of lift in the spar frame: perpendicular to the relative wind (which runs along x_WS
    in still air), on the side towards which the leading edge is pitched. Divided by sin(alpha) > 0."""
    x_planform = frames.planform_to_spar(wing, stroke)[:, 0]
    v = sp.Matrix([frames.motion_sign(wing, stroke), 0, 0])
    perp = x_planform - (x_planform.dot(v)) * v
    return (perp / sp.sin(alpha)).applyfunc(sp.simplify)


@lru_cache(maxsize=None)
def spar_force(wing: str, stroke: str) -> sp.Matrix:
    """F^WS: drag against the motion, lift perpendicular to it (Table 3, left column)."""
    v = sp.Matrix([frames.motion_sign(wing, stroke), 0, 0])
    return sp.ImmutableMatrix(-Drag * v + Lift * lift_direction(wing, stroke))


@lru_cache(maxsize=None)
def body_force(wing: str, stroke: str) -> sp.Matrix:
    """Eq 11: F^B = R_WR^B R_WS^WR F^WS (Table 3, right column)."""
    return sp.ImmutableMatrix((frames.root_to_body() * frames.spar_to_root(wing) * spar_force(wing, stroke)).applyfunc(sp.expand))


def root_offset(wing: str) -> sp.Matrix:
    """Eq 13: position of a wing's root hinge from the body origin."""
    dx, dz = offsets(wing)
    side = 1 if wing == "R" else -1
    return sp.Matrix([dx, side * w / 2, dz])


@lru_cache(maxsize=None)
def body_centre_of_pressure(wing: str, stroke: str) -> sp.Matrix:
    """Eq 12: r_cp^B = R_WR^B R_WS^WR R_WP^WS r_cp^WP + Delta r^B (Table 4)."""
    r_planform = sp.Matrix([x_cp, y_cp, 0])
    chain = frames.root_to_body() * frames.spar_to_root(wing) * frames.planform_to_spar(wing, stroke)
    return sp.ImmutableMatrix((chain * r_planform + root_offset(wing)).applyfunc(sp.expand))


@lru_cache(maxsize=None)
def body_moment(wing: str, stroke: str) -> sp.Matrix:
    """Eq 14: M^B = r_cp^B x F^B, simplified with sin^2 + cos^2 = 1 (Eqs 15-18)."""
    m = body_centre_of_pressure(wing, stroke).cross(body_force(wing, stroke))
    return sp.ImmutableMatrix(m.applyfunc(lambda e: sp.collect(sp.expand(sp.trigsimp(sp.expand(e))), [Lift, Drag])))


@lru_cache(maxsize=None)
def body_wrench(wing: str, stroke: str) -> sp.Matrix:
    """Instantaneous (X, Y, Z, L, M, N) of one wing on one stroke, with Eq 6's L = k_L phidot^2,
    D = k_D phidot^2 substituted: a function of phi and phidot only."""
    f = body_force(wing, stroke)
    mo = body_moment(wing, stroke)
    return sp.ImmutableMatrix(sp.Matrix.vstack(f, mo).subs({Lift: k_L * phidot**2, Drag: k_D * phidot**2}))


# ------------------------------------------------------------------------------------ the printed forms

def table3_printed() -> dict[tuple[str, str], tuple[sp.Matrix, sp.Matrix]]:
    """Table 3 as printed: (spar frame, body frame) per (wing, stroke)."""
    s, c = sp.sin(phi), sp.cos(phi)
    L, D = Lift, Drag
    return {
        ("R", "U"): (sp.Matrix([D, 0, -L]), sp.Matrix([L, -D * s, D * c])),
        ("R", "D"): (sp.Matrix([-D, 0, -L]), sp.Matrix([L, D * s, -D * c])),
        ("L", "U"): (sp.Matrix([-D, 0, -L]), sp.Matrix([L, D * s, D * c])),
        ("L", "D"): (sp.Matrix([D, 0, -L]), sp.Matrix([L, -D * s, -D * c])),
    }


def table4_printed() -> dict[tuple[str, str], sp.Matrix]:
    """Table 4 as printed."""
    s, c = sp.sin(phi), sp.cos(phi)
    sa, ca = sp.sin(alpha), sp.cos(alpha)
    x, y = x_cp, y_cp
    (dxr, dzr), (dxl, dzl) = offsets("R"), offsets("L")
    return {
        ("R", "U"): sp.Matrix([x * sa + dxr, x * s * ca + y * c + w / 2, -x * c * ca + y * s + dzr]),
        ("R", "D"): sp.Matrix([x * sa + dxr, -x * s * ca + y * c + w / 2, x * c * ca + y * s + dzr]),
        ("L", "U"): sp.Matrix([x * sa + dxl, -x * s * ca - y * c - w / 2, -x * c * ca + y * s + dzl]),
        ("L", "D"): sp.Matrix([x * sa + dxl, x * s * ca - y * c - w / 2, x * c * ca + y * s + dzl]),
    }


def moments_printed() -> dict[tuple[str, str], sp.Matrix]:
    """Eqs 15-18 as printed. Eq 18's extraction repeats a stray line before its first row
    ('[L_LWU cos(alpha) + D_LWU sin(alpha)] x_cp sin(phi)'); the best reading drops it."""
    s, c = sp.sin(phi), sp.cos(phi)
    sa, ca = sp.sin(alpha), sp.cos(alpha)
    x, y = x_cp, y_cp
    L, D = Lift, Drag
    out = {}
    for wing in ("R", "L"):
        dx, dz = offsets(wing)
        k = L * ca + D * sa
        if wing == "R":
            out[("R", "U")] = sp.Matrix([
                D * (y + w / 2 * c + dz * s),
                L * (y * s + dz) - D * dx * c - k * x * c,
                -D * dx * s - L * (w / 2 + y * c) - k * x * s,
            ])
            out[("R", "D")] = sp.Matrix([
                -D * (y + w / 2 * c + dz * s),
                L * (y * s + dz) + D * dx * c + k * x * c,
                D * dx * s - L * (w / 2 + y * c) + k * x * s,
            ])
        else:
            out[("L", "U")] = sp.Matrix([
                D * (-y - w / 2 * c - dz * s),
                L * (y * s + dz) - D * dx * c - k * x * c,
                D * dx * s + L * (w / 2 + y * c) + k * x * s,
            ])
            out[("L", "D")] = sp.Matrix([
                D * (y + w / 2 * c + dz * s),
                L * (y * s + dz) + D * dx * c + k * x * c,
                -D * dx * s + L * (w / 2 + y * c) - k * x * s,
            ])
    return out
