"""Each function of a generated C tree measured on the Cortex-M4: built into the processor-in-the-loop
firmware (one per vehicle, with the command table headers.py writes), run on QEMU's mps2-an386.

- stack: the function's own frame (GCC's -fstack-usage) and the worst case of a call with all it may call
  (firmware_measures.worst_stack: the frames along the -fcallgraph-info graph, newlib's from the disassembly);
- .text: the function's own symbol (-ffunction-sections); each library's whole sections apart;
- instructions: one call under -icount, beyond an empty command's (ProcessorInLoop.measured);
- float error: the float outputs against the exact value at the same float inputs (reference.py); a hover
  controller's, which has no declared expression, against the double build of the same C on the host.
Every number is counted or IEEE float arithmetic: it depends on the toolchain and the C, not the machine."""
from __future__ import annotations

import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

import mpmath
import numpy as np

from flapsym.derivation import papers
from flapsym.simulator import firmware_measures as measures
from flapsym.simulator.host_controller import BuiltController, build
from flapsym.simulator.processor_in_loop import ProcessorInLoop, build_firmware

from .headers import REPLY_VALUES, command_table, libraries, prototypes, read_name, structs
from .reference import DIGITS, Point, as_float, evaluate, mp, relative_error, value_of, vehicle_point

SAMPLES = 8  # the hover controller's samples over a wingbeat
STATUS_CODE = -3  # flapsym_status_string is measured at FLAPSYM_ERR_DOMAIN's


@dataclass
class Figure:
    library: str
    function: str
    frame: int
    stack: int
    through_newlib: bool
    text: int
    instructions: float
    error: float | None
    status: int


def toolchain() -> str:
    """The Arm compiler's and QEMU's versions, as the figures name them."""
    def first(cmd):
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.splitlines()[0].strip()
    gcc = first(["arm-none-eabi-gcc", "-dumpfullversion"])
    qemu = re.search(r"version (\S+)", first(["qemu-system-arm", "--version"])).group(1)
    return f"arm-none-eabi-gcc {gcc}, QEMU {qemu}"


def stack_and_text(firmware, name: str) -> tuple[int, int, bool, int]:
    bound = measures.worst_stack(firmware, name)
    text = measures.symbol_sizes(firmware.elf, [name])[name].size
    return bound.chain[0][1], bound.bytes, bool(bound.from_disassembly), text


def measure_vehicle(key: str, vehicle, generated_c: Path, work: Path, types: dict, with_general: bool,
                    with_status: bool) -> tuple[list[Figure], dict]:
    """The figures of the functions the firmware of `vehicle` links: its folded library's, its hover
    controller's, the general library's of its model when with_general, flapsym_status_string's when
    with_status."""
    include = generated_c / "include" / "flapsym"
    paper = vehicle.paper
    declared = papers.exports(paper)
    lists = libraries(generated_c)
    mine = lists[f"FLAPSYM_{key.upper()}_SOURCES"]
    general = [s for s in lists["FLAPSYM_SOURCES"] if with_general and (s == paper or s.startswith(f"{paper}_"))]
    owner = {**{f"{s}.h": "flapsym" for s in general}, **{f"{s}.h": f"flapsym_{key}" for s in mine if s != "status"}}
    functions = [f for h in owner for f in prototypes(include, h, types)]
    table = work / f"commands_{key}.c"
    table.write_text(command_table(key, functions, types, with_status))
    firmware = build_firmware(work / f"build-{key}", key, generated_c, table)
    point = vehicle_point(key, vehicle, declared)
    figures: list[Figure] = []
    hover = [f for f in functions if any(p.kind == "state" for p in f.parameters)]
    with ProcessorInLoop(firmware, timeout=30) as pil:
        for t in sorted({p.type for f in functions for p in f.of("struct")}):
            reply = pil.call(f"set_{t}", [as_float(value_of(point, n)) for n in types[t]])
            assert reply.status == 0
        for f in functions:
            if f not in hover:
                figures.append(_measure_function(pil, firmware, f, key, paper, declared, point, types, owner))
        if hover:
            double = BuiltController(build(work / f"host-{key}", key, generated_c, single=False))
            figures += measure_hover(pil, firmware, key, hover, point, declared, owner, double)
        if with_status:
            reply, instructions = pil.measured("flapsym_status_string", [float(STATUS_CODE)])
            figures.append(Figure("flapsym_status", "flapsym_status_string",
                                  *stack_and_text(firmware, "flapsym_status_string"), instructions, None, reply.status))
    sizes = {lib: measures.section_sizes(firmware.build_dir / "flapsym" / f"lib{lib}.a")
             for lib in sorted({fig.library for fig in figures})}
    return figures, {"paper": paper, "period": point.period, "libraries": sizes}


