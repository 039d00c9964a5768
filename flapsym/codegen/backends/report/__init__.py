"""The LaTeX report backend: every catalogue in the context, with figures, into generated/report/.

Writes `report/flapsym-derivations.tex` and `report/figures/*.pdf`; `typeset.build_pdf` turns them
into the PDF (a build output, never committed). The flight figures are flown on the CasADi functions of
the same tree (the CasADi emitter's result, which the report's emitter needs).
"""
from __future__ import annotations

from pathlib import Path

from flapsym.codegen.pipeline import Context, emitter, write_text

from ..catalogue import with_stability
from . import document
from .figures import figures_for

SUBDIR = "report"


@emitter("report", needs=("casadi", "stability", "hover_in_loop"))
def emit(out: Path, ctx: Context, casadi: Path, stability: dict, hover_in_loop: dict) -> Path:
    """The report below out/report/, its flight figures flown on the CasADi functions in the directory
    `casadi` (none for a model whose flight functions are not there), and the hovering vehicles'
    generated controllers (their designs: derivation/hover_control.py; their flights in the loop: the
    hover_in_loop backend's), and the Floquet stability of their hover loops (the stability backend's
    analysis, its entries after each model's own)."""
    from flapsym.derivation.hover_control import designs

    from .controllers import in_loop_figures
    from .flight_figures import section
    from .stability_figures import section as stability_section

    functions = casadi
    root = out / SUBDIR
    figures = {paper: figures_for(paper, root, ctx.vehicles) for paper in sorted(ctx.catalogues)}
    flights = [s for s in (section(paper, root, ctx.vehicles, functions) for paper in sorted(ctx.catalogues)) if s]
    sections = [stability_section(s, root) for _, s in sorted(stability.items())]
    write_text(root / f"{document.TEMPLATE.removesuffix('.j2')}",
               document.render(with_stability(ctx.catalogues, stability), figures, flights, designs(ctx.vehicles),
                               sections, in_loop_figures(hover_in_loop, root)))
    return root
