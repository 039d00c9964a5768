"""Per-function figures of the generated C library on the Cortex-M4, as a firmware review asks for them.

For every function generated/c exports (each model's general functions, each vehicle's folded functions and
its hover controller's calls, flapsym_status_string), in the float build optimised for size (MinSizeRel, -Os)
for the Cortex-M4F of flapsym/simulator/firmware/cortex-m4.cmake, as the processor-in-the-loop firmware builds
it (simulator.processor_in_loop.build_firmware, one firmware per vehicle, with a command table this script
writes from the headers: a command per function, its struct inputs set beforehand by commands of their own):

- stack: the function's own frame (GCC's -fstack-usage) and the worst case of a call with everything it may
  call (simulator.firmware_measures.worst_stack: the frames along the -fcallgraph-info graph, newlib's from
  the linked ELF's disassembly; through sinf and cosf that includes newlib's reduction of large arguments);
- .text: the function's own code (-ffunction-sections: its symbol's size), the static helpers it shares with
  the other functions of its source apart (each library's whole .text and .rodata below its table);
- instructions: one call on QEMU's mps2-an386 under -icount (ProcessorInLoop.measured: beyond an empty
  command's, so the timer readings and the dispatch drop out; the adapter's few instructions loading the
  arguments stay in), at the point below;
- float error: the float build's outputs on QEMU against the model's exact value at the same inputs (each
  rounded to float, as the call received them; a folded function's vehicle values as the model gives them,
  so their rounding to float constants counts), from the declaration's SymPy expressions in mpmath at 30
  digits: per output unit, the largest |float - exact| relative to the largest |exact| of that unit, the
  worst unit's, to 2 significant digits. The hover controller, which has no declared expression, against
  the double build of the same C (flapsym.runtime.hover_controller) given the same float inputs: its double
  error, some 1e-16, is far below the digits shown.

Every number depends on the Arm toolchain and QEMU (named in the section) and on generated/c, never on the
machine: QEMU's float arithmetic is IEEE's, newlib's sinf the same code everywhere, the reference mpmath's.

The points: each vehicle's values (the model's folded_values of its file: the lumped parameters, mass,
gravity and what follows from them), its body record, its geometry; the wing inputs at the hover trim (the
declared hover_trim's u; an input it does not give, such as a bob-weight, at 0; a one-wing function the
left wing's); t at 0.3 of the wingbeat, inside its first half-stroke (no stroke reversal near); the wingbeat
origins at 0; the state near hover (STATE below, the hover attitude turned by 0.1 rad). The hover controller:
init, a sample at t = 0, its first update, 8 samples over the wingbeat, then the update at next_start: the
figures are those of that last sample and update.

The section is printed; with --write it replaces "## C library on the Cortex-M4, per function" in
BENCHMARKS.md (the rest kept). Without cmake, arm-none-eabi-gcc or qemu-system-arm it is skipped.

    .venv/bin/python benchmarks/embedded_figures.py [--write] [--json FILE]
"""
from __future__ import annotations

import json
import math
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import mpmath
import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from flapsym.codegen.backends.c.library_readme import FIGURES_SECTION  # noqa: E402
from flapsym.derivation import papers  # noqa: E402
from flapsym.runtime import vehicle_files  # noqa: E402
from flapsym.runtime.hover_controller import HoverController  # noqa: E402
from flapsym.runtime.models import model  # noqa: E402
from flapsym.simulator import firmware_measures as measures  # noqa: E402
from flapsym.simulator.processor_in_loop import (FIRMWARE_SOURCE, MissingTool, ProcessorInLoop, bits_float,  # noqa: E402
                                                 build_firmware, float_bits)
from sections import publish, section_parser  # noqa: E402

GENERATED_C = ROOT / "generated" / "c"
INCLUDE = GENERATED_C / "include" / "flapsym"
DIGITS = 30  # the reference's working precision
PHASE = 0.3  # t as a fraction of the wingbeat
SAMPLES = 8  # the hover controller's samples over a wingbeat
STATUS_CODE = -3  # flapsym_status_string is timed at FLAPSYM_ERR_DOMAIN's
# the most floats a request or reply of the firmware carries (firmware/processor_in_loop.h)
REPLY_VALUES = int(re.search(r"#define PIL_MAX_VALUES (\d+)",
                             (FIRMWARE_SOURCE / "processor_in_loop.h").read_text()).group(1))
