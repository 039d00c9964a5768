"""A vehicle file as the Python API uses it: every value with its unit and source, and the records the
declared functions take (doman2009's geometry and lumped parameters p, schenato2003's p)."""
from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from flapsym.runtime import locations, vehicle_files as vehicles
from flapsym.runtime.models import model
from flapsym.runtime.points import Paper


class Hover(NamedTuple):
    """A vehicle at hover, the same for every model: p at hover (a model whose p holds the wingbeat
    period has it replaced by the hover period), the trim input u of its declared functions, and the
    wingbeat period, s."""
    p: np.ndarray
    u: np.ndarray
    period: float


class Vehicle:
    """A vehicle loaded from a vehicle file (TOML, see the README's "Vehicle files").

    `Vehicle.load(path)` reads any file; `Vehicle.shipped(name)` one of flapsym's own (``robofly``,
    ``mfi``). A bad file raises a ValueError naming the file, the key, the value and the allowed range.
    A Vehicle passed where a declared function takes its parameter record is turned into that record.
    """

    def __init__(self, loaded: vehicles.Vehicle):
        self._v = loaded
        self._records: dict[str, np.ndarray] = {}  # read-only, computed once: a file's values do not change

    @classmethod
    def load(cls, path: str | Path) -> "Vehicle":
        return cls(vehicles.load(Path(path)))

    @classmethod
    def shipped(cls, name: str) -> "Vehicle":
        path = locations.VEHICLES / f"{name}.toml"
        if not path.is_file():
            names = sorted(p.stem for p in locations.VEHICLES.glob("*.toml"))
            raise ValueError(f"no shipped vehicle {name!r}; shipped: {', '.join(names)}")
        return cls.load(path)

    @property
    def name(self) -> str:
        return self._v.name

    @property
    def file(self) -> vehicles.Vehicle:
        """The vehicle file as read (what the simulator's `craft` takes)."""
        return self._v

    @property
    def paper(self) -> str:
        """The model the file is for: ``doman2009`` or ``schenato2003``."""
        return self._v.paper

    @property
    def keys(self) -> list[str]:
        return list(self._v.values)

    def value(self, key: str) -> float:
        """The value of `key` in the file's unit (see `unit`)."""
        return self._v.values[key]

    def unit(self, key: str) -> str:
        return self._v.units[key]

    def source(self, key: str) -> str:
        """Where the value comes from, or ``assumed: ...`` / ``derived: ...`` with the reasoning."""
        return self._v.sources[key]

    def __getitem__(self, key: str) -> tuple[float, str, str]:
        """(value, unit, source) of `key`."""
        return self.value(key), self.unit(key), self.source(key)

    def __repr__(self) -> str:
        return f"Vehicle({self.name!r}, paper={self.paper!r}, file={self._v.file!r})"

    def geometry(self) -> np.ndarray:
        """The geometry record of the vehicle's model, the input of its params_from_geometry, in SI units
        and the C struct's field order: doman2009 (R, b, c, alpha, rho, w, dx_R, dz_R, dx_L, dz_L, A, eta),
        schenato2003 (rho_a, C, A_w, L, A_0, T, K_DC, omega_n, Q; L is the centre of pressure, K_DC = 1)."""
        return self.record("geometry").copy()

    def params(self) -> np.ndarray:
        """The lumped parameter record p of the vehicle's model (C struct field order), by the generated
        params_from_geometry."""
        return self.record("p").copy()

    def body(self) -> np.ndarray:
        """The rigid body of the flight dynamics: (m, g, J_xx, J_yy, J_zz, J_xy, J_xz, J_yz), SI units."""
        return self.record("body").copy()

    def record_for(self, paper: str, name: str) -> np.ndarray:
        """The record `name` for a function of `paper` (how a declared function takes a Vehicle)."""
        if paper != self.paper:
            raise ValueError(f"{paper}: vehicle {self.name!r} is a {self.paper} vehicle")
        return self.record(name)

    def record(self, name: str) -> np.ndarray:
        """The record a declared function's input `name` takes: ``p``, ``geometry`` or ``body``; read-only
        (the vehicle's own, worked out at the first request; `params`, `geometry` and `body` give copies)."""
        if name not in self._records:
            self._records[name] = self._computed(name)
            self._records[name].flags.writeable = False
        return self._records[name]

    def _computed(self, name: str) -> np.ndarray:
        if name == "p":
            return Paper(self.paper).functions["params_from_geometry"](self.record("geometry"))[0]
        if name == "geometry":
            return np.array(list(vehicles.geometry(self._v).values()))
        if name == "body":
            return np.array(vehicles.body(self._v))
        raise ValueError(f"a vehicle gives the records p, geometry and body, not {name!r}")

    def hover(self) -> Hover:
        """The vehicle at the hover its mass needs, by the generated hover_trim: ``p, u, period``. A
        vehicle file's wingbeat frequency is its paper's nominal drive (mfi.toml: 150 Hz); the hover
        trim's is the one that lifts the weight (130 Hz for mfi.toml's 100 mg), so
        ``average_wrench(*vehicle.hover()[:2])`` is the hover wrench for either model."""
        trim = Paper(self.paper).functions["hover_trim"]
        outputs = trim(self.record("p"), self.mass, self.gravity)
        names = [o["name"] for o in trim.entry["outputs"]]
        # the model's description reads p and the period from hover_trim's outputs (given, not called again)
        p, _, period = model(self.paper).flight.hover(lambda *_: outputs, self.record("p"), self.mass, self.gravity)
        return Hover(np.array(p, float), np.array(outputs[names.index("u")], float), float(period))

    @property
    def mass(self) -> float:
        return self._v.values["mass"]

    @property
    def gravity(self) -> float:
        return self._v.values["gravity"]
