"""The API reference builds from the docstrings with warnings as errors, and its examples run."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("builder", ["html", "doctest"])
def test_docs_build_without_warnings(builder, tmp_path):
    result = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", builder,
                             str(ROOT / "docs"), str(tmp_path / builder)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]


def test_the_readmes_python_session_runs_as_shown():
    import doctest

    text = (ROOT / "README.md").read_text()
    section = text[text.index("## The Python API"):]
    session = section[section.index("```python\n") + len("```python\n"):section.index("```\n", section.index("```python"))]
    test = doctest.DocTestParser().get_doctest(session, {}, "README.md: The Python API", "README.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0
    assert runner.summarize(verbose=False).attempted >= 6
