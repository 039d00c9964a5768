"""Hover trim tables of each vehicle file, from the derived closed forms (generated/vehicles/*.json)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import sympy as sp

from flapsym.codegen.pipeline import Context, emitter, write_text
from flapsym.runtime import vehicle_files as vehicles
from flapsym.runtime.vehicle_files import Vehicle


def _num(x: float) -> float:
    """Round to 12 significant digits: the JSON stays stable against last-bit differences of libm."""
    return float(f"{float(x):.12g}")


def doman2009_parameters(v: Vehicle) -> dict:
    """The lumped parameter vector p (C struct order) of a doman2009 vehicle file."""
    from flapsym.derivation.doman2009 import model

    g = vehicles.geometry(v)
    lumped = {k: float(e.xreplace({sym: sp.Float(g[sym.name], 30) for sym in e.free_symbols}).evalf(30))
              for k, e in model.lumped_from_geometry().items()}
    values = {sym: g[sym.name] for sym in model.PARAMS if sym.name in g}
    values.update(lumped)
    return {str(sym): values[sym] for sym in model.PARAMS}


def doman2009_trim(v: Vehicle) -> dict:
    from flapsym.derivation.doman2009 import model
    from flapsym.derivation.doman2009 import symbols as s

    p = doman2009_parameters(v)
    subs = {sym: sp.Float(p[str(sym)], 30) for sym in model.PARAMS}
    subs.update({s.m: sp.Float(v.values["mass"], 30), s.g: sp.Float(v.values["gravity"], 30)})
    w0 = float(model.hover_frequency().xreplace(subs).evalf(30))
    subs[s.omega_0] = sp.Float(w0, 30)
    E, Einv = model.allocation_matrices()
    table = []
    for amp in (0.6, 0.8, 1.0, 1.2, 1.4):
        sub_a = {**subs, s.A: sp.Float(amp, 30)}
        table.append({"stroke_amplitude_rad": amp,
                      "hover_frequency_hz": _num(float(model.hover_frequency().xreplace(sub_a).evalf(30)) / (2 * math.pi))})
    return {
        "vehicle": v.name,
        "paper": v.paper,
        "file": f"vehicles/{v.file}",
        "inputs": {k: {"value": v.values[k], "unit": v.units[k], "source": v.sources[k]} for k in v.values},
        "parameters": {k: _num(x) for k, x in p.items()},
        "hover": {"omega_0_rad_s": _num(w0), "frequency_hz": _num(w0 / (2 * math.pi)),
                  "weight_N": _num(v.values["mass"] * v.values["gravity"])},
        "allocation": {
            "inputs": ["omega_L", "delta_L", "omega_R", "delta_R", "zeta"],
            "outputs": ["X", "Z", "L", "M", "N"],
            "E": [[_num(E[i, j].xreplace(subs).evalf(30)) for j in range(5)] for i in range(5)],
            "E_inverse": [[_num(Einv[i, j].xreplace(subs).evalf(30)) for j in range(5)] for i in range(5)],
        },
        "hover_frequency_vs_amplitude": table,
    }


def schenato2003_parameters(v: Vehicle) -> dict:
    """p = (F, L, A_0, T, K_DC, omega_n, Q) of a schenato2003 vehicle file; T at its wingbeat
    frequency, K_DC = 1 (the thorax gain is per unit of drive and does not enter the trim)."""
    from flapsym.derivation.schenato2003 import delayed_stall, model
    from flapsym.derivation.schenato2003 import symbols as s

    g = vehicles.geometry(v)
    force = delayed_stall.lumped_constant()
    values = {sym: g[sym.name] for sym in model.PARAMS if sym.name in g}
    values[s.F] = float(force.xreplace({sym: sp.Float(g[sym.name], 30) for sym in force.free_symbols}).evalf(30))
    return {str(sym): values[sym] for sym in model.PARAMS}


def schenato2003_trim(v: Vehicle) -> dict:
    from flapsym.derivation.schenato2003 import model
    from flapsym.derivation.schenato2003 import symbols as s

    p = schenato2003_parameters(v)
    subs = {sym: sp.Float(p[str(sym)], 30) for sym in model.PARAMS}
    subs.update({s.m: sp.Float(v.values["mass"], 30), s.g: sp.Float(v.values["gravity"], 30)})
    period = float(model.hover_period().xreplace(subs).evalf(30))
    B, Bp = model.input_map().xreplace(subs), model.input_map_pinv().xreplace(subs)
    return {
        "vehicle": v.name,
        "paper": v.paper,
        "file": f"vehicles/{v.file}",
        "inputs": {k: {"value": v.values[k], "unit": v.units[k], "source": v.sources[k]} for k in v.values},
        "parameters": {k: _num(x) for k, x in p.items()},
        "hover": {"period_s": _num(period), "frequency_hz": _num(1.0 / period),
                  "weight_N": _num(v.values["mass"] * v.values["gravity"]),
                  "wingbeat_frequency_hz": v.values["wingbeat_frequency"],
                  "note": "the symmetric wingbeat (rho = 1/2, kappa = gamma = 0) whose mean lift equals the weight"},
        "input_map": {
            "inputs": [str(x) for x in model.INPUTS],
            "outputs": ["w1", "w2", "w3", "w4", "w5"],
            "B": [[_num(B[i, j].evalf(30)) for j in range(6)] for i in range(5)],
            "B_pinv": [[_num(Bp[i, j].evalf(30)) for j in range(5)] for i in range(6)],
        },
    }


TRIMS = {"doman2009": doman2009_trim, "schenato2003": schenato2003_trim}


@emitter("vehicles")
def emit_vehicles(out: Path, ctx: Context) -> None:
    for key, vehicle in sorted(ctx.vehicles.items()):
        trim = TRIMS.get(vehicle.paper)
        if trim is None or vehicle.paper not in ctx.catalogues:
            continue
        write_text(out / "vehicles" / f"{key}.json", json.dumps(trim(vehicle), indent=2))
