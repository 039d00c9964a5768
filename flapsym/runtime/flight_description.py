"""How the simulator flies a model: what a model's description says of its flight, as plain numbers and
small numeric functions (no SymPy, no CasADi). A model the simulator can fly gives a subclass of
`FlightDescription` in its `description` module; the simulator reads only this, never the model's name.

The generated functions it goes with are the model's declared exports: `params_from_geometry`,
`hover_trim`, `flight_dynamics` (inputs p, body, u, then `origin_inputs` wingbeat origins, t, x),
`averaged_flight_dynamics` (p, body, u, x) and the allocation a hover controller maps through.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

Function = Callable[..., Sequence]  # a generated function: arrays in, its outputs in declared order


@dataclass(frozen=True)
class Limit:
    """lo <= u[input] <= hi (None: unbounded). `per` says what the numbers multiply: "1" (they are the
    bounds), "hover" (the input's hover value) or an input's index (that input, as already limited)."""
    input: int
    lo: float | None = None
    hi: float | None = None
    per: str | int = "1"

    def bounds(self, u, u_hover) -> tuple[float | None, float | None]:
        scale = 1.0 if self.per == "1" else float(u_hover[self.input]) if self.per == "hover" else float(u[self.per])
        return (None if self.lo is None else self.lo * scale), (None if self.hi is None else self.hi * scale)


class FlightDescription:
    """What the simulator needs of a model, beyond its generated functions."""

    # the attitude quaternion (body to fixed, z_f up) at hover
    hover_quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    # the lumped constants of p the aerodynamic forces scale with (the batch's parameter errors)
    force_constants: tuple[int, ...] = ()
    # which inputs each wing's wingbeat start sets, one entry per wing with its own wingbeat starts
    wings: tuple[tuple[int, ...], ...] = ()
    # inputs that are no wing's wingbeat parameter: set at every wing's start
    shared_inputs: tuple[int, ...] = ()
    # how many wingbeat origins flight_dynamics takes before t (0: the wingbeats start at t = 0)
    origin_inputs: int = 0
    # the open-loop scenario's offset from the hover inputs (see `inputs`)
    open_loop_offset: tuple[float, ...] = ()
    # the virtual input w of the hover controller (u = u_hover + M w), by name: its Bryson scales are the
    # vehicle file's hover_input_<name> (vehicle_files.hover_weights)
    virtual_inputs: tuple[str, ...] = ()
    # the actuators' ranges the hover controller limits the inputs to, inside their declared domains
    # with room, in this order (a bound may be a multiple of an input limited before it)
    limits: tuple["Limit", ...] = ()
    batch_wingbeats: int = 60  # the hover batch's flight length, nominal wingbeats
    report_hover_wingbeats: int = 60  # the report's hover flights
    allocation_text: str = ""  # the map from the virtual input to the wing inputs, in words
    allocation_tex: str = ""  # the same in LaTeX

    def hover(self, trim: Function, p: np.ndarray, mass: float, gravity: float) -> tuple[np.ndarray, np.ndarray, float]:
        """(p, u at hover, the wingbeat period) from the generated hover_trim."""
        raise NotImplementedError

    def scaled(self, p: np.ndarray, u: np.ndarray, factor: float) -> tuple[np.ndarray, np.ndarray]:
        """p and the hover inputs u at the wingbeat period `factor` times the nominal, the averaged wrench
        the same (the force constants scale with the period squared)."""
        raise NotImplementedError

    def wingbeats(self, p: np.ndarray, u: np.ndarray) -> tuple[float, ...]:
        """Each wing's wingbeat length at the inputs u, s (one entry per entry of `wings`)."""
        raise NotImplementedError

    def reversals(self, p: np.ndarray, u: list[float], origins) -> list[tuple[float, float, tuple[float, ...]]]:
        """Per wingbeat clock: (its period, its origin, the offsets within a wingbeat where the right-hand
        side has a kink: the start and each stroke reversal)."""
        raise NotImplementedError

    def saturated(self, u: np.ndarray, u_hover: np.ndarray) -> np.ndarray:
        """u limited to `limits`, in their order (the actuators' saturation)."""
        u = np.array(u, float)
        for limit in self.limits:
            lo, hi = limit.bounds(u, u_hover)
            if lo is not None:
                u[limit.input] = max(u[limit.input], lo)
            if hi is not None:
                u[limit.input] = min(u[limit.input], hi)
        return u

    def inputs(self, u_hover: np.ndarray, offset) -> np.ndarray:
        """The hover inputs with an offset (the open-loop scenario's)."""
        return u_hover + np.asarray(offset, float)

    @property
    def hovers(self) -> bool:
        """Whether the model gives an allocation for the hover controller (the hover scenario and the
        report's flight figures need one)."""
        return type(self).allocation_map is not FlightDescription.allocation_map

    def allocation_map(self, function: Callable[[str], Function], p: np.ndarray, u_hover: np.ndarray,
                       body: np.ndarray) -> np.ndarray:
        """M of u = u_hover + M w: the virtual input w (the averaged wrench's controlled components) to
        the wing inputs, from the generated allocation (`function(name)` gives a generated function)."""
        raise NotImplementedError

    def open_loop_offset_tex(self, number: Callable[[float], str]) -> str:
        """The open-loop offset in words for the report (`number` prints a value)."""
        return "the inputs offset by $(%s)$" % ", ".join(number(v) for v in self.open_loop_offset)
