"""The C interface of Schenato, Campolo & Sastry 2003: which functions, of what, from which model.

Every function's outputs are the expressions of derivation.schenato2003.model, printed with CSE; the
instantaneous wrench is split per wing into its two half-strokes (the model's own Piecewise cases), so
each wing evaluates only the half-stroke it is in.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from flapsym.derivation import flight as rigid
from flapsym.derivation.schenato2003 import exports, model
from flapsym.derivation.schenato2003 import symbols as s

from .declared import Recipe, interface as declared_interface, struct
from .interface import PaperInterface
from .program import Branch, Let, Program

PARAMS = struct(exports.PAPER, exports.PARAMS)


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

def stroke() -> Program:
    """The half-stroke the time is in. The downstroke's duration T rho is named once: each half-stroke's
    rate is then one division, 2 A_0 (1 + kappa) / (T rho) or / (T (rho - 1)), where CSE would share
    2 A_0 (1 + kappa) / T between the two cases and divide its result by rho or rho - 1 (two divisions
    in a row on the path to the result)."""
    phi, rate = model.stroke()
    let, tau = reduced_time()
    down = sp.Symbol("T_rho", positive=True)
    named = {s.T * s.rho: down}
    (cond, phi_d, phi_u), (cond_r, rate_d, rate_u) = (
        tuple(v.subs(named) for v in half_strokes(pw, tau)) for pw in (phi, rate))
    if cond != cond_r:
        raise AssertionError("angle and rate switch half-strokes at different times")
    if cond != (tau <= down) or sp.denom(rate_d) != down:
        raise AssertionError("T rho left unnamed in the stroke")
    targets = tuple(sp.Symbol(n, real=True) for n in ("phi_t", "phidot_t"))
    return Program((let, Let((down,), (s.T * s.rho,), "the downstroke's duration"),
                    Branch(targets, ((cond, (phi_d, rate_d)), (sp.true, (phi_u, rate_u))),
                           "downstroke, then upstroke")), targets)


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


def wrench() -> Program:
    let, tau = reduced_time()
    branches, totals = wing_branches(model.instantaneous_wrench(), tau)
    return Program((let, *branches), tuple(totals))


# the C's own programs, by declared function; the others are computed from their expressions (CSE)
RECIPES = {"stroke": Recipe(stroke), "instantaneous_wrench": Recipe(wrench)}


# ------------------------------------------------------------------------------ flight dynamics (own unit)

def rigid_body_program(steps: tuple, wrench_: tuple) -> Program:
    """steps, the wrench as (f, tau), then the rigid body's dx/dt (derivation/flight.py), guarded against a
    singular inertia or q = 0."""
    from .doman2009 import rigid_body_guards

    let = Let(rigid.FORCE + rigid.TORQUE, tuple(wrench_), "the wrench")
    return Program(tuple(steps) + (let,), tuple(rigid.rigid_body_rhs()), *rigid_body_guards())


def flight_dynamics() -> Program:
    w = wrench()
    return rigid_body_program(w.steps, w.results)


def averaged_flight_dynamics() -> Program:
    return rigid_body_program((), tuple(model.average_wrench()))


def _linearisation_recipe() -> Recipe:
    from .doman2009 import linearisation_recipe

    return linearisation_recipe(exports.exports())


FLIGHT_RECIPES = {"flight_dynamics": Recipe(flight_dynamics), "averaged_flight_dynamics": Recipe(averaged_flight_dynamics),
                  "hover_linearisation": _linearisation_recipe()}


@lru_cache(maxsize=None)
def interface() -> PaperInterface:
    return declared_interface(exports.exports(), RECIPES)


@lru_cache(maxsize=None)
def unit_interfaces() -> tuple[PaperInterface, ...]:
    """The flight dynamics, in flapsym/schenato2003_flight.h and src/schenato2003_flight.c."""
    return (declared_interface(exports.exports(), FLIGHT_RECIPES, unit="flight"),)
