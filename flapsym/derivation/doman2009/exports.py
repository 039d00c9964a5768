"""What doman2009 exports, declared once for every backend (C, CasADi, the report, the Python checks):
each function's inputs with units and domains, its outputs, and the model expression behind each."""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from ..exports import (
    FINITE, POSITIVE, Component, Domain, Export, Output, PaperExports, Quantity, Record, record_input,
    scalar_input, vector_input,
)
from .. import flight as rigid
from ..hover_control import LINEARISATION_NOTES, linearisation_outputs
from . import allocation, flight, model
from . import symbols as s
from .description import MODEL

PAPER = "doman2009"
CITATION = MODEL.citation

# J1 of the stroke amplitude is evaluated by its power series in every backend, exact to double
# precision up to 3 rad; J1's first zero is at 3.8317
A_MAX = sp.Integer(3)
HALF_PI = sp.pi / 2
SPLIT = "the split cycle needs |delta| < omega/2"
DOMAINS = {
    s.k_L: POSITIVE, s.k_D: POSITIVE, s.y_cp: POSITIVE, s.w: POSITIVE,
    s.alpha: Domain(sp.Integer(0), HALF_PI, why="the passive hinge stop holds 0 < alpha < pi/2"),
    s.A: Domain(sp.Integer(0), A_MAX, hi_closed=True,
                why="J1(A) is evaluated by a series valid to full precision for A <= 3 rad, where J1 > 0"),
    s.eta: Domain(-HALF_PI, HALF_PI, why="cos(eta) > 0 keeps the allocation matrix invertible"),
    s.R: POSITIVE, s.b: Domain(sp.Integer(0), s.R, why="the wing break lies between root and tip"),
    s.c: POSITIVE, s.rho: POSITIVE, s.m: POSITIVE, s.g: POSITIVE, s.omega_0: POSITIVE,
    s.omega: POSITIVE, s.omega_L: POSITIVE, s.omega_R: POSITIVE,
    s.delta: Domain(-s.omega / 2, s.omega / 2, why=SPLIT),
    s.delta_L: Domain(-s.omega_L / 2, s.omega_L / 2, why=SPLIT),
    s.delta_R: Domain(-s.omega_R / 2, s.omega_R / 2, why=SPLIT),
}
MEANINGS = {s.t: "time; reduced modulo each wing's period 2 pi / omega"}


def quantity(sym: sp.Symbol) -> Quantity:
    entry = s.TABLE[sym.name]
    return Quantity(sym, entry.unit, MEANINGS.get(sym, entry.meaning), DOMAINS.get(sym, FINITE))


def components(symbols) -> tuple[Component, ...]:
    return tuple(Component(q.name, s.TABLE[q.name].unit) for q in symbols)


PARAMS = Record("params", "the lumped model (Eqs 5-10, 13, and the stroke amplitude and bias)",
                tuple(quantity(q) for q in model.PARAMS))
GEOMETRY_FIELDS = (s.R, s.b, s.c, s.alpha, s.rho, s.w, s.dx_R, s.dz_R, s.dx_L, s.dz_L, s.A, s.eta)
GEOMETRY = Record("geometry", "the physical wing and vehicle geometry (Fig. 4, Eq 13)",
                  tuple(quantity(q) for q in GEOMETRY_FIELDS))

P = record_input("p", PARAMS)
U = vector_input("u", (quantity(q) for q in model.INPUTS), "wing inputs {omega_L, delta_L, omega_R, delta_R}")
T = scalar_input(quantity(s.t))
_UNITS = {"X": "N", "Y": "N", "Z": "N", "L": "N m", "M": "N m", "N": "N m"}
WRENCH = tuple(Component(n, _UNITS[n]) for n in s.WRENCH_NAMES)
ALLOCATED = tuple(Component(n, _UNITS[n]) for n in allocation.ALLOCATED_OUTPUTS)
U_COMPONENTS = components(model.INPUTS)
ALLOCATION_INPUTS = components(allocation.ALLOCATION_INPUTS)


FLIGHT_U = vector_input("u", (quantity(q) for q in flight.FLIGHT_INPUTS),
                        "wing inputs and bob-weight {omega_L, delta_L, omega_R, delta_R, zeta}")
BODY = record_input("body", rigid.BODY)
STATE = vector_input("x", rigid.STATE_QUANTITIES, "state {p_x, p_y, p_z, v_x, v_y, v_z, q_w, q_x, q_y, q_z, "
                     "omega_x, omega_y, omega_z}")
