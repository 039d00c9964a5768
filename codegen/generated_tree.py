"""The generated/ tree: atomic installation of a new tree, recovery after an interruption, comparison.

Kept free of SymPy so that a cached run can check or install a tree in well under a second.
"""
from __future__ import annotations

import filecmp
import os
import shutil
import tempfile
from pathlib import Path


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


def recover(root: Path) -> None:
    """Undo an interrupted two-step swap: generated/ missing but its previous tree set aside."""
    target = root / "generated"
    aside = sorted(root.glob(".generated-old-*"))
    if not target.exists() and aside:
        os.replace(aside[-1], target)
        aside = aside[:-1]
    for d in aside + sorted(root.glob(".generated-new-*")):
        shutil.rmtree(d, ignore_errors=True)


def install(root: Path, tree: Path) -> None:
    """Make `tree` (a directory beside generated/) the new generated/, atomically."""
    target = root / "generated"
    if not target.exists():
        os.replace(tree, target)
        return
    if _exchange(tree, target):
        shutil.rmtree(tree, ignore_errors=True)  # now holds the previous tree
        return
    old = root / (".generated-old-" + tree.name.rsplit("-", 1)[-1])
    os.replace(target, old)
    os.replace(tree, target)  # an interruption between the two renames is undone by recover()
    shutil.rmtree(old, ignore_errors=True)


def new_tree(root: Path) -> Path:
    return Path(tempfile.mkdtemp(prefix=".generated-new-", dir=root))


def compare_trees(fresh: Path, target: Path) -> list[str]:
    """Files that differ between a freshly generated tree and generated/, each named."""
    have = {p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file()} if target.exists() else set()
    new = {p.relative_to(fresh).as_posix() for p in fresh.rglob("*") if p.is_file()}
    problems = []
    for rel in sorted(new | have):
        if rel not in have:
            problems.append(f"missing: generated/{rel}")
        elif rel not in new:
            problems.append(f"extra: generated/{rel}")
        elif not filecmp.cmp(fresh / rel, target / rel, shallow=False):
            problems.append(f"stale: generated/{rel}")
    return problems
