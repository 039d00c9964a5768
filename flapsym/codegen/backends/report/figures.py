"""The report's figures: which model has which, and the vehicle each is drawn at.

A model with figures names its report extras (`backends["report"]` of its description), a module whose
`figures(out_dir, vehicles)` writes PDFs into out_dir and returns a `ReportFigure` per file, drawn in
`runtime.figure_style`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from flapsym.runtime.figure_style import style
from flapsym.runtime.models import model, names


@dataclass(frozen=True)
class ReportFigure:
    """A figure file (relative to the report's directory) with its LaTeX caption."""

    path: str
    caption: str
    width: str = r"\linewidth"


def first_vehicle(paper: str, vehicles: dict | None):
    """The run's first vehicle file of the model (by file name), else the model's default vehicle file:
    the vehicle a model's figures are drawn at."""
    from flapsym.runtime import vehicle_files

    chosen = [v for _, v in sorted((vehicles or {}).items()) if v.paper == paper]
    return chosen[0] if chosen else vehicle_files.load(model(paper).default_vehicle)


def figures_for(paper: str, out_dir: Path, vehicles: dict | None = None) -> list[ReportFigure]:
    """The figures of one model, written below out_dir: its report extras' `figures` (none for a model
    without). `vehicles` are the run's vehicle files (key -> runtime.vehicle_files.VehicleFile)."""
    extras = model(paper).backend("report") if paper in names() else None  # a bare catalogue: none
    if extras is None:
        return []
    with style():
        return extras.figures(paper, out_dir, vehicles)
