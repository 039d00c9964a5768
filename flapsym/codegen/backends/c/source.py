"""The C text of one function, from a Function: its signature, its body and the static subroutines it calls.

Body order: NULL checks, reading the inputs the program needs, finiteness checks, domain checks
(domain_checks.py), the program (results into a local array), singularity guards, finiteness of the
results, then the stores: outputs are written only when every check passed. The function's header
comment is documentation.py's.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import count

import sympy as sp

from .documentation import documentation
from .domain_checks import COMPACT, INDENT, balanced_sum, check_lines, join_conditions, validator
from .interface import ArrayIn, Function, Output, PaperInterface, Quantity, ScalarIn, StructIn
from .printer import operand, real_literal
from .program import BodyPrinter, Call, Let, Program

INLINE_FINITE_CHECK = 4  # up to this many results, no call of flapsym_all_finite


@dataclass
class FunctionCode:
    c_name: str
    parameters: list[str]
    doc: list[str]
    body: list[str]
    helpers: set[str]
    validators: list = None
    subroutines: list = None
    compact_only: frozenset = frozenset()  # names of the subroutines only the size-optimised build calls

    @property
    def prototype(self) -> str:
        return f"int {self.c_name}({', '.join(self.parameters)})"


def _output_parameter(out: Output) -> str:
    if out.kind == "scalar":
        return f"flapsym_real *{out.name}"
    if out.kind == "struct":
        return f"{out.struct.c_name} *{out.name}"
    return f"flapsym_real {out.name}[{out.size}]"


def _input_parameter(arg) -> str:
    if isinstance(arg, StructIn):
        return f"const {arg.struct.c_name} *{arg.name}"
    if isinstance(arg, ScalarIn):
        return f"flapsym_real {arg.name}"
    return f"const flapsym_real {arg.name}[{len(arg.elements)}]"


def _reads(fn: Function, used: set[sp.Symbol]) -> list[tuple[Quantity, str]]:
    """(quantity, C expression reading it) for every input the function checks or uses: all scalars and
    array elements, and the struct fields that the program or a domain bound needs."""
    reads: list[tuple[Quantity, str]] = []
    for arg in fn.args:
        if isinstance(arg, StructIn):
            need = set(used)
            for f in arg.struct.fields:  # a field bounded by another field needs that one too
                if f.symbol in need:
                    need |= f.domain.depends_on
            reads += [(f, f"{arg.name}->{f.name}") for f in arg.struct.fields if f.symbol in need]
        elif isinstance(arg, ScalarIn):
            reads.append((arg.quantity, ""))
        else:
            reads += [(q, f"{arg.name}[{k}]") for k, q in enumerate(arg.elements)]
    return reads


def _earlier(values: list[sp.Expr], key) -> dict[int, int]:
    """{k: j} for each value whose key equals that of an earlier value j (the first such)."""
    first: dict[sp.Expr, int] = {}
    out = {}
    for k, v in enumerate(values):
        kv = key(v)
        if kv in first:
            out[k] = first[kv]
        else:
            first[kv] = k
    return out


def _bilinear_terms(program) -> list[tuple[int, int, int]] | None:
    """(result, coefficient, basis) index triples when the program is a Call of a coefficient subroutine,
    one Let of basis values, and results that are sums of coefficient times basis value (the averaged
    models: codegen.backends.c.regressor); None for any other program."""
    steps = program.steps
    if len(steps) != 2 or not isinstance(steps[0], Call) or not isinstance(steps[1], Let) or program.guards:
        return None
    coefs = {c: k for k, c in enumerate(steps[0].targets)}
    basis = {b: k for k, b in enumerate(steps[1].targets)}
    if len(coefs) > 255 or len(basis) > 255 or len(program.results) > 255:
        return None
    terms = []
    for i, value in enumerate(program.results):
        for term in sp.Add.make_args(value):
            if term == 0:
                continue
            factors = sp.Mul.make_args(term)
            c = [f for f in factors if f in coefs]
            b = [f for f in factors if f in basis]
            if len(factors) != 2 or len(c) != 1 or len(b) != 1:
                return None
            terms.append((i, coefs[c[0]], basis[b[0]]))
    return terms


def _table_lines(program, terms: list[tuple[int, int, int]], computed: int) -> list[str]:
    """r as the sum of the program's terms, from a table (three bytes a term instead of its code)."""
    call, let = program.steps
    coefficients = f"{call.sub.name.removeprefix('flapsym_')}_0"
    lines = [f"const flapsym_real basis[{len(let.targets)}] = {{{', '.join(str(b) for b in let.targets)}}};",
             f"/* each term {{i, c, b}}: r[i] += {coefficients}[c]*basis[b] */",
             f"static const unsigned char terms[{len(terms)}][3] = {{"]
    lines += [INDENT + f"{{{i}, {c}, {b}}}" + ("," if k + 1 < len(terms) else "") for k, (i, c, b) in enumerate(terms)]
    lines += ["};", f"flapsym_combine({coefficients}, basis, terms, {len(terms)}, r, {computed});"]
    return lines


