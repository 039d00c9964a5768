"""doman2009 on NumPy arrays: Doman, Oppenheimer & Sigthorsson 2009's blade-element model of a
two-winged, split-cycle flapping vehicle, evaluated by the generated C library.

Every function broadcasts its inputs and checks them against the declared domains first (see
`flapsym.runtime.points`). Records are arrays with their fields along the last axis, in the C struct's order:
``p`` = (k_L, k_D, x_cp, y_cp, alpha, w, dx_R, dz_R, dx_L, dz_L, A, eta) and ``u`` = (omega_L, delta_L,
omega_R, delta_R). A `flapsym.Vehicle` may stand for ``p`` or ``geometry``.

>>> import flapsym, flapsym.doman2009 as d
>>> p = flapsym.Vehicle.shipped("robofly").params()
>>> d.average_wrench(p, [384.0, 0.0, 384.0, 0.0]).shape
(6,)
"""
from __future__ import annotations

from flapsym.runtime.points import Paper

_PAPER = Paper("doman2009")


@_PAPER.wrap
def params_from_geometry(geometry):
    """The lumped model p from the physical wing geometry (R, b, c, alpha, rho, w, dx_R, dz_R, dx_L, dz_L,
    A, eta)."""


@_PAPER.wrap
def stroke(p, omega, delta, t):
    """Wing angle phi and rate phidot of one wing at times t: returns (phi, phidot)."""


@_PAPER.wrap
def instantaneous_wrench(p, u, t):
    """Instantaneous body-frame forces and moments {X, Y, Z, L, M, N} of both wings at times t."""


@_PAPER.wrap
def average_wrench(p, u):
    """Cycle-averaged body-frame forces and moments {X, Y, Z, L, M, N} of both wings."""


@_PAPER.wrap
def average_wrench_jacobian(p, u):
    """Jacobian of the cycle-averaged wrench by the wing inputs u, shape (..., 6, 4)."""


@_PAPER.wrap
def hover_trim(p, m, g):
    """Hover frequency omega_0 at which both wings at delta = 0 lift m g, and the trim input u: returns
    (omega_0, u)."""


@_PAPER.wrap
def allocation(p, omega_0):
    """The hover control effectiveness matrix E (5 x 5, with the bob-weight column) and its inverse:
    returns (E, E_inv)."""


@_PAPER.wrap
def flight_dynamics(p, body, u, t0_L, t0_R, t, x):
    """State derivative of the flapping vehicle in flight at times t: x = (position, velocity, attitude
    quaternion body to fixed, body rates), driven by the instantaneous wrench, each wing's phase counted
    from the start t0_L, t0_R <= t of its current wingbeat."""


@_PAPER.wrap
def averaged_flight_dynamics(p, body, u, x):
    """State derivative of the averaged vehicle: the same rigid body driven by the cycle-averaged wrench."""


@_PAPER.wrap
def hover_linearisation(p, body):
    """The averaged dynamics linearised at hover: A_hover (12 x 12) and B_hover (12 x 5) of
    de/dt = A e + B du, e = (position, velocity, theta, body rates) with theta = 2 vec(q_hover* q), u the
    wing inputs and bob-weight (omega_L, delta_L, omega_R, delta_R, zeta): returns (A_hover, B_hover)."""
