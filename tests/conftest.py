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
