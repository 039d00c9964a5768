"""doman2009 as every layer reads it without SymPy: its citation, its vehicle files, how the simulator
flies it, and where its parts are (flapsym.runtime.models)."""
from __future__ import annotations

import math

import numpy as np

from flapsym.runtime import locations
from flapsym.runtime.flight_description import FlightDescription, Limit
from flapsym.runtime.models import Model
from flapsym.runtime.vehicle_files import HOVER_WEIGHTS, INERTIA, LENGTH, OFFSET, Field, VehicleSchema, hover_input

FIELDS = {
    "mass": Field("kg", 0.0, 1.0, meaning="vehicle mass"),
    "wing_length": LENGTH,
    "max_chord": LENGTH,
    "wing_break": LENGTH,  # and below wing_length: see the relations
    "angle_of_attack": Field("deg", 0.0, 90.0, meaning="hinge-stop angle of attack"),
    "air_density": Field("kg/m^3", 0.0, 100.0),
    "hinge_width": LENGTH,
    "dx_R": OFFSET, "dz_R": OFFSET, "dx_L": OFFSET, "dz_L": OFFSET,
    # J1(A) > 0 below its first zero 3.8317: the split-cycle Z force and roll keep their sign
    "stroke_amplitude": Field("rad", 0.0, 3.8317),
    "stroke_bias": Field("rad", -math.pi / 2, math.pi / 2),
    "gravity": Field("m/s^2", 0.0, 100.0),
    **INERTIA,
    **HOVER_WEIGHTS,
    **dict(hover_input(n) for n in ("X", "Z", "L", "M", "N")),
}


def geometry(x: dict[str, float]) -> dict[str, float]:
    """The geometry record (R, b, c, alpha, rho, w, dx_R, dz_R, dx_L, dz_L, A, eta) of a file's values."""
    return {"R": x["wing_length"], "b": x["wing_break"], "c": x["max_chord"],
            "alpha": math.radians(x["angle_of_attack"]), "rho": x["air_density"], "w": x["hinge_width"],
            "dx_R": x["dx_R"], "dz_R": x["dz_R"], "dx_L": x["dx_L"], "dz_L": x["dz_L"],
            "A": x["stroke_amplitude"], "eta": x["stroke_bias"]}


class Flight(FlightDescription):
    """Two wings at their own frequencies: each wing's (omega_W, delta_W) change at its own wingbeat
    starts, the bob-weight zeta at either's; the lift is along x_B, up at hover."""
    hover_quaternion = (math.sqrt(0.5), 0.0, -math.sqrt(0.5), 0.0)
    force_constants = (0, 1)  # k_L, k_D
    wings = ((0, 1), (2, 3))
    shared_inputs = (4,)
    origin_inputs = 2  # t0_L, t0_R
    # relative frequency, split cycle as a fraction of the frequency, per wing; bob-weight in m
    open_loop_offset = (0.0, 0.004, 0.0, -0.002, 4e-6)
    virtual_inputs = ("X", "Z", "L", "M", "N")  # w per weight m g (X, Z) and per m g y_cp (L, M, N)
    # frequencies above half their hover value, split cycles within 0.4 of |delta| < omega / 2
    limits = (Limit(0, lo=0.5, per="hover"), Limit(1, lo=-0.4, hi=0.4, per=0),
              Limit(2, lo=0.5, per="hover"), Limit(3, lo=-0.4, hi=0.4, per=2))
    batch_wingbeats = 90  # a few settling times (~0.9 s)
    # long enough for velocity and rate to settle into their limit cycle (~0.9 s at T: 55 wingbeats)
    report_hover_wingbeats = 72
    allocation_text = "E^-1 (with the bob-weight)"
    allocation_tex = r"$E^{-1}$ of \texttt{allocation}, with the bob-weight"

    def hover(self, trim, p, mass, gravity):
        omega_0, u = trim(p, mass, gravity)
        return p, np.r_[np.array(u).ravel(), 0.0], 2 * math.pi / float(omega_0)  # and no bob-weight shift

    def scaled(self, p, u, factor):
        p, u = p.copy(), u.copy()
        p[0:2] *= factor**2  # k_L, k_D
        u[0:4] /= factor  # omega_L, delta_L, omega_R, delta_R
        return p, u

    def wingbeats(self, p, u):
        return 2 * math.pi / u[0], 2 * math.pi / u[2]

    def reversals(self, p, u, origins):
        """Wing W's wingbeats start at origins[W] + k 2 pi / omega_W and its upstroke lasts
        pi / (omega_W - delta_W) (split_cycle.upstroke_end)."""
        wings = [(2 * math.pi / u[0], math.pi / (u[0] - u[1])), (2 * math.pi / u[2], math.pi / (u[2] - u[3]))]
        return [(P, o, (0.0, d)) for (P, d), o in zip(wings, origins)]

    def inputs(self, u_hover, offset):
        """The split-cycle offsets are fractions of the frequency."""
        u = u_hover.copy()
        off = np.asarray(offset, float)
        u[0] *= 1 + off[0]
        u[2] *= 1 + off[2]
        u[1] = off[1] * u[0]
        u[3] = off[3] * u[2]
        u[4] = off[4]
        return u

    def allocation_map(self, function, p, u_hover, body):
        _, E_inv = function("allocation")(p, u_hover[0])
        weight = body[0] * body[1]
        scale = np.diag([weight, weight] + [weight * p[3]] * 3)  # X, Z per m g; L, M, N per m g y_cp
        return np.array(E_inv).reshape(5, 5) @ scale

    def open_loop_offset_tex(self, number):
        o = self.open_loop_offset
        frequencies = ("the frequencies unchanged" if o[0] == o[2] == 0 else
                       r"the frequencies $\omega_L$, $\omega_R$ raised by the fractions $%s$, $%s$"
                       % (number(o[0]), number(o[2])))
        return (r"split cycles $\delta_L = %s\,\omega_L$, $\delta_R = %s\,\omega_R$, %s, the bob-weight "
                r"shifted by $\zeta = %s$\,$\mu$m" % (number(o[1]), number(o[3]), frequencies, number(o[4] * 1e6)))


MODEL = Model(
    name="doman2009",
    package="flapsym.derivation.doman2009",
    citation=("D. B. Doman, M. W. Oppenheimer, D. O. Sigthorsson, \"Dynamics and Control of a Minimally "
              "Actuated Biomimetic Vehicle: Part I - Aerodynamic Model\", AIAA GNC 2009"),
    citation_tex=(r"D.~B. Doman, M.~W. Oppenheimer, D.~O. Sigthorsson, \emph{Dynamics and Control of a "
                  r"Minimally Actuated Biomimetic Vehicle: Part I --- Aerodynamic Model}, AIAA Guidance, "
                  r"Navigation and Control Conference, Chicago, 2009 (AFRL-RB-WP-TP-2011-3105)."),
    vehicles=VehicleSchema(FIELDS, geometry, relations=(("wing_break", "wing_length"),)),
    default_vehicle=locations.VEHICLES / "robofly.toml",
    flight=Flight(),
    parts={"exports": ".exports:exports", "catalogue": ".verification:build_catalogue",
           "parameters": ".vehicle_values:parameters", "trim": ".vehicle_values:trim",
           "folded_values": ".vehicle_values:folded_values", "hover_plant": ".hover_plant:plant"},
    backends={"c": "flapsym.codegen.backends.c.doman2009",
              "report": "flapsym.codegen.backends.report.doman2009_figures"},
)
