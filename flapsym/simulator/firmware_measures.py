"""What a built processor-in-the-loop firmware costs on the Cortex-M4, read from its build (no QEMU):
section and symbol sizes (arm-none-eabi-size, arm-none-eabi-nm), and the worst-case stack of a call chain
from GCC's -fstack-usage frames and -fcallgraph-info call graph (.su, .ci beside each object), with the
frames and calls of functions compiled elsewhere (newlib's sinf, memcpy, ...) read from the linked ELF's
disassembly. Instructions per call are the running firmware's (ProcessorInLoop.instructions)."""
from __future__ import annotations

import re
import subprocess
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from flapsym.simulator.processor_in_loop import Firmware, _tool

KINDS = {"t": "text", "r": "rodata", "d": "data", "b": "bss"}


def _run(*command: str) -> str:
    done = subprocess.run([_tool(command[0]), *command[1:]], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed: {done.stderr[-2000:]}")
    return done.stdout


def section_sizes(path: Path) -> dict[str, int]:
    """Bytes per section of an ELF, or summed over the members of a static library (.a); a function's or
    an object's own section (-ffunction-sections: .text.<name>, .rodata.<name>) counts in its kind's."""
    sizes: dict[str, int] = {}
    for line in _run("arm-none-eabi-size", "-A", str(path)).splitlines():
        words = line.split()
        if len(words) == 3 and words[0].startswith(".") and words[1].isdigit():
            kind = "." + words[0].split(".")[1]
            name = kind if kind in (".text", ".rodata", ".data", ".bss") else words[0]
            sizes[name] = sizes.get(name, 0) + int(words[1])
    return sizes


@dataclass(frozen=True)
class Symbol:
    kind: str  # text, rodata, data or bss
    size: int  # bytes


def symbol_sizes(path: Path, names=None) -> dict[str, Symbol]:
    """Each sized symbol of an ELF or a library (functions, constant tables), or those of `names` only; a
    static name several objects of a library define (the template's helpers) with their sizes summed."""
    found: dict[str, Symbol] = {}
    for line in _run("arm-none-eabi-nm", "--size-sort", "-S", str(path)).splitlines():
        words = line.split()
        if len(words) == 4 and words[2].lower() in KINDS:
            size = int(words[1], 16) + (found[words[3]].size if words[3] in found else 0)
            found[words[3]] = Symbol(KINDS[words[2].lower()], size)
    if names is None:
        return found
    missing = [n for n in names if n not in found]
    if missing:
        raise KeyError(f"no sized symbol {', '.join(missing)} in {path}")
    return {n: found[n] for n in names}


@dataclass(frozen=True)
class StackBound:
    bytes: int  # the deepest chain's frames summed: a bound, as every frame counts its largest extent
    chain: tuple[tuple[str, int], ...]  # that chain: (function, frame bytes) from the root down
    from_disassembly: tuple[str, ...]  # functions on it without a .su frame (compiled elsewhere: newlib)


_NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
_EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
_FRAME = re.compile(r"\\n(\d+) bytes \((\w+(?:,\w+)*)\)")


def _bare(title: str) -> str:
    """A .ci title's function name: statics are titled <file>:<name>."""
    return title.rsplit(":", 1)[-1]


@cache
def _disassembly(elf: Path) -> tuple[dict[str, int], dict[str, frozenset[str]]]:
    """Per function of the linked ELF: the bytes its pushes and sp subtractions take (all of them, so a
    bound), and the functions it calls or tail-calls ("<indirect>" for a call through a register)."""
    frames: dict[str, int] = {}
    calls: dict[str, set[str]] = {}
    current = None
    for line in _run("arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)).splitlines():
        head = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if head:
            current = head.group(1)
            frames[current], calls[current] = 0, set()
            continue
        parts = line.split("\t")
        if current is None or len(parts) < 3:
            continue
        op, args = parts[1].strip(), parts[2]
        if op in ("push", "push.w") or (op.startswith("stmdb") and args.startswith("sp!")):
            frames[current] += 4 * _registers(args)
        elif op == "vpush" or (op.startswith("vstmdb") and args.startswith("sp!")):
            frames[current] += (8 if re.search(r"\bd\d", args) else 4) * _registers(args)
        elif op.split(".")[0] in ("sub", "subw") and re.match(r"sp, (sp, )?#\d+", args):
            frames[current] += int(args.rsplit("#", 1)[1].split()[0])
        elif op.split(".")[0] in ("bl", "b", "blx") and "<" in args:
            target = args.split("<", 1)[1].split(">")[0]
            if "+" not in target and target != current:
                calls[current].add(target)
        elif op.startswith("blx"):
            calls[current].add("<indirect>")
    return frames, {k: frozenset(v) for k, v in calls.items()}


def _registers(args: str) -> int:
    """Registers in a list such as {r4, r5, lr} or {d8-d11}."""
    count = 0
    for item in args[args.index("{") + 1:args.index("}")].split(","):
        ends = re.findall(r"\d+", item)
        count += int(ends[1]) - int(ends[0]) + 1 if "-" in item else 1
    return count


def _call_graph(build_dir: Path) -> tuple[dict[str, int], dict[str, set[str]]]:
    """Frames and calls by the .ci titles: a static function's is <file>:<name>, so the same static helper
    in two sources (each generated source has its copy of flapsym_check_domains) keeps its own frame."""
    frames: dict[str, int] = {}
    calls: dict[str, set[str]] = {}
    found = sorted(p for p in build_dir.rglob("*.ci") if "CompilerId" not in str(p))
    if not found:
        raise RuntimeError(f"no .ci call graphs in {build_dir}: the compiler must support -fcallgraph-info=su")
    for path in found:
        text = path.read_text()
        for title, label in _NODE.findall(text):
            frame = _FRAME.search(label)
            if frame:
                if "dynamic" in frame.group(2) and "bounded" not in frame.group(2):
                    raise RuntimeError(f"{_bare(title)} has a dynamic stack frame: no bound")
                frames[title] = int(frame.group(1))
        for source, target in _EDGE.findall(text):
            calls.setdefault(source, set()).add(target)
    return frames, calls


def worst_stack(firmware: Firmware, function: str) -> StackBound:
    """The worst-case stack of a call of `function` (a library function, or a command's adapter in the
    command table: its name without the file) and of everything it may call. Frames of compiled code are
    GCC's (.su, in the .ci graph); of the rest, from the ELF's disassembly. A recursion, an indirect call
    or a function found in neither raises."""
    frames, calls = _call_graph(firmware.build_dir)
    asm_frames, asm_calls = _disassembly(firmware.elf)
    elf_names = {re.sub(r"\.(constprop|isra|part)\.\d+$", "", n): n for n in asm_frames}
    root = function
    if function not in frames:
        statics = [title for title in frames if _bare(title) == function]
        if len(statics) > 1:
            raise RuntimeError(f"{function} names a static function of several files: {', '.join(statics)}")
        root = statics[0] if statics else function

    def frame_and_calls(name: str) -> tuple[int, set[str], bool]:
        if name == "__indirect_call" or name == "<indirect>":
            raise RuntimeError(f"an indirect call below {function}: no static bound")
        if name in frames:
            return frames[name], calls.get(name, set()), False
        elf_name = elf_names.get(_bare(name), _bare(name))
        if elf_name not in asm_frames:
            raise RuntimeError(f"{_bare(name)} (called below {function}) is neither compiled here nor in {firmware.elf.name}")
        return asm_frames[elf_name], set(asm_calls[elf_name]), True

    memo: dict[str, tuple[int, tuple[tuple[str, int], ...], tuple[str, ...]]] = {}

    def deepest(name: str, path: tuple[str, ...]):
        if name in path:
            raise RuntimeError(f"recursion {' -> '.join(_bare(n) for n in path + (name,))}: no static bound")
        if name not in memo:
            frame, callees, disassembled = frame_and_calls(name)
            best = (0, (), ())
            for callee in sorted(callees):
                below = deepest(callee, path + (name,))
                if below[0] > best[0]:
                    best = below
            memo[name] = (frame + best[0], ((_bare(name), frame),) + best[1],
                          ((_bare(name),) if disassembled else ()) + best[2])
        return memo[name]

    total, chain, disassembled = deepest(root, ())
    return StackBound(total, chain, disassembled)
