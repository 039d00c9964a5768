"""A paper's C interface folded for one vehicle: its parameters substituted as numbers before CSE.

Each vehicle file (vehicles/*.toml) fixes a paper's parameter record and the scalars it gives (mass,
gravity, and what follows from them: the hover frequency). Folding substitutes those numbers into the
same programs the general library prints (the declaration and its recipes), so every subexpression of
parameters alone becomes one constant: a function keeps only the inputs the vehicle does not fix (the
wing inputs, the time) and checks only those; a function of fixed inputs only becomes constants.

The numbers are reproducible on every machine: each parameter is the double the vehicle file gives (or
codegen.hover_trim derives from it, as in generated/vehicles/), held as its exact rational, so arithmetic
among parameters is exact; SymPy evaluates each irrational constant (a sine, a square root, J1) in
software at DIGITS digits (mpmath: no libm, no platform round-off), and the printer writes each constant
as the shortest decimal of the double nearest that value.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, replace

import sympy as sp

from flapsym.runtime.models import model, names
from flapsym.runtime.vehicle_files import VehicleError, VehicleFile

from .interface import Function, PaperInterface, ScalarIn, StructIn
from .program import Branch, Call, Let, Program, Subroutine

DIGITS = 40  # working precision of the folded constants, far beyond the double they are printed as


class FoldError(VehicleError):
    """A vehicle's value outside the domain the paper's declaration gives it."""


@dataclass(frozen=True)
class Constant:
    """One output of a function whose inputs the vehicle fixes: `extern const flapsym_real name[size]`
    (or a scalar), its values numbers."""
    c_name: str
    summary: str
    unit: str
    values: tuple[sp.Expr, ...]
    scalar: bool
    row_names: tuple[str, ...] = ()
    col_names: tuple[str, ...] = ()
    source: str = ""  # the general function it stands for
    output: str = ""  # which of that function's outputs


@dataclass(frozen=True)
class FoldedLibrary:
    """One vehicle's folded library: include/flapsym/<key>.h and src/<key>.c."""
    key: str  # the vehicle file's stem: the C prefix flapsym_<key>_
    vehicle: VehicleFile
    general: PaperInterface
    interface: PaperInterface
    constants: tuple[Constant, ...]
    values: dict  # symbol -> the number folded in


# ------------------------------------------------------------------------------------- the numbers

def _number(x: float) -> sp.Rational:
    """A vehicle's double as its exact value: arithmetic among parameters stays exact (a zero stays an
    exact zero, x - x cancels), and only what is irrational (a sine, a square root) becomes a Float."""
    return sp.Rational(float(x))


def fold(expr, env: dict | None = None) -> sp.Expr:
    """expr with env's symbols substituted and every constant subexpression replaced by its value at
    DIGITS digits. One walk rebuilds each changed node (SymPy evaluates numeric arguments as it does);
    a Mod stays as the program wrote it (printed as flapsym_wrap), not rewritten by Mod's own rules."""
    env = env or {}
    expr = sp.sympify(expr)
    if expr in env:
        return env[expr]
    if isinstance(expr, sp.Expr) and expr.is_number:
        return evaluated(expr)
    if not expr.args:
        return expr
    args = [fold(a, env) for a in expr.args]
    if all(a is b for a, b in zip(args, expr.args)):
        return expr
    if isinstance(expr, sp.Mod):  # a constant period as its exact rational: Mod's rules would scale t
        a, b = args                  # by 1/T and T as Floats, which need not multiply to 1
        return sp.Mod(a, sp.Rational(b) if b.is_Float else b, evaluate=False)
    new = expr.func(*args)
    return evaluated(new) if isinstance(new, sp.Expr) and new.is_number else new


def printed(expr):
    """expr for printing: each non-integer rational (a vehicle's exact double, or a product of them) as a
    Float, which the printer writes as the shortest decimal of its nearest double; an exponent (x**(1/2)
    is a square root) and a Mod's period (see fold) stay as they are."""
    expr = sp.sympify(expr)
    if expr.is_Rational and not expr.is_Integer:
        return sp.Float(expr, DIGITS)
    if not expr.args or isinstance(expr, sp.Mod):
        return expr
    if isinstance(expr, sp.Pow):
        return sp.Pow(printed(expr.base), expr.exp)
    args = [printed(a) for a in expr.args]
    return expr if all(a is b for a, b in zip(args, expr.args)) else expr.func(*args)