# The state near hover: position (m), velocity (m/s) and body rates (rad/s) off their hover values of 0, the
# attitude the hover quaternion turned by TILT rad about AXIS (body frame): every term of the dynamics at work.
POSITION, VELOCITY, RATES = (0.01, -0.02, 0.005), (0.1, -0.2, 0.05), (0.5, -1.0, 2.0)
TILT, AXIS = 0.1, (1.0, 2.0, 3.0)


def as_float(x) -> float:
    """x as the float32 the firmware receives, as a double."""
    return bits_float(float_bits([float(x)]))[0]


# ----------------------------------------------------------------------------------------- the headers

@dataclass(frozen=True)
class Parameter:
    """One C parameter: kind "in" (flapsym_real), "array" (const flapsym_real[n]), "struct" (const struct
    of flapsym_real fields *), "out" (flapsym_real *), "out_array", "out_struct", or "state" (a pointer to a
    controller's memory)."""
    kind: str
    name: str
    type: str = "flapsym_real"
    size: int = 1


@dataclass(frozen=True)
class Prototype:
    name: str
    header: str
    parameters: tuple[Parameter, ...]

    def of(self, *kinds: str) -> list[Parameter]:
        return [p for p in self.parameters if p.kind in kinds]


def structs() -> dict[str, list[str]]:
    """Every struct type of flapsym_real fields the headers define, with its fields in order."""
    out = {}
    for path in sorted(INCLUDE.glob("*.h")):
        for body, name in re.findall(r"typedef struct \{\n(.*?)\n\} (\w+);", path.read_text(), re.S):
            fields = [line for line in body.splitlines() if line.strip() and not line.strip().startswith(("/*", "*"))]
            if all(re.match(r"\s*flapsym_real \w+;", f) for f in fields):
                out[name] = re.findall(r"flapsym_real (\w+);", body)
    return out


def prototypes(header: str, types: dict[str, list[str]]) -> list[Prototype]:
    """The int-returning functions a header declares, their parameters classified (array lengths given by a
    macro of the header resolved)."""
    text = (INCLUDE / header).read_text()
    macros = {k: int(v) for k, v in re.findall(r"^#define (\w+) (\d+)$", text, re.M)}
    out = []
    for name, params in re.findall(r"^int (flapsym_\w+)\((.*)\);$", text, re.M):
        parsed = []
        for p in params.split(", "):
            if (m := re.fullmatch(r"(const )?flapsym_real (\w+)\[(\w+)\]", p)):
                size = int(m.group(3)) if m.group(3).isdigit() else macros[m.group(3)]
                parsed.append(Parameter("array" if m.group(1) else "out_array", m.group(2), size=size))
            elif (m := re.fullmatch(r"flapsym_real (\w+)", p)):
                parsed.append(Parameter("in", m.group(1)))
            elif (m := re.fullmatch(r"flapsym_real \*(\w+)", p)):
                parsed.append(Parameter("out", m.group(1)))
            elif (m := re.fullmatch(r"(const )?(\w+) \*(\w+)", p)):
                const, kind, pname = m.groups()
                if kind not in types:
                    parsed.append(Parameter("state", pname, kind))
                else:
                    parsed.append(Parameter("struct" if const else "out_struct", pname, kind, len(types[kind])))
            else:
                raise ValueError(f"{header}: unparsed parameter {p!r} of {name}")
        out.append(Prototype(name, header, tuple(parsed)))
    return out


def libraries() -> dict[str, list[str]]:
    """Each library's sources (stems) as generated/c/sources.mk lists them, by its Make variable."""
    text = (GENERATED_C / "sources.mk").read_text()
    return {name: re.findall(r"\$\(FLAPSYM_DIR\)/src/(\w+)\.c", value)
            for name, value in re.findall(r"^(FLAPSYM_\w*SOURCES) := ((?:.*\\\n)*.*)$", text, re.M)}


# ------------------------------------------------------------------------------------- the command table

def read_name(function: str, output: str, piece: int) -> str:
    """The command reading piece `piece` (REPLY_VALUES values each) of a spilled output."""
    return f"read_{function}_{output}" + (f"_{piece}" if piece else "")


