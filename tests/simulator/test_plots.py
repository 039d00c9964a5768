"""`flapsym simulate --plots`: each PNG titled with the model and its paper, the vehicle and its file, and
the scenario it shows (the report's PDFs, drawn by the same functions, are captioned by the report and
carry no title)."""
from __future__ import annotations

import pytest

from flapsym.runtime import models
from flapsym.runtime.vehicle_files import load
from flapsym.simulator import open_loop, plots
from flapsym.simulator.craft import craft


@pytest.fixture
def titles(monkeypatch):
    """Each PNG's file name -> its title, read off the figure as it is saved."""
    seen = {}
    save = plots.save_png

    def spy(fig, path, *args):
        save(fig, path, *args)
        seen[path.name] = fig._suptitle.get_text()

    monkeypatch.setattr(plots, "save_png", spy)
    return seen


def test_every_plot_names_paper_vehicle_and_scenario(tmp_path, titles):
    c = craft("schenato2003", load(models.model("schenato2003").default_vehicle))
    plots.open_loop_plots(tmp_path, c, open_loop.measure(c, wingbeats=2), "mfi")
    plots.hover_plots(tmp_path, c, 4, "mfi")
    plots.processor_plots(tmp_path, c, plots.hover_traces(c, 4, factors=(1.0,)), "mfi")
    assert sorted(titles) == sorted(p.name for p in tmp_path.glob("*.png")) == [
        f"schenato2003-mfi-{n}.png" for n in ("convergence", "hover-limit-cycle", "hover-processor",
                                              "hover-transient", "trajectories")]
    scenario = {"trajectories": "open loop at T", "convergence": "open loop, each deviation against the wingbeat period",
                "hover-transient": "hover under the LQR", "hover-limit-cycle": "the residual limit cycle",
                "hover-processor": "the generated controller"}
    for name, title in titles.items():
        assert title.startswith("schenato2003, MFI-class (mfi.toml): "), title
        assert "L. Schenato, D. Campolo, S. Sastry" in title and "IEEE CDC 2003" in title
        assert scenario[name[len("schenato2003-mfi-"):-len(".png")]] in title, (name, title)
