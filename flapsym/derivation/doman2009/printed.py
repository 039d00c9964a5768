"""Eqs 34-68 transcribed as the paper prints them (A = 1 rad, eta = 0), for comparison.

Per-wing sigma and xi are written as symbols, as in the paper; comparisons tie them to (omega, delta)
through Eqs 23-24. Where the extracted text is garbled, the best reading is transcribed and the
catalogue entry says what the text shows.
"""
from __future__ import annotations

import sympy as sp

from .sampling import SIGMAS, XIS
from .symbols import alpha, dx_L, dx_R, dz_L, dz_R, inputs, k_D, k_L, t, w, x_cp, y_cp

J1 = sp.besselj(1, 1)
I = {k: sp.Symbol(k, real=True) for k in ("I1", "I2", "I3", "I4", "I5", "I6")}


def wing_symbols(wing: str):
    om, de = inputs(wing)
    return om, de, SIGMAS[wing], XIS[wing]


def frequencies() -> dict:
    """(omega_W, delta_W) -> (sigma_W, xi_W), for evaluating the printed time integrals."""
    return {inputs(wg): (SIGMAS[wg], XIS[wg]) for wg in ("R", "L")}


def tie_sigma() -> dict:
    """sigma_W, xi_W -> Eqs 23-24 of that wing's (omega_W, delta_W)."""
    out = {}
    for wing in ("R", "L"):
        om, de, sg, xs = wing_symbols(wing)
        out[sg] = de * om / (om - 2 * de)
        out[xs] = -2 * sp.pi * de / (om - 2 * de)
    return out


def integrals(wing: str = "R"):
    """Builders of the printed half-stroke integrals: up(f) = int_0^t1 f(theta_U) dt and
    down(f) = int_t1^T f(theta_D) dt, with theta_U = (omega - delta) t, theta_D = (omega + sigma) t + xi."""
    om, de, sg, xs = wing_symbols(wing)
    th_u, th_d = (om - de) * t, (om + sg) * t + xs
    t1, period = sp.pi / (om - de), 2 * sp.pi / om

    def up(f):
        return sp.Integral(f(th_u), (t, 0, t1))

    def down(f):
        return sp.Integral(f(th_d), (t, t1, period))

    return up, down


def s2(th):
    return sp.sin(th) ** 2


def s2c(th):
    return sp.sin(th) ** 2 * sp.cos(sp.cos(th))


def s2s(th):
    return sp.sin(th) ** 2 * sp.sin(sp.cos(th))


def definite_integrals() -> dict[str, sp.Expr]:
    """Eqs 34-39 (right-hand sides), in the paper's single-wing (omega, delta, sigma)."""
    from .symbols import delta, omega

    sg = delta * omega / (omega - 2 * delta)
    return {
        "I1": sp.pi / (2 * (omega - delta)),
        "I2": sp.Integer(0),
        "I3": sp.pi * J1 / (omega - delta),
        "I4": sp.pi / (2 * (omega + sg)),
        "I5": sp.Integer(0),
        "I6": sp.pi * J1 / (omega + sg),
    }


def x_force() -> dict[str, sp.Expr]:
    om, de, sg, _ = wing_symbols("R")
    up, down = integrals("R")
    return {
        "eq41": k_L * om / (2 * sp.pi) * ((om - de) ** 2 * up(s2) + (om + sg) ** 2 * down(s2)),
        "eq42": k_L * om / (2 * sp.pi) * ((om - de) ** 2 * I["I1"] + (om + sg) ** 2 * I["I4"]),
        "eq43": k_L * om / 4 * (2 * om - de + sg),
        "eq44": _left(k_L * om / 4 * (2 * om - de + sg)),
    }


def y_force() -> dict[str, sp.Expr]:
    om, de, sg, _ = wing_symbols("R")
    up, down = integrals("R")
    return {
        "eq46": k_D * om / (2 * sp.pi) * (-(om - de) ** 2 * up(s2s) + (om + sg) ** 2 * down(s2s)),
        "eq47": sp.Integer(0),
        "eq48": sp.Integer(0),
    }


def z_force() -> dict[str, sp.Expr]:
    om, de, sg, _ = wing_symbols("R")
    up, down = integrals("R")
    return {
        "eq50": k_D * om / (2 * sp.pi) * ((om - de) ** 2 * up(s2c) - (om + sg) ** 2 * down(s2c)),
        "eq51": k_D * om / (2 * sp.pi) * ((om - de) ** 2 * I["I3"] - (om + sg) ** 2 * I["I6"]),
        "eq52": -k_D * J1 * om / 2 * (de + sg),
        "eq53": _left(-k_D * J1 * om / 2 * (de + sg)),
    }


