"""The triangle-wave stroke of Eq 4: its two half-stroke lines, their continuity and rates, and the
rotation angle psi."""
from __future__ import annotations

import sympy as sp

from .. import printed, triangle_wave
from .. import symbols as s
from ...catalogue import Catalogue, define
from .common import check, cmp, zero


def add(cat: Catalogue) -> None:
    hs = triangle_wave.half_strokes()
    derived = sp.Matrix([hs["down"]["phi"], hs["up"]["phi"]])
    e = cmp(cat, "eq4", "Triangle-wave stroke angle (downstroke line, upstroke line)", printed.eq4(), derived,
            readable=False,
            note="Derived from constant rates, the downstroke lasting rho T from gamma A_0 + A_0 (1 + kappa) to "
                 "gamma A_0 - A_0 (1 + kappa), and the return in (1 - rho) T. The extraction adds a stray case "
                 "'0, 0 <= t <= T' to phi (the theta = 0 line run into it); the best reading drops it.")
    top, bottom = triangle_wave.extremes()
    e.checks.append(check("phi(0) = phi(T) = top, phi(rho T) = bottom (continuous, periodic)", zero(sp.Matrix([
        hs["down"]["phi"].subs(s.t, 0) - top, hs["down"]["phi"].subs(s.t, s.rho * s.T) - bottom,
        hs["up"]["phi"].subs(s.t, s.rho * s.T) - bottom, hs["up"]["phi"].subs(s.t, s.T) - top]))))
    e.checks.append(check("downstroke rate < 0, upstroke rate > 0 (for kappa > -1, 0 < rho < 1)",
                          triangle_wave.rate_signs() == {"down": -1, "up": 1}))
    cat.add(define("eq4_rotation", "Rotation and deviation angles psi(t) = 45 deg sign(rho T - t), theta = 0",
                   sp.Matrix([triangle_wave.rotation_angle(), 0]),
                   note="Definitions; psi fixes the chord's pitch on each half-stroke (see eq2's checks)."))
