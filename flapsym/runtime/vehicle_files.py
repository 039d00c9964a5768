"""Vehicle files (`vehicles/*.toml`): load, validate, and turn into the numbers generated/ reports.

Each value is a table `{value, unit, source}`. Values are parsed as TOML numbers, never evaluated; a
missing, non-numeric, non-finite or out-of-range value is a VehicleError naming the file, the key, the
value and the allowed range (the CLI turns it into exit status 2).
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from .locations import VEHICLES


class VehicleError(ValueError):
    pass


@dataclass(frozen=True)
class Field:
    unit: str
    low: float | None = None  # None: unbounded
    high: float | None = None
    low_open: bool = True
    high_open: bool = True
    meaning: str = ""

    def describe(self) -> str:
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        return f"{'(' if self.low_open else '['}{lo}, {hi}{')' if self.high_open else ']'} {self.unit}"

    def admits(self, v: float) -> bool:
        if self.low is not None and (v <= self.low if self.low_open else v < self.low):
            return False
        if self.high is not None and (v >= self.high if self.high_open else v > self.high):
            return False
        return True


LENGTH = Field("m", 0.0, 1.0, meaning="a length")
OFFSET = Field("m", -1.0, 1.0, meaning="a hinge offset")
# the body inertia about the centre of mass, body axes (the flight dynamics); positive definite, see load()
MOMENT = Field("kg m^2", 0.0, 1.0, meaning="a principal moment of inertia")
PRODUCT = Field("kg m^2", -1.0, 1.0, meaning="a product of inertia")
INERTIA = {"inertia_xx": MOMENT, "inertia_yy": MOMENT, "inertia_zz": MOMENT,
           "inertia_xy": PRODUCT, "inertia_xz": PRODUCT, "inertia_yz": PRODUCT}
# The hover controller's weights, by Bryson's rule: the error each state block may have, and of the
# integral of the position error (each file's source gives the reason); a model adds its virtual inputs'
# sizes as hover_input_<name> (hover_input).
HOVER_WEIGHTS = {
    "hover_position_error": Field("m", 0.0, None, meaning="the position error the hover LQR may have"),
    "hover_velocity_error": Field("m/s", 0.0, None, meaning="the velocity error the hover LQR may have"),
    "hover_attitude_error": Field("rad", 0.0, None, meaning="the attitude error the hover LQR may have"),
    "hover_rate_error": Field("rad/s", 0.0, None, meaning="the body-rate error the hover LQR may have"),
    "hover_integral_error": Field("m s", 0.0, None, meaning="the integral of the position error the LQR may have"),
}


def hover_input(name: str, unit: str = "1") -> tuple[str, Field]:
    """The vehicle-file key of the size a hover LQR gives the virtual input `name` (Bryson's rule)."""
    return f"hover_input_{name}", Field(unit, 0.0, None, meaning=f"the size of the virtual input {name} the hover LQR may use")


@dataclass(frozen=True)
class VehicleSchema:
    """What a model's vehicle files hold: each key's unit and range (the body's mass, gravity and inertia
    besides the model's own), the pairs (key, key it must be below), and the model's geometry record
    (the input of its params_from_geometry) by field name in SI units, from the file's values."""
    fields: dict[str, Field]
    geometry: Callable[[dict[str, float]], dict[str, float]]
    relations: tuple[tuple[str, str], ...] = ()


def schema(paper: str) -> VehicleSchema:
    """The vehicle schema of a registered model (a VehicleError naming the models otherwise)."""
    from .models import UnknownModel, model

    try:
        return model(paper).vehicles
    except UnknownModel as exc:
        raise VehicleError(str(exc)) from None


@dataclass
class VehicleFile:
    name: str
    paper: str
    file: str  # the file's name, never an absolute path (generated/ must not carry one)
    values: dict[str, float] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)


