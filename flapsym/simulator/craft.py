"""A vehicle in flight: the generated functions of its paper and their inputs from its vehicle file.

Everything numeric comes from generated/casadi/: the lumped parameters (params_from_geometry of the
vehicle's geometry record, codegen.vehicles.geometry), the hover trim (hover_trim) and the
dynamics. The body record is (m, g, J_xx, J_yy, J_zz, J_xy, J_xz, J_yz) from the file.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import casadi as ca
import numpy as np

from flapsym.runtime import locations, vehicle_files as vehicles
from flapsym.runtime.vehicle_files import Vehicle

PAPERS = ("doman2009", "schenato2003")
DEFAULT_VEHICLES = {"doman2009": locations.VEHICLES / "robofly.toml", "schenato2003": locations.VEHICLES / "mfi.toml"}
# hover attitude (body to fixed, z_f up): doman2009's lift is along x_B, schenato2003's along z_b
# the lumped constants the aerodynamic forces scale with (the batch's parameter errors)
FORCE_CONSTANTS = {"doman2009": (0, 1), "schenato2003": (0,)}
HOVER_QUATERNION = {"doman2009": (math.sqrt(0.5), 0.0, -math.sqrt(0.5), 0.0), "schenato2003": (1.0, 0.0, 0.0, 0.0)}


class FlightError(RuntimeError):
    """The run diverged (a state left its envelope or became non-finite): it stops, says when and why."""


def default_functions() -> Path:
    """The generated CasADi functions flown when no directory is named: the checkout's generated/casadi,
    or the copy installed with the package."""
    return locations.generated_data() / "casadi"


def load_function(functions: Path, paper: str, name: str) -> ca.Function:
    """The generated function `name` of `paper` from the directory `functions` (a generated/casadi)."""
    path = Path(functions) / f"{paper}_{name}.casadi"
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `flapsym regenerate`")
    return ca.Function.load(str(path))


@dataclass
class Craft:
    """One paper's vehicle: p (the lumped parameters), body, the nominal inputs and the wingbeat period."""
    paper: str
    name: str
    p: np.ndarray
    body: np.ndarray
    u_hover: np.ndarray
    period: float  # the nominal wingbeat period at hover, s
    x_hover: np.ndarray = field(default_factory=lambda: np.zeros(13))
    functions: Path = field(default_factory=default_functions)  # the generated functions it flies

    def function(self, name: str) -> ca.Function:
        return load_function(self.functions, self.paper, name)

    def scaled(self, factor: float) -> "Craft":
        """The same averaged wrench at the wingbeat period `factor` times the nominal: the force constants
        scale with the period squared, the frequencies (doman2009: omega, delta) inversely."""
        p, u = self.p.copy(), self.u_hover.copy()
        if self.paper == "doman2009":
            p[0:2] *= factor**2  # k_L, k_D
            u[0:4] /= factor  # omega_L, delta_L, omega_R, delta_R
        else:
            p[0] *= factor**2  # F
            p[3] *= factor  # T
        return replace(self, p=p, u_hover=u, period=self.period * factor)

    @property
    def wings(self) -> tuple[tuple[int, ...], ...]:
        """Which inputs each wingbeat sets, one entry per wing with its own wingbeat starts: doman2009's
        wings run at their own frequencies (omega_W, delta_W); schenato2003's share the period T, so
        both wings' six parameters change together at kT."""
        return ((0, 1), (2, 3)) if self.paper == "doman2009" else ((0, 1, 2, 3, 4, 5),)

    @property
    def shared_inputs(self) -> tuple[int, ...]:
        """Inputs that are not a wing's wingbeat parameter (doman2009's bob-weight): set at every start."""
        return (4,) if self.paper == "doman2009" else ()

    def wingbeat(self, u: np.ndarray) -> tuple[float, ...]:
        """Each wing's wingbeat length at the inputs u, s."""
        if self.paper == "doman2009":
            return 2 * math.pi / u[0], 2 * math.pi / u[2]
        return (float(self.p[3]),)

    def timed_inputs(self, p: np.ndarray, u: np.ndarray, origins) -> tuple:
        """The generated flight_dynamics' inputs before (t, x): doman2009's also each wing's wingbeat
        origin t0_L, t0_R (the phase each wing counts from)."""
        if self.paper == "doman2009":
            return p, self.body, u, [origins[0]], [origins[1]]
        return p, self.body, u

    def with_force_error(self, scales) -> np.ndarray:
        """p with its force constants (doman2009: k_L, k_D; schenato2003: F) multiplied by `scales`."""
        p = self.p.copy()
        p[list(FORCE_CONSTANTS[self.paper])] *= np.asarray(scales, float)
        return p

    def saturated(self, u: np.ndarray) -> np.ndarray:
        """u clipped to the generated functions' domain, with room (the actuator's saturation)."""
        u = np.array(u, float)
        if self.paper == "doman2009":
            for w, d in ((0, 1), (2, 3)):
                u[w] = max(u[w], 0.5 * self.u_hover[w])
                u[d] = min(max(u[d], -0.4 * u[w]), 0.4 * u[w])  # |delta| < omega / 2
        else:
            for k in (0, 3):
                u[k] = min(max(u[k], 0.05), 0.95)  # the domain of rho
            for k in (1, 4):
                u[k] = max(u[k], -0.9)
        return u

    def inputs(self, offset) -> np.ndarray:
        """Hover inputs plus an offset; doman2009's split-cycle offsets are fractions of the frequency."""
        u = self.u_hover + np.asarray(offset, float)
        if self.paper == "doman2009":
            u = self.u_hover.copy()
            off = np.asarray(offset, float)
            u[0] *= 1 + off[0]
            u[2] *= 1 + off[2]
            u[1] = off[1] * u[0]
            u[3] = off[3] * u[2]
            u[4] = off[4]
        return u


def craft(paper: str, vehicle: Vehicle, functions: Path | None = None) -> Craft:
    """The vehicle of a vehicle file as the generated functions in `functions` (default_functions() if
    None) fly it."""
    functions = Path(functions) if functions is not None else default_functions()
    v = vehicle.values
    body = np.array(vehicles.body(vehicle), float)
    p = np.array(load_function(functions, paper, "params_from_geometry")(list(vehicles.geometry(vehicle).values()))).ravel()
    if paper == "doman2009":
        omega_0, u = load_function(functions, paper, "hover_trim")(p, v["mass"], v["gravity"])
        u_hover = np.r_[np.array(u).ravel(), 0.0]  # and no bob-weight shift
        period = 2 * math.pi / float(omega_0)
    else:
        T, u, p_hover = load_function(functions, paper, "hover_trim")(p, v["mass"], v["gravity"])
        p, u_hover, period = np.array(p_hover).ravel(), np.array(u).ravel(), float(T)
    x_hover = np.zeros(13)
    x_hover[6:10] = HOVER_QUATERNION[paper]
    return Craft(paper, vehicle.name, p, body, u_hover, period, x_hover, functions)
