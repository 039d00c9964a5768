"""The stability pictures of `flapsym stability --plots DIR`: the multipliers in the complex plane beside
exp(T lambda) of the averaged design, and the spectral radius against the wingbeat period for both gains.
Plotted data go on a grid of powers of two (runtime.figure_style.on_panel_grid), as the flight figures':
for the report's PDFs a coarse one, REPORT_BITS (2^-10 of the largest value, about 1e-3: the multipliers
move by ~3e-9 when the integration's tolerance goes from 1e-10 to 1e-11, another machine's last bits far
less), so that every machine writes the same bytes.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from flapsym.runtime.figure_style import FLIGHT_BITS, new_figure, on_panel_grid, save_pdf, style

REPORT_BITS = 10
SIZE = (5.0, 4.2)


def _points(values, bits: int):
    """(real parts, imaginary parts) of [re, im] pairs on the grid, in lexicographic order: the order an
    eigenvalue routine returns them in is not the same everywhere (seen between two environments here)."""
    v = np.array(values, float)
    re, im = on_panel_grid([v[:, 0], v[:, 1]], bits)
    order = np.lexsort((im, re))
    return re[order], im[order]


def multipliers(fig, result: dict, bits: int = FLIGHT_BITS) -> None:
    ax = fig.add_subplot(1, 1, 1)
    angle = np.linspace(0, 2 * np.pi, 361)
    ax.plot(np.cos(angle), np.sin(angle), color="0.7", linewidth=0.8)
    predicted = np.array(result["against_averaging"]["runs"][0]["predicted"])
    for orbit, marker in zip(result["orbit"]["by_order"], "o^"):
        re, im = _points(orbit["multipliers"], bits)
        ax.plot(re, im, marker, markersize=4, fillstyle="none",
                label=f"flapping, starts taken in order {tuple(orbit['order'])}")
    re, im = _points(predicted, bits)
    ax.plot(re, im, "x", markersize=4, color="k", label=r"averaged design: $e^{T\lambda}$")
    ax.set_aspect("equal")
    ax.set_xlabel("real part")
    ax.set_ylabel("imaginary part")
    ax.set_title(f"{result['paper']}, {result['vehicle']}: multipliers at T = {result['period_s'] * 1e3:.2f} ms", fontsize=9)
    ax.legend(loc="lower left", fontsize=7)


def radius(fig, result: dict, bits: int = FLIGHT_BITS) -> None:
    ax = fig.add_subplot(1, 1, 1)
    for kind, marker in zip(("fixed", "redesigned"), "os"):
        curve = [p for p in result["frontier"][kind]["curve"] if p["radius"] is not None]
        T, = on_panel_grid([[p["period_s"] * 1e3 for p in curve]], bits)
        r, = on_panel_grid([[p["radius"] for p in curve]], bits)
        label = {"fixed": "gain fixed (the averaged design)", "redesigned": "gain redesigned at each T"}[kind]
        ax.plot(T, r, marker + "-", markersize=3.5, label=label)
    ax.axhline(1.0, color="0.5", linewidth=0.8)
    ax.set_xlabel("wingbeat period T (ms), the averaged wrench fixed")
    ax.set_ylabel("growth per wingbeat (spectral radius)")
    ax.set_title(f"{result['paper']}, {result['vehicle']}: growth per wingbeat", fontsize=9)
    ax.legend(fontsize=7)


DRAWINGS = {"multipliers": multipliers, "radius": radius}


def _drawn(paths, result: dict, bits: int, save) -> list[Path]:
    """Each of DRAWINGS into its path (in DRAWINGS' order), saved by save(fig, path)."""
    with style():
        for path, draw in zip(paths, DRAWINGS.values()):
            fig = new_figure(*SIZE, layout="constrained")
            draw(fig, result, bits)
            save(fig, path)
    return list(paths)


def stability_plots(directory: Path, result: dict) -> list[Path]:
    """<paper>-<vehicle file>-multipliers.png and -radius.png in directory."""
    directory.mkdir(parents=True, exist_ok=True)
    stem = f"{result['paper']}-{result['vehicle_file']}"
    return _drawn([directory / f"{stem}-{name}.png" for name in DRAWINGS], result, FLIGHT_BITS,
                  lambda fig, path: fig.savefig(path, dpi=150))


def report_pdfs(directory: Path, result: dict) -> list[Path]:
    """<paper>-floquet-multipliers.pdf and -floquet-radius.pdf in directory, on the report's grid."""
    return _drawn([directory / f"{result['paper']}-floquet-{name}.pdf" for name in DRAWINGS], result,
                  REPORT_BITS, save_pdf)
