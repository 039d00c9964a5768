"""Where flapsym finds its inputs and puts its outputs, installed or in a checkout.

Everything the backends read (templates, vehicle files, the sources the cache key hashes) ships inside
the package. Only the defaults for outputs depend on a checkout: there, generated/ and .flapsym-cache/
at the repository root; elsewhere the user names the output directory and the cache is per user.
"""
from __future__ import annotations

import os
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
VEHICLES = PACKAGE / "vehicles"


def checkout() -> Path | None:
    """The repository root when this package is the one in a flapsym checkout, else None."""
    root = PACKAGE.parent
    pyproject = root / "pyproject.toml"
    if pyproject.is_file() and 'name = "flapsym"' in pyproject.read_text(errors="replace"):
        return root
    return None


def default_output() -> Path | None:
    root = checkout()
    return None if root is None else root / "generated"


def cache_root() -> Path:
    """FLAPSYM_CACHE if set; a checkout's .flapsym-cache/; else the user's cache directory."""
    if os.environ.get("FLAPSYM_CACHE"):
        return Path(os.environ["FLAPSYM_CACHE"])
    root = checkout()
    if root is not None:
        return root / ".flapsym-cache"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "flapsym"


def generated_data() -> Path:
    """What the Python API and the simulator read of generated/ (the declarations, the CasADi functions):
    the checkout's generated/, or the copy installed with the package."""
    return default_output() or PACKAGE / "_generated"


def shown(path: Path) -> Path:
    """A path relative to the working directory when it lies below it (as the commands print paths)."""
    try:
        return path.relative_to(Path.cwd())
    except ValueError:
        return path
