"""The benchmark scripts print their section and write BENCHMARKS.md only when asked (--write): a run to
look at a number leaves the committed file alone. Nothing here runs a benchmark; the scripts are imported
for their argument parsers."""
from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCHMARKS = ROOT / "benchmarks"
sys.path.insert(0, str(BENCHMARKS))  # the scripts import sections, peers, ... by name, as when run

import sections  # noqa: E402

# Every script with a section of BENCHMARKS.md hands it to sections.publish.
SECTIONED = sorted(p.stem for p in BENCHMARKS.glob("*.py") if "publish(" in p.read_text() and p.stem != "sections")


def script(stem: str):
    spec = importlib.util.spec_from_file_location(f"benchmark_{stem}", BENCHMARKS / f"{stem}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # a dataclass looks its module up while it is being executed
    spec.loader.exec_module(module)  # definitions only: each script runs under `if __name__ == "__main__"`
    return module


def test_the_scripts_with_a_section_are_found():
    assert {"c_backend", "flight", "folded", "hover_controller", "misra", "python_api"} <= set(SECTIONED)


@pytest.mark.parametrize("stem", SECTIONED)
def test_a_script_writes_only_when_asked(stem):
    parser = script(stem).parser()
    assert parser.parse_args([]).write is False
    assert parser.parse_args(["--write"]).write is True


def test_only_publish_writes_a_section():
    """No script calls write_section itself, around the --write option."""
    callers = [p.name for p in BENCHMARKS.glob("*.py") if p.stem != "sections" and "write_section" in p.read_text()]
    assert callers == []


def test_publish_prints_and_writes_only_when_asked(tmp_path, capsys):
    target = tmp_path / "BENCHMARKS.md"
    sections.publish("## A section\n\nnumbers\n", False, target)
    assert not target.exists()
    assert "numbers" in capsys.readouterr().out
    sections.publish("## A section\n\nnumbers\n", True, target)
    assert target.read_text() == "# Benchmarks\n\n## A section\n\nnumbers\n"


def test_make_benchmark_writes_every_section_it_runs():
    """`make benchmark` is how BENCHMARKS.md is refreshed: each sectioned script it runs gets --write."""
    recipe = (ROOT / "Makefile").read_text().split("\nbenchmark:", 1)[1].split("\n\n", 1)[0]
    runs = re.findall(r"benchmarks/(\w+)\.py([^\n]*)", recipe)
    assert runs
    missing = [stem for stem, args in runs if stem in SECTIONED and "--write" not in args.split()]
    assert missing == []
