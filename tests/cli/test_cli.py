"""The regenerate-and-verify CLI: bad input, --check, determinism, atomicity under kill and failure.

Tests that write run on a copy of the project, so the checkout's generated/ is never touched. The lock,
cache and atomicity tests run the CLI with its derivation stubbed (cli_stub.py: it writes the committed tree);
the tests of what a derivation writes read the session's regeneration (conftest.py's `derived`).
"""
from __future__ import annotations

import json
import math
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from flapsym.cli import main as cli

from project_copy import ROOT, copy_project, run_stubbed, stubbed_cli, tree_files


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    """A project copy with a freshly regenerated generated/ (a cold run, which fills its cache): the CLI
    with its derivation stubbed to write the committed tree, which is all the tests on it need."""
    proj = copy_project(tmp_path_factory.mktemp("cli") / "flapsym")
    shutil.rmtree(proj / "generated", ignore_errors=True)
    result = run_stubbed(proj, "regenerate", "--quiet")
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
    stale = run_stubbed(project, "regenerate", "--check")
    assert stale.returncode == 1
    assert "stale: generated/catalogue/doman2009.json" in stale.stdout
    # where it differs, both versions, and how to fix it
    assert f"first difference at line {line}:" in stale.stdout
    assert 'committed: "verdict": "agreez"' in stale.stdout and 'fresh:     "verdict": "agrees"' in stale.stdout
    assert "make regenerate" in stale.stderr
    extra = project / "generated" / "stray.txt"
    extra.write_text("not generated")
    assert "extra: generated/stray.txt" in run_stubbed(project, "regenerate", "--check").stdout
    assert run_stubbed(project, "regenerate", "--quiet").returncode == 0
    assert target.read_bytes() == original and not extra.exists()
    assert run_stubbed(project, "regenerate", "--check", "--quiet").returncode == 0


def test_warm_run_reports_a_cache_hit(project):
    out = run_stubbed(project, "regenerate", "--json")
    assert out.returncode == 0
    assert json.loads(out.stdout)["cache"] == "hit"


# ---------------------------------------------------------------------------------------- determinism

def test_a_cold_regeneration_equals_the_committed_tree(derived):
    """The derivation of today's sources (the session's regeneration: the cached one, else cold under
    PYTHONHASHSEED 4242) writes exactly the committed generated/; the wheel's cold run in test_install under
    other floating-point paths and another seed must too, so two seeds and two machines' settings give the
    same bytes (SymPy's CSE and set iteration order depend on the seed)."""
    assert tree_files(derived.tree) == tree_files(ROOT / "generated")


