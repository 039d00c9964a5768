"""A test whose tool is missing fails where the tool should be there (CI, or where `make test` installs
Debian packages itself) and is skipped elsewhere, saying what to install; every skip is listed at the end."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

import conftest


@pytest.mark.parametrize("ci, installs, outcome", [
    ("true", False, pytest.fail.Exception),
    ("", True, pytest.fail.Exception),
    ("", False, pytest.skip.Exception),
], ids=["ci", "make-test-installs", "elsewhere"])
def test_a_missing_tool_fails_where_make_test_would_have_installed_it(monkeypatch, ci, installs, outcome):
    monkeypatch.setenv("CI", ci)
    monkeypatch.setattr(conftest, "make_test_installs", lambda: installs)
    with pytest.raises(outcome, match="no-such-tool not found; install the Debian packages: no-such-package"):
        conftest.require_tool("no-such-tool", "no-such-package")
    assert conftest.require_tool("sh", "dash").endswith("/sh")  # a tool that is there is returned


def test_the_summary_lists_every_skipped_test_and_why():
    lines, sections = [], []
    skipped = [SimpleNamespace(nodeid="tests/a.py::test_x", longrepr=("a.py", 3, "Skipped: cmake not found")),
               SimpleNamespace(nodeid="tests/b.py::test_y", longrepr=("b.py", 9, "no libmvec here"))]
    reporter = SimpleNamespace(stats={"skipped": skipped}, line=lines.append,
                               section=lambda title, **kw: sections.append(title))
    conftest.pytest_terminal_summary(reporter)
    assert sections == ["2 test(s) skipped"]
    assert lines == ["tests/a.py::test_x: cmake not found", "tests/b.py::test_y: no libmvec here"]
    lines.clear()
    conftest.pytest_terminal_summary(SimpleNamespace(stats={}, line=lines.append, section=None))
    assert lines == []
