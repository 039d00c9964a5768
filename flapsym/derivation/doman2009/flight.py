"""doman2009's vehicle in flight: the rigid body of derivation/flight.py driven by the blade-element wrench
(instantaneous, each wing at its own period) or by its cycle average, with the bob-weight.

The bob-weight moves the centre of gravity by zeta along z_B (allocation.py). Moments about the displaced
centre are the moments about the old one minus (zeta z_B) x F: (L + zeta Y, M - zeta X, N). The allocation
writes the same shift as both hinge offsets dz lowered by zeta; the catalogue proves the two equal. The
shift of the inertia by the bob-weight's own mass is not modelled (the vehicle file gives J about the
centre of gravity).

Hover attitude: x_B (the lift) points up, y_B stays along y_f, so z_B (ventral) = x_B x y_B = -x_f:
R = rot_y(-pi/2), q = (cos(pi/4), 0, -sin(pi/4), 0).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from .. import flight
from . import allocation, forces, model
from .symbols import INPUTS, STROKES, WINGS, dz_L, dz_R, zeta

FLIGHT_INPUTS = INPUTS + (zeta,)
HOVER_QUATERNION = (sp.sqrt(2) / 2, sp.Integer(0), -sp.sqrt(2) / 2, sp.Integer(0))


def about_displaced_centre(wrench) -> sp.Matrix:
    """(X, Y, Z, L, M, N) about the centre of gravity moved by zeta along z_B."""
    X, Y, Z, L, M, N = list(wrench)
    return sp.Matrix([X, Y, Z, L + zeta * Y, M - zeta * X, N])


def hinge_shift_residual(wrench) -> sp.Matrix:
    """about_displaced_centre(W) - W with dz_R, dz_L lowered by zeta: zero proves the moment shift is
    the allocation's bob-weight."""
    shifted = sp.Matrix(wrench).xreplace({dz_R: dz_R - zeta, dz_L: dz_L - zeta})
    return (about_displaced_centre(wrench) - shifted).applyfunc(lambda e: sp.cancel(sp.expand(e)))


def bob_weight_residuals() -> tuple[sp.Matrix, sp.Matrix]:
    """(each wing's half-stroke wrench in (phi, phidot), the cycle average): the moment shift against
    the hinge offsets lowered by zeta. Both zero."""
    pieces = sp.Matrix.vstack(*[hinge_shift_residual(forces.body_wrench(w, k)) for w in WINGS for k in STROKES])
    return pieces, hinge_shift_residual(model.average_wrench())


@lru_cache(maxsize=None)
def instantaneous() -> sp.Matrix:
    """dx/dt of the flapping vehicle at time t: each wing's wrench at (t - t0_W) mod its own period, its
    phase counted from the start t0_W of its current wingbeat."""
    return flight.driven_by(about_displaced_centre(model.wingbeat_wrench()))


@lru_cache(maxsize=None)
def averaged() -> sp.Matrix:
    """dx/dt of the averaged vehicle: the rigid body driven by the cycle-averaged wrench."""
    return flight.driven_by(about_displaced_centre(model.average_wrench()))


def bob_weight_wrench_average() -> sp.Matrix:
    """The allocation's averaged wrench with the bob-weight (hinge offsets lowered by zeta)."""
    return allocation.wrench_with_bob_weight()


# ------------------------------------------------------------------------------------------- catalogue

def frozen_state_point(seed: str = "doman2009-flight"):
    """A random admissible point with the wings at commensurate frequencies (omega_R = 4/3 omega_L, so the
    common period is 3 of the left wing's wingbeats), each wing's wingbeat origin a random fraction of its
    wingbeat before t = 0, a random state, body and bob-weight shift; and the kinks within that period
    (each wing's reversals and wingbeat ends)."""
    import math
    import random

    from . import sampling, split_cycle
    from .symbols import R, delta_L, delta_R, inputs, m, omega_L, omega_R, wingbeat_origin

    rng = random.Random(seed)
    pt = sampling.point(rng)
    pt.update(flight.random_state(rng))
    pt.update(flight.random_body(rng, pt[m], pt[R]))
    pt[omega_R] = pt[omega_L] * 4 / 3
    pt[delta_R] = rng.uniform(-0.45, 0.45) * pt[omega_R]
    pt[delta_L] = rng.uniform(-0.45, 0.45) * pt[omega_L]
    period = 3 * 2 * math.pi / pt[omega_L]
    breaks = []
    for wing in ("L", "R"):
        om, de = inputs(wing)
        beat = 2 * math.pi / pt[om]
        origin = pt[wingbeat_origin(wing)] = -rng.uniform(0.0, 1.0) * beat
        t1 = float(split_cycle.upstroke_end(om, de).xreplace({om: pt[om], de: pt[de]}))
        breaks += [origin + k * beat + d for k in range(round(period / beat) + 2) for d in (0.0, t1)]
    return pt, period, breaks


