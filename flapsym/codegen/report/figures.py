"""The report's figures: which paper has which, and how a figure is saved so that its bytes repeat.

Each paper with figures has a module `codegen.report.<paper>_figures` whose `figures(out_dir)` writes
PDFs into out_dir and returns a `ReportFigure` per file. A PDF repeats byte for byte when the style
starts from Matplotlib's defaults (no matplotlibrc of the machine), the date and producer entries are
dropped, and fonts are embedded as Type 3 (Matplotlib writes those glyphs itself; TrueType subsetting
would stamp the font with the time). The DejaVu Sans used is the copy bundled with Matplotlib: its font
list puts its own fonts before the system's, and the first of equally good matches wins.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

import matplotlib
import numpy as np
import matplotlib.style
from matplotlib.figure import Figure

matplotlib.use("Agg")

# The PDF information dictionary: None removes an entry. No date, no tool or version of the machine.
PDF_METADATA = {"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None}

STYLE = {
    "pdf.fonttype": 3,
    "pdf.compression": 6,
    "svg.hashsalt": "flapsym",
    "path.simplify": False,  # every computed sample is drawn
    "font.family": "DejaVu Sans",
    "font.size": 8.5,
    "mathtext.fontset": "cm",
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.2,
    "legend.fontsize": 7.5,
    "figure.dpi": 100,
}

FIGURE_MODULES = {
    "doman2009": "flapsym.codegen.report.doman2009_figures",
    "schenato2003": "flapsym.codegen.report.schenato2003_figures",
}


@dataclass(frozen=True)
class ReportFigure:
    """A figure file (relative to the report's directory) with its LaTeX caption."""

    path: str
    caption: str
    width: str = r"\linewidth"


def new_figure(width_in: float, height_in: float) -> Figure:
    """A Matplotlib figure independent of pyplot's global state."""
    return Figure(figsize=(width_in, height_in), layout="constrained")


def style():
    """Matplotlib's default style with the report's settings, whatever the machine's matplotlibrc."""
    return matplotlib.style.context(["default", STYLE])


def save_pdf(fig: Figure, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="pdf", metadata=PDF_METADATA)


# Plotted data are rounded to this many significant digits of the array's largest magnitude: the models
# are evaluated to ~1e-13 relative, and a machine's libm or SIMD kernels move the last digits, so a grid
# 1e-6 of the scale (a millionth of the plot's height, far below what a PDF coordinate resolves) absorbs that.
PLOT_DIGITS = 6


def on_grid(values, digits: int = PLOT_DIGITS) -> np.ndarray:
    """`values` rounded to a grid of 10^-digits of their largest magnitude (a power of ten), so that the
    figure's bytes are the same on every machine; round-off zeros become exact zeros."""
    values = np.asarray(values, float)
    largest = float(np.max(np.abs(values))) if values.size else 0.0
    if largest == 0.0 or not math.isfinite(largest):
        return values
    step = 10.0 ** (math.floor(math.log10(largest)) - digits)
    return np.round(values / step) * step


def figures_for(paper: str, out_dir: Path, vehicles: dict | None = None) -> list[ReportFigure]:
    """The figures of one paper, written below out_dir; none for a paper without a figure module.
    `vehicles` are the run's vehicle files (key -> codegen.vehicles.Vehicle)."""
    module = FIGURE_MODULES.get(paper)
    if module is None:
        return []
    with style():
        return import_module(module).figures(out_dir, vehicles)
