"""Vectorised point loops for the Python API (generated/python/kernels.c).

A declared function whose outputs are closed forms (no branch, no wrap of time) and whose C function
refuses nothing but its inputs and non-finite results is evaluated here over blocks of BLOCK points:
the block's inputs are gathered into one array per quantity, the outputs computed in one loop without
a branch, which the compiler vectorises across points (GCC if-converts no loop that calls a function,
so the checks are a loop of their own: every comparison of every lane, then selects of the status
code), with glibc's vector sin and cos (libmvec) where the build supports them. The outputs are printed
from the declaration's expressions with the C backend's CSE.
Every point, a lone one or the last of a batch, takes the same vector path (a short block repeats its
last point), so a point's value does not depend on the batch it is in.

The subexpressions of the parameters alone (the first input, a record: doman2009's coefficients with
Bessel J1(A), the angle of attack's sines) are taken out of the point loop (`shared`) and computed by a
scalar function of their own: once a call when every point has the same parameters (a sweep over the
wing inputs for one vehicle), else once a point. Both ways run the same function, so the bits agree.

The checks are the C backend's own comparisons of the declared domains, in the C's order of inputs, so
a point refused here is one the C refuses.
"""
from __future__ import annotations

import sympy as sp

from flapsym.codegen.backends.c.declared import generic_program
from flapsym.codegen.backends.c.domain_checks import balanced_sum, domain_comparisons
from flapsym.codegen.backends.c.interface import Function as CFunction
from flapsym.codegen.backends.c.printer import operand
from flapsym.codegen.backends.c.program import BodyPrinter, Program
from flapsym.derivation.exports import Export, checked_fields

# points per block: a multiple of 2, 4 and 8 doubles (SSE2, AVX2, AVX-512), so no scalar tail; 16 shares
# a block's fixed costs (the call, the lanes' clamp) over two AVX-512 vectors: 10-15 % faster than 8 here
BLOCK = 16
INDENT = "    "
LOCALS = {"first", "count", "in", "stride", "out", "status", "lane", "point", "code", "result", "block", "shared",
          "p_in", "one"}
SHARED = "shared_"  # prefix of a parameter-only subexpression's symbol
GATHERED = "points_"  # prefix of the block's array of one input quantity


def vectorisable(export: Export, c_function: CFunction) -> bool:
    """Closed-form outputs and no singularity guard in the C function (its refusals are then the input
    checks and a non-finite result, which a per-point status reproduces)."""
    if c_function.program.guards:
        return False
    return not any(v.has(sp.Piecewise, sp.Mod) for out in export.outputs for v in out.values())


def hoisted(expr: sp.Expr, fixed: set[sp.Symbol], table: dict[sp.Expr, sp.Symbol]) -> sp.Expr:
    """expr with every largest subexpression of the `fixed` symbols alone (a whole node, or the fixed
    terms of a sum or factors of a product) replaced by a symbol of `table` (expression -> symbol)."""
    if expr.is_Atom:
        return expr
    if expr.free_symbols and expr.free_symbols <= fixed:
        if expr not in table:
            table[expr] = sp.Symbol(f"{SHARED}{len(table)}", real=True)
        return table[expr]
    if isinstance(expr, (sp.Add, sp.Mul)):
        alone = [a for a in expr.args if a.free_symbols and a.free_symbols <= fixed]
        rest = [hoisted(a, fixed, table) for a in expr.args if a not in alone]
        if alone:
            return expr.func(hoisted(expr.func(*alone), fixed, table), *rest, evaluate=False)
        return expr.func(*rest)
    return expr.func(*[hoisted(a, fixed, table) for a in expr.args])


def _shared(export: Export, values: list[sp.Expr]) -> tuple[list[sp.Expr], dict | None]:
    """The outputs with the parameters' subexpressions taken out, and the function computing those
    (None when the first input is not a record or nothing is taken out)."""
    first = export.inputs[0]
    if first.kind != "record":
        return values, None
    table: dict[sp.Expr, sp.Symbol] = {}
    values = [hoisted(v, set(first.symbols), table) for v in values]
    if not table:
        return values, None
    body = BodyPrinter(INDENT).program(Program((), tuple(table)), [f"shared[{k}]" for k in range(len(table))])
    used = set().union(*[e.free_symbols for e in table])
    reads = [f"const double {q.name} = p_in[{m}];" for m, q in enumerate(first.quantities) if q.symbol in used]
    return values, {"size": len(table), "reads": reads, "body": body.lines, "helpers": sorted(body.helpers),
                    "symbols": [str(sym) for sym in table.values()]}


def kernel(export: Export) -> dict:
    """What codegen/backends/python/templates/kernels.c.j2 prints for one function: the gathers of the inputs it reads,
    the per-input checks, the parameters' shared subexpressions, the outputs' program, and where each
    output's values go."""
    sizes = [out.size for out in export.outputs]
    total = sum(sizes)
    bp = BodyPrinter(INDENT)
    values, shared = _shared(export, list(generic_program(export).results))
    program = Program((), tuple(values))
    body = bp.program(program, [f"result[{k}]" for k in range(total)], level=2)
    used = program.free_symbols()
    gathers, computed, statuses, parameter_check = [], [], [], None
    for k, inp in enumerate(export.inputs):
        checked = checked_fields(export, inp)
        # the parameters, when shared, are checked once a call: a field read only by the checks is then
        # not gathered
        once = k == 0 and shared is not None
        tested = []
        for m, q in enumerate(inp.quantities):
            if q.symbol in used or q in checked:
                if q.name in LOCALS:
                    raise ValueError(f"{export.name}: input {q.name!r} clashes with a local of the point loop")
                gathers.append((f"{GATHERED}{q.name}", f"in[{k}][(point*stride[{k}]) + {m}]",
                                once and q.symbol not in used))
                if q.symbol in used:
                    computed.append(f"const double {q.name} = {GATHERED}{q.name}[lane];")
                if q in checked:
                    tested.append(f"const double {q.name} = {GATHERED}{q.name}[lane];")
        if checked:
            finite = f"{operand(balanced_sum([f'({q.name} - {q.name})' for q in checked]))} == FLAPSYM_REAL(0.0)"
            inside = [c for q in checked for c in domain_comparisons(q, bp.expression)]
            inside = " & ".join(f"({c})" for c in inside) if inside else "1"
            statuses.append({"parameters": once, "tested": tested, "finite": finite, "inside": inside})
            if once:
                parameter_check = {"reads": [f"const double {q.name} = in[0][{m}];" for m, q in enumerate(inp.quantities)
                                             if q in checked], "finite": finite, "inside": inside}
    at = [f"block[({k}u*FLAPSYM_POINTS_BLOCK) + lane]" for k in range(total)]
    finite_result = balanced_sum([f"({v} - {v})" for v in at])
    stores, offset = [], 0
    for k, size in enumerate(sizes):
        stores.append({"index": k, "offset": offset, "size": size})
        offset += size
    if shared is not None:
        computed += [f"const double {sym} = shared[({k}u*FLAPSYM_POINTS_BLOCK) + lane];"
                     for k, sym in enumerate(shared["symbols"])]
    helpers = sorted(set(body.helpers) | set(shared["helpers"] if shared else ()))
    return {"gathers": gathers, "computed": computed, "statuses": statuses[::-1], "parameter_check": parameter_check,
            "body": body.lines, "helpers": helpers, "shared": shared,
            "total": total, "finite_result": f"{operand(finite_result)} == FLAPSYM_REAL(0.0)", "stores": stores}
