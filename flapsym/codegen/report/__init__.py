"""The LaTeX report backend: every catalogue in the context, with figures, into generated/report/.

Writes `report/flapsym-derivations.tex` and `report/figures/*.pdf`; `typeset.build_pdf` turns them
into the PDF (a build output, never committed).
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from flapsym.codegen.pipeline import Context, emitter, write_text

from . import document
from .figures import figures_for

SUBDIR = "report"


@emitter("report")
def emit(out: Path, ctx: Context) -> None:
    root = out / SUBDIR
    figures = {paper: figures_for(paper, root, ctx.vehicles) for paper in sorted(ctx.catalogues)}
    write_text(root / f"{document.TEMPLATE.removesuffix('.j2')}", document.render(ctx.catalogues, figures))


def write_report(tree: Path, ctx: Context) -> Path:
    """Render the report alone and swap it in for tree/report/ (the rest of the tree, generated/, untouched)."""
    target = tree / SUBDIR
    tree.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".report-new-", dir=tree.parent))  # beside the tree: same file system
    try:
        emit(tmp, ctx)
        target.parent.mkdir(parents=True, exist_ok=True)
        if target.exists():
            os.replace(target, tmp / "old")  # removed with tmp
        os.replace(tmp / SUBDIR, target)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return target
