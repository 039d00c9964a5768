"""The regenerate pipeline: derive and verify, then let each backend write its part of generated/.

Backends are plain functions `emit(out_dir: Path, ctx: Context) -> None` registered in EMITTERS; each
writes only below its own subdirectory of out_dir. generated/ is replaced atomically: the new tree is
written beside it and swapped in only when every backend succeeded.
"""
from __future__ import annotations

import filecmp
import json
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from derivation import papers
from derivation.catalogue import Catalogue


class VerificationFailed(RuntimeError):
    """A derived result failed one of its checks: nothing is written."""


@dataclass
class Context:
    catalogues: dict[str, Catalogue]
    vehicles: dict = field(default_factory=dict)


Emitter = Callable[[Path, Context], None]
EMITTERS: list[tuple[str, Emitter]] = []


def emitter(name: str) -> Callable[[Emitter], Emitter]:
    def register(fn: Emitter) -> Emitter:
        if any(n == name for n, _ in EMITTERS):
            raise ValueError(f"emitter {name} registered twice")
        EMITTERS.append((name, fn))
        return fn

    return register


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

    for module in ("codegen.c", "codegen.casadi_backend", "codegen.report"):
        try:
            import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name and module.startswith(exc.name):
                continue
            raise


def verify(selected: list[str] | None = None, progress: Callable[[str], None] | None = None) -> dict[str, Catalogue]:
    cats = {}
    for paper in selected or papers.available():
        if progress:
            progress(f"deriving and verifying {paper}")
        cats[paper] = papers.build(paper)
    return cats


def generate_into(out: Path, ctx: Context, progress: Callable[[str], None] | None = None) -> None:
    load_backends()
    for name, fn in EMITTERS:
        if progress:
            progress(f"emitting {name}")
        fn(out, ctx)


def regenerate(root: Path, ctx: Context, progress: Callable[[str], None] | None = None) -> None:
    """Write a fresh tree beside root/generated and swap it in; on any failure the old tree stays."""
    failed = [f"{p}:{e.id}" for p, c in ctx.catalogues.items() for e in c.failed]
    if failed:
        raise VerificationFailed("verification failed: " + ", ".join(failed))
    target = root / "generated"
    tmp = Path(tempfile.mkdtemp(prefix=".generated-new-", dir=root))
    try:
        generate_into(tmp, ctx, progress)
        old = None
        if target.exists():
            old = Path(tempfile.mkdtemp(prefix=".generated-old-", dir=root))
            os.rmdir(old)
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def stale_files(root: Path, ctx: Context, progress: Callable[[str], None] | None = None) -> list[str]:
    """Generate into a temporary directory and list files that differ from, or are missing in, generated/."""
    target = root / "generated"
    with tempfile.TemporaryDirectory(prefix=".generated-check-", dir=root) as tmp:
        generate_into(Path(tmp), ctx, progress)
        fresh = {p.relative_to(tmp).as_posix() for p in Path(tmp).rglob("*") if p.is_file()}
        have = {p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file()} if target.exists() else set()
        problems = []
        for rel in sorted(fresh | have):
            if rel not in have:
                problems.append(f"missing: generated/{rel}")
            elif rel not in fresh:
                problems.append(f"extra: generated/{rel}")
            elif not filecmp.cmp(Path(tmp) / rel, target / rel, shallow=False):
                problems.append(f"stale: generated/{rel}")
        return problems
