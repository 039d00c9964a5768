"""`make setup` sets the environment up again when what builds flapsym._native changes content, and only
then: a regenerate that rewrites generated/ with the same bytes (new times) reinstalls nothing."""
from __future__ import annotations

import os
import shutil
import subprocess

from project_copy import ROOT


def test_setup_follows_content_not_times(tmp_path):
    make = shutil.which("make")
    assert make, "make is needed by the README's quick start"
    inputs = subprocess.run([make, "-s", "-C", str(ROOT), "--eval", "show: ; @echo $(SETUP_INPUTS)", "show"],
                            capture_output=True, text=True, check=True).stdout.split()
    assert {"pyproject.toml", "generated/python/points.h", "generated/c/src/doman2009.c"} <= set(inputs)
    for rel in ["Makefile", *inputs]:
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, tmp_path / rel)
    # a set-up environment, and a set-up step that only says it ran (it must not install anything here)
    (tmp_path / ".venv" / "bin").mkdir(parents=True)
    (tmp_path / ".venv" / "bin" / "python").write_text("#!/bin/sh\n")
    (tmp_path / ".venv" / "bin" / "python").chmod(0o755)
    (tmp_path / "scripts").mkdir()
    (tmp_path / "scripts" / "build-tools.sh").write_text("echo setting up; exit 1\n")
    digest = subprocess.run([make, "-s", "setup-digest"], cwd=tmp_path, capture_output=True, text=True, check=True)
    (tmp_path / ".venv" / ".installed").write_text(digest.stdout)

    def setup() -> subprocess.CompletedProcess:
        return subprocess.run([make, "-s", "setup", "PYTHON=false"], cwd=tmp_path, capture_output=True, text=True)

    for rel in inputs:  # every file rewritten with the same bytes, a minute later
        os.utime(tmp_path / rel, (os.stat(tmp_path / rel).st_atime + 60,) * 2)
    same = setup()
    assert (same.returncode, same.stdout, same.stderr) == (0, "", "")
    with open(tmp_path / "generated" / "python" / "points.h", "a") as header:
        header.write("/* changed */\n")
    changed = setup()
    assert changed.returncode != 0 and "setting up" in changed.stdout
