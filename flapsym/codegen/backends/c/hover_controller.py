"""Each vehicle's hover controller as C: include/flapsym/<key>_hover.h and src/<key>_hover.c.

The controller is simulator/hover.py's, generated: at every sample it adds to each wing's integral over
its current wingbeat the piece since the last sample (the parabola through it and the two before); at a
wing's wingbeat start it takes the mean over that wingbeat (where the flapping's oscillation averages
out), carries it half a wingbeat on by the folded averaged dynamics, and sets that wing's inputs (and the shared ones) from the error state and the
integral of the position error through the gain M K, limited to the actuators' ranges (the integral held
then: anti-windup). The gain is designed when generated (derivation/hover_control.py, in mpmath from
exact Jacobians) and compiled in as constants; the caller owns the controller's memory (a struct).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import jinja2
import mpmath
import sympy as sp

from flapsym.derivation import hover_control

from .documentation import wrap
from .folded import fold_interface
from .interface import PaperInterface
from .printer import FlapsymCPrinter, real_literal

STATES = 13


@dataclass(frozen=True)
class HoverController(hover_control.VehicleDesign):
    """One vehicle's controller: its design, and the folded averaged dynamics it carries by."""
    averaged: PaperInterface  # the folded averaged_flight_dynamics: static flapsym_<key>_hover_averaged_flight_dynamics

    @property
    def prefix(self) -> str:
        return f"flapsym_{self.key}_hover"


def controllers(vehicles: dict, papers: list[PaperInterface]) -> list[HoverController]:
    """A controller for every vehicle file whose model hovers and declares its plant ("hover_plant")."""
    out = []
    for d in hover_control.designs(vehicles):
        unit = next(p for p in papers if p.paper == d.paper and p.unit == "flight")
        folded, _ = fold_interface(unit, d.plant.values, f"{d.key}_hover", "")  # its own names (MISRA C:2012 5.6-5.9)
        averaged = replace(folded, functions=tuple(f for f in folded.functions if f.name == "averaged_flight_dynamics"))
        out.append(HoverController(d.key, d.vehicle, d.flight, d.plant, d.design, averaged))
    return out


def _print(expr) -> str:
    return FlapsymCPrinter().doprint(expr)


def _literal(x) -> str:
    return real_literal(sp.Float(float(x)))


def _tag(key: str, text: str) -> str:
    """A 32-bit FNV-1a hash of the vehicle and its constants: a struct initialised by another vehicle's
    controller (or an older design) is refused."""
    h = 0x811C9DC5
    for b in (key + "\0" + text).encode():
        h = ((h ^ b) * 0x01000193) & 0xFFFFFFFF
    return f"0x{h:08X}u"


def _command_lines(ctl: HoverController) -> list[tuple[int, str]]:
    """(input, the C of u_hover[k] - (gain row k) . (e, z)) per input."""
    ez = [sp.Symbol(f"ez[{j}]") for j in range(15)]
    gain = hover_control.doubles(ctl.design.gain)
    lines = []
    for k, uh in enumerate(ctl.plant.u_hover):
        expr = sp.Float(float(sp.N(uh, 30))) if uh != 0 else sp.Integer(0)
        expr = expr - sum((sp.Float(g) * ez[j] for j, g in enumerate(gain[k]) if g != 0), sp.Integer(0))
        lines.append((k, _print(expr)))
    return lines


def _limit_lines(ctl: HoverController) -> list[dict]:
    out = []
    for lim in ctl.flight.limits:
        for bound, op in ((lim.lo, "<"), (lim.hi, ">")):
            if bound is None:
                continue
            if lim.per == "1":
                text = _literal(bound)
            elif lim.per == "hover":
                text = _literal(bound * float(sp.N(ctl.plant.u_hover[lim.input], 30)))
            else:
                text = f"{_literal(bound)}*cmd[{lim.per}]"
            out.append({"input": lim.input, "op": op, "bound": text})
    return out


def _wingbeat_lines(ctl: HoverController) -> list[str]:
    cmd = {q: sp.Symbol(f"cmd[{k}]") for k, q in enumerate(ctl.plant.inputs)}
    return [_print(sp.sympify(w).xreplace(cmd)) for w in ctl.plant.wingbeats]


