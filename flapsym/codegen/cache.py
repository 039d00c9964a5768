"""The regenerate cache: a content hash of every input, and the generated tree it produced with the
catalogues verify returned for it.

A run whose inputs (the derivation, codegen, runtime and simulator sources, the templates, vehicle files,
pinned tool versions, the versions of the programs the emitters run) hash to a stored key reuses that tree
instead of deriving again, and a run of some emitters only (`flapsym report`) their catalogues. The key
never includes paths or times. Each stored entry carries a manifest of its files' hashes; an entry that no
longer matches it is not served.
"""
from __future__ import annotations

import hashlib
import json
import os
import pickle
import platform
import shutil
import sys
from importlib import metadata
from pathlib import Path

import flapsym

from flapsym.runtime.locations import PACKAGE

# The package's own files, the same installed or in a checkout (nothing outside the package is read).
SOURCE_DIRS = ("derivation", "codegen", "runtime", "simulator")  # the simulator draws the report's flights
# .c, .h, .cmake and .ld: the firmware, which the hover_in_loop backend builds for the host and flies, and
# the cortex_m4 backend builds for the Cortex-M4 and measures
SOURCE_SUFFIXES = (".py", ".j2", ".md", ".toml", ".json", ".txt", ".c", ".h", ".cmake", ".ld")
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
    from .pipeline import program_versions  # the programs the emitters run (the Arm toolchain, QEMU)

    add("programs", json.dumps(program_versions(), sort_keys=True).encode())
    add("options", json.dumps(options or {}, sort_keys=True).encode())
    return h.hexdigest()


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "absent"


def cache_dir(cache: Path) -> Path:
    return cache / "regenerate"


def lookup(cache: Path, key: str, repair: bool = True) -> Path | None:
    """The cached tree for key, if every file still has the bytes its manifest records; otherwise None
    (with a line on stderr), so the tree is derived afresh, and the entry is removed unless `repair` is
    False (a run that writes nothing of the cache leaves it to the next one that does)."""
    slot = cache_dir(cache) / key
    if not slot.is_dir():
        return None
    problem = _check(slot)
    if problem is None:
        return slot / "tree"
    print(f"flapsym: cached tree {key[:12]} failed its manifest ({problem}); deriving afresh", file=sys.stderr)
    if repair:
        shutil.rmtree(slot, ignore_errors=True)
    return None


CATALOGUES = "catalogues.pickle"  # beside an entry's tree: the catalogues verify returned for it
RESULTS = "results.pickle"  # and the results of the emitters that keep theirs (pipeline.Emitter.kept)
PICKLES = {"catalogues": CATALOGUES, "results": RESULTS}  # manifest key -> file


def store(cache: Path, key: str, tree: Path, catalogues: dict | None = None, results: dict | None = None) -> None:
    """Copy a finished tree (and the catalogues it was emitted from, and the kept emitters' results) into the
    cache; its manifest is written last, so an interrupted store has none."""
    slot = cache_dir(cache) / key
    shutil.rmtree(slot, ignore_errors=True)
    shutil.copytree(tree, slot / "tree")
    # the hashes of the tree as generated, so that a copy that went wrong fails at lookup too
    recorded = {"sha256": _hashes(tree)}
    for name, value in (("catalogues", catalogues), ("results", results)):
        if value is not None:
            data = pickle.dumps(value)
            (slot / PICKLES[name]).write_bytes(data)
            recorded[name] = hashlib.sha256(data).hexdigest()
    manifest = json.dumps(recorded, indent=1, sort_keys=True)
    (slot / "manifest.json.tmp").write_text(manifest)
    os.replace(slot / "manifest.json.tmp", slot / "manifest.json")  # a manifest is whole or absent
    slots = sorted((p for p in cache_dir(cache).iterdir() if p.is_dir()), key=lambda p: p.stat().st_mtime)
    for old in slots[:-KEEP]:
        shutil.rmtree(old, ignore_errors=True)


def catalogues(cache: Path, key: str) -> dict | None:
    """The catalogues stored with the entry for key (after lookup found it whole), or None if it has none or
    they no longer match its manifest."""
    return _pickled(cache, key, "catalogues")


def results(cache: Path, key: str) -> dict | None:
    """The kept emitters' results stored with the entry for key (emitter name -> result), as catalogues."""
    return _pickled(cache, key, "results")


def _pickled(cache: Path, key: str, name: str):
    slot = cache_dir(cache) / key
    try:
        expected = json.loads((slot / "manifest.json").read_text()).get(name)
        data = (slot / PICKLES[name]).read_bytes() if expected else b""
    except (OSError, ValueError):
        return None
    if not expected or hashlib.sha256(data).hexdigest() != expected:
        return None
    return pickle.loads(data)  # the key pins every source and tool version the pickle refers to


def _hashes(tree: Path) -> dict[str, str]:
    """sha256 of every file's bytes, by POSIX path relative to tree."""
    return {p.relative_to(tree).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(tree.rglob("*")) if p.is_file()}


def _check(slot: Path) -> str | None:
    """What is wrong with a cached slot (its tree against its manifest), or None if nothing is."""
    try:
        manifest = json.loads((slot / "manifest.json").read_text())
        expected = dict(manifest["sha256"])
    except FileNotFoundError:
        return "no manifest"  # an interrupted store, or one from before manifests
    except (OSError, ValueError, KeyError, TypeError):
        return "unreadable manifest"
    try:
        found = _hashes(slot / "tree")
    except OSError as exc:
        return f"unreadable: {exc}"
    faults = {
        "changed": [rel for rel in expected if rel in found and found[rel] != expected[rel]],
        "missing": [rel for rel in expected if rel not in found],
        "extra": [rel for rel in found if rel not in expected],
    }
    for name, file in PICKLES.items():  # the catalogues and results files are checked with their tree
        if name in manifest:
            try:
                if hashlib.sha256((slot / file).read_bytes()).hexdigest() != manifest[name]:
                    faults["changed"].append(file)
            except OSError:
                faults["missing"].append(file)
    named = [f"{kind}: {_names(rels)}" for kind, rels in faults.items() if rels]
    return "; ".join(named) or None


def _names(rels: list[str], shown: int = 3) -> str:
    more = len(rels) - shown
    return ", ".join(sorted(rels)[:shown]) + (f" and {more} more" if more > 0 else "")
