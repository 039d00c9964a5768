"""doman2009's CasADi functions: the wrench (instantaneous and averaged), its Jacobian, hover trim and
the 5x5 allocation, over `derivation/doman2009/model.py`."""
from __future__ import annotations

import sympy as sp

from derivation.doman2009 import allocation, model
from derivation.doman2009.symbols import TABLE, WRENCH_NAMES, zeta

from .functions import Component, FunctionSpec, Input, Output

PAPER = "doman2009"


def _input(name: str, symbols, doc: str) -> Input:
    return Input(name, tuple(symbols), tuple(TABLE[str(s)].unit for s in symbols), doc)


P = _input("p", model.PARAMS, "lumped parameters, in the field order of the C struct "
           "flapsym_doman2009_params")
U = _input("u", model.INPUTS, "wing inputs, each delta_W in (-omega_W / 2, omega_W / 2)")
T = _input("t", (model.t,), "time, any value: each wing's wingbeat repeats with its own period 2 pi / omega_W, "
           "from the start of an upstroke at t = 0")
MASS = _input("m", (model.m,), "vehicle mass")
GRAVITY = _input("g", (model.g,), "gravitational acceleration")
OMEGA_0 = _input("omega_0", (model.omega_0,), "hover frequency")

_WRENCH_UNITS = {"X": "N", "Y": "N", "Z": "N", "L": "N m", "M": "N m", "N": "N m"}
WRENCH = tuple(Component(n, _WRENCH_UNITS[n]) for n in WRENCH_NAMES)
ALLOCATED = tuple(Component(n, _WRENCH_UNITS[n]) for n in allocation.ALLOCATED_OUTPUTS)
ALLOCATION_INPUTS = tuple(Component(str(s), TABLE[str(s)].unit) for s in allocation.ALLOCATION_INPUTS)
U_COMPONENTS = U.components


def _hover_inputs() -> sp.Matrix:
    """u at hover: both wings at omega_0, no split cycle (allocation.HOVER), omega_0 from m g."""
    return sp.Matrix([allocation.HOVER[s] for s in model.INPUTS]).subs(model.omega_0, model.hover_frequency())


SPECS = (
    FunctionSpec(
        PAPER, "instantaneous_wrench", (P, U, T),
        (Output("wrench", model.periodic_wrench, WRENCH,
                "body-frame force and moment of both wings at time t"),),
        "Wrench of both wings at time t, t taken modulo each wing's period 2 pi / omega_W; both wings "
        "start an upstroke at t = 0.",
        "Eqs 6, 11-18 and Tables 3-4 (forces, moments) with the stroke of Eqs 21-22, 26-27 "
        "(amplitude A, bias eta)",
    ),
    FunctionSpec(
        PAPER, "average_wrench", (P, U),
        (Output("wrench", model.average_wrench, WRENCH, "cycle-averaged body-frame force and moment"),),
        "Cycle-averaged wrench of both wings.",
        "Eqs 28-29 and 40-68 for general amplitude A and bias eta",
    ),
    FunctionSpec(
        PAPER, "average_wrench_jacobian", (P, U),
        (Output("dwrench_du", model.average_wrench_jacobian, WRENCH,
                "d(averaged wrench) / du, the symbolic Jacobian", U_COMPONENTS),),
        "Jacobian of the averaged wrench with respect to u at any admissible u.",
        "Eqs 30-33 generalised to any operating point (catalogue entry jacobian)",
    ),
    FunctionSpec(
        PAPER, "hover_trim", (P, MASS, GRAVITY),
        (Output("omega_0", model.hover_frequency, (Component("omega_0", "rad/s"),),
                "flapping frequency at which the averaged lift X equals m g"),
         Output("u", _hover_inputs, U_COMPONENTS, "the trim input (omega_0, 0, omega_0, 0)")),
        "Hover trim: the frequency at which both wings, without split cycle, lift the weight.",
        "Eqs 43-44 (averaged lift of both wings) set equal to m g (catalogue entry hover_trim)",
    ),
    FunctionSpec(
        PAPER, "allocation", (P, OMEGA_0),
        (Output("E", lambda: model.allocation_matrices()[0], ALLOCATED,
                "hover control effectiveness d(X, Z, L, M, N) / d(omega_L, delta_L, omega_R, delta_R, zeta)",
                ALLOCATION_INPUTS),
         Output("E_inv", lambda: model.allocation_matrices()[1], ALLOCATION_INPUTS,
                "its inverse: the linear allocation from a wrench increment to input increments", ALLOCATED)),
        "Linear allocation at hover with the bob-weight shift zeta of the centre of gravity.",
        f"Eqs 30-33 with the bob-weight of Part II as a shift {zeta} of the centre of gravity along z_B "
        "(catalogue entries allocation, allocation_inverse)",
    ),
)