def _relative_attitude(ctl: HoverController) -> list[str]:
    """The C of (w, v) of q_hover* q for q = (q_w, q_x, q_y, q_z) of unit norm."""
    from flapsym.derivation import flight

    qh = ctl.plant.q_hover
    conj = [qh[0], -qh[1], -qh[2], -qh[3]]
    q = sp.symbols("q_w q_x q_y q_z", real=True)
    rel = flight.quaternion_product(conj, q)
    return [_print(sp.expand(c)) for c in rel]


def _poles(ctl: HoverController) -> list[str]:
    """The closed-loop poles, rad/s, four significant digits (conjugate pairs once)."""
    return [mpmath.nstr(re, 4) + (f" +- {mpmath.nstr(im, 4)}i" if im > 0 else "")
            for re, im in hover_control.upper_poles(ctl.design)]


def context(ctl: HoverController) -> dict:
    f = ctl.flight
    wings = [list(w) for w in f.wings]
    commands = dict(_command_lines(ctl))
    wing_inputs = [list(w) for w in wings]
    constants_text = "\n".join(commands.values())
    names = [str(q) for q in ctl.plant.inputs]
    weights = [(k.removeprefix("hover_"), ctl.vehicle.values[k], ctl.vehicle.units[k], ctl.vehicle.sources[k])
               for k in ctl.vehicle.values if k.startswith("hover_")]
    return {
        "key": ctl.key, "KEY": ctl.key.upper(), "prefix": ctl.prefix, "vehicle": ctl.vehicle.name,
        "file": ctl.vehicle.file, "paper": ctl.paper, "inputs": len(names), "input_names": names,
        "wings": len(wings), "wing_inputs": wing_inputs, "shared": list(f.shared_inputs), "commands": commands, "limits": _limit_lines(ctl),
        "wingbeats": _wingbeat_lines(ctl), "relative": _relative_attitude(ctl),
        "tag": _tag(ctl.key, constants_text),
        "u_hover": [_literal(sp.N(u, 30)) for u in ctl.plant.u_hover],
        "poles": _poles(ctl), "rank": ctl.design.rank, "held": list(ctl.design.held),
        "weights": [(n, repr(v), u, s) for n, v, u, s in weights],
        "virtual": list(f.virtual_inputs), "allocation": f.allocation_text,
        "digits": hover_control.DIGITS,
    }


def render_controller(env: jinja2.Environment, ctl: HoverController) -> dict[str, str]:
    from . import source_parts

    parts = source_parts(ctl.averaged)
    ctx = context(ctl)
    banner = (f"Generated by flapsym from derivation/{ctl.paper}, derivation/hover_control.py and "
              f"vehicles/{ctl.vehicle.file} with codegen/backends/c and its templates; do not edit (run "
              "`flapsym regenerate`).")
    weights = [f"{n} = {v} {u}: {s}" for n, v, u, s in ctx["weights"]]
    intro = wrap([f"The hover controller of {ctl.vehicle.name} (vehicles/{ctl.vehicle.file}, the {ctl.paper} "
                  "model), generated: an LQR with integral action on position, designed on the averaged model "
                  "linearised at hover, commanding the virtual input w = (" + ", ".join(ctx["virtual"]) +
                  f") through u = u_hover + M w, M = {ctl.flight.allocation_text}."], 96)
    wings = " (each wing at its own starts)" if ctx["wings"] > 1 else ""
    use = wrap([f"Call {ctl.prefix}_init once; {ctl.prefix}_sample at every sample of the state the flight "
                "computer has (an IMU rate, several per wingbeat, not necessarily even, time never going "
                f"backwards); and {ctl.prefix}_update at each wingbeat start ({ctl.prefix}_next_start says "
                "when; the first update, after the first sample, starts every wing), which writes the new "
                f"wing inputs: those of each wing whose wingbeat ends then{wings}, and the shared ones.", "",
                "The state x (13): p (fixed frame, z_f up, m, relative to the hover point), v (m/s), the "
                "attitude quaternion q (body to fixed, Hamilton; any q != 0) and omega (body frame, rad/s). "
                f"Inputs u ({', '.join(ctx['input_names'])})."], 96)
    common = {**ctx, "banner": banner, "intro": intro, "use": use, "weights_doc": wrap(weights, 92),
              "functions": parts["functions"]}
    header = env.get_template("include/flapsym/hover.h.j2").render(**common, guard=f"FLAPSYM_{ctx['KEY']}_HOVER_H")
    source = env.get_template("src/hover.c.j2").render(**{**parts, **common}, linkage="static ")
    return {f"include/flapsym/{ctl.key}_hover.h": header, f"src/{ctl.key}_hover.c": source}
