"""What schenato2003 exports, declared once for every backend (C, CasADi, the report, the Python checks):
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
from . import delayed_stall, flight, model
from . import symbols as s
from .description import MODEL

PAPER = "schenato2003"
CITATION = MODEL.citation

RHO = Domain(sp.Integer(0), sp.Integer(1), why="a downstroke and an upstroke both take part of the wingbeat")
KAPPA = Domain(sp.Integer(-1), None, why="the stroke amplitude A_0 (1 + kappa) is positive")
DOMAINS = {
    s.F: POSITIVE, s.L: POSITIVE, s.T: POSITIVE, s.K_DC: POSITIVE, s.omega_n: POSITIVE, s.Q: POSITIVE,
    s.m: POSITIVE, s.g: POSITIVE, s.rho_a: POSITIVE, s.C: POSITIVE, s.A_w: POSITIVE,
    # below pi/2 the nominal stroke stays within a quarter turn either side, and B keeps full rank
    # (it loses it where A_0 cos A_0 + sin A_0 = 0, near 2.03 rad)
    s.A_0: Domain(sp.Integer(0), sp.pi / 2, hi_closed=True,
                  why="the nominal stroke spans at most a quarter turn either side; B has full rank there"),
    s.rho: RHO, s.rho_l: RHO, s.rho_r: RHO, s.kappa: KAPPA, s.kappa_l: KAPPA, s.kappa_r: KAPPA,
}
MEANINGS = {s.t: "time; reduced modulo the wingbeat period T", s.kappa: "relative amplitude change"}


def quantity(sym: sp.Symbol) -> Quantity:
    entry = s.TABLE[sym.name]
    return Quantity(sym, entry.unit, MEANINGS.get(sym, entry.meaning), DOMAINS.get(sym, FINITE))


def components(symbols) -> tuple[Component, ...]:
    return tuple(Component(q.name, s.TABLE[q.name].unit) for q in symbols)


PARAMS = Record("params", "the lumped model (Eqs 2-6 lumped into F and L, Eq 4's A_0 and T, the thorax of "
                "Eqs 13-14)", tuple(quantity(q) for q in model.PARAMS))
# what a vehicle file gives (runtime/vehicle_files.py turns its values into this record): the delayed-stall
# constant F = rho_a C A_w L^2 / 4 is formed here, the other fields of p are copied
GEOMETRY_FIELDS = (s.rho_a, s.C, s.A_w, s.L, s.A_0, s.T, s.K_DC, s.omega_n, s.Q)
GEOMETRY = Record("geometry", "the physical wing and drive: air density, force coefficient, wing area, lever "
                  "arm, and the stroke and thorax of p", tuple(quantity(q) for q in GEOMETRY_FIELDS))
P = record_input("p", PARAMS)
U = vector_input("u", (quantity(q) for q in model.INPUTS),
                 "wing parameters {rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r}")
T = scalar_input(quantity(s.t))
_UNITS = {"f_x": "N", "f_y": "N", "f_z": "N", "tau_x": "N m", "tau_y": "N m", "tau_z": "N m"}
WRENCH = tuple(Component(n, _UNITS[n]) for n in model.WRENCH_NAMES)
WRENCH_SUMMARY = "{f_x, f_y, f_z, tau_x, tau_y, tau_z}, body frame, about the centre of mass"
VIRTUAL = components(s.W)
U_COMPONENTS = components(model.INPUTS)


def _params_from_geometry() -> sp.Matrix:
    values = {s.F: delayed_stall.lumped_constant()}
    return sp.Matrix([values.get(q, q) for q in model.PARAMS])


BODY = record_input("body", rigid.BODY)
STATE = vector_input("x", rigid.STATE_QUANTITIES, "state {p_x, p_y, p_z, v_x, v_y, v_z, q_w, q_x, q_y, q_z, "
                     "omega_x, omega_y, omega_z}")
XDOT = rigid.state_rate_components()
FLIGHT_NOTES = ("State: position and velocity of the centre of mass in a fixed frame with z_f up, the attitude "
                "quaternion (body to fixed; any q != 0, R(q) is normalised by |q|^2) and the body rates. Hover "
                "attitude: the identity. No body damping (Eq 1's c = 0).",)


def _periodic_stroke() -> sp.Matrix:
    """(phi, phidot) at any t: the stroke repeats with the period T."""
    reduced = sp.Mod(s.t, s.T, evaluate=False)
    return sp.Matrix([e.xreplace({s.t: reduced}) for e in model.stroke()])


def _hover_inputs() -> sp.Matrix:
    """u at symmetric hover (rho = 1/2, kappa = gamma = 0 on both wings): it does not depend on p."""
    return sp.Matrix([s.HOVER[q] for q in model.INPUTS])


def _averaged_at_hover_period() -> sp.Matrix:
    """The averaged dx/dt with T the hover period (hover_trim's): hover is then an equilibrium."""
    return flight.averaged().xreplace({s.T: model.hover_period()})


def _hover_params() -> sp.Matrix:
    """p with T replaced by the hover period: the parameters at which the hover inputs lift m g."""
    return sp.Matrix(model.PARAMS).subs(s.T, model.hover_period())


@lru_cache(maxsize=None)
def exports() -> PaperExports:
    return PaperExports(
        PAPER, CITATION,
        "Quasi-steady delayed-stall aerodynamics of a two-winged micro aerial vehicle driven by triangle-wave "
        "strokes: instantaneous and wingbeat-averaged wrench, its Jacobian in the six wing parameters, the "
        "hover input map with its pseudo-inverse, and the hover trim.",
        (PARAMS, GEOMETRY, rigid.BODY),
        (
            Export("params_from_geometry", "Lumped model from the physical wing and drive.",
                   "Eqs 2-5 (the delayed-stall force of Eq 2 at alpha = 45 deg lumped into F = rho_a C A_w L^2 / 4; "
                   "catalogue entry eq5)",
                   (record_input("geometry", GEOMETRY),),
                   (Output("p", _params_from_geometry, "the lumped model", components(model.PARAMS),
                           kind="record", record=PARAMS),),
                   notes=("L, A_0, T, K_DC, omega_n and Q are copied unchanged.",)),
            Export("stroke", "Wing angle and rate of one wing at time t (t taken modulo the period T).",
                   "Eq 4 (triangle-wave stroke with the split-cycle fraction rho, amplitude change kappa and "
                   "offset gamma)",
                   (P, scalar_input(quantity(s.rho)), scalar_input(quantity(s.kappa)),
                    scalar_input(quantity(s.gamma)), T),
                   (Output("phi", lambda: _periodic_stroke()[0], "wing angle", (Component("phi", "rad"),),
                           kind="scalar"),
                    Output("phidot", lambda: _periodic_stroke()[1], "wing angular rate",
                           (Component("phidot", "rad/s"),), kind="scalar")),
                   notes=("Downstroke for 0 <= t <= rho T (from phi = A_0 (gamma + 1 + kappa) down to A_0 "
                          "(gamma - 1 - kappa)), upstroke until T.",)),
            Export("instantaneous_wrench", "Instantaneous body-frame force and torque of both wings at time t.",
                   "Eqs 2-3 and 5-6 (delayed-stall force F phidot^2 normal to each wing, torques p x f with the "
                   "tip positions as the paper states them), along the stroke of Eq 4",
                   (P, U, T),
                   (Output("wrench", model.periodic_wrench, WRENCH_SUMMARY, WRENCH),),
                   notes=("t is reduced modulo T; each wing starts its downstroke at t = 0 and switches to the "
                          "upstroke at rho_w T.",)),
            Export("average_wrench", "Wingbeat-averaged body-frame force and torque of both wings.",
                   "Eqs 7-10 derived: the average of Eq 6 over one period of Eq 4 (catalogue entries eq9, "
                   "eq9_fz, eq10, eq10_tz)",
                   (P, U),
                   (Output("wrench", model.average_wrench, WRENCH_SUMMARY, WRENCH),)),
            Export("average_wrench_jacobian",
                   "Jacobian of the wingbeat-averaged wrench by the six wing parameters, at any admissible u.",
                   "derivative of Eqs 9-10 derived (catalogue entry jacobian); Eq 11's B is its hover value "
                   "over f_0 and tau_0",
                   (P, U),
                   (Output("dwrench_du", model.average_wrench_jacobian,
                           "d{f_x, f_y, f_z, tau_x, tau_y, tau_z}/d{rho_l, kappa_l, gamma_l, rho_r, kappa_r, "
                           "gamma_r}, 6 x 6 row-major", WRENCH, U_COMPONENTS),),
                   notes=("Row i, column j at dwrench_du[6*i + j].",)),
            Export("input_map", "Input map B of the linearisation at symmetric hover, and its pseudo-inverse.",
                   "Eqs 11-12 derived: the hover Jacobian of Eqs 9-10 over f_0 = 32 F A_0^2 / T^2 and tau_0 = "
                   "32 F L A_0^3 / T^2, and the right inverse B^T (B B^T)^-1 that the paper's (B^T B)^-1 B^T "
                   "stands for (catalogue entries input_map, input_map_pinv, pseudo_inverse)",
                   (P,),
                   (Output("B", model.input_map,
                           "w = B (u - u_hover) to first order, w = {f_x / f_0, (f_z - f_0) / f_0, tau_x / tau_0, "
                           "tau_y / tau_0, tau_z / tau_0}, 5 x 6 row-major", VIRTUAL, U_COMPONENTS),
                    Output("B_pinv", model.input_map_pinv,
                           "B^T (B B^T)^-1: the least-norm u - u_hover giving w, 6 x 5 row-major",
                           U_COMPONENTS, VIRTUAL)),
                   notes=("With the normalisation of Eq 12, B depends on A_0 alone; u_hover = {1/2, 0, 0, 1/2, "
                          "0, 0}.",)),
            Export("hover_trim",
                   "Hover trim: the period at which both wings, flapping symmetrically, lift the weight m g "
                   "(the entry T of p is not read), the trim input, and p at that period.",
                   "f_0 = 32 F A_0^2 / T^2 of Eq 12 set equal to m g (catalogue entry hover_trim)",
                   (P, scalar_input(quantity(s.m)), scalar_input(quantity(s.g))),
                   (Output("T", model.hover_period, "wingbeat period at which the averaged lift f_z equals m g",
                           (Component("T", "s"),), kind="scalar"),
                    Output("u", _hover_inputs, "the trim input {1/2, 0, 0, 1/2, 0, 0}", U_COMPONENTS),
                    Output("p_hover", _hover_params, "p with its T replaced by the hover period",
                           components(model.PARAMS), kind="record", record=PARAMS))),
            Export("flight_dynamics", "State derivative of the flapping vehicle in flight at time t.",
                   "Eq 1 with a quaternion attitude (catalogue entry flight_dynamics), driven by the "
                   "instantaneous wrench of Eqs 2-6 along the strokes of Eq 4",
                   (P, BODY, U, T, STATE),
                   (Output("xdot", flight.instantaneous, "d/dt of the state", XDOT),),
                   notes=FLIGHT_NOTES + ("t is reduced modulo T. The right-hand side jumps where a wing reverses "
                                         "(t = rho_w T and t = T): integrate between reversals.",), unit="flight"),
            Export("averaged_flight_dynamics", "State derivative of the averaged vehicle.",
                   "Eq 1 with a quaternion attitude (catalogue entry averaged_flight_dynamics), driven by the "
                   "wingbeat-averaged wrench (Eqs 9-10 derived)",
                   (P, BODY, U, STATE),
                   (Output("xdot", flight.averaged, "d/dt of the state", XDOT),),
                   notes=FLIGHT_NOTES, unit="flight"),
            Export("hover_linearisation",
                   "The averaged dynamics linearised at hover: A and B of de/dt = A e + B du (continuous).",
                   "Eq 1 with a quaternion attitude driven by the wingbeat-averaged wrench (Eqs 9-10 derived), "
                   "differentiated at rest at the identity attitude, the symmetric trim and T the hover period "
                   "of hover_trim (catalogue entry hover_linearisation; the entry T of p is not read)",
                   (P, BODY),
                   linearisation_outputs(_averaged_at_hover_period, model.INPUTS, _hover_inputs, flight.HOVER_QUATERNION,
                                         U_COMPONENTS),
                   notes=LINEARISATION_NOTES, unit="flight"),
        ),
        notes=("Body frame: wrench order {f_x, f_y, f_z, tau_x, tau_y, tau_z}; gravity along z_f; tip "
               "positions p_l = L (sin phi_l, -cos phi_l, 0), p_r = L (sin phi_r, cos phi_r, 0).",
               "Wing parameters u = {rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r}: downstroke fraction, "
               "relative amplitude change and relative offset of each wing (Eq 4). K_DC, omega_n and Q (the "
               "thorax filter of Eqs 13-14) enter none of these functions.",),
    )
