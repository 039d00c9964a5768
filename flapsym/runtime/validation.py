"""Numeric checks of a declared function's inputs, without SymPy: the domains of `exports.domain_table`
applied to NumPy arrays. They refuse exactly what the generated C refuses (a non-finite value, or one
outside its domain, of any quantity the function reads) and name the first bad field, its value and
its allowed range in a ValueError. Inputs are taken in order, finiteness before domains, as in the C."""
from __future__ import annotations

import numpy as np


def _columns(table: list[dict], values: dict) -> tuple[dict[str, np.ndarray], tuple[int, ...]]:
    """Each input as a float array, checked for its length; and the points' broadcast shape."""
    arrays, shapes = {}, []
    for inp in table:
        if inp["name"] not in values:
            raise ValueError(f"missing input {inp['name']!r}")
        arr = _floats(inp, values[inp["name"]])
        if inp["kind"] == "scalar":
            shapes.append(arr.shape)
        else:
            if arr.ndim == 0 or arr.shape[-1] != inp["size"]:
                raise ValueError(f"{inp['name']} must hold {inp['size']} values along its last axis, "
                                 f"got shape {arr.shape}")
            shapes.append(arr.shape[:-1])
        arrays[inp["name"]] = arr
    return arrays, np.broadcast_shapes(*shapes) if shapes else ()


def _floats(inp: dict, value) -> np.ndarray:
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        pass
    flat = value if inp["kind"] == "scalar" else list(value)
    for name, v in ([(inp["name"], flat)] if inp["kind"] == "scalar" else zip(inp["names"], flat)):
        try:
            float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a real number, got {v!r}") from None
    raise ValueError(f"{inp['name']} must hold real numbers, got {value!r}")


def _value(arrays: dict, kinds: dict, name: str, index: int) -> np.ndarray:
    arr = arrays[name]
    return arr if kinds[name] == "scalar" else arr[..., index]


def _bound(bound, arrays: dict, kinds: dict):
    const, terms = bound
    total = const
    for (name, index), coeff in terms:
        total = total + coeff * _value(arrays, kinds, name, index)
    return total


def refused(table: list[dict], values: dict) -> tuple[np.ndarray, list[tuple[dict, dict, np.ndarray, str]]]:
    """(mask of refused points, the failures in checking order as (input, field, mask, reason))."""
    arrays, shape = _columns(table, values)
    kinds = {inp["name"]: inp["kind"] for inp in table}
    bad = np.zeros(shape, dtype=bool)
    failures = []
    for inp in table:
        columns = [(f, _value(arrays, kinds, inp["name"], f["index"])) for f in inp["fields"]]
        for f, x in columns:
            nonfinite = np.broadcast_to(~np.isfinite(x), shape)
            if nonfinite.any():
                failures.append((inp, f, nonfinite, "is not finite"))
            bad |= nonfinite
        for f, x in columns:
            outside = np.zeros(shape, dtype=bool)
            with np.errstate(invalid="ignore"):
                if f["lo"] is not None:
                    lo = _bound(f["lo"], arrays, kinds)
                    outside |= ~((x >= lo) if f["lo_closed"] else (x > lo))
                if f["hi"] is not None:
                    hi = _bound(f["hi"], arrays, kinds)
                    outside |= ~((x <= hi) if f["hi_closed"] else (x < hi))
            outside &= np.isfinite(x)
            if outside.any():
                failures.append((inp, f, outside, "is outside its domain"))
            bad |= outside
    return bad, failures


def check(function: str, table: list[dict], values: dict) -> None:
    """Raise a ValueError naming the first bad field (in the C's checking order), its value, where it
    is among the points, and its allowed range, when any point is refused."""
    _, failures = refused(table, values)
    if not failures:
        return
    inp, f, mask, reason = failures[0]
    arrays, shape = _columns(table, values)
    column = np.broadcast_to(_value(arrays, {i["name"]: i["kind"] for i in table}, inp["name"], f["index"]), shape)
    at = tuple(int(i) for i in np.argwhere(mask)[0])
    place = f" at point {at}" if at else ""
    name = f["name"] if inp["kind"] == "scalar" else f"{inp['name']}.{f['name']}"
    why = f" ({f['why']})" if f["why"] else ""
    allowed = "any finite value" if f["text"] == "finite" else f"{f['text']}{why}, finite"
    raise ValueError(f"{function}: {name} = {float(column[at])!r}{place} {reason}; allowed: {allowed} "
                     f"[{f['unit']}]")
