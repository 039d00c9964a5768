"""Split-cycle inputs for a requested averaged wrench: Newton on the averaged model against E^-1.

A RoboFly-class vehicle hovers at its trim (omega_0, 0, omega_0, 0) with the bob-weight centred. For a
requested change of the averaged (X, Z, L, M, N), this solves the averaged model, through the saved
CasADi functions, for (omega_L, delta_L, omega_R, delta_R, zeta) with CasADi's Newton rootfinder, and
compares the answer with the linear allocation E^-1 of the same model: they agree to first order for
small requests and part as the request grows.

Run from the repository root (after `make regenerate`):

    .venv/bin/python examples/casadi_allocation.py
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from flapsym.derivation.doman2009 import vehicle_values
from flapsym.runtime import vehicle_files as vehicles
from flapsym.derivation.doman2009.symbols import PARAMS, dz_L, dz_R

FUNCTIONS = Path(__file__).resolve().parents[1] / "generated" / "casadi"

# The RoboFly-class vehicle file: every value with its unit and its source (or why it is assumed).
VEHICLE = vehicles.load(Path(__file__).resolve().parents[1] / "flapsym" / "vehicles" / "robofly.toml")
MASS, GRAVITY = VEHICLE.values["mass"], VEHICLE.values["gravity"]

ALLOCATED_ROWS = [0, 2, 3, 4, 5]  # X, Z, L, M, N of the averaged wrench (X, Y, Z, L, M, N)
NAMES = ("X", "Z", "L", "M", "N")


def parameter_vector() -> list[float]:
    """p in the C struct order, from the planform through Eq 7's fits (lumped_from_geometry)."""
    p = vehicle_values.parameters(VEHICLE)
    return [p[str(s)] for s in PARAMS]


def load(name: str) -> ca.Function:
    return ca.Function.load(str(FUNCTIONS / f"doman2009_{name}.casadi"))


@dataclass
class Comparison:
    size: float               # request, in fractions of the weight (forces) and weight x wing length
    linear: np.ndarray        # (omega_L, delta_L, omega_R, delta_R, zeta) from E^-1
    newton: np.ndarray        # the same from the averaged model
    input_gap: float          # max scaled |newton - linear| over max scaled |linear - trim|
    linear_wrench_error: float  # averaged-model wrench at the linear inputs, off the request (same scale)
    admissible: bool          # |delta| < omega / 2 on both wings at the Newton solution


