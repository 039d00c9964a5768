"""The report's stability section: per paper that hovers, the Floquet multipliers of the flapping hover
loop beside the averaged design's exp(T lambda), and the growth per wingbeat against the wingbeat period
for the fixed and the redesigned gain (simulator/stability.py, drawn by simulator/stability_plots.py on
the report's coarse grid). The text says what is computed and what averaging predicts, never a measured
number: the frontier's digits are `flapsym stability`'s (--json), another machine's last bits differ.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .figures import ReportFigure


@dataclass(frozen=True)
class StabilitySection:
    paper: str
    vehicle: str
    figures: list[ReportFigure]


def section(stability, out_dir: Path) -> StabilitySection:
    """A model's part (the stability backend's analysis of it), its two PDFs below out_dir/figures."""
    from flapsym.simulator.stability_plots import report_pdfs

    paths = report_pdfs(out_dir / "figures", stability.result)
    name = r"\texttt{%s}, the %s vehicle" % (stability.paper, stability.vehicle)
    captions = (
        name + r": the Floquet multipliers of the flapping hover loop at its wingbeat period $T$ (one set per "
        r"order in which coinciding wing starts are taken), beside $e^{T\lambda}$ of the averaged closed "
        r"loop's poles; the unit circle is the stability boundary.",
        name + r": the growth per wingbeat of the flapping hover loop against the wingbeat period (force "
        r"constants scaled with $T^2$, the averaged wrench fixed), with the averaged design's gain held "
        r"fixed and with a gain redesigned for each period; where it crosses 1 the averaged design no "
        r"longer hovers.")
    return StabilitySection(stability.paper, stability.vehicle,
                            [ReportFigure(f"figures/{p.name}", cap, r"0.7\linewidth") for p, cap in zip(paths, captions)])
