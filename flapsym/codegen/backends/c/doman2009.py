"""The C interface of Doman, Oppenheimer & Sigthorsson 2009: which functions, of what, from which model.

Every function's outputs are the expressions of derivation.doman2009.model; the programs that compute
them are either those expressions (with CSE) or rewrites proven equal to them.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from flapsym.derivation import flight as rigid
from flapsym.derivation.doman2009 import exports, forces, model, split_cycle
from flapsym.derivation.doman2009 import flight as doman_flight
from flapsym.derivation.doman2009 import symbols as s
from flapsym.derivation.schenato2003 import symbols as s_

from .declared import Recipe, generic_program, interface as declared_interface, struct
from .interface import PaperInterface
from .inverse import inverse_program
from .program import Branch, Call, Let, Program, Subroutine, inline_calls
from .regressor import averaged_program, in_terms_of

PARAMS = struct(exports.PAPER, exports.PARAMS)


def wrapped_time(wing_inputs: dict[str, tuple[sp.Symbol, sp.Symbol]], name: str = "tau") -> tuple[Let, dict]:
    """tau_W = t mod (2 pi / omega_W) for each wing: the model's expressions hold within one wingbeat."""
    taus = {wing: sp.Symbol(f"{name}_{wing}" if wing else name, real=True) for wing in wing_inputs}
    let = Let(tuple(taus.values()),
              tuple(sp.Mod(s.t, 2 * sp.pi / om, evaluate=False) for om, _ in wing_inputs.values()),
              "time within each wing's own wingbeat, in [0, 2 pi / omega)")
    return let, taus


def per_wing_time(expr: sp.Expr, taus: dict, wing_inputs: dict) -> sp.Expr:
    """Replace t by the wing's own reduced time inside each Piecewise (each depends on one wing)."""
    def retime(pw):
        wings = [w for w, (om, _) in wing_inputs.items() if om in pw.free_symbols]
        if len(wings) != 1:
            raise ValueError(f"a stroke branch must depend on exactly one wing: {pw}")
        return pw.xreplace({s.t: taus[wings[0]]})
    return expr.replace(lambda e: isinstance(e, sp.Piecewise), retime)


# --------------------------------------------------------------------------------------------- functions

def params_from_geometry() -> Program:
    values = exports.exports().function("params_from_geometry").output("p").values()
    # Eq 7's degree conversions fold into the trigonometric arguments: sin(pi (2.13 alpha/pi - 0.04))
    # is evaluated as sin(2.13 alpha - 0.04 pi)
    program_values = values.replace(lambda e: isinstance(e, (sp.sin, sp.cos)), lambda e: type(e)(sp.expand(e.args[0])))
    return Program((), tuple(program_values))


@lru_cache(maxsize=None)
def half_stroke() -> Subroutine:
    """(phi, phidot, s) of one wing of (omega, delta) at time t: t reduced to the wingbeat, then the
    upstroke (s = +1) or the downstroke (s = -1) of Eqs 21-27."""
    let, taus = wrapped_time({"": (s.omega, s.delta)})
    tau = taus[""]
    t1 = sp.Symbol("t1", real=True)
    (pu, pd), (ru, rd) = split_cycle.stroke_angle(s.omega, s.delta, tau), split_cycle.stroke_rate(s.omega, s.delta, tau)
    phi_, rate_, sign_ = (sp.Symbol(n, real=True) for n in ("phi", "phidot", "s"))
    branch = Branch((phi_, rate_, sign_), ((sp.Lt(tau, t1), (pu, ru, sp.Integer(1))), (sp.true, (pd, rd, sp.Integer(-1)))),
                    "which half-stroke")
    program = Program((let, Let((t1,), (split_cycle.upstroke_end(s.omega, s.delta),), "where the half-strokes change"),
                       branch), (phi_, rate_, sign_))
    # the model's stroke is the same two cases
    for model_pw, mine in zip(model.stroke(), ((pu, pd), (ru, rd))):
        (up, _), (down, _) = model_pw.xreplace({s.t: tau}).args
        if sp.expand(up - mine[0]) != 0 or sp.expand(down - mine[1]) != 0:
            raise AssertionError("the half-stroke subroutine differs from model.stroke()")
    return Subroutine("flapsym_half_stroke", PARAMS, "p", (s.omega, s.delta, s.t), program,
                      "phi, phidot and the stroke sign s (+1 upstroke, -1 downstroke) of one wing at time t")


def stroke() -> Program:
    targets = tuple(sp.Symbol(n, real=True) for n in ("phi_t", "phidot_t", "s_t"))
    return Program((Call(half_stroke(), (s.omega, s.delta, s.t), targets),), targets[:2])


def wrench() -> Program:
    return stroke_sign_program(model.instantaneous_wrench(), {"L": s.inputs("L"), "R": s.inputs("R")})


WRENCH_NOTES = ("Each wing's wrench is evaluated once, as A(phi, phidot) + s B(phi, phidot) with s = +1 on "
                "the upstroke and -1 on the downstroke (the two strokes differ in the signs of the drag and "
                "chordwise terms), proven equal to Tables 3-4 at generation.",)


