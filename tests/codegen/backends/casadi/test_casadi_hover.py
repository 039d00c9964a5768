"""The hover controllers' CasADi functions (generated/casadi/<vehicle>_hover_*) against the generated C
controller (through the Python API) on the same samples: the same inputs to round-off."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from flapsym.runtime import locations
from flapsym.runtime.hover_controller import HoverController

HOVER_Q = {"robofly": [2 ** -0.5, 0, -2 ** -0.5, 0], "mfi": [1, 0, 0, 0]}


def load(name: str) -> ca.Function:
    return ca.Function.load(str(locations.generated_data() / "casadi" / f"{name}.casadi"))


def state(key: str, rng, size: float) -> np.ndarray:
    x = np.r_[rng.uniform(-3e-3, 3e-3, 3) * size, rng.uniform(-0.02, 0.02, 3) * size, HOVER_Q[key],
              rng.uniform(-2, 2, 3) * size]
    x[6:10] += rng.uniform(-0.05, 0.05, 4) * size
    return x


@pytest.mark.parametrize("key", sorted(HOVER_Q))
def test_the_casadi_controller_gives_the_c_controllers_inputs(key):
    """Two updates of the C from a state held over a wingbeat (its mean is that state, the line through
    the samples flat): the first from the sample itself, the second from the estimate carried half a
    wingbeat on, with the integral's Euler step; CasADi's estimate and feedback give the same inputs, to
    1e-12 of their size (the same double arithmetic, in another order)."""
    feedback, estimate = load(f"{key}_hover_feedback"), load(f"{key}_hover_estimate")
    rng = np.random.default_rng(11)
    limited_seen = set()
    for trial in range(6):
        x = state(key, rng, 1.0 if trial < 4 else 40.0)  # the last ones far enough off to be limited
        c = HoverController(key)
        c.sample(0.0, x)
        u1, limited1 = c.update(0.0)
        wings = len(c.origins())
        u0 = np.array(feedback(x, np.zeros(3), np.zeros(len(u1)), np.ones(wings))[0]).ravel()
        lim0 = bool(feedback(x, np.zeros(3), np.zeros(len(u1)), np.ones(wings))[1])
        assert np.allclose(u1, u0, rtol=1e-12, atol=1e-12 * np.abs(u1).max()) and limited1 == lim0
        t = c.next_start()
        for s in np.linspace(0.0, t, 9)[1:]:
            c.sample(s, x)
        u2, limited2 = c.update(t)
        starting = np.array([1.0 if o == t else 0.0 for o in c.origins()])
        x_est = np.array(estimate(x, t, u1)).ravel()
        e0 = np.array(x[0:3])  # the first update's position error
        z = t * e0  # the integral (0) plus the Euler step of the first update's position error
        out, lim = feedback(x_est, z, u1, starting)
        assert np.allclose(u2, np.array(out).ravel(), rtol=1e-11, atol=1e-12 * np.abs(u2).max()), (key, trial)
        assert limited2 == bool(lim)
        limited_seen |= {limited1, limited2}
    assert limited_seen == {False, True}
