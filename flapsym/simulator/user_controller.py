"""Hover flown by a controller of one's own: a Python callable in place of the simulator's LQR.

It is called at every wingbeat start, t = 0 first, as ``controller(t, estimate, integral, starting)``:
t the time (s); estimate the averaged error state (12: position, velocity, attitude as a rotation
vector from the hover attitude, body rate; m, m/s, rad, rad/s), estimated from the starting wing's last
wingbeat as the LQR reads it; integral the time integral of the position error (3, m s; held while an
input is limited, the LQR's anti-windup); starting the indices of the wings starting a wingbeat (a
tuple; all of them at t = 0). It returns the whole input vector u (the model's flight_dynamics input,
in its declared order). Only the starting wings' inputs (and those no wing owns) are applied: a wing's
inputs change at its own wingbeat start only. u must be finite and inside the declared domains (a
ValueError names the field and its range otherwise); the actuators' ranges then limit it as they limit
the LQR's.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from flapsym.runtime import validation
from .flights import Flight, merged


@dataclass
class UserFlight(Flight):
    """A Flight whose feedback is `controller` (see the module's docstring)."""
    controller: Callable | None = None

    def feedback(self, e_hat, z, starting, t):
        starting = tuple(int(w) for w in starting)
        asked = self.controller(float(t), np.array(e_hat, float), np.array(z, float), starting)
        return merged(self.craft, self.u, checked_inputs(self, asked, t), starting)


def checked_inputs(flight: Flight, asked, t: float) -> np.ndarray:
    """The controller's answer as the input vector, or a ValueError naming what is wrong with it."""
    inputs = flight.craft.declaration["inputs"]
    u = inputs[2]
    where = f"the controller's inputs at t = {t:.6g} s"
    try:
        values = np.asarray(asked, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{where} must be {u['size']} real numbers ({', '.join(u['names'])}), got {asked!r}") from None
    if values.shape != (u["size"],):
        raise ValueError(f"{where} must be {u['size']} values ({', '.join(u['names'])}), got shape {values.shape}")
    # the declared domains of u, which may be bounded by p or the body record: checked with them
    validation.check(where, inputs[:3], {inputs[0]["name"]: flight.p, inputs[1]["name"]: flight.craft.body,
                                         u["name"]: values})
    return values
