"""Hover trim tables of each vehicle file, from the derived closed forms (generated/vehicles/*.json): the
file's values and lumped parameters, then each model's own table (its `trim` part); the numbers rounded here."""
from __future__ import annotations

import json
from pathlib import Path

from flapsym.codegen.pipeline import Context, emitter, write_text
from flapsym.runtime.models import model
from flapsym.runtime.vehicle_files import VehicleFile


def _num(x: float) -> float:
    """Round to 12 significant digits: the JSON stays stable against last-bit differences of libm."""
    return float(f"{float(x):.12g}")


def table(v: VehicleFile) -> dict:
    """A vehicle file's table: the file's values with their units and sources, its model's lumped
    parameters, then the model's own trim (its `trim` part)."""
    described = model(v.paper)
    p = described.load("parameters")(v)
    return {"vehicle": v.name, "paper": v.paper, "file": f"vehicles/{v.file}",
            "inputs": {k: {"value": v.values[k], "unit": v.units[k], "source": v.sources[k]} for k in v.values},
            "parameters": {k: _num(x) for k, x in p.items()},
            **described.load("trim")(v, p, _num)}


@emitter("vehicles")
def emit_vehicles(out: Path, ctx: Context) -> Path:
    for key, vehicle in sorted(ctx.vehicles.items()):
        if vehicle.paper not in ctx.catalogues or not model(vehicle.paper).has("trim"):
            continue
        write_text(out / "vehicles" / f"{key}.json", json.dumps(table(vehicle), indent=2))
    return out / "vehicles"
