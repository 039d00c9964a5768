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
        self.controller.init()
        self._sample_index = 0
        self._updated = False
        super().__post_init__()

    def sampled(self, t: float, x: np.ndarray) -> None:
        k = self._sample_index + 1
        if abs(t - k / self.sample_rate) <= 1e-9 / self.sample_rate:
            self.controller.sample(t, x)
            self._sample_index = k

    # The controller keeps the wings' clock, as a flight computer driving the wings does: the next start
    # is the one it gives, and the wings it starts there are those whose wingbeat origin it moved to t
    # (in float on a processor, its own sums of origins and lengths, ulps from the host's).
    def wingbeat_start(self) -> float:
        return self.controller.next_start() if self._updated else super().wingbeat_start()

    def ending(self, t: float) -> list[int]:
        ends = [o + n for o, n in zip(self.origins, self.lengths)]
        return super().ending(t) or [int(np.argmin(ends))]  # the record's estimate only: the earliest

    def started(self, starting, t: float) -> list[int]:
        return [w for w, o in enumerate(self.controller.origins()) if o == t]

    def feedback(self, e_hat, z, starting, t):
        if t == 0.0:  # the sample at t = 0, before the first update
            self.controller.sample(0.0, self.x)
        u, limited = self.controller.update(t)
        self._updated = True
        return np.asarray(u, float), limited