def _constant(value: sp.Expr) -> str | None:
    """The C literal of a constant result, None for any other."""
    return real_literal(value) if value.is_number else None


def _guard_scale(guard: sp.Expr) -> sp.Expr:
    """The sum of the magnitudes of a guard's terms: the size its rounding error is relative to."""
    return sp.Add(*[sp.Abs(t) for t in sp.Add.make_args(sp.expand(guard))])


def function_code(paper: PaperInterface, fn: Function) -> FunctionCode:
    c_name = f"{paper.prefix}_{fn.name}"
    programs = [fn.program] + ([fn.compact_program] if fn.compact_program is not None else [])
    used = set().union(*[pr.free_symbols() for pr in programs])
    called = set().union(*[step.sub.program.free_symbols() for pr in programs for step in pr.steps
                           if isinstance(step, Call)])
    # a function checks exactly the struct fields it reads: a struct it reads whole by the struct's
    # shared validator, one it reads in part (stroke: A and eta) by those fields' checks here
    whole, part = [], {}
    for arg in fn.args:
        if isinstance(arg, StructIn):
            need = [q for q, _ in _reads(fn, used | called) if q in arg.struct.fields]
            if len(need) == len(arg.struct.fields):
                whole.append(arg)
            else:
                part[arg.name] = need
    reads = [(q, src) for q, src in _reads(fn, used | called)
             if not src or any(src.startswith(f"{n}->") for n in part) or q.symbol in used]
    names = {q.name for q, _ in reads}
    clash = names & {o.name for o in fn.outputs}
    if clash:
        raise ValueError(f"{c_name}: output names clash with inputs: {clash}")
    missing = {sym.name for sym in used} - names
    if missing:
        raise ValueError(f"{c_name}: program reads symbols no argument provides: {sorted(missing)}")

    bp = BodyPrinter(INDENT)
    body: list[str] = []
    pointers = [a.name for a in fn.args if not isinstance(a, ScalarIn)] + [o.name for o in fn.outputs]
    body.append("")  # the declaration of r, once its size is known
    checked = whole + [a for a in fn.args if isinstance(a, ArrayIn)]
    if checked:
        body.append("int status;")
    if pointers:
        body.append(f"if ({join_conditions('||', [f'{n} == NULL' for n in pointers])}) {{")
        body.append(INDENT + "return FLAPSYM_ERR_NULL;")
        body.append("}")
    # arguments are checked in their order: a struct read whole or an array by its shared validator,
    # struct fields read in part and scalars in line, consecutive ones by one test
    validators = []
    checked_names = {q.name for n in part for q in part[n]}
    sources = dict((q.name, src) for q, src in reads if src)
    pending: list = []

    def flush():
        if pending:
            body.extend(f"const flapsym_real {q.name} = {sources[q.name]};" for q in pending if q.name in checked_names)
            body.extend(check_lines(list(pending), bp.expression, paper.stem))
            pending.clear()

    for arg in fn.args:
        if arg in checked:
            flush()
            v = validator(arg, bp.expression, paper.stem)
            validators.append(v)
            body += [f"status = {v.check(arg.name)};", "if (status != FLAPSYM_OK) {", INDENT + "return status;", "}"]
        elif isinstance(arg, StructIn):
            pending.extend(part.get(arg.name, []))
        elif isinstance(arg, ScalarIn):
            pending.append(arg.quantity)
    flush()
    late = [(q, src) for q, src in reads if src and q.name not in checked_names]
    if len(programs) == 1 and _bilinear_terms(programs[0]) is not None:
        programs.append(programs[0])  # the size-optimised build sums its terms from a table
    # (a size-optimised program that sums its terms from a table shares no steps with the other build's)
    shared = _common_tail(*programs) if len(programs) == 2 and programs[1] is not programs[0] and \
        _bilinear_terms(programs[1]) is None else 0
    if len(programs) == 1:
        code = _program_lines(fn, programs[0], reads, late, BodyPrinter(INDENT), None)
        body += code.lines
        codes = [code]
        compact_codes = []
    elif shared:
        # the builds' programs differ only in their first steps (allocation: where E's entries come
        # from): those per build, the rest (the elimination, checks and stores) once
        numbers = [count(), count()]  # each build's temporaries from x0, the shared ones after both
        heads = [_head_lines(Program(pr.steps[:-shared]), Program(pr.steps[-shared:]), late,
                             BodyPrinter(INDENT, n)) for pr, n in zip((programs[1], programs[0]), numbers)]
        tail = Program(programs[0].steps[-shared:], programs[0].results, programs[0].guards,
                       programs[0].guard_text)
        after = count(max(next(n) for n in numbers))
        codes = [*heads, _program_lines(fn, tail, reads, [], BodyPrinter(INDENT, after), None)]
        body += [COMPACT, *heads[0].lines, "#else", *heads[1].lines, "#endif",
                 *codes[2].lines]
        compact_codes = [heads[0]]
    else:  # the size-optimised build has a program of its own (less code, the same results)
        codes = [_program_lines(fn, pr, reads, late, BodyPrinter(INDENT), build)
                 for pr, build in ((programs[1], "compact"), (programs[0], "inline"))]
        body += [COMPACT, *codes[0].lines, "#else", *codes[1].lines, "#endif"]
        compact_codes = [codes[0]]
    body[0] = f"flapsym_real r[{max(max(c.computed for c in codes), 1)}];"
    helpers = bp.out.helpers.union(*[c.helpers for c in codes])
    subroutines = [sub for c in codes for sub in c.subroutines]
    for sub in subroutines:
        if not any(isinstance(a, StructIn) and a.name == sub.struct_name and a.struct == sub.struct
                   for a in fn.args) and sub.struct is not None:
            raise ValueError(f"{c_name} calls {sub.name} without its struct argument {sub.struct_name}")
    either_build = {sub.name for c in codes if all(c is not k for k in compact_codes) for sub in c.subroutines}
    compact_only = frozenset(sub.name for c in compact_codes for sub in c.subroutines) - either_build
    return FunctionCode(c_name, [_input_parameter(a) for a in fn.args] + [_output_parameter(o) for o in fn.outputs],
                        documentation(paper, fn, reads, [a.name for a in whole]), body, helpers, validators,
                        subroutines, compact_only)


