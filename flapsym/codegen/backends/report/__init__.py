"""The LaTeX report backend: every catalogue in the context, with figures, into generated/report/.

Writes `report/flapsym-derivations.tex` and `report/figures/*.pdf`; `typeset.build_pdf` turns them
into the PDF (a build output, never committed). The flight figures are flown on the CasADi functions of
the same tree (its casadi/, written before the report: the emitter runs last).
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from flapsym.runtime import locations
from flapsym.codegen.pipeline import Context, emitter, write_text

from . import document
from .figures import figures_for

SUBDIR = "report"


@emitter("report", last=True)
def emit(out: Path, ctx: Context) -> None:
    _emit(out, ctx, out / "casadi")


def _emit(out: Path, ctx: Context, functions: Path) -> None:
    """The report below out/report/, its flight figures flown on the CasADi functions in `functions`
    (none for a paper whose flight functions are not there)."""
    from .flight_figures import section

    root = out / SUBDIR
    figures = {paper: figures_for(paper, root, ctx.vehicles) for paper in sorted(ctx.catalogues)}
    flights = [s for s in (section(paper, root, ctx.vehicles, functions) for paper in sorted(ctx.catalogues)) if s]
    write_text(root / f"{document.TEMPLATE.removesuffix('.j2')}", document.render(ctx.catalogues, figures, flights))


def write_report(tree: Path, ctx: Context) -> Path:
    """Render the report alone and swap it in for tree/report/ (the rest of the tree, generated/, untouched)."""
    target = tree / SUBDIR
    tree.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".report-new-", dir=tree.parent))  # beside the tree: same file system
    try:
        functions = tree / "casadi"  # the tree's own functions, else the checkout's or the installed ones
        _emit(tmp, ctx, functions if functions.is_dir() else locations.generated_data() / "casadi")
        target.parent.mkdir(parents=True, exist_ok=True)
        if target.exists():
            os.replace(target, tmp / "old")  # removed with tmp
        os.replace(tmp / SUBDIR, target)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return target