def stroke_sign_program(reference: sp.Matrix, wings: dict, times: dict | None = None) -> Program:
    """Per wing: the half-stroke subroutine gives (phi, phidot, s) at the wing's time (`times`, default t),
    then one evaluation of (W_U + W_D)/2 + s (W_U - W_D)/2 at that (phi, phidot). Checked against the
    model's Piecewise."""
    times = times or {wing: s.t for wing in wings}
    calls = []
    total = sp.zeros(6, 1)
    pieces: dict[str, dict[str, sp.Matrix]] = {}
    taus = {wing: sp.Symbol(f"tau_{wing}", real=True) for wing in wings}
    for wing, (om, de) in wings.items():
        ph, rate, sign = (sp.Symbol(f"{n}_{wing}", real=True) for n in ("phi", "phidot", "s"))
        calls.append(Call(half_stroke(), (om, de, times[wing]), (ph, rate, sign),
                          f"{'left' if wing == 'L' else 'right'} wing"))
        up, down = forces.body_wrench(wing, "U"), forces.body_wrench(wing, "D")
        at = {s.phi: ph, s.phidot: rate}
        total += ((up + down) / 2).applyfunc(sp.expand).xreplace(at) + \
            sign * ((up - down) / 2).applyfunc(sp.expand).xreplace(at)
        tau = taus[wing]
        (pu, pd), (ru, rd) = split_cycle.stroke_angle(om, de, tau), split_cycle.stroke_rate(om, de, tau)
        pieces[wing] = {"U": up.xreplace({s.phi: pu, s.phidot: ru}), "D": down.xreplace({s.phi: pd, s.phidot: rd})}
    _check_stroke_pieces(reference, pieces, taus, wings)
    return Program(tuple(calls), tuple(total))


def _check_stroke_pieces(reference: sp.Matrix, pieces, taus, wings) -> None:
    """Each component of the model is one Piecewise per wing, (upstroke, t < t1), (downstroke, True);
    its two expressions must equal the wing's W_U and W_D at the stroke (in the wing's own time)."""
    for i in range(6):
        terms = sp.Add.make_args(per_wing_time(reference[i], taus, wings))
        for wing in wings:
            mine = [t for t in terms if isinstance(t, sp.Piecewise) and taus[wing] in t.free_symbols]
            if len(mine) != 1 or len(mine[0].args) != 2:
                raise AssertionError(f"wrench {i}: expected one two-case Piecewise for wing {wing}")
            (e_up, _), (e_down, _) = mine[0].args
            for expr, stroke_ in ((e_up, "U"), (e_down, "D")):
                if sp.expand(expr - pieces[wing][stroke_][i]) != 0:
                    raise AssertionError(f"wrench {i}, wing {wing}, stroke {stroke_} differs from the model")


WINGS = [s.inputs("L"), s.inputs("R")]
AT_REST = [[(d, 0), (om, 0)] for om, d in WINGS]  # a wing that does not flap exerts nothing
COEFFICIENTS = ("flapsym_average_coefficients", PARAMS, "p")


@lru_cache(maxsize=None)
def _average_program() -> Program:
    values = model.average_wrench()
    return averaged_program(values, model.INPUTS, WINGS, AT_REST, reference=values, shared=COEFFICIENTS)


def average_wrench_jacobian() -> Program:
    return averaged_program(model.average_wrench(), model.INPUTS, WINGS, AT_REST, jacobian=True,
                            reference=model.average_wrench_jacobian(), shared=COEFFICIENTS)


def _entries_from_coefficients(E: sp.Matrix) -> tuple[tuple, dict | None]:
    """(prelude, entries): E's entries as combinations of the averaged model's coefficients, whose
    subroutine the averages already call, so the allocation does not repeat that code; ((), None) when
    some entry is not such a combination."""
    call = _average_program().steps[0]
    pattern = [(i, j) for i in range(E.rows) for j in range(E.cols) if E[i, j] != 0]
    combos = in_terms_of([E[ij] for ij in pattern], call.targets, call.sub.program.results, (s.omega_0,))
    if combos is None:
        return (), None
    return (call,), dict(zip(pattern, combos))


def allocation() -> Program:
    E, E_inv = model.allocation_matrices()
    return inverse_program(E, E_inv, "E")


def compact_allocation() -> Program | None:
    E, E_inv = model.allocation_matrices()
    prelude, entries = _entries_from_coefficients(E)
    return inverse_program(E, E_inv, "E", prelude, entries) if entries else None


def hover_trim() -> Program:
    """omega_0 = sqrt(m g / k_L) / A with one square root (SymPy writes three for positive symbols),
    proven equal to the declared outputs; u = {omega_0, 0, omega_0, 0}."""
    declared = exports.exports().function("hover_trim")
    ratio = sp.Symbol("weight_over_k_L", positive=True)
    program = Program((Let((ratio,), (s.m * s.g / s.k_L,), "m g / k_L, under one square root"),),
                      (sp.sqrt(ratio) / s.A, sp.sqrt(ratio) / s.A, sp.Integer(0), sp.sqrt(ratio) / s.A, sp.Integer(0)))
    expected = [v for out in declared.outputs for v in out.values()]
    if any(sp.simplify(a - b) != 0 for a, b in zip(program.flatten(), expected)):
        raise AssertionError("hover_trim's program differs from the declared outputs")
    return program


