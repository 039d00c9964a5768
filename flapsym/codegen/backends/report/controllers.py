"""The report's section on the generated hover controllers: per vehicle, what the controller is (its
weights with their reasons, its gain's structure, its closed-loop poles, its limits) and how it is
flown in the loop. Everything printed is the design's (mpmath at regenerate time: the same on every
machine); nothing measured by a flight is, its bounds are."""
from __future__ import annotations

from pathlib import Path

import sympy as sp

from flapsym.derivation import hover_control

from .text import escape, label, number, typewriter

# the tests' bounds (tests/simulator/test_software_in_loop.py, test_hover_on_processor.py)
SOFTWARE_BOUND = "1\\,\\%"
PROCESSOR_BOUND = "1\\,\\%"
FLOAT_BUILD_BOUND = "$10^{-4}$"  # test_hover_on_processor.py's FLOAT_BUILD_BOUND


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


def in_loop_figures(flights: dict, out_dir: Path) -> dict:
    """vehicle key -> the ReportFigure of its hover flown with its controller in double and in float
    (the hover_in_loop backend's flights), drawn below out_dir/figures."""
    from flapsym.runtime.figure_style import new_figure, save_pdf, style
    from flapsym.simulator.plots import SIZES, hover_transient

    from .figures import ReportFigure

    found = {}
    with style():
        for key, f in sorted(flights.items()):
            fig = new_figure(*SIZES["hover-transient"], layout=None)
            hover_transient(fig, list(f.traces))
            path = f"figures/{key}-controller-hover.pdf"
            save_pdf(fig, out_dir / path)
            caption = (r"\texttt{%s}: the hover of the flight section (%d nominal wingbeats) flown with the generated "
                       r"controller, fed samples at %s\,Hz, built for the host in double (solid) and in float "
                       r"(dashed): the Cortex-M4 build's arithmetic (ISO C99, float, no fused multiply-add), "
                       r"which the M4 in QEMU repeats %s (tested). Each block's error norm, the largest over "
                       r"each nominal wingbeat." % (typewriter(key), f.wingbeats, number(f.sample_rate), _repeats(f)))
            found[key] = ReportFigure(path, caption, r"0.9\linewidth")
    return found


def _repeats(flight) -> str:
    if not flight.libm:
        return r"bit for bit (the controller calls no C library function but \texttt{sqrtf} and \texttt{fabsf})"
    calls = " and ".join(r"\texttt{%sf}" % name for name in flight.libm)
    return (r"within %s of each block's largest error (its estimator calls %s: the host's C library's here, "
            r"newlib's on the M4)" % (FLOAT_BUILD_BOUND, calls))


def controller_view(ctl: hover_control.VehicleDesign, figure=None) -> dict:
    """One vehicle's controller for the template (figure: its ReportFigure of in_loop_figures, if any)."""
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
        "software_bound": SOFTWARE_BOUND, "processor_bound": PROCESSOR_BOUND, "figure": figure,
    }
