"""Processor in the loop: C running as firmware on QEMU's mps2-an386 (Cortex-M4F, float), called from the
host one request at a time.

`build_firmware` builds firmware/ (processor_in_loop.c's request loop, a command table: by default
commands_hover.c, the vehicle's generated hover controller; that vehicle's folded library of generated/c) with firmware/cortex-m4.cmake into a
build directory, reusing the build while nothing it is made of changed. `ProcessorInLoop` starts QEMU on
it with plain pipes for semihosting stdin and stdout and calls its commands: each reply carries the
status, the outputs (as their float bits: exact both ways), the timer ticks of the call and the stack it
used. The protocol is written down at the top of firmware/processor_in_loop.c.

    firmware = build_firmware(Path("build/pil"), "robofly")
    with ProcessorInLoop(firmware) as pil:
        reply = pil.average_wrench([384.0, 0.0, 384.0, 0.0])   # reply.status, reply.outputs
        pil.instructions("average_wrench", [384.0, 0.0, 384.0, 0.0])
"""
from __future__ import annotations

import hashlib
import queue
import shutil
import subprocess
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

from flapsym.runtime import locations

FIRMWARE_SOURCE = Path(__file__).resolve().parent / "firmware"
TOOLCHAIN_FILE = FIRMWARE_SOURCE / "cortex-m4.cmake"
QEMU = "qemu-system-arm"
UNTOUCHED = 0x7FA5A5A5  # the bits every output holds before a call (processor_in_loop.c's PIL_UNTOUCHED)
TIMER_NS = 40  # CMSDK timer 0 counts the 25 MHz peripheral clock
PACKAGES = {"cmake": "cmake", "arm-none-eabi-gcc": "gcc-arm-none-eabi libnewlib-arm-none-eabi",
            QEMU: "qemu-system-arm"}


class MissingTool(RuntimeError):
    """A program the firmware's build or run needs is not on PATH."""

    def __init__(self, tool: str):
        self.tool = tool
        super().__init__(f"{tool} not found on PATH (Debian: apt-get install {PACKAGES.get(tool, tool)})")


class FirmwareError(RuntimeError):
    """The firmware refused a request (its `error ...` reply); nothing was called and it is still running."""


class FirmwareTimeout(RuntimeError):
    """No reply within the timeout: QEMU was stopped."""


class FirmwareExited(RuntimeError):
    """QEMU ended (the firmware exited or faulted) while a reply was awaited."""


def _tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise MissingTool(name)
    return path


@dataclass(frozen=True)
class Firmware:
    """A built firmware: the ELF QEMU runs, and the build directory the measurements read (.su, .ci, map)."""

    elf: Path
    build_dir: Path
    vehicle: str

    @property
    def controller_object(self) -> Path:
        """The object of the vehicle's hover controller (src/<vehicle>_hover.c) in the build."""
        found = sorted(self.build_dir.rglob(f"{self.vehicle}_hover.c.obj")) + sorted(self.build_dir.rglob(f"{self.vehicle}_hover.c.o"))
        if not found:
            raise FileNotFoundError(f"no object of {self.vehicle}_hover.c under {self.build_dir}: the vehicle has no "
                                    "generated hover controller")
        return found[0]

    @property
    def library(self) -> Path:
        """The vehicle's folded library as linked, libflapsym_<vehicle>.a."""
        return self.build_dir / "flapsym" / f"libflapsym_{self.vehicle}.a"


def build_key(compiler: str, texts, files) -> str:
    """What a build is made of: `texts` (the options that are not files), each (name, path) of `files` by
    its content, and the compiler's version."""
    h = hashlib.sha256("\0".join(texts).encode())
    for name, path in files:
        h.update(name.encode() + b"\0" + hashlib.sha256(Path(path).read_bytes()).digest())
    h.update(subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout.encode())
    return h.hexdigest()