@pytest.mark.parametrize("umask", [0o022, 0o027])
def test_installed_tree_has_the_umask_modes(project, umask):
    """generated/ gets what mkdir and a new file would under the user's umask, not mkdtemp's 0700."""
    (project / "generated" / "catalogue" / "doman2009.json").write_text("{}")  # so that a tree is installed
    result = subprocess.run(stubbed_cli("regenerate", "--quiet"), cwd=project,
                            preexec_fn=lambda: os.umask(umask), capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    tree = project / "generated"
    for path in [tree, *tree.rglob("*")]:
        want = (0o777 if path.is_dir() else 0o666) & ~umask
        assert stat.S_IMODE(path.stat().st_mode) == want, (path, oct(path.stat().st_mode))


def test_generated_files_carry_no_absolute_paths_or_machine_names(derived):
    """What the session's regeneration wrote names neither its output directory nor the checkout it ran in."""
    import socket

    import re

    paths = [str(derived.tree).encode(), str(derived.cwd).encode(), str(ROOT).encode(), b"/tmp/", b"/root/",
             b"/home/"]
    host = re.compile(rb"\b" + re.escape(socket.gethostname().encode()) + rb"\b")
    for rel, data in tree_files(derived.tree).items():
        for m in paths:
            assert m not in data, (rel, m)
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:  # binary (PDF, .casadi): a short host name matches random bytes
            continue
        assert not host.search(text.encode()), (rel, "host name")


# ----------------------------------------------------------------------------------------- atomicity

def test_a_run_killed_mid_way_leaves_generated_as_it_was(project, tmp_path):
    """SIGTERM to a cold run in one copy and SIGKILL to one in another, at once (each, its derivation
    stubbed, holds half-way through writing its new tree until killed): generated/ stays as it was, SIGTERM
    cleans up, the next run removes what SIGKILL left behind."""
    before = tree_files(project / "generated")
    copies = {signal.SIGTERM: copy_project(tmp_path / "terminated", source=project), signal.SIGKILL: project}
    never = tmp_path / "never-released"
    runs = {sig: subprocess.Popen(stubbed_cli("regenerate", "--no-cache", "--quiet", hold=never),
                                  cwd=proj, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for sig, proj in copies.items()}
    deadline = time.monotonic() + 300
    pending = dict(runs)
    # kill each as soon as its new tree is being written beside generated/
    while pending and time.monotonic() < deadline:
        for sig, proc in list(pending.items()):
            if list(copies[sig].glob(".generated-new-*")) or proc.poll() is not None:
                assert proc.poll() is None, f"the run for {sig.name} finished before it could be interrupted"
                proc.send_signal(sig)
                proc.wait(timeout=60)
                del pending[sig]
        time.sleep(0.01)
    assert not pending, "no run reached the writing in time"
    for sig, proj in copies.items():
        assert tree_files(proj / "generated") == before, sig
    assert not list(copies[signal.SIGTERM].glob(".generated-*")), "SIGTERM must clean up its temporary tree"
    # the next run (a cache hit) removes what a SIGKILL left behind
    assert run_stubbed(project, "regenerate", "--quiet").returncode == 0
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


@pytest.mark.parametrize("where", ["checkout", "elsewhere"])
def test_the_help_names_only_vehicle_files_that_exist(tmp_path, where):
    """Every vehicle file a --help names (as the default, or the shipped ones it replaces) is there, from the
    checkout and from any other directory (the help then names them by their absolute path)."""
    import glob
    import re

    cwd = ROOT if where == "checkout" else tmp_path
    named = []
    for command in ("regenerate", "simulate"):
        done = subprocess.run([sys.executable, "-m", "flapsym.cli.main", command, "--help"], cwd=cwd,
                              capture_output=True, text=True, env=dict(os.environ, COLUMNS="2000"))
        assert done.returncode == 0, done.stderr
        named += re.findall(r"[\w./*-]+\.toml", done.stdout)
    assert len(named) >= 3, named  # regenerate's shipped files, each model's default
    for path in named:
        assert glob.glob(str(cwd / path)), (where, path)


def test_hover_without_its_batch(tmp_path):
    """--batch 0 flies the nominal perturbations only and says so; a negative batch names the range."""
    out = tmp_path / "hover.json"
    done = subprocess.run([sys.executable, "-m", "flapsym.cli.main", "simulate", "--paper", "schenato2003",
                           "--scenario", "hover", "--batch", "0", "--wingbeats", "20", "--json", str(out)],
                          cwd=ROOT, capture_output=True, text=True, env=dict(os.environ, COLUMNS="200"))
    assert done.returncode == 0, done.stderr[-2000:]
    figures = json.loads(out.read_text())
    assert figures["batch"]["runs"] == 0 and figures["batch"]["worst_residual"] is None
    # the nominal flights are flown as ever (20 wingbeats: too few to settle, so only their figures are checked)
    runs = [r for n in figures["nominal"] for r in n["runs"]]
    assert len(runs) == 6 and all(math.isfinite(v) for r in runs for v in r["residual"].values())
    assert "batch: none flown (--batch 0)" in done.stdout
    refused = subprocess.run([sys.executable, "-m", "flapsym.cli.main", "simulate", "--paper", "schenato2003",
                              "--scenario", "hover", "--batch", "-1"], cwd=ROOT, capture_output=True, text=True)
    assert refused.returncode == 2 and "--batch must be between 0 and 10000, got -1" in refused.stderr


def _simulate(*argv, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "flapsym.cli.main", "simulate", *argv], cwd=cwd,
                          capture_output=True, text=True, env=dict(os.environ, COLUMNS="200"))


def test_hover_with_the_generated_controller(tmp_path):
    """--controller generated flies the vehicle's generated C at the nominal period, fed samples at
    --sample-rate; the figures say which controller and rate; a bad rate or a vehicle without a
    generated controller is refused with exit status 2, naming why."""
    out = tmp_path / "hover.json"
    done = _simulate("--paper", "schenato2003", "--scenario", "hover", "--controller", "generated",
                     "--sample-rate", "3000", "--batch", "2", "--wingbeats", "20", "--json", str(out))
    assert done.returncode == 0, done.stderr[-2000:]
    figures = json.loads(out.read_text())
    assert figures["controller"].startswith("the generated C, flapsym_mfi_hover") and figures["sample_rate_hz"] == 3000
    assert [len(n["runs"]) for n in figures["nominal"]] == [1, 1] and figures["batch"]["runs"] == 2
    refused = _simulate("--paper", "schenato2003", "--scenario", "hover", "--controller", "generated",
                        "--sample-rate", "5")
    assert refused.returncode == 2 and "--sample-rate must be within [10, 1e6] Hz, got 5" in refused.stderr
    other = tmp_path / "other.toml"
    other.write_text((ROOT / "flapsym" / "vehicles" / "mfi.toml").read_text())
    missing = _simulate("--paper", "schenato2003", "--scenario", "hover", "--controller", "generated",
                        "--vehicle", str(other))
    assert missing.returncode == 2 and "no generated hover controller for vehicle 'other'" in missing.stderr


def test_hover_with_the_controller_on_the_cortex_m4(tmp_path):
    from conftest import require_tool

    for tool, package in (("cmake", "cmake"), ("arm-none-eabi-gcc", "gcc-arm-none-eabi"),
                          ("qemu-system-arm", "qemu-system-arm")):
        require_tool(tool, package)
    out = tmp_path / "m4.json"
    done = _simulate("--paper", "schenato2003", "--scenario", "hover", "--controller", "cortex-m4",
                     "--wingbeats", "30", "--json", str(out), "--plots", str(tmp_path / "plots"))
    assert done.returncode == 0, done.stderr[-2000:]
    figures = json.loads(out.read_text())
    assert set(figures["largest_difference"]) == {"position", "velocity", "attitude", "rate"}
    assert figures["text_bytes"] > 0 and figures["instructions_per_update"]["mean"] > 0
    assert (tmp_path / "plots" / "schenato2003-mfi-hover-processor.png").stat().st_size > 10000
    assert "the Cortex-M4's flight against the host's" in done.stdout
