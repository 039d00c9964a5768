"""The checks of flapsym.simulate's arguments (simulator/api.py): each bad one a ValueError naming the
argument (and the field within it), the value and what is allowed, before anything is flown."""
from __future__ import annotations

import math
import numbers
from dataclasses import replace
from pathlib import Path

import numpy as np

from flapsym.runtime import models, vehicle_files
from flapsym.runtime.vehicle_files import VehicleFile
from .craft import Craft
from .flights import ERROR_UNITS, STATE_NAMES
from .integrate import ENVELOPE

WINGBEATS = (1, 10000)  # as `flapsym simulate --wingbeats`
SAMPLE_RATES = (10.0, 1e6)  # Hz, as --sample-rate
FORCE_ERRORS = (-1.0, 1.0)  # a force constant flown as (1 + error) times the vehicle's: positive
# the initial error's blocks held to the envelope past which a run counts as diverged
ENVELOPE_BLOCKS = (("position", slice(0, 3), "position"), ("velocity", slice(3, 6), "speed"),
                   ("rate", slice(9, 12), "rate"))


def model(paper, scenario: str) -> models.Model:
    """The registered model `paper`, which the simulator can fly (and hover, for the hover scenario)."""
    if not isinstance(paper, str):
        raise ValueError(f"paper must be a model's name, one of {', '.join(models.flying())}; got {paper!r}")
    m = models.model(paper)  # UnknownModel, a ValueError naming the registered models
    if m.flight is None:
        raise ValueError(f"paper {paper!r} has no flight description: the simulator flies "
                         f"{', '.join(models.flying())}")
    if scenario == "hover" and not m.flight.hovers:
        raise ValueError(f"paper {paper!r} gives no allocation for a hover controller: it flies scenario "
                         "'open-loop' only")
    return m


def vehicle(paper: str, value) -> VehicleFile:
    """The vehicle: None (the model's own file), a vehicle file's path, or a flapsym.Vehicle."""
    from flapsym.runtime.vehicle import Vehicle

    if value is None:
        loaded = vehicle_files.load(models.model(paper).default_vehicle)
    elif isinstance(value, Vehicle):
        loaded = value._v  # the file it was read from, as the simulator takes it
    elif isinstance(value, (str, Path)):
        loaded = vehicle_files.load(Path(value))  # VehicleError, a ValueError naming the file and key
    else:
        raise ValueError(f"vehicle must be None, a vehicle file's path or a flapsym.Vehicle, got {value!r}")
    if loaded.paper != paper:
        raise ValueError(f"vehicle {loaded.file}: its key 'paper' is {loaded.paper!r}, but paper is {paper!r}")
    return loaded


def functions(value) -> Path | None:
    if value is None:
        return None
    if not isinstance(value, (str, Path)) or not Path(value).is_dir():
        raise ValueError(f"functions must be a directory of generated CasADi functions, got {value!r}")
    return Path(value)


