"""Shared fixtures: a tool a test needs is required under CI=true (missing -> fail), else skipped; the
session's one regeneration of today's sources and its catalogues."""
from __future__ import annotations

import fcntl
import os
import pickle
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pytest

# The tests mirror the package's layout (tests/runtime, tests/derivation, tests/codegen/backends/c, ...);
# they import the shared helpers here (references, the C library's harness) and one another by name.
TESTS = Path(__file__).resolve().parent
for _folder in sorted({p.parent for p in TESTS.rglob("test_*.py")} | {TESTS}, reverse=True):
    if str(_folder) not in sys.path:
        sys.path.insert(0, str(_folder))

from project_copy import CLI_STUB, ROOT  # noqa: E402


def make_test_installs() -> bool:
    """Whether `make test` installs the Debian tools it lacks (scripts/system-packages.sh: as root, with apt)."""
    return os.geteuid() == 0 and shutil.which("apt-get") is not None


def missing(what: str, packages: str) -> None:
    """A tool or library a test needs is absent: the test fails where it should have been there (under
    CI=true, or where `make test` installs Debian packages itself), else it is skipped, saying what to install."""
    message = f"{what} not found; install the Debian packages: {packages}"
    if os.environ.get("CI") == "true":
        pytest.fail(message)
    if make_test_installs():
        pytest.fail(f"{message} (`make test` installs them here, as root with apt-get: see what `make "
                    "system-packages` printed)")
    pytest.skip(message)


def require_tool(name: str, packages: str) -> str:
    path = shutil.which(name)
    if path is None:
        missing(name, packages)
    return path


def pytest_terminal_summary(terminalreporter):
    """Every skipped test and why, at the very end (a tool missing outside CI skips its tests)."""
    skipped = terminalreporter.stats.get("skipped", [])
    if not skipped:
        return
    terminalreporter.section(f"{len(skipped)} test(s) skipped", sep="-", yellow=True)
    for report in skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        terminalreporter.line(f"{report.nodeid}: {reason.removeprefix('Skipped: ')}")


# ------------------------------------------------------------------------- the session's regeneration

@dataclass(frozen=True)
class Derived:
    """What the session's regeneration left: the tree it wrote, its catalogues (pickled), where it ran."""

    tree: Path  # `--output` of the run: the whole generated/ tree, to be read, never written
    catalogues: Path  # the catalogues verify returned for that tree, pickled
    cwd: Path  # where it ran (the checkout)


# When the session derives (nothing cached for today's sources): neither the seed of the regeneration
# that wrote the committed generated/ (Python's random one) nor the wheel's other machine's (97).
DERIVED_SEED = "4242"


def shared_dir(request, tmp_path_factory) -> Path:
    """A directory every xdist worker of this run sees (the run's base temporary directory; the workers'
    own are below it), or the session's own without xdist."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if hasattr(request.config, "workerinput") else base


def once(root: Path, name: str, make: Callable[[Path], None]) -> Path:
    """root/name made by make(root/name) once for all the workers sharing root: the first to take the lock
    makes it, the others wait for the lock and reuse it. A failure is recorded, so that the others fail with
    its message instead of repeating it; a worker that died half-way left no record, and the next one makes
    it afresh (the lock dies with its holder)."""
    out = root / name
    with open(root / f"{name}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file is closed
        outcome = root / f"{name}.outcome"
        if not outcome.exists():
            shutil.rmtree(out, ignore_errors=True)
            out.mkdir()
            try:
                make(out)
            except BaseException as exc:  # pytest.fail's exception is no Exception
                outcome.write_text(f"{type(exc).__name__}: {exc}")
                raise
            outcome.write_text("ok")
        recorded = outcome.read_text()
    if recorded != "ok":
        pytest.fail(f"{name}, made by another worker of this run, failed there:\n{recorded}", pytrace=False)
    return out


def _regenerate(out: Path) -> None:
    """`flapsym regenerate --output out/tree` in a fresh interpreter with the checkout's cache: the tree and
    catalogues cached for today's sources (the derivation `make test`'s `regenerate --check --fill-cache` did or
    found), else a cold derivation under DERIVED_SEED, which the cache then keeps. The catalogues are
    pickled as verify returned them (cli_stub.py, mode record: the CLI and the derivation are the real ones)."""
    env = dict(os.environ, PYTHONHASHSEED=DERIVED_SEED)
    result = subprocess.run([sys.executable, "-c", CLI_STUB, "record", str(out / "catalogues.pickle"), "",
                             "regenerate", "--output", str(out / "tree"), "--quiet"],
                            cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800)
    if result.returncode != 0:
        pytest.fail(f"the session's regeneration exited {result.returncode}:\n"
                    f"{result.stdout[-3000:]}{result.stderr[-3000:]}", pytrace=False)


@pytest.fixture(scope="session")
def derived(request, tmp_path_factory) -> Derived:
    """The session's one regeneration of today's sources (SymPy derivation, verification, every backend),
    shared by every test that needs a derived tree or the catalogues: run once per test run however many
    xdist workers ask (see once()), in a fresh interpreter; a cold derivation only when the cache has none
    for these sources (then under its own hash seed)."""
    out = once(shared_dir(request, tmp_path_factory), "derived", _regenerate)
    return Derived(tree=out / "tree", catalogues=out / "catalogues.pickle", cwd=ROOT)


@pytest.fixture(scope="session")
def catalogues(derived):
    """Every paper present in the checkout, derived and verified once (the session's regeneration's
    catalogues; each worker unpickles its own copy)."""
    return pickle.loads(derived.catalogues.read_bytes())


# The files that run longest start first, so that the workers `make test` runs the files on (pytest-xdist,
# a file each, the next one as the last is nearly done) finish together: longest first, by the seconds
# each took in a run of the whole suite on the development machine (`--durations=0`, summed per file). A
# list out of date only balances the workers worse. test_install's wheel is built, installed and
# regenerates cold as on another machine; cppcheck's MISRA addon; each C file builds its libraries.
LONGEST_FIRST = ("test_install.py", "test_c_backend.py", "test_c_folded.py", "test_c_misra.py", "test_report.py",
                 "test_c_embedded.py", "test_c_schenato2003.py", "test_exports.py", "test_models.py",
                 "test_c_embedded_schenato2003.py", "test_flight.py")


def pytest_collection_modifyitems(items):
    def rank(item) -> int:
        name = item.path.name
        return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)

    items.sort(key=rank)  # stable: each file's own order is kept