def load(path: Path) -> VehicleFile:
    label = str(path)  # errors name the file as it was given; the vehicle keeps its name only
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise VehicleError(f"{label}: no such vehicle file") from None
    except tomllib.TOMLDecodeError as exc:
        raise VehicleError(f"{label}: TOML syntax error: {exc}") from None
    paper = raw.get("paper")
    from .models import names

    if paper not in names():
        raise VehicleError(f"{label}: key 'paper' must be one of {names()}, got {paper!r}")
    name = raw.get("name")
    if not isinstance(name, str) or not name.strip():
        raise VehicleError(f"{label}: key 'name' must be a non-empty string, got {name!r}")
    vehicle = VehicleFile(name=name, paper=paper, file=path.name)
    fields = schema(paper).fields
    unknown = sorted(set(raw) - set(fields) - {"paper", "name"})
    if unknown:
        raise VehicleError(f"{label}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(fields)}")
    for key, spec in fields.items():
        entry = raw.get(key)
        if entry is None:
            raise VehicleError(f"{label}: key '{key}' is missing; allowed range {spec.describe()}")
        if not isinstance(entry, dict) or "value" not in entry:
            raise VehicleError(f"{label}: key '{key}' must be a table with value, unit and source")
        value = entry["value"]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise VehicleError(f"{label}: key '{key}' must be a number, got {value!r}; allowed range {spec.describe()}")
        value = float(value)
        if not math.isfinite(value):
            raise VehicleError(f"{label}: key '{key}' must be finite, got {value!r}; allowed range {spec.describe()}")
        if entry.get("unit") != spec.unit:
            raise VehicleError(f"{label}: key '{key}' must be given in {spec.unit!r}, got unit {entry.get('unit')!r}")
        if not isinstance(entry.get("source"), str) or not entry["source"].strip():
            raise VehicleError(f"{label}: key '{key}' needs a source (where the value comes from, or 'assumed: why')")
        if not spec.admits(value):
            raise VehicleError(f"{label}: key '{key}' = {value:g} {spec.unit} is out of range; allowed {spec.describe()}")
        vehicle.values[key] = value
        vehicle.units[key] = spec.unit
        vehicle.sources[key] = entry["source"]
    for low_key, high_key in schema(paper).relations:
        if not vehicle.values[low_key] < vehicle.values[high_key]:
            raise VehicleError(
                f"{label}: key '{low_key}' = {vehicle.values[low_key]:g} must be below "
                f"{high_key} = {vehicle.values[high_key]:g}; allowed (0, {vehicle.values[high_key]:g}) m")
    _check_inertia(label, vehicle.values)
    return vehicle


def geometry(v: VehicleFile) -> dict[str, float]:
    """The geometry record of the vehicle's model (the input of its declared params_from_geometry), by
    field name, in SI units, as the model's vehicle schema maps the file's values."""
    return schema(v.paper).geometry(v.values)


def body(v: VehicleFile) -> list[float]:
    """The rigid body of the flight dynamics: (m, g, J_xx, J_yy, J_zz, J_xy, J_xz, J_yz), SI units."""
    x = v.values
    return [x["mass"], x["gravity"], *(x[f"inertia_{k}"] for k in ("xx", "yy", "zz", "xy", "xz", "yz"))]


def hover_weights(v: VehicleFile, virtual_inputs) -> dict[str, tuple[float, ...]]:
    """The hover LQR's Bryson scales of a vehicle file: "state" (12: position, velocity, attitude and rate,
    three each), "integral" (1) and "input" (one per virtual input named in `virtual_inputs`)."""
    x = v.values
    state = tuple(x[f"hover_{block}_error"] for block in ("position", "velocity", "attitude", "rate") for _ in range(3))
    return {"state": state, "integral": (x["hover_integral_error"],),
            "input": tuple(x[hover_input(n)[0]] for n in virtual_inputs)}


def inertia_matrix(values: dict[str, float]) -> list[list[float]]:
    """The symmetric 3x3 inertia tensor (kg m^2, body axes) of a vehicle's values."""
    xx, yy, zz = (values[f"inertia_{k}"] for k in ("xx", "yy", "zz"))
    xy, xz, yz = (values[f"inertia_{k}"] for k in ("xy", "xz", "yz"))
    return [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]


def _check_inertia(label: str, values: dict[str, float]) -> None:
    """A rigid body's inertia is positive definite (leading minors > 0) and its principal moments obey the
    triangle inequality J_a + J_b >= J_c (mass lies at non-negative squared distances)."""
    J = inertia_matrix(values)
    minors = (J[0][0], J[0][0] * J[1][1] - J[0][1] ** 2,
              J[0][0] * (J[1][1] * J[2][2] - J[1][2] ** 2) - J[0][1] * (J[0][1] * J[2][2] - J[1][2] * J[0][2])
              + J[0][2] * (J[0][1] * J[1][2] - J[1][1] * J[0][2]))
    if not all(mn > 0 for mn in minors):
        raise VehicleError(f"{label}: keys 'inertia_xx' ... 'inertia_yz' give an inertia tensor that is not "
                           "positive definite; allowed: leading minors > 0")
    xx, yy, zz = J[0][0], J[1][1], J[2][2]
    for a, b, c, name in ((yy, zz, xx, "xx"), (xx, zz, yy, "yy"), (xx, yy, zz, "zz")):
        if a + b < c:
            raise VehicleError(f"{label}: key 'inertia_{name}' = {c:g} kg m^2 exceeds the sum of the other two "
                               f"principal moments ({a + b:g}); allowed (0, {a + b:g}] kg m^2")


def load_all(paths: list[Path]) -> dict[str, VehicleFile]:
    out: dict[str, VehicleFile] = {}
    for path in paths:
        v = load(path)
        key = path.stem
        if key in out:
            raise VehicleError(f"{path.name}: two vehicle files named {key}")
        out[key] = v
    return out


def default_files() -> list[Path]:
    """The vehicle files shipped with flapsym (flapsym/vehicles/*.toml), and each registered model's
    default vehicle file where it ships one of its own."""
    from .models import models

    files = sorted(VEHICLES.glob("*.toml"))
    shipped = {p.resolve() for p in files}
    extra = [m.default_vehicle for m in models().values()
             if m.default_vehicle is not None and Path(m.default_vehicle).resolve() not in shipped]
    return files + sorted(extra, key=lambda p: p.name)