def roll() -> dict[str, sp.Expr]:
    om, de, sg, _ = wing_symbols("R")
    up, down = integrals("R")
    y, dz = y_cp, dz_R
    return {
        "eq55": om / (2 * sp.pi) * (
            k_D * y * (om - de) ** 2 * up(s2) + k_D * w / 2 * (om - de) ** 2 * up(s2c)
            + k_D * dz * (om - de) ** 2 * up(s2s) - k_D * (om + sg) ** 2 * y * down(s2)
            - k_D * (om + sg) ** 2 * w / 2 * down(s2c) - k_D * (om + sg) ** 2 * dz * down(s2s)),
        "eq56": om * k_D / (2 * sp.pi) * (
            (om - de) ** 2 * (y * I["I1"] + dz * I["I2"] + w / 2 * I["I3"])
            - (om + sg) ** 2 * (y * I["I4"] + dz * I["I5"] + w / 2 * I["I6"])),
        "eq57": -k_D * om * (de + sg) / 4 * (y + w * J1),
        "eq58": _left(k_D * om * (de + sg) / 4 * (y + w * J1)),
    }


def pitch() -> dict[str, sp.Expr]:
    om, de, sg, _ = wing_symbols("R")
    up, down = integrals("R")
    y, x, dx, dz = y_cp, x_cp, dx_R, dz_R
    ca, sa = sp.cos(alpha), sp.sin(alpha)
    return {
        "eq60": om / (2 * sp.pi) * (
            (om - de) ** 2 * (k_L * dz * up(s2) - k_D * dx * up(s2c) - k_L * x * ca * up(s2c)
                              - k_D * x * sa * up(s2c) + k_L * y * up(s2s))
            + (om + sg) ** 2 * (k_L * dz * down(s2) + k_D * dx * down(s2c) + k_L * x * ca * down(s2c)
                                + k_D * x * sa * down(s2c) + k_L * y * down(s2s))),
        "eq61": om / (2 * sp.pi) * (
            (om - de) ** 2 * (k_L * dz * I["I1"] - k_D * dx * I["I3"] - k_L * x * ca * I["I3"]
                              - k_D * x * sa * I["I3"] + k_L * y * I["I2"])
            + (om + sg) ** 2 * (k_L * dz * I["I4"] + k_D * dx * I["I6"] + k_L * x * ca * I["I6"]
                                + k_D * x * sa * I["I6"] + k_L * y * I["I5"])),
        "eq62": k_L * om / 2 * (x * J1 * ca * (de + sg) + dz / 2 * (2 * om + sg - de))
        + k_D * J1 * om / 2 * ((de + sg) * (x * sa + dx)),
        "eq63": _left(k_L * om / 2 * (x * J1 * ca * (de + sg) + dz / 2 * (2 * om + sg - de))
                      + k_D * J1 * om / 2 * ((de + sg) * (x * sa + dx))),
    }


def yaw() -> dict[str, sp.Expr]:
    om, de, sg, _ = wing_symbols("R")
    omL, deL, sgL, _ = wing_symbols("L")
    up, down = integrals("R")
    y, x, dx = y_cp, x_cp, dx_R
    ca, sa = sp.cos(alpha), sp.sin(alpha)
    return {
        "eq65": om / (2 * sp.pi) * (
            (om - de) ** 2 * (-k_L * w / 2 * up(s2) - k_D * dx * up(s2s) - k_L * y * up(s2c)
                              - k_L * x * ca * up(s2s) - k_D * x * sa * up(s2s))
            + (om + sg) ** 2 * (-k_L * w / 2 * down(s2) + k_D * dx * down(s2s) - k_L * y * down(s2c)
                                + k_L * x * ca * down(s2s) + k_D * x * sa * down(s2s))),
        "eq66": om / (2 * sp.pi) * (
            (om - de) ** 2 * (-k_L * w / 2 * I["I1"] - k_D * dx * I["I2"] - k_L * y * I["I3"]
                              - k_L * x * ca * I["I2"] - k_D * x * sa * I["I2"])
            + (om + sg) ** 2 * (-k_L * w / 2 * I["I4"] + k_D * dx * I["I5"] - k_L * y * I["I6"]
                                + k_L * x * ca * I["I5"] + k_D * x * sa * I["I5"])),
        "eq67": -k_L * om / 2 * ((y * J1 + w / 4) * (2 * om - de + sg)),
        # printed with the right wing's omega, delta, sigma inside the bracket
        "eq68": k_L * omL / 2 * ((y * J1 + w / 4) * (2 * om - de + sg)),
    }


def _left(expr: sp.Expr) -> sp.Expr:
    """The same expression written for the left wing (subscripts RW -> LW)."""
    omR, deR, sgR, xiR = wing_symbols("R")
    omL, deL, sgL, xiL = wing_symbols("L")
    return expr.subs({omR: omL, deR: deL, sgR: sgL, xiR: xiL, dx_R: dx_L, dz_R: dz_L}, simultaneous=True)
