"""The CasADi backend: each paper's model as casadi.Function files in generated/casadi/.

Every function a paper declares (derivation/<paper>/exports.py) becomes one, with its declared inputs,
outputs, units and domains; `emit` builds, saves and documents every function of every verified paper
in the registry (flapsym.runtime.models). Adding a model: its declaration, and its Points in the SAMPLERS
of tests/codegen/backends/casadi/test_casadi_backend.py (a sampler of admissible inputs, and the steps
and half-stroke switch times for finite differences of its wrench); the generic tests then cover it.
"""
from __future__ import annotations

from pathlib import Path

import casadi as ca

from flapsym.codegen.pipeline import Context, emitter, write_text
from flapsym.derivation import papers

from .functions import FunctionSpec, build, specs

SUBDIR = "casadi"
TEMPLATES = Path(__file__).resolve().parent / "templates"

def specs_of(paper: str) -> tuple[FunctionSpec, ...]:
    return specs(papers.exports(paper))


def render_readme(built: list[tuple[FunctionSpec, ca.Function]], controllers=()) -> str:
    from jinja2 import Environment, FileSystemLoader, StrictUndefined

    env = Environment(loader=FileSystemLoader(TEMPLATES), undefined=StrictUndefined,
                      keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)
    papers: dict[str, list] = {}
    for spec, fn in built:
        papers.setdefault(spec.paper, []).append({"spec": spec, "instructions": fn.n_instructions()})
    from .bessel import TERMS, X_MAX

    return env.get_template("README.md.j2").render(papers=papers, j1_terms=TERMS, j1_max=X_MAX,
                                                   controllers=list(controllers))


@emitter("casadi")
def emit(out: Path, ctx: Context) -> Path:
    """Every verified model's functions as .casadi files, each hovering vehicle's controller functions
    (hover_controller.py) and their README; the directory they are in."""
    from . import hover_controller

    target = out / SUBDIR
    target.mkdir(parents=True, exist_ok=True)
    built = []
    for paper in sorted(ctx.catalogues):
        for spec in specs_of(paper):
            fn = build(spec)
            fn.save(str(target / spec.file_name))
            built.append((spec, fn))
    averaged = {spec.paper: fn for spec, fn in built if spec.name == "averaged_flight_dynamics"}
    controllers = hover_controller.emit(target, ctx.vehicles, averaged)
    write_text(target / "README.md", render_readme(built, controllers))
    return target
