"""schenato2003 on NumPy arrays: Schenato, Campolo & Sastry 2003's delayed-stall model of a two-winged
vehicle driven by triangle-wave strokes, evaluated by the generated C library.

Every function broadcasts its inputs and checks them against the declared domains first (see
`flapsym.runtime.points`). Records are arrays with their fields along the last axis, in the C struct's order:
``p`` = (F, L, A_0, T, K_DC, omega_n, Q) and ``u`` = (rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r).
A `flapsym.Vehicle` may stand for ``p`` or ``geometry``.
"""
from __future__ import annotations

from flapsym.runtime.points import Paper

_PAPER = Paper("schenato2003")


@_PAPER.wrap
def params_from_geometry(geometry):
    """The lumped model p from the physical wing and drive (rho_a, C, A_w, L, A_0, T, K_DC, omega_n, Q)."""


@_PAPER.wrap
def stroke(p, rho, kappa, gamma, t):
    """Wing angle phi and rate phidot of one wing at times t: returns (phi, phidot)."""


@_PAPER.wrap
def instantaneous_wrench(p, u, t):
    """Instantaneous body-frame force and torque {f_x, f_y, f_z, tau_x, tau_y, tau_z} of both wings at times t."""


@_PAPER.wrap
def average_wrench(p, u):
    """Wingbeat-averaged body-frame force and torque {f_x, f_y, f_z, tau_x, tau_y, tau_z} of both wings."""


@_PAPER.wrap
def average_wrench_jacobian(p, u):
    """Jacobian of the wingbeat-averaged wrench by the six wing parameters u, shape (..., 6, 6)."""


@_PAPER.wrap
def input_map(p):
    """The hover input map B (5 x 6) and its pseudo-inverse B_pinv (6 x 5): returns (B, B_pinv)."""


@_PAPER.wrap
def hover_trim(p, m, g):
    """The hover period T at which symmetric flapping lifts m g, the trim input u and p at that period:
    returns (T, u, p_hover)."""


@_PAPER.wrap
def flight_dynamics(p, body, u, t, x):
    """State derivative of the flapping vehicle in flight at times t: x = (position, velocity, attitude
    quaternion body to fixed, body rates), driven by the instantaneous wrench."""


@_PAPER.wrap
def averaged_flight_dynamics(p, body, u, x):
    """State derivative of the averaged vehicle: the same rigid body driven by the cycle-averaged wrench."""


@_PAPER.wrap
def hover_linearisation(p, body):
    """The averaged dynamics linearised at hover (T the hover period; the entry T of p is not read):
    A_hover (12 x 12) and B_hover (12 x 6) of de/dt = A e + B du, e = (position, velocity, theta, body
    rates) with theta = 2 vec(q_hover* q), u the six wing parameters: returns (A_hover, B_hover)."""
