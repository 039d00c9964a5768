"""The C interface of Schenato, Campolo & Sastry 2003: which functions, of what, from which model.

Every function's outputs are the expressions of derivation.schenato2003.model, printed with CSE; the
instantaneous wrench is split per wing into its two half-strokes (the model's own Piecewise cases), so
each wing evaluates only the half-stroke it is in.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from derivation.schenato2003 import model
from derivation.schenato2003 import symbols as s

from .interface import (
    FINITE, POSITIVE, ArrayIn, Domain, Function, Output, PaperInterface, Quantity, ScalarIn, Struct, StructIn,
)
from .program import Branch, Let, Program

PAPER = "schenato2003"
CITATION = ("L. Schenato, D. Campolo, S. Sastry, \"Controllability Issues in Flapping Flight for "
            "Biomimetic Micro Aerial Vehicles (MAVs)\", IEEE CDC 2003")

RHO = Domain(sp.Integer(0), sp.Integer(1), why="a downstroke and an upstroke both take part of the wingbeat")
KAPPA = Domain(sp.Integer(-1), None, why="the stroke amplitude A_0 (1 + kappa) is positive")
DOMAINS = {
    s.F: POSITIVE, s.L: POSITIVE, s.T: POSITIVE, s.K_DC: POSITIVE, s.omega_n: POSITIVE, s.Q: POSITIVE,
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


PARAMS = Struct("flapsym_schenato2003_params",
                "the lumped model (Eqs 2-6 lumped into F and L, Eq 4's A_0 and T, the thorax of Eqs 13-14)",
                tuple(quantity(q) for q in model.PARAMS))
P = StructIn("p", PARAMS)
U = ArrayIn("u", tuple(quantity(q) for q in model.INPUTS),
            "wing parameters {rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r}")
WRENCH_UNIT = "N (f_x, f_y, f_z), N m (tau_x, tau_y, tau_z)"
WRENCH_SUMMARY = "{f_x, f_y, f_z, tau_x, tau_y, tau_z}, body frame, about the centre of mass"
VIRTUAL = tuple(w.name for w in s.W)
INPUT_NAMES = tuple(q.name for q in model.INPUTS)


def reduced_time(name: str = "tau") -> tuple[Let, sp.Symbol]:
    """tau = t mod T: the model's expressions hold within one wingbeat, 0 <= t < T."""
    tau = sp.Symbol(name, real=True, nonnegative=True)
    return Let((tau,), (sp.Mod(s.t, s.T, evaluate=False),), "time within the wingbeat, in [0, T)"), tau


def half_strokes(pw: sp.Piecewise, tau: sp.Symbol) -> tuple[sp.Basic, sp.Expr, sp.Expr]:
    """(downstroke condition, downstroke value, upstroke value) of one of the model's two-case Piecewise."""
    if not isinstance(pw, sp.Piecewise) or len(pw.args) != 2 or pw.args[1].cond != sp.true:
        raise ValueError(f"expected the model's (downstroke, upstroke) Piecewise: {pw}")
    (down, cond), (up, _) = pw.args
    return cond.xreplace({s.t: tau}), down.xreplace({s.t: tau}), up.xreplace({s.t: tau})


# --------------------------------------------------------------------------------------------- functions

def stroke() -> Function:
    phi, rate = model.stroke()
    let, tau = reduced_time()
    (cond, phi_d, phi_u), (cond_r, rate_d, rate_u) = half_strokes(phi, tau), half_strokes(rate, tau)
    if cond != cond_r:
        raise AssertionError("angle and rate switch half-strokes at different times")
    targets = tuple(sp.Symbol(n, real=True) for n in ("phi_t", "phidot_t"))
    program = Program((let, Branch(targets, ((cond, (phi_d, rate_d)), (sp.true, (phi_u, rate_u))),
                                   "downstroke, then upstroke")), targets)
    return Function(
        "stroke", "Wing angle and rate of one wing at time t (t taken modulo the period T).",
        "Eq 4 (triangle-wave stroke with the split-cycle fraction rho, amplitude change kappa and "
        "offset gamma)",
        (P, ScalarIn(quantity(s.rho)), ScalarIn(quantity(s.kappa)), ScalarIn(quantity(s.gamma)),
         ScalarIn(quantity(s.t))),
        (Output("phi", sp.Matrix([phi]), "rad", "wing angle", kind="scalar"),
         Output("phidot", sp.Matrix([rate]), "rad/s", "wing angular rate", kind="scalar")),
        program,
        notes=("Downstroke for 0 <= t <= rho T (from phi = A_0 (gamma + 1 + kappa) down to A_0 (gamma - "
               "1 - kappa)), upstroke until T.",))


def wing_branches(values: sp.Matrix, tau: sp.Symbol) -> tuple[list[Branch], list[sp.Expr]]:
    """One Branch per wing with that wing's six components on its downstroke and upstroke (the cases of
    the model's Piecewise), and the results as the sums of the wings' components. Raises unless each
    component is exactly a sum of one two-case Piecewise per wing."""
    branches, totals = [], [sp.Integer(0)] * values.rows
    for wing in s.WINGS:
        rho_w = s.wing_inputs(wing)[0]
        cond, down, up = None, [], []
        for i in range(values.rows):
            mine = [term for term in sp.Add.make_args(values[i])
                    if isinstance(term, sp.Piecewise) and rho_w in term.free_symbols]
            if len(mine) != 1:
                raise AssertionError(f"wrench {i}: expected one Piecewise of wing {wing}, got {len(mine)}")
            c, d, u = half_strokes(mine[0], tau)
            if cond is not None and c != cond:
                raise AssertionError(f"wrench {i}: wing {wing} switches half-strokes at a different time")
            cond = c
            down.append(d)
            up.append(u)
        targets = tuple(sp.Symbol(f"{n}_{wing}", real=True) for n in s.WRENCH_NAMES)
        side = "left" if wing == "l" else "right"
        branches.append(Branch(targets, ((cond, tuple(down)), (sp.true, tuple(up))),
                               f"{side} wing: downstroke, then upstroke"))
        totals = [a + b for a, b in zip(totals, targets)]
    for i in range(values.rows):  # nothing but the two wings' Piecewise
        rest = [term for term in sp.Add.make_args(values[i]) if not isinstance(term, sp.Piecewise)]
        if rest:
            raise AssertionError(f"wrench {i} has terms outside the wings' Piecewise: {rest}")
    return branches, totals


