"""Regeneration elsewhere: a cold run under another machine's floating-point paths writes the committed
tree, and two runs at once in one checkout take turns. Each test works in its own copy of the project
(a file of its own, so the test runner can run it beside test_cli's cold runs)."""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import time

from project_copy import copy_project, tree_files

from flapsym.codegen import cache


def other_machine() -> dict[str, str]:
    """An environment whose floating-point paths differ as another machine's would: NumPy's SIMD kernels
    above the baseline switched off, OpenBLAS on another kernel and thread count, another hash seed."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", PYTHONHASHSEED="97")
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # NumPy without runtime dispatch
        __cpu_dispatch__, __cpu_features__ = [], {}
    disabled = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    if disabled:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(disabled)
    if platform.machine() in ("x86_64", "AMD64"):
        env["OPENBLAS_CORETYPE"] = "Sandybridge"
    env.pop("OPENBLAS_L2_SIZE", None)
    return env


def test_another_machines_regeneration_equals_the_committed_tree(tmp_path):
    """A cold regeneration with other SIMD kernels, another BLAS kernel and thread count and another hash
    seed writes exactly the committed generated/ (what differs between machines is never committed)."""
    copy = copy_project(tmp_path / "other")
    result = subprocess.run([sys.executable, "-m", "flapsym.cli.main", "regenerate", "--check", "--no-cache"], cwd=copy,
                            env=other_machine(), capture_output=True, text=True, timeout=1200)
    assert result.returncode == 0, result.stdout + result.stderr


def test_two_runs_at_once_take_turns(tmp_path):
    """Two real regenerate processes in one checkout: the second says it waits, then finds the first's
    cached tree; generated/ and the cache end whole and no temporary tree is left."""
    proj = copy_project(tmp_path / "two")
    committed = tree_files(proj / "generated")
    first = subprocess.Popen([sys.executable, "-m", "flapsym.cli.main", "regenerate", "--quiet"], cwd=proj,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lock = proj / ".flapsym-cache" / "lock"
    deadline = time.monotonic() + 120
    while not (lock.exists() and "pid" in lock.read_text()) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert first.poll() is None, "the first run ended before the second started"
    second = subprocess.run([sys.executable, "-m", "flapsym.cli.main", "regenerate", "--json"], cwd=proj,
                            capture_output=True, text=True, timeout=1200)
    assert first.wait(timeout=1200) == 0, first.stderr.read()
    assert second.returncode == 0, second.stderr
    assert f"(pid {first.pid}) is writing with this cache; waiting" in second.stderr
    assert json.loads(second.stdout)["cache"] == "hit"
    assert tree_files(proj / "generated") == committed
    assert not list(proj.glob(".generated-*"))
    slots = list((proj / ".flapsym-cache" / "regenerate").iterdir())
    assert slots and all(cache.lookup(proj / ".flapsym-cache", slot.name) for slot in slots)  # each matches its manifest
