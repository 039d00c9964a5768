"""The toy as flapsym reads it without SymPy: its citation, its vehicle files, how the simulator flies
it, and where its parts are."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from flapsym.runtime.flight_description import FlightDescription
from flapsym.runtime.models import Model
from flapsym.runtime.vehicle_files import INERTIA, LENGTH, Field, VehicleSchema

FIELDS = {
    "mass": Field("kg", 0.0, 1.0),
    "gravity": Field("m/s^2", 0.0, 100.0),
    "air_density": Field("kg/m^3", 0.0, 100.0),
    "wing_area": Field("m^2", 0.0, 1.0),
    "lift_coefficient": Field("1", 0.0, 10.0),
    "pressure_centre": LENGTH,
    "stroke_amplitude": Field("rad", 0.0, math.pi / 2),
    **INERTIA,
}


def geometry(x: dict[str, float]) -> dict[str, float]:
    """The geometry record (rho, S, C, R, A) of a vehicle file's values."""
    return {"rho": x["air_density"], "S": x["wing_area"], "C": x["lift_coefficient"], "R": x["pressure_centre"],
            "A": x["stroke_amplitude"]}


class Flight(FlightDescription):
    """One wing, one input (its frequency omega), changed at each wingbeat start; lift along z_b."""
    force_constants = (0,)  # k
    wings = ((0,),)
    open_loop_offset = (0.01,)  # the frequency raised by 1 %
    allocation_text = "none (the toy has one input)"

    def hover(self, trim, p, mass, gravity):
        omega_0, u = trim(p, mass, gravity)
        return p, np.array(u).ravel(), 2 * math.pi / float(omega_0)

    def scaled(self, p, u, factor):
        p, u = p.copy(), u.copy()
        p[0] *= factor**2  # k
        u[0] /= factor  # omega
        return p, u

    def wingbeats(self, p, u):
        return (2 * math.pi / u[0],)

    def reversals(self, p, u, origins):
        period = 2 * math.pi / u[0]
        return [(period, 0.0, (0.0, period / 4, 3 * period / 4))]  # phidot = 0 at a quarter and three

    def inputs(self, u_hover, offset):
        return u_hover * (1 + np.asarray(offset, float))


MODEL = Model(
    name="toy",
    package="flapsym_toy",
    citation="A single-wing toy flapping model (flapsym's README, \"A model of your own\")",
    citation_tex=r"A single-wing toy flapping model (flapsym's README, \emph{A model of your own}).",
    vehicles=VehicleSchema(FIELDS, geometry),
    default_vehicle=Path(__file__).resolve().parent / "toy.toml",
    flight=Flight(),
    parts={"exports": ".exports:exports", "catalogue": ".verification:build_catalogue"},
)