def evaluated(expr: sp.Expr) -> sp.Expr:
    """A constant as one number: exact rationals kept, anything else (pi, J1(1), sin of a Float) as a
    Float of DIGITS digits."""
    if expr.is_Rational or expr.is_Float:
        return expr
    value = expr.evalf(DIGITS)
    if not (value.is_Float or value.is_Rational):
        raise FoldError(f"a folded constant is not a real number: {expr}")
    return value


def fixed_quantities(general: PaperInterface, values: dict) -> list:
    """Every declared quantity (struct field or scalar argument) the vehicle fixes, once each, in the
    declaration's order."""
    seen, out = set(), []
    for fn in general.functions:
        for arg in fn.args:
            qs = arg.struct.fields if isinstance(arg, StructIn) else \
                (arg.quantity,) if isinstance(arg, ScalarIn) else arg.elements
            out += [q for q in qs if q.symbol in values and q.symbol not in seen]
            seen |= {q.symbol for q in qs}
    return out


def check_domains(general: PaperInterface, values: dict, vehicle: VehicleFile) -> None:
    """Every folded value within the domain the declaration gives its quantity, as the general library
    would check it at run time: a FoldError naming the vehicle file, the quantity and the range."""
    for q in fixed_quantities(general, values):
        x = values[q.symbol]
        d = q.domain
        ok = x.is_finite
        for bound, closed, below in ((d.lo, d.lo_closed, False), (d.hi, d.hi_closed, True)):
            if bound is None:
                continue
            b = fold(bound, values)
            ok = ok and bool((x <= b if closed else x < b) if below else (x >= b if closed else x > b))
        if not ok:
            raise FoldError(f"vehicles/{vehicle.file}: {q.name} = {float(x):.6g} {q.unit} is outside the domain "
                            f"{d.text(q.name)} of {general.paper} ({d.why or 'declared'}); the folded library "
                            "cannot be generated")


# ------------------------------------------------------------------------------------- the programs

def _folded_sub(sub: Subroutine, env: dict, key: str) -> Subroutine:
    """The subroutine with the struct's fields folded in: no struct argument, a name of this vehicle's
    source (a static function of another text must not share a name: MISRA C:2012 5.9)."""
    program = fold_program(sub.program, env, key)
    return Subroutine(f"flapsym_{key}_{sub.name.removeprefix('flapsym_')}", None, "", sub.inputs, program,
                      sub.comment)


def fold_program(program: Program, values: dict, key: str) -> Program:
    """The program with `values` substituted; an intermediate that becomes a number is substituted
    onwards, so constants fold through every later step; a call whose arguments are all numbers (the
    averages' coefficients of the parameters) becomes those numbers."""
    env = dict(values)
    steps = []
    for step in program.steps:
        if isinstance(step, Let):
            kept_t, kept_v = [], []
            for t, v in zip(step.targets, step.values):
                v = fold(v, env)
                if v.is_number:
                    env[t] = v
                else:
                    kept_t.append(t)
                    kept_v.append(v)
            if kept_t:
                steps.append(Let(tuple(kept_t), tuple(kept_v), step.comment))
        elif isinstance(step, Call):
            args = tuple(fold(a, env) for a in step.args)
            if all(a.is_number for a in args):
                bind = {**env, **dict(zip(step.sub.inputs, args))}
                for t, r in zip(step.targets, step.sub.program.flatten()):
                    env[t] = fold(r, bind)
                continue
            sub = _folded_sub(step.sub, values, key) if step.sub.struct is not None else step.sub
            steps.append(Call(sub, args, step.targets, step.comment))
        else:
            cases = []
            for cond, vals in step.cases:
                cond = fold(cond, env)
                if cond == sp.false:
                    continue
                cases.append((cond, tuple(fold(v, env) for v in vals)))
                if cond == sp.true:
                    break
            if len(cases) == 1:
                steps.append(Let(step.targets, cases[0][1], step.comment))
            else:
                steps.append(Branch(step.targets, tuple(cases), step.comment))
    return Program(tuple(_printed_step(st) for st in steps), tuple(printed(fold(r, env)) for r in program.results),
                   tuple(printed(fold(g, env)) for g in program.guards), program.guard_text)


