"""Vectorised point loops for the Python API (generated/python/kernels.c).

A declared function whose outputs are closed forms (no branch, no wrap of time) and whose C function
refuses nothing but its inputs and non-finite results is evaluated here over blocks of BLOCK points:
the block's inputs are gathered into one array per quantity, the outputs computed in one loop without
a branch, which the compiler vectorises across points (GCC if-converts no loop that calls a function,
so the checks are a loop of their own), with glibc's vector sin and cos (libmvec) where the build
supports them. The outputs are printed from the declaration's expressions with the C backend's CSE.
Every point, a lone one or the last of a batch, takes the same vector path (a short block repeats its
last point), so a point's value does not depend on the batch it is in. The checks are the C backend's
own comparisons of the declared domains, in the C's order of inputs, so a point refused here is one
the C refuses.
"""
from __future__ import annotations

import sympy as sp

from flapsym.codegen.c.declared import generic_program
from flapsym.codegen.c.interface import Function as CFunction
from flapsym.codegen.c.printer import operand
from flapsym.codegen.c.program import BodyPrinter
from flapsym.codegen.c.source import balanced_sum, domain_comparisons
from flapsym.derivation.exports import Export, checked_fields

BLOCK = 8  # points per block: a multiple of 2, 4 and 8 doubles (SSE2, AVX2, AVX-512), so no scalar tail
INDENT = "    "
LOCALS = {"first", "count", "in", "stride", "out", "status", "lane", "point", "code", "result", "block"}
GATHERED = "points_"  # prefix of the block's array of one input quantity


def vectorisable(export: Export, c_function: CFunction) -> bool:
    """Closed-form outputs and no singularity guard in the C function (its refusals are then the input
    checks and a non-finite result, which a per-point status reproduces)."""
    if c_function.program.guards:
        return False
    return not any(v.has(sp.Piecewise, sp.Mod) for out in export.outputs for v in out.values())


def kernel(export: Export) -> dict:
    """What templates/python/kernels.c.j2 prints for one function: the loads of the inputs it reads,
    the per-input status, the outputs' program, and where each output's values go."""
    sizes = [out.size for out in export.outputs]
    total = sum(sizes)
    bp = BodyPrinter(INDENT)
    program = generic_program(export)
    body = bp.program(program, [f"result[{k}]" for k in range(total)], level=2)
    used = program.free_symbols()
    gathers, computed, tested, statuses = [], [], [], []
    for k, inp in enumerate(export.inputs):
        checked = checked_fields(export, inp)
        for m, q in enumerate(inp.quantities):
            if q.symbol in used or q in checked:
                if q.name in LOCALS:
                    raise ValueError(f"{export.name}: input {q.name!r} clashes with a local of the point loop")
                gathers.append((f"{GATHERED}{q.name}", f"in[{k}][(point*stride[{k}]) + {m}]"))
                (computed if q.symbol in used else []).append(f"const double {q.name} = {GATHERED}{q.name}[lane];")
                (tested if q in checked else []).append(f"const double {q.name} = {GATHERED}{q.name}[lane];")
        if checked:
            finite = f"{operand(balanced_sum([f'({q.name} - {q.name})' for q in checked]))} == FLAPSYM_REAL(0.0)"
            inside = [c for q in checked for c in domain_comparisons(q, bp.expression)]
            statuses.append((finite, " & ".join(f"({c})" for c in inside) if inside else "1"))
    at = [f"block[({k}u*FLAPSYM_POINTS_BLOCK) + lane]" for k in range(total)]
    finite_result = balanced_sum([f"({v} - {v})" for v in at])
    stores, offset = [], 0
    for k, size in enumerate(sizes):
        stores.append({"index": k, "offset": offset, "size": size})
        offset += size
    return {"gathers": gathers, "computed": computed, "tested": tested, "statuses": statuses[::-1],
            "body": body.lines, "helpers": sorted(body.helpers),
            "total": total, "finite_result": f"{operand(finite_result)} == FLAPSYM_REAL(0.0)", "stores": stores}