def _measure_function(pil, firmware, f, key: str, paper: str, declared, point: Point, types, owner) -> Figure:
    folded = not f.name.startswith(f"flapsym_{paper}_")
    export = declared.function(f.name.removeprefix(f"flapsym_{key}_" if folded else f"flapsym_{paper}_"))
    inputs, symbols = [], {}
    for p in f.parameters:
        if p.kind == "struct":
            names = types[p.type]
        elif p.kind == "in":
            names = [p.name]
        elif p.kind == "array":
            names = [q.name for q in export.input(p.name).quantities]
        else:
            continue
        vals = [as_float(value_of(point, n)) for n in names]
        symbols.update(dict(zip(names, vals)))
        if p.kind != "struct":
            inputs += vals
    reply, instructions = pil.measured(f.name, inputs)
    if reply.status != 0:
        raise RuntimeError(f"{f.name} returned {reply.status} at the point")
    outputs = list(reply.outputs)
    for p in f.parameters:  # the outputs a command of their own reads, in their order
        if p.kind == "out_struct":
            outputs += list(pil.call(f"read_{f.name}_{p.name}").outputs)
        elif p.kind in ("out", "out_array") and not reply.outputs:
            for c in range(-(-p.size // REPLY_VALUES)):
                outputs += list(pil.call(read_name(f.name, p.name, c)).outputs)
    values = {s: (mp(symbols[s.name]) if s.name in symbols else mp(point.exact[s]))
              for i in export.inputs for s in i.symbols if s.name in symbols or s in point.exact}
    exact, units = evaluate(export, values)
    return Figure(owner[f.header], f.name, *stack_and_text(firmware, f.name), instructions,
                  relative_error(outputs, exact, units), reply.status)


def measure_hover(pil, firmware, key: str, functions, point: Point, declared, owner, host) -> list[Figure]:
    """The controller's calls in the order a flight makes them, on QEMU and in the double build `host`."""
    by_suffix = {f.name.rsplit("_hover_", 1)[1]: f for f in functions}
    units = [q.unit for q in declared.function("flight_dynamics").input("u").quantities]
    x = [as_float(point.values[n]) for n in point.state]
    measured: dict[str, tuple] = {}

    def both(name: str, *inputs, host_call=None):
        reply, instructions = pil.measured(f"flapsym_{key}_hover_{name}", *inputs)
        if reply.status < 0:
            raise RuntimeError(f"{key}_hover_{name} returned {reply.status}")
        measured[name] = (reply, instructions, host_call() if host_call else None)
        return reply

    both("init", host_call=host.init)
    both("sample", [0.0, *x], host_call=lambda: host.sample(0.0, x))
    both("update", [0.0], host_call=lambda: host.update(0.0))
    start = both("next_start", host_call=host.next_start).outputs[0]
    for k in range(1, SAMPLES + 1):
        t = as_float(start * k / SAMPLES)
        both("sample", [t, *x], host_call=lambda t=t: host.sample(t, x))
    due = both("next_start", host_call=host.next_start).outputs[0]
    # the update when both builds' wingbeat has ended: at the float at or after both next starts
    t = np.float32(max(due, measured["next_start"][2]))
    if float(t) < max(due, measured["next_start"][2]):
        t = np.nextafter(t, np.float32(np.inf))
    both("update", [float(t)], host_call=lambda: host.update(float(t)))
    both("origins", host_call=host.origins)

    def error(name: str, double, units_of) -> float:
        return relative_error(measured[name][0].outputs, [mpmath.mpf(float(v)) for v in double], units_of)

    origins = measured["origins"][2]
    errors = {"update": error("update", measured["update"][2][0], units),
              "next_start": error("next_start", [measured["next_start"][2]], ["s"]),
              "origins": error("origins", origins, ["s"] * len(origins))}
    out = []
    for name, f in by_suffix.items():
        reply, instructions, _ = measured[name]
        out.append(Figure(owner[f.header], f.name, *stack_and_text(firmware, f.name), instructions, errors.get(name),
                          reply.status))
    return out


def measure_all(generated_c: Path, vehicles: dict, work: Path) -> tuple[list[Figure], dict]:
    """Every function of `generated_c` that the firmware of a vehicle with a folded library links, measured
    (built and run below work), in the table's order: the status strings, the general library, each vehicle's; and each
    vehicle's library sizes."""
    types = structs(generated_c / "include" / "flapsym")
    figures, sizes, measured = [], {}, set()
    folded = libraries(generated_c)  # a firmware links its vehicle's folded library: vehicles without one are not flown
    keys = [key for key in sorted(vehicles) if f"FLAPSYM_{key.upper()}_SOURCES" in folded]
    with mpmath.workdps(DIGITS):  # every reference value, the vehicle's exact ones included, at DIGITS digits
        for k, key in enumerate(keys):
            paper = vehicles[key].paper  # a model's general functions at its first vehicle's point
            found, sizes[key] = measure_vehicle(key, vehicles[key], generated_c, work, types,
                                                with_general=paper not in measured, with_status=k == 0)
            measured.add(paper)
            figures += found
    order = {"flapsym_status": 0, "flapsym": 1}
    figures.sort(key=lambda f: (order.get(f.library, 2), f.library))
    return figures, sizes