def wrench() -> Function:
    values = model.instantaneous_wrench()
    let, tau = reduced_time()
    branches, totals = wing_branches(values, tau)
    return Function(
        "wrench", "Instantaneous body-frame force and torque of both wings at time t.",
        "Eqs 2-3 and 5-6 (delayed-stall force F phidot^2 normal to each wing, torques p x f with the tip "
        "positions as the paper states them), along the stroke of Eq 4",
        (P, U, ScalarIn(quantity(s.t))),
        (Output("wrench", values, WRENCH_UNIT, WRENCH_SUMMARY, row_names=s.WRENCH_NAMES),),
        Program((let, *branches), tuple(totals)),
        notes=("t is reduced modulo T; each wing starts its downstroke at t = 0 and switches to the upstroke "
               "at rho_w T.",))


def average_wrench() -> Function:
    values = model.average_wrench()
    return Function(
        "average_wrench", "Wingbeat-averaged body-frame force and torque of both wings.",
        "Eqs 7-10 derived: the average of Eq 6 over one period of Eq 4 (catalogue entries eq9, eq9_fz, "
        "eq10, eq10_tz)",
        (P, U), (Output("wrench", values, WRENCH_UNIT, WRENCH_SUMMARY, row_names=s.WRENCH_NAMES),),
        Program((), tuple(values)))


def average_wrench_jacobian() -> Function:
    jac = model.average_wrench_jacobian()
    return Function(
        "average_wrench_jacobian",
        "Jacobian of the wingbeat-averaged wrench by the six wing parameters, at any admissible u.",
        "derivative of Eqs 9-10 derived (catalogue entry jacobian); Eq 11's B is its hover value over f_0 "
        "and tau_0",
        (P, U), (Output("jacobian", jac, "N (f_x, f_y, f_z rows), N m (tau_x, tau_y, tau_z rows): the wing "
                        "parameters are dimensionless",
                        "d{f_x, f_y, f_z, tau_x, tau_y, tau_z}/d{rho_l, kappa_l, gamma_l, rho_r, kappa_r, "
                        "gamma_r}, 6 x 6 row-major", row_names=s.WRENCH_NAMES, col_names=INPUT_NAMES),),
        Program((), tuple(jac)),
        notes=("Row i, column j at jacobian[6*i + j].",))


def input_map() -> Function:
    B, B_pinv = model.input_map(), model.input_map_pinv()
    return Function(
        "input_map", "Input map B of the linearisation at symmetric hover, and its pseudo-inverse.",
        "Eqs 11-12 derived: the hover Jacobian of Eqs 9-10 over f_0 = 32 F A_0^2 / T^2 and tau_0 = 32 F L "
        "A_0^3 / T^2, and the right inverse B^T (B B^T)^-1 that the paper's (B^T B)^-1 B^T stands for "
        "(catalogue entries input_map, input_map_pinv, pseudo_inverse)",
        (P,),
        (Output("B", B, "1", "w = B (u - u_hover) to first order, w = {f_x / f_0, (f_z - f_0) / f_0, "
                "tau_x / tau_0, tau_y / tau_0, tau_z / tau_0}, 5 x 6 row-major",
                row_names=VIRTUAL, col_names=INPUT_NAMES),
         Output("B_pinv", B_pinv, "1", "B^T (B B^T)^-1: the least-norm u - u_hover giving w, 6 x 5 row-major",
                row_names=INPUT_NAMES, col_names=VIRTUAL)),
        Program((), tuple(B) + tuple(B_pinv)),
        notes=("With the normalisation of Eq 12, B depends on A_0 alone; u_hover = {1/2, 0, 0, 1/2, 0, 0}.",))


@lru_cache(maxsize=None)
def interface() -> PaperInterface:
    return PaperInterface(
        PAPER, CITATION,
        "Quasi-steady delayed-stall aerodynamics of a two-winged micro aerial vehicle driven by triangle-wave "
        "strokes: instantaneous and wingbeat-averaged wrench, its Jacobian in the six wing parameters, and "
        "the hover input map with its pseudo-inverse.",
        (PARAMS,),
        (stroke(), wrench(), average_wrench(), average_wrench_jacobian(), input_map()),
        notes=("Body frame: wrench order {f_x, f_y, f_z, tau_x, tau_y, tau_z}; gravity along z_f; tip "
               "positions p_l = L (sin phi_l, -cos phi_l, 0), p_r = L (sin phi_r, cos phi_r, 0).",
               "Wing parameters u = {rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r}: downstroke fraction, "
               "relative amplitude change and relative offset of each wing (Eq 4). K_DC, omega_n and Q (the "
               "thorax filter of Eqs 13-14) enter none of these functions.",),
    )
