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
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from .processor_in_loop import FIRMWARE_SOURCE, MissingTool, generated_c_tree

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
    sources = [FIRMWARE_SOURCE / s for s in SOURCES]
    sources += [tree / "src" / f"{vehicle}.c", tree / "src" / f"{vehicle}_hover.c", tree / "src" / "status.c"]
    if not (tree / "src" / f"{vehicle}_hover.c").is_file():
        raise ValueError(f"{tree} has no hover controller for vehicle {vehicle!r} (src/{vehicle}_hover.c)")
    compiler = _compiler()
    flags = [*FLAGS, *(["-DFLAPSYM_SINGLE_PRECISION"] if single else []), f"-I{tree / 'include'}",
             f"-I{FIRMWARE_SOURCE}", f'-DPIL_VEHICLE_NAME="{vehicle}"',
             f'-DPIL_HOVER_HEADER="flapsym/{vehicle}_hover.h"', f"-DPIL_HOVER_PREFIX=flapsym_{vehicle}_hover"]
    h = hashlib.sha256("\0".join([compiler, *flags]).encode())
    for path in [*sources, *sorted((tree / "include").rglob("*.h")), FIRMWARE_SOURCE / "processor_in_loop.h"]:
        h.update(path.name.encode() + b"\0" + hashlib.sha256(path.read_bytes()).digest())
    h.update(subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout.encode())
    build_dir = Path(build_dir).resolve()
    build_dir.mkdir(parents=True, exist_ok=True)
    library = build_dir / f"{vehicle}_hover_{'float' if single else 'double'}.so"
    stamp = library.with_suffix(".key")
    if library.is_file() and stamp.is_file() and stamp.read_text() == h.hexdigest():
        return library
    stamp.unlink(missing_ok=True)
    command = [compiler, *flags, *map(str, sources), "-lm", "-o", str(library)]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
    stamp.write_text(h.hexdigest())
    return library


class BuiltController:
    """A built library's controller with the interface of runtime.hover_controller.HoverController (and
    of the firmware's, hover_on_processor.FirmwareController): values go in rounded to its precision."""

    def __init__(self, library: Path):
        self._lib = ctypes.CDLL(str(library))
        self._lib.pil_host_name.restype = ctypes.c_char_p
        self.real = np.float32 if self._lib.pil_host_real_bytes() == 4 else np.float64
        self._commands = {self._lib.pil_host_name(i).decode(): (i, self._lib.pil_host_outputs(i))
                          for i in range(self._lib.pil_host_count())}
        self.limited = 0

    def __getstate__(self):
        raise TypeError("a BuiltController holds a loaded library: build it again in the other process")

    def _call(self, name: str, *inputs) -> tuple[int, np.ndarray]:
        index, outputs = self._commands[name]
        values = [np.ravel(np.asarray(v, float)) for v in inputs]
        given = np.ascontiguousarray(np.concatenate(values) if values else np.zeros(1), dtype=self.real)
        out = np.zeros(max(outputs, 1), dtype=self.real)
        status = self._lib.pil_host_call(index, given.ctypes.data_as(ctypes.c_void_p), out.ctypes.data_as(ctypes.c_void_p))
        if status < 0:
            raise RuntimeError(f"the built controller's {name} refused the call: status {status}")
        return status, out[:outputs].astype(float)

    def init(self) -> None:
        self._call("hover_init")

    def sample(self, t: float, x) -> None:
        self._call("hover_sample", t, x)

    def next_start(self) -> float:
        return float(self._call("hover_next_start")[1][0])

    def origins(self) -> list[float]:
        return [float(v) for v in self._call("hover_origins")[1]]

    def update(self, t: float) -> tuple[np.ndarray, bool]:
        status, u = self._call("hover_update", t)
        self.limited += status == 1
        return u, status == 1
