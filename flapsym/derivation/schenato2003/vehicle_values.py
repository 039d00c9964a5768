"""A schenato2003 vehicle file's exact values: its lumped parameters p, its hover trim table and what
it fixes for a folded C library, at 30 digits from the derived closed forms."""
from __future__ import annotations

import sympy as sp

from flapsym.runtime.vehicle_files import VehicleFile, geometry

from . import delayed_stall, model
from . import symbols as s


def parameters(v: VehicleFile) -> dict:
    """p = (F, L, A_0, T, K_DC, omega_n, Q) of a schenato2003 vehicle file; T at its wingbeat
    frequency, K_DC = 1 (the thorax gain is per unit of drive and does not enter the trim)."""
    g = geometry(v)
    force = delayed_stall.lumped_constant()
    values = {sym: g[sym.name] for sym in model.PARAMS if sym.name in g}
    values[s.F] = float(force.xreplace({sym: sp.Float(g[sym.name], 30) for sym in force.free_symbols}).evalf(30))
    return {str(sym): values[sym] for sym in model.PARAMS}


def trim(v: VehicleFile, p: dict, number) -> dict:
    """The model's part of a vehicle file's hover trim table (generated/vehicles/<file>.json), at its
    lumped parameters p, each computed value through `number` (the backend's rounding)."""
    subs = {sym: sp.Float(p[str(sym)], 30) for sym in model.PARAMS}
    subs.update({s.m: sp.Float(v.values["mass"], 30), s.g: sp.Float(v.values["gravity"], 30)})
    period = float(model.hover_period().xreplace(subs).evalf(30))
    B, Bp = model.input_map().xreplace(subs), model.input_map_pinv().xreplace(subs)
    return {
        "hover": {"period_s": number(period), "frequency_hz": number(1.0 / period),
                  "weight_N": number(v.values["mass"] * v.values["gravity"]),
                  "wingbeat_frequency_hz": v.values["wingbeat_frequency"],
                  "note": "the symmetric wingbeat (rho = 1/2, kappa = gamma = 0) whose mean lift equals the weight"},
        "input_map": {
            "inputs": [str(x) for x in model.INPUTS],
            "outputs": ["w1", "w2", "w3", "w4", "w5"],
            "B": [[number(B[i, j].evalf(30)) for j in range(6)] for i in range(5)],
            "B_pinv": [[number(Bp[i, j].evalf(30)) for j in range(5)] for i in range(6)],
        },
    }


def folded_values(v: VehicleFile, number) -> dict:
    """What the vehicle fixes, by symbol, for its folded C library; each of the file's doubles through
    `number` (the backend's exact conversion)."""
    p = parameters(v)
    values = {sym: number(p[str(sym)]) for sym in model.PARAMS}
    g = geometry(v)  # the physical values behind F: params_from_geometry folds to the constant p
    values.update({sym: number(g[sym.name]) for sym in (s.rho_a, s.C, s.A_w)})
    values.update({s.m: number(v.values["mass"]), s.g: number(v.values["gravity"])})
    return values
