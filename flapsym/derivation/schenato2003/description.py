"""schenato2003 as every layer reads it without SymPy: its citation, its vehicle files, how the simulator
flies it, and where its parts are (flapsym.runtime.models)."""
from __future__ import annotations

import math

import numpy as np

from flapsym.runtime import locations
from flapsym.runtime.flight_description import FlightDescription, Limit
from flapsym.runtime.models import Model
from flapsym.runtime.vehicle_files import HOVER_WEIGHTS, INERTIA, LENGTH, Field, VehicleSchema, hover_input

FIELDS = {
    "mass": Field("kg", 0.0, 1.0),
    "wing_length": LENGTH,
    "wingbeat_frequency": Field("Hz", 0.0, 1e4),
    "thorax_resonance": Field("Hz", 0.0, 1e4),
    "quality_factor": Field("1", 0.5, 1e3),
    "air_density": Field("kg/m^3", 0.0, 100.0),
    "gravity": Field("m/s^2", 0.0, 100.0),
    "wing_area": Field("m^2", 0.0, 1.0),
    "pressure_centre_fraction": Field("1", 0.0, 1.0),
    "force_coefficient": Field("1", 0.0, 10.0),
    # the triangle wave keeps |phi| < pi/2 on each side of the offset
    "stroke_amplitude": Field("rad", 0.0, math.pi / 2),
    **INERTIA,
    **HOVER_WEIGHTS,
    **dict(hover_input(n) for n in ("w_1", "w_2", "w_3", "w_4", "w_5")),
}


def geometry(x: dict[str, float]) -> dict[str, float]:
    """The geometry record (rho_a, C, A_w, L, A_0, T, K_DC, omega_n, Q) of a file's values. The lever arm
    is the centre of pressure; K_DC = 1: the thorax gain is per unit of drive and enters no averaged
    wrench or trim."""
    return {"rho_a": x["air_density"], "C": x["force_coefficient"], "A_w": x["wing_area"],
            "L": x["pressure_centre_fraction"] * x["wing_length"], "A_0": x["stroke_amplitude"],
            "T": 1.0 / x["wingbeat_frequency"], "K_DC": 1.0, "omega_n": 2 * math.pi * x["thorax_resonance"],
            "Q": x["quality_factor"]}


class Flight(FlightDescription):
    """Two wings sharing the period T: all six wing parameters change together at each wingbeat start
    kT; the lift is along z_b, up at hover."""
    hover_quaternion = (1.0, 0.0, 0.0, 0.0)
    force_constants = (0,)  # F
    wings = ((0, 1, 2, 3, 4, 5),)
    # (rho, kappa, gamma) per wing
    open_loop_offset = (0.01, 0.02, 0.01, -0.01, -0.01, 0.0)
    virtual_inputs = ("w_1", "w_2", "w_3", "w_4", "w_5")  # Eq 11's, per f_0 and tau_0
    # each downstroke's share rho within [0.05, 0.95], the shape parameters above -0.9
    limits = (Limit(0, 0.05, 0.95), Limit(3, 0.05, 0.95), Limit(1, lo=-0.9), Limit(4, lo=-0.9))
    batch_wingbeats = 60  # a few settling times (~0.3 s)
    # long enough for velocity and rate to settle into their limit cycle (~0.3 s at T: 35 wingbeats)
    report_hover_wingbeats = 60
    allocation_text = "B^+"
    allocation_tex = r"$B^{+}$ of \texttt{input\_map}"

    def hover(self, trim, p, mass, gravity):
        T, u, p_hover = trim(p, mass, gravity)
        return np.array(p_hover).ravel(), np.array(u).ravel(), float(T)

    def scaled(self, p, u, factor):
        p = p.copy()
        p[0] *= factor**2  # F
        p[3] *= factor  # T
        return p, u.copy()

    def wingbeats(self, p, u):
        return (float(p[3]),)

    def reversals(self, p, u, origins):
        """The wingbeat lasts T from t = 0 and wing w's downstroke rho_w T."""
        T = float(p[3])
        return [(T, 0.0, (0.0, u[0] * T, u[3] * T))]

    def allocation_map(self, function, p, u_hover, body):
        _, B_pinv = function("input_map")(p)
        return np.array(B_pinv)

    def _tuple(self, values, number) -> str:
        return "(" + ", ".join(number(v) for v in values) + ")"

    def open_loop_offset_tex(self, number):
        o = self.open_loop_offset
        return (r"$(\Delta\rho, \Delta\kappa, \Delta\gamma) = %s$ on the left wing and $%s$ on the right"
                % (self._tuple(o[0:3], number), self._tuple(o[3:6], number)))


MODEL = Model(
    name="schenato2003",
    package="flapsym.derivation.schenato2003",
    citation=("L. Schenato, D. Campolo, S. Sastry, \"Controllability Issues in Flapping Flight for "
              "Biomimetic Micro Aerial Vehicles (MAVs)\", IEEE CDC 2003"),
    citation_tex=(r"L. Schenato, D. Campolo, S. Sastry, \emph{Controllability issues in flapping flight for "
                  r"biomimetic Micro Aerial Vehicles (MAVs)}, IEEE Conference on Decision and Control, 2003."),
    vehicles=VehicleSchema(FIELDS, geometry),
    default_vehicle=locations.VEHICLES / "mfi.toml",
    flight=Flight(),
    parts={"exports": ".exports:exports", "catalogue": ".verification:build_catalogue",
           "parameters": ".vehicle_values:parameters", "trim": ".vehicle_values:trim",
           "folded_values": ".vehicle_values:folded_values", "hover_plant": ".hover_plant:plant"},
    backends={"c": "flapsym.codegen.backends.c.schenato2003",
              "report": "flapsym.codegen.backends.report.schenato2003_figures"},
)
