"""Where each function is measured, and its exact value there: each vehicle's point (its file's values,
the wing inputs at the hover trim, a phase inside the first half-stroke, a state near hover) and the
declared SymPy expressions evaluated in mpmath at DIGITS digits, against which the float build's outputs
are compared."""
from __future__ import annotations

import math
from dataclasses import dataclass

import mpmath
import numpy as np
import sympy as sp

from flapsym.derivation import papers
from flapsym.runtime import vehicle_files
from flapsym.runtime.models import model
from flapsym.simulator.flights import quaternion_product
from flapsym.simulator.processor_in_loop import bits_float, float_bits

DIGITS = 30  # the reference's working precision
PHASE = 0.3  # t as a fraction of the wingbeat: inside the first half-stroke, no stroke reversal near
# The state near hover: position (m), velocity (m/s) and body rates (rad/s) off their hover values of 0, the
# attitude the hover quaternion turned by TILT rad about AXIS (body frame): every term of the dynamics at work.
POSITION, VELOCITY, RATES = (0.01, -0.02, 0.005), (0.1, -0.2, 0.05), (0.5, -1.0, 2.0)
TILT, AXIS = 0.1, (1.0, 2.0, 3.0)


def as_float(x) -> float:
    """x as the float32 the firmware receives, as a double."""
    return bits_float(float_bits([float(x)]))[0]


def mp(x) -> mpmath.mpf:
    return mpmath.mpf(str(sp.N(x, DIGITS + 10))) if isinstance(x, sp.Basic) else mpmath.mpf(float(x))


def near_hover(hover_quaternion) -> dict[str, float]:
    norm = math.sqrt(sum(a * a for a in AXIS))
    turn = (math.cos(TILT / 2), *(math.sin(TILT / 2) * a / norm for a in AXIS))
    q = quaternion_product(np.asarray(hover_quaternion, float), np.asarray(turn)).tolist()
    names = ("p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z")
    return dict(zip(names, (*POSITION, *VELOCITY, *q, *RATES)))


@dataclass
class Point:
    """Each declared quantity's value at the vehicle, by name, and the vehicle's exact values by symbol."""
    values: dict[str, float]
    exact: dict  # symbol -> SymPy number: what a folded function has compiled in
    period: float
    state: tuple[str, ...]  # the flight state's names, in order


def evaluate(export, values: dict) -> tuple[list, list[str]]:
    """The declared outputs of `export` (flattened in the C order) at values {symbol: mpf}, and the unit of
    each entry."""
    exprs, units = [], []
    for o in export.outputs:
        m = o.values()
        cols = o.cols or (None,)
        for i, row in enumerate(o.rows):
            for j, col in enumerate(cols):
                exprs.append(m[i, j])
                units.append(row.unit if col is None else f"{row.unit}/{col.unit}")
    symbols = sorted(set().union(*[sp.sympify(e).free_symbols for e in exprs]), key=str)
    missing = [str(s) for s in symbols if s not in values]
    if missing:
        raise KeyError(f"{export.name}: no value for {', '.join(missing)}")
    f = sp.lambdify(symbols, exprs, modules="mpmath")
    return [mpmath.mpf(v) for v in f(*[values[s] for s in symbols])], units


def vehicle_point(key: str, vehicle, declared) -> Point:
    flight = model(vehicle.paper).flight
    exact = model(vehicle.paper).load("folded_values")(vehicle, lambda x: sp.Rational(float(x)))
    values = {str(s): float(sp.N(v, 20)) for s, v in exact.items()}
    values.update(vehicle_files.geometry(vehicle))
    body = papers.exports(vehicle.paper).function("flight_dynamics").input("body")
    values.update(dict(zip((q.name for q in body.quantities), vehicle_files.body(vehicle))))
    trim = declared.function("hover_trim")
    outputs, _ = evaluate(trim, {s: mp(exact[s]) if s in exact else mp(values[s.name])
                                 for i in trim.inputs for s in i.symbols})
    wing = [q.name for q in declared.function("average_wrench").input("u").quantities]
    flat, u = iter(outputs), None
    for o in trim.outputs:
        got = [float(next(flat)) for _ in range(o.size)]
        if [c.name for c in o.rows] == wing:  # the trim input, an entry per wing input
            u = got
        elif o.kind == "scalar":  # a hover frequency, where no other value has the name
            values.setdefault(o.name, got[0])
    if u is None:
        raise ValueError(f"{key}: hover_trim gives no output named after the wing inputs {wing}")
    values.update(dict(zip(wing, u)))
    p = [values[q.name] for q in declared.function("average_wrench").input("p").quantities]
    period = flight.wingbeats(np.array(p), np.array(u))[0]
    values["t"] = PHASE * period
    state = near_hover(flight.hover_quaternion)
    values.update(state)
    return Point(values, exact, period, tuple(state))


def value_of(point: Point, name: str) -> float:
    """A quantity's value: its own, or a one-wing input's (omega for omega_L), or 0 (a wingbeat origin, a
    bob-weight the trim does not set)."""
    for candidate in (name, f"{name}_L", f"{name}_l"):
        if candidate in point.values:
            return point.values[candidate]
    return 0.0


def relative_error(measured, exact, units) -> float:
    """Per unit, the largest |measured - exact| over the largest |exact|; the worst unit's."""
    worst = 0.0
    for unit in set(units):
        idx = [k for k, u in enumerate(units) if u == unit]
        scale = max(abs(exact[k]) for k in idx)
        diff = max(abs(mpmath.mpf(measured[k]) - exact[k]) for k in idx)
        if scale == 0:
            if diff != 0:
                raise ArithmeticError(f"outputs of unit {unit} are exactly 0, measured {diff}")
            continue
        worst = max(worst, float(diff / scale))
    return worst