def _printed_step(step):
    if isinstance(step, Let):
        return Let(step.targets, tuple(printed(v) for v in step.values), step.comment)
    if isinstance(step, Call):
        return Call(step.sub, tuple(printed(a) for a in step.args), step.targets, step.comment)
    return Branch(step.targets, tuple((printed(c), tuple(printed(v) for v in vals)) for c, vals in step.cases),
                  step.comment)


def _fixed(arg, values: dict) -> bool:
    if isinstance(arg, StructIn):
        return all(f.symbol in values for f in arg.struct.fields)
    if isinstance(arg, ScalarIn):
        return arg.quantity.symbol in values
    return all(q.symbol in values for q in arg.elements)


def _constants(fn: Function, values: dict, key: str) -> list[Constant]:
    """The declared outputs (the model's closed forms) at the vehicle's exact values, each evaluated once
    at DIGITS digits: an entry that is zero at this vehicle is an exact zero."""
    out = []
    for o in fn.outputs:
        vals = tuple(printed(evaluated(sp.sympify(v).xreplace(values))) for v in o.values)
        if not all(v.is_number and v.is_finite for v in vals):
            raise FoldError(f"{key}: {fn.name}'s {o.name} does not fold to finite numbers")
        rows = o.row_names if o.kind == "array" else tuple(f.name for f in o.struct.fields) if o.struct else ()
        out.append(Constant(f"flapsym_{key}_{fn.name}_{o.name}", o.summary, o.unit, vals, o.kind == "scalar",
                            rows, o.col_names, fn.name, o.name))
    return out


def fold_interface(general: PaperInterface, values: dict, key: str, title: str) -> tuple[PaperInterface, tuple]:
    functions, constants = [], []
    for fn in general.functions:
        kept = tuple(a for a in fn.args if not _fixed(a, values))
        if not kept:
            constants += _constants(fn, values, key)
            continue
        for a in kept:
            if isinstance(a, StructIn) and any(f.symbol in values for f in a.struct.fields):
                raise FoldError(f"{key}: {fn.name} takes {a.name} only partly fixed by the vehicle")
        # the size-optimised build's own program (shared subroutines called, not in line) folds too
        compact = fold_program(fn.compact_program, values, key) if fn.compact_program is not None else None
        functions.append(replace(fn, args=kept, program=fold_program(fn.program, values, key), compact_program=compact))
    folded = PaperInterface(key, general.citation, title, (), tuple(functions), notes=general.notes,
                            model=general.paper)
    return folded, tuple(constants)


def folded_library(key: str, vehicle: VehicleFile, general: PaperInterface) -> FoldedLibrary:
    reserved = {"real", "status", *names()}  # the other headers of generated/c
    if not re.fullmatch(r"[a-z][a-z0-9_]*", key) or key in reserved:
        raise FoldError(f"vehicles/{vehicle.file}: the file's stem {key!r} names its C library (flapsym_{key}_*, "
                        f"flapsym/{key}.h): it must be lower-case letters, digits and underscores, starting with a letter, "
                        f"and none of {', '.join(sorted(reserved))}")
    values = model(vehicle.paper).load("folded_values")(vehicle, _number)
    check_domains(general, values, vehicle)
    title = (f"The {general.paper} model folded for the {vehicle.name} vehicle (vehicles/{vehicle.file}): its "
             "parameters are constants of this file, so each function reads and checks only the inputs "
             "the vehicle does not fix.")
    interface, constants = fold_interface(general, values, key, title)
    return FoldedLibrary(key, vehicle, general, interface, constants, values)


def folded_libraries(vehicles: dict, papers: list[PaperInterface]) -> list[FoldedLibrary]:
    """One folded library per vehicle file (by its stem) whose model is among `papers` and says what a
    vehicle fixes (its `folded_values` part)."""
    general = {p.paper: p for p in papers if not p.unit}  # the paper's own functions, not its units (flight)
    return [folded_library(key, v, general[v.paper]) for key, v in sorted(vehicles.items())
            if v.paper in general and model(v.paper).has("folded_values")]
