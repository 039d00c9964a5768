"""The generated/ tree: atomic installation of a new tree, recovery after an interruption, comparison,
and the lock that keeps two runs in one checkout from writing it at once.

Kept free of SymPy so that a cached run can check or install a tree in well under a second.
"""
from __future__ import annotations

import contextlib
import fcntl
import filecmp
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Iterator


def _exchange(a: Path, b: Path) -> bool:
    """Swap two directories in one step (Linux renameat2 RENAME_EXCHANGE); False where unsupported."""
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    return fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0


def recover(target: Path) -> None:
    """Undo an interrupted two-step swap: the output tree (generated/) missing but its previous tree set
    aside beside it."""
    root = target.parent
    aside = sorted(root.glob(f".{target.name}-old-*"))
    if not target.exists() and aside:
        os.replace(aside[-1], target)
        aside = aside[:-1]
    for d in aside + sorted(root.glob(f".{target.name}-new-*")):
        shutil.rmtree(d, ignore_errors=True)


def install(target: Path, tree: Path) -> None:
    """Make `tree` (a directory beside target, from new_tree) the new target, atomically, its directories
    and files with the modes that mkdir and a new file get under the user's umask (a temporary tree is
    mkdtemp's 0700, and a cached one keeps the modes of the run that filled the cache)."""
    apply_umask(tree)
    if not target.exists():
        os.replace(tree, target)
        return
    if _exchange(tree, target):
        shutil.rmtree(tree, ignore_errors=True)  # now holds the previous tree
        return
    old = target.parent / (f".{target.name}-old-" + tree.name.rsplit("-", 1)[-1])
    os.replace(target, old)
    os.replace(tree, target)  # an interruption between the two renames is undone by recover()
    shutil.rmtree(old, ignore_errors=True)


def new_tree(target: Path) -> Path:
    """A private (0700) directory beside target (on its file system, so the swap is a rename);
    install() gives it the umask's mode."""
    target.parent.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f".{target.name}-new-", dir=target.parent))


def apply_umask(tree: Path) -> None:
    mask = current_umask()
    for path in [tree, *tree.rglob("*")]:
        if not path.is_symlink():
            path.chmod((0o777 if path.is_dir() else 0o666) & ~mask)


def current_umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _take(handle, mode: int) -> None:
    """flock(handle, mode), saying who holds the lock when it has to wait for them."""
    try:
        fcntl.flock(handle, mode | fcntl.LOCK_NB)
    except BlockingIOError:
        handle.seek(0)
        holder = handle.read().strip()  # a writer's name; a run that writes nothing leaves none
        who = (f"{holder} is writing with this cache" if holder
               else "another run (a --check or a report) holds this cache")
        print(f"flapsym: {who}; waiting for it to finish", file=sys.stderr, flush=True)
        fcntl.flock(handle, mode)


@contextlib.contextmanager
def locked(lock_dir: Path, what: str = "flapsym regenerate") -> Iterator[None]:
    """Hold an advisory lock on the cache directory for the whole run; a second run sharing that cache
    says that it waits, then waits for the first to finish (the lock dies with its process)."""
    lock_dir.mkdir(parents=True, exist_ok=True)
    with open(lock_dir / "lock", "a+") as handle:
        _take(handle, fcntl.LOCK_EX)
        handle.seek(0)
        handle.truncate()
        handle.write(f"{what} (pid {os.getpid()})")
        handle.flush()
        try:
            yield
        finally:
            handle.seek(0)
            handle.truncate()
            fcntl.flock(handle, fcntl.LOCK_UN)


@contextlib.contextmanager
def held(lock_dir: Path, shared: bool) -> Iterator[None]:
    """The same lock for a run that writes nothing of the cache: the lock file opened read-only, never
    created and never written (a --check shares it with other readers; a report, which writes only its
    own tree, holds it alone). Without a lock file no run has written this cache: there is no one to wait for."""
    try:
        handle = open(lock_dir / "lock")
    except FileNotFoundError:
        yield
        return
    with handle:  # the lock is released when the file is closed
        _take(handle, fcntl.LOCK_SH if shared else fcntl.LOCK_EX)
        yield


def compare_trees(fresh: Path, target: Path, label: str = "generated") -> list[str]:
    """Files that differ between a freshly generated tree and the target tree, each named as label/path."""
    have = {p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file()} if target.exists() else set()
    new = {p.relative_to(fresh).as_posix() for p in fresh.rglob("*") if p.is_file()}
    problems = []
    for rel in sorted(new | have):
        if rel not in have:
            problems.append(f"missing: {label}/{rel}")
        elif rel not in new:
            problems.append(f"extra: {label}/{rel}")
        elif not filecmp.cmp(fresh / rel, target / rel, shallow=False):
            problems.append(f"stale: {label}/{rel}")
    return problems


def first_difference(fresh: Path, committed: Path, width: int = 110) -> str:
    """Where a stale file first differs from the fresh one: the line of a text file (both versions
    shown, cut to `width`), the byte offset of a binary one."""
    new, old = fresh.read_bytes(), committed.read_bytes()
    try:
        new_lines, old_lines = new.decode("utf-8").splitlines(), old.decode("utf-8").splitlines()
    except UnicodeDecodeError:
        at = next((i for i, (a, b) in enumerate(zip(new, old)) if a != b), min(len(new), len(old)))
        return f"binary; first differing byte at offset {at} ({len(old)} bytes committed, {len(new)} fresh)"
    for i in range(max(len(new_lines), len(old_lines))):
        a = new_lines[i] if i < len(new_lines) else "<end of file>"
        b = old_lines[i] if i < len(old_lines) else "<end of file>"
        if a != b:
            cut = lambda s: s if len(s) <= width else s[: width - 3] + "..."  # noqa: E731
            return f"line {i + 1}:\n      committed: {cut(b.strip())}\n      fresh:     {cut(a.strip())}"
    return "line endings or the final newline"
