"""generated/c/README.md: the library for a firmware engineer, from what the rest of generated/c is rendered
from: the libraries and their sources (targets.py), the status codes, and every function's inputs with
their units and declared domains (the interfaces). The Cortex-M4 figures per function are the cortex_m4
backend's (its own README beside this folder), which this one names."""
from __future__ import annotations

import re

import jinja2

from . import status
from .interface import ArrayIn, PaperInterface, ScalarIn, StructIn


def cell(text: str) -> str:
    """Text for a Markdown table cell (a `|` of the text, as in |delta|, would end the cell)."""
    return str(text).replace("|", "\\|")


def _quantity(q, where: str) -> dict:
    return {"name": where, "unit": q.unit, "domain": q.domain.text(q.name), "why": q.domain.why,
            "meaning": q.meaning}


def _inputs(fn) -> list[dict]:
    rows = []
    for arg in fn.args:
        if isinstance(arg, StructIn):
            rows.append({"name": f"*{arg.name}", "unit": "", "domain": f"each field's (`{arg.struct.c_name}`, above)",
                         "why": "", "meaning": arg.struct.summary})
        elif isinstance(arg, ScalarIn):
            rows.append(_quantity(arg.quantity, arg.name))
        else:
            assert isinstance(arg, ArrayIn)
            rows += [_quantity(q, f"{arg.name}[{k}] = {q.name}") for k, q in enumerate(arg.elements)]
    return rows


def _outputs(fn) -> list[dict]:
    out = []
    for o in fn.outputs:
        shape = f"[{o.size}]" if o.kind == "array" else ""
        layout = f"; rows {{{', '.join(o.row_names)}}}, columns {{{', '.join(o.col_names)}}}" if o.col_names else ""
        out.append({"name": f"{o.name}{shape}", "unit": o.unit, "meaning": o.summary + layout})
    return out


def _prototype(header: str, name: str) -> str:
    found = re.search(rf"^((?:int |const char \*){name}\(.*\));$", header, re.M)
    if found is None:
        raise ValueError(f"{name} is not declared in its header")
    return found.group(1)


def _header(paper: PaperInterface, text: str, constants=()) -> dict:
    structs = {st.c_name: st for fn in paper.functions for arg in fn.args if isinstance(arg, StructIn)
               for st in [arg.struct]}
    structs.update({o.struct.c_name: o.struct for fn in paper.functions for o in fn.outputs if o.struct is not None})
    defined = set(re.findall(r"^} (\w+);$", text, re.M))
    return {
        "name": f"flapsym/{paper.stem}.h",
        "summary": paper.summary if not paper.unit else
        f"the {paper.unit} functions of {paper.paper}, in a header and source of their own (linked only where called)",
        "functions": [{"prototype": _prototype(text, f"{paper.prefix}_{fn.name}"), "summary": fn.summary,
                       "inputs": _inputs(fn), "outputs": _outputs(fn)} for fn in paper.functions],
        "structs": [{"name": st.c_name, "summary": st.summary,
                     "fields": [_quantity(f, f.name) for f in st.fields]}
                    for name, st in sorted(structs.items()) if name in defined],
        "constants": [{"name": c.c_name + ("" if c.scalar else f"[{len(c.values)}]"), "unit": c.unit,
                       "meaning": f"{c.summary}: `{c.source}`'s {c.output}"} for c in constants],
        "hover": [],
    }


def _hover_header(ctl, text: str) -> dict:
    return {"name": f"flapsym/{ctl.key}_hover.h", "summary": f"the hover controller of {ctl.vehicle.name}",
            "functions": [{"prototype": p, "summary": "", "inputs": [], "outputs": []}
                          for p in re.findall(rf"^(int {ctl.prefix}_\w+\(.*\));$", text, re.M)],
            "structs": [], "constants": [], "hover": [ctl.prefix]}


def library_readme(env: jinja2.Environment, build: dict, papers: list[PaperInterface], folded: list,
                   hovering: list, files: dict[str, str]) -> str:
    """The README's text. build: what CMakeLists.txt and sources.mk were rendered with; files: the
    rendered headers (each prototype is read from its header, as printed)."""
    def text(stem: str) -> str:
        return files[f"include/flapsym/{stem}.h"]

    controllers = {ctl.key: ctl for ctl in hovering}
    headers = {"flapsym": [_header(p, text(p.stem)) for p in papers]}
    for lib in folded:
        headers[f"flapsym_{lib.key}"] = [_header(lib.interface, text(lib.key), lib.constants)] + (
            [_hover_header(controllers[lib.key], text(f"{lib.key}_hover"))] if lib.key in controllers else [])
    codes = [{"name": name, "value": value, "string": status.string(name)} for name, value, _ in status.CODES]
    example = build["vehicles"][0] if build["vehicles"] else None
    text = env.get_template("README.md.j2").render(**build, headers=headers, codes=codes, unknown=status.UNKNOWN,
                                                    example=example)
    # the template's optional parts leave runs of blank lines: one between blocks, as Markdown has them
    return re.sub(r"\n{3,}", "\n\n", text).strip() + "\n"

