"""The input checks of a generated function, from its declared domains: in line, or from a table of bounds."""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .interface import Quantity, StructIn
from .printer import operand

INDENT = "    "
# The size-optimised build's part of a source (FLAPSYM_COMPACT is 1 there, 0 in other builds; see
# codegen/backends/c/templates/src/paper.c.j2)
COMPACT = "#if FLAPSYM_COMPACT"


def _symmetric(q: Quantity) -> bool:
    """-h < x < h (or with <= on both sides): for finite x the same as |x| < h, one compare instead of two."""
    d = q.domain
    return (d.lo is not None and d.hi is not None and d.lo_closed == d.hi_closed
            and sp.simplify(sp.sympify(d.lo) + sp.sympify(d.hi)) == 0)


def domain_comparisons(q: Quantity, code) -> list[str]:
    d = q.domain
    if _symmetric(q):  # the values are finite here: finiteness is checked before every domain
        return [f"FLAPSYM_FABS({q.name}) {'<=' if d.hi_closed else '<'} {operand(code(d.hi))}"]
    parts = []
    if d.lo is not None:
        parts.append(f"{q.name} {'>=' if d.lo_closed else '>'} {operand(code(d.lo))}")
    if d.hi is not None:
        parts.append(f"{q.name} {'<=' if d.hi_closed else '<'} {operand(code(d.hi))}")
    return parts


@dataclass(frozen=True)
class Validator:
    """A static function checking every value of one struct or array argument."""
    name: str
    prototype: str | None  # None: no function, the call checks the table directly
    body: tuple[str, ...]
    call: str = ""  # the expression that checks an argument `{}`

    def check(self, arg_name: str) -> str:
        return self.call.format(arg_name) if self.call else f"{self.name}({arg_name})"


TABLE_CHECK = 3  # from this many values on, their constant bounds are checked from a table by one loop


def domain_type(paper: str) -> str:
    """The type of one entry of a domain table in src/<paper>.c: a name of that file's own, as every
    typedef name must be unique across the library (MISRA C:2012 5.6, 5.7)."""
    return f"flapsym_domain_{paper}"


def element_offset(k: int) -> str:
    """The byte offset of element k of a flapsym_real array: unsigned like sizeof, and no operation without
    effect (MISRA C:2012 10.4, 2.2: not `0*sizeof(..)` or `1*sizeof(..)`)."""
    if k == 0:
        return "0u"
    return "sizeof(flapsym_real)" if k == 1 else f"{k}u*sizeof(flapsym_real)"


def _numeric(bound) -> bool:
    return bound is not None and not sp.sympify(bound).free_symbols


INFINITE = "(flapsym_real)INFINITY"  # a missing bound in a domain table


def _table_entry(q: Quantity, offset: str, code) -> str:
    """{lo, hi, offset, closed} of flapsym_domain: a missing or symbolic bound is an infinite one here
    (a symbolic bound is then tested in line)."""
    d = q.domain
    lo = code(d.lo) if _numeric(d.lo) else f"-{INFINITE}"
    hi = code(d.hi) if _numeric(d.hi) else INFINITE
    closed = (1 if _numeric(d.lo) and d.lo_closed else 0) | (2 if _numeric(d.hi) and d.hi_closed else 0)
    return f"{{{lo}, {hi}, {offset}, {closed}}}"


def check_lines(quantities: list[Quantity], code, paper: str) -> list[str]:
    """Finiteness of all, then each domain (bounds may use the others, which are then finite).

    Many values (TABLE_CHECK or more) are checked by the shared flapsym_check_domains from a constant
    table (data, not code: a few bytes of .rodata per value instead of a compare and branch each), from
    a local array of them, in size-optimised builds; bounds naming other values stay in line."""
    if not quantities:
        return []
    if len(quantities) >= TABLE_CHECK:
        return [COMPACT, *_compact_lines(quantities, code, paper, None, None), "#else",
                *_inline_lines(quantities, code), "#endif"]
    return _inline_lines(quantities, code)


def _compact_lines(quantities: list[Quantity], code, paper: str, values: str | None,
                   offsets: list[str] | None) -> list[str]:
    """The FLAPSYM_COMPACT_CHECKS form: a table of the constant bounds (block scope: only this function
    reads it), checked by flapsym_check_domains, then the symbolic bounds in line."""
    lines = []
    if values is None:
        values = "checked"
        lines.append(f"const flapsym_real checked[{len(quantities)}] = {{{', '.join(q.name for q in quantities)}}};")
        offsets = [element_offset(k) for k in range(len(quantities))]
    entries = [_table_entry(q, off, code) for q, off in zip(quantities, offsets)]
    lines.append(f"static const {domain_type(paper)} domains[{len(quantities)}] = {{")
    lines += [INDENT + e + ("," if k + 1 < len(entries) else "") for k, e in enumerate(entries)]
    lines += ["};", f"const int status_domains = flapsym_check_domains({values}, domains, {len(quantities)});",
              "if (status_domains != FLAPSYM_OK) {", INDENT + "return status_domains;", "}"]
    for q in quantities:
        d = q.domain
        conds = []
        if _symmetric(q) and not _numeric(d.hi):
            conds.append(domain_comparisons(q, code)[0])
        elif d.lo is not None and not _numeric(d.lo):
            conds.append(f"{q.name} {'>=' if d.lo_closed else '>'} {operand(code(d.lo))}")
        if d.hi is not None and not _numeric(d.hi) and not _symmetric(q):
            conds.append(f"{q.name} {'<=' if d.hi_closed else '<'} {operand(code(d.hi))}")
        if conds:
            lines += [f"if (!({join_conditions('&&', conds)})) {{", INDENT + "return FLAPSYM_ERR_DOMAIN;", "}"]
    return lines