@dataclass
class _ProgramLines:
    lines: list[str]
    helpers: set[str]
    subroutines: list
    computed: int


def _common_tail(a: Program, b: Program) -> int:
    """How many last steps two programs with the same results and guards share."""
    if a.results != b.results or a.guards != b.guards:
        return 0
    n = 0
    while n < min(len(a.steps), len(b.steps)) and a.steps[-1 - n] == b.steps[-1 - n]:
        n += 1
    return n


def _head_lines(head: Program, tail: Program, late, bp: BodyPrinter) -> _ProgramLines:
    """One build's first steps, after the reads that they or the shared rest (`tail`) need."""
    used = head.free_symbols() | tail.free_symbols()
    lines = [f"const flapsym_real {q.name} = {src};" for q, src in late if q.symbol in used]
    emitted = bp.program(head, [], level=0)
    return _ProgramLines(lines + emitted.lines, set(emitted.helpers), emitted.subroutines, 0)


def _program_lines(fn: Function, program, reads, late, bp: BodyPrinter, build: str | None) -> _ProgramLines:
    """The part of a body after the input checks: the reads the program needs, the program (results
    into r), its guards, the results' finiteness and the stores. `build` is "compact" or "inline" when
    these lines serve one build only, None when they serve both (each choosing its own checks)."""
    used = program.free_symbols()  # a subroutine reads the struct fields it needs itself
    lines = [f"const flapsym_real {q.name} = {src};" for q, src in late if q.symbol in used]

    def either(compact: list[str], inline: list[str]) -> list[str]:
        if build == "compact":
            return compact
        if build == "inline":
            return inline
        return [COMPACT, *compact, "#else", *inline, "#endif"]

    # an output that is a checked input (params_from_geometry's alpha) is stored from its local directly
    inputs = {q.symbol for q, _ in reads}
    where: list[str] = []  # per output element: its C source at the store
    results = []
    for v in program.results:
        if v in inputs:
            where.append(v.name)
        else:
            where.append(f"r[{len(results)}]")
            results.append(v)
    computed = len(results)
    guard_names = []
    result_names = [f"r[{k}]" for k in range(computed)]
    for k, g in enumerate(program.guards):
        results += [g, _guard_scale(g)]
        guard_names.append((f"guard{k}", f"scale{k}"))
        result_names += [f"guard{k}", f"scale{k}"]
    if guard_names:
        lines += [f"flapsym_real {n};" for pair in guard_names for n in pair]  # one declaration each (12.3)
    terms = _bilinear_terms(program) if build == "compact" and not guard_names else None
    if terms is None:
        # a result equal to an earlier one is copied from it rather than computed again
        copies = {k: j for k, j in _earlier(results[:computed], lambda v: v).items()
                  if not (results[k].is_number or results[k].is_Symbol)}
        keep = [k for k in range(len(results)) if k not in copies]
        emitted = bp.program(Program(program.steps, tuple(results[k] for k in keep)),
                             [result_names[k] for k in keep], level=0)
        lines += emitted.lines + [f"r[{k}] = r[{j}];" for k, j in copies.items()]
    else:
        emitted = bp.program(Program(program.steps, ()), [], level=0)
        lines += emitted.lines + _table_lines(program, terms, computed)
        emitted.helpers.add("combine")
    for g, sc in guard_names:
        lines.append(f"if (!((FLAPSYM_FABS({g}) > (FLAPSYM_SINGULAR_TOLERANCE*{sc})) && ({sc} >= FLAPSYM_GUARD_FLOOR))) {{")
        lines.append(INDENT + "return FLAPSYM_ERR_SINGULAR;")
        lines.append("}")
    # results checked in line, as a balanced sum (x*0 is 0 for finite x, NaN otherwise), skipping the
    # constants and a result equal to an earlier one or to its negation; a size-optimised build checks
    # many results by one shared loop instead
    repeats = _earlier(results[:computed], lambda v: -v if v.could_extract_minus_sign() else v)
    varying = [k for k, v in enumerate(results[:computed]) if not v.is_number and k not in repeats]
    shared_loops = False
    if varying:
        total = balanced_sum([f"r[{k}]*FLAPSYM_REAL(0.0)" for k in varying])
        inline = [f"if (!({operand(total)} == FLAPSYM_REAL(0.0))) {{", INDENT + "return FLAPSYM_ERR_RANGE;", "}"]
        if len(varying) > INLINE_FINITE_CHECK:
            # the sum of the results first, about half the operations: it is finite when they all are,
            # and when it is not (one is not, or finite ones overflowed in the sum) the exact test decides
            fast = f"({operand(balanced_sum([f'r[{k}]' for k in varying]))}*FLAPSYM_REAL(0.0))"
            inline = [f"if (!({fast} == FLAPSYM_REAL(0.0)) && !({operand(total)} == FLAPSYM_REAL(0.0))) {{",
                      INDENT + "return FLAPSYM_ERR_RANGE;", "}"]
        if computed > INLINE_FINITE_CHECK:
            lines += either([f"if (!flapsym_all_finite(r, {computed})) {{", INDENT + "return FLAPSYM_ERR_RANGE;",
                             "}"], inline)
            shared_loops = build != "inline"
        else:
            lines += inline
    offset = 0
    stores = False
    for out in fn.outputs:
        mine = where[offset:offset + out.size]
        if out.kind == "scalar":
            lines.append(f"*{out.name} = {mine[0]};")
        elif out.kind == "struct":
            lines += [f"{out.name}->{f.name} = {src};" for f, src in zip(out.struct.fields, mine)]
        elif mine == [f"r[{int(mine[0][2:-1]) + k}]" for k in range(out.size)] if mine[0].startswith("r[") else False:
            # a size-optimised build copies by one shared loop; others store each element, a constant as
            # its literal, so that r is only ever indexed by constants and the compiler keeps it in registers
            start = mine[0][2:-1]
            each = [f"{out.name}[{k}] = {_constant(results[int(src[2:-1])]) or src};" for k, src in enumerate(mine)]
            lines += either([f"flapsym_store({'r' if start == '0' else f'&r[{start}]'}, {out.size}, {out.name});"],
                            each)
            stores = stores or build != "inline"
        else:
            lines += [f"{out.name}[{k}] = {src};" for k, src in enumerate(mine)]
        offset += out.size
    lines.append("return FLAPSYM_OK;")
    helpers = emitted.helpers | bp.out.helpers | ({"store"} if stores else set()) | \
        ({"all_finite"} if shared_loops else set()) | ({"guards"} if guard_names else set())
    return _ProgramLines(lines, helpers, emitted.subroutines, computed)


