"""Shared fixtures: a tool a test needs is required under CI=true (missing -> fail), else skipped."""
from __future__ import annotations

import os
import shutil

import pytest


def require_tool(name: str, packages: str) -> str:
    path = shutil.which(name)
    if path:
        return path
    message = f"{name} not found; install the Debian packages: {packages}"
    if os.environ.get("CI") == "true":
        pytest.fail(message)
    pytest.skip(message)


@pytest.fixture(scope="session")
def catalogues():
    """Every paper present in the checkout, derived and verified once per test session."""
    from flapsym.codegen.pipeline import verify

    return verify()


# The files that run longest (cold regenerations, the wheel, the PDF, cppcheck) start first, so that the
# workers `make test` runs the files on (pytest-xdist, a file each) finish together.
LONGEST_FIRST = ("test_install.py", "test_determinism.py", "test_cli.py", "test_report.py", "test_c_misra.py",
                 "test_c_generation.py")


def pytest_collection_modifyitems(items):
    def rank(item) -> int:
        name = item.path.name
        return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)

    items.sort(key=rank)  # stable: each file's own order is kept
