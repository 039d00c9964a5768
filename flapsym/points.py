"""A declared function evaluated at many points: NumPy arrays in, the generated C (flapsym._native) run
over every point, NumPy arrays out. No SymPy: the declaration comes from generated/python/<paper>.json.

Inputs broadcast against each other like NumPy operands: a record or vector input has its fields along
the last axis (in the C struct's order), a scalar input is an array of any shape. The C checks every
point against the declared domains (and computes nothing for a point it refuses); when it refuses any,
the same declaration applied by `flapsym.derivation.validation` names the first bad field, its value,
the point and the allowed range in a ValueError, and no output is returned for any point.
"""
from __future__ import annotations

import functools
import inspect
import json
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flapsym import output_buffers
from flapsym.codegen import locations
from flapsym.derivation import validation

THREADS = os.cpu_count() or 1  # threads a large batch is split over
MIN_POINTS_PER_THREAD = 4096  # below this a thread costs more than it saves

STATUS = {-1: "a pointer argument is NULL", -2: "an input is NaN or infinite",
          -3: "an input is outside its documented domain", -4: "the requested matrix is singular at this point",
          -5: "a result is not finite (overflow)"}


def generated_tree() -> Path:
    """The checkout's generated/, or the copy of its declarations installed with the package."""
    return locations.generated_data()


@functools.lru_cache(maxsize=None)
def _native():
    try:
        from flapsym import _native
    except ImportError as exc:
        raise ImportError("flapsym's compiled module flapsym._native is missing: install flapsym with pip "
                          "(in a checkout: `make setup`)") from exc
    root = locations.checkout()
    if root is not None:  # in a checkout generated/ may have moved on since the module was compiled
        from flapsym import native_sources

        built = _native.ffi.string(_native.lib.flapsym_native_digest()).decode()
        if built != native_sources.digest(root / "generated"):
            raise ImportError("flapsym._native was compiled from an older generated/c than the checkout's: "
                              "rebuild it with `make setup` (pip install -e .)")
    return _native


@functools.lru_cache(maxsize=None)
def _executor() -> ThreadPoolExecutor:
    return ThreadPoolExecutor(THREADS, thread_name_prefix="flapsym-points")


@functools.lru_cache(maxsize=None)
def declaration(paper: str) -> dict:
    path = generated_tree() / "python" / f"{paper}.json"
    return json.loads(path.read_text())


