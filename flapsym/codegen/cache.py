"""The regenerate cache: a content hash of every input, and the generated tree it produced.

A run whose inputs (the derivation, codegen, runtime and simulator sources, the templates, vehicle files, pinned tool versions)
hash to a stored key reuses that tree instead of deriving again. The key never includes paths or times.
"""
from __future__ import annotations

import hashlib
import json
import platform
import shutil
from importlib import metadata
from pathlib import Path

import flapsym

from flapsym.runtime.locations import PACKAGE

# The package's own files, the same installed or in a checkout (nothing outside the package is read).
SOURCE_DIRS = ("derivation", "codegen", "runtime", "simulator")  # the simulator draws the report's flights
SOURCE_SUFFIXES = (".py", ".j2", ".md", ".toml", ".json", ".txt")
TOOLS = ("sympy", "numpy", "scipy", "mpmath", "jinja2", "casadi", "matplotlib")
KEEP = 3  # cached trees kept; older ones are removed


def input_key(vehicle_files: list[Path], options: dict | None = None) -> str:
    h = hashlib.sha256()

    def add(label: str, data: bytes) -> None:
        h.update(label.encode() + b"\0" + hashlib.sha256(data).digest())

    for d in SOURCE_DIRS:
        for path in sorted((PACKAGE / d).rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts and path.suffix in SOURCE_SUFFIXES:
                add(path.relative_to(PACKAGE).as_posix(), path.read_bytes())
    add("version", flapsym.__version__.encode())
    for path in vehicle_files:
        add(f"vehicle:{path.name}", path.read_bytes())
    versions = {name: _version(name) for name in TOOLS}
    versions["python"] = platform.python_version()
    add("tools", json.dumps(versions, sort_keys=True).encode())
    add("options", json.dumps(options or {}, sort_keys=True).encode())
    return h.hexdigest()


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "absent"


def cache_dir(cache: Path) -> Path:
    return cache / "regenerate"


def lookup(cache: Path, key: str) -> Path | None:
    tree = cache_dir(cache) / key / "tree"
    return tree if (cache_dir(cache) / key / "complete").exists() else None


def store(cache: Path, key: str, tree: Path) -> None:
    """Copy a finished tree into the cache; the 'complete' marker is written last."""
    slot = cache_dir(cache) / key
    shutil.rmtree(slot, ignore_errors=True)
    shutil.copytree(tree, slot / "tree")
    (slot / "complete").write_text("")
    slots = sorted((p for p in cache_dir(cache).iterdir() if p.is_dir()), key=lambda p: p.stat().st_mtime)
    for old in slots[:-KEEP]:
        shutil.rmtree(old, ignore_errors=True)
