"""The generated hover controller built for the host in either precision and called through ctypes:
firmware/commands_hover.c's table (the firmware's commands) with the vehicle's folded library, compiled
as a shared library by the host's C compiler, as the firmware is: ISO C99 (so no fused multiply-add),
every value a flapsym_real.

The float build is the Cortex-M4's arithmetic without QEMU or the Arm toolchain. What differs is the C
library: the host's sinf and cosf stand for newlib's, so a controller that calls none (the RoboFly-class
one) gives the M4's inputs bit for bit, and one that does (the MFI-class estimator) agrees to what they
differ by (tests/simulator/test_hover_on_processor.py measures both). The report's controller figures
fly both builds of the tree being generated (codegen/backends/report/controllers.py).

    library = build(Path("build/host"), "robofly", single=True)
    controller = BuiltController(library)   # init(), sample(t, x), next_start(), origins(), update(t)
"""
from __future__ import annotations

import ctypes
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .processor_in_loop import FIRMWARE_SOURCE, MissingTool, TableController, build_key, generated_c_tree, stamped

FLAGS = ("-std=c99", "-O2", "-fPIC", "-shared")
SOURCES = ("commands_hover.c", "host_library.c")


def _compiler() -> str:
    for name in (os.environ.get("CC"), "cc", "gcc"):
        if name and shutil.which(name):
            return shutil.which(name)
    raise MissingTool("cc")


def build(build_dir: Path, vehicle: str, generated_c: Path | None = None, single: bool = False) -> Path:
    """The shared library of `vehicle`'s hover controller in float (single) or double, built into
    build_dir from generated_c (default: the checkout's generated/c), again only when a source, the flags
    or the compiler changed."""
    tree = generated_c_tree(generated_c)
    if not (tree / "src" / f"{vehicle}_hover.c").is_file():
        raise ValueError(f"{tree} has no hover controller for vehicle {vehicle!r} (src/{vehicle}_hover.c)")
    sources = [FIRMWARE_SOURCE / s for s in SOURCES]
    sources += [tree / "src" / f"{vehicle}.c", tree / "src" / f"{vehicle}_hover.c", tree / "src" / "status.c"]
    compiler = _compiler()
    flags = [*FLAGS, *(["-DFLAPSYM_SINGLE_PRECISION"] if single else []), f"-I{tree / 'include'}",
             f"-I{FIRMWARE_SOURCE}", f'-DPIL_VEHICLE_NAME="{vehicle}"',
             f'-DPIL_HOVER_HEADER="flapsym/{vehicle}_hover.h"', f"-DPIL_HOVER_PREFIX=flapsym_{vehicle}_hover"]
    headers = [*sorted((tree / "include").rglob("*.h")), FIRMWARE_SOURCE / "processor_in_loop.h"]
    key = build_key(compiler, flags, [(path.name, path) for path in [*sources, *headers]])
    build_dir = Path(build_dir).resolve()
    build_dir.mkdir(parents=True, exist_ok=True)
    library = build_dir / f"{vehicle}_hover_{'float' if single else 'double'}.so"
    stamped(library, library.with_suffix(".key"), key,
            [[compiler, *flags, *map(str, sources), "-lm", "-o", str(library)]])
    return library


@dataclass(frozen=True)
class _Reply:
    status: int
    outputs: np.ndarray


class BuiltController(TableController):
    """A built library's controller with the interface of runtime.hover_controller.HoverController (and
    of the firmware's, hover_on_processor.FirmwareController): values go in rounded to its precision."""
    where = "built controller"

    def __init__(self, library: Path):
        super().__init__()
        self._lib = ctypes.CDLL(str(library))
        self._lib.pil_host_name.restype = ctypes.c_char_p
        self.real = np.float32 if self._lib.pil_host_real_bytes() == 4 else np.float64
        self._commands = {self._lib.pil_host_name(i).decode(): (i, self._lib.pil_host_outputs(i))
                          for i in range(self._lib.pil_host_count())}

    def __getstate__(self):
        raise TypeError("a BuiltController holds a loaded library: build it again in the other process")

    def request(self, name: str, *inputs) -> _Reply:
        index, outputs = self._commands[name]
        values = [np.ravel(np.asarray(v, float)) for v in inputs]
        given = np.ascontiguousarray(np.concatenate(values) if values else np.zeros(1), dtype=self.real)
        out = np.zeros(max(outputs, 1), dtype=self.real)
        status = self._lib.pil_host_call(index, given.ctypes.data_as(ctypes.c_void_p), out.ctypes.data_as(ctypes.c_void_p))
        return _Reply(status, out[:outputs].astype(float))
