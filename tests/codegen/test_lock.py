"""Two regenerate processes at once in one checkout take turns (the CLI's lock over the cache and the tree).
(That a cold run under another machine's floating-point paths writes the committed tree is
test_install.py's: the wheel regenerates under them.)"""
from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest

from project_copy import copy_project, stubbed_cli, tree_files

from flapsym.codegen import cache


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


# A process that takes the lock as `mode` says (locked: a writer; shared/alone: held) and holds it until
# the file `release` exists: the lock's sides, without a run of the CLI.
HOLDER = """
import os, sys, time
from pathlib import Path
from flapsym.codegen.generated_tree import held, locked
mode, cache_dir, release = sys.argv[1:]
lock = locked(Path(cache_dir)) if mode == "locked" else held(Path(cache_dir), shared=mode == "shared")
with lock:
    print("holding", flush=True)
    while not os.path.exists(release):
        time.sleep(0.02)
"""


def _hold(mode: str, cache_dir, release) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", HOLDER, mode, str(cache_dir), str(release)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("first, second, said", [
    ("shared", "shared", None),  # two checks read at once
    ("shared", "locked", "another run (a --check or a report) holds this cache; waiting"),
    ("alone", "shared", "another run (a --check or a report) holds this cache; waiting"),
    ("locked", "shared", "is writing with this cache; waiting"),
])
def test_a_run_that_writes_nothing_takes_turns_with_a_writer(tmp_path, first, second, said):
    """held() (a --check shared, a report alone) against locked() (a writer): who waits, and what it says;
    held() neither creates nor writes the lock file."""
    cache_dir = tmp_path / "cache"
    cache_dir.mkdir()
    (cache_dir / "lock").touch()
    lock_time = (cache_dir / "lock").stat().st_mtime_ns
    holding = _hold(first, cache_dir, tmp_path / "release-first")
    assert holding.stdout.readline() == "holding\n"
    other = _hold(second, cache_dir, tmp_path / "release-second")
    (tmp_path / "release-second").touch()  # the second lets go as soon as it holds
    if said is None:
        assert other.wait(timeout=60) == 0 and "waiting" not in other.stderr.read()
    else:
        assert said in other.stderr.readline()
        assert other.poll() is None  # still waiting
    (tmp_path / "release-first").touch()
    assert holding.wait(timeout=60) == 0 and other.wait(timeout=60) == 0
    if "locked" not in (first, second):
        assert (cache_dir / "lock").stat().st_mtime_ns == lock_time


def test_held_without_a_lock_file_creates_none(tmp_path):
    from flapsym.codegen.generated_tree import held

    with held(tmp_path / "cache", shared=True):
        pass
    assert not (tmp_path / "cache").exists()
