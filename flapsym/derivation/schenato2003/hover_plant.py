"""schenato2003's vehicle at hover as its controller is designed on (derivation/hover_control.py): the
averaged flight dynamics at the vehicle's exact values with T the hover period (hover_trim), the
symmetric trim and the allocation u = u_hover + B^+ w, w Eq 11's virtual input."""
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
    values[s.T] = model.hover_period().xreplace(values)
    return Plant(rhs=sp.Matrix(flight.averaged()).xreplace(values), inputs=model.INPUTS,
                 u_hover=tuple(sp.sympify(s.HOVER[q]) for q in model.INPUTS), q_hover=flight.HOVER_QUATERNION,
                 allocation=sp.Matrix(model.input_map_pinv()).xreplace(values), wingbeats=(values[s.T],),
                 values=values)
