"""One symbol table for Schenato, Campolo & Sastry 2003: every symbol with its assumptions and unit.

Angles are in radians throughout (the paper's 45 degrees is pi/4); frequencies omega are in rad/s.
"""
from __future__ import annotations

import sympy as sp

from ..quantities import Quantity, SymbolTable

TABLE = SymbolTable()
_q = TABLE.define


# Rigid body (Eq 1) and its planar reduction (Eq 15)
t = _q("t", "s", "time (within the wingbeat: 0 <= t < T)", nonnegative=True)
m = _q("m", "kg", "insect body mass", positive=True)
c = _q("c", "1/s", "viscous damping per unit mass (Eq 1 writes the drag acceleration as -c v)", nonnegative=True)
g = _q("g", "m/s^2", "gravitational acceleration (the gravity vector is g z_f)", positive=True)
p_x, p_y, p_z = (_q(f"p_{k}", "m", f"{k} of the centre of mass in the fixed frame") for k in "xyz")
v_x, v_y, v_z = (_q(f"v_{k}", "m/s", f"{k} velocity of the centre of mass in the fixed frame") for k in "xyz")
omega_x, omega_y, omega_z = (_q(f"omega_{k}", "rad/s", f"body angular velocity, {k}_b component") for k in "xyz")
f_x, f_y, f_z = (_q(f"f_{k}", "N", f"aerodynamic force, {k}_b component") for k in "xyz")
tau_x, tau_y, tau_z = (_q(f"tau_{k}", "N m", f"aerodynamic torque about the centre of mass, {k}_b component")
                       for k in "xyz")
vartheta = _q("vartheta", "rad", "pitch angle of Eq 15 (right-handed about y_b in the derivation)")
J_xx = _q("J_xx", "kg m^2", "body inertia", positive=True)
J_yy = _q("J_yy", "kg m^2", "body inertia", positive=True)
J_zz = _q("J_zz", "kg m^2", "body inertia", positive=True)
J_xy = _q("J_xy", "kg m^2", "body product of inertia")
J_xz = _q("J_xz", "kg m^2", "body product of inertia")
J_yz = _q("J_yz", "kg m^2", "body product of inertia")
R_ENTRIES = tuple(tuple(_q(f"R_{i}{j}", "1", f"rotation body -> fixed, entry ({i}, {j})") for j in (1, 2, 3))
                  for i in (1, 2, 3))

# Delayed stall (Eqs 2-3, 5-6)
rho_a = _q("rho_a", "kg/m^3", "air density", positive=True)
C = _q("C", "1", "delayed-stall force coefficient (the paper: 3.5), C_D = C sin(alpha)", positive=True)
A_w = _q("A_w", "m^2", "wing area", positive=True)
L = _q("L", "m", "distance from the wing base to the centre of pressure", positive=True)
alpha = _q("alpha", "rad", "angle of attack, 0 < alpha < pi/2 (the paper: pi/4)", positive=True)
F = _q("F", "kg m", "lumped delayed-stall constant rho_a C A_w L^2 / 4 (force per (rad/s)^2)", positive=True)
phi = _q("phi", "rad", "stroke angle of one wing")
phidot = _q("phidot", "rad/s", "stroke rate of one wing")
phi_l = _q("phi_l", "rad", "left stroke angle")
phi_r = _q("phi_r", "rad", "right stroke angle")
phidot_l = _q("phidot_l", "rad/s", "left stroke rate")
phidot_r = _q("phidot_r", "rad/s", "right stroke rate")
sigma = _q("sigma", "1", "sign of the stroke rate, +1 or -1 (sigma^2 = 1)", nonzero=True)

# Triangle-wave kinematics (Eq 4)
T = _q("T", "s", "wingbeat period", positive=True)
A_0 = _q("A_0", "rad", "stroke amplitude: phi spans gamma A_0 +- A_0 (1 + kappa)", positive=True)
rho = _q("rho", "1", "downstroke fraction of the wingbeat, 0 < rho < 1", positive=True)
kappa = _q("kappa", "1", "relative amplitude change, kappa > -1")
gamma = _q("gamma", "1", "relative stroke offset")
Phi_a = _q("Phi_a", "rad", "half stroke amplitude A_0 (1 + kappa), positive", positive=True)
rho_l = _q("rho_l", "1", "left downstroke fraction", positive=True)
kappa_l = _q("kappa_l", "1", "left relative amplitude change")
gamma_l = _q("gamma_l", "1", "left relative offset")
rho_r = _q("rho_r", "1", "right downstroke fraction", positive=True)
kappa_r = _q("kappa_r", "1", "right relative amplitude change")
gamma_r = _q("gamma_r", "1", "right relative offset")

# Linearisation (Eqs 11-12)
f_0 = _q("f_0", "N", "Eq 12's force scale 32 F A_0^2 / T^2", positive=True)
tau_0 = _q("tau_0", "N m", "Eq 12's torque scale 32 F L A_0^3 / T^2", positive=True)
W = tuple(_q(f"w_{i}", "1", f"virtual input w_{i} of Eq 11") for i in range(1, 6))

# Thorax (Eqs 13-14, 20-21)
K_DC = _q("K_DC", "rad/V", "DC gain of the actuator-thorax-wing filter", positive=True)
omega_n = _q("omega_n", "rad/s", "resonant frequency (the paper: 2 pi 150)", positive=True)
Q = _q("Q", "1", "quality factor (the paper: 3)", positive=True)
s = sp.Symbol("s")  # Laplace variable (complex)
TABLE["s"] = Quantity(s, "rad/s", "Laplace variable")

# PWM drive (Eqs 16-19, Table I)
V_0 = _q("V_0", "V", "drive amplitude: v = +-V_0", positive=True)
d = _q("d", "1", "duty cycle, 0 < d < 1", positive=True)
omega_0 = _q("omega_0", "rad/s", "drive frequency; the drive period is 2 pi / omega_0", positive=True)
n = _q("n", "1", "harmonic number", integer=True, positive=True)

WINGS = ("l", "r")
# The six wing parameters of Eq 11, in the paper's order nu = (rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r)
INPUTS = (rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r)
# Lumped parameters, in the order of the C struct flapsym_schenato2003_params
PARAMS = (F, L, A_0, T, K_DC, omega_n, Q)
# Body wrench order of every wrench vector in this package
WRENCH_NAMES = ("f_x", "f_y", "f_z", "tau_x", "tau_y", "tau_z")
# Symmetric hover (Eq 11's linearisation point)
HOVER = {rho_l: sp.Rational(1, 2), rho_r: sp.Rational(1, 2), kappa_l: 0, kappa_r: 0, gamma_l: 0, gamma_r: 0}


def wing_inputs(wing: str) -> tuple[sp.Symbol, sp.Symbol, sp.Symbol]:
    """(rho, kappa, gamma) of one wing."""
    return (rho_l, kappa_l, gamma_l) if wing == "l" else (rho_r, kappa_r, gamma_r)


def wing_state(wing: str) -> tuple[sp.Symbol, sp.Symbol]:
    """(phi, phidot) of one wing."""
    return (phi_l, phidot_l) if wing == "l" else (phi_r, phidot_r)
