"""Two regenerate processes at once in one checkout take turns (the CLI's lock over the cache and the tree).
(That a cold run under another machine's floating-point paths writes the committed tree is
test_install.py's: the wheel regenerates under them.)"""
from __future__ import annotations

import json
import subprocess
import time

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
