"""Section IV's claims at the paper's own operating points: input frequencies of 140, 150 and 165 Hz and
duty cycles of 0.4, 0.5 and 0.6 (the text after Fig 6), evaluated on the exact steady state of pwm_map.

The quadrant table after Fig 5 is tested against the 3x3 grid under candidate conventions, each derived
from the model by transforming its inputs (d -> 1 - d, the frequency the quadrants are measured from) or
its outputs (the sense of x_b, of the pitch torque), never typed in.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import pwm_map

FREQUENCIES_HZ = (140.0, 150.0, 165.0)
DUTIES = (0.4, 0.5, 0.6)
# every step among the paper's duties (Fig 6 shows 0.5 -> 0.6)
DUTY_STEPS = ((0.5, 0.6), (0.5, 0.4), (0.4, 0.6), (0.6, 0.4), (0.4, 0.5), (0.6, 0.5))

# |f_x|/f_z and |tau_y|/(L f_z) below this are zero: at d = 0.5 half-wave symmetry leaves round-off (~1e-16)
ZERO = 1e-12
SETTLED_BAND = 0.05  # a wingbeat mean within 5 % of the step from the new steady value (settling_within_a_cycle)
SETTLING_CYCLES = 12  # the transient falls by exp(-pi/Q)^12 ~ 3e-6 at Q = 3: the last cycles show it settled

Grid = dict  # (frequency_hz, duty) -> mean wrench (f_z, f_x, tau_y)


def grid(params: dict | None = None) -> Grid:
    """The mean wrench at every operating point."""
    return {(f, d): pwm_map.mean_wrench(f, d, params) for f in FREQUENCIES_HZ for d in DUTIES}


def normalised(w: np.ndarray, L: float = pwm_map.NOMINAL["L"]) -> tuple[float, float]:
    """(f_x/f_z, tau_y/(L f_z)): the sizes the signs are decided on, free of F."""
    return float(w[1] / w[0]), float(w[2] / (L * w[0]))


def signs(w: np.ndarray, L: float = pwm_map.NOMINAL["L"]) -> tuple[int, int]:
    """(sign f_x, sign tau_y), 0 where the normalised value is below ZERO (round-off of a symmetric zero)."""
    return tuple(0 if abs(v) <= ZERO else (1 if v > 0 else -1) for v in normalised(w, L))


def quadrant(frequency_hz: float, duty: float, reference_hz: float) -> tuple[str, str] | None:
    """The printed table's key ('>'/'<' for omega_0 against 2 pi reference_hz, for d against 0.5), or None on
    either boundary line, where the table has no entry."""
    if frequency_hz == reference_hz or duty == pwm_map.NOMINAL_DUTY:
        return None
    return (">" if frequency_hz > reference_hz else "<", ">" if duty > pwm_map.NOMINAL_DUTY else "<")


@dataclass(frozen=True)
class Convention:
    """A reading of the table: the frequency its quadrants are measured from and the signs it would print
    at an operating point, from the model's mean wrench on the grid."""

    sign_name: str
    reference_name: str
    reference_hz: float
    signs_at: Callable[[Grid, float, float], tuple[int, int]]

    @property
    def name(self) -> str:
        return f"{self.sign_name}; omega_0 against 2 pi {self.reference_name}"


def _output(scale: tuple[int, int, int]):
    """Signs of (f_x, tau_y) with the output axes reversed where scale is -1."""
    return lambda g, f, d: signs(np.asarray(scale) * g[(f, d)])


# (name, signs at (f, d)): the outputs' senses and the duty's half-cycle
SIGN_CONVENTIONS = (
    ("as stated", _output((1, 1, 1))),
    ("f_x opposite (x_b backward)", _output((1, -1, 1))),
    ("tau_y opposite (pitch about -y_b, the sense of the printed Eqs 15 and 18)", _output((1, 1, -1))),
    ("f_x and tau_y opposite (x_b and y_b reversed: the body frame turned half a turn about z_b)",
     _output((1, -1, -1))),
    ("d the fraction of the -V_0 half-cycle (d -> 1 - d)", lambda g, f, d: signs(g[(f, round(1 - d, 12))])),
)


def conventions(switch_hz: float) -> list[Convention]:
    """Each sign convention with the quadrants measured from 150 Hz (as printed) and from switch_hz, the
    frequency at which the duty slopes change sign (pwm_map.reversal_at_switch_frequency)."""
    out = []
    for ref, ref_name in ((pwm_map.NOMINAL_HZ, "150 Hz"), (switch_hz, f"{switch_hz:.2f} Hz")):
        for name, fn in SIGN_CONVENTIONS:
            out.append(Convention(name, ref_name, ref, fn))
    return out


@dataclass
class Reading:
    """One convention against the printed table: per printed entry, the operating points in its quadrant,
    the signs derived there, and whether they all equal the printed pair."""

    convention: Convention
    points: dict  # printed key -> [((f, d), (sign f_x, sign tau_y))]

    def reproduces(self, key, printed: dict) -> bool:
        pts = self.points[key]
        return bool(pts) and all(s == tuple(printed[key]) for _, s in pts)

    def reproduced(self, printed: dict) -> list:
        return [k for k in printed if self.reproduces(k, printed)]


def read(convention: Convention, g: Grid, printed: dict) -> Reading:
    points = {k: [] for k in printed}
    for f, d in g:
        key = quadrant(f, d, convention.reference_hz)
        if key is not None:
            points[key].append(((f, d), convention.signs_at(g, f, d)))
    return Reading(convention, points)


def wingbeats_to_settle(frequency_hz: float, duty_from: float, duty_to: float, params: dict | None = None,
                        cycles: int = SETTLING_CYCLES) -> dict:
    """Per component (1: f_x, 2: tau_y): each wingbeat's |mean - new steady mean| over the step's size, and
    the first wingbeat from which every later one is within SETTLED_BAND (None if none is)."""
    means = pwm_map.settling(frequency_hz, duty_from, duty_to, cycles, params)
    final = pwm_map.mean_wrench(frequency_hz, duty_to, params)
    start = pwm_map.mean_wrench(frequency_hz, duty_from, params)
    out = {}
    for comp in (1, 2):
        step = abs(final[comp] - start[comp])
        res = [float(abs(m[comp] - final[comp]) / step) for m in means]
        first = next((k + 1 for k in range(len(res)) if all(x <= SETTLED_BAND for x in res[k:])), None)
        out[comp] = (res, first)
    return out