def command_table(key: str, functions: list[Prototype], types: dict[str, list[str]], with_status: bool) -> str:
    """A processor-in-the-loop command table (firmware/processor_in_loop.h) calling each function: a struct
    input is a static the command set_<type> fills; a struct output a static read_<function>_<name> reads;
    a controller's memory a static of its type."""
    headers = sorted({f.header for f in functions} | ({"status.h"} if with_status else set()))
    lines = [f"/* Written by benchmarks/embedded_figures.py for {key}: a command per function of "
             f"{', '.join(headers)}. */", *(f'#include "flapsym/{h}"' for h in headers),
             '#include "processor_in_loop.h"', "", f'const char pil_vehicle[] = "{key}";', ""]
    rows = []
    used = {p.type for f in functions for p in f.of("struct")}
    for t in sorted(used):
        fields = types[t]
        lines += [f"static {t} in_{t};", f"static int set_{t}(const flapsym_real *in, flapsym_real *out)", "{",
                  "    (void)out;", *(f"    in_{t}.{f} = in[{k}];" for k, f in enumerate(fields)),
                  "    return 0;", "}", ""]
        rows.append((f"set_{t}", len(fields), 0))
    for t in sorted({p.type for f in functions for p in f.of("state")}):
        lines += [f"static {t} state_{t};", ""]
    for f in functions:
        args, k, o = [], 0, 0
        # outputs that would not fit a reply go to statics of their own, each read by a command
        spill = sum(p.size for p in f.of("out", "out_array")) > REPLY_VALUES
        for p in f.parameters:
            if spill and p.kind in ("out", "out_array"):
                static = f"out_{f.name}_{p.name}"
                lines.append(f"static flapsym_real {static}[{p.size}];")
                # read in pieces a reply holds (a 12 x 12 matrix is three)
                for c, start in enumerate(range(0, p.size, REPLY_VALUES)):
                    n = min(REPLY_VALUES, p.size - start)
                    lines += [f"static int {read_name(f.name, p.name, c)}(const flapsym_real *in, flapsym_real *out)",
                              "{", "    int k;", "    (void)in;", f"    for (k = 0; k < {n}; ++k) {{",
                              f"        out[k] = {static}[{start} + k];", "    }", "    return 0;", "}", ""]
                    rows.append((read_name(f.name, p.name, c), 0, n))
                lines.append("")
                args.append(static)
                continue
            if p.kind == "struct":
                args.append(f"&in_{p.type}")
            elif p.kind == "state":
                args.append(f"&state_{p.type}")
            elif p.kind == "in":
                args.append(f"in[{k}]")
                k += 1
            elif p.kind == "array":
                args.append(f"&in[{k}]")
                k += p.size
            elif p.kind in ("out", "out_array"):
                args.append(f"&out[{o}]")
                o += p.size
            else:  # out_struct
                static = f"out_{f.name}_{p.name}"
                fields = types[p.type]
                lines += [f"static {p.type} {static};",
                          f"static int read_{f.name}_{p.name}(const flapsym_real *in, flapsym_real *out)", "{",
                          "    (void)in;", *(f"    out[{j}] = {static}.{fd};" for j, fd in enumerate(fields)),
                          "    return 0;", "}", ""]
                rows.append((f"read_{f.name}_{p.name}", 0, len(fields)))
                args.append(f"&{static}")
        lines += [f"static int call_{f.name}(const flapsym_real *in, flapsym_real *out)", "{",
                  *(["    (void)in;"] if k == 0 else []), *(["    (void)out;"] if o == 0 else []),
                  f"    return {f.name}({', '.join(args)});", "}", ""]
        rows.append((f.name, k, o))
    if with_status:
        lines += ["static int call_flapsym_status_string(const flapsym_real *in, flapsym_real *out)", "{",
                  "    (void)out;", "    return (flapsym_status_string((int)in[0])[0] == 'F') ? 0 : 1;", "}", ""]
        rows.append(("flapsym_status_string", 1, 0))
    entries = {name: f"call_{name}" for name, _, _ in rows if not name.startswith(("set_", "read_"))}
    lines += ["const pil_command pil_commands[] = {",
              *(f'    {{"{name}", {i}, {o}, {entries.get(name, name)}}},' for name, i, o in rows), "};",
              "const int pil_command_count = (int)(sizeof pil_commands / sizeof pil_commands[0]);", ""]
    return "\n".join(lines)


# ------------------------------------------------------------------------------------- points, reference

def mp(x) -> mpmath.mpf:
    return mpmath.mpf(str(sp.N(x, DIGITS + 10))) if isinstance(x, sp.Basic) else mpmath.mpf(float(x))