class Allocator:
    """The averaged model with the bob-weight, y(v) = (X, Z, L, M, N) at v = (u, zeta), and its two
    inverses around hover. Everything is scaled: inputs by (omega_0, ..., R), wrench by (m g, m g R)."""

    def __init__(self, p: list[float]):
        average, hover, allocation = load("average_wrench"), load("hover_trim"), load("allocation")
        self.p = np.array(p)
        omega_0, u_trim = hover(self.p, MASS, GRAVITY)
        self.omega_0 = float(omega_0)
        E, E_inv = allocation(self.p, omega_0)
        self.E, self.E_inv = np.array(E), np.array(E_inv)
        self.v0 = np.append(np.array(u_trim).ravel(), 0.0)
        length = VEHICLE.values["wing_length"]
        self.v_scale = np.array([self.omega_0] * 4 + [length])
        self.y_scale = np.array([MASS * GRAVITY] * 2 + [MASS * GRAVITY * length] * 3)

        v = ca.SX.sym("v", 5)
        shifted = ca.SX(self.p)
        for i in (PARAMS.index(dz_R), PARAMS.index(dz_L)):  # the bob-weight: dz -> dz - zeta
            shifted[i] = shifted[i] - v[4]
        wrench = average(shifted, v[:4])
        self.y = ca.Function("y", [v], [ca.vertcat(*[wrench[i] for i in ALLOCATED_ROWS])])
        self.y0 = np.array(self.y(self.v0)).ravel()

        x, request = ca.SX.sym("x", 5), ca.SX.sym("request", 5)  # scaled increments
        residual = (self.y(self.v0 + self.v_scale * x) - self.y0) / self.y_scale - request
        self.solve = ca.rootfinder("allocate", "newton", {"x": x, "p": request, "g": residual},
                                   {"abstol": 1e-14, "max_iter": 50, "error_on_fail": False})

    def compare(self, direction: np.ndarray, size: float) -> Comparison:
        request = size * direction
        linear = self.v0 + self.E_inv @ (request * self.y_scale)
        x = np.array(self.solve(x0=np.zeros(5), p=request)["x"]).ravel()
        newton = self.v0 + self.v_scale * x
        step = np.max(np.abs((linear - self.v0) / self.v_scale))
        gap = np.max(np.abs((newton - linear) / self.v_scale)) / step
        achieved = (np.array(self.y(linear)).ravel() - self.y0) / self.y_scale
        error = np.max(np.abs(achieved - request)) / np.max(np.abs(request))
        residual = (np.array(self.y(newton)).ravel() - self.y0) / self.y_scale - request
        admissible = bool(abs(newton[1]) < newton[0] / 2 and abs(newton[3]) < newton[2] / 2)
        if np.max(np.abs(residual)) > 1e-9 * max(1.0, np.max(np.abs(request))):
            raise RuntimeError(f"Newton did not converge at request size {size}: residual {residual}")
        return Comparison(size, linear, newton, gap, error, admissible)


# A combined request: more lift, a side force Z, and all three moments (scaled units, see Allocator).
DIRECTION = np.array([1.0, 0.3, 0.2, -0.2, 0.1])
SIZES = (1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.2, 0.3)


def _inputs(v: np.ndarray) -> str:
    return " ".join(f"{x:8.2f}" for x in v[:4]) + f" {v[4] * 1e3:7.3f}"


def main() -> list[Comparison]:
    allocator = Allocator(parameter_vector())
    print(f"RoboFly-class vehicle, m = {MASS * 1e6:.0f} mg: hover at omega_0 = {allocator.omega_0:.1f} rad/s "
          f"({allocator.omega_0 / (2 * math.pi):.1f} Hz)")
    print(f"request direction (dX, dZ)/(m g), (dL, dM, dN)/(m g R) = {DIRECTION.tolist()}")
    print("inputs: omega_L, delta_L, omega_R, delta_R [rad/s], zeta [mm]; input gap: max |Newton - E^-1| "
          "over max |E^-1 - trim|, scaled by (omega_0, R)")
    columns = ("size", "E^-1", "Newton", "input gap", "E^-1 wrench err")
    print(f"{columns[0]:>7}  {columns[1]:<46}  {columns[2]:<46}  {columns[3]:>9}  {columns[4]:>15}")
    rows = []
    for size in SIZES:
        row = allocator.compare(DIRECTION, size)
        rows.append(row)
        flag = "" if row.admissible else "  (Newton leaves |delta| < omega/2)"
        print(f"{size:7.0e}  {_inputs(row.linear):<46}  {_inputs(row.newton):<46}  {row.input_gap:9.1e}  "
              f"{row.linear_wrench_error:15.1e}{flag}")
    slope = math.log(rows[1].input_gap / rows[0].input_gap) / math.log(rows[1].size / rows[0].size)
    print(f"input gap ~ size^{slope:.2f} for small requests (the absolute difference ~ size^{1 + slope:.2f}): "
          "the two agree to first order.")
    parted = next((r.size for r in rows if r.linear_wrench_error > 0.01), None)
    if parted is None:
        print(f"E^-1 stays within 1 % of the requested wrench up to a request of {SIZES[-1]:g}.")
    else:
        print(f"They part from a request of {parted:g}: there E^-1 misses the requested wrench by more "
              "than 1 %.")
    return rows


if __name__ == "__main__":
    main()
