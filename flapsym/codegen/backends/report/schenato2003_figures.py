"""schenato2003 figures: the mean wrench of the thorax-filtered PWM drive against input frequency and
duty cycle (the paper's Figs 4-5, Eq 18), from `derivation.schenato2003.model.pwm_mean_wrench`."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from flapsym.derivation.schenato2003 import model
from flapsym.runtime.figure_style import new_figure, on_grid, save_pdf

from .figures import ReportFigure

NOMINAL_HZ, NOMINAL_DUTY = 150.0, 0.5  # the paper's nominal square wave (Sec. III)
# 25 x 21 evaluations of the model: smooth maps, and a bounded cost if each evaluation is slow
FREQUENCIES_HZ = np.linspace(120.0, 180.0, 25)
DUTIES = np.linspace(0.3, 0.7, 21)


def mean_wrench_maps(pwm_mean_wrench) -> np.ndarray:
    """3 x duties x frequencies: (f_z, f_x, tau_y) over the grid, in the model's SI units (N, N m)."""
    out = np.empty((3, DUTIES.size, FREQUENCIES_HZ.size))
    for i, duty in enumerate(DUTIES):
        for j, freq in enumerate(FREQUENCIES_HZ):
            out[:, i, j] = [float(v) for v in pwm_mean_wrench(float(freq), float(duty))]
    return np.array([on_grid(m) for m in out])


_PANELS = ((r"mean $\bar f_z$ (mN)", 1e3, "Fig. 5"), (r"mean $\bar f_x$ (mN)", 1e3, "Fig. 4, left"),
           (r"mean $\bar\tau_y$ ($\mu$N m)", 1e6, "Fig. 4, right"))


def maps_figure(maps: np.ndarray, path: Path) -> None:
    fig = new_figure(6.3, 2.5)
    axes = fig.subplots(1, 3, sharey=True)
    for k, (ax, values, (name, scale, source)) in enumerate(zip(axes, maps, _PANELS)):
        shown = values * scale
        filled = ax.contourf(FREQUENCIES_HZ, DUTIES, shown, levels=15, cmap="viridis")
        fig.colorbar(filled, ax=ax, location="top", label=f"{name}, {source}", shrink=0.95)
        if k > 0 and shown.min() < 0 < shown.max():  # the sign changes that give the four quadrants
            ax.contour(FREQUENCIES_HZ, DUTIES, shown, levels=[0.0], colors="white", linewidths=1.0)
        ax.plot([NOMINAL_HZ], [NOMINAL_DUTY], marker="+", color="red", markersize=8)
        ax.set_xlabel("input frequency (Hz)")
    axes[0].set_ylabel("duty cycle $d$")
    save_pdf(fig, path)


def figures(paper: str, out_dir: Path, vehicle_files: dict | None = None) -> list[ReportFigure]:
    """The model's figures below out_dir (they depend on no vehicle file)."""
    rel = f"figures/{paper}-mean-wrench.pdf"
    maps_figure(mean_wrench_maps(model.pwm_mean_wrench), out_dir / rel)
    return [ReportFigure(
        rel,
        r"Mean wrench of the thorax-filtered PWM drive (Eq 18) against the square wave's frequency and "
        r"duty cycle, with the model's default parameters: the paper's Figs 4--5. The cross marks the nominal "
        r"%g\,Hz, $d = %g$; white lines are the zero contours of $\bar f_x$ and $\bar\tau_y$, whose signs "
        r"split the plane into the four quadrants of the paper's table." % (NOMINAL_HZ, NOMINAL_DUTY))]
