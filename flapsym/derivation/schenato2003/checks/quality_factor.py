"""The paper's claims that turn on the thorax's quality factor Q: the mean wrench settling within a
wingbeat after a duty step (Fig. 6; the transient decays by exp(-pi/Q) a period) and the mean lift
against Q."""
from __future__ import annotations

import math

from .. import operating_points
from ...catalogue import Catalogue, Table
from .common import check, claim


def add(cat: Catalogue, n: dict) -> None:
    """The settling of the mean wrench after a duty step, then the mean lift against Q."""
    _settling(cat, n)
    _lift_against_q(cat, n)


def _settling(cat: Catalogue, n: dict) -> None:
    # settling (Fig. 6), at every step among the paper's duties at each of its frequencies
    steps = n["settling"]
    counts = {key: (r[1][1], r[2][1]) for key, r in steps.items()}
    worst = max(c or 99 for pair in counts.values() for c in pair)
    holds_at = [key for key, pair in counts.items() if all(c is not None and c <= 1 for c in pair)]
    last = max(r[comp][0][-1] for r in steps.values() for comp in (1, 2))
    spare = all(c is not None and c <= operating_points.SETTLING_CYCLES - 3 for pair in counts.values() for c in pair)
    res_150 = steps[(150.0, 0.5, 0.6)][1][0]
    ratio, expected = res_150[3] / res_150[2], math.exp(-math.pi / 3)

    def settled(c):
        return "never" if c is None else str(c)

    rows = [[f"{f:.0f}", f"{d0:g} -> {d1:g}", ", ".join(f"{x:.2f}" for x in r[1][0][:3]), settled(r[1][1]),
             ", ".join(f"{x:.2f}" for x in r[2][0][:3]), settled(r[2][1]),
             "yes" if (f, d0, d1) in holds_at else "no"] for (f, d0, d1), r in steps.items()]
    cat.add(claim(
        "settling_within_a_cycle", "Mean forces and torque settle within a cycle (Fig. 6)", worst <= 1,
        numbers={"printed": "steady after 1 cycle",
                 "derived": "wingbeat from which (f_x, tau_y) stay within 5 %: " + "; ".join(
                     f"{f:.0f} Hz: " + ", ".join(f"d {d0:g} -> {d1:g} ({settled(a)}, {settled(b)})"
                                                 for (f_, d0, d1), (a, b) in counts.items() if f_ == f)
                     for f in operating_points.FREQUENCIES_HZ)},
        checks=[check("the transient decays by exp(-pi/Q) per cycle (cycle 3 to 4 residual ratio of f_x at 150 Hz, "
                      "d 0.5 -> 0.6, within 20 % of it)", abs(ratio / expected - 1) < 0.2,
                      f"ratio {ratio:.3f}, exp(-pi/Q) = {expected:.3f}"),
                check(f"every step settles within the {operating_points.SETTLING_CYCLES} wingbeats computed, with at "
                      "least 3 later ones inside the band", spare),
                check("the last wingbeat's mean is within 1e-3 of the step from the new steady mean (the transient "
                      "propagated exactly reaches the periodic state of pwm_map.mean_wrench)", last <= 1e-3,
                      "largest residual over every step and component, within 1e-3", last)],
        note="Each wingbeat's mean wrench after the duty cycle switches at t = 0 (the old periodic state propagated "
             "exactly under the new drive), residual relative to the size of the step; settled = within 5 % from "
             f"then on (over {operating_points.SETTLING_CYCLES} wingbeats). The paper's operating points: every step "
             "among d = 0.4, 0.5, 0.6 at 140, 150 and 165 Hz. The claim holds at "
             + (", ".join(f"{f:.0f} Hz, d {d0:g} -> {d1:g}" for f, d0, d1 in holds_at) if holds_at else "none of them")
             + f"; the slowest component settles from wingbeat {worst}. The transient's envelope falls by "
             "exp(-pi/Q) = 0.35 per period at Q = 3, so one cycle cannot settle it; f_x even has the wrong sign "
             "during the first wingbeat at 150 Hz.",
        tables=[Table("Wingbeat means after the duty step: residual over the step's size after "
                                       "wingbeats 1-3, and the wingbeat from which the mean stays within 5 %",
                      ["frequency (Hz)", "duty step", "f_x residual 1-3", "f_x settled from",
                      "tau_y residual 1-3", "tau_y settled from", "within one cycle"], rows)]))


def _lift_against_q(cat: Catalogue, n: dict) -> None:
    qs = n["lift_vs_q"]
    slope = qs["slope"]
    cat.add(claim(
        "lift_quality_factor", "The mean lift is inversely proportional to Q^2 (Section III B)", abs(slope + 2) < 0.2,
        numbers={"printed": "f_z ~ Q^-2", "derived": f"f_z ~ Q^{slope:.3f} at Q = 3 (fixed K_DC V_0, 150 Hz, d = 0.5); "
                                                      + ", ".join(f"Q = {q:g}: {v * 1e3:.4f} mN" for q, v in qs["values"])},
        checks=[check("the fundamental dominates: the local exponent is within 0.05 of +2 (|Fdot(j omega_n)|^2 ~ Q^2)",
                      abs(slope - 2) < 0.05, f"{slope:.4f}")],
        note="At resonance |Fdot(j omega_n)| = K_DC Q omega_n, so the fundamental's contribution to the mean of "
             "phidot^2 grows as Q^2: the lift grows with Q, as the paper's own sentence ('a high Q system would be "
             "capable of generating higher forces') says. Only the drive needed for a given lift falls as 1/Q."))
