"""Rewrite averaged models as coefficients(p) times basis functions(u): the form embedded code wants.

A cycle-averaged wrench is a sum over wings, each wing's part a rational function of that wing's inputs
whose coefficients depend on the parameters only. Written as  out_i = sum_j C_ij(p) b_j(u)  with the
fewest basis functions b_j, its Jacobian is  sum_j C_ij(p) db_j/du: both share the same few
coefficients, where the expanded closed form repeats the parameters in every monomial. Each rewrite is
proven equal to the model's expression (codegen.backends.c.program.check_equal).
"""
from __future__ import annotations

import random
from dataclasses import dataclass

import sympy as sp

from .program import Call, Let, Program, Subroutine, check_equal


def additive_parts(values: list[sp.Expr], groups: list[tuple[sp.Symbol, ...]],
                   rest: list[list[tuple[sp.Symbol, sp.Expr]]]) -> list[list[sp.Expr]]:
    """Split each value into one part per input group (f = sum_g f_g(u_g)).

    rest[g] is an ordered substitution that makes group g contribute nothing (a wing at rest: delta = 0,
    then omega = 0); group g's part is the value with every other group at rest. Raises unless the parts
    add up to the value."""
    parts = []
    for g in range(len(groups)):
        mine = []
        for v in values:
            e = v
            for h, subs in enumerate(rest):
                if h == g:
                    continue
                for sym, val in subs:
                    e = sp.cancel(e.subs(sym, val))
            mine.append(e)
        parts.append(mine)
    for k, v in enumerate(values):
        if sp.cancel(v - sum(p[k] for p in parts)) != 0:
            raise ValueError(f"value {k} is not a sum of one function per input group")
    return parts


def _monomials(value: sp.Expr, inputs: tuple[sp.Symbol, ...]) -> dict[sp.Expr, sp.Expr]:
    """value = sum_m coeff_m(p) * m(u): m a monomial over the input-only part of the denominator."""
    num, den = sp.fraction(sp.cancel(sp.together(value)))
    den_p, den_u = den.as_independent(*inputs, as_Add=False)
    content, den_u = den_u.as_content_primitive()
    den_p *= content
    out: dict[sp.Expr, sp.Expr] = {}
    if num == 0:
        return out
    for powers, coeff in sp.Poly(num, *inputs).terms():
        mono = sp.Mul(*[u**k for u, k in zip(inputs, powers)]) / den_u
        out[mono] = out.get(mono, 0) + coeff / den_p
    return out


@dataclass(frozen=True)
class LinearForm:
    """values = coefficients * basis; coefficients depend on the parameters only, basis on the inputs."""
    coefficients: sp.Matrix
    basis: tuple[sp.Expr, ...]


def linear_in_parameters(values: list[sp.Expr], inputs: tuple[sp.Symbol, ...]) -> LinearForm:
    """The fewest input-only basis functions spanning values, with parameter-only coefficients.

    The monomials' coefficient matrix M(p) is reduced to its row echelon form at two random rational
    parameter points; when both agree the form R does not depend on p, M = M[:, pivots] R (proven
    symbolically), and the basis is R times the monomials."""
    rows = [_monomials(v, inputs) for v in values]
    monos = sorted({m for r in rows for m in r}, key=sp.default_sort_key)
    if not monos:
        return LinearForm(sp.zeros(len(values), 0), ())
    M = sp.Matrix([[r.get(m, 0) for m in monos] for r in rows])
    atoms = sorted(M.atoms(sp.Function), key=sp.default_sort_key)
    plain = M.xreplace({a: sp.Symbol(f"_atom{k}", real=True) for k, a in enumerate(atoms)})
    symbols = sorted(plain.free_symbols, key=sp.default_sort_key)
    rng = random.Random(20090810)
    forms = []
    for _ in range(2):
        point = {s: sp.Rational(rng.randint(1, 997), rng.randint(1, 997)) for s in symbols}
        R, pivots = plain.xreplace(point).rref()
        forms.append((R[: len(pivots), :], pivots))
    (R, pivots), (R2, pivots2) = forms
    if pivots != pivots2 or R != R2:
        return LinearForm(M, tuple(monos))  # the span moves with p: keep the monomials
    C = M[:, list(pivots)]
    if (C * R - M).applyfunc(lambda e: sp.cancel(sp.expand(e))) != sp.zeros(*M.shape):
        return LinearForm(M, tuple(monos))
    basis = tuple(sp.factor(sum(R[j, k] * monos[k] for k in range(len(monos)))) for j in range(R.rows))
    return LinearForm(C.applyfunc(sp.factor), basis)