def _inline_lines(quantities: list[Quantity], code) -> list[str]:
    """One test on the path every valid call takes, the exact status only when it fails.

    x - x is 0 for finite x and NaN otherwise, so a sum of such differences (a balanced tree: its latency
    grows with the logarithm of the count) is 0 exactly when every value is finite. A value between two
    constant bounds needs no term of its own: NaN and the infinities fail its comparisons. When the test
    fails, the finiteness of every value decides between FLAPSYM_ERR_NONFINITE and FLAPSYM_ERR_DOMAIN, as
    checking every value's finiteness before any domain would."""
    bounded = [q for q in quantities if _numeric(q.domain.lo) and _numeric(q.domain.hi)]
    unbounded = [q for q in quantities if q not in bounded]
    conds = [c for q in quantities for c in domain_comparisons(q, code)]
    if unbounded:
        conds.insert(0, f"{operand(balanced_sum([f'({q.name} - {q.name})' for q in unbounded]))} == FLAPSYM_REAL(0.0)")
    total = balanced_sum([f"({q.name} - {q.name})" for q in quantities])
    if not bounded and len(conds) == 1:  # finiteness is the whole test
        return [f"if (!({conds[0]})) {{", INDENT + "return FLAPSYM_ERR_NONFINITE;", "}"]
    return [f"if (!({join_conditions('&&', conds)})) {{",
            INDENT + f"return ({operand(total)} == FLAPSYM_REAL(0.0)) ? FLAPSYM_ERR_DOMAIN : FLAPSYM_ERR_NONFINITE;",
            "}"]


def balanced_sum(terms: list[str]) -> str:
    if len(terms) == 1:
        return terms[0]
    mid = (len(terms) + 1) // 2
    return f"{operand(balanced_sum(terms[:mid]))} + {operand(balanced_sum(terms[mid:]))}"


def join_conditions(op: str, conditions: list[str]) -> str:
    """conditions joined by a logical operator, each parenthesised where it is a binary operation."""
    return conditions[0] if len(conditions) == 1 else f" {op} ".join(operand(c) for c in conditions)


def validator(arg, code, paper: str) -> Validator:
    """The static function checking a struct or array argument, named after its paper's source file as
    well as the argument (`flapsym_check_doman2009_u`): two files' checks of a `u` differ."""
    if isinstance(arg, StructIn):
        quantities = list(arg.struct.fields)
        short = arg.struct.c_name.split("_", 2)[-1]
        prototype = f"static int flapsym_check_{paper}_{short}(const {arg.struct.c_name} *v)"
        sources = [f"v->{q.name}" for q in quantities]
        offsets = [f"offsetof({arg.struct.c_name}, {q.name})" for q in quantities]
    else:
        quantities = list(arg.elements)
        short = arg.name
        prototype = f"static int flapsym_check_{paper}_{short}(const flapsym_real v[{len(quantities)}])"
        sources = [f"v[{k}]" for k in range(len(quantities))]
        offsets = [element_offset(k) for k in range(len(quantities))]
    own = {q.symbol for q in quantities}
    for q in quantities:
        for bound in (q.domain.lo, q.domain.hi):
            if bound is not None and not sp.sympify(bound).free_symbols <= own:
                raise ValueError(f"the domain of {q.name} refers to values outside its argument")
    all_reads = [f"const flapsym_real {q.name} = {s};" for q, s in zip(quantities, sources)]
    inline = all_reads + _inline_lines(quantities, code)
    name = f"flapsym_check_{paper}_{short}"
    if len(quantities) < TABLE_CHECK:
        return Validator(name, prototype, tuple(inline + ["return FLAPSYM_OK;"]))
    # FLAPSYM_COMPACT_CHECKS: the table and its call first, then the symbolic bounds in line, reading
    # only the values they name
    named = set().union(*[sp.sympify(b).free_symbols for q in quantities for b in (q.domain.lo, q.domain.hi)
                          if b is not None and not _numeric(b)])
    named |= {q.symbol for q in quantities if any(b is not None and not _numeric(b)
                                                   for b in (q.domain.lo, q.domain.hi))}
    reads = [r for q, r in zip(quantities, all_reads) if q.symbol in named]
    lines = _compact_lines(quantities, code, paper, "v", offsets)
    end = lines.index("};") + 1  # the table, then the call and its status test (four lines)
    compact = [*lines[:end + 4], *reads, *lines[end + 4:]]
    body = [COMPACT, *compact, "#else", *inline, "#endif", "return FLAPSYM_OK;"]
    return Validator(name, prototype, tuple(body))
