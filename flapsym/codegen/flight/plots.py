"""Plots of a simulation (`flapsym simulate --plots DIR`): build output, never written into generated/."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .open_loop import QUANTITIES


def open_loop_plots(directory: Path, craft, m: dict) -> list[Path]:
    """trajectories.png: the instantaneous against the averaged model at the nominal period;
    convergence.png: each deviation against T on log-log axes with its fitted slope."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    directory.mkdir(parents=True, exist_ok=True)
    run = m["runs"][0]
    t = run.times * 1e3
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    panels = (("position [mm]", slice(0, 3), 1e3), ("velocity [m/s]", slice(3, 6), 1.0),
              ("attitude quaternion", slice(6, 10), 1.0), ("body rate [rad/s]", slice(10, 13), 1.0))
    for ax, (label, rows, scale) in zip(axes.flat, panels):
        for k in range(rows.start, rows.stop):
            line, = ax.plot(t, run.states[:, k] * scale, lw=0.8)
            ax.plot(t, run.averaged[:, k] * scale, "--", color=line.get_color(), lw=1.2)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t [ms]")
    fig.suptitle(f"{craft.paper} ({craft.name}): flapping (solid) against averaged (dashed), T = {run.period * 1e3:.3g} ms")
    fig.tight_layout()
    paths = [directory / "trajectories.png"]
    fig.savefig(paths[0], dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    periods = np.array(m["periods_s"]) * 1e3
    for ax, measure in zip(axes, ("largest", "drift", "oscillation")):
        for q in QUANTITIES:
            v = m["measures"][f"{q}_{measure}"]
            ax.loglog(periods, v["values"], "o-", label=f"{q}: {v['fitted_order']:.2f} (predicted {v['predicted_order']})")
        ax.set_title(measure)
        ax.set_xlabel("T [ms]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.tight_layout()
    paths.append(directory / "convergence.png")
    fig.savefig(paths[1], dpi=120)
    plt.close(fig)
    return paths


def hover_plots(directory: Path, craft) -> list[Path]:
    """hover.png: the first nominal perturbation flown at T, T/2, T/4: the error blocks against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .flights import fly_hover
    from .hover import BLOCKS, FACTORS, PERTURBATIONS, design

    directory.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for k in FACTORS:
        ck = craft.scaled(k)
        t, e, _, _ = fly_hover(ck, design(ck), PERTURBATIONS[0], int(round(150 / k)))
        for ax, (name, rows) in zip(axes.flat, BLOCKS.items()):
            ax.semilogy(t, np.linalg.norm(e[:, rows], axis=1), lw=0.7, label=f"T = {ck.period * 1e3:.3g} ms")
            ax.set_ylabel(f"|{name} error|")
            ax.grid(alpha=0.3, which="both")
    axes[0, 0].legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{craft.paper} ({craft.name}): hover from a perturbed state, LQR on the averaged model")
    fig.tight_layout()
    path = directory / "hover.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [path]
