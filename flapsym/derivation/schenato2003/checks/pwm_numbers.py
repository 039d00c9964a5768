"""The numbers the PWM checks and claims are decided by, computed once on the nominal parameters of
pwm_map (the steady state, mean wrenches, slopes, sign changes, settling, convergence)."""
from __future__ import annotations

import math

from .. import operating_points, periodic_state, pwm_map, quadrature


def compute() -> dict:
    """The numbers the PWM claims are decided by (nominal parameters of pwm_map)."""
    out: dict = {}
    T = 1 / 150.0
    fz = pwm_map.mean_wrench(150.0, 0.5)
    area = pwm_map.phase_plane_area(150.0, 0.5)
    out["area"] = (area, T * fz[0] / (2 * pwm_map.NOMINAL["F"]), T * fz[2] / (2 * pwm_map.NOMINAL["F"] * pwm_map.NOMINAL["L"]))
    out["quadrants"] = {(1.0, 0.01): pwm_map.quadrant_signs(1.0, 0.01), (5.0, 0.05): pwm_map.quadrant_signs(5.0, 0.05)}
    out["slopes"] = {f: pwm_map.duty_slopes(f) for f in (145.0, 150.0, 151.0, 155.0, 165.0, 200.0)}
    out["sign_change"] = (pwm_map.sign_change_frequency(1, 145.0, 150.0), pwm_map.sign_change_frequency(2, 145.0, 150.0))
    out["reversal_at_switch"] = pwm_map.reversal_at_switch_frequency()
    small = {"K_DC": 0.2 * pwm_map.NOMINAL["K_DC"]}  # a 0.2 rad stroke instead of 1 rad
    out["sign_change_small_stroke"] = pwm_map.sign_change_frequency(1, 145.0, 150.0, small)
    th, dr = pwm_map._setup(pwm_map.checked_params(None), 150.0, 0.5)
    out["rate_at_switch_150"] = float(periodic_state.periodic_initial_state(th, dr)[1])
    sym = []
    for f in (140.0, 150.0, 165.0):
        w = pwm_map.mean_wrench(f, 0.5)
        sym += [w[1] / w[0], w[2] / (pwm_map.NOMINAL["L"] * w[0])]
    out["symmetric_values"] = sym
    out["lift_max"] = pwm_map.lift_maximum()
    out["pi_jacobian"] = pwm_map.pi_jacobian()
    out["settling"] = {(f, d0, d1): operating_points.wingbeats_to_settle(f, d0, d1)
                       for f in operating_points.FREQUENCIES_HZ for d0, d1 in operating_points.DUTY_STEPS}
    out["operating_grid"] = operating_points.grid()
    out["tau_y_second_change"] = pwm_map.sign_change_frequency(2, 140.0, 145.0)
    out["slopes_140"] = pwm_map.duty_slopes(140.0)
    qv = [(q, pwm_map.mean_lift_exact(150.0, 0.5, {"Q": q})) for q in (1.0, 2.0, 3.0, 5.0, 10.0)]
    h = 1e-4
    up = pwm_map.mean_lift_exact(150.0, 0.5, {"Q": 3 * (1 + h)})
    dn = pwm_map.mean_lift_exact(150.0, 0.5, {"Q": 3 * (1 - h)})
    out["lift_vs_q"] = {"values": qv, "slope": (math.log(up) - math.log(dn)) / (math.log(1 + h) - math.log(1 - h))}
    th, dr = pwm_map._setup(pwm_map.checked_params(None), 150.0, 0.5)
    out["convergence"] = quadrature.fourier_convergence(th, periodic_state.Drive(dr.V_0, 0.3, dr.omega_0))
    rnd = []
    rng = quadrature._rng("convergence")
    for k in range(3):
        th_r, dr_r = quadrature._thorax_point(rng)
        rnd.append((f"random point {k + 1} (Q = {th_r.Q:.2f}, d = {dr_r.d:.2f})", quadrature.fourier_convergence(th_r, dr_r)))
    out["convergence_random"] = rnd
    exact = pwm_map.mean_wrench(150.0, 0.3)
    acc = []
    for N in (4, 16, 64, 256):
        approx = pwm_map.mean_wrench_fourier(150.0, 0.3, N)
        acc.append((N, tuple(abs(approx[i] - exact[i]) / (exact[0] * (pwm_map.NOMINAL["L"] if i == 2 else 1))
                             for i in range(3))))
    out["fourier_accuracy"] = acc
    return out
