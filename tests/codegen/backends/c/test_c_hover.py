"""The generated hover controllers (generated/c/src/<vehicle>_hover.c) in C: every refusal of the header
(NULL, another vehicle's memory, NaN or infinite samples, time going backwards, an update before any
sample or mid-wingbeat) returns its status and leaves the memory and the outputs as they were; a far-off
state is limited with the integral held. Both precisions, under ASan and UBSan (hover_checks.c)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from c_library import FLOAT_WARNINGS, GENERATED, WARNINGS, run
from conftest import require_tool

CHECKS = Path(__file__).resolve().parent / "hover_checks.c"
SANITIZE = "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"


def build(tmp: Path, single: bool, flags: str) -> Path:
    require_tool("gcc", "gcc")
    exe = tmp / ("hover_checks_float" if single else "hover_checks_double")
    sources = [str(CHECKS)] + [str(GENERATED / "src" / f"{key}_hover.c") for key in ("robofly", "mfi")]
    cmd = ["gcc", *(FLOAT_WARNINGS if single else WARNINGS).split(), "-O1", *flags.split(),
           *(["-DFLAPSYM_SINGLE_PRECISION"] if single else []), f"-I{GENERATED / 'include'}", *sources, "-lm",
           "-o", str(exe)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return exe


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_refusals_leave_memory_and_outputs_untouched_under_sanitizers(tmp_path, single):
    done = run([str(build(tmp_path, single, SANITIZE))])
    assert done.returncode == 0 and "all checks passed" in done.stdout, done.stdout + done.stderr


def test_a_controller_that_writes_before_refusing_fails_the_checks(tmp_path):
    """The checks can fail: a copy of the controller whose update writes u before its time check."""
    src = tmp_path / "src"
    shutil.copytree(GENERATED, tmp_path / "c")
    path = tmp_path / "c" / "src" / "robofly_hover.c"
    text = path.read_text()
    anchor = "    if ((t < c->t_sample) || ((c->started != 0) && (t < c->t_update))) {\n        return FLAPSYM_ERR_TIME;"
    assert anchor in text
    path.write_text(text.replace(anchor, "    u[0] = t;\n" + anchor, 1))
    del src
    require_tool("gcc", "gcc")
    exe = tmp_path / "mutant"
    sources = [str(CHECKS)] + [str(tmp_path / "c" / "src" / f"{key}_hover.c") for key in ("robofly", "mfi")]
    done = subprocess.run(["gcc", "-std=c99", "-O1", f"-I{tmp_path / 'c' / 'include'}", *sources, "-lm", "-o", str(exe)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    out = run([str(exe)])
    assert out.returncode == 1 and "u after refused updates" in out.stdout, out.stdout