@dataclass(frozen=True)
class SubroutineCode:
    name: str
    prototype: str
    comment: str
    body: tuple[str, ...]
    helpers: frozenset[str]


def subroutine_code(sub) -> SubroutineCode:
    """A static void function: reads the struct fields it needs, writes its results to out[]."""
    n = len(sub.program.results)
    params = ([f"const {sub.struct.c_name} *{sub.struct_name}"] if sub.struct is not None else [])
    params += [f"flapsym_real {s}" for s in sub.inputs] + [f"flapsym_real out[{n}]"]
    used = sub.program.free_symbols()
    fields = [f for f in sub.struct.fields if f.symbol in used] if sub.struct is not None else []
    missing = used - set(sub.inputs) - {f.symbol for f in fields}
    if missing:
        raise ValueError(f"{sub.name} reads symbols it is not given: {sorted(map(str, missing))}")
    bp = BodyPrinter(INDENT)
    lines = [f"const flapsym_real {f.name} = {sub.struct_name}->{f.name};" for f in fields]
    emitted = bp.program(sub.program, [f"out[{k}]" for k in range(n)], level=0)
    if emitted.subroutines:
        raise ValueError(f"{sub.name}: subroutines do not call subroutines")
    return SubroutineCode(sub.name, f"static void {sub.name}({', '.join(params)})", sub.comment,
                          tuple(lines + emitted.lines), frozenset(emitted.helpers))