XDOT = rigid.state_rate_components()
# each wing's phase origin: the start of its current wingbeat, at or before t (the simulator passes the
# latest start, so each wing's phase stays within one wingbeat)
_ORIGIN = Domain(hi=s.t, hi_closed=True, why="a wing's current wingbeat starts at or before t")
WINGBEAT_ORIGINS = tuple(scalar_input(Quantity(q, "s", s.TABLE[q.name].meaning, _ORIGIN)) for q in (s.t0_L, s.t0_R))
FLIGHT_T = scalar_input(Quantity(s.t, "s", "time; each wing's phase is (t - t0_W) mod 2 pi / omega_W"))
FLIGHT_NOTES = ("State: position and velocity of the centre of gravity in a fixed frame with z_f up, the attitude "
                "quaternion (body to fixed; any q != 0, R(q) is normalised by |q|^2) and the body rates. Hover "
                "attitude q = (cos(pi/4), 0, -sin(pi/4), 0): x_B, the lift, up.",
                "The wrench is taken about the centre of gravity moved by zeta along z_B: (X, Y, Z, L + zeta Y, "
                "M - zeta X, N).")


def _params_from_geometry() -> sp.Matrix:
    lumped = model.lumped_from_geometry()
    return sp.Matrix([lumped.get(q, q) for q in model.PARAMS])


def _periodic_stroke() -> sp.Matrix:
    """(phi, phidot) at any t: the stroke repeats with the period 2 pi / omega."""
    reduced = sp.Mod(s.t, 2 * sp.pi / s.omega, evaluate=False)
    return sp.Matrix([e.xreplace({s.t: reduced}) for e in model.stroke()])


def _hover_inputs() -> sp.Matrix:
    """u at hover: both wings at omega_0, no split cycle (allocation.HOVER), omega_0 from m g."""
    return sp.Matrix([allocation.HOVER[q] for q in model.INPUTS]).subs(s.omega_0, model.hover_frequency())


