"""The report's section on the generated hover controllers: per vehicle, what the controller is (its
weights with their reasons, its gain's structure, its closed-loop poles, its limits) and how it is
flown in the loop. Everything printed is the design's (mpmath at regenerate time: the same on every
machine); nothing measured by a flight is, its bounds are."""
from __future__ import annotations

import sympy as sp

from flapsym.derivation import hover_control

from .text import escape, label, number, typewriter

# the tests' bounds (tests/simulator/test_software_in_loop.py, test_hover_on_processor.py)
SOFTWARE_BOUND = "1\\,\\%"
PROCESSOR_BOUND = "1\\,\\%"


def _pole(re, im) -> str:
    return "$%s$" % number(float(re)) if im == 0 else "$%s \\pm %s\\,i$" % (number(float(re)), number(float(im)))


def _limit(lim, names) -> str:
    """One actuator range in LaTeX: `lo <= u <= hi`, a bound a multiple of the hover value or of another input."""
    scale = "" if lim.per == "1" else "\\,%s^{\\mathrm{hover}}" % names[lim.input] if lim.per == "hover" \
        else "\\,%s" % names[lim.per]
    parts = ([f"{number(lim.lo)}{scale} \\le"] if lim.lo is not None else []) + [names[lim.input]]
    parts += [f"\\le {number(lim.hi)}{scale}"] if lim.hi is not None else []
    return "$" + " ".join(parts) + "$"


def _tt(text: str) -> str:
    """typewriter() breakable after each underscore and slash (long file and function names)."""
    return typewriter(text).replace(r"{\char95}", r"{\char95}\allowbreak{}").replace("/", r"/\allowbreak{}")


def controller_view(ctl: hover_control.VehicleDesign) -> dict:
    """One vehicle's controller for the template."""
    names = [sp.latex(q) for q in ctl.plant.inputs]
    weights = [{"name": _tt(k.removeprefix("hover_")), "value": "$%s$" % number(ctl.vehicle.values[k]),
                "unit": escape(ctl.vehicle.units[k]),
                "reason": escape(ctl.vehicle.sources[k])} for k in ctl.vehicle.values if k.startswith("hover_")]
    K = hover_control.doubles(ctl.design.K)
    return {
        "key": label("controller", ctl.key), "id": typewriter(ctl.key), "vehicle": escape(ctl.vehicle.name),
        "file": _tt(f"vehicles/{ctl.vehicle.file}"), "paper": _tt(ctl.paper),
        "header": _tt(f"include/flapsym/{ctl.key}_hover.h"), "prefix": _tt(f"flapsym_{ctl.key}_hover"),
        "virtual": ", ".join(f"${n}$" for n in ctl.flight.virtual_inputs), "allocation": ctl.flight.allocation_tex,
        "weights": weights, "poles": ", ".join(_pole(re, im) for re, im in hover_control.upper_poles(ctl.design)), "rank": ctl.design.rank,
        "nonzero": sum(1 for row in K for v in row if v != 0), "entries": len(K) * len(K[0]),
        "rows": len(K), "limits": "; ".join(_limit(lim, names) for lim in ctl.flight.limits) or "none",
        "wings": len(ctl.flight.wings), "digits": hover_control.DIGITS,
        "software_bound": SOFTWARE_BOUND, "processor_bound": PROCESSOR_BOUND,
    }
