"""A model of one's own, registered from outside flapsym: tests/toy_model (a single-wing toy, its own
package) installed beside flapsym registers itself under the entry-point group flapsym.models, and the
command line, every backend, the Python API and the simulator find it, with no file of flapsym touched."""
from __future__ import annotations

import json
import math
import os
import random
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import sympy as sp

ROOT = Path(__file__).resolve().parents[1]
TOY = Path(__file__).resolve().parent / "toy_model"
# the generated C against SymPy at double precision: each output's error relative to its own largest
# magnitude at the point (the C evaluates the same closed forms in another order)
RELATIVE = 1e-12


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The toy package installed (pip, from its pyproject.toml) into a directory of its own: on the
    PYTHONPATH of a process, it is installed beside flapsym there and nowhere else."""
    target = tmp_path_factory.mktemp("site")
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(target), str(TOY)],
                   check=True, timeout=600)
    return target


def flapsym(site: Path, *args: str, **kw) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(site), FLAPSYM_CACHE=str(site.parent / "cache"))
    return subprocess.run([sys.executable, "-m", "flapsym", *args], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=900, **kw)


@pytest.fixture(scope="module")
def tree(site) -> Path:
    out = site.parent / "tree"
    done = flapsym(site, "regenerate", "--paper", "toy", "--output", str(out), "--quiet")
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def toy(site):
    """The toy's own modules, imported in this process for their SymPy expressions (the reference)."""
    sys.path.insert(0, str(site))
    try:
        from flapsym_toy import exports

        yield exports
    finally:
        sys.path.remove(str(site))
        for name in [m for m in sys.modules if m.startswith("flapsym_toy")]:
            del sys.modules[name]


def test_the_command_line_offers_the_registered_model(site):
    for command in (("verify",), ("regenerate",), ("simulate",)):
        usage = flapsym(site, *command, "--help").stdout
        assert "toy" in usage and "doman2009" in usage and "schenato2003" in usage, command
    done = flapsym(site, "verify", "--paper", "toy", "--quiet")
    assert done.returncode == 0, done.stderr
    without = subprocess.run([sys.executable, "-m", "flapsym", "verify", "--paper", "toy", "--quiet"], cwd=ROOT,
                             capture_output=True, text=True, timeout=300)
    assert without.returncode == 2 and "invalid choice: 'toy'" in without.stderr  # not registered: unknown


def test_the_tree_holds_every_backend_of_the_model(tree):
    files = sorted(p.relative_to(tree).as_posix() for p in tree.rglob("*") if p.is_file())
    for expected in ("c/src/toy.c", "c/src/toy_flight.c", "c/include/flapsym/toy.h", "c/include/flapsym/toy_flight.h",
                     "casadi/toy_average_wrench.casadi", "casadi/toy_flight_dynamics.casadi",
                     "python/toy.json", "python/points.c", "catalogue/toy.json", "report/flapsym-derivations.tex",
                     "cortex_m4/README.md"):
        assert expected in files, expected
    # the toy declares no folded_values: no folded library, so no firmware to measure its functions in
    assert "Nothing is measured" in (tree / "cortex_m4" / "README.md").read_text()
    assert not [f for f in files if "doman2009" in f or "schenato2003" in f]  # --paper toy: its files alone
    catalogue = json.loads((tree / "catalogue" / "toy.json").read_text())
    assert [e["id"] for e in catalogue["equations"]] == ["average_wrench"]
    assert catalogue["equations"][0]["quadrature"]["passed"] is True


def test_the_report_has_a_section_of_the_model(tree):
    tex = (tree / "report" / "flapsym-derivations.tex").read_text()
    assert r"A single-wing toy flapping model (flapsym's README, \emph{A model of your own})." in tex
    exported = tex.split(r"\subsection{Exported functions}")[1]
    for name in ("params_from_geometry", "average_wrench", "hover_trim", "flight_dynamics"):
        assert r"\texttt{%s}" % name.replace("_", r"{\char95}\allowbreak{}") in exported, name


def _points(toy, rng: random.Random, n: int = 20) -> list[dict]:
    points = []
    for _ in range(n):
        points.append({"rho": rng.uniform(0.5, 2.0), "S": rng.uniform(1e-5, 1e-4), "C": rng.uniform(0.5, 2.5),
                       "R": rng.uniform(5e-3, 2e-2), "A": rng.uniform(0.1, math.pi / 2), "omega": rng.uniform(100, 2000),
                       "t": rng.uniform(0.0, 0.05), "m": rng.uniform(1e-5, 1e-3), "g": 9.81})
    return points


def _reference(toy, function: str, point: dict, x=None) -> np.ndarray:
    """The toy's declared output at a point, by SymPy at 30 digits."""
    export = toy.exports().function(function)
    k = point["rho"] * point["S"] * point["C"] / 2
    values = {toy.rho: point["rho"], toy.S: point["S"], toy.C: point["C"], toy.R: point["R"], toy.A: point["A"],
              toy.k: k, toy.omega: point["omega"], toy.t: point["t"], toy.m: point["m"], toy.g: point["g"]}
    if x is not None:
        from flapsym.derivation import flight as rigid

        values.update(dict(zip(rigid.STATE, x)))
        values.update({rigid.INERTIA[i]: v for i, v in enumerate((2e-8, 3e-8, 2.5e-8, 1e-9, -1e-9, 2e-9))})
    expr = sp.Matrix(export.outputs[0].values())
    return np.array([float(e.xreplace({s: sp.Float(v, 30) for s, v in values.items()}).evalf(30)) for e in expr])