def stamped(product: Path, stamp: Path, key: str, commands) -> None:
    """Run `commands` (each an argument list) to make `product`, unless `stamp` holds `key` (build_key's)
    from the run that made it; the stamp is written last, so an interrupted build is made again."""
    if product.is_file() and stamp.is_file() and stamp.read_text() == key:
        return
    stamp.unlink(missing_ok=True)
    for command in commands:
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
    stamp.write_text(key)


def _tree_files(*roots: Path):
    """(relative name, path) of every file below the roots, in order."""
    for root in roots:
        for path in sorted(p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts):
            yield path.relative_to(root).as_posix(), path


def generated_c_tree(generated_c: Path | None) -> Path:
    """generated_c resolved, or the checkout's generated/c; checked to be a generated/c tree."""
    if generated_c is None:
        output = locations.default_output()
        if output is None:
            raise ValueError("no generated/c outside a checkout: pass generated_c (flapsym regenerate --output DIR: DIR/c)")
        generated_c = output / "c"
    generated_c = Path(generated_c).resolve()
    if not (generated_c / "CMakeLists.txt").is_file():
        raise ValueError(f"{generated_c} is not a generated/c tree (no CMakeLists.txt)")
    return generated_c


def build_firmware(build_dir: Path, vehicle: str = "robofly", generated_c: Path | None = None,
                   commands: Path | None = None) -> Firmware:
    """Build the firmware for `vehicle` (its folded library flapsym_<vehicle>) into build_dir: MinSizeRel
    (-Os), float, with firmware/cortex-m4.cmake. generated_c: the generated/c tree (default: the
    checkout's; an installed flapsym has none, name the `c/` of `flapsym regenerate --output DIR`).
    commands: the command table (default firmware/commands_hover.c, the vehicle's hover controller). Rebuilt only when a source, the
    vehicle, the table or the compiler changed."""
    generated_c = generated_c_tree(generated_c)
    commands = Path(commands).resolve() if commands else FIRMWARE_SOURCE / "commands_hover.c"
    if not commands.is_file():
        raise ValueError(f"no command table {commands} for vehicle {vehicle!r}")
    cmake = _tool("cmake")
    compiler = _tool("arm-none-eabi-gcc")
    build_dir = Path(build_dir).resolve()
    firmware = Firmware(build_dir / "processor_in_loop.elf", build_dir, vehicle)
    key = build_key(compiler, (vehicle, str(commands)),
                    [*_tree_files(FIRMWARE_SOURCE, generated_c), ("commands", commands)])
    configure = [cmake, "-S", str(FIRMWARE_SOURCE), "-B", str(build_dir), f"-DCMAKE_TOOLCHAIN_FILE={TOOLCHAIN_FILE}",
                 f"-DFLAPSYM_DIR={generated_c}", f"-DPIL_VEHICLE={vehicle}", f"-DPIL_COMMANDS={commands}",
                 "-DCMAKE_BUILD_TYPE=MinSizeRel"]
    stamped(firmware.elf, build_dir / "firmware.key", key, (configure, [cmake, "--build", str(build_dir)]))
    return firmware


class TableController:
    """The hover controller behind a command table (firmware/commands_hover.c) with the interface of
    runtime.hover_controller.HoverController. A subclass says how a request is made (`request`: a reply
    with .status and .outputs) and whose it is (`where`, named in a refusal); `accepted` sees every reply
    that was not refused."""
    where = "command table"

    def __init__(self):
        self.limited = 0

    def request(self, name: str, *inputs):
        raise NotImplementedError

    def accepted(self, name: str, reply) -> None:
        pass

    def _checked(self, name: str, *inputs):
        reply = self.request(name, *inputs)
        if reply.status < 0:
            raise RuntimeError(f"the {self.where}'s {name} refused the call: status {reply.status}")
        self.accepted(name, reply)
        return reply

    def init(self) -> None:
        self._checked("hover_init")

    def sample(self, t: float, x) -> None:
        self._checked("hover_sample", t, *np.asarray(x, float).ravel())

    def next_start(self) -> float:
        return float(self._checked("hover_next_start").outputs[0])

    def origins(self) -> list[float]:
        return [float(v) for v in self._checked("hover_origins").outputs]

    def update(self, t: float) -> tuple[np.ndarray, bool]:
        reply = self._checked("hover_update", t)
        self.limited += reply.status == 1
        return np.array(reply.outputs, float), reply.status == 1


