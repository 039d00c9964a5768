"""Copies of the project for tests that write (the checkout's generated/ is never touched), and the CLI
run in one."""
from __future__ import annotations

import os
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


def run(project: Path, *args: str, seed: str = "0", **kw) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONHASHSEED=seed)
    return subprocess.run([sys.executable, "-m", "flapsym.cli.main", *args], cwd=project, env=env,
                          capture_output=True, text=True, **kw)


# cli_stub.py's text, for `python -c`: the flapsym imported is then the working directory's (see cli_stub.py)
CLI_STUB = (Path(__file__).with_name("cli_stub.py")).read_text()


def tree_files(tree: Path) -> dict[str, bytes]:
    return {p.relative_to(tree).as_posix(): p.read_bytes() for p in sorted(tree.rglob("*")) if p.is_file()}
