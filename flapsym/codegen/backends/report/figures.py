"""The report's figures: which paper has which.

Each paper with figures has a module `codegen.backends.report.<paper>_figures` whose `figures(out_dir)`
writes PDFs into out_dir and returns a `ReportFigure` per file, drawn in `runtime.figure_style`.
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

from flapsym.runtime.figure_style import style

FIGURE_MODULES = {
    "doman2009": "flapsym.codegen.backends.report.doman2009_figures",
    "schenato2003": "flapsym.codegen.backends.report.schenato2003_figures",
}


@dataclass(frozen=True)
class ReportFigure:
    """A figure file (relative to the report's directory) with its LaTeX caption."""

    path: str
    caption: str
    width: str = r"\linewidth"


def first_vehicle(paper: str, vehicles: dict | None, default: Path):
    """The run's first vehicle file of the paper (by file name), else the file `default`: the vehicle a
    paper's figures are drawn at."""
    from flapsym.runtime import vehicle_files

    chosen = [v for _, v in sorted((vehicles or {}).items()) if v.paper == paper]
    return chosen[0] if chosen else vehicle_files.load(default)


def figures_for(paper: str, out_dir: Path, vehicles: dict | None = None) -> list[ReportFigure]:
    """The figures of one paper, written below out_dir; none for a paper without a figure module.
    `vehicles` are the run's vehicle files (key -> codegen.vehicles.Vehicle)."""
    module = FIGURE_MODULES.get(paper)
    if module is None:
        return []
    with style():
        return import_module(module).figures(out_dir, vehicles)
