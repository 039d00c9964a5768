"""The style every figure of flapsym is drawn in (the report's and `flapsym simulate --plots`), and how a
figure is saved and its data rounded so that its bytes repeat on every machine.

A PDF repeats byte for byte when the style starts from Matplotlib's defaults (no matplotlibrc of the
machine), the date and producer entries are dropped, and fonts are embedded as Type 3 (Matplotlib writes
those glyphs itself; TrueType subsetting would stamp the font with the time). The DejaVu Sans used is the
copy bundled with Matplotlib: its font list puts its own fonts before the system's, and the first of
equally good matches wins.
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import matplotlib.style
import numpy as np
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

def new_figure(width_in: float, height_in: float, layout: str | None = "constrained") -> Figure:
    """A Matplotlib figure independent of pyplot's global state. layout=None: the caller sets the margins
    (constrained layout draws the figure twice: half the flight figures' drawing time)."""
    return Figure(figsize=(width_in, height_in), layout=layout)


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


# Integrated data (the flight figures) differ between machines by more than a last bit, so they go on a
# coarser grid, reached by exact operations only (frexp, ldexp: powers of two), the same on every machine.
# Open loop: the runs differ by up to ~1e-10 of their size; 2^-17 (about 1e-5) makes a changed byte a
# 1e-4 chance. Hover: the feedback sets the inputs, and CVODES's step choices amplify its gains' last bits
# to ~1e-8 of the error's size; 2^-11 (and 2^-14 of a log panel's largest) keep that near 1e-3.
FLIGHT_BITS = 17
FEEDBACK_BITS, FEEDBACK_FLOOR_BITS = 11, 14


def on_panel_grid(arrays, bits: int = FLIGHT_BITS) -> list[np.ndarray]:
    """The arrays of one panel rounded to one grid, a step of 2^-bits to 2^(1-bits) of the largest
    magnitude among them all: a line that is zero but for round-off is plotted as zero, not as its noise."""
    arrays = [np.asarray(a, float) for a in arrays]
    largest = max((float(np.max(np.abs(a))) for a in arrays if a.size), default=0.0)
    if largest == 0.0 or not math.isfinite(largest):
        return arrays
    step = math.ldexp(1.0, math.frexp(largest)[1] - bits)
    return [np.round(a / step) * step + 0.0 for a in arrays]  # + 0.0: no -0 from a negative round-off


def on_log_grid(values, bits: int = FLIGHT_BITS, floor_bits: int | None = None,
                floor: float = 1e-12) -> np.ndarray:
    """Each value rounded to `bits` significant bits (for logarithmic axes, where one grid would erase the
    small values), and with floor_bits to no finer than 2^-floor_bits of the largest (a small value carries
    the absolute noise of the large ones); values below `floor` times the largest (round-off) become zero."""
    values = np.asarray(values, float)
    largest = float(np.max(np.abs(values))) if values.size else 0.0
    if largest == 0.0 or not math.isfinite(largest):
        return values
    shift = np.frexp(values)[1] - bits  # each value's own step, 2^shift
    if floor_bits is not None:
        shift = np.maximum(shift, math.frexp(largest)[1] - floor_bits)
    out = np.ldexp(np.round(np.ldexp(values, -shift)), shift)
    return np.where(np.abs(values) >= floor * largest, out, 0.0) + 0.0
