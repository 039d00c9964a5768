"""Open loop: how far the flapping vehicle strays from its averaged model, and how that shrinks with T.

Both models start from the same state (at rest, hover attitude) with the same inputs (the hover trim and
a small offset) and are flown for the same physical time at wingbeat periods T, T/2, T/4, T/8, the
averaged wrench held fixed (force constants scaled with T^2, frequencies with 1/T), so that the wrench
keeps its shape in the wing phase and its size.

What averaging predicts (derived). Write the instantaneous dynamics as x' = fbar(x) + ftilde(x, t/T), the
zero-mean part ftilde forcing only the velocity and rate rows, with a size independent of T.

- Oscillation about the path: within a wingbeat, v and omega gain the integral of ftilde over part of
  a period, O(T): order 1. p and q integrate that O(T) oscillation once more: O(T^2), order 2.
- Drift of the path (the deviation at the wingbeat starts, where the oscillation has come back): the
  averaged model starts at x(0), but the instantaneous path's wingbeat mean lies T W(x(0), 0) away from it
  (W the zero-mean antiderivative of ftilde): an O(T) offset of velocity and rate that then moves p and
  q by O(T) per unit time; and over t / T wingbeats the O(T) variation of the state within each one leaves
  O(T^2) each. Order 1 for all four.
- Largest deviation over the run: drift and oscillation together, order 1 for all four.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .integrate import dynamics, fly, rotation_vectors
from .craft import Craft

FACTORS = (1.0, 0.5, 0.25, 0.125)
QUANTITIES = ("position", "velocity", "attitude", "rate")
# predicted orders in T: (largest deviation, drift at the wingbeat starts, oscillation about the path)
PREDICTED = {"position": (1, 1, 2), "velocity": (1, 1, 1), "attitude": (1, 1, 2), "rate": (1, 1, 1)}


def attitude_angle(q: np.ndarray, qbar: np.ndarray) -> np.ndarray:
    """The rotation angle between the attitudes q and qbar (rows of unit quaternions), rad."""
    dot = np.abs(np.sum(q * qbar, axis=-1)) / (np.linalg.norm(q, axis=-1) * np.linalg.norm(qbar, axis=-1))
    return 2 * np.arccos(np.clip(dot, -1.0, 1.0))


def deviations(x: np.ndarray, xbar: np.ndarray) -> dict[str, np.ndarray]:
    return {"position": np.linalg.norm(x[:, 0:3] - xbar[:, 0:3], axis=1),
            "velocity": np.linalg.norm(x[:, 3:6] - xbar[:, 3:6], axis=1),
            "attitude": attitude_angle(x[:, 6:10], xbar[:, 6:10]),
            "rate": np.linalg.norm(x[:, 10:13] - xbar[:, 10:13], axis=1)}


@dataclass
class Run:
    """One period: the largest deviation, the drift and the oscillation of each quantity."""
    period: float
    wingbeats: int
    largest: dict
    drift: dict
    oscillation: dict
    times: np.ndarray
    states: np.ndarray
    averaged: np.ndarray


def run(craft: Craft, offset, duration: float, inst=None, avg=None) -> Run:
    u = craft.inputs(offset)
    inst = inst or dynamics(craft, averaged=False)
    avg = avg or dynamics(craft, averaged=True)
    t, x = fly(craft, inst, craft.x_hover, u, duration)
    t2, xbar = fly(craft, avg, craft.x_hover, u, duration)
    assert np.allclose(t, t2)  # the same sample times: both split at the same kinks
    dev = deviations(x, xbar)
    beat = craft.period
    strobe = np.isclose((t / beat) - np.round(t / beat), 0.0, atol=1e-9)
    out = {"largest": {}, "drift": {}, "oscillation": {}}
    for q in QUANTITIES:
        out["largest"][q] = float(dev[q].max())
        out["drift"][q] = float(dev[q][strobe].max())
        # the deviation vector less its trend through the wingbeat starts: what comes back each beat
        out["oscillation"][q] = float(_oscillation(t, x, xbar, q, strobe))
    return Run(beat, int(round(duration / beat)), out["largest"], out["drift"], out["oscillation"], t, x, xbar)


def _oscillation(t, x, xbar, q, strobe) -> float:
    rows = {"position": slice(0, 3), "velocity": slice(3, 6), "rate": slice(10, 13)}
    if q == "attitude":  # the rotation vector of qbar* q, small
        e = rotation_vectors(xbar[:, 6:10], x[:, 6:10])
    else:
        e = x[:, rows[q]] - xbar[:, rows[q]]
    # the trend through the wingbeat starts by a cubic spline: its error, O(T^4) times the drift's fourth
    # derivative, stays below the O(T^2) oscillation (a linear one's O(T^3) curvature error does not)
    from scipy.interpolate import CubicSpline

    trend = CubicSpline(t[strobe], e[strobe], axis=0)(t)
    return float(np.linalg.norm(e - trend, axis=1).max())


def fitted_order(periods, values) -> float:
    """Least-squares slope of log(value) against log(period)."""
    return float(np.polyfit(np.log(periods), np.log(values), 1)[0])


def measure(craft: Craft, wingbeats: int = 20, factors=FACTORS, offset=None, progress=None) -> dict:
    """Runs at each period of `factors` x the nominal over `wingbeats` nominal wingbeats; each measure's
    values, fitted order and predicted order."""
    offset = craft.flight.open_loop_offset if offset is None else offset  # the model's, from hover
    duration = wingbeats * craft.period
    inst, avg = dynamics(craft, averaged=False), dynamics(craft, averaged=True)
    runs = []
    for k in factors:
        runs.append(run(craft.scaled(k), offset, duration, inst, avg))
        if progress is not None:
            progress(k)
    periods = [r.period for r in runs]
    table = {}
    for col, measure_ in enumerate(("largest", "drift", "oscillation")):
        for q in QUANTITIES:
            values = [getattr(r, measure_)[q] for r in runs]
            table[f"{q}_{measure_}"] = {"values": values, "fitted_order": fitted_order(periods, values),
                                        "predicted_order": PREDICTED[q][col]}
    return {"periods_s": periods, "duration_s": duration, "wingbeats_at_nominal": wingbeats,
            "inputs_offset": list(offset), "measures": table, "runs": runs}
