"""The generated hover controller from Python (flapsym.runtime.hover_controller): its refusals as
errors naming the status, its memory carried to another process, its vehicles."""
from __future__ import annotations

import pickle

import numpy as np
import pytest

from flapsym.runtime.hover_controller import ControllerError, HoverController, vehicles

LEVEL = {"robofly": [0, 0, 0, 0, 0, 0, 2 ** -0.5, 0, -2 ** -0.5, 0, 0, 0, 0], "mfi": [0] * 6 + [1, 0, 0, 0, 0, 0, 0]}


def test_the_shipped_vehicles_have_controllers():
    assert vehicles() == ["mfi", "robofly"]
    with pytest.raises(ValueError, match="no generated hover controller for vehicle 'nosuch'"):
        HoverController("nosuch")


@pytest.mark.parametrize("key", sorted(LEVEL))
def test_refusals_raise_with_the_status_and_its_meaning(key):
    c = HoverController(key)
    with pytest.raises(ControllerError, match=r"_hover_update refused the call: status -7, .*before any sample"):
        c.update(0.0)
    bad = list(LEVEL[key])
    bad[3] = float("nan")
    with pytest.raises(ControllerError, match="status -2, an input is NaN or infinite") as exc:
        c.sample(0.0, bad)
    assert exc.value.code == -2
    with pytest.raises(ValueError, match="13 entries"):
        c.sample(0.0, bad[:12])
    c.sample(0.0, LEVEL[key])
    u, limited = c.update(0.0)
    assert not limited and np.all(np.isfinite(u))
    with pytest.raises(ControllerError, match="status -9, .*no wing's wingbeat ends"):
        c.update(c.next_start() / 2)
    with pytest.raises(ControllerError, match="status -6"):
        c.sample(-1.0, LEVEL[key])


def test_the_memory_crosses_to_another_process_intact():
    c = HoverController("robofly")
    c.sample(0.0, LEVEL["robofly"])
    c.update(0.0)
    t = c.next_start()
    copy = pickle.loads(pickle.dumps(c))
    assert copy.next_start() == t
    x = np.array(LEVEL["robofly"], float)
    x[0] = 1e-3
    for ctl in (c, copy):
        ctl.sample(t / 2, x)
        ctl.sample(t, x)
    assert np.array_equal(c.update(t)[0], copy.update(t)[0])