def _state(rng: random.Random) -> list[float]:
    q = np.array([rng.uniform(-1, 1) for _ in range(4)])
    q /= np.linalg.norm(q)
    return [rng.uniform(-1, 1) for _ in range(6)] + list(q) + [rng.uniform(-50, 50) for _ in range(3)]


def test_the_generated_c_agrees_with_sympy_through_the_python_api(tree, toy, site, monkeypatch):
    """The toy's C, compiled from its tree by the Python API on first use, at random admissible points."""
    from flapsym.runtime import points

    monkeypatch.setenv("FLAPSYM_CACHE", str(site.parent / "cache"))
    api = points.Paper("toy", tree=tree).functions
    rng = random.Random("toy-c")
    for point in _points(toy, rng):
        geometry = [point[n] for n in ("rho", "S", "C", "R", "A")]
        (p,) = api["params_from_geometry"](geometry)
        want = _reference(toy, "params_from_geometry", point)
        assert np.allclose(p, want, rtol=RELATIVE, atol=0), (p, want)
        (wrench,) = api["average_wrench"](p, [point["omega"]])
        want = _reference(toy, "average_wrench", point)
        assert np.max(np.abs(wrench - want)) <= RELATIVE * np.max(np.abs(want))
        omega_0, u = api["hover_trim"](p, point["m"], point["g"])
        assert abs(omega_0 - _reference(toy, "hover_trim", point)[0]) <= RELATIVE * omega_0 and u[0] == omega_0
        x = _state(rng)
        body = [point["m"], point["g"], 2e-8, 3e-8, 2.5e-8, 1e-9, -1e-9, 2e-9]
        (xdot,) = api["flight_dynamics"](p, body, [point["omega"]], point["t"], x)
        want = _reference(toy, "flight_dynamics", point, x)
        assert np.max(np.abs(xdot - want)) <= 1e-11 * np.max(np.abs(want)), (xdot, want)
    with pytest.raises(ValueError, match=r"toy.average_wrench: u.omega = -1.0 is outside its domain; allowed: 0 < omega"):
        api["average_wrench"](p, [-1.0])


def test_the_casadi_functions_agree_with_sympy(tree, toy):
    rng = random.Random("toy-casadi")
    average = ca.Function.load(str(tree / "casadi" / "toy_average_wrench.casadi"))
    dynamics = ca.Function.load(str(tree / "casadi" / "toy_flight_dynamics.casadi"))
    for point in _points(toy, rng, 10):
        p = [point["rho"] * point["S"] * point["C"] / 2, point["R"], point["A"]]
        got = np.array(average(p, [point["omega"]])).ravel()
        want = _reference(toy, "average_wrench", point)
        assert np.max(np.abs(got - want)) <= RELATIVE * np.max(np.abs(want))
        x = _state(rng)
        body = [point["m"], point["g"], 2e-8, 3e-8, 2.5e-8, 1e-9, -1e-9, 2e-9]
        got = np.array(dynamics(p, body, [point["omega"]], point["t"], x)).ravel()
        want = _reference(toy, "flight_dynamics", point, x)
        assert np.max(np.abs(got - want)) <= 1e-11 * np.max(np.abs(want))


def test_the_simulator_flies_the_model_open_loop(tree, site, tmp_path):
    """The open-loop scenario on the toy's own functions: the deviations shrink with T at the orders
    averaging predicts for the largest deviation (1) within 0.2, as for flapsym's own models."""
    out = tmp_path / "toy.json"
    done = flapsym(site, "simulate", "--paper", "toy", "--scenario", "open-loop", "--functions", str(tree / "casadi"),
                   "--wingbeats", "10", "--json", str(out), "--quiet")
    assert done.returncode == 0, done.stderr
    result = json.loads(out.read_text())
    assert result["paper"] == "toy" and result["vehicle"] == "Toy single-wing vehicle"
    for quantity in ("position", "velocity", "attitude", "rate"):
        measure = result["measures"][f"{quantity}_largest"]
        assert all(0 < v < math.inf for v in measure["values"]), quantity
        assert abs(measure["fitted_order"] - 1) <= 0.2, (quantity, measure)
    hover = flapsym(site, "simulate", "--paper", "toy", "--scenario", "hover", "--functions", str(tree / "casadi"))
    assert hover.returncode == 2 and "no allocation" in hover.stderr and "Traceback" not in hover.stderr


def test_no_file_of_flapsym_names_the_model():
    named = [p for p in (ROOT / "flapsym").rglob("*") if p.is_file() and p.suffix in (".py", ".j2", ".toml", ".md")
             and ("flapsym_toy" in p.read_text(errors="replace") or "toy.toml" in p.read_text(errors="replace"))]
    assert not named
