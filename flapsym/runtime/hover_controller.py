"""A vehicle's generated hover controller (generated/c/src/<vehicle>_hover.c) from Python, through the
compiled module flapsym._native (double precision): the same C a flight computer runs.

>>> from flapsym.runtime.hover_controller import HoverController
>>> c = HoverController("robofly")
>>> c.sample(0.0, [0, 0, 0, 0, 0, 0, 0.7071067811865476, 0, -0.7071067811865476, 0, 0, 0, 0])
>>> u, limited = c.update(0.0)
>>> [round(float(v), 2) for v in u[[0, 2]]], limited   # at hover: both wings at omega_0
([384.04, 384.04], False)
>>> c.next_start() == c.origins()[0] + 2 * 3.141592653589793 / float(u[0])
True
"""
from __future__ import annotations

import functools
import json
from pathlib import Path

import numpy as np

from flapsym.runtime import locations

LIMITED = 1  # FLAPSYM_LIMITED: the inputs were written, limited to the actuators' ranges


class ControllerError(ValueError):
    """A call the generated controller refused: its status code and what it means."""

    def __init__(self, function: str, code: int, meaning: str):
        super().__init__(f"{function} refused the call: status {code}, {meaning}")
        self.code = code


@functools.lru_cache(maxsize=None)
def declaration(vehicle: str, tree: Path | None = None) -> dict:
    """The controller's declaration, generated/python/<vehicle>_hover.json."""
    path = (locations.generated_data() if tree is None else tree) / "python" / f"{vehicle}_hover.json"
    if not path.exists():
        raise ValueError(f"no generated hover controller for vehicle {vehicle!r} ({path.name} is missing): "
                         "its model must hover, and `flapsym regenerate` must have run")
    return json.loads(path.read_text())


def vehicles(tree: Path | None = None) -> list[str]:
    """The vehicles with a generated hover controller."""
    root = (locations.generated_data() if tree is None else tree) / "python"
    return sorted(p.name.removesuffix("_hover.json") for p in root.glob("*_hover.json"))


class HoverController:
    """One controller's memory and its four calls: sample(t, x) at every sample of the state, update(t)
    at each wingbeat start (next_start() says when) giving the new inputs, init() to start again."""

    def __init__(self, vehicle: str, tree: Path | None = None):
        self._open(vehicle, tree)
        self.init()

    def _open(self, vehicle: str, tree: Path | None) -> None:
        from flapsym.runtime.points import _module

        self.tree = tree
        self.declaration = declaration(vehicle, tree)
        self._module = _module(tree)
        self._lib, self._ffi = self._module.lib, self._module.ffi
        self.vehicle = vehicle
        prefix = f"flapsym_{vehicle}_hover"
        self._calls = {name: getattr(self._lib, f"{prefix}_{name}_memory")
                       for name in ("init", "sample", "next_start", "origins", "update")}
        self._memory = self._ffi.new("char[]", int(getattr(self._lib, f"{prefix}_memory_size")()))
        self._x = self._ffi.new("double[13]")
        self._t = self._ffi.new("double *")
        self._origins = self._ffi.new(f"double[{self.declaration['wings']}]")
        self._u = self._ffi.new(f"double[{len(self.declaration['inputs'])}]")

    def __getstate__(self) -> dict:  # another process (a flight group of its own) takes the memory's bytes
        return {"vehicle": self.vehicle, "tree": self.tree, "memory": bytes(self._ffi.buffer(self._memory))}

    def __setstate__(self, state: dict) -> None:
        self._open(state["vehicle"], state["tree"])
        self._ffi.memmove(self._memory, state["memory"], len(state["memory"]))

    def _checked(self, name: str, code: int) -> int:
        if code < 0:
            raise ControllerError(f"{self.declaration['prefix']}_{name}", code,
                                  self.declaration["status"].get(str(code), "unknown status"))
        return code

    def init(self) -> None:
        self._checked("init", self._calls["init"](self._memory))

    def sample(self, t: float, x) -> None:
        """A sample x (13: p, v, q, omega) of the state at time t, s."""
        x = np.asarray(x, float).ravel()
        if x.shape != (13,):
            raise ValueError(f"x must have the 13 entries of the state (p, v, q, omega), got shape {x.shape}")
        self._x[0:13] = x.tolist()
        self._checked("sample", self._calls["sample"](self._memory, float(t), self._x))

    def next_start(self) -> float:
        """The time of the next wingbeat start, s."""
        self._checked("next_start", self._calls["next_start"](self._memory, self._t))
        return float(self._t[0])

    def origins(self) -> list[float]:
        """Each wing's current wingbeat start, s (where the last update started it)."""
        self._checked("origins", self._calls["origins"](self._memory, self._origins))
        return list(self._ffi.unpack(self._origins, self.declaration["wings"]))

    def update(self, t: float) -> tuple[np.ndarray, bool]:
        """At the wingbeat start t: the inputs, and whether the actuators' ranges limited them."""
        code = self._checked("update", self._calls["update"](self._memory, float(t), self._u))
        return np.array(self._ffi.unpack(self._u, len(self.declaration["inputs"]))), code == LIMITED
