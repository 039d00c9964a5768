"""The job `flapsym regenerate`, `regenerate --check` and `flapsym report` share: load the vehicle files,
derive and verify (or take the cached tree whose inputs hash alike, or for some emitters only the
catalogues cached with it), emit into a new tree, then compare it with the target (--check) or install it
atomically (the whole tree, or only the emitters' own subdirectories when the job runs some of them).
The command line only parses and prints.

What each writes: a regenerate, the target (its new tree made beside it, for the swap) and the cache; a
--check, nothing (its tree is made in the system's temporary directory), unless asked to keep what it
derived in the cache; a job of some emitters, only below the target.
"""
from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from flapsym.runtime.vehicle_files import VehicleError, default_files, load_all

from . import cache, pipeline
from .generated_tree import compare_trees, first_difference, install, new_tree, recover


@dataclass
class Outcome:
    """What a job did: `status` ok, stale (--check found differences), verification_failed, bad_input or
    missing_tool (a program an emitter runs is not on PATH: nothing derived or written)."""
    status: str = "ok"
    cache: str = "off"  # hit, miss or off
    key: str | None = None  # the inputs' cache key, when the cache is used
    problems: list[str] = field(default_factory=list)  # stale, missing and extra files, named by label
    differences: dict[str, str] = field(default_factory=dict)  # a stale file -> where it first differs
    papers: dict | None = None  # per model: entries, errata, failed (when it derived)
    error: str = ""
    tree: Path | None = None  # what was written: the target, or its subdirectory


def summary(cats) -> dict:
    return {p: {"entries": len(c.entries), "errata": [e.id for e in c.errata], "failed": [e.id for e in c.failed]}
            for p, c in cats.items()}


def run(target: Path, vehicle_files: list[Path] | None = None, *, check: bool = False,
        fill_cache: bool | None = None,
        cache_root: Path | None = None, label: str = "generated", only: tuple[str, ...] | None = None,
        given: dict[str, Any] | None = None, papers: list[str] | None = None,
        progress: Callable[[str], None] | None = None) -> Outcome:
    """The job on `target` (a generated/ tree). `vehicle_files` default to the shipped ones and each
    model's own; `cache_root` None derives without the cache. `only` runs just those emitters (and what
    they need that `given` has not, which are not installed) and installs just their subdirectories, from the catalogues cached with the whole
    tree when there are some (the cache stores whole trees only).
    `papers` derives only those models (a tree of theirs alone, with their vehicle files).
    `fill_cache` stores a derivation of the whole tree in the cache (default: unless `check`)."""
    progress = progress or (lambda message: None)
    out = Outcome()
    if not check:  # a check reports an interrupted swap's tree as it finds it; the next regenerate recovers it
        recover(target)
    files = list(vehicle_files) if vehicle_files else default_files()
    try:
        vehicles = load_all(files)
    except VehicleError as exc:
        return Outcome(status="bad_input", error=str(exc))
    if papers:
        vehicles = {k: v for k, v in vehicles.items() if v.paper in papers}
        files = [f for f in files if f.stem in vehicles]
    use_cache = cache_root is not None
    writes_cache = use_cache and only is None and (not check if fill_cache is None else fill_cache)
    options = {"vehicles": [f.name for f in files], **({"papers": sorted(papers)} if papers else {})}
    key = cache.input_key(files, options) if use_cache else None
    cached = cache.lookup(cache_root, key, repair=writes_cache) if use_cache else None
    out.cache = "off" if not use_cache else ("hit" if cached is not None else "miss")
    out.key = key

    def compare(fresh: Path) -> list[str]:
        found = compare_trees(fresh, target, label)
        for problem in found:
            kind, _, name = problem.partition(": ")
            if kind == "stale":
                rel = Path(name).relative_to(label)
                out.differences[name] = first_difference(fresh / rel, target / rel)
        return found

    if cached is not None and only is None:
        progress("inputs unchanged: using the cached tree")
        out.problems = compare(cached)
        if out.problems and not check:
            progress("installing the cached tree")
            tmp = new_tree(target)
            try:
                shutil.copytree(cached, tmp, dirs_exist_ok=True)
                install(target, tmp)
            finally:
                shutil.rmtree(tmp, ignore_errors=True)
            out.problems = []
        return _finish(out, check, target)

    try:  # before the derivation: a program an emitter runs is missing
        pipeline.require_tools(only, given)
    except pipeline.ToolMissing as exc:
        return Outcome(status="missing_tool", cache=out.cache, error=str(exc))
    cats = cache.catalogues(cache_root, key) if cached is not None else None
    if cats is not None:
        progress("inputs unchanged: emitting from the cached catalogues")
    else:
        cats = pipeline.verify(sorted(papers) if papers else None, progress=progress)
    out.papers = summary(cats)
    ctx = pipeline.Context(catalogues=cats, vehicles=vehicles)
    try:
        pipeline.check_verified(ctx)
    except pipeline.VerificationFailed as exc:
        return Outcome(status="verification_failed", cache=out.cache, papers=out.papers, error=str(exc))
    store = ((lambda tree, results: cache.store(cache_root, key, tree, cats, results))
             if writes_cache and cached is None else None)
    if only is not None and cached is not None:  # the kept emitters' results of the same inputs: not rerun
        given = {**(cache.results(cache_root, key) or {}), **(given or {})}
    try:
        if not check and only is None:
            pipeline.regenerate(target, ctx, progress=progress, on_generated=store)
        else:
            _partial(out, target, ctx, check, only, given, store, compare, label, progress)
    except VehicleError as exc:  # a vehicle value the C library folded for it cannot take
        return Outcome(status="bad_input", cache=out.cache, papers=out.papers, error=str(exc))
    return _finish(out, check, target)


def _partial(out: Outcome, target: Path, ctx, check: bool, only, given, store, compare, label: str, progress) -> None:
    """--check (the whole tree or only some emitters'), or an install of only some emitters' parts."""
    if check:
        tmp = Path(tempfile.mkdtemp(prefix="flapsym-check-"))
    else:  # built inside the target, whose subdirectories its parts replace (a rename on one file system)
        target.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".parts-new-", dir=target))
    try:
        ran = pipeline.generate_into(tmp, ctx, progress=progress, only=only, given=given)
        # the parts of the emitters asked for (those run only for what they need are not installed);
        # some write no part (stability)
        written = [name for name in ran or () if (only is None or name in only) and (tmp / name).exists()]
        if store is not None:
            store(tmp, pipeline.kept_results(ran))
        if check:
            out.problems = compare(tmp) if only is None else [
                p for name in written for p in compare_trees(tmp / name, target / name, f"{label}/{name}")]
        else:
            for name in written:  # each emitter wrote below tmp/<its name>
                (target / name).parent.mkdir(parents=True, exist_ok=True)
                install(target / name, tmp / name)
            out.tree = target / next(iter(written)) if len(written) == 1 else target
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _finish(out: Outcome, check: bool, target: Path) -> Outcome:
    out.status = "stale" if check and out.problems else "ok"
    out.tree = out.tree or target
    return out