def catalogue_entries() -> list:
    from ..catalogue import Check, Entry, QUADRATURE_TOLERANCE, Quadrature, measured_text
    from .symbols import dx_L, dx_R, eta, omega_0, t

    pieces, average = bob_weight_residuals()
    shift = Check("bob-weight: (L + zeta Y, M - zeta X, N) equals the wrench with both hinge offsets dz lowered "
                  "by zeta (the allocation's model), for every half-stroke of either wing and for the average",
                  pieces == sp.zeros(*pieces.shape) and average == sp.zeros(6, 1), "symbolic")
    generic = flight.driven_by(about_displaced_centre(flight.FORCE + flight.TORQUE))
    inst = Entry("flight_dynamics", "6-DOF flight dynamics driven by the instantaneous wrench", "definition",
                 derived=generic, checks=flight.rigid_body_checks() + [shift],
                 note="Not in the paper (its Part II holds the dynamics). Schenato 2003's Eq 1 with a unit "
                      "quaternion (body to fixed, Hamilton) for R, no damping, fixed z_f up; state (p, v, q, "
                      "omega^b); (f_x, ..., tau_z) = (X, Y, Z, L + zeta Y, M - zeta X, N) of the instantaneous "
                      "wrench of both wings, each at (t - t0_W) mod its own period 2 pi / omega_W, t0_W the "
                      "start of its current wingbeat (a wing's inputs change there). The bob-weight's zeta "
                      "is the fifth input; the inertia is taken about the centre of gravity.")
    pt, period, breaks = frozen_state_point()
    err = flight.frozen_state_average_error(instantaneous(), averaged(), t, pt, period, breaks)
    quad = Quadrature(points=24 * len(set(breaks)), max_rel_error=err)
    hover = {**{q: omega_0 for q in (INPUTS[0], INPUTS[2])}, INPUTS[1]: 0, INPUTS[3]: 0, zeta: 0,
             dx_L: 0, dx_R: 0, dz_L: 0, dz_R: 0, eta: 0}
    rest = flight.hover_residual(averaged(), hover, HOVER_QUATERNION).subs(omega_0, allocation.hover_frequency())
    rest = rest.applyfunc(sp.simplify)
    avg = Entry("averaged_flight_dynamics", "6-DOF flight dynamics driven by the cycle-averaged wrench", "definition",
                derived=generic, quadrature=quad,
                checks=[Check("at a frozen state and inputs (omega_R = 4/3 omega_L, random split cycles, zeta), the "
                              "averaged dx/dt equals the time average of the instantaneous dx/dt over the common "
                              "period (3 left wingbeats), each wing's wingbeat origin t0_W at random",
                              quad.passed, f"Gauss-Legendre, 24 nodes per smooth piece between kinks; relative "
                                           f"to each row's largest instantaneous value, within {QUADRATURE_TOLERANCE:.0e}",
                              measured_text(err)),
                        Check("hover is an equilibrium of the averaged dynamics: dx/dt = 0 at rest, attitude "
                              "q = (cos(pi/4), 0, -sin(pi/4), 0) (x_B up), omega_L = omega_R = omega_0, delta = 0, "
                              "zeta = 0, hinges level with and beside the centre of gravity (dx = dz = 0), eta = 0",
                              rest == sp.zeros(13, 1), "symbolic")],
                note="The same rigid body as flight_dynamics with (X, ..., N) the cycle-averaged wrench (Eqs 40-68) "
                     "about the displaced centre of gravity.")
    return [inst, avg]
