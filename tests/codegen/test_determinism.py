"""Regeneration elsewhere: a cold run under another machine's floating-point paths writes the committed
tree, and two runs at once in one checkout take turns. Each test works in its own copy of the project
(a file of its own, so the test runner can run the other machine's cold run beside the session's)."""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import time

from project_copy import copy_project, stubbed_cli, tree_files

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
    """Two regenerate processes in one checkout (the CLI's own lock and cache; the derivation stubbed to
    write the committed tree, the first run held half-way through writing until the second says it waits):
    the second says it waits, then finds the first's cached tree; generated/ and the cache end whole and no
    temporary tree is left."""
    proj = copy_project(tmp_path / "two")
    committed = tree_files(proj / "generated")
    release = tmp_path / "release-the-first"
    first = subprocess.Popen(stubbed_cli("regenerate", "--quiet", hold=release), cwd=proj,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lock = proj / ".flapsym-cache" / "lock"
    deadline = time.monotonic() + 120
    while not (lock.exists() and "pid" in lock.read_text()) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert first.poll() is None, "the first run ended before the second started"
    started = subprocess.Popen(stubbed_cli("regenerate", "--json"), cwd=proj,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    said = ""  # the second's stderr up to its line that it waits (or to its end); then the first goes on
    while line := started.stderr.readline():
        said += line
        if "waiting" in line:
            break
    release.touch()
    out, err = started.communicate(timeout=1200)
    second = subprocess.CompletedProcess(started.args, started.returncode, out, said + err)
    assert first.wait(timeout=1200) == 0, first.stderr.read()
    assert second.returncode == 0, second.stderr
    assert f"(pid {first.pid}) is writing with this cache; waiting" in second.stderr
    assert json.loads(second.stdout)["cache"] == "hit"
    assert tree_files(proj / "generated") == committed
    assert not list(proj.glob(".generated-*"))
    slots = list((proj / ".flapsym-cache" / "regenerate").iterdir())
    assert slots and all(cache.lookup(proj / ".flapsym-cache", slot.name) for slot in slots)  # each matches its manifest
