"""What the firmware's command table calls, read from the generated headers as printed: each function's C
parameters classified, each library's sources (sources.mk), and the command table that calls every function
(firmware/processor_in_loop.h's pil_commands) with its struct inputs set and its large outputs read by
commands of their own."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from flapsym.simulator.processor_in_loop import FIRMWARE_SOURCE

# the most floats a request or reply of the firmware carries
REPLY_VALUES = int(re.search(r"#define PIL_MAX_VALUES (\d+)",
                             (FIRMWARE_SOURCE / "processor_in_loop.h").read_text()).group(1))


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


def structs(include: Path) -> dict[str, list[str]]:
    """Every struct type of flapsym_real fields the headers in `include` define, with its fields in order."""
    out = {}
    for path in sorted(include.glob("*.h")):
        for body, name in re.findall(r"typedef struct \{\n(.*?)\n\} (\w+);", path.read_text(), re.S):
            fields = [line for line in body.splitlines() if line.strip() and not line.strip().startswith(("/*", "*"))]
            if all(re.match(r"\s*flapsym_real \w+;", f) for f in fields):
                out[name] = re.findall(r"flapsym_real (\w+);", body)
    return out


def prototypes(include: Path, header: str, types: dict[str, list[str]]) -> list[Prototype]:
    """The int-returning functions a header declares, their parameters classified (array lengths given by a
    macro of the header resolved)."""
    text = (include / header).read_text()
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


def libraries(generated_c: Path) -> dict[str, list[str]]:
    """Each library's sources (stems) as generated_c/sources.mk lists them, by its Make variable."""
    text = (generated_c / "sources.mk").read_text()
    return {name: re.findall(r"\$\(FLAPSYM_DIR\)/src/(\w+)\.c", value)
            for name, value in re.findall(r"^(FLAPSYM_\w*SOURCES) := ((?:.*\\\n)*.*)$", text, re.M)}


def read_name(function: str, output: str, piece: int) -> str:
    """The command reading piece `piece` (REPLY_VALUES values each) of a spilled output."""
    return f"read_{function}_{output}" + (f"_{piece}" if piece else "")


def command_table(key: str, functions: list[Prototype], types: dict[str, list[str]], with_status: bool) -> str:
    """A processor-in-the-loop command table calling each function: a struct input is a static the command
    set_<type> fills; a struct output a static read_<function>_<name> reads; a controller's memory a static
    of its type."""
    headers = sorted({f.header for f in functions} | ({"status.h"} if with_status else set()))
    lines = [f"/* The cortex_m4 backend's command table for {key}: a command per function of "
             f"{', '.join(headers)}. */", *(f'#include "flapsym/{h}"' for h in headers),
             '#include "processor_in_loop.h"', "", f'const char pil_vehicle[] = "{key}";', ""]
    rows = []
    for t in sorted({p.type for f in functions for p in f.of("struct")}):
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
