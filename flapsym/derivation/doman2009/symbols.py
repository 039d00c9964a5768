"""One symbol table for Doman, Oppenheimer & Sigthorsson 2009: every symbol with its assumptions and unit."""
from __future__ import annotations

import sympy as sp

from ..quantities import SymbolTable

TABLE = SymbolTable()
_q = TABLE.define


# Planform (Eqs 1-10, Fig. 4)
R = _q("R", "m", "wing length, root hinge to tip", positive=True)
b = _q("b", "m", "span station of the wing break (maximum chord), 0 < b < R", positive=True)
c = _q("c", "m", "maximum chord, at the break", positive=True)
y_WP = _q("y_WP", "m", "span station along the spar in a planform frame", nonnegative=True)
rho = _q("rho", "kg/m^3", "air density", positive=True)

# Angle of attack: the model's alpha is in radians; Eq 7's fits take degrees (alpha_deg = 180 alpha / pi).
alpha = _q("alpha", "rad", "wing angle of attack, held by the passive hinge stop, 0 < alpha < pi/2", positive=True)
alpha_deg = _q("alpha_deg", "deg", "the same angle in degrees, as Eq 7's fits take it", positive=True)
C_L = _q("C_L", "1", "lift coefficient")
C_D = _q("C_D", "1", "drag coefficient")
I_A = _q("I_A", "m^4", "planform area moment of inertia about the root, int y^2 c(y) dy", positive=True)

# Lumped model (Eq 5, Eqs 8-10), the fields of the generated parameter structs
k_L = _q("k_L", "kg m", "lumped lift constant, rho/2 C_L I_A", positive=True)
k_D = _q("k_D", "kg m", "lumped drag constant, rho/2 C_D I_A", positive=True)
x_cp = _q("x_cp", "m", "chordwise centre of pressure in the planform frame (negative: behind the spar)")
y_cp = _q("y_cp", "m", "spanwise centre of pressure in the planform frame", positive=True)
w = _q("w", "m", "fuselage width between the two root hinges", positive=True)
dx_R = _q("dx_R", "m", "x_B offset of the right root hinge from the body origin")
dz_R = _q("dz_R", "m", "z_B offset of the right root hinge from the body origin")
dx_L = _q("dx_L", "m", "x_B offset of the left root hinge from the body origin")
dz_L = _q("dz_L", "m", "z_B offset of the left root hinge from the body origin")
A = _q("A", "rad", "stroke amplitude (the paper: 1 rad)", positive=True)
eta = _q("eta", "rad", "stroke bias (the paper: 0)")

# Wing kinematics (Eqs 19-27)
t = _q("t", "s", "time since the start of the current wingbeat", nonnegative=True)
omega = _q("omega", "rad/s", "fundamental flapping frequency of one wing", positive=True)
delta = _q("delta", "rad/s", "split-cycle parameter, -omega/2 < delta < omega/2")
sigma = _q("sigma", "rad/s", "downstroke frequency shift, Eq 23")
xi = _q("xi", "rad", "downstroke phase shift, Eq 24")
theta = _q("theta", "rad", "wing phase: (omega - delta) t on the upstroke, (omega + sigma) t + xi on the downstroke")
u = _q("u", "1", "cos(theta), the variable that turns the Bessel integrals into Meijer-G form")
phi = _q("phi", "rad", "wing angle in the stroke plane, positive towards the ventral side")
phidot = _q("phidot", "rad/s", "wing angular rate in the stroke plane")
Omega = _q("Omega", "rad/s", "oscillator frequency of one half-stroke", positive=True)

# Both wings' inputs (Sec. VI): u = (omega_L, delta_L, omega_R, delta_R)
omega_L = _q("omega_L", "rad/s", "left wing fundamental frequency", positive=True)
delta_L = _q("delta_L", "rad/s", "left wing split-cycle parameter")
omega_R = _q("omega_R", "rad/s", "right wing fundamental frequency", positive=True)
delta_R = _q("delta_R", "rad/s", "right wing split-cycle parameter")
# In flight each wing starts its wingbeats at its own times (its frequency changes only there)
t0_L = _q("t0_L", "s", "start of the left wing's current wingbeat (its phase origin), t0_L <= t")
t0_R = _q("t0_R", "s", "start of the right wing's current wingbeat (its phase origin), t0_R <= t")

# Hover and allocation
m = _q("m", "kg", "vehicle mass", positive=True)
g = _q("g", "m/s^2", "gravitational acceleration", positive=True)
omega_0 = _q("omega_0", "rad/s", "hover frequency: total cycle-averaged lift equals weight", positive=True)
zeta = _q("zeta", "m", "bob-weight shift of the centre of gravity along z_B (ventral positive)")

PARAMS = (k_L, k_D, x_cp, y_cp, alpha, w, dx_R, dz_R, dx_L, dz_L, A, eta)
INPUTS = (omega_L, delta_L, omega_R, delta_R)
WRENCH_NAMES = ("X", "Y", "Z", "L", "M", "N")
WINGS = ("R", "L")
STROKES = ("U", "D")


def wingbeat_origin(wing: str) -> sp.Symbol:
    """The time the wing's current wingbeat started (flight: each wing's own phase origin)."""
    return {"L": t0_L, "R": t0_R}[wing]


def offsets(wing: str) -> tuple[sp.Symbol, sp.Symbol]:
    """(dx, dz) of a wing's root hinge; its y offset is +-w/2 (Eq 13)."""
    return (dx_R, dz_R) if wing == "R" else (dx_L, dz_L)


def inputs(wing: str) -> tuple[sp.Symbol, sp.Symbol]:
    """(omega, delta) of one wing."""
    return (omega_R, delta_R) if wing == "R" else (omega_L, delta_L)
