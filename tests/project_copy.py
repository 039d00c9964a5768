"""Copies of the project for tests that write (the checkout's generated/ is never touched), and the CLI
run in one: as it is, or with its derivation stubbed (cli_stub.py) where a test needs no real one."""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
IGNORED = shutil.ignore_patterns(".venv", ".git", ".flapsym-cache", "build", "__pycache__", ".hypothesis",
                                 ".pytest_cache", ".generated-*", "*.egg-info")


def copy_project(dest: Path, source: Path = ROOT) -> Path:
    shutil.copytree(source, dest, ignore=IGNORED)
    return dest


# cli_stub.py's text, for `python -c`: the flapsym imported is then the working directory's (see cli_stub.py)
CLI_STUB = (Path(__file__).with_name("cli_stub.py")).read_text()


def stubbed_cli(*args: str, tree: Path = ROOT / "generated", hold: Path | str = "") -> list[str]:
    """The command line of `flapsym ARGS...` with the derivation stubbed to write `tree` (by default the
    committed generated/) in an instant, or to hold half-way until `hold` exists (cli_stub.py, mode tree).
    For the lock, cache and atomicity tests, which need a run of the CLI but no real derivation."""
    return [sys.executable, "-c", CLI_STUB, "tree", str(tree), str(hold), *args]


def run_stubbed(project: Path, *args: str, **kw) -> subprocess.CompletedProcess:
    """`flapsym ARGS...` in project, its derivation stubbed (stubbed_cli)."""
    return subprocess.run(stubbed_cli(*args), cwd=project, capture_output=True, text=True, **kw)


def tree_files(tree: Path) -> dict[str, bytes]:
    return {p.relative_to(tree).as_posix(): p.read_bytes() for p in sorted(tree.rglob("*")) if p.is_file()}
