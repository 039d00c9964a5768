"""The libraries generated/c builds, each with its sources: the one list CMakeLists.txt, sources.mk and
README.md are rendered from, so that a firmware built with CMake, with Make or by hand compiles the same
files for the same library."""
from __future__ import annotations

from dataclasses import dataclass

STATUS_SOURCE = "src/status.c"


@dataclass(frozen=True)
class Library:
    """One static library: its CMake target, what it holds, its own sources (relative to generated/c) and
    whether it is a vehicle's folded library (built only when linked, unless installed)."""
    target: str
    summary: str
    sources: tuple[str, ...]
    vehicle: str = ""  # the vehicle file's stem, for a folded library

    @property
    def make_variable(self) -> str:
        """Its Make variable in sources.mk: FLAPSYM_SOURCES, FLAPSYM_<VEHICLE>_SOURCES."""
        return f"{self.target.upper()}_SOURCES"

    @property
    def all_sources(self) -> tuple[str, ...]:
        """Everything a build of this library alone compiles: the status strings, then its own sources."""
        return (STATUS_SOURCE, *self.sources)


STATUS = Library("flapsym_status", "flapsym_status_string, the text of each status code of flapsym/status.h",
                 (STATUS_SOURCE,))


def libraries(papers: list[str], vehicles: list[tuple[str, str, str]], hovering: list[str]) -> list[Library]:
    """The general library (every model's sources, `papers` the stems of their files), then one folded
    library per vehicle ((key, name, paper) of its file) with its hover controller where it has one. The
    status strings are a library of their own (STATUS) that each of these links."""
    out = [Library("flapsym", "every model's functions, taking the model's parameters as a struct",
                   tuple(f"src/{stem}.c" for stem in papers))]
    for key, name, paper in vehicles:
        sources = (f"src/{key}.c", *((f"src/{key}_hover.c",) if key in hovering else ()))
        summary = f"{name}: {paper} folded for vehicles/{key}.toml" + (", with its hover controller" if key in hovering else "")
        out.append(Library(f"flapsym_{key}", summary, sources, key))
    return out
