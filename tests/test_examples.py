"""The embedded example's README, run as written: its shell commands from the root of a copy of the
project, the host program's output against the one the README shows, and the Cortex-M4 build optimised
for size (MinSizeRel) as the README says."""
from __future__ import annotations

import re
import subprocess

from conftest import require_tool
from project_copy import ROOT, copy_project

README = ROOT / "examples" / "embedded" / "README.md"


def blocks(kind: str) -> list[str]:
    return re.findall(rf"^```{kind}\n(.*?)^```$", README.read_text(), re.S | re.M)


def test_the_embedded_readme_runs_as_written(tmp_path):
    require_tool("cmake", "cmake")
    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    project = copy_project(tmp_path / "project")
    commands = [line for line in blocks("sh")[0].splitlines() if line.strip() and not line.startswith("#")]
    assert len(commands) == 3, commands
    outputs = []
    for command in commands:
        done = subprocess.run(["sh", "-c", command], cwd=project, capture_output=True, text=True)
        assert done.returncode == 0, (command, done.stdout[-2000:], done.stderr[-2000:])
        outputs.append(done.stdout)
    assert outputs[0].endswith(blocks("text")[0]), outputs[0]  # the host program's lines close its output
    cache = (project / "build" / "example-m4" / "CMakeCache.txt").read_text()
    assert "CMAKE_BUILD_TYPE:STRING=MinSizeRel" in cache
    assert (project / "build" / "example-m4" / "flapsym_example.elf").exists()
