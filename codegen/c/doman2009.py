"""The C interface of Doman, Oppenheimer & Sigthorsson 2009: which functions, of what, from which model.

Every function's outputs are the expressions of derivation.doman2009.model; the programs that compute
them are either those expressions (with CSE) or rewrites proven equal to them.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from derivation.doman2009 import forces, model, split_cycle
from derivation.doman2009 import symbols as s
from derivation.doman2009.allocation import ALLOCATED_OUTPUTS, ALLOCATION_INPUTS

from . import bessel
from .interface import (
    FINITE, POSITIVE, ArrayIn, Domain, Function, Output, PaperInterface, Quantity, ScalarIn, Struct, StructIn,
)
from .inverse import inverse_program
from .program import Branch, Call, Let, Program, Subroutine
from .regressor import averaged_program, in_terms_of

PAPER = "doman2009"
CITATION = ("D. B. Doman, M. W. Oppenheimer, D. O. Sigthorsson, \"Dynamics and Control of a Minimally "
            "Actuated Biomimetic Vehicle: Part I - Aerodynamic Model\", AIAA GNC 2009")

HALF_PI = sp.pi / 2
DOMAINS = {
    s.k_L: POSITIVE, s.k_D: POSITIVE, s.y_cp: POSITIVE, s.w: POSITIVE,
    s.alpha: Domain(sp.Integer(0), HALF_PI, why="the passive hinge stop holds 0 < alpha < pi/2"),
    s.A: Domain(sp.Integer(0), bessel.A_MAX, hi_closed=True,
                why="J1(A) is evaluated by a series valid to full precision for A <= 3 rad, where J1 > 0"),
    s.eta: Domain(-HALF_PI, HALF_PI, why="cos(eta) > 0 keeps the allocation matrix invertible"),
    s.R: POSITIVE, s.b: Domain(sp.Integer(0), s.R, why="the wing break lies between root and tip"),
    s.c: POSITIVE, s.rho: POSITIVE, s.m: POSITIVE, s.g: POSITIVE, s.omega_0: POSITIVE,
    s.omega: POSITIVE, s.omega_L: POSITIVE, s.omega_R: POSITIVE,
    s.delta: Domain(-s.omega / 2, s.omega / 2, why="the split cycle needs |delta| < omega/2"),
    s.delta_L: Domain(-s.omega_L / 2, s.omega_L / 2, why="the split cycle needs |delta| < omega/2"),
    s.delta_R: Domain(-s.omega_R / 2, s.omega_R / 2, why="the split cycle needs |delta| < omega/2"),
}
MEANINGS = {s.t: "time; reduced modulo each wing's period 2 pi / omega"}


def quantity(sym: sp.Symbol) -> Quantity:
    entry = s.TABLE[sym.name]
    return Quantity(sym, entry.unit, MEANINGS.get(sym, entry.meaning), DOMAINS.get(sym, FINITE))


PARAMS = Struct("flapsym_doman2009_params", "the lumped model (Eqs 5-10, 13, and the stroke amplitude and bias)",
                tuple(quantity(q) for q in model.PARAMS))
GEOMETRY_FIELDS = (s.R, s.b, s.c, s.alpha, s.rho, s.w, s.dx_R, s.dz_R, s.dx_L, s.dz_L, s.A, s.eta)
GEOMETRY = Struct("flapsym_doman2009_geometry", "the physical wing and vehicle geometry (Fig. 4, Eq 13)",
                  tuple(quantity(q) for q in GEOMETRY_FIELDS))

P = StructIn("p", PARAMS)
U = ArrayIn("u", tuple(quantity(q) for q in model.INPUTS), "wing inputs {omega_L, delta_L, omega_R, delta_R}")
WRENCH_UNIT = "N (X, Y, Z), N m (L, M, N)"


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

def params_from_geometry() -> Function:
    lumped = model.lumped_from_geometry()
    values = sp.Matrix([lumped.get(q, q) for q in model.PARAMS])
    # Eq 7's degree conversions fold into the trigonometric arguments: sin(pi (2.13 alpha/pi - 0.04))
    # is evaluated as sin(2.13 alpha - 0.04 pi)
    program_values = values.replace(lambda e: isinstance(e, (sp.sin, sp.cos)), lambda e: type(e)(sp.expand(e.args[0])))
    out = Output("p", values, "as the fields", "the lumped model", kind="struct", struct=PARAMS)
    return Function(
        "params_from_geometry", "Lumped model from the physical wing geometry.",
        "Eqs 3-5 (k_L, k_D, with the planform's I_A), Eq 7 (Sane & Dickinson C_L, C_D; alpha in degrees "
        "inside the fits), Eqs 8-9 (centre of pressure; Eq 9 as derived, see the catalogue's erratum)",
        (StructIn("geometry", GEOMETRY),), (out,), Program((), tuple(program_values)),
        notes=("alpha, w, the hinge offsets, A and eta are copied unchanged.",))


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


def stroke() -> Function:
    phi, rate = model.stroke()
    targets = tuple(sp.Symbol(n, real=True) for n in ("phi_t", "phidot_t", "s_t"))
    program = Program((Call(half_stroke(), (s.omega, s.delta, s.t), targets),), targets[:2])
    return Function(
        "stroke", "Wing angle and rate of one wing at time t (t taken modulo the period 2 pi / omega).",
        "Eqs 21-27 (split-cycle stroke), generalised to phi = A cos(theta) + eta",
        (P, ScalarIn(quantity(s.omega)), ScalarIn(quantity(s.delta)), ScalarIn(quantity(s.t))),
        (Output("phi", sp.Matrix([phi]), "rad", "wing angle, positive towards the ventral side", kind="scalar"),
         Output("phidot", sp.Matrix([rate]), "rad/s", "wing angular rate", kind="scalar")),
        program,
        notes=("Upstroke for 0 <= t < pi / (omega - delta), downstroke until 2 pi / omega.",))


def wrench() -> Function:
    values = model.instantaneous_wrench()
    wings = {"L": s.inputs("L"), "R": s.inputs("R")}
    return Function(
        "wrench", "Instantaneous body-frame forces and moments of both wings at time t.",
        "Eq 6 (L = k_L phidot^2, D = k_D phidot^2), Eqs 11-18 and Tables 3-4 (body-frame forces and "
        "moments, both wings, both strokes), Eqs 21-27 (the stroke)",
        (P, U, ScalarIn(quantity(s.t))),
        (Output("wrench", values, WRENCH_UNIT, "{X, Y, Z, L, M, N}", row_names=s.WRENCH_NAMES),),
        stroke_sign_program(values, wings),
        notes=("t is reduced modulo each wing's own period 2 pi / omega_W: both wings start an upstroke "
               "at t = 0 and run at their own frequencies.",
               "Each wing's wrench is evaluated once, as A(phi, phidot) + s B(phi, phidot) with s = +1 on "
               "the upstroke and -1 on the downstroke (the two strokes differ in the signs of the drag "
               "and chordwise terms), proven equal to Tables 3-4 at generation."))


def stroke_sign_program(reference: sp.Matrix, wings: dict) -> Program:
    """Per wing: the half-stroke subroutine gives (phi, phidot, s), then one evaluation of
    (W_U + W_D)/2 + s (W_U - W_D)/2 at that (phi, phidot). Checked against the model's Piecewise."""
    calls = []
    total = sp.zeros(6, 1)
    pieces: dict[str, dict[str, sp.Matrix]] = {}
    taus = {wing: sp.Symbol(f"tau_{wing}", real=True) for wing in wings}
    for wing, (om, de) in wings.items():
        ph, rate, sign = (sp.Symbol(f"{n}_{wing}", real=True) for n in ("phi", "phidot", "s"))
        calls.append(Call(half_stroke(), (om, de, s.t), (ph, rate, sign),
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


def average_wrench() -> Function:
    values = model.average_wrench()
    program = _average_program()
    return Function(
        "average_wrench", "Cycle-averaged body-frame forces and moments of both wings.",
        "Eqs 28-29, closed forms Eqs 40-68 (generalised to A and eta; Eq 68 as derived, see the "
        "catalogue's erratum)",
        (P, U), (Output("wrench", values, WRENCH_UNIT, "{X, Y, Z, L, M, N}", row_names=s.WRENCH_NAMES),),
        program,
        notes=("Computed as sum over wings of coefficients(p) times basis functions of (omega_W, delta_W), "
               "proven equal to the closed form at generation.",))


def average_wrench_jacobian() -> Function:
    values = model.average_wrench()
    jac = model.average_wrench_jacobian()
    program = averaged_program(values, model.INPUTS, WINGS, AT_REST, jacobian=True, reference=jac,
                               shared=COEFFICIENTS)
    return Function(
        "average_wrench_jacobian",
        "Jacobian of the cycle-averaged wrench by the wing inputs, at any admissible operating point.",
        "Eqs 30-33 (read as partial derivatives), at any u rather than at hover only",
        (P, U), (Output("jacobian", jac, "N/(rad/s) (X, Y, Z rows), N m/(rad/s) (L, M, N rows)",
                        "d{X, Y, Z, L, M, N}/d{omega_L, delta_L, omega_R, delta_R}, 6 x 4 row-major",
                        row_names=s.WRENCH_NAMES, col_names=tuple(q.name for q in model.INPUTS)),),
        program,
        notes=("Row i, column j at jacobian[4*i + j].",))


def hover_frequency() -> Function:
    omega_0 = model.hover_frequency()
    return Function(
        "hover_frequency", "Flapping frequency at which both wings at delta = 0 lift the weight m g.",
        "Eqs 43-44 (averaged lift) set equal to the weight (catalogue entry hover_trim)",
        (P, ScalarIn(quantity(s.m)), ScalarIn(quantity(s.g))),
        (Output("omega_0", sp.Matrix([model.hover_frequency()]), "rad/s", "hover frequency", kind="scalar"),),
        Program((), (omega_0,)))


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


def allocation() -> Function:
    E, E_inv = model.allocation_matrices()
    prelude, entries = _entries_from_coefficients(E)
    outputs = tuple(ALLOCATED_OUTPUTS)
    inputs = tuple(q.name for q in ALLOCATION_INPUTS)
    return Function(
        "allocation", "Hover control effectiveness matrix E and its inverse.",
        "Eqs 30-33 at hover (omega = omega_0, delta = 0) with the bob-weight column (catalogue entries "
        "allocation, allocation_inverse)",
        (P, ScalarIn(quantity(s.omega_0))),
        (Output("E", E, "N/(rad/s), N m/(rad/s); the zeta column N/m, N m/m",
                "d{X, Z, L, M, N}/d{omega_L, delta_L, omega_R, delta_R, zeta}, 5 x 5 row-major",
                row_names=outputs, col_names=inputs),
         Output("E_inv", E_inv, "the reciprocal units of E, transposed",
                "E^-1: {X, Z, L, M, N} -> {omega_L, delta_L, omega_R, delta_R, zeta}, 5 x 5 row-major",
                row_names=inputs, col_names=outputs)),
        inverse_program(E, E_inv, "E"),
        notes=("zeta is the bob-weight shift of the centre of gravity along z_B (ventral positive).",
               "E^-1 is computed from E's entries by Gauss-Jordan elimination on its sparsity pattern; in the "
               "size-optimised build E's entries are combinations of the averaged model's coefficients, from "
               "the subroutine the averages call. Both are proven equal to the closed forms at generation."),
        compact_program=inverse_program(E, E_inv, "E", prelude, entries) if entries else None)


@lru_cache(maxsize=None)
def interface() -> PaperInterface:
    return PaperInterface(
        PAPER, CITATION,
        "Blade-element aerodynamics of a flapping-wing vehicle with split-cycle frequency modulation: "
        "instantaneous and cycle-averaged wrench, control derivatives and hover allocation.",
        (PARAMS, GEOMETRY),
        (params_from_geometry(), stroke(), wrench(), average_wrench(), average_wrench_jacobian(),
         hover_frequency(), allocation()),
        notes=("Body axes: x_B anterior, normal to the stroke plane (vertical at hover, so X is the lift), "
               "y_B towards the right wing, z_B ventral; wrench order {X, Y, Z, L, M, N}.",
               "Wing inputs u = {omega_L, delta_L, omega_R, delta_R}: frequency and split-cycle parameter.",),
    )
