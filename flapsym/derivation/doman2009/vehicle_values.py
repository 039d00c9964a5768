"""A doman2009 vehicle file's exact values: its lumped parameters p, its hover trim table and what
it fixes for a folded C library, at 30 digits from the derived closed forms."""
from __future__ import annotations

import math

import sympy as sp

from flapsym.runtime.vehicle_files import VehicleFile, geometry

from . import model
from . import symbols as s


def parameters(v: VehicleFile) -> dict:
    """The lumped parameter vector p (C struct order) of a doman2009 vehicle file."""
    g = geometry(v)
    lumped = {k: float(e.xreplace({sym: sp.Float(g[sym.name], 30) for sym in e.free_symbols}).evalf(30))
              for k, e in model.lumped_from_geometry().items()}
    values = {sym: g[sym.name] for sym in model.PARAMS if sym.name in g}
    values.update(lumped)
    return {str(sym): values[sym] for sym in model.PARAMS}


def trim(v: VehicleFile, p: dict, number) -> dict:
    """The model's part of a vehicle file's hover trim table (generated/vehicles/<file>.json), at its
    lumped parameters p, each computed value through `number` (the backend's rounding)."""
    subs = {sym: sp.Float(p[str(sym)], 30) for sym in model.PARAMS}
    subs.update({s.m: sp.Float(v.values["mass"], 30), s.g: sp.Float(v.values["gravity"], 30)})
    w0 = float(model.hover_frequency().xreplace(subs).evalf(30))
    subs[s.omega_0] = sp.Float(w0, 30)
    E, Einv = model.allocation_matrices()
    table = []
    for amp in (0.6, 0.8, 1.0, 1.2, 1.4):
        sub_a = {**subs, s.A: sp.Float(amp, 30)}
        table.append({"stroke_amplitude_rad": amp,
                      "hover_frequency_hz": number(float(model.hover_frequency().xreplace(sub_a).evalf(30)) / (2 * math.pi))})
    return {
        "hover": {"omega_0_rad_s": number(w0), "frequency_hz": number(w0 / (2 * math.pi)),
                  "weight_N": number(v.values["mass"] * v.values["gravity"])},
        "allocation": {
            "inputs": ["omega_L", "delta_L", "omega_R", "delta_R", "zeta"],
            "outputs": ["X", "Z", "L", "M", "N"],
            "E": [[number(E[i, j].xreplace(subs).evalf(30)) for j in range(5)] for i in range(5)],
            "E_inverse": [[number(Einv[i, j].xreplace(subs).evalf(30)) for j in range(5)] for i in range(5)],
        },
        "hover_frequency_vs_amplitude": table,
    }


def folded_values(v: VehicleFile, number) -> dict:
    """What the vehicle fixes, by symbol, for its folded C library; each of the file's doubles through
    `number` (the backend's exact conversion)."""
    p = parameters(v)
    values = {sym: number(p[str(sym)]) for sym in model.PARAMS}
    g = geometry(v)  # the physical values behind p: params_from_geometry folds to the constant p
    values.update({sym: number(g[sym.name]) for sym in (s.R, s.b, s.c, s.rho)})
    values.update({s.m: number(v.values["mass"]), s.g: number(v.values["gravity"])})
    values[s.omega_0] = model.hover_frequency().xreplace(values)  # exact: sqrt(m g / k_L) / A
    return values