def count(name: str, value, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not low <= value <= high:
        raise ValueError(f"{name} must be a whole number from {low} to {high}, got {value!r}")
    return int(value)


def seed(value) -> int | None:
    if value is not None and (isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0):
        raise ValueError(f"seed must be None or a whole number >= 0, got {value!r}")
    return None if value is None else int(value)


def sample_rate(value) -> float | None:
    if value is None:
        return None
    low, high = SAMPLE_RATES
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not low <= value <= high:
        raise ValueError(f"sample_rate must be None or within [{low:g}, {high:g}] Hz, got {value!r}")
    return float(value)


def floats(name: str, value, shape: tuple[int, ...], names=None) -> np.ndarray:
    """value as a finite float array of `shape`; a bad entry named by `names` (or its index)."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be real numbers of shape {shape}, got {value!r}") from None
    if array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got shape {array.shape}")
    bad = np.argwhere(~np.isfinite(array))
    if len(bad):
        at = tuple(int(i) for i in bad[0])
        field = names[at[0]] if names is not None and len(at) == 1 else at
        raise ValueError(f"{name}: {field} = {float(array[at])!r} is not finite")
    return array


def initial_error(value) -> np.ndarray:
    """The initial error state (12: m, m/s, rad, rad/s), finite and inside the envelope."""
    e0 = floats("initial_error", value, (12,), STATE_NAMES)
    for block, rows, limit in ENVELOPE_BLOCKS:
        size = float(np.linalg.norm(e0[rows]))
        unit = ERROR_UNITS[rows.start]
        if size >= ENVELOPE[limit]:
            raise ValueError(f"initial_error: |{block}| = {size:g} {unit} is outside the envelope: allowed below "
                             f"{ENVELOPE[limit]:g} {unit}, past which a run counts as diverged")
    return e0


def force_scales(craft: Craft, errors) -> np.ndarray:
    """The force constants' scales 1 + error, from one relative error for all or one per constant."""
    names = [craft.declaration["inputs"][0]["names"][i] for i in craft.force_constants]
    n = len(names)
    array = floats("force_constant_errors", np.broadcast_to(errors, (n,)) if np.ndim(errors) == 0 else errors,
                   (n,), names)
    low, high = FORCE_ERRORS
    for name, e in zip(names, array):
        if not low < e < high:
            raise ValueError(f"force_constant_errors: {name} = {float(e)!r} is outside ({low:g}, {high:g}) (a relative "
                             f"error: {name} is flown as (1 + error) times the vehicle's)")
    return 1 + array


def controller(value):
    if value is not None and not callable(value):
        raise ValueError("controller must be None (the simulator's LQR) or a callable "
                         f"(t, estimate, integral, starting) -> inputs, got {value!r}")
    return value


def weights(craft: Craft, file: VehicleFile, value) -> tuple[Craft, np.ndarray | None, np.ndarray | None]:
    """(the craft with the design's Bryson scales, Q, R): the vehicle file's hover_* weights overridden by
    those `value` names, or Q (15 x 15: the error state, then the integral) and R (per virtual input)."""
    if value is None:
        return craft, None, None
    if not hasattr(value, "items"):
        raise ValueError(f"weights must be a mapping of the vehicle file's hover_* keys, Q or R; got {value!r}")
    schema = vehicle_files.schema(craft.paper).fields
    bryson = sorted(k for k in schema if k.startswith("hover_"))
    virtual = len(craft.flight.virtual_inputs)
    values, Q, R = dict(file.values), None, None
    for key, given in value.items():
        if key == "Q":
            Q = _weight_matrix("Q", given, 15, definite=False)
        elif key == "R":
            R = _weight_matrix("R", given, virtual, definite=True)
        elif key in bryson:
            field = schema[key]
            if isinstance(given, bool) or not isinstance(given, numbers.Real) or not math.isfinite(given) \
                    or not field.admits(given):
                raise ValueError(f"weights[{key!r}] = {given!r} is outside {field.describe()}")
            values[key] = float(given)
        else:
            raise ValueError(f"weights has no key {key!r}; allowed: {', '.join(bryson)}, Q, R")
    if Q is not None and any(k.endswith("_error") for k in value):
        raise ValueError("weights: Q replaces the hover_*_error scales; give one or the other")
    if R is not None and any(k.startswith("hover_input_") for k in value):
        raise ValueError("weights: R replaces the hover_input_* scales; give one or the other")
    scales = vehicle_files.hover_weights(replace(file, values=values), craft.flight.virtual_inputs)
    return replace(craft, weights=scales), Q, R


def _weight_matrix(name: str, value, n: int, definite: bool) -> np.ndarray:
    """A symmetric weight matrix, positive semi-definite (Q) or definite (R)."""
    m = floats(f"weights[{name!r}]", value, (n, n))
    if not np.allclose(m, m.T, rtol=1e-12, atol=0.0):
        raise ValueError(f"weights[{name!r}] must be symmetric")
    smallest = float(np.linalg.eigvalsh(m).min())
    # round-off of a semi-definite matrix leaves eigenvalues a few ulps of its largest below zero
    floor = 1e-12 * float(np.abs(m).max())
    if (smallest <= 0.0) if definite else (smallest < -floor):
        kind = "positive definite" if definite else "positive semi-definite"
        raise ValueError(f"weights[{name!r}] must be {kind}; its smallest eigenvalue is {smallest:g}")
    return m
