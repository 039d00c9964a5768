"""The folder rule is the import rule: each layer imports only the layers below it, and no module
imports itself back through another (tests/layers.py checks the syntax trees; nothing is imported)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import layers

PACKAGE = Path(__file__).resolve().parents[1] / "flapsym"


def test_every_import_respects_the_layers():
    found = layers.violations(PACKAGE)
    assert not found, "imports across the layers:\n" + "\n".join(map(str, found))


def test_no_import_cycles():
    found = layers.cycles(PACKAGE)
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        path = tmp_path / "flapsym" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path / "flapsym"


def test_the_checker_finds_what_it_forbids(tmp_path):
    """A negative control: a runtime module importing the derivation (absolutely and relatively), one
    importing SymPy inside a function, and a cycle between two simulator modules are each reported."""
    package = _tree(tmp_path, {
        "__init__.py": "", "runtime/__init__.py": "", "derivation/__init__.py": "", "simulator/__init__.py": "",
        "derivation/model.py": "import sympy\n",
        "runtime/points.py": "from flapsym.derivation import model\nfrom ..derivation.model import x\n",
        "runtime/late.py": "def f():\n    import sympy\n",
        "runtime/typed.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from flapsym.derivation import model\n",
        "simulator/a.py": "from . import b\n", "simulator/b.py": "from .a import f\n",
    })
    found = {(v.module, v.imported) for v in layers.violations(package)}
    assert found == {("flapsym.runtime.points", "flapsym.derivation.model"),
                     ("flapsym.runtime.late", "sympy")}
    assert len([v for v in layers.violations(package) if v.module == "flapsym.runtime.points"]) == 2
    assert layers.cycles(package) == [["flapsym.simulator.a", "flapsym.simulator.b"]]


def test_the_numeric_api_and_the_simulator_load_without_sympy():
    """What the static rule promises, at run time: evaluating a model, reading a vehicle file and loading
    the simulator's modules import no SymPy."""
    code = ("import sys, flapsym, flapsym.doman2009 as d, flapsym.schenato2003\n"
            "import flapsym.simulator.hover, flapsym.simulator.open_loop, flapsym.cli.main\n"
            "v = flapsym.Vehicle.shipped('robofly')\n"
            "d.average_wrench(v, [384.0, 0.0, 384.0, 0.0])\n"
            "assert 'sympy' not in sys.modules, sorted(m for m in sys.modules if m.startswith('flapsym'))\n")
    subprocess.run([sys.executable, "-c", code], check=True)
