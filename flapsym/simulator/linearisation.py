"""The hover linearisation as a control researcher takes it away: the averaged model's continuous A and B
at hover (the generated hover_linearisation) beside the flapping vehicle's discrete ones, the map from
one wingbeat start to the next with the wing inputs held over the wingbeat.

The discrete map is wingbeat_map.py's with the loop opened (a zero gain: every start sets the trim
inputs again), so its Jacobian comes from the same CVODES forward sensitivities: Phi = d e_{k+1} / d e_k
and Gamma = d e_{k+1} / d u_k, e the error state at a wingbeat start and u_k the inputs held from that
start to the next. The next start moves with an input that sets the wingbeat's length (doman2009's
frequencies): Gamma includes that, as a sampled-data design on wingbeat starts needs it. With several
wing clocks the map starts with all of them at their wingbeat starts (in phase, as at hover), and the
inputs are held until each clock has started once more.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .craft import Craft, craft as make_craft
from .floquet import Gain, orders, time_order
from .hover import STATE_NAMES, design
from .wingbeat_map import WingbeatMap


@dataclass(frozen=True)
class Linearisation:
    """de/dt = A e + B du (averaged, continuous) and e_{k+1} = e* + Phi (e_k - e_0) + Gamma (u_k - u_0)
    (flapping, one wingbeat), e = (p, v, theta, omega^b): m, m/s, rad, rad/s."""
    state: tuple[str, ...]
    inputs: tuple[str, ...]
    A: np.ndarray  # 12 x 12, 1/s (row unit over column unit)
    B: np.ndarray  # 12 x n_u
    Phi: np.ndarray  # 12 x 12, dimensionless (row unit over column unit)
    Gamma: np.ndarray  # 12 x n_u, the row's unit over the input's, per wingbeat
    period: float  # the time the map spans, s: a wingbeat (with several clocks, the longest of theirs)
    e_next: np.ndarray  # e_{k+1} at (e_0, u_0): where one wingbeat from the base point leads

    def to_json(self) -> dict:
        return {"state": list(self.state), "inputs": list(self.inputs), "period_s": self.period,
                **{k: np.asarray(getattr(self, k)).tolist() for k in ("A", "B", "Phi", "Gamma", "e_next")}}


def averaged(craft: Craft) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the averaged model at the hover the generated hover_linearisation computes from p, body."""
    A, B = craft.function("hover_linearisation")(craft.p, craft.body)
    return np.array(A), np.array(B)


def open_loop_map(craft: Craft, u0=None) -> WingbeatMap:
    """The wingbeat map with a zero gain: the inputs at each start are the trim's (design's M keeps the
    map's input scales); the wing clocks' starts taken in their time order at the inputs u0 (the trim if
    None), so that the map ends at the last of them."""
    M = np.asarray(design(craft).M, float)
    u = np.asarray(craft.u_hover if u0 is None else u0, float)
    order = time_order(craft.wingbeat(u)) if len(craft.wings) > 1 else orders(craft)[0]
    return WingbeatMap(craft, Gain(np.zeros((M.shape[1], 15)), M), order)


def base_point(m: WingbeatMap, e0=None, u0=None) -> np.ndarray:
    """The map's state at a wingbeat start: the error state e0 (hover if None), the inputs u0 (the trim if
    None), no integral, every clock starting now with an empty window."""
    xi = np.zeros(m.layout.size)
    blocks = m.layout.blocks()
    if e0 is not None:
        xi[blocks["e"]] = np.asarray(e0, float)
    xi[blocks["u"]] = np.asarray(m.craft.u_hover if u0 is None else u0, float)
    return xi


def linearise(vehicle, functions=None, e0=None, u0=None) -> Linearisation:
    """The averaged (A, B) at hover and the wingbeat map's (Phi, Gamma) at (e0, u0) (hover and the trim
    if None), by sensitivities. `vehicle`: a flapsym.Vehicle, a vehicle file as read, or a Craft; the
    generated functions of the directory `functions` (generated/casadi if None) fly it."""
    craft = vehicle if isinstance(vehicle, Craft) else make_craft(vehicle.paper, getattr(vehicle, "file", vehicle),
                                                                   functions)
    m = open_loop_map(craft, u0)
    xi = base_point(m, e0, u0)
    J = m.jacobian(xi)
    blocks = m.layout.blocks()
    e, u = blocks["e"], blocks["u"]
    A, B = averaged(craft)
    span = float(craft.wingbeat(xi[u])[m.order[-1]])  # every clock starts at 0: the map ends at the last's
    return Linearisation(tuple(STATE_NAMES), input_names(craft), A, B, J[e, e], J[e, u], span, m(xi)[e])


def input_names(craft: Craft) -> tuple[str, ...]:
    """The flight inputs' names, from the declaration generated beside the craft's functions."""
    return tuple(next(i for i in craft.declaration["inputs"] if i["name"] == "u")["names"])
