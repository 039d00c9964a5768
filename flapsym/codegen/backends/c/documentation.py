"""The comments of the generated C: a function's header comment and a struct's field documentation."""
from __future__ import annotations

import textwrap

from .interface import Function, PaperInterface, Quantity, ScalarIn, StructIn


def documentation(paper: PaperInterface, fn: Function, reads, whole: list[str]) -> list[str]:
    lines = [fn.summary, "", f"Source: {paper.model or paper.paper}, {fn.equations}."]
    lines.append("")
    lines.append("Inputs:")
    for arg in fn.args:
        if isinstance(arg, StructIn) and arg.name in whole:
            lines.append(f"  {arg.name}: {arg.struct.c_name}; every field is checked against its domain (see the")
            lines.append("    struct).")
        elif isinstance(arg, StructIn):
            checked = [q.name for q, src in reads if src.startswith(f"{arg.name}->")]
            lines.append(f"  {arg.name}: {arg.struct.c_name}; reads and checks {', '.join(checked)} only.")
        elif isinstance(arg, ScalarIn):
            q = arg.quantity
            lines.append(f"  {q.name} [{q.unit}]: {describe(q)}.")
        else:
            lines.append(f"  {arg.name}[{len(arg.elements)}]: {arg.summary}:")
            for k, q in enumerate(arg.elements):
                lines.append(f"    {arg.name}[{k}] = {q.name} [{q.unit}]: {describe(q)}.")
    lines.append("Outputs (written only when the function returns FLAPSYM_OK):")
    for out in fn.outputs:
        where = "" if out.kind != "array" else f"[{out.size}]"
        lines.append(f"  {out.name}{where}: {out.summary} [{out.unit}].")
        if out.col_names:
            lines.append(f"    rows {{{', '.join(out.row_names)}}}, columns {{{', '.join(out.col_names)}}}.")
    lines.append("Returns FLAPSYM_OK, or FLAPSYM_ERR_NULL (a NULL pointer), FLAPSYM_ERR_NONFINITE (an input is "
                 "NaN or infinite), FLAPSYM_ERR_DOMAIN (an input is outside its domain above), "
                 + ("FLAPSYM_ERR_SINGULAR (see below), " if fn.program.guards else "")
                 + "FLAPSYM_ERR_RANGE (a result overflowed). Arguments are checked in order, each for "
                 "finiteness before its domain.")
    for note in fn.notes:
        lines.append(note)
    if fn.program.guard_text:
        lines.append("FLAPSYM_ERR_SINGULAR when one of these vanishes (|value| <= 64 epsilon times the sum of "
                     "the magnitudes of its terms, or that sum is below FLAPSYM_MIN / FLAPSYM_EPSILON, where "
                     "underflow has taken its digits): " + "; ".join(fn.program.guard_text) + ".")
    return wrap(lines)


def describe(q: Quantity) -> str:
    """`meaning; domain (why)` (the domain once: some meanings state it already)."""
    domain = q.domain.text(q.name)
    text = q.meaning if domain in q.meaning else f"{q.meaning}; {domain}"
    return f"{text} ({q.domain.why})" if q.domain.why else text


def struct_documentation(struct) -> list[str]:
    return [f"{f.name} [{f.unit}]: {describe(f)}." for f in struct.fields]


def wrap(lines: list[str], width: int = 100) -> list[str]:
    """Wrap comment lines, continuing each at its own indentation plus two spaces."""
    out = []
    for line in lines:
        indent = len(line) - len(line.lstrip())
        out += textwrap.wrap(line, width, subsequent_indent=" " * (indent + 2), break_on_hyphens=False,
                             break_long_words=False) or [""]
    return out