@dataclass(frozen=True)
class Function:
    """One declared function of one paper, callable on arrays."""
    paper: str
    entry: dict

    @property
    def name(self) -> str:
        return self.entry["name"]

    @property
    def input_names(self) -> list[str]:
        return [i["name"] for i in self.entry["inputs"]]

    def __call__(self, **values) -> dict[str, np.ndarray]:
        """Every output by name, each of shape (points' broadcast shape) + (its own shape)."""
        table = self.entry["inputs"]
        arrays = {i["name"]: _float_array(i, values[i["name"]]) for i in table}
        shape = np.broadcast_shapes(*(a.shape if i["kind"] == "scalar" else a.shape[:-1]
                                      for i, a in zip(table, arrays.values())))
        n = math.prod(shape)
        outputs = {o["name"]: output_buffers.empty((n, *o["shape"])) for o in self.entry["outputs"]}
        if n:
            status = self._run(n, shape, arrays, outputs)
            if status.any():
                # the C checks the declared domains point by point; the same declaration, applied by
                # validation.check, names the first bad field in the C's order (raises), else the C
                # refused a result (an overflow, a singular matrix)
                validation.check(f"{self.paper}.{self.name}", table, arrays)
                at = int(np.flatnonzero(status)[0])
                code = int(status[at])
                raise ValueError(f"{self.paper}.{self.name}: the C library refused point "
                                 f"{np.unravel_index(at, shape) if shape else ()}: {STATUS.get(code, code)} "
                                 f"(status {code})")
        return {k: v.reshape(shape + v.shape[1:]) for k, v in outputs.items()}

    def _run(self, n: int, shape: tuple[int, ...], arrays: dict, outputs: dict) -> np.ndarray:
        """The C function at every point; its status per point (0 where it wrote the outputs). Large
        batches are split over THREADS threads (cffi releases the GIL; every point is independent, so the
        results do not depend on the split)."""
        native = _native()
        ffi = native.ffi
        columns, strides = [], []
        for inp in self.entry["inputs"]:
            column, stride = _points(arrays[inp["name"]], shape, inp)
            columns.append(ffi.from_buffer("double[]", column))
            strides.append(stride)
        sizes = [math.prod(o["shape"]) for o in self.entry["outputs"]]
        out = [ffi.from_buffer("double[]", o) for o in outputs.values()]
        status = output_buffers.empty((n,), np.intc)  # every point's status is written
        codes = ffi.from_buffer("int[]", status)
        loop = getattr(native.lib, f"{self.entry['c_function']}_points")

        def chunk(start: int, stop: int) -> None:
            loop(stop - start, [c + start * k for c, k in zip(columns, strides)], strides,
                 [o + start * k for o, k in zip(out, sizes)], codes + start)

        parts = min(THREADS, max(1, n // MIN_POINTS_PER_THREAD))
        if parts == 1:
            chunk(0, n)
        else:
            bounds = [n * k // parts for k in range(parts + 1)]
            list(_executor().map(chunk, bounds[:-1], bounds[1:]))
        return status


def _float_array(inp: dict, value) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{inp['name']} must hold real numbers, got {value!r}") from None
    if inp["kind"] != "scalar" and (arr.ndim == 0 or arr.shape[-1] != inp["size"]):
        fields = ", ".join(inp["names"])
        raise ValueError(f"{inp['name']} must hold {inp['size']} values ({fields}) along its last axis, "
                         f"got shape {arr.shape}")
    return arr


def _points(arr: np.ndarray, shape: tuple[int, ...], inp: dict) -> tuple[np.ndarray, int]:
    """The input as contiguous rows of its size in doubles, and the stride between points in doubles: 0
    when one row serves every point (nothing is copied per point)."""
    scalar = inp["kind"] == "scalar"
    size = 1 if scalar else inp["size"]
    if math.prod(arr.shape if scalar else arr.shape[:-1]) == 1:
        return np.ascontiguousarray(arr.reshape(size)), 0
    return np.ascontiguousarray(np.broadcast_to(arr, shape if scalar else (*shape, size))).reshape(-1), size


class Paper:
    """The declared functions of one paper; `wrap` makes a documented Python function of each."""

    def __init__(self, paper: str):
        self.paper = paper

    @functools.cached_property
    def functions(self) -> dict[str, Function]:
        return {f["name"]: Function(self.paper, f) for f in declaration(self.paper)["functions"]}

    def wrap(self, python: callable) -> callable:
        """The declared function named like `python`, called with its arguments; `python` gives the
        signature (its parameters must be the declared inputs, in order), the docstring's first lines and
        how its outputs are returned (`python(**outputs)` after the call)."""
        name = python.__name__
        signature = inspect.signature(python)
        params = list(signature.parameters)

        @functools.wraps(python)
        def call(*args, **kwargs):
            bound = signature.bind(*args, **kwargs)
            function = self.functions[name]
            if params != function.input_names:
                raise TypeError(f"{self.paper}.{name}: declared inputs {function.input_names}, "
                                f"the Python function takes {params}")
            values = {k: _from_vehicle(self.paper, k, v) for k, v in bound.arguments.items()}
            return _shaped(function, function(**values))

        call.__doc__ = (python.__doc__ or "").rstrip() + "\n\n" + self._documentation(name)
        return call

    def _documentation(self, name: str) -> str:
        try:
            entry = next(f for f in declaration(self.paper)["functions"] if f["name"] == name)
        except (OSError, StopIteration):
            return ""
        return documentation(entry)


def _from_vehicle(paper: str, name: str, value):
    from flapsym.vehicle import Vehicle

    if isinstance(value, Vehicle):
        if value.paper != paper:
            raise ValueError(f"{paper}: vehicle {value.name!r} is a {value.paper} vehicle")
        return value.record(name)
    return value


def _shaped(function: Function, outputs: dict[str, np.ndarray]):
    """One output as an array; several as a tuple in declared order."""
    values = [outputs[o["name"]] for o in function.entry["outputs"]]
    values = [v[()] if v.ndim == 0 else v for v in values]
    return values[0] if len(values) == 1 else tuple(values)


def documentation(entry: dict) -> str:
    """The Parameters and Returns sections of a declared function, from its declaration."""
    lines = [f"Equations: {entry['equations']}.", "", "Parameters", "----------"]
    for inp in entry["inputs"]:
        checked = {f["name"]: f for f in inp["fields"]}
        if inp["kind"] == "scalar":
            f = checked.get(inp["name"])
            lines.append(f"{inp['name']} : array_like, [{inp['units'][0]}]")
            lines.append(f"    {inp['summary']}; {_domain(f)}.")
        else:
            what = "record" if inp["kind"] == "record" else "vector"
            lines.append(f"{inp['name']} : array_like (..., {inp['size']}){', or a Vehicle' if inp['record'] else ''}")
            lines.append(f"    {inp['summary']} ({what}; fields along the last axis):")
            lines.append("")
            for field, unit in zip(inp["names"], inp["units"]):
                lines.append(f"    - ``{field}`` [{unit}]: {_domain(checked.get(field))}")
            lines.append("")
    lines += ["", "Returns", "-------"]
    for out in entry["outputs"]:
        shape = ", ".join(["..."] + [str(k) for k in out["shape"]])
        lines.append(f"{out['name']} : ndarray ({shape}), [{out['unit']}]" if out["kind"] == "scalar"
                     else f"{out['name']} : ndarray ({shape})")
        lines.append(f"    {out['summary']}.")
        if out["kind"] != "scalar":
            rows = ", ".join(f"{n} [{u}]" for n, u in out["rows"])
            lines.append(f"    Rows: {rows}." + (f" Columns: {', '.join(n for n, _ in out['cols'])}."
                                                  if out["cols"] else ""))
    lines += ["", "Raises", "------", "ValueError",
              "    an input is not finite or outside its domain at some point (nothing is computed), or the "
              "C library refuses a point."]
    return "\n".join(lines)


def _domain(field: dict | None) -> str:
    if field is None:
        return "not read"
    allowed = "finite" if field["text"] == "finite" else f"``{field['text']}``, finite"
    why = field["why"].replace("|", "\\|").replace("*", "\\*")  # reStructuredText markup in the prose
    return allowed + (f" ({why})" if why else "")
