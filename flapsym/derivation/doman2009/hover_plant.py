"""doman2009's vehicle at hover as its controller is designed on (derivation/hover_control.py): the
averaged flight dynamics at the vehicle's exact values, the trim (both wings at omega_0, no split cycle,
no bob-weight shift) and the allocation u = u_hover + E^-1 S w, the virtual input w = (dX, dZ, L, M, N)
per weight m g (X, Z) and per m g y_cp (L, M, N)."""
from __future__ import annotations

import sympy as sp

from flapsym.runtime.vehicle_files import VehicleFile, body

from .. import flight as rigid
from ..hover_control import Plant
from . import flight, model, vehicle_values
from . import symbols as s


def plant(v: VehicleFile) -> Plant:
    values = vehicle_values.folded_values(v, lambda x: sp.Rational(float(x)))
    values.update({J: sp.Rational(float(x)) for J, x in zip(rigid.INERTIA, body(v)[2:])})
    omega_0 = values[s.omega_0]
    weight = values[s.m] * values[s.g]
    scale = sp.diag(weight, weight, *([weight * values[s.y_cp]] * 3))
    E_inv = model.allocation_matrices()[1].xreplace(values)
    return Plant(rhs=sp.Matrix(flight.averaged()).xreplace(values), inputs=flight.FLIGHT_INPUTS,
                 u_hover=(omega_0, sp.Integer(0), omega_0, sp.Integer(0), sp.Integer(0)),
                 q_hover=flight.HOVER_QUATERNION, allocation=E_inv * scale,
                 wingbeats=(2 * sp.pi / s.omega_L, 2 * sp.pi / s.omega_R), values=values)
