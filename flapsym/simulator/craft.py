"""A vehicle in flight: the generated functions of its model and their inputs from its vehicle file.

Everything numeric comes from the generated CasADi functions of a directory (generated/casadi by
default): the lumped parameters (params_from_geometry of the vehicle's geometry record,
runtime.vehicle_files.geometry), the hover trim (hover_trim) and the dynamics. The body record is
(m, g, J_xx, J_yy, J_zz, J_xy, J_xz, J_yz) from the file. What differs between models (which inputs
each wing sets, the hover attitude, the saturation) is the model's flight description.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import casadi as ca
import numpy as np

from flapsym.runtime import locations, vehicle_files as vehicles
from flapsym.runtime.flight_description import FlightDescription
from flapsym.runtime.models import model
from flapsym.runtime.points import declaration
from flapsym.runtime.vehicle_files import VehicleFile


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
    # the hover LQR's Bryson scales from the vehicle file (vehicle_files.hover_weights)
    weights: dict = field(default_factory=dict)

    def function(self, name: str) -> ca.Function:
        return load_function(self.functions, self.paper, name)

    @property
    def declaration(self) -> dict:
        """The declaration of the model's flight_dynamics (its inputs' names, units and domains) in the
        tree of the functions flown: <tree>/python/<paper>.json beside <tree>/casadi."""
        tree = Path(self.functions).parent
        try:
            functions = declaration(self.paper, tree)["functions"]
        except FileNotFoundError:
            raise FileNotFoundError(f"{tree / 'python' / (self.paper + '.json')} is missing: the declaration of the "
                                    "functions flown is generated beside them (`flapsym regenerate`)") from None
        return next(f for f in functions if f["name"] == "flight_dynamics")

    @property
    def flight(self) -> FlightDescription:
        """What the model's description says of its flight (flapsym.runtime.flight_description)."""
        return model(self.paper).flight

    def scaled(self, factor: float) -> "Craft":
        """The same averaged wrench at the wingbeat period `factor` times the nominal: the force constants
        scale with the period squared (the model says which parameters and inputs move)."""
        p, u = self.flight.scaled(self.p, self.u_hover, factor)
        return replace(self, p=p, u_hover=u, period=self.period * factor)

    @property
    def wings(self) -> tuple[tuple[int, ...], ...]:
        """Which inputs each wingbeat sets, one entry per wing with its own wingbeat starts."""
        return self.flight.wings

    @property
    def shared_inputs(self) -> tuple[int, ...]:
        """Inputs that are not a wing's wingbeat parameter, set at every start."""
        return self.flight.shared_inputs

    @property
    def force_constants(self) -> tuple[int, ...]:
        """The lumped constants of p the aerodynamic forces scale with."""
        return self.flight.force_constants

    def wingbeat(self, u: np.ndarray) -> tuple[float, ...]:
        """Each wing's wingbeat length at the inputs u, s."""
        return self.flight.wingbeats(self.p, u)

    def timed_inputs(self, p: np.ndarray, u: np.ndarray, origins) -> tuple:
        """The generated flight_dynamics' inputs before (t, x): with the model's wingbeat origins (the
        phase each wing counts from) where it takes them."""
        return (p, self.body, u, *([o] for o in origins[:self.flight.origin_inputs]))

    def with_force_error(self, scales) -> np.ndarray:
        """p with its force constants multiplied by `scales`."""
        p = self.p.copy()
        p[list(self.force_constants)] *= np.asarray(scales, float)
        return p

    def saturated(self, u: np.ndarray) -> np.ndarray:
        """u clipped to the generated functions' domain, with room (the actuator's saturation)."""
        return self.flight.saturated(u, self.u_hover)

    def inputs(self, offset) -> np.ndarray:
        """Hover inputs with an offset, as the model reads it."""
        return self.flight.inputs(self.u_hover, offset)


def craft(paper: str, vehicle: VehicleFile, functions: Path | None = None) -> Craft:
    """The vehicle of a vehicle file as the generated functions in `functions` (default_functions() if
    None) fly it."""
    functions = Path(functions) if functions is not None else default_functions()
    flight = model(paper).flight
    if flight is None:
        raise FlightError(f"model {paper} has no flight description: the simulator cannot fly it")
    v = vehicle.values
    body = np.array(vehicles.body(vehicle), float)
    p = np.array(load_function(functions, paper, "params_from_geometry")(list(vehicles.geometry(vehicle).values()))).ravel()
    p, u_hover, period = flight.hover(load_function(functions, paper, "hover_trim"), p, v["mass"], v["gravity"])
    x_hover = np.zeros(13)
    x_hover[6:10] = flight.hover_quaternion
    weights = vehicles.hover_weights(vehicle, flight.virtual_inputs) if flight.hovers else {}
    return Craft(paper, vehicle.name, p, body, u_hover, period, x_hover, functions, weights)
