"""The Python API's backend: generated/python/, what `flapsym.doman2009` and `flapsym.schenato2003` need
to evaluate the generated C at many points without SymPy.

- `points.c` and `points.h`: for every declared function, `<prefix>_<name>_points(n, in, stride, out,
  status)`, a loop calling the C function at n points. Input k of point i starts at in[k] + i*stride[k]
  (stride 0 broadcasts one value to every point); output k of point i is out[k][i*size .. ]; status[i]
  is the C function's status (status may be NULL: only the count of refused points is returned). The
  header is plain enough for cffi's cdef.
- `kernels.c`: the same loops, vectorised across points, for the functions codegen/backends/python/kernels.py
  can print that way (compiled with flags of their own: see build_native.py).
- `<paper>.json`: the declaration as data: per function its inputs (kind, size, field names, units,
  the domains as `exports.domain_table` gives them) and its outputs (shape, units, row and column names).
"""
from __future__ import annotations

import json
from pathlib import Path

import jinja2

from flapsym.codegen.backends import c as c_backend
from flapsym.codegen.backends.python import kernels as python_kernels
from flapsym.codegen.pipeline import Context, emitter, write_text
from flapsym.derivation import papers
from flapsym.derivation.exports import PaperExports, domain_table

SUBDIR = "python"
TEMPLATES = Path(__file__).resolve().parent / "templates"


def _environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), trim_blocks=True,
                              lstrip_blocks=True, keep_trailing_newline=True, undefined=jinja2.StrictUndefined)


def declaration(declared: PaperExports) -> dict:
    """A paper's exports as JSON-ready data (no SymPy objects: bounds are plain numbers)."""
    functions = []
    for export in declared.functions:
        inputs = domain_table(export)
        for entry, inp in zip(inputs, export.inputs):
            entry["units"] = [q.unit for q in inp.quantities]
            entry["summary"] = inp.summary
            entry["record"] = inp.record.name if inp.record is not None else None
        outputs = [{"name": o.name, "kind": o.kind, "shape": _shape(o), "unit": o.unit, "summary": o.summary,
                    "rows": [[c.name, c.unit] for c in o.rows], "cols": [[c.name, c.unit] for c in o.cols],
                    "record": o.record.name if o.record is not None else None}
                   for o in export.outputs]
        functions.append({"name": export.name, "summary": export.summary, "equations": export.equations,
                          "c_function": f"flapsym_{declared.paper}_{export.name}",
                          "inputs": inputs, "outputs": outputs})
    records = {r.name: [[q.name, q.unit, q.meaning] for q in r.fields] for r in declared.records}
    return {"paper": declared.paper, "citation": declared.citation, "records": records, "functions": functions}


def hover_declaration(ctl) -> dict:
    """A vehicle's hover controller as data for the Python API: its C functions, sizes, inputs and the
    status codes its update returns."""
    from flapsym.codegen.backends.c import status

    return {"vehicle": ctl.key, "name": ctl.vehicle.name, "model": ctl.paper, "prefix": ctl.prefix,
            "inputs": [str(q) for q in ctl.plant.inputs], "wings": len(ctl.flight.wings), "states": 13,
            "status": {str(v): m for _, v, m in status.CODES}}


def _shape(out) -> list[int]:
    """The NumPy shape of one point's output: () for a scalar, (rows,) or (rows, cols)."""
    if out.kind == "scalar":
        return []
    return [len(out.rows), len(out.cols)] if out.cols else [len(out.rows)]


def _loops(declared: PaperExports, c_functions: dict) -> list[dict]:
    """What the templates need of each function: its C arguments, built from in[]/out[] pointers, or
    its vectorised loop (`kernel`) where python_kernels can print one."""
    loops = []
    for export in declared.functions:
        name = f"flapsym_{declared.paper}_{export.name}"
        if python_kernels.vectorisable(export, c_functions[name]):
            loops.append({"name": name, "kernel": python_kernels.kernel(export)})
            continue
        args, before, after = [], [], []
        for k, inp in enumerate(export.inputs):
            base = f"in[{k}] + ((ptrdiff_t)i * stride[{k}])"
            if inp.kind == "record":
                c_type = f"flapsym_{declared.paper}_{inp.record.name}"
                before.append((c_type, inp.name, base, [q.name for q in inp.quantities]))
                args.append(f"&{inp.name}")
            elif inp.kind == "scalar":
                args.append(f"in[{k}][(ptrdiff_t)i * stride[{k}]]")
            else:
                args.append(base)
        for k, out in enumerate(export.outputs):
            size = out.shape[0] * out.shape[1]
            place = f"out[{k}] + (i * {size}u)"
            if out.kind == "record":
                c_type = f"flapsym_{declared.paper}_{out.record.name}"
                after.append((c_type, f"{out.name}_out", place, [q.name for q in out.record.fields]))
                args.append(f"&{out.name}_out")
            else:
                args.append(place)
        loops.append({"name": name, "kernel": None, "args": args, "records_in": before, "records_out": after})
    return loops


@emitter("python", needs=("c",))
def emit(out: Path, ctx: Context, c: c_backend.Library) -> Path:
    declared = [papers.exports(p) for p in sorted(ctx.catalogues)]
    env = _environment()
    c_functions = {f"{i.prefix}_{f.name}": f for i in c.interfaces for f in i.functions}
    paper_loops = [(d.paper, _loops(d, c_functions)) for d in declared]
    target = out / SUBDIR
    headers = list(c.headers)  # every header of the C library: a model's functions may span several
    keys = [ctl.key for ctl in c.controllers]
    write_text(target / "points.h", env.get_template("points.h.j2").render(papers=paper_loops, controllers=keys))
    write_text(target / "points.c", env.get_template("points.c.j2").render(papers=paper_loops, headers=headers,
                                                                           controllers=keys))
    write_text(target / "kernels.c", env.get_template("kernels.c.j2").render(
        papers=paper_loops, block=python_kernels.BLOCK, bessel=c_backend.bessel_context()))
    for d in declared:
        write_text(target / f"{d.paper}.json", json.dumps(declaration(d), indent=2))
    for ctl in c.controllers:
        write_text(target / f"{ctl.key}_hover.json", json.dumps(hover_declaration(ctl), indent=2))
