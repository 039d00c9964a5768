"""The regenerate pipeline: derive and verify, then let each backend write its part of generated/.

Backends are plain functions `emit(out_dir: Path, ctx: Context) -> None` registered in EMITTERS; each
writes only below its own subdirectory of out_dir. generated/ is replaced atomically: the new tree is
written beside it and swapped in only when every backend succeeded.
"""
from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from flapsym.derivation import papers
from flapsym.derivation.catalogue import Catalogue

from .generated_tree import install, new_tree


class VerificationFailed(RuntimeError):
    """A derived result failed one of its checks: nothing is written."""


@dataclass
class Context:
    catalogues: dict[str, Catalogue]
    vehicles: dict = field(default_factory=dict)


Emitter = Callable[[Path, Context], None]
EMITTERS: list[tuple[str, Emitter]] = []
LAST: set[str] = set()  # emitters that read what the others wrote (the report flies the CasADi functions)


def emitter(name: str, last: bool = False) -> Callable[[Emitter], Emitter]:
    def register(fn: Emitter) -> Emitter:
        if any(n == name for n, _ in EMITTERS):
            raise ValueError(f"emitter {name} registered twice")
        EMITTERS.append((name, fn))
        if last:
            LAST.add(name)
        return fn

    return register


def emitters() -> list[tuple[str, Emitter]]:
    """The emitters in the order they run: as registered, those marked `last` after the others (whatever
    order their modules were imported in)."""
    return sorted(EMITTERS, key=lambda e: e[0] in LAST)


def write_text(path: Path, text: str) -> None:
    """Write with LF line endings and a trailing newline, creating parent directories."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not text.endswith("\n"):
        text += "\n"
    path.write_bytes(text.encode("utf-8"))


@emitter("catalogue")
def emit_catalogue(out: Path, ctx: Context) -> None:
    for paper, cat in sorted(ctx.catalogues.items()):
        write_text(out / "catalogue" / f"{paper}.json", json.dumps(cat.to_json(), indent=2, sort_keys=False))


def load_backends() -> None:
    """Import the optional backends so that they register their emitters."""
    from importlib import import_module

    for module in ("flapsym.codegen.backends.vehicles", "flapsym.codegen.backends.c", "flapsym.codegen.backends.casadi",
                   "flapsym.codegen.backends.python", "flapsym.codegen.backends.report"):
        try:
            import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name and module.startswith(exc.name):
                continue
            raise


def verify(selected: list[str] | None = None, progress: Callable[[str], None] | None = None) -> dict[str, Catalogue]:
    cats = {}
    for paper in selected or papers.names():
        if progress:
            progress(f"deriving and verifying {paper}")
        cats[paper] = papers.build(paper)
    return cats


def generate_into(out: Path, ctx: Context, progress: Callable[[str], None] | None = None) -> None:
    load_backends()
    for name, fn in emitters():
        if progress:
            progress(f"emitting {name}")
        fn(out, ctx)


def check_verified(ctx: Context) -> None:
    failed = [f"{p}:{e.id}" for p, c in ctx.catalogues.items() for e in c.failed]
    if failed:
        raise VerificationFailed("verification failed, generated/ left as it was: " + ", ".join(failed))


def regenerate(target: Path, ctx: Context, progress: Callable[[str], None] | None = None,
               on_generated: Callable[[Path], None] | None = None) -> Path:
    """Write a fresh tree beside target (generated/) and swap it in; on any failure the old tree stays.
    `on_generated(tree)` sees the finished tree before it is installed (the cache copies it)."""
    check_verified(ctx)
    tmp = new_tree(target)
    try:
        generate_into(tmp, ctx, progress)
        if on_generated is not None:
            on_generated(tmp)
        install(target, tmp)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return target


