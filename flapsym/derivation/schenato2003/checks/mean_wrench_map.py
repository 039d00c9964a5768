"""The paper's claims on the map Pi from the PWM drive to the mean wrench near the nominal drive
(150 Hz, d = 0.5): the phase-plane area, the quadrant table, the maximum of f_z and Pi's local
invertibility, each decided by the numbers of pwm_numbers."""
from __future__ import annotations

import numpy as np

from .. import printed, pwm_map
from ...catalogue import Catalogue
from .common import check, claim


def add(cat: Catalogue, n: dict) -> None:
    """The claims on the mean wrench near the nominal drive, in the paper's order."""
    _phase_plane_area(cat, n)
    _quadrant_table(cat, n)
    _fz_maximum(cat, n)
    _local_invertibility(cat, n)


def _phase_plane_area(cat: Catalogue, n: dict) -> None:
    area, fz_area, ty_area = n["area"]
    cat.add(claim(
        "phase_plane_area", "tau_y is the area of the (phi, phidot) loop divided by T",
        abs(abs(ty_area) - area) <= 1e-6 * area,
        numbers={"at": {"frequency_hz": 150.0, "duty": 0.5},
                 "printed": f"T tau_y/(2 F L) = area = {area:.6g}",
                 "derived": f"area = {area:.6g} = T f_z/(2F) = {fz_area:.6g}; |T tau_y/(2 F L)| "
                            + ("below" if abs(ty_area) < 1e-9 * area else "not below") + " 1e-9 of the area"},
        checks=[check("the shoelace area equals int phidot^2 dt = T f_z/(2F) (relative 1e-6)",
                      abs(area - fz_area) <= 1e-6 * fz_area, f"{area:.6g} vs {fz_area:.6g}",
                      abs(area - fz_area) / fz_area)],
        note="Since dphi = phidot dt, the loop's area int phidot dphi is int phidot^2 dt: the area over T gives f_z "
             "(times 2F), not tau_y, which vanishes at d = 0.5 while the area does not."))


def _quadrant_table(cat: Catalogue, n: dict) -> None:
    probes = n["quadrants"]
    zero_fx, zero_ty = n["sign_change"]
    rows, ok_all = [], True
    for radius, table in probes.items():
        for key, (sfx, sty, w) in table.items():
            pr = printed.QUADRANTS[key]
            ok_all &= (sfx, sty) == pr
            rows.append(f"(+-{radius[0]:g} Hz, +-{radius[1]:g}) {key}: derived ({sfx:+d}, {sty:+d}), printed ({pr[0]:+d}, {pr[1]:+d})")
    slopes = n["slopes"]
    cat.add(claim(
        "quadrant_table", "Signs of f_x and tau_y in the four quadrants around (150 Hz, 0.5)", ok_all,
        printed_form=str({f"omega_0 {a} 2 pi 150, d {b} 0.5": v for (a, b), v in printed.QUADRANTS.items()}),
        derived_form="; ".join(rows),
        numbers={"at": {"radii": [list(r) for r in probes]}, "printed": "f_x changes sign across 150 Hz, tau_y does not",
                 "derived": f"d(f_x)/dd at d = 0.5 changes sign at {zero_fx:.3f} Hz and d(tau_y)/dd at "
                            f"{zero_ty:.3f} Hz, not at 150 Hz"},
        checks=[check("f_x and tau_y vanish at d = 0.5 for every frequency (half-wave symmetry)",
                      all(abs(v) <= 1e-9 for v in n["symmetric_values"]),
                      "max |f_x|/f_z, |tau_y|/(L f_z) at d = 0.5, 140-165 Hz, within 1e-9",
                      max(abs(v) for v in n['symmetric_values'])),
                check("the sign-change frequency is bracketed (slopes of opposite sign at 145 and 150 Hz)",
                      slopes[145.0][1] * slopes[150.0][1] < 0 and slopes[145.0][2] * slopes[150.0][2] < 0,
                      f"d(f_x, tau_y)/dd at 145 Hz: {slopes[145.0][1]:.3e}, {slopes[145.0][2]:.3e}; "
                      f"150 Hz: {slopes[150.0][1]:.3e}, {slopes[150.0][2]:.3e}"),
                check("both slopes change sign where the symmetric drive switches at the stroke reversals "
                      "(phidot = 0 at the switch), within 1e-4 Hz",
                      abs(zero_fx - n["reversal_at_switch"]) < 1e-4 and abs(zero_ty - n["reversal_at_switch"]) < 1e-4,
                      f"{zero_fx:.2f}, {zero_ty:.2f} and {n['reversal_at_switch']:.2f} Hz",
                      max(abs(zero_fx - n["reversal_at_switch"]), abs(zero_ty - n["reversal_at_switch"]))),
                check("above 150 Hz the slopes keep the signs (f_x +, tau_y -) at 151, 155, 165 and 200 Hz",
                      all(slopes[f][1] > 0 > slopes[f][2] for f in (151.0, 155.0, 165.0, 200.0)),
                      "; ".join(f"{f:.0f} Hz: {slopes[f][1]:.2e}, {slopes[f][2]:.2e}" for f in (151.0, 155.0, 165.0, 200.0))),
                check("the sign change does not depend on the stroke amplitude (0.2 rad against 1 rad, 1e-4 Hz)",
                      abs(n["sign_change_small_stroke"] - zero_fx) < 1e-4,
                      f"{n['sign_change_small_stroke']:.2f} Hz", abs(n["sign_change_small_stroke"] - zero_fx))],
        note="Derived on the exact steady state. At d = 0.5 the drive has half-wave symmetry, so f_x = tau_y = 0 at "
             "every frequency; near it (f_x, tau_y) ~ (d - 0.5) s(omega_0). Both components of s change sign at "
             f"{zero_fx:.2f} Hz, the frequency at which the switches fall exactly on the stroke reversals (phidot = 0 "
             f"there; at 150 Hz phidot = {n['rate_at_switch_150']:.1f} rad/s at the switch), whatever the stroke "
             "amplitude. From 147.9 Hz up to at least 200 Hz the signs follow d alone (f_x with d - 0.5, tau_y "
             "against it), so across the printed table's frequency line nothing changes. No sign "
             "convention (which flips a whole column) moves a sign change to another frequency. The table also "
             "implies (f_x, tau_y) can take all four sign pairs near the nominal drive; to first order they move "
             "along one line (see pi_local_invertibility)."))