def float_bits(values) -> list[int]:
    """The float32 bits of each value (rounded to nearest from a double), sequences flattened."""
    flat = np.concatenate([np.atleast_1d(np.asarray(v, dtype=np.float64)).ravel() for v in values]) if values else []
    with np.errstate(over="ignore"):
        return [int(b) for b in np.asarray(flat, dtype=np.float32).view(np.uint32)]


def bits_float(bits: Sequence[int]) -> tuple[float, ...]:
    return tuple(float(x) for x in np.asarray(bits, dtype=np.uint32).view(np.float32))


@dataclass(frozen=True)
class Reply:
    status: int  # the call's: 0 FLAPSYM_OK, negative an error (no output written), 1 FLAPSYM_LIMITED
    bits: tuple[int, ...]  # each output's float bits
    ticks: int  # timer ticks (40 ns each) of all `repeat` calls
    stack_bytes: int  # the deepest stack any call used below the firmware's caller frame
    repeat: int

    @property
    def outputs(self) -> tuple[float, ...]:
        return bits_float(self.bits)

    @property
    def untouched(self) -> tuple[bool, ...]:
        """Each output left as it was before the call."""
        return tuple(b == UNTOUCHED for b in self.bits)


class ProcessorInLoop:
    """QEMU running a built firmware; a method per command of its table (`pil.average_wrench(u)`), or
    `call(name, ...)`. Inputs are floats or sequences of them, rounded to float32. Use as a context
    manager, or call `close()`: QEMU's exit code is the firmware's."""

    def __init__(self, firmware: Firmware | Path, timeout: float = 10.0, icount_shift: int = 10, qemu: str = QEMU):
        """icount_shift S: one instruction takes 2^S ns of virtual time, so a timer tick (40 ns) is 40 / 2^S
        instructions, the resolution of `instructions` (0.039 at the default 10, QEMU's largest)."""
        if not 0 <= icount_shift <= 10:
            raise ValueError(f"icount_shift {icount_shift} outside QEMU's 0-10")
        elf = firmware.elf if isinstance(firmware, Firmware) else Path(firmware)
        self.timeout = timeout
        self.icount_shift = icount_shift
        self.returncode: int | None = None
        command = [_tool(qemu), "-M", "mps2-an386", "-display", "none", "-serial", "none", "-monitor", "none",
                   "-semihosting-config", "enable=on,target=native", "-icount", f"shift={icount_shift}",
                   "-kernel", str(elf)]
        # stdin and stdout are plain pipes: no terminal multiplexer (-nographic's Ctrl-A escapes)
        self._qemu = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True, bufsize=1)
        self._lines: queue.Queue[str | None] = queue.Queue()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        banner = self._reply("start-up").split()
        if len(banner) < 3 or banner[0] != "ready":
            self._stop()
            raise RuntimeError(f"unexpected start-up line {' '.join(banner)!r}")
        self.vehicle = banner[1]
        self.stack_painted = int(banner[2])  # stack_bytes reaches this at most
        self.commands: dict[str, tuple[int | None, int | None]] = {}
        for entry in banner[3:]:
            name, inputs, outputs = entry.split(":")
            self.commands[name] = (None if inputs == "*" else int(inputs), None if outputs == "*" else int(outputs))

    def _read(self) -> None:
        for line in self._qemu.stdout:
            self._lines.put(line.rstrip("\n"))
        self._lines.put(None)

    def _stop(self) -> None:
        if self._qemu.poll() is None:
            self._qemu.kill()
        self.returncode = self._qemu.wait()

    def _reply(self, request: str, timeout: float | None = None) -> str:
        timeout = self.timeout if timeout is None else timeout
        try:
            line = self._lines.get(timeout=timeout)
        except queue.Empty:
            self._stop()
            raise FirmwareTimeout(f"no reply to {request!r} within {timeout} s; QEMU stopped") from None
        if line is None:
            self.returncode = self._qemu.wait()
            raise FirmwareExited(f"QEMU exited with {self.returncode} awaiting the reply to {request!r}: "
                                 f"{self._qemu.stderr.read()[-2000:]}")
        return line

    def request(self, line: str, timeout: float | None = None) -> str:
        """One raw request line; returns the reply line."""
        if self._qemu.poll() is not None:
            raise FirmwareExited(f"QEMU has exited ({self._qemu.returncode})")
        self._qemu.stdin.write(line + "\n")
        self._qemu.stdin.flush()
        return self._reply(line, timeout)

    def call_bits(self, name: str, bits: Sequence[int], repeat: int = 1, timeout: float | None = None) -> Reply:
        """Call `name` with inputs given as float bits, `repeat` times in a row (the outputs are the last
        call's)."""
        line = " ".join([name, str(repeat), *(f"{b:08x}" for b in bits)])
        reply = self.request(line, timeout)
        words = reply.split()
        if words[:1] == ["error"]:
            raise FirmwareError(f"{reply[6:]} (request {line[:200]!r})")
        if words[:1] != ["ok"] or len(words) < 4:
            raise RuntimeError(f"unexpected reply {reply!r} to {line[:200]!r}")
        ticks = int(words[2])
        if ticks == 0xFFFFFFFF:
            raise FirmwareError(f"{name}: the timer wrapped (2^32 ticks or more); call with a smaller repeat")
        return Reply(int(words[1]), tuple(int(w, 16) for w in words[4:]), ticks, int(words[3]), repeat)

    def call(self, name: str, *inputs, repeat: int = 1, timeout: float | None = None) -> Reply:
        return self.call_bits(name, float_bits(inputs), repeat, timeout)

    def __getattr__(self, name: str):
        if name.startswith("_") or name not in self.__dict__.get("commands", {}):
            raise AttributeError(name)
        return partial(self.call, name)

    @property
    def resolution(self) -> float:
        """Instructions per timer tick: what `instructions` is exact to."""
        return TIMER_NS / 2 ** self.icount_shift

    def instructions(self, name: str, *inputs, repeat: int = 1) -> float:
        """Instructions one call of `name` takes beyond an empty command's (`nop`, called the same way and
        timed the same way: the difference drops the timer readings and the dispatch), averaged over
        `repeat` calls in a row. Exact to `resolution / repeat`."""
        return self.measured(name, *inputs, repeat=repeat)[1]

    def measured(self, name: str, *inputs, repeat: int = 1) -> tuple[Reply, float]:
        """The reply of `name` and its `instructions`, from the same calls (for a command whose state
        changes with each call, such as a controller's update)."""
        reply = self.call(name, *inputs, repeat=repeat)
        ticks = reply.ticks - self.call("nop", repeat=repeat).ticks
        return reply, ticks * self.resolution / repeat

    def close(self, code: int = 0, timeout: float | None = None) -> int:
        """Ask the firmware to exit with `code`; returns QEMU's exit code (the firmware's)."""
        if self._qemu.poll() is None:
            try:
                reply = self.request(f"quit {code}", timeout)
                if reply != f"bye {code}":
                    raise RuntimeError(f"unexpected reply {reply!r} to quit")
                self.returncode = self._qemu.wait(timeout=self.timeout if timeout is None else timeout)
            finally:
                self._stop()
        else:
            self.returncode = self._qemu.returncode
        self._reader.join(timeout=5)
        for stream in (self._qemu.stdin, self._qemu.stdout, self._qemu.stderr):
            stream.close()
        return self.returncode

    def __enter__(self) -> ProcessorInLoop:
        return self

    def __exit__(self, *exc) -> None:
        if self._qemu.poll() is None:
            if exc[0] is None:
                self.close()
            else:
                self._stop()
