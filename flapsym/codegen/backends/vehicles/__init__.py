"""Hover trim tables of each vehicle file, from the derived closed forms (generated/vehicles/*.json): each
model's own table (its `trim` part), the numbers rounded here."""
from __future__ import annotations

import json
from pathlib import Path

from flapsym.codegen.pipeline import Context, emitter, write_text
from flapsym.runtime.models import model


def _num(x: float) -> float:
    """Round to 12 significant digits: the JSON stays stable against last-bit differences of libm."""
    return float(f"{float(x):.12g}")


@emitter("vehicles")
def emit_vehicles(out: Path, ctx: Context) -> Path:
    for key, vehicle in sorted(ctx.vehicles.items()):
        if vehicle.paper not in ctx.catalogues or not model(vehicle.paper).has("trim"):
            continue
        trim = model(vehicle.paper).load("trim")(vehicle, _num)
        write_text(out / "vehicles" / f"{key}.json", json.dumps(trim, indent=2))
    return out / "vehicles"
