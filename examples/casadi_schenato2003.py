"""Wing parameters for a requested virtual input w: the averaged Schenato model against B^+.

An MFI-class vehicle hovers with both wings flapping symmetrically (rho = 1/2, kappa = gamma = 0) at the
period the hover trim gives. For a requested w = (f_x / f_0, (f_z - f_0) / f_0, tau_x / tau_0,
tau_y / tau_0, tau_z / tau_0) (Eq 12, f_0 = m g the hover lift, tau_0 = f_0 L A_0), this finds the six
wing parameters nu = (rho_l, kappa_l, gamma_l, rho_r, kappa_r, gamma_r) two ways, through the saved
CasADi functions:

- linear: nu = nu_hover + B^+ w, the least-norm solution of the linearised map w = B (nu - nu_hover);
- averaged model: the least-norm nu - nu_hover whose averaged wrench gives w exactly (five equations in
  six unknowns), from the optimality conditions nu - nu_hover + J(nu)^T lambda = 0, w(nu) = w_request
  solved by CasADi's Newton rootfinder with exact derivatives from its AD.

They agree to first order for small requests and part as the request grows; the averaged model also
shows the side force f_y that no wing parameter controls (B has no row for it).

Run from the repository root (after `make regenerate`):

    .venv/bin/python examples/casadi_schenato2003.py
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from flapsym.derivation.schenato2003 import vehicle_values
from flapsym.runtime import vehicle_files as vehicles
from flapsym.derivation.schenato2003.symbols import A_0, INPUTS, PARAMS, L

ROOT = Path(__file__).resolve().parents[1]
FUNCTIONS = ROOT / "generated" / "casadi"

# The MFI-class vehicle file: every value with its unit and its source (or why it is assumed).
VEHICLE = vehicles.load(ROOT / "flapsym" / "vehicles" / "mfi.toml")
MASS, GRAVITY = VEHICLE.values["mass"], VEHICLE.values["gravity"]

ROWS = [0, 2, 3, 4, 5]  # f_x, f_z, tau_x, tau_y, tau_z of the averaged wrench, the rows of B
F_Y = 1


def load(name: str) -> ca.Function:
    return ca.Function.load(str(FUNCTIONS / f"schenato2003_{name}.casadi"))


@dataclass
class Comparison:
    size: float                 # the request, max |w|
    linear: np.ndarray          # nu from B^+
    newton: np.ndarray          # nu from the averaged model
    input_gap: float            # max |newton - linear| over max |linear - nu_hover|
    linear_wrench_error: float  # max |w(linear) - w_request| over max |w_request|
    side_force: float           # f_y / f_0 of the averaged model at the Newton solution
    admissible: bool            # 0 < rho < 1 and kappa > -1 on both wings at the Newton solution


class Allocator:
    """The averaged model as w(nu), normalised as in Eq 12 about the vehicle's hover trim, and its two
    least-norm inverses."""

    def __init__(self):
        p = vehicle_values.parameters(VEHICLE)  # T at the vehicle's stated wingbeat frequency
        self.p_vehicle = np.array([p[str(s)] for s in PARAMS])
        trim = load("hover_trim")(p=self.p_vehicle, m=MASS, g=GRAVITY)
        self.period = float(trim["T"])
        self.p = np.array(trim["p_hover"]).ravel()
        self.nu0 = np.array(trim["u"]).ravel()
        maps = load("input_map")(p=self.p)
        self.B, self.B_pinv = np.array(maps["B"]), np.array(maps["B_pinv"])

        average = load("average_wrench")
        self.f_0 = float(average(self.p, self.nu0)[2])  # the hover lift: m g at the trimmed period
        tau_0 = self.f_0 * self.p[PARAMS.index(L)] * self.p[PARAMS.index(A_0)]  # Eq 12: 32 F L A_0^3 / T^2
        nu = ca.SX.sym("nu", 6)
        wrench = average(self.p, nu)
        scales = [self.f_0, self.f_0, tau_0, tau_0, tau_0]
        hover = [0.0, self.f_0, 0.0, 0.0, 0.0]
        w = ca.vertcat(*[(wrench[i] - h) / c for i, h, c in zip(ROWS, hover, scales)])
        self.w = ca.Function("w", [nu], [w])
        self.side = ca.Function("side", [nu], [wrench[F_Y] / self.f_0])

        # least norm: stationarity of |nu - nu_0|^2 / 2 + lambda . (w(nu) - request), and feasibility
        x, request = ca.SX.sym("x", 11), ca.SX.sym("request", 5)
        nu_x, lam = x[:6], x[6:]
        w_x = self.w(nu_x)
        residual = ca.vertcat(nu_x - self.nu0 + ca.jacobian(w_x, nu_x).T @ lam, w_x - request)
        self.solve = ca.rootfinder("least_norm", "newton", {"x": x, "p": request, "g": residual},
                                   {"abstol": 1e-14, "max_iter": 50, "error_on_fail": False})

    def compare(self, direction: np.ndarray, size: float) -> Comparison:
        request = size * direction / np.max(np.abs(direction))
        linear = self.nu0 + self.B_pinv @ request
        start = np.concatenate([self.nu0, np.zeros(5)])
        newton = np.array(self.solve(x0=start, p=request)["x"]).ravel()[:6]
        achieved = np.array(self.w(newton)).ravel()
        if np.max(np.abs(achieved - request)) > 1e-12 * max(1.0, np.max(np.abs(request))):
            raise RuntimeError(f"Newton did not converge at request size {size}: w = {achieved}, "
                               f"requested {request}")
        step = np.max(np.abs(linear - self.nu0))
        gap = np.max(np.abs(newton - linear)) / step
        error = np.max(np.abs(np.array(self.w(linear)).ravel() - request)) / np.max(np.abs(request))
        rho, kappa = newton[[0, 3]], newton[[1, 4]]
        admissible = bool(np.all((rho > 0) & (rho < 1)) and np.all(kappa > -1))
        return Comparison(size, linear, newton, gap, error, float(self.side(newton)), admissible)


# A combined request: forward thrust, more lift, and all three torques (w_1 ... w_5).
DIRECTION = np.array([0.3, 1.0, 0.2, -0.2, 0.1])
SIZES = (1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.2, 0.3)


def _inputs(nu: np.ndarray) -> str:
    return " ".join(f"{x:7.4f}" for x in nu)


def main() -> list[Comparison]:
    allocator = Allocator()
    stated = VEHICLE.values["wingbeat_frequency"]
    print(f"MFI-class vehicle, m = {MASS * 1e6:.0f} mg, A_0 = {allocator.p[PARAMS.index(A_0)]:.2f} rad: hovers "
          f"at T = {allocator.period * 1e3:.3f} ms ({1 / allocator.period:.1f} Hz; the vehicle file states "
          f"{stated:.0f} Hz), f_0 = m g = {allocator.f_0 * 1e6:.1f} uN")
    print(f"request direction w = {DIRECTION.tolist()} (scaled to max |w| = size)")
    print(f"nu = ({', '.join(str(s) for s in INPUTS)}); input gap: max |Newton - B^+| over max |B^+ - hover|; "
          "f_y / f_0 at the Newton solution")
    columns = ("size", "B^+", "Newton", "input gap", "B^+ w err", "f_y / f_0")
    print(f"{columns[0]:>7}  {columns[1]:<47}  {columns[2]:<47}  {columns[3]:>9}  {columns[4]:>9}  {columns[5]:>9}")
    rows = []
    for size in SIZES:
        row = allocator.compare(DIRECTION, size)
        rows.append(row)
        flag = "" if row.admissible else "  (Newton leaves 0 < rho < 1, kappa > -1)"
        print(f"{size:7.0e}  {_inputs(row.linear):<47}  {_inputs(row.newton):<47}  {row.input_gap:9.1e}  "
              f"{row.linear_wrench_error:9.1e}  {row.side_force:9.1e}{flag}")
    slope = np.log(rows[1].input_gap / rows[0].input_gap) / np.log(rows[1].size / rows[0].size)
    print(f"input gap ~ size^{slope:.2f} for small requests (the absolute difference ~ size^{1 + slope:.2f}): "
          "the two agree to first order.")
    parted = next((r.size for r in rows if r.linear_wrench_error > 0.01), None)
    if parted is None:
        print(f"B^+ stays within 1 % of the requested w up to a request of {SIZES[-1]:g}.")
    else:
        print(f"They part from a request of {parted:g}: there B^+ misses the requested w by more than 1 %.")
    return rows


if __name__ == "__main__":
    main()