def quaternion_product(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def near_hover(hover_quaternion) -> dict[str, float]:
    norm = math.sqrt(sum(a * a for a in AXIS))
    turn = (math.cos(TILT / 2), *(math.sin(TILT / 2) * a / norm for a in AXIS))
    q = quaternion_product(hover_quaternion, turn)
    names = ("p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z")
    return dict(zip(names, (*POSITION, *VELOCITY, *q, *RATES)))


@dataclass
class Point:
    """Each declared quantity's value at the vehicle, by name, and the vehicle's exact values by symbol."""
    values: dict[str, float]
    exact: dict  # symbol -> SymPy number: what a folded function has compiled in
    period: float
    state: tuple[str, ...]  # the flight state's names, in order


def evaluate(export, values: dict) -> list:
    """The declared outputs of `export` (flattened in the C order) at values {symbol: mpf}, and the unit of
    each entry."""
    exprs, units = [], []
    for o in export.outputs:
        m = o.values()
        cols = o.cols or (None,)
        for i, row in enumerate(o.rows):
            for j, col in enumerate(cols):
                exprs.append(m[i, j])
                units.append(row.unit if col is None else f"{row.unit}/{col.unit}")
    symbols = sorted(set().union(*[sp.sympify(e).free_symbols for e in exprs]), key=str)
    missing = [str(s) for s in symbols if s not in values]
    if missing:
        raise KeyError(f"{export.name}: no value for {', '.join(missing)}")
    f = sp.lambdify(symbols, exprs, modules="mpmath")
    return [mpmath.mpf(v) for v in f(*[values[s] for s in symbols])], units


def vehicle_point(key: str, vehicle, declared) -> Point:
    flight = model(vehicle.paper).flight
    exact = model(vehicle.paper).load("folded_values")(vehicle, lambda x: sp.Rational(float(x)))
    values = {str(s): float(sp.N(v, 20)) for s, v in exact.items()}
    values.update(vehicle_files.geometry(vehicle))
    body = papers.exports(vehicle.paper).function("flight_dynamics").input("body")
    values.update(dict(zip((q.name for q in body.quantities), vehicle_files.body(vehicle))))
    trim = declared.function("hover_trim")
    outputs, _ = evaluate(trim, {s: mp(exact[s]) if s in exact else mp(values[s.name])
                                 for i in trim.inputs for s in i.symbols})
    wing = [q.name for q in declared.function("average_wrench").input("u").quantities]
    flat, u = iter(outputs), None
    for o in trim.outputs:
        got = [float(next(flat)) for _ in range(o.size)]
        if [c.name for c in o.rows] == wing:  # the trim input, an entry per wing input
            u = got
        elif o.kind == "scalar":  # a hover frequency, where no other value has the name
            values.setdefault(o.name, got[0])
    if u is None:
        raise ValueError(f"{key}: hover_trim gives no output named after the wing inputs {wing}")
    values.update(dict(zip(wing, u)))
    p = [values[q.name] for q in declared.function("average_wrench").input("p").quantities]
    period = flight.wingbeats(np.array(p), np.array(u))[0]
    values["t"] = PHASE * period
    state = near_hover(flight.hover_quaternion)
    values.update(state)
    return Point(values, exact, period, tuple(state))


def value_of(point: Point, name: str) -> float:
    """A quantity's value: its own, or a one-wing input's (omega for omega_L), or 0 (a wingbeat origin, a
    bob-weight the trim does not set)."""
    for candidate in (name, f"{name}_L", f"{name}_l"):
        if candidate in point.values:
            return point.values[candidate]
    return 0.0


def relative_error(measured, exact, units) -> float:
    """Per unit, the largest |measured - exact| over the largest |exact|; the worst unit's."""
    worst = 0.0
    for unit in set(units):
        idx = [k for k, u in enumerate(units) if u == unit]
        scale = max(abs(exact[k]) for k in idx)
        diff = max(abs(mpmath.mpf(measured[k]) - exact[k]) for k in idx)
        if scale == 0:
            if diff != 0:
                raise ArithmeticError(f"outputs of unit {unit} are exactly 0, measured {diff}")
            continue
        worst = max(worst, float(diff / scale))
    return worst


# ------------------------------------------------------------------------------------------ measuring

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


def stack_and_text(firmware, name: str) -> tuple[int, int, bool, int]:
    bound = measures.worst_stack(firmware, name)
    text = measures.symbol_sizes(firmware.elf, [name])[name].size
    return bound.chain[0][1], bound.bytes, bool(bound.from_disassembly), text


def measure_vehicle(key: str, tmp: Path, types: dict, with_status: bool) -> tuple[list[Figure], dict]:
    vehicle = vehicle_files.load(ROOT / "flapsym" / "vehicles" / f"{key}.toml")
    paper = vehicle.paper
    declared = papers.exports(paper)
    lists = libraries()
    mine = lists[f"FLAPSYM_{key.upper()}_SOURCES"]
    general = [s for s in lists["FLAPSYM_SOURCES"] if s == paper or s.startswith(f"{paper}_")]
    owner = {**{f"{s}.h": "flapsym" for s in general}, **{f"{s}.h": f"flapsym_{key}" for s in mine if s != "status"}}
    functions = [f for h in owner for f in prototypes(h, types)]
    table = tmp / f"commands_{key}.c"
    table.write_text(command_table(key, functions, types, with_status))
    firmware = build_firmware(tmp / f"build-{key}", key, GENERATED_C, table)
    point = vehicle_point(key, vehicle, declared)
    figures: list[Figure] = []
    hover = [f for f in functions if any(p.kind == "state" for p in f.parameters)]
    with ProcessorInLoop(firmware, timeout=30) as pil:
        for t in sorted({p.type for f in functions for p in f.of("struct")}):
            reply = pil.call(f"set_{t}", [as_float(value_of(point, n)) for n in types[t]])
            assert reply.status == 0
        for f in functions:
            if f in hover:
                continue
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
            error = relative_error(outputs, exact, units)
            figures.append(Figure(owner[f.header], f.name, *stack_and_text(firmware, f.name), instructions, error,
                                  reply.status))
        if hover:
            figures += measure_hover(pil, firmware, key, hover, point, declared, owner)
        if with_status:
            reply, instructions = pil.measured("flapsym_status_string", [float(STATUS_CODE)])
            figures.append(Figure("flapsym_status", "flapsym_status_string",
                                  *stack_and_text(firmware, "flapsym_status_string"), instructions, None, reply.status))
    sizes = {lib: measures.section_sizes(firmware.build_dir / "flapsym" / f"lib{lib}.a")
             for lib in sorted({fig.library for fig in figures})}
    return figures, {"paper": paper, "period": point.period, "libraries": sizes}


def measure_hover(pil, firmware, key: str, functions, point: Point, declared, owner) -> list[Figure]:
    """The controller's calls in the order a flight makes them, on QEMU and in the double build beside it."""
    by_suffix = {f.name.rsplit("_hover_", 1)[1]: f for f in functions}
    units = [q.unit for q in declared.function("flight_dynamics").input("u").quantities]
    x = [as_float(point.values[n]) for n in point.state]
    host = HoverController(key)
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


# ------------------------------------------------------------------------------------------- the section

def significant(x: float | None) -> str:
    if x is None:
        return "-"
    return "0" if x == 0 else f"{x:.1e}"


def tool_versions() -> str:
    def first(cmd):
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.splitlines()[0].strip()
    gcc = first(["arm-none-eabi-gcc", "-dumpfullversion"])
    qemu = re.search(r"version (\S+)", first(["qemu-system-arm", "--version"])).group(1)
    return f"arm-none-eabi-gcc {gcc}, QEMU {qemu}"


def report(figures: list[Figure], vehicles: dict, tools: str) -> str:
    lines = [f"## {FIGURES_SECTION}", "",
             f"Written by `python benchmarks/embedded_figures.py` on {time.strftime('%Y-%m-%d', time.gmtime())} with "
             f"{tools}; every number below depends on these and on `generated/c` only, not on the machine that "
             "measured it (instructions are counted, not timed; the float results are QEMU's IEEE arithmetic, "
             "the reference mpmath's).", "",
             "Each function of `generated/c` in the float build optimised for size (`-Os`, MinSizeRel, "
             "`-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections`), linked into "
             "the processor-in-the-loop firmware with a command table written from the headers and run on "
             "QEMU's `mps2-an386`. Stack: the function's own frame (`-fstack-usage`) and the worst case of a call "
             "with all it may call (the frames along the `-fcallgraph-info` graph; newlib's, from the "
             "disassembly: marked * where the deepest chain runs through newlib, whose `sinf`/`cosf` reduce large "
             "arguments in `__kernel_rem_pio2f`, a path the library's reduced phases never take). `.text`: the "
             "function's own symbol; the static helpers a source's functions share count in the library's "
             "total below. Instructions: one call at the point, beyond an empty command's (the adapter's "
             "argument loads, a few instructions, included). Float error: the float outputs against the "
             "model's exact value at the same float inputs (mpmath, 30 digits, from the declared SymPy "
             "expressions; a folded function's vehicle values exact, so their rounding to float constants "
             "counts), per output unit the largest difference over the largest magnitude, the worst unit's, "
             "to 2 significant digits; a hover controller's against its double build given the same inputs "
             "(on the host: its own error, about 1e-16, and the last bits glibc's sin and cos may differ by "
             "between machines, are far below the digits shown).", "",
             f"The point, per vehicle: its file's values (parameters, body, geometry), the wing inputs at the "
             f"hover trim (one wing's for a one-wing function; an input the trim does not give at 0), t = "
             f"{PHASE} of the wingbeat, the wingbeat origins at 0, the state near hover (position "
             f"{POSITION} m, velocity {VELOCITY} m/s, body rates {RATES} rad/s, the hover attitude turned by "
             f"{TILT} rad about {AXIS} in the body frame). A hover controller: init, a sample at t = 0, its "
             f"first update, {SAMPLES} samples over the wingbeat, then the update at `next_start`; the figures "
             f"of a sample and an update are those last ones. `flapsym_status_string` at code {STATUS_CODE}.", "",
             "| library | function | own frame [B] | stack, worst call [B] | `.text` [B] | instructions | float error |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    for f in figures:
        lines.append(f"| `{f.library}` | `{f.function}` | {f.frame} | {f.stack}{'*' if f.through_newlib else ''} | "
                     f"{f.text} | {f.instructions:.0f} | {significant(f.error)} |")
    lines += ["", "Whole libraries (`arm-none-eabi-size -A` of each archive, the same build):", "",
              "| library | `.text` [B] | `.rodata` [B] | `.data` [B] | `.bss` [B] |", "| --- | ---: | ---: | ---: | ---: |"]
    seen = {}
    for entry in vehicles.values():
        seen.update(entry["libraries"])
    for lib, s in sorted(seen.items()):
        lines.append(f"| `{lib}` | {s.get('.text', 0)} | {s.get('.rodata', 0)} | {s.get('.data', 0)} | {s.get('.bss', 0)} |")
    return "\n".join(lines) + "\n"


def measure_all(directory: Path) -> tuple[list[Figure], dict]:
    """Every exported function's figures (built and run below directory), in the section's order: the
    status strings, the general library, each vehicle's; and each vehicle's library sizes."""
    types = structs()
    figures, vehicles = [], {}
    with mpmath.workdps(DIGITS):  # every reference value, the vehicle's exact ones included, at DIGITS digits
        for k, path in enumerate(vehicle_files.default_files()):
            found, vehicles[path.stem] = measure_vehicle(path.stem, directory, types, with_status=k == 0)
            figures += found
    order = {"flapsym_status": 0, "flapsym": 1}
    figures.sort(key=lambda f: (order.get(f.library, 2), f.library))
    return figures, vehicles


def parser():
    p = section_parser(__doc__.splitlines()[0])
    p.add_argument("--json", type=Path, help="also write the figures to this file")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        tools = tool_versions()  # the Arm toolchain and QEMU, or the section is skipped
    except (OSError, subprocess.CalledProcessError) as missing:
        print(f"skipped: {missing} (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm)")
        return 0
    with tempfile.TemporaryDirectory(prefix="flapsym-figures-") as d:
        try:
            figures, vehicles = measure_all(Path(d))
        except MissingTool as missing:  # cmake
            print(f"skipped: {missing}")
            return 0
    for f in figures:
        print(f"{f.function:48} frame {f.frame:4} stack {f.stack:5}{'*' if f.through_newlib else ' '} .text {f.text:5} "
              f"instructions {f.instructions:8.0f} float error {significant(f.error)}")
    if args.json:
        args.json.write_text(json.dumps({"figures": [f.__dict__ for f in figures], "vehicles": vehicles}, indent=2))
    publish(report(figures, vehicles, tools), args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
