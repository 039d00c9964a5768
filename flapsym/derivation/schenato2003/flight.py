"""schenato2003's vehicle in flight: the rigid body of derivation/flight.py (Eq 1 with a quaternion
attitude, no damping) driven by the delayed-stall wrench of Eq 6 along the strokes of Eq 4, or by its
wingbeat average (Eqs 9-10). Hover attitude: the identity (z_b, the averaged lift, along z_f)."""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .. import flight
from . import model

HOVER_QUATERNION = (sp.Integer(1), sp.Integer(0), sp.Integer(0), sp.Integer(0))


@lru_cache(maxsize=None)
def instantaneous() -> sp.Matrix:
    """dx/dt at time t (t mod T; each wing switches from downstroke to upstroke at rho_w T)."""
    return flight.driven_by(model.periodic_wrench())


@lru_cache(maxsize=None)
def averaged() -> sp.Matrix:
    """dx/dt driven by the wingbeat-averaged wrench."""
    return flight.driven_by(model.average_wrench())


# ------------------------------------------------------------------------------------------- catalogue

def frozen_state_point(seed: str = "schenato2003-flight"):
    """A random admissible point, state and body; the kinks in one wingbeat (0, rho_l T, rho_r T, T)."""
    import random

    from . import sampling
    from .symbols import L, T, m, rho_l, rho_r

    rng = random.Random(seed)
    pt = sampling.point(rng)
    pt.update(flight.random_state(rng))
    pt.update(flight.random_body(rng, pt[m], pt[L]))
    period = pt[T]
    return pt, period, [0.0, pt[rho_l] * period, pt[rho_r] * period, period]


def catalogue_entries() -> list:
    from ..catalogue import Check, Entry, QUADRATURE_TOLERANCE, Quadrature, measured_text
    from .symbols import HOVER, T, t

    generic = flight.rigid_body_rhs()
    inst = Entry("flight_dynamics", "6-DOF flight dynamics driven by the instantaneous wrench", "definition",
                 derived=generic, checks=flight.rigid_body_checks(),
                 note="Eq 1 as derived (eq1) with a unit quaternion (body to fixed, Hamilton) in place of R, and "
                      "c = 0 (the vehicle file gives no damping); state (p, v, q, omega^b); (f, tau) the "
                      "instantaneous wrench of Eq 6 along the strokes of Eq 4 at t mod T.")
    pt, period, breaks = frozen_state_point()
    err = flight.frozen_state_average_error(instantaneous(), averaged(), t, pt, period, breaks)
    quad = Quadrature(points=24 * (len(set(breaks)) - 1), max_rel_error=err)
    rest = flight.hover_residual(averaged(), dict(HOVER), HOVER_QUATERNION).subs(T, model.hover_period())
    rest = rest.applyfunc(sp.simplify)
    avg = Entry("averaged_flight_dynamics", "6-DOF flight dynamics driven by the wingbeat-averaged wrench",
                "definition", derived=generic, quadrature=quad,
                checks=[Check("at a frozen state and inputs, the averaged dx/dt equals the time average of the "
                              "instantaneous dx/dt over one wingbeat",
                              quad.passed, f"Gauss-Legendre, 24 nodes on each of the pieces between 0, rho_l T, "
                                           f"rho_r T and T; relative to each row's largest instantaneous value, "
                                           f"within {QUADRATURE_TOLERANCE:.0e}", measured_text(err)),
                        Check("hover is an equilibrium of the averaged dynamics: dx/dt = 0 at rest, identity "
                              "attitude, symmetric hover inputs, T the hover period",
                              rest == sp.zeros(13, 1), "symbolic")],
                note="The same rigid body as flight_dynamics with (f, tau) the wingbeat average of Eqs 9-10.")
    return [inst, avg]
