"""schenato2003's CasADi functions: the wrench (instantaneous and averaged), its Jacobian in the six wing
parameters, the input map B of Eq 11 with its pseudo-inverse, and the hover trim, over
`derivation/schenato2003/model.py`."""
from __future__ import annotations

import sympy as sp

from derivation.schenato2003 import model
from derivation.schenato2003.symbols import A_0, HOVER, TABLE, W, T as PERIOD

from .functions import Component, FunctionSpec, Input, Output

PAPER = "schenato2003"


def _input(name: str, symbols, doc: str) -> Input:
    return Input(name, tuple(symbols), tuple(TABLE[str(s)].unit for s in symbols), doc)


P = _input("p", model.PARAMS, "lumped parameters, in the field order of the C struct "
           "flapsym_schenato2003_params (K_DC, omega_n and Q, the thorax, enter none of these functions)")
U = _input("u", model.INPUTS, "wing parameters nu of each wing: 0 < rho < 1, kappa > -1")
T = _input("t", (model.t,), "time, any value: the wingbeat repeats with period T, from the start of a "
           "downstroke at t = 0")
MASS = _input("m", (model.m,), "vehicle mass")
GRAVITY = _input("g", (model.g,), "gravitational acceleration")
AMPLITUDE = _input("A_0", (A_0,), "stroke amplitude, from 0 to the first zero of A_0 cos A_0 + sin A_0 "
                   "(near 2.03 rad), where B loses rank")

_WRENCH_UNITS = {"f_x": "N", "f_y": "N", "f_z": "N", "tau_x": "N m", "tau_y": "N m", "tau_z": "N m"}
WRENCH = tuple(Component(n, _WRENCH_UNITS[n]) for n in model.WRENCH_NAMES)
VIRTUAL = tuple(Component(str(w), TABLE[str(w)].unit) for w in W)
U_COMPONENTS = U.components
HOVER_PERIOD = (Component(str(PERIOD), TABLE[str(PERIOD)].unit),)


def _hover_inputs() -> sp.Matrix:
    """u at symmetric hover (rho = 1/2, kappa = gamma = 0 on both wings): it does not depend on p."""
    return sp.Matrix([HOVER[s] for s in model.INPUTS])


def _hover_params() -> sp.Matrix:
    """p with T replaced by the hover period: the parameters at which the hover inputs lift m g."""
    return sp.Matrix(model.PARAMS).subs(PERIOD, model.hover_period())


SPECS = (
    FunctionSpec(
        PAPER, "instantaneous_wrench", (P, U, T),
        (Output("wrench", model.periodic_wrench, WRENCH,
                "body-frame force and torque of both wings at time t, about the centre of mass"),),
        "Wrench of both wings at time t, t taken modulo the period T; each wing's downstroke runs from "
        "t = 0 to rho_w T (mod T), from the top of its stroke.",
        "Eqs 2-3 and 5-6 (delayed-stall force of each wing, torques p x f) along the triangle-wave stroke "
        "of Eq 4, tip positions as stated",
    ),
    FunctionSpec(
        PAPER, "average_wrench", (P, U),
        (Output("wrench", model.average_wrench, WRENCH, "wingbeat-averaged body-frame force and torque"),),
        "Wingbeat-averaged wrench of both wings.",
        "Eqs 7-10 derived: the average of Eq 6 over one period of Eq 4 (catalogue entries eq9, eq9_fz, "
        "eq10, eq10_tz)",
    ),
    FunctionSpec(
        PAPER, "average_wrench_jacobian", (P, U),
        (Output("dwrench_du", model.average_wrench_jacobian, WRENCH,
                "d(averaged wrench) / du, the symbolic Jacobian", U_COMPONENTS),),
        "Jacobian of the averaged wrench with respect to the six wing parameters at any admissible u.",
        "derivative of Eqs 9-10 derived (catalogue entry jacobian)",
    ),
    FunctionSpec(
        PAPER, "input_map", (AMPLITUDE,),
        (Output("B", model.input_map, VIRTUAL,
                "w = B (u - u_hover) to first order, w = (f_x / f_0, (f_z - f_0) / f_0, tau_x / tau_0, "
                "tau_y / tau_0, tau_z / tau_0)", U_COMPONENTS),
         Output("B_pinv", model.input_map_pinv, U_COMPONENTS,
                "the right inverse B^T (B B^T)^-1: the least-norm u - u_hover for a requested w", VIRTUAL)),
        "Input map of the linearisation at symmetric hover and its pseudo-inverse; with the "
        "normalisation of Eq 12 (f_0 = 32 F A_0^2 / T^2, tau_0 = 32 F L A_0^3 / T^2) they depend on A_0 "
        "alone.",
        "Eqs 11-12 derived: the hover Jacobian of Eqs 9-10 over f_0 and tau_0, and the right inverse the "
        "paper's (B^T B)^-1 B^T stands for (catalogue entries input_map, input_map_pinv, pseudo_inverse)",
    ),
    FunctionSpec(
        PAPER, "hover_trim", (P, MASS, GRAVITY),
        (Output("T", model.hover_period, HOVER_PERIOD,
                "wingbeat period at which the symmetric wingbeat's averaged lift f_z equals m g"),
         Output("u", _hover_inputs, U_COMPONENTS, "the trim input (1/2, 0, 0, 1/2, 0, 0)"),
         Output("p_hover", _hover_params, P.components, "p with its T replaced by the hover period")),
        "Hover trim: the period at which both wings, flapping symmetrically, lift the weight (the entry T "
        "of p is not read).",
        "f_0 = 32 F A_0^2 / T^2 of Eq 12 set equal to m g (catalogue entry hover_trim)",
    ),
)