def _fz_maximum(cat: Catalogue, n: dict) -> None:
    mx = n["lift_max"]
    rel = 1 - mx["lift_at_nominal"] / mx["lift_at_max"]
    holds = mx["d2_duty"] < 0 and mx["d2_freq"] < 0 and abs(mx["f_star_hz"] - 150.0) < 0.05
    cat.add(claim(
        "fz_maximum", "f_z is at a maximum at the nominal (150 Hz, 0.5), Q = 3", holds,
        numbers={"printed": "maximum at (150 Hz, 0.5)", "derived": f"maximum at ({mx['f_star_hz']:.3f} Hz, 0.5)"},
        checks=[check("d f_z/dd = 0 at d = 0.5 (f_z is even in d - 0.5)",
                      abs(mx["slope_duty"]) <= 1e-9 * mx["lift_at_nominal"],
                      "|d f_z/dd| within 1e-9 of f_z", abs(mx['slope_duty'] / mx['lift_at_nominal'])),
                check("d^2 f_z/dd^2 < 0 and d^2 f_z/df^2 < 0 at the nominal point", mx["d2_duty"] < 0 and mx["d2_freq"] < 0,
                      f"{mx['d2_duty']:.2e} N, {mx['d2_freq']:.2e} N/Hz^2"),
                check("the maximum over frequency (d = 0.5) is within 0.05 Hz of 150 Hz",
                      abs(mx["f_star_hz"] - 150.0) < 0.05, f"{mx['f_star_hz']:.2f} Hz",
                      mx["f_star_hz"] - 150.0)],
        note=(f"Holds to plotting accuracy: the exact maximum over frequency is at {mx['f_star_hz']:.3f} Hz, where f_z is "
              f"larger than at 150 Hz by {rel:.1e} (relative); the harmonics n >= 3, which peak at 150/n Hz, pull it "
              f"below the fundamental's peak at omega_n. f_z = {mx['lift_at_nominal'] * 1e3:.4f} mN at the nominal "
              "drive with the nominal F and K_DC V_0.")))


def _local_invertibility(cat: Catalogue, n: dict) -> None:
    J, S = n["pi_jacobian"]
    sv = np.linalg.svd(S, compute_uv=False)
    rank = int(np.sum(sv > 1e-8 * sv[0]))
    cat.add(claim(
        "pi_local_invertibility", "Pi is locally invertible at the nominal drive (Eq 19)", rank == 3,
        # the symmetry's zeros come out at round-off level, which differs between machines: shown as 0
        derived_form=str(np.array2string(np.where(np.abs(S) < 1e-9 * np.abs(S).max(), 0.0, S), precision=4)),
        numbers={"at": {"V_0": pwm_map.NOMINAL["V_0"], "duty": 0.5, "frequency_hz": 150.0},
                 "printed": "rank 3 (locally invertible)",
                 "derived": f"rank {rank}: singular values of the scaled Jacobian "
                            + ", ".join(f"{v:.3e}" if v > 1e-9 * sv[0] else "below 1e-9 of the largest"
                                        for v in sv)},
        checks=[check("the zero pattern of the half-wave symmetry: f_x, tau_y do not move with V_0 or omega_0, f_z "
                      "not with d", max(abs(S[1, 0]), abs(S[2, 0]), abs(S[1, 2]), abs(S[2, 2]), abs(S[0, 1])) < 1e-8,
                      "each within 1e-8", max(abs(S[1, 0]), abs(S[2, 0]), abs(S[1, 2]), abs(S[2, 2]), abs(S[0, 1]))),
                check("d f_z/d V_0 = 2 f_z/V_0 (f_z is quadratic in V_0)", abs(S[0, 0] - 2) < 1e-6, "within 1e-6",
                      S[0, 0] - 2)],
        note="Jacobian d(f_z, f_x, tau_y)/d(V_0, d, omega_0) by Richardson central differences, columns scaled by "
             "(V_0, 1, omega_0) and rows by (f_z, f_z, L f_z). At d = 0.5 the symmetric drive makes f_x = tau_y = 0 "
             "for every V_0 and omega_0 and f_z even in d - 0.5, so the V_0 and omega_0 columns are both along f_z: "
             "rank 2, and the inverse function theorem does not apply. To first order (f_x, tau_y) moves along the "
             "single direction of d(f_x, tau_y)/dd; other directions need the frequency to move by a few Hz."))