@lru_cache(maxsize=None)
def exports() -> PaperExports:
    return PaperExports(
        PAPER, CITATION,
        "Blade-element aerodynamics of a flapping-wing vehicle with split-cycle frequency modulation: "
        "instantaneous and cycle-averaged wrench, control derivatives and hover allocation.",
        (PARAMS, GEOMETRY, rigid.BODY),
        (
            Export("params_from_geometry", "Lumped model from the physical wing geometry.",
                   "Eqs 3-5 (k_L, k_D, with the planform's I_A), Eq 7 (Sane & Dickinson C_L, C_D; alpha in "
                   "degrees inside the fits), Eqs 8-9 (centre of pressure; Eq 9 as derived, see the "
                   "catalogue's erratum)",
                   (record_input("geometry", GEOMETRY),),
                   (Output("p", _params_from_geometry, "the lumped model", components(model.PARAMS),
                           kind="record", record=PARAMS),),
                   notes=("alpha, w, the hinge offsets, A and eta are copied unchanged.",)),
            Export("stroke", "Wing angle and rate of one wing at time t (t taken modulo the period 2 pi / omega).",
                   "Eqs 21-27 (split-cycle stroke), generalised to phi = A cos(theta) + eta",
                   (P, scalar_input(quantity(s.omega)), scalar_input(quantity(s.delta)), T),
                   (Output("phi", lambda: _periodic_stroke()[0], "wing angle, positive towards the ventral side",
                           (Component("phi", "rad"),), kind="scalar"),
                    Output("phidot", lambda: _periodic_stroke()[1], "wing angular rate",
                           (Component("phidot", "rad/s"),), kind="scalar")),
                   notes=("Upstroke for 0 <= t < pi / (omega - delta), downstroke until 2 pi / omega.",)),
            Export("instantaneous_wrench", "Instantaneous body-frame forces and moments of both wings at time t.",
                   "Eq 6 (L = k_L phidot^2, D = k_D phidot^2), Eqs 11-18 and Tables 3-4 (body-frame forces "
                   "and moments, both wings, both strokes), Eqs 21-27 (the stroke)",
                   (P, U, T),
                   (Output("wrench", model.periodic_wrench, "{X, Y, Z, L, M, N}", WRENCH),),
                   notes=("t is reduced modulo each wing's own period 2 pi / omega_W: both wings start an "
                          "upstroke at t = 0 and run at their own frequencies.",)),
            Export("average_wrench", "Cycle-averaged body-frame forces and moments of both wings.",
                   "Eqs 28-29, closed forms Eqs 40-68 (generalised to A and eta; Eq 68 as derived, see the "
                   "catalogue's erratum)",
                   (P, U),
                   (Output("wrench", model.average_wrench, "{X, Y, Z, L, M, N}", WRENCH),)),
            Export("average_wrench_jacobian",
                   "Jacobian of the cycle-averaged wrench by the wing inputs, at any admissible operating point.",
                   "Eqs 30-33 (read as partial derivatives), at any u rather than at hover only",
                   (P, U),
                   (Output("dwrench_du", model.average_wrench_jacobian,
                           "d{X, Y, Z, L, M, N}/d{omega_L, delta_L, omega_R, delta_R}, 6 x 4 row-major",
                           WRENCH, U_COMPONENTS),),
                   notes=("Row i, column j at dwrench_du[4*i + j].",)),
            Export("hover_trim",
                   "Hover trim: the flapping frequency at which both wings at delta = 0 lift the weight m g, "
                   "and the trim input.",
                   "Eqs 43-44 (averaged lift of both wings) set equal to m g (catalogue entry hover_trim)",
                   (P, scalar_input(quantity(s.m)), scalar_input(quantity(s.g))),
                   (Output("omega_0", model.hover_frequency, "hover frequency", (Component("omega_0", "rad/s"),),
                           kind="scalar"),
                    Output("u", _hover_inputs, "the trim input {omega_0, 0, omega_0, 0}", U_COMPONENTS))),
            Export("allocation", "Hover control effectiveness matrix E and its inverse.",
                   "Eqs 30-33 at hover (omega = omega_0, delta = 0) with the bob-weight column (catalogue "
                   "entries allocation, allocation_inverse)",
                   (P, scalar_input(quantity(s.omega_0))),
                   (Output("E", lambda: model.allocation_matrices()[0],
                           "d{X, Z, L, M, N}/d{omega_L, delta_L, omega_R, delta_R, zeta}, 5 x 5 row-major",
                           ALLOCATED, ALLOCATION_INPUTS),
                    Output("E_inv", lambda: model.allocation_matrices()[1],
                           "E^-1: {X, Z, L, M, N} -> {omega_L, delta_L, omega_R, delta_R, zeta}, 5 x 5 row-major",
                           ALLOCATION_INPUTS, ALLOCATED)),
                   notes=("zeta is the bob-weight shift of the centre of gravity along z_B (ventral positive).",)),
            Export("flight_dynamics", "State derivative of the flapping vehicle in flight at time t.",
                   "Schenato 2003 Eq 1 with a quaternion attitude (catalogue entry flight_dynamics), driven by "
                   "the instantaneous wrench (Eqs 11-27) about the bob-weight's centre of gravity",
                   (P, BODY, FLIGHT_U, *WINGBEAT_ORIGINS, FLIGHT_T, STATE),
                   (Output("xdot", flight.instantaneous, "d/dt of the state", XDOT),),
                   notes=FLIGHT_NOTES + ("Each wing's phase is (t - t0_W) mod its own period 2 pi / omega_W, "
                                         "t0_W <= t the start of its current wingbeat: the wings run at their own "
                                         "frequencies, so each starts its wingbeats (where its inputs change) at "
                                         "its own times. At a stroke reversal the right-hand side is continuous "
                                         "but not smooth: integrate between reversals.",), unit="flight"),
            Export("averaged_flight_dynamics", "State derivative of the averaged vehicle.",
                   "Schenato 2003 Eq 1 with a quaternion attitude (catalogue entry averaged_flight_dynamics), "
                   "driven by the cycle-averaged wrench (Eqs 40-68) about the bob-weight's centre of gravity",
                   (P, BODY, FLIGHT_U, STATE),
                   (Output("xdot", flight.averaged, "d/dt of the state", XDOT),),
                   notes=FLIGHT_NOTES, unit="flight"),
            Export("hover_linearisation",
                   "The averaged dynamics linearised at hover: A and B of de/dt = A e + B du (continuous).",
                   "Schenato 2003 Eq 1 with a quaternion attitude driven by the cycle-averaged wrench (Eqs 40-68), "
                   "differentiated at rest at the hover attitude and the trim of hover_trim with zeta = 0 "
                   "(catalogue entry hover_linearisation)",
                   (P, BODY),
                   linearisation_outputs(flight.averaged, flight.FLIGHT_INPUTS,
                                         lambda: [*_hover_inputs(), sp.Integer(0)], flight.HOVER_QUATERNION,
                                         components(flight.FLIGHT_INPUTS)),
                   notes=FLIGHT_NOTES[:1] + LINEARISATION_NOTES, unit="flight"),
        ),
        notes=("Body axes: x_B anterior, normal to the stroke plane (vertical at hover, so X is the lift), "
               "y_B towards the right wing, z_B ventral; wrench order {X, Y, Z, L, M, N}.",
               "Wing inputs u = {omega_L, delta_L, omega_R, delta_R}: frequency and split-cycle parameter.",),
    )
