"""benchmarks/embedded_figures.py measures every function generated/c exports: its command table covers each
function every header declares, and the figures it reads are consistent (a call's stack bound at least the
function's own frame, some code and some instructions), the float error below 1e-5 of the outputs' size (the
float tolerance of the C tests, tests/codegen/backends/c/test_c_backend.py: a few float roundings through
sums of a few terms, or a phase reduced in float). Runs the firmware on QEMU, as the benchmark does."""
from __future__ import annotations

import re
import sys
from pathlib import Path

from conftest import require_tool

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import embedded_figures  # noqa: E402

INCLUDE = ROOT / "generated" / "c" / "include" / "flapsym"


def test_every_exported_function_is_measured_and_its_figures_are_consistent(tmp_path):
    require_tool("cmake", "cmake")
    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    require_tool("qemu-system-arm", "qemu-system-arm")
    figures, vehicles = embedded_figures.measure_all(tmp_path)
    declared = {name for path in INCLUDE.glob("*.h")
                for name in re.findall(r"^(?:int|const char \*)\s*(flapsym_\w+)\(", path.read_text(), re.M)}
    measured = [f.function for f in figures]
    assert sorted(measured) == sorted(declared) and len(set(measured)) == len(measured)
    for f in figures:
        assert f.stack >= f.frame >= 0 and f.text > 0 and f.instructions > 5, f
        assert f.status >= 0, f
        if f.error is not None:
            assert 0 <= f.error < 1e-5, f
    with_outputs = [f for f in figures if f.error is not None]
    assert len(with_outputs) >= len(figures) - 6  # all but the status string and the controllers' init and sample
    assert any(f.error > 1e-8 for f in with_outputs)  # the float build's rounding is seen, not compared away
    text = embedded_figures.report(figures, vehicles, "tools")
    assert text.startswith(f"## {embedded_figures.FIGURES_SECTION}\n") and all(f"`{n}`" in text for n in declared)
