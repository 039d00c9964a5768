"""The reference builds from the docstrings, the argument parser and the generated headers with warnings as
errors, its examples run, and its generated pages are whole: every C declaration, every option."""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HEADERS = ROOT / "generated" / "c" / "include" / "flapsym"


def sphinx(builder: str, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", builder,
                           str(ROOT / "docs"), str(out)], capture_output=True, text=True)


@pytest.fixture(scope="module")
def html(tmp_path_factory) -> Path:
    """The HTML reference, built once for the tests that read it."""
    out = tmp_path_factory.mktemp("docs") / "html"
    result = sphinx("html", out)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return out


def test_the_html_builds_without_warnings(html):
    assert {"index.html", "conventions.html", "cli.html", "api.html", "simulator.html", "c_library.html"} <= {
        p.name for p in html.glob("*.html")}


def test_the_examples_run(tmp_path):
    result = sphinx("doctest", tmp_path / "doctest")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]


def test_the_c_page_declares_everything_the_headers_do(html):
    """Read apart from the docs' own reader: each function and constant a header declares, each struct type
    and each macro (but the include guards, and real.h's, one set per precision, which its comment covers)
    has its entry on the C library page."""
    declared = set()
    for path in HEADERS.glob("*.h"):
        text = re.sub(r"/\*.*?\*/", "", path.read_text(), flags=re.S)
        declared |= set(re.findall(r"^\w[\w\s*]*?\b(flapsym_\w+)\(", text, re.M))  # functions
        declared |= set(re.findall(r"^extern const \w+ (\w+)", text, re.M))
        declared |= set(re.findall(r"^} (\w+);", text, re.M))
        if path.name != "real.h":
            declared |= set(re.findall(r"^#define (\w+)", text, re.M)) - {f"FLAPSYM_{path.stem.upper()}_H"}
    assert len(declared) > 60, sorted(declared)
    page = (html / "c_library.html").read_text()
    assert sorted(n for n in declared if f'id="c.{n}"' not in page) == []


def test_the_cli_page_has_every_option(html):
    from flapsym.cli.main import build_parser

    subcommands = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    page = (html / "cli.html").read_text()
    missing = [f"{name} {option}" for name, parser in subcommands.choices.items()
               for action in parser._actions for option in action.option_strings
               if option not in ("-h", "--help") and option not in page]
    assert missing == [] and all(f'id="flapsym-{name}"' in page for name in subcommands.choices)  # its section


def _readme_session(section: str):
    """(attempted, failed) of the first ```python block after the README's heading `section`, run as doctest."""
    import doctest

    text = (ROOT / "README.md").read_text()
    part = text[text.index(section):]
    session = part[part.index("```python\n") + len("```python\n"):part.index("```\n", part.index("```python"))]
    test = doctest.DocTestParser().get_doctest(session, {}, f"README.md: {section}", "README.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    return runner.summarize(verbose=False)


def test_the_readmes_python_session_runs_as_shown():
    result = _readme_session("## The Python API")
    assert result.failed == 0 and result.attempted >= 6


def test_the_readmes_simulation_session_runs_as_shown(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # it saves flight.npz where it runs
    result = _readme_session("## Flight simulation")
    assert result.failed == 0 and result.attempted >= 6
    assert (tmp_path / "flight.npz").stat().st_size > 1000


def test_the_readmes_processor_in_the_loop_session_runs_as_shown(tmp_path, monkeypatch):
    """From the root of a copy of the project, as written (it builds under build/pil there)."""
    from conftest import require_tool
    from project_copy import copy_project

    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    require_tool("qemu-system-arm", "qemu-system-arm")
    project = copy_project(tmp_path / "project")
    monkeypatch.chdir(project)
    result = _readme_session("## Processor in the loop")
    assert result.failed == 0 and result.attempted >= 4
    assert (project / "build" / "pil").is_dir()


def test_the_readmes_float_build_session_runs_as_shown(tmp_path, monkeypatch):
    """From the root of a copy of the project, as written (it builds under build/host there)."""
    from project_copy import copy_project

    project = copy_project(tmp_path / "project")
    monkeypatch.chdir(project)
    result = _readme_session("**The float build on the host.**")
    assert result.failed == 0 and result.attempted >= 5
    assert (project / "build" / "host" / "robofly_hover_float.so").is_file()


def test_the_readmes_casadi_session_runs_as_shown(monkeypatch):
    monkeypatch.chdir(ROOT)  # it loads generated/casadi/ from the checkout's root, as the README's commands run
    result = _readme_session("## CasADi functions")
    assert result.failed == 0 and result.attempted >= 5


def test_the_readmes_linearisation_session_runs_as_shown():
    result = _readme_session("## The hover linearisation")
    assert result.failed == 0 and result.attempted >= 5


def test_the_readmes_lists_name_every_declared_function_and_header():
    """The README's CasADi section names every function each model declares; its C library section
    names every kind of generated header (by its pattern)."""
    from flapsym.derivation import papers
    from flapsym.runtime import locations, models

    text = (ROOT / "README.md").read_text()
    casadi = _section(text, "## CasADi functions")
    missing = [f"{paper}.{f.name}" for paper in models.names() if paper in papers.names()
               for f in papers.exports(paper).functions if f"`{f.name}`" not in casadi]
    assert missing == []
    c = _section(text, "## The C library")
    names = {models.model(p).name for p in models.names()}
    vehicles = {v.stem for v in locations.VEHICLES.glob("*.toml")}
    headers = sorted(h.name for h in (ROOT / "generated" / "c" / "include" / "flapsym").glob("*.h"))
    for header in headers:
        stem = header.removesuffix(".h")
        pattern = (f"`{header}`" if stem in ("status", "real") else
                   "`<model>_flight.h`" if stem.removesuffix("_flight") in names else
                   "`<model>.h`" if stem in names else
                   "`<vehicle>_hover.h`" if stem.removesuffix("_hover") in vehicles else "`<vehicle>.h`")
        assert pattern in c, (header, pattern)


def _section(text: str, heading: str) -> str:
    """The text from `heading` to the next heading of its level, or to the end."""
    part = text[text.index(heading):]
    end = part.find("\n## ", 1)
    return part if end < 0 else part[:end]



def test_the_readmes_casadi_c_command_runs_as_written(tmp_path):
    """`.venv/bin/python -m flapsym.codegen.backends.casadi.c_sources` from the root of a copy of the
    project (whose flapsym it imports): a .c and a .h in build/casadi_c/ for every saved function."""
    import os
    import subprocess
    import sys

    from project_copy import copy_project

    text = _section((ROOT / "README.md").read_text(), "## CasADi functions")
    assert ".venv/bin/python -m flapsym.codegen.backends.casadi.c_sources   # writes build/casadi_c/" in text
    project = copy_project(tmp_path / "project")
    done = subprocess.run([sys.executable, "-m", "flapsym.codegen.backends.casadi.c_sources"], cwd=project,
                          env=dict(os.environ, PYTHONPATH=str(project)), capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    saved = sorted(p.stem for p in (project / "generated" / "casadi").glob("*.casadi"))
    written = project / "build" / "casadi_c"
    assert saved and all((written / f"{n}.c").is_file() and (written / f"{n}.h").is_file() for n in saved)
