"""The cortex_m4 backend: every function of the tree's C library measured on the Cortex-M4F (stack, code,
instructions per call, float error), written to cortex_m4/README.md for a firmware review. It builds the
processor-in-the-loop firmware with the Arm toolchain and runs it on QEMU, so `regenerate` needs them
(the job says so before deriving); every number is counted or IEEE float arithmetic, the same bytes on
every machine with the same toolchain, whose versions the table names and the cache key pins."""
from __future__ import annotations

import re
import tempfile
from pathlib import Path

import jinja2

from flapsym.codegen.pipeline import Context, emitter, write_text
from flapsym.simulator.processor_in_loop import PACKAGES

from . import measure, reference

SUBDIR = "cortex_m4"
TEMPLATES = Path(__file__).parent / "templates"
TOOLS = dict(PACKAGES)  # the firmware's build and run: cmake, arm-none-eabi-gcc, qemu-system-arm


def significant(x: float | None) -> str:
    if x is None:
        return "-"
    return "0" if x == 0 else f"{x:.1e}"


def flags() -> str:
    """The firmware's compile flags that shape the code measured: the toolchain file's and the sections'."""
    from flapsym.simulator.processor_in_loop import FIRMWARE_SOURCE

    cpu = re.search(r'CMAKE_C_FLAGS_INIT "([^"]*)"', (FIRMWARE_SOURCE / "cortex-m4.cmake").read_text()).group(1)
    return f"{cpu} -ffunction-sections"


def render(figures: list, sizes: dict, tools: str) -> str:
    rows = [{"library": f.library, "function": f.function, "frame": f.frame,
             "stack": f"{f.stack}{'*' if f.through_newlib else ''}", "text": f.text,
             "instructions": f"{f.instructions:.0f}", "error": significant(f.error)} for f in figures]
    libraries = {}
    for entry in sizes.values():
        libraries.update(entry["libraries"])
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), trim_blocks=True, lstrip_blocks=True,
                             keep_trailing_newline=True, undefined=jinja2.StrictUndefined)
    text = env.get_template("README.md.j2").render(
        tools=tools, flags=flags(), digits=reference.DIGITS, phase=reference.PHASE, position=reference.POSITION,
        velocity=reference.VELOCITY, rates=reference.RATES, tilt=reference.TILT, axis=reference.AXIS,
        samples=measure.SAMPLES, status_code=measure.STATUS_CODE, rows=rows,
        libraries=[{"name": name, "text": s.get(".text", 0), "rodata": s.get(".rodata", 0), "data": s.get(".data", 0),
                    "bss": s.get(".bss", 0)} for name, s in sorted(libraries.items())])
    return re.sub(r"\n{3,}", "\n\n", text).strip() + "\n"


@emitter("cortex_m4", needs=("c",), tools=TOOLS)
def emit(out: Path, ctx: Context, c) -> list:
    """cortex_m4/README.md: the figures of every function a vehicle's firmware links; the figures."""
    with tempfile.TemporaryDirectory(prefix="flapsym-cortex-m4-") as work:
        figures, sizes = measure.measure_all(c.directory, ctx.vehicles, Path(work))
    write_text(out / SUBDIR / "README.md", render(figures, sizes, measure.toolchain()))
    return figures
