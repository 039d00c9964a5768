"""A declared function evaluated at many points: NumPy arrays in, the generated C (flapsym._native) run
over every point, NumPy arrays out. No SymPy: the declaration comes from generated/python/<paper>.json.

Inputs broadcast against each other like NumPy operands: a record or vector input has its fields along
the last axis (in the C struct's order), a scalar input is an array of any shape. The C checks every
point against the declared domains (and computes nothing for a point it refuses); when it refuses any,
the same declaration applied by `flapsym.runtime.validation` names the first bad field, its value,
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

from flapsym.runtime import output_buffers
from flapsym.runtime import locations
from flapsym.runtime import validation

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
        from flapsym.runtime import native_sources

        built = _native.ffi.string(_native.lib.flapsym_native_digest()).decode()
        if built != native_sources.digest(root / "generated"):
            raise ImportError("flapsym._native was compiled from an older generated/c than the checkout's: "
                              "rebuild it with `make setup` (pip install -e .)")
    return _native


@functools.lru_cache(maxsize=None)
def _compiled(tree: Path):
    """The compiled module of another tree (a model of its own, regenerated into its own directory)."""
    from flapsym.runtime import native_sources

    return native_sources.compiled(tree, locations.cache_root())


def _module(tree: Path | None):
    return _native() if tree is None else _compiled(tree)


@functools.lru_cache(maxsize=None)
def _executor() -> ThreadPoolExecutor:
    return ThreadPoolExecutor(THREADS, thread_name_prefix="flapsym-points")


@functools.lru_cache(maxsize=None)
def declaration(paper: str, tree: Path | None = None) -> dict:
    """The model's declaration as generated/python/<model>.json gives it (of the tree `tree` if given)."""
    path = (generated_tree() if tree is None else tree) / "python" / f"{paper}.json"
    return json.loads(path.read_text())