# the C's own programs, by declared function
RECIPES = {
    "params_from_geometry": Recipe(params_from_geometry),
    # the half-stroke in line (faster), called as one shared subroutine in the size-optimised build
    "stroke": Recipe(lambda: inline_calls(stroke()), stroke),
    "instantaneous_wrench": Recipe(lambda: inline_calls(wrench()), wrench, notes=WRENCH_NOTES),
    "average_wrench": Recipe(lambda: inline_calls(_average_program()), _average_program, notes=(
        "Computed as sum over wings of coefficients(p) times basis functions of (omega_W, delta_W), proven "
        "equal to the closed form at generation.",)),
    "average_wrench_jacobian": Recipe(average_wrench_jacobian),
    "hover_trim": Recipe(hover_trim),
    "allocation": Recipe(allocation, compact_allocation, notes=(
        "E^-1 is computed from E's entries by Gauss-Jordan elimination on its sparsity pattern; in the "
        "size-optimised build E's entries are combinations of the averaged model's coefficients, from the "
        "subroutine the averages call. Both are proven equal to the closed forms at generation.",)),
}


# ------------------------------------------------------------------------------ flight dynamics (own unit)

def flight_dynamics() -> Program:
    """Each wing's half-stroke at its time since its own wingbeat origin, t - t0_W (model.wingbeat_wrench)."""
    wings = {"L": s.inputs("L"), "R": s.inputs("R")}
    since = {w: s.t - s.wingbeat_origin(w) for w in wings}
    return rigid_body_program(own_subroutines(stroke_sign_program(model.instantaneous_wrench(), wings, since)))


def averaged_flight_dynamics() -> Program:
    return rigid_body_program(own_subroutines(_average_program()))


def own_subroutines(program: Program, unit: str = "flight") -> Program:
    """The program with each subroutine it calls renamed after the unit's file (flapsym_half_stroke_flight):
    a static function of one name in one file only (MISRA C:2012 5.9)."""
    def rename(step):
        if isinstance(step, Call):
            sub = step.sub
            sub = Subroutine(f"{sub.name}_{unit}", sub.struct, sub.struct_name, sub.inputs,
                             own_subroutines(sub.program, unit) if sub.program.steps else sub.program, sub.comment)
            return Call(sub, step.args, step.targets, step.comment)
        return step
    return Program(tuple(rename(st) for st in program.steps), program.results, program.guards, program.guard_text)


def rigid_body_program(wrench_program: Program) -> Program:
    """The wrench program's steps, its results moved to the bob-weight's centre of gravity as (f, tau),
    then the rigid body's dx/dt (derivation/flight.py), guarded against a singular inertia or q = 0."""
    wrench_ = doman_flight.about_displaced_centre(wrench_program.results)
    let = Let(rigid.FORCE + rigid.TORQUE, tuple(wrench_), "the wrench about the centre of gravity moved by zeta")
    return Program(wrench_program.steps + (let,), tuple(rigid.rigid_body_rhs()), *rigid_body_guards())


def rigid_body_guards() -> tuple[tuple[sp.Expr, ...], tuple[str, ...]]:
    J = sp.Matrix([[s_.J_xx, s_.J_xy, s_.J_xz], [s_.J_xy, s_.J_yy, s_.J_yz], [s_.J_xz, s_.J_yz, s_.J_zz]])
    return ((sp.expand(J.det()), sum(c**2 for c in rigid.QUATERNION)),
            ("det J (the inertia tensor is singular)", "|q|^2 (the attitude quaternion is zero)"))


def linearisation_recipe(declared) -> Recipe:
    """A paper's hover_linearisation: its declared outputs (generic_program), guarded against a singular
    inertia as the dynamics are (B holds J^-1)."""
    def program() -> Program:
        base = generic_program(declared.function("hover_linearisation"))
        guards, texts = rigid_body_guards()
        return Program(base.steps, base.results, guards[:1], texts[:1])
    return Recipe(program)


FLIGHT_RECIPES = {"flight_dynamics": Recipe(flight_dynamics, notes=WRENCH_NOTES),
                  "averaged_flight_dynamics": Recipe(averaged_flight_dynamics),
                  "hover_linearisation": linearisation_recipe(exports.exports())}


@lru_cache(maxsize=None)
def interface() -> PaperInterface:
    return declared_interface(exports.exports(), RECIPES)


@lru_cache(maxsize=None)
def unit_interfaces() -> tuple[PaperInterface, ...]:
    """The flight dynamics, in flapsym/doman2009_flight.h and src/doman2009_flight.c: the general set's
    Cortex-M4 size budget covers the aerodynamics an autopilot links, not a simulator's dynamics."""
    return (declared_interface(exports.exports(), FLIGHT_RECIPES, unit="flight"),)
