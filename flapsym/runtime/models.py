"""The models flapsym knows, and what each declares about itself: one registry for every layer.

A model is a package (flapsym's own are `flapsym/derivation/<name>/`) whose `description` module gives a
`Model`: its name and citation, its vehicle files (schema, shipped default), how the simulator flies it,
and where its parts are (its declared exports, its catalogue, the exact vehicle values, any backend's
extras), named as `module:attribute` and imported only when asked for. The description imports no
SymPy, so the numeric API, the simulator and the CLI read it without loading a derivation.

Models register under the entry-point group `flapsym.models` (`name = "package.description:MODEL"`):
flapsym's own in its pyproject.toml, and a model package installed beside flapsym the same way in its
own, so that `--paper` choices, every backend and the simulator find it without a file of flapsym
touched.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from importlib import import_module, metadata
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any, Mapping

if TYPE_CHECKING:
    from .flight_description import FlightDescription
    from .vehicle_files import VehicleSchema

GROUP = "flapsym.models"


@dataclass(frozen=True)
class Model:
    """What a model declares about itself (see the module's docstring)."""
    name: str
    package: str  # the package its parts are named relative to
    citation: str  # plain text
    citation_tex: str  # LaTeX, at the head of its part of the report
    vehicles: "VehicleSchema"
    default_vehicle: Path | None = None  # the vehicle file flown and drawn when none is given
    flight: "FlightDescription | None" = None  # None: the simulator cannot fly it
    # part -> "module:attribute"; a module starting with "." is relative to `package`. Parts every model
    # has: "exports" (the PaperExports declaration) and "catalogue" (a build_catalogue function); optional:
    # "parameters" (vehicle file -> exact lumped p), "trim" (the hover trim table), "folded_values" (what a
    # vehicle fixes for the folded C)
    parts: Mapping[str, str] = field(default_factory=dict)
    # backend -> the module of that backend's own extras for this model (the C backend's programs, the
    # report's figures): attached to the declared functions by name
    backends: Mapping[str, str] = field(default_factory=dict)

    def has(self, part: str) -> bool:
        return part in self.parts

    def load(self, part: str) -> Any:
        """The part, imported now (a derivation's SymPy comes with it)."""
        if part not in self.parts:
            raise KeyError(f"model {self.name} declares no part {part!r}; it declares {sorted(self.parts)}")
        module, _, attribute = self.parts[part].partition(":")
        return getattr(import_module(module, self.package) if module.startswith(".") else import_module(module),
                       attribute)

    def backend(self, name: str) -> ModuleType | None:
        """The module of backend `name`'s extras for this model, or None (the backend's generic path)."""
        module = self.backends.get(name)
        return None if module is None else import_module(module)


class UnknownModel(ValueError):
    pass


@functools.lru_cache(maxsize=None)
def models() -> dict[str, Model]:
    """Every registered model by name, sorted by name."""
    found: dict[str, tuple[Model, str]] = {}
    for entry in metadata.entry_points(group=GROUP):
        model = entry.load()
        if not isinstance(model, Model):
            raise TypeError(f"entry point {entry.name} = {entry.value} of group {GROUP} is not a flapsym Model")
        if model.name != entry.name:
            raise ValueError(f"entry point {entry.name} = {entry.value} describes a model named {model.name!r}")
        if entry.name in found and found[entry.name][1] != entry.value:  # one package seen twice is no conflict
            raise ValueError(f"two models registered as {entry.name}: {found[entry.name][1]} and {entry.value}")
        found[entry.name] = (model, entry.value)
    return {name: found[name][0] for name in sorted(found)}


def names() -> list[str]:
    return list(models())


def model(name: str) -> Model:
    try:
        return models()[name]
    except KeyError:
        raise UnknownModel(f"no model {name!r}; the registered models are {', '.join(names()) or 'none'}") from None


def flying() -> list[str]:
    """The models the simulator can fly."""
    return [name for name, m in models().items() if m.flight is not None]
