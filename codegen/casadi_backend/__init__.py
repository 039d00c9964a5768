"""The CasADi backend: each paper's model as casadi.Function files in generated/casadi/.

A paper takes part by listing FunctionSpecs in a module named after it (doman2009.py) and by an entry
in PAPER_SPECS; `emit` builds, saves and documents every function of every verified paper listed.
Adding a paper: write <paper>.py with SPECS (inputs from its model's PARAMS / INPUTS with their units,
outputs as its model's functions with component names and units), add it to PAPER_SPECS, and give
tests/test_casadi_backend.py its Points in SAMPLERS (a sampler of admissible inputs, and the steps and
half-stroke switch times for finite differences of its wrench); the generic tests then cover it.
"""
from __future__ import annotations

from importlib import import_module
from pathlib import Path

import casadi as ca

from codegen.pipeline import Context, emitter, write_text

from .functions import FunctionSpec, build

SUBDIR = "casadi"
TEMPLATES = Path(__file__).resolve().parents[2] / "templates" / "casadi"

# paper id -> module holding its SPECS
PAPER_SPECS = {
    "doman2009": "codegen.casadi_backend.doman2009",
    "schenato2003": "codegen.casadi_backend.schenato2003",
}


def specs_of(paper: str) -> tuple[FunctionSpec, ...]:
    if paper not in PAPER_SPECS:
        raise ValueError(f"paper must be one of {sorted(PAPER_SPECS)}, got {paper!r}")
    return import_module(PAPER_SPECS[paper]).SPECS


def render_readme(built: list[tuple[FunctionSpec, ca.Function]]) -> str:
    from jinja2 import Environment, FileSystemLoader, StrictUndefined

    env = Environment(loader=FileSystemLoader(TEMPLATES), undefined=StrictUndefined,
                      keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)
    papers: dict[str, list] = {}
    for spec, fn in built:
        papers.setdefault(spec.paper, []).append({"spec": spec, "instructions": fn.n_instructions()})
    from .bessel import TERMS, X_MAX

    return env.get_template("README.md.j2").render(papers=papers, j1_terms=TERMS, j1_max=X_MAX)


@emitter("casadi")
def emit(out: Path, ctx: Context) -> None:
    target = out / SUBDIR
    target.mkdir(parents=True, exist_ok=True)
    built = []
    for paper in sorted(p for p in ctx.catalogues if p in PAPER_SPECS):
        for spec in specs_of(paper):
            fn = build(spec)
            fn.save(str(target / spec.file_name))
            built.append((spec, fn))
    write_text(target / "README.md", render_readme(built))
