"""flapsym as a user installs it: an sdist and a wheel built from a copy of the checkout, the wheel
installed (not editable) into a fresh virtual environment, and every subcommand run from an empty
directory, producing the same bytes as the checkout's generated/. The installed flapsym runs as on another
machine (other_machine.py: other SIMD kernels, BLAS kernel and thread count, hash seed), so its cold
regeneration is also the suite's one that shows what differs between machines is never committed.

The fresh environment gets flapsym from the wheel alone; its dependencies, pinned the same, are the test
environment's own (a path entry, not an install), so the test does not download them again."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from other_machine import other_machine
from project_copy import CLI_STUB, tree_files

ROOT = Path(__file__).resolve().parents[1]
# The installed flapsym flies as on another machine (other_machine.py), which changes NumPy's and OpenBLAS's
# kernels; the flights are CasADi's (CVODES on the JIT-compiled dynamics): here the values come out to the
# bit and the fitted orders (NumPy's least squares) within 5e-16. 1e-9 leaves room for other last bits and
# still catches a 1e-6 change of the input offset (1e-8 in the values).
SIMULATE_TOLERANCE = 1e-9
IGNORED_NAMES = (".venv", ".git", ".flapsym-cache", "build", "dist", "__pycache__", ".hypothesis", ".pytest_cache",
                 ".generated-*", "*.egg-info", "_native*.so")


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict:
    work = tmp_path_factory.mktemp("install")
    source = work / "source"
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(*IGNORED_NAMES))
    dist = work / "dist"
    build = subprocess.run([sys.executable, "-m", "build", "--outdir", str(dist), str(source)],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    wheel = next(dist.glob("flapsym-*.whl"))
    env_dir = work / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)  # the test environment's pip installs into it (--python)
    python = env_dir / "bin" / "python"
    pip = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index",
                          "--quiet", str(wheel)], capture_output=True, text=True)
    assert pip.returncode == 0, pip.stderr
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               capture_output=True, text=True, check=True).stdout.strip())
    (site / "flapsym-test-dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    empty = work / "empty"
    empty.mkdir()
    env = {k: v for k, v in other_machine().items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.update(FLAPSYM_CACHE=str(work / "cache"), PATH=f"{env_dir / 'bin'}{os.pathsep}{env.get('PATH', '')}")
    return {"wheel": wheel, "python": python, "bin": env_dir / "bin", "cwd": empty, "env": env, "work": work}



def run(installed: dict, *args: str, cache: str = "cache", stub: tuple[str, Path] | None = None
        ) -> subprocess.CompletedProcess:
    """The installed `flapsym ARGS...` from the empty directory; with stub (a mode of cli_stub.py and its
    file), the installed flapsym.cli.main run by the installed Python with its verify recording or replaying."""
    env = dict(installed["env"], FLAPSYM_CACHE=str(installed["work"] / cache))
    command = [str(installed["bin"] / "flapsym")]
    if stub is not None:
        command = [str(installed["python"]), "-c", CLI_STUB, stub[0], str(stub[1]), ""]
    return subprocess.run([*command, *args], cwd=installed["cwd"], env=env, capture_output=True, text=True)


def test_the_wheel_holds_one_import_package_and_its_data(installed):
    names = zipfile.ZipFile(installed["wheel"]).namelist()
    top = {n.split("/")[0] for n in names if not n.split("/")[0].endswith((".dist-info", ".data"))}
    assert top == {"flapsym"}, top
    for needed in ("flapsym/codegen/backends/c/templates/src/paper.c.j2", "flapsym/codegen/backends/report/templates/flapsym-derivations.tex.j2",
                   "flapsym/vehicles/robofly.toml", "flapsym/_generated/python/doman2009.json",
                   "flapsym/codegen/backends/c/README.md", "flapsym/_generated/casadi/schenato2003_flight_dynamics.casadi",
                   "flapsym/simulator/firmware/processor_in_loop.c", "flapsym/simulator/firmware/cortex-m4.cmake"):
        assert needed in names, needed
    assert any(n.startswith("flapsym/_native") and n.endswith(".so") for n in names)


def test_version_and_python_m_flapsym(installed):
    version = run(installed, "--version")
    assert version.returncode == 0 and version.stdout.strip() == "flapsym 0.1.0", version.stderr
    module = subprocess.run([str(installed["python"]), "-m", "flapsym", "--version"], cwd=installed["cwd"],
                            env=installed["env"], capture_output=True, text=True)
    assert module.stdout == version.stdout
    imports = subprocess.run([str(installed["python"]), "-c", "import flapsym, importlib.util as u; "
                              "print(flapsym.__file__, u.find_spec('derivation'), u.find_spec('codegen'))"],
                             cwd=installed["cwd"], env=installed["env"], capture_output=True, text=True)
    assert imports.returncode == 0, imports.stderr
    location, derivation, codegen = imports.stdout.split()
    assert str(installed["work"] / "venv") in location and derivation == codegen == "None"


def test_regenerate_needs_an_output_outside_a_checkout(installed):
    result = run(installed, "regenerate")
    assert result.returncode == 2
    assert "not running from a flapsym checkout" in result.stderr and "--output DIR" in result.stderr
    assert "Traceback" not in result.stderr


def test_every_subcommand_from_an_empty_directory_gives_the_checkouts_bytes(installed):
    """regenerate --output (cold, then --check, a cache hit), verify, report --output: the regenerated
    tree and the report equal the committed generated/ byte for byte, derived as on another machine. One
    derivation, the cold regeneration's: its catalogues kept (cli_stub.py, record), verify is given them
    (replay), and report takes those the regeneration's cache keeps (its stub has none to give: a report
    that derived or verified again would fail)."""
    committed = tree_files(ROOT / "generated")
    kept = installed["work"] / "catalogues.pickle"
    regenerate = run(installed, "regenerate", "--output", "out", "--quiet", stub=("record", kept))
    assert regenerate.returncode == 0, regenerate.stderr[-3000:]
    with ThreadPoolExecutor(2) as pool:
        verify = pool.submit(run, installed, "verify", "--paper", "schenato2003", "--quiet", stub=("replay", kept))
        report = pool.submit(run, installed, "report", "--output", "report-tree",
                             stub=("replay", installed["work"] / "no-such.pickle"))
        assert verify.result().returncode == 0, verify.result().stderr[-3000:]
        assert report.result().returncode == 0, report.result().stderr[-3000:]
        assert "inputs unchanged: emitting from the cached catalogues" in report.result().stderr
    assert tree_files(installed["cwd"] / "out") == committed
    # among them the hover controllers, whose gains LAPACK would round differently on another machine
    assert {"c/src/robofly_hover.c", "c/src/mfi_hover.c", "c/include/flapsym/robofly_hover.h"} <= set(committed)
    # --check (a cache hit) on the tree with one file changed: that file stale, every other one current
    (installed["cwd"] / "out" / "catalogue" / "doman2009.json").write_text("{}")
    stale = run(installed, "regenerate", "--output", "out", "--check", "--json")
    summary = json.loads(stale.stdout)
    assert (stale.returncode, summary["cache"], summary["status"]) == (1, "hit", "stale"), stale.stdout + stale.stderr
    assert summary["problems"] == ["stale: out/catalogue/doman2009.json"]
    assert "flapsym regenerate --output out" in stale.stderr
    assert tree_files(installed["cwd"] / "report-tree") == {k: v for k, v in committed.items() if k.startswith("report/")}
    assert sorted(p.name for p in installed["cwd"].iterdir()) == ["out", "report-tree"]


def test_simulate_from_an_empty_directory(installed):
    """The simulator reads the generated CasADi functions the wheel ships, not a checkout's generated/: its
    figures are those of the same flights flown here from the checkout, within SIMULATE_TOLERANCE."""
    from flapsym.runtime import models
    from flapsym.runtime.vehicle_files import load
    from flapsym.simulator import open_loop
    from flapsym.simulator.craft import craft

    result = run(installed, "simulate", "--paper", "schenato2003", "--scenario", "open-loop", "--wingbeats", "4",
                 "--json", "flight.json", "--quiet")
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Traceback" not in result.stderr
    there = json.loads((installed["cwd"] / "flight.json").read_text())
    (installed["cwd"] / "flight.json").unlink()
    here = open_loop.measure(craft("schenato2003", load(models.model("schenato2003").default_vehicle)), wingbeats=4)
    assert (there["paper"], there["scenario"], there["periods_s"]) == ("schenato2003", "open-loop", here["periods_s"])
    assert sorted(there["measures"]) == sorted(here["measures"])
    for k, v in here["measures"].items():
        got = there["measures"][k]
        assert np.all(np.isfinite(got["values"])), (k, got["values"])
        assert np.max(np.abs(np.array(got["values"]) / v["values"] - 1)) <= SIMULATE_TOLERANCE, (k, got, v)
        assert abs(got["fitted_order"] - v["fitted_order"]) <= SIMULATE_TOLERANCE, (k, got, v)
        assert got["predicted_order"] == v["predicted_order"]
        assert got["within_0_2"] == (abs(v["fitted_order"] - v["predicted_order"]) <= 0.2), k


def test_the_numeric_api_from_the_wheel(installed):
    script = ("import sys, flapsym, flapsym.doman2009 as d\n"
              "v = flapsym.Vehicle.shipped('robofly')\n"
              "w0, u = d.hover_trim(v, v.mass, v.gravity)\n"
              "print(round(float(d.average_wrench(v, u)[0]) / (v.mass * v.gravity), 12), 'sympy' in sys.modules)\n")
    result = subprocess.run([str(installed["python"]), "-c", script], cwd=installed["cwd"], env=installed["env"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["1.0", "False"]
