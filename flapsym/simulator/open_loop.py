"""Open loop: how far the flapping vehicle strays from its averaged model, and how that shrinks with T.

Both models start from the same state (at rest, hover attitude) with the same inputs (the hover trim and
a small offset) and are flown for the same physical time at wingbeat periods T, T/2, T/4, T/8, the
averaged wrench held fixed (force constants scaled with T^2, frequencies with 1/T), so that the wrench
keeps its shape in the wing phase and its size. The averaged model is flown a second time, from the
transformed start: the flapping start less the first-order averaging's near-identity term there
(near_identity.py), x(0) - w(x(0), 0).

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
- Drift from the transformed start. Put x = y + w(y, t), dw/dt = ftilde, w zero-mean in t: w = T W is
  O(T), with v and omega rows only. Then y' = fbar(y) + (d ftilde/dx) w + [(d fbar/dx) w - (dw/dy) fbar]
  + O(T^2), the bracket zero-mean. The wrench depends on time and the inputs only, so ftilde depends on
  the state through q alone, and w has no q rows: (d ftilde/dx) w = 0, and with it the mean that
  second-order averaging would add at O(T). A second transform, O(T^2), takes the bracket's zero-mean
  O(T) terms off: y follows fbar to O(T^2) per unit time. The averaged model started at
  x(0) - w(x(0), 0), which is y(0) (w(y, 0) = w(x, 0): x and y share q), stays O(T^2) from y over the
  run. Order 2 for all four. With several wing clocks w is the sum of each clock's own term, ftilde_c
  still depending on q alone: the same orders.
  It is read at the wingbeat starts against the flapping state less its oscillation there,
  x - w(x, t), which is y (the same map as at t = 0, so the deviation starts at zero). Not against x
  itself: at a start x carries w(x, 0), O(T) in v and omega, the very offset the transformed start
  took off, so v and omega would show order 1 whatever the start. Nor against the wingbeat means:
  they too average w out, to O(T^2), but read from the integrator's few samples a smooth interval,
  whose quadrature error is a fixed fraction of the O(T) oscillation (an O(T) floor), and with the
  wings at different periods no one wingbeat averages out the other wing's oscillation. w itself is
  computed at the fixed state, by quadrature to round-off.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .integrate import dynamics, fly, normalised, rotation_vectors
from .craft import Craft
from .near_identity import oscillation, transformed_start, wingbeat_start

FACTORS = (1.0, 0.5, 0.25, 0.125)
QUANTITIES = ("position", "velocity", "attitude", "rate")
MEASURES = ("largest", "drift", "oscillation", "drift_from_transformed_start")
# predicted orders in T, one per measure: (largest deviation, drift at the wingbeat starts, oscillation
# about the path, drift at the wingbeat starts from the transformed start)
PREDICTED = {"position": (1, 1, 2, 2), "velocity": (1, 1, 1, 2), "attitude": (1, 1, 2, 2), "rate": (1, 1, 1, 2)}


def attitude_angle(q: np.ndarray, qbar: np.ndarray) -> np.ndarray:
    """The rotation angle between the attitudes q and qbar (rows of quaternions), rad: 2 atan2(norm(vec),
    abs(scalar)) of qbar* q, exact for small angles too (an arccos of the scalar part alone bottoms out
    near 2e-8 rad, above the transformed start's deviations of a vehicle close to its average)."""
    sine = np.linalg.norm(rotation_vectors(qbar, q), axis=-1) / 2
    return 2 * np.arctan2(sine, np.abs(np.sum(q * qbar, axis=-1)))


def deviations(x: np.ndarray, xbar: np.ndarray) -> dict[str, np.ndarray]:
    return {"position": np.linalg.norm(x[:, 0:3] - xbar[:, 0:3], axis=1),
            "velocity": np.linalg.norm(x[:, 3:6] - xbar[:, 3:6], axis=1),
            "attitude": attitude_angle(x[:, 6:10], xbar[:, 6:10]),
            "rate": np.linalg.norm(x[:, 10:13] - xbar[:, 10:13], axis=1)}


@dataclass
class Run:
    """One period: the largest deviation, the drift, the oscillation and the drift from the transformed
    start of each quantity; the samples of the flapping path and of both averaged ones."""
    period: float
    wingbeats: int
    largest: dict
    drift: dict
    oscillation: dict
    drift_from_transformed_start: dict
    times: np.ndarray
    states: np.ndarray
    averaged: np.ndarray
    transformed: np.ndarray  # the averaged model from x(0) - w(x(0), 0)


def run(craft: Craft, offset, duration: float, inst=None, avg=None) -> Run:
    u = craft.inputs(offset)
    inst = inst or dynamics(craft, averaged=False)
    avg = avg or dynamics(craft, averaged=True)
    t, x = fly(craft, inst, craft.x_hover, u, duration)
    t2, xbar = fly(craft, avg, craft.x_hover, u, duration)
    t3, ybar = fly(craft, avg, transformed_start(craft, u, craft.x_hover), u, duration)
    assert np.allclose(t, t2) and np.allclose(t, t3)  # the same sample times: all split at the same kinks
    dev = deviations(x, xbar)
    beat = craft.period
    strobe = np.isclose((t / beat) - np.round(t / beat), 0.0, atol=1e-9)
    # the flapping state less its oscillation, y = x - w(x, t), at every wing's wingbeat starts
    starts = wingbeat_start(craft, u, t)
    y = np.array([normalised(r) for r in x[starts] - oscillation(craft, u, x[starts], t[starts])])
    transformed = deviations(y, ybar[starts])
    out = {m: {} for m in MEASURES}
    for q in QUANTITIES:
        out["largest"][q] = float(dev[q].max())
        out["drift"][q] = float(dev[q][strobe].max())
        # the deviation vector less its trend through the wingbeat starts: what comes back each beat
        out["oscillation"][q] = float(_oscillation(t, x, xbar, q, strobe))
        out["drift_from_transformed_start"][q] = float(transformed[q].max())
    return Run(beat, int(round(duration / beat)), *(out[m] for m in MEASURES), t, x, xbar, ybar)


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
    for col, measure_ in enumerate(MEASURES):
        for q in QUANTITIES:
            values = [getattr(r, measure_)[q] for r in runs]
            table[f"{q}_{measure_}"] = {"values": values, "fitted_order": fitted_order(periods, values),
                                        "predicted_order": PREDICTED[q][col]}
    return {"periods_s": periods, "duration_s": duration, "wingbeats_at_nominal": wingbeats,
            "inputs_offset": list(offset), "measures": table, "runs": runs}
