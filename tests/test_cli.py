"""The regenerate-and-verify CLI: bad input, --check, determinism, atomicity under kill and failure.

Tests that write run on a copy of the project, so the checkout's generated/ is never touched.
"""
from __future__ import annotations

import json
import os
import platform
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from flapsym.codegen import cli

ROOT = Path(__file__).resolve().parent.parent
IGNORED = shutil.ignore_patterns(".venv", ".git", ".flapsym-cache", "build", "__pycache__", ".hypothesis",
                                 ".pytest_cache", ".generated-*", "*.egg-info")


def copy_project(dest: Path) -> Path:
    shutil.copytree(ROOT, dest, ignore=IGNORED)
    return dest


def run(project: Path, *args: str, seed: str = "0", **kw) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONHASHSEED=seed)
    return subprocess.run([sys.executable, "-m", "flapsym.codegen.cli", *args], cwd=project, env=env,
                          capture_output=True, text=True, **kw)


def tree_files(tree: Path) -> dict[str, bytes]:
    return {p.relative_to(tree).as_posix(): p.read_bytes() for p in sorted(tree.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    """A project copy with a freshly regenerated generated/ (cold run, which fills its cache)."""
    proj = copy_project(tmp_path_factory.mktemp("cli") / "flapsym")
    shutil.rmtree(proj / "generated", ignore_errors=True)
    result = run(proj, "regenerate", "--quiet")
    assert result.returncode == 0, result.stderr
    return proj


# ------------------------------------------------------------------------------------------ bad input

GOOD = (ROOT / "flapsym" / "vehicles" / "robofly.toml").read_text()


def _with(text: str, key: str, value: str) -> str:
    """The RoboFly file with one key's value replaced (the line after the [key] header)."""
    lines = text.splitlines()
    i = lines.index(f"[{key}]")
    assert lines[i + 1].startswith("value = ")
    lines[i + 1] = f"value = {value}"
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("key, value, expect", [
    ("wing_length", "-0.015", "out of range"),
    ("wing_break", "0.02", "must be below wing_length"),
    ("angle_of_attack", "95.0", "out of range"),
    ("angle_of_attack", "0.0", "out of range"),
    ("mass", '"60e-6"', "must be a number"),
    ("mass", "true", "must be a number"),
    ("air_density", "nan", "must be finite"),
    ("hinge_width", "inf", "must be finite"),
])
def test_bad_vehicle_value_exits_2_naming_file_key_value_and_range(tmp_path, capsys, key, value, expect):
    bad = tmp_path / "bad.toml"
    bad.write_text(_with(GOOD, key, value))
    assert cli.main(["regenerate", "--vehicle", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "bad.toml" in err and f"'{key}'" in err and expect in err
    assert "allowed" in err


def test_missing_vehicle_key_exits_2(tmp_path, capsys):
    text = GOOD.replace("[gravity]\nvalue = 9.80665\nunit = \"m/s^2\"\nsource = \"standard gravity\"\n", "")
    bad = tmp_path / "missing.toml"
    bad.write_text(text)
    assert cli.main(["regenerate", "--vehicle", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "'gravity' is missing" in err and "allowed range" in err


def test_toml_syntax_error_gives_the_line(tmp_path, capsys):
    lines = GOOD.splitlines()
    lines[7] = "value = = 3"  # line 8 of the file
    bad = tmp_path / "syntax.toml"
    bad.write_text("\n".join(lines) + "\n")
    assert cli.main(["regenerate", "--vehicle", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "syntax.toml" in err and "line 8" in err


def test_missing_vehicle_file_is_named_as_given(tmp_path, capsys):
    missing = tmp_path / "fleet" / "absent.toml"
    assert cli.main(["regenerate", "--vehicle", str(missing), "--quiet"]) == 2
    assert f"{missing}: no such vehicle file" in capsys.readouterr().err


def test_unknown_paper_is_bad_usage():
    assert cli.main(["verify", "--paper", "nosuchpaper"]) == 2


# --------------------------------------------------------------------------------------------- --check

def test_check_names_an_edited_file_and_passes_after_regenerate(project):
    target = project / "generated" / "catalogue" / "doman2009.json"
    original = target.read_bytes()
    target.write_bytes(original.replace(b'"agrees"', b'"agreez"', 1))
    line = original[:original.index(b'"agrees"')].count(b"\n") + 1
    stale = run(project, "regenerate", "--check")
    assert stale.returncode == 1
    assert "stale: generated/catalogue/doman2009.json" in stale.stdout
    # where it differs, both versions, and how to fix it
    assert f"first difference at line {line}:" in stale.stdout
    assert 'committed: "verdict": "agreez"' in stale.stdout and 'fresh:     "verdict": "agrees"' in stale.stdout
    assert "make regenerate" in stale.stderr
    extra = project / "generated" / "stray.txt"
    extra.write_text("not generated")
    assert "extra: generated/stray.txt" in run(project, "regenerate", "--check").stdout
    assert run(project, "regenerate", "--quiet").returncode == 0
    assert target.read_bytes() == original and not extra.exists()
    assert run(project, "regenerate", "--check", "--quiet").returncode == 0


def test_warm_run_reports_a_cache_hit(project):
    out = run(project, "regenerate", "--json")
    assert out.returncode == 0
    assert json.loads(out.stdout)["cache"] == "hit"


# ---------------------------------------------------------------------------------------- determinism

def test_regenerate_is_byte_identical_across_runs_and_hash_seeds(project, tmp_path):
    """A second cold run, in another copy and under another PYTHONHASHSEED, gives the same bytes as the
    first run (SymPy's CSE and set iteration order depend on the seed; the other-machine test below runs
    a third seed)."""
    copy = copy_project(tmp_path / "copy")
    shutil.rmtree(copy / "generated")
    proc = subprocess.run([sys.executable, "-m", "flapsym.codegen.cli", "regenerate", "--no-cache", "--quiet"],
                          cwd=copy, env=dict(os.environ, PYTHONHASHSEED="4242"), capture_output=True, text=True,
                          timeout=900)
    assert proc.returncode == 0, proc.stderr
    assert tree_files(copy / "generated") == tree_files(project / "generated")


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
    result = subprocess.run([sys.executable, "-m", "flapsym.codegen.cli", "regenerate", "--check", "--no-cache"], cwd=copy,
                            env=other_machine(), capture_output=True, text=True, timeout=1200)
    assert result.returncode == 0, result.stdout + result.stderr


def test_two_runs_at_once_take_turns(tmp_path):
    """Two real regenerate processes in one checkout: the second says it waits, then finds the first's
    cached tree; generated/ and the cache end whole and no temporary tree is left."""
    proj = copy_project(tmp_path / "two")
    committed = tree_files(proj / "generated")
    first = subprocess.Popen([sys.executable, "-m", "flapsym.codegen.cli", "regenerate", "--quiet"], cwd=proj,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lock = proj / ".flapsym-cache" / "lock"
    deadline = time.monotonic() + 120
    while not (lock.exists() and "pid" in lock.read_text()) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert first.poll() is None, "the first run ended before the second started"
    second = subprocess.run([sys.executable, "-m", "flapsym.codegen.cli", "regenerate", "--json"], cwd=proj,
                            capture_output=True, text=True, timeout=1200)
    assert first.wait(timeout=1200) == 0, first.stderr.read()
    assert second.returncode == 0, second.stderr
    assert f"(pid {first.pid}) is writing with this cache; waiting" in second.stderr
    assert json.loads(second.stdout)["cache"] == "hit"
    assert tree_files(proj / "generated") == committed
    assert not list(proj.glob(".generated-*"))
    assert all((slot / "complete").exists() for slot in (proj / ".flapsym-cache" / "regenerate").iterdir())


@pytest.mark.parametrize("umask", [0o022, 0o027])
def test_installed_tree_has_the_umask_modes(project, umask):
    """generated/ gets what mkdir and a new file would under the user's umask, not mkdtemp's 0700."""
    (project / "generated" / "catalogue" / "doman2009.json").write_text("{}")  # so that a tree is installed
    result = subprocess.run([sys.executable, "-m", "flapsym.codegen.cli", "regenerate", "--quiet"], cwd=project,
                            preexec_fn=lambda: os.umask(umask), capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    tree = project / "generated"
    for path in [tree, *tree.rglob("*")]:
        want = (0o777 if path.is_dir() else 0o666) & ~umask
        assert stat.S_IMODE(path.stat().st_mode) == want, (path, oct(path.stat().st_mode))


def test_generated_files_carry_no_absolute_paths_or_machine_names(project):
    import socket

    import re

    paths = [str(project).encode(), str(ROOT).encode(), b"/tmp/", b"/root/", b"/home/"]
    host = re.compile(rb"\b" + re.escape(socket.gethostname().encode()) + rb"\b")
    for rel, data in tree_files(project / "generated").items():
        for m in paths:
            assert m not in data, (rel, m)
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:  # binary (PDF, .casadi): a short host name matches random bytes
            continue
        assert not host.search(text.encode()), (rel, "host name")


# ----------------------------------------------------------------------------------------- atomicity

def test_a_run_killed_mid_way_leaves_generated_as_it_was(project):
    before = tree_files(project / "generated")
    for sig in (signal.SIGTERM, signal.SIGKILL):
        proc = subprocess.Popen([sys.executable, "-m", "flapsym.codegen.cli", "regenerate", "--no-cache", "--quiet"],
                                cwd=project, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 600
        # wait until the new tree is being written beside generated/, then kill
        while not list(project.glob(".generated-new-*")) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert proc.poll() is None, "the run finished before it could be interrupted"
        proc.send_signal(sig)
        proc.wait(timeout=60)
        assert tree_files(project / "generated") == before, sig
        if sig == signal.SIGTERM:
            assert not list(project.glob(".generated-*")), "SIGTERM must clean up its temporary tree"
    # the next run removes what a SIGKILL left behind
    assert run(project, "regenerate", "--quiet").returncode == 0
    assert not list(project.glob(".generated-*"))
    assert tree_files(project / "generated") == before


def test_failing_verification_leaves_generated_as_it_was(project):
    from flapsym.codegen.pipeline import Context, VerificationFailed, regenerate
    from flapsym.derivation.catalogue import Catalogue, Check, Entry

    before = tree_files(project / "generated")
    cat = Catalogue("doman2009")
    bad = Entry(id="eq1", title="a derived result that fails", verdict="agrees")
    bad.checks.append(Check("quadrature", False, "1e-3 > 1e-10"))
    cat.add(bad)
    with pytest.raises(VerificationFailed, match="eq1"):
        regenerate(project, Context(catalogues={"doman2009": cat}))
    assert tree_files(project / "generated") == before
    assert not list(project.glob(".generated-*"))


def test_recover_restores_a_tree_set_aside_by_an_interrupted_swap(tmp_path):
    from flapsym.codegen.generated_tree import recover

    aside = tmp_path / ".generated-old-abc"
    (aside / "catalogue").mkdir(parents=True)
    (aside / "catalogue" / "x.json").write_text("{}")
    (tmp_path / ".generated-new-def").mkdir()
    recover(tmp_path / "generated")
    assert (tmp_path / "generated" / "catalogue" / "x.json").read_text() == "{}"
    assert not list(tmp_path.glob(".generated-*"))
