"""The regenerate pipeline: derive and verify, then let each backend write its part of generated/.

A backend registers an emitter `emit(out_dir, ctx, **needed) -> result` under a name, with the names of
the emitters whose results it needs (`@emitter("python", needs=("c",))`): the pipeline runs an emitter
after those it needs and passes it their results by name (the C library's interfaces and headers, the
directory of the CasADi functions), so no emitter looks for another's files. Each writes only below
out_dir/<its name>. generated/ is replaced atomically: the new tree is written beside it and
swapped in only when every backend succeeded.
"""
from __future__ import annotations

import pkgutil
import shutil
from dataclasses import dataclass, field
from importlib import import_module
from pathlib import Path
from typing import Any, Callable

from flapsym.derivation import papers
from flapsym.derivation.catalogue import Catalogue

from .generated_tree import install, new_tree


class VerificationFailed(RuntimeError):
    """A derived result failed one of its checks: nothing is written."""


@dataclass
class Context:
    catalogues: dict[str, Catalogue]
    vehicles: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Emitter:
    name: str
    emit: Callable[..., Any]
    needs: tuple[str, ...] = ()
    kept: bool = False  # its result is cached with the tree: a job of some emitters takes it, not a rerun
    tools: tuple[tuple[str, str], ...] = ()  # (program on PATH, the Debian packages that install it)


EMITTERS: dict[str, Emitter] = {}


def emitter(name: str, needs: tuple[str, ...] = (), kept: bool = False,
            tools: dict[str, str] | None = None) -> Callable:
    """Register `emit` under `name`; `tools`: the programs it runs, each with the Debian packages that
    install it (the job asks for them before deriving; their versions are part of the cache key)."""
    def register(fn: Callable) -> Callable:
        if name in EMITTERS:
            raise ValueError(f"emitter {name} registered twice")
        EMITTERS[name] = Emitter(name, fn, tuple(needs), kept, tuple(sorted((tools or {}).items())))
        return fn

    return register


class ToolMissing(RuntimeError):
    """A program an emitter runs is not on PATH: nothing is derived or written."""


def require_tools(only: tuple[str, ...] | None = None, given: dict[str, Any] | None = None) -> None:
    """Raise ToolMissing naming every program the emitters of a job (all, or `only` and what they need
    that is not given) run and PATH lacks, with the packages to install."""
    load_backends()
    wanted = set(EMITTERS) if only is None else _wanted(only, given or {})
    missing = {program: packages for name in sorted(wanted) for program, packages in EMITTERS[name].tools
               if shutil.which(program) is None}
    if missing:
        users = sorted(name for name in wanted if any(p in missing for p, _ in EMITTERS[name].tools))
        packages = " ".join(dict.fromkeys(" ".join(missing.values()).split()))
        raise ToolMissing(f"{', '.join(sorted(missing))} not found on PATH, which the {', '.join(users)} "
                          f"backend{'s' if len(users) > 1 else ''} run{'' if len(users) > 1 else 's'} "
                          f"(Debian: apt-get install {packages})")


def program_versions() -> dict[str, str]:
    """Each emitter's programs' first line of `--version` (or "absent"): what the cache key pins of them."""
    import subprocess

    load_backends()
    out = {}
    for program in sorted({p for e in EMITTERS.values() for p, _ in e.tools}):
        path = shutil.which(program)
        if path is None:
            out[program] = "absent"
            continue
        done = subprocess.run([path, "--version"], capture_output=True, text=True)
        lines = (done.stdout or done.stderr).splitlines()
        out[program] = lines[0].strip() if lines else f"exit {done.returncode}"
    return out


def kept_results(results: dict[str, Any]) -> dict[str, Any]:
    """The results of the emitters that keep theirs (Emitter.kept), for the cache."""
    return {name: value for name, value in (results or {}).items() if name in EMITTERS and EMITTERS[name].kept}


def emitters() -> list[Emitter]:
    """The emitters in the order they run: each after every emitter it needs; among those that may run
    at the same point, by the length of their chain of needs, then by name (whatever order their modules
    were imported in)."""
    depth: dict[str, int] = {}

    def chain(name: str, seen: tuple[str, ...] = ()) -> int:
        if name in seen:
            raise ValueError(f"emitters need each other: {' -> '.join(seen + (name,))}")
        if name not in EMITTERS:
            raise ValueError(f"emitter {seen[-1]} needs {name}, which no backend registers")
        if name not in depth:
            depth[name] = 1 + max((chain(n, seen + (name,)) for n in EMITTERS[name].needs), default=-1)
        return depth[name]

    return sorted(EMITTERS.values(), key=lambda e: (chain(e.name), e.name))


def write_text(path: Path, text: str) -> None:
    """Write with LF line endings and a trailing newline, creating parent directories."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not text.endswith("\n"):
        text += "\n"
    path.write_bytes(text.encode("utf-8"))


def load_backends() -> None:
    """Import every backend (each folder of codegen/backends/), so that each registers its emitter."""
    from . import backends

    for module in pkgutil.iter_modules(backends.__path__):
        import_module(f"{backends.__name__}.{module.name}")


def verify(selected: list[str] | None = None, progress: Callable[[str], None] | None = None) -> dict[str, Catalogue]:
    cats = {}
    for paper in selected or papers.names():
        if progress:
            progress(f"deriving and verifying {paper}")
        cats[paper] = papers.build(paper)
    return cats


def generate_into(out: Path, ctx: Context, progress: Callable[[str], None] | None = None,
                  only: tuple[str, ...] | None = None, given: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run every emitter into out (or those in `only` and what they need, in turn, that `given` has not);
    each one's result by name."""
    load_backends()
    results: dict[str, Any] = dict(given or {})
    ran: dict[str, Any] = {}
    wanted = None if only is None else _wanted(only, results)
    for e in emitters():
        if wanted is not None and e.name not in wanted:  # given: taken, not run again
            continue
        missing = [n for n in e.needs if n not in results]
        if missing:
            raise ValueError(f"emitter {e.name} needs {', '.join(missing)}, which this run neither emits nor is given")
        if progress:
            progress(f"emitting {e.name}")
        results[e.name] = ran[e.name] = e.emit(out, ctx, **{n: results[n] for n in e.needs})
    return ran


def _wanted(only: tuple[str, ...], given: dict[str, Any]) -> set[str]:
    """The emitters in `only` and, in turn, those they need: each unless its result is given."""
    wanted: set[str] = set()
    stack = list(only)
    while stack:
        name = stack.pop()
        if name in wanted or name in given:
            continue
        if name not in EMITTERS:
            raise ValueError(f"no backend registers an emitter {name}")
        wanted.add(name)
        stack.extend(EMITTERS[name].needs)
    return wanted


def check_verified(ctx: Context) -> None:
    failed = [f"{p}:{e.id}" for p, c in ctx.catalogues.items() for e in c.failed]
    if failed:
        raise VerificationFailed("verification failed, generated/ left as it was: " + ", ".join(failed))


def regenerate(target: Path, ctx: Context, progress: Callable[[str], None] | None = None,
               on_generated: Callable[[Path, dict], None] | None = None) -> Path:
    """Write a fresh tree beside target (generated/) and swap it in; on any failure the old tree stays.
    `on_generated(tree, results)` sees the finished tree and the kept emitters' results before the tree is
    installed (the cache copies them)."""
    check_verified(ctx)
    tmp = new_tree(target)
    try:
        results = generate_into(tmp, ctx, progress)
        if on_generated is not None:
            on_generated(tmp, kept_results(results))
        install(target, tmp)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return target