@dataclass(frozen=True)
class Function:
    """One declared function of one paper, callable on arrays."""
    paper: str
    entry: dict
    tree: Path | None = None  # the generated tree it comes from; None: flapsym's own (flapsym._native)

    @property
    def name(self) -> str:
        return self.entry["name"]

    @property
    def input_names(self) -> list[str]:
        return [i["name"] for i in self.entry["inputs"]]

    @functools.cached_property
    def _plan(self) -> tuple:
        """What every call reads of the declaration, worked out once: (inputs, each input's row size or
        None for a scalar, each output's name and row shape, each output's doubles a point, the C loop)."""
        inputs = self.entry["inputs"]
        rows = [None if i["kind"] == "scalar" else i["size"] for i in inputs]
        outputs = [(o["name"], tuple(o["shape"])) for o in self.entry["outputs"]]
        sizes = [math.prod(shape) for _, shape in outputs]
        return inputs, rows, outputs, sizes, f"{self.entry['c_function']}_points"

    def __call__(self, *values) -> list[np.ndarray]:
        """Every output in declared order, each of shape (points' broadcast shape) + (its own shape), from
        the inputs in declared order."""
        inputs, rows, outputs, _, _ = self._plan
        arrays = [_float_array(i, v) for i, v in zip(inputs, values)]
        shapes = {a.shape if k is None else a.shape[:-1] for k, a in zip(rows, arrays)}
        shape = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(*shapes)  # one shape: the usual call
        if shape == ():
            return self._one(arrays)
        n = math.prod(shape)
        result = [output_buffers.empty((n, *row)) for _, row in outputs]
        if n and self._run(n, shape, arrays, result):
            self._refused(arrays, shape)
        return [v.reshape(shape + v.shape[1:]) for v in result]

    def _one(self, arrays: list) -> list[np.ndarray]:
        """One point, the call an optimiser or a loop makes: the C loop straight on the arrays, none of a
        batch's buffers, offsets or threads (a fifth of the batch path's time)."""
        _, _, outputs, _, loop_name = self._plan
        native = _module(self.tree)
        buffer = native.ffi.from_buffer
        result = [np.empty(row) for _, row in outputs]
        status = np.empty(1, np.intc)
        if getattr(native.lib, loop_name)(1, [buffer("double[]", np.ascontiguousarray(a)) for a in arrays],
                                          [0] * len(arrays), [buffer("double[]", r) for r in result],
                                          buffer("int[]", status)):
            self._refused(arrays, (), status)
        return [r[()] if r.ndim == 0 else r for r in result]  # a scalar output as a NumPy scalar

    def _refused(self, arrays: list, shape: tuple[int, ...], status: np.ndarray | None = None):
        """Raise the ValueError of a call the C refused at some point (`status`: each point's, when the
        call kept them; a batch keeps none, so they are computed again here)."""
        # the C checks the declared domains point by point; the same declaration, applied by
        # validation.check, names the first bad field in the C's order (raises), else the C refused a
        # result (an overflow, a singular matrix) and the statuses say where
        inputs = self._plan[0]
        validation.check(f"{self.paper}.{self.name}", inputs, {i["name"]: a for i, a in zip(inputs, arrays)})
        if status is None:
            n = math.prod(shape)
            status = np.empty(n, np.intc)
            self._run(n, shape, arrays, [np.empty((n, *row)) for _, row in self._plan[2]], status)
        at = int(np.flatnonzero(status)[0])
        code = int(status[at])
        raise ValueError(f"{self.paper}.{self.name}: the C library refused point "
                         f"{tuple(int(k) for k in np.unravel_index(at, shape))}: {STATUS.get(code, code)} "
                         f"(status {code})")

    def _run(self, n: int, shape: tuple[int, ...], arrays: list, outputs: list,
             status: np.ndarray | None = None) -> int:
        """The C function at every point; how many points it refused (0: every output is written). Each
        point's status goes into `status` if one is given. A batch gives none, so the C only counts: an
        int a point written and read again cost a tenth of the fastest loop's time, and a refusal is
        located by a second call. Large batches are split over THREADS threads (cffi releases the GIL;
        every point is independent, so the results do not depend on the split)."""
        _, rows, _, sizes, loop_name = self._plan
        native = _module(self.tree)
        ffi = native.ffi
        columns, strides = [], []
        for arr, row in zip(arrays, rows):
            column, stride = _points(arr, shape, row)
            columns.append(ffi.from_buffer("double[]", column))
            strides.append(stride)
        out = [ffi.from_buffer("double[]", o) for o in outputs]
        codes = ffi.NULL if status is None else ffi.from_buffer("int[]", status)
        loop = getattr(native.lib, loop_name)
        parts = min(THREADS, max(1, n // MIN_POINTS_PER_THREAD))
        if parts == 1:  # the arrays' own pointers: nothing to offset
            return loop(n, columns, strides, out, codes)

        def chunk(start: int, stop: int) -> int:
            return loop(stop - start, [c + start * k for c, k in zip(columns, strides)], strides,
                        [o + start * k for o, k in zip(out, sizes)], codes if status is None else codes + start)

        bounds = [n * k // parts for k in range(parts + 1)]
        return sum(_executor().map(chunk, bounds[:-1], bounds[1:]))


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


def _points(arr: np.ndarray, shape: tuple[int, ...], row: int | None) -> tuple[np.ndarray, int]:
    """The input (rows of `row` doubles, or a scalar for None) as contiguous rows, and the stride between
    points in doubles: 0 when one row serves every point (nothing is copied per point)."""
    size = 1 if row is None else row
    if arr.size == size:
        return np.ascontiguousarray(arr.reshape(size)), 0
    return np.ascontiguousarray(np.broadcast_to(arr, shape if row is None else (*shape, size))).reshape(-1), size


class Paper:
    """The declared functions of one model; `wrap` makes a documented Python function of each.

    `tree` names the generated tree of a model that is not compiled into flapsym._native (a model
    package's own, written by `flapsym regenerate --output tree`): its C is compiled on first use."""

    def __init__(self, paper: str, tree: Path | str | None = None):
        self.paper = paper
        self.tree = None if tree is None else Path(tree).resolve()

    @functools.cached_property
    def functions(self) -> dict[str, Function]:
        return {f["name"]: Function(self.paper, f, self.tree) for f in declaration(self.paper, self.tree)["functions"]}

    def wrap(self, python: callable) -> callable:
        """The declared function named like `python`, called with its arguments; `python` gives the
        signature (its parameters must be the declared inputs, in order) and the docstring's first lines.
        One output is returned as an array, several as a tuple in declared order."""
        name = python.__name__
        signature = inspect.signature(python)
        params = list(signature.parameters)

        @functools.lru_cache(maxsize=None)
        def declared() -> Function:  # looked up and checked at the first call, not at import
            function = self.functions[name]
            if params != function.input_names:
                raise TypeError(f"{self.paper}.{name}: declared inputs {function.input_names}, "
                                f"the Python function takes {params}")
            return function

        @functools.wraps(python)
        def call(*args, **kwargs):
            function = declared()
            # all positional, the common call, skips Signature.bind (a third of a small call's time)
            if kwargs or len(args) != len(params):
                args = signature.bind(*args, **kwargs).arguments.values()  # the declared order
            values = function(*[_from_vehicle(self.paper, k, v) for k, v in zip(params, args)])
            return values[0] if len(values) == 1 else tuple(values)

        call.__doc__ = (python.__doc__ or "").rstrip() + "\n\n" + self._documentation(name)
        return call

    def _documentation(self, name: str) -> str:
        try:
            entry = next(f for f in declaration(self.paper, self.tree)["functions"] if f["name"] == name)
        except (OSError, StopIteration):
            return ""
        return documentation(entry)


def _from_vehicle(paper: str, name: str, value):
    """A value that gives records (a flapsym.Vehicle: `record_for`) turned into the record `name` of the
    paper's function; any other value as it is."""
    if isinstance(value, (np.ndarray, list, tuple, float, int)):  # the usual arguments
        return value
    record_for = getattr(value, "record_for", None)
    return value if record_for is None else record_for(paper, name)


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
