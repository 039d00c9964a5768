"""Hover flown with the generated controller: the C of generated/c/src/<vehicle>_hover.c (through the
Python API, flapsym.runtime.hover_controller), or the same C on another processor (processor in the
loop), in place of the simulator's own feedback (hover.py).

The controller is fed a sample of the state every 1/sample_rate s from t = 0 (the integration stops at
each sample time as at each kink) and is asked for the wing inputs at each wingbeat start; everything
else (the vehicle, the integration, the estimate recorded for the figures) is flights.Flight's. The
design is still the simulator's (the figures' estimate and the batch's force errors need it); the
controller's own gain is the generated one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .flights import Flight


@dataclass
class GeneratedFlight(Flight):
    """A Flight whose feedback is `controller` (init(), sample(t, x), update(t) -> (u, limited))."""
    controller: object = None

    def __post_init__(self):
        if not self.sample_rate:
            raise ValueError("a flight with the generated controller needs a sample rate (Hz)")
        if self.controller.due_fraction != self.due_fraction:  # one rule for wings starting together
            raise ValueError(f"the controller starts wings together within {self.controller.due_fraction} of a "
                             f"wingbeat, the simulator within {self.due_fraction}: regenerate it")
        self.controller.init()
        self._sample_index = 0
        super().__post_init__()

    def sampled(self, t: float, x: np.ndarray) -> None:
        k = self._sample_index + 1
        if abs(t - k / self.sample_rate) <= 1e-9 / self.sample_rate:
            self.controller.sample(t, x)
            self._sample_index = k

    def feedback(self, e_hat, z, starting, t):
        if t == 0.0:  # the sample at t = 0, before the first update
            self.controller.sample(0.0, self.x)
        u, limited = self.controller.update(t)
        return np.asarray(u, float), limited