def averaged_program(values: sp.Matrix, inputs: tuple[sp.Symbol, ...], groups: list[tuple[sp.Symbol, ...]],
                     rest: list[list[tuple[sp.Symbol, sp.Expr]]], jacobian: bool = False,
                     reference: sp.Matrix | None = None, shared: tuple | None = None) -> Program:
    """Program for values (n x 1), or for their Jacobian by inputs (n x len(inputs), row-major), in the
    form sum_g C_g(p) b_g(u_g). reference, when given, is what the program must equal (proven).

    shared = (name, struct, struct_name): compute the coefficients in a static subroutine of that name
    reading the struct, so that the values and their Jacobian share one copy of that code."""
    flat = list(values)
    parts = additive_parts(flat, groups, rest)
    coef_targets, coef_values, basis_targets, basis_values = [], [], [], []
    n, m = len(flat), len(inputs)
    results = [sp.Integer(0)] * (n * m if jacobian else n)
    for g, (group, part) in enumerate(zip(groups, parts)):
        form = linear_in_parameters(part, group)
        coef = {}
        for i in range(n):
            for j in range(form.coefficients.cols):
                c = form.coefficients[i, j]
                if c == 0:
                    continue
                sym = sp.Symbol(f"coef{g}_{i}_{j}", real=True)
                coef[i, j] = sym
                coef_targets.append(sym)
                coef_values.append(c)
        funcs = {}
        for j, b in enumerate(form.basis):
            if jacobian:
                for u in group:
                    sym = sp.Symbol(f"dbasis{g}_{j}_{u.name}", real=True)
                    funcs[j, u] = sym
                    basis_targets.append(sym)
                    basis_values.append(sp.factor(sp.diff(b, u)))
            else:
                sym = sp.Symbol(f"basis{g}_{j}", real=True)
                funcs[j, None] = sym
                basis_targets.append(sym)
                basis_values.append(b)
        for i in range(n):
            if jacobian:
                for u in group:
                    k = inputs.index(u)
                    results[i * m + k] += sum(coef[i, j] * funcs[j, u] for j in range(len(form.basis)) if (i, j) in coef)
            else:
                results[i] += sum(coef[i, j] * funcs[j, None] for j in range(len(form.basis)) if (i, j) in coef)
    if shared is None:
        coefficients = Let(tuple(coef_targets), tuple(coef_values), "coefficients: parameters only")
    else:
        name, struct, struct_name = shared
        sub = Subroutine(name, struct, struct_name, (), Program((), tuple(coef_values)),
                         "coefficients of the averaged model: parameters only")
        coefficients = Call(sub, (), tuple(coef_targets), "coefficients: parameters only")
    program = Program(
        (coefficients, Let(tuple(basis_targets), tuple(basis_values), "basis functions: inputs only")),
        tuple(results),
    )
    if reference is not None:
        check_equal(program, list(reference), "averaged program")
    return program


def in_terms_of(targets: list[sp.Expr], names: tuple[sp.Symbol, ...], values: tuple[sp.Expr, ...],
                free: tuple[sp.Symbol, ...]) -> list[sp.Expr] | None:
    """Each target as sum_k w_k * names[k], with names[k] standing for values[k] and the weights w_k
    functions of the `free` symbols only (allocation: E's entries from the average's coefficients, the
    weights polynomials in omega_0). None unless every target has such a form, proven.

    The weights solve the linear system at random rational points of the other symbols (functions such
    as sin(eta) taken as symbols of their own, which asks more than the identity needs); the identity is
    then proven symbolically."""
    exprs = list(targets) + list(values)
    atoms = sorted(set().union(*[e.atoms(sp.Function) for e in exprs]), key=sp.default_sort_key)
    plain = {a: sp.Symbol(f"_atom{k}", real=True) for k, a in enumerate(atoms)}
    T = [t.xreplace(plain) for t in targets]
    C = [v.xreplace(plain) for v in values]
    others = sorted(set().union(*[e.free_symbols for e in T + C]) - set(free), key=sp.default_sort_key)
    rng = random.Random(20091003)
    points = [{q: sp.Rational(rng.randint(1, 997), rng.randint(1, 997)) for q in others}
              for _ in range(len(C) + 6)]
    A = sp.Matrix([[c.xreplace(pt) for c in C] for pt in points])
    _, pivots = A.rref()
    A_p = A[:, list(pivots)]
    normal = (A_p.T * A_p).inv()
    out = []
    for t, original in zip(T, targets):
        b = sp.Matrix([sp.cancel(t.xreplace(pt)) for pt in points])
        w = (normal * (A_p.T * b)).applyfunc(sp.factor)
        combo = sum((w[k] * names[j] for k, j in enumerate(pivots)), sp.Integer(0))
        if sp.cancel(sp.expand(combo.xreplace(dict(zip(names, values))) - original)) != 0:
            return None
        out.append(combo)
    return out
