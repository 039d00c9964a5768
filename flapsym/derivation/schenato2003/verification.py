"""The schenato2003 catalogue: Eqs 1-21, Table I, the quadrant table and the paper's claims, each
printed form against the derivation under the paper's stated conventions. The checks are in checks/,
a module per physical idea; build_catalogue calls them in the paper's order."""
from __future__ import annotations

from . import flight, quadrature
from . import symbols as s
from ..catalogue import Catalogue
from .checks import (
    averaging, delayed_stall, input_map, mean_wrench_map, operating_points, pwm_drive, pwm_numbers, quality_factor,
    rigid_body, stroke, thorax,
)

CONVENTIONS = [
    "R maps body components to fixed-frame components (v_a = R v_b); angular velocity is the sum of the "
    "right-handed rates of successive rotations, so dR/dt = R hat(omega^b) with hat(w) q = w x q (derived).",
    "Eq 1's drag is -c v per unit mass (c in 1/s) and gravity is -g z_f.",
    "Wing tips as the paper states them: p_l = L (sin phi_l, -cos phi_l, 0), p_r = L (sin phi_r, cos phi_r, 0); "
    "'swapped' names the mirror image (left wing along +y_b) used only to name a reconciling convention.",
    "The chord is along z_b at psi = 0; psi of Eq 4 turns the left wing about +r and the right about -r "
    "(mirror images): the sense for which alpha = arccos(t . v/|v|) is 45 deg with the leading edge leading.",
    "The downstroke is the first rho T of the wingbeat and runs from the top of the stroke to the bottom "
    "(phidot < 0); the upstroke returns in (1 - rho) T.",
    "The thorax is the second-order system with DC gain K_DC, resonance omega_n and quality factor Q: "
    "phi'' + (omega_n/Q) phi' + omega_n^2 phi = K_DC omega_n^2 v (Eq 14's transfer function).",
    "Eq 17's series is one-sided: W_n = (2/T) int w exp(-j n omega_0 t) dt, W_DC = (1/T) int w dt; time runs "
    "from the start of the +V_0 pulse (Eq 16).",
    "Section III's symmetric wings: phi_l = phi_r = phi(t), the thorax output; Eq 18's mean wrench is "
    "(f_z, f_x, tau_y), in the order of Eq 19.",
    "PWM numbers use a blowfly-sized F, L and K_DC V_0 = pi/(4 Q) rad (a 1 rad fundamental at resonance); "
    "see derivation/schenato2003/pwm_map.py.",
]


def build_catalogue() -> Catalogue:
    cat = Catalogue("schenato2003", conventions=list(CONVENTIONS))
    quad = quadrature.run()
    numbers = pwm_numbers.compute()
    rigid_body.add(cat)
    delayed_stall.add(cat)
    stroke.add(cat)
    averaging.add(cat, quad)
    input_map.add(cat, quad)
    thorax.add(cat, quad)
    pwm_drive.add(cat, quad, numbers)
    mean_wrench_map.add(cat, numbers)
    operating_points.add(cat, numbers)
    quality_factor.add(cat, numbers)
    for entry in flight.catalogue_entries():
        cat.add(entry)
    cat.add(_linearisation_entry())
    order = {f"eq{i}": float(i) for i in range(1, 22)}
    order.update({"eq4_rotation": 4.1, "tip_positions": 2.5, "eq5_F": 5.1, "eq9_fz": 9.1, "eq10_tz": 10.1, "jacobian": 10.2,
                  "input_map": 12.1, "input_map_pinv": 12.2, "pseudo_inverse": 12.3, "hover_trim": 12.4,
                  "eq13_input": 13.1, "table1": 17.1, "steady_state": 17.2, "pwm_mean_wrench": 18.1,
                  "phase_plane_area": 18.2, "quadrant_table": 18.3,
                  "operating_quadrants": 18.35, "fz_maximum": 18.4,
                  "pi_local_invertibility": 19.1, "time_constant": 21.1, "settling_within_a_cycle": 21.2,
                  "lift_quality_factor": 21.3, "flight_dynamics": 1.1, "averaged_flight_dynamics": 1.2,
                  "hover_linearisation": 1.3})
    for i, name in enumerate(s.WRENCH_NAMES):
        order[f"eq6_{name}"] = 6.1 + i / 100
    cat.entries.sort(key=lambda e: order.get(e.id, 1000.0))
    return cat


def _linearisation_entry():
    """The catalogue entry of the exported hover_linearisation (derivation/hover_control.py's check)."""
    from ..hover_control import linearisation_entry
    from .exports import _averaged_at_hover_period, _hover_inputs, exports
    from . import model
    from .flight import HOVER_QUATERNION, frozen_state_point

    point, _, _ = frozen_state_point("schenato2003-hover-linearisation")
    return linearisation_entry(exports().function("hover_linearisation"), _averaged_at_hover_period(),
                               model.INPUTS, _hover_inputs(), HOVER_QUATERNION, point,
                               "identity attitude, symmetric inputs, T the hover period")
