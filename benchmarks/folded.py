"""Benchmark of each vehicle's folded C library (generated/c/src/<vehicle>.c) against the general one.

For every vehicle file, in one run:
- ns per call on this machine (gcc -O2 -std=c99, double) of each folded function and of the general
  function it stands for, called with the vehicle's parameter struct, at the same admissible inputs
  (checked to agree first), timed in alternation round by round, and their ratio; the target of issue 15 is at most 0.7 for the averaged
  wrench and its Jacobian;
- for each general function that calls sin or cos, the same general source with every such call replaced
  by its argument, timed beside them: the general time less this is what the C library's sin and cos take.
  A folded function whose sines and cosines are of its inputs makes the same calls (folding can only
  remove those of parameters), so where they remain that share is a floor under the folded/general ratio;
- the Cortex-M4 float build's `.text` bytes (arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard
  -mfpu=fpv4-sp-d16 -Os -ffunction-sections, the size-optimised build), the whole folded source against
  the whole general source of its paper, and their ratio (target: at most 0.5), with `.rodata` beside.

The section is printed; with --write it replaces "## C folded for one vehicle" in BENCHMARKS.md (the rest
kept).

    .venv/bin/python benchmarks/folded.py [--write] [--json FILE] [--rounds N] [--runs N]
"""
from __future__ import annotations

import json
import math
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from flapsym.runtime.models import model  # noqa: E402
from flapsym.runtime.vehicle_files import default_files, load  # noqa: E402
from sections import load_average, machine, publish, timing_parser  # noqa: E402
from sine_cosine import without_trig  # noqa: E402

GENERATED = ROOT / "generated" / "c"
CFLAGS = ["-O2", "-std=c99"]
M4 = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16", "-Os", "-ffunction-sections",
      "-std=c99", "-DFLAPSYM_SINGLE_PRECISION"]
POINTS = 64  # input sets cycled through, so no call sees the inputs of the previous one
ROUNDS, ROUND_CALLS, RUNS = 41, 4000, 3  # best of ROUNDS rounds per process, best of RUNS processes
TARGETS = {"average_wrench": 0.7, "average_wrench_jacobian": 0.7}  # folded / general time, at most


def run(cmd: list[str], **kw) -> str:
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stdout}\n{done.stderr}")
    return done.stdout


def prototypes(header: Path) -> dict[str, list[tuple[str, str, int | None]]]:
    """{function: [(kind, name, length)]}: kind "in" (scalar), "array" (const array), "out" (output)."""
    out = {}
    for m in re.finditer(r"^int (flapsym_\w+)\((.*)\);$", header.read_text(), re.M):
        params = []
        for p in m.group(2).split(", "):
            if (a := re.fullmatch(r"const flapsym_real (\w+)\[(\d+)\]", p)):
                params.append(("array", a.group(1), int(a.group(2))))
            elif (a := re.fullmatch(r"flapsym_real (\w+)\[(\d+)\]", p)):
                params.append(("out", a.group(1), int(a.group(2))))
            elif (a := re.fullmatch(r"flapsym_real \*(\w+)", p)):
                params.append(("out", a.group(1), 1))
            elif (a := re.fullmatch(r"const \w+ \*(\w+)", p)):
                params.append(("struct", a.group(1), None))
            elif (a := re.fullmatch(r"\w+ \*(\w+)", p)):  # a struct output (not timed here)
                params.append(("struct_out", a.group(1), None))
            elif (a := re.fullmatch(r"flapsym_real (\w+)", p)):
                params.append(("in", a.group(1), None))
            else:
                raise ValueError(f"unparsed parameter {p!r}")
        out[m.group(1)] = params
    return out


def points(paper: str, p: dict, rng: random.Random) -> list[dict]:
    """Admissible wing inputs about hover, and times over a few wingbeats."""
    out = []
    for _ in range(POINTS):
        if paper == "doman2009":
            u = []
            for _ in range(2):
                om = 2 * math.pi * 120 * rng.uniform(0.6, 1.4)
                u += [om, rng.uniform(-0.9, 0.9) * om / 2]
            out.append({"u": u, "t": rng.uniform(-2, 2) * 2 * math.pi / u[0],
                        "scalars": {"omega": u[0], "delta": u[1]}})
        else:
            u = [rng.uniform(0.2, 0.8), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)] * 2
            u[3:] = [rng.uniform(0.2, 0.8), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)]
            out.append({"u": u, "t": rng.uniform(-2, 2) * p["T"],
                        "scalars": {"rho": u[0], "kappa": u[1], "gamma": u[2]}})
    return out


def _call(name: str, params, struct: str | None) -> tuple[str, int]:
    """C call at point k writing outputs to o (after each other); returns (call, number of outputs)."""
    args, offset = [], 0
    for kind, pname, n in params:
        if kind == "struct":
            args.append(f"&{struct}")
        elif kind == "array":
            args.append("U[k]")
        elif kind == "in":
            args.append("TV[k]" if pname == "t" else f"S_{pname}[k]")
        else:
            args.append(f"&o[{offset}]")
            offset += n
    return f"{name}({', '.join(args)})", offset


NO_TRIG = "no_trig_"  # prefix of the general functions built without sin and cos


def calls_trig(unit: str, short: str) -> bool:
    """Whether the function's -O2 body (or a static helper it calls) calls sin or cos; unit is the paper (the
    general source) or the vehicle (its folded source)."""
    src = (GENERATED / "src" / f"{unit}.c").read_text()
    body = re.search(rf"^int flapsym_{unit}_{short}\(.*?^}}", src, re.M | re.S).group(0)
    helpers = re.findall(r"\b(flapsym_\w+)\(", body)
    seen = body
    for h in set(helpers):
        if (m := re.search(rf"^static \w+ {h}\(.*?^}}", src, re.M | re.S)):
            seen += m.group(0)
    return "FLAPSYM_SIN(" in seen or "FLAPSYM_COS(" in seen


def timing_source(key: str, paper: str, p: dict, pts: list[dict], general: dict, folded: dict) -> tuple[str, list[str]]:
    struct_type = f"flapsym_{paper}_params"
    fields = re.search(r"typedef struct \{\n(.*?)\n\} " + struct_type + ";",
                       (GENERATED / "include" / "flapsym" / f"{paper}.h").read_text(), re.S).group(1)
    names = re.findall(r"flapsym_real (\w+);", fields)
    lit = lambda x: repr(float(x))  # noqa: E731  the shortest decimal that round-trips the double
    n_u = len(pts[0]["u"])
    scalars = sorted(pts[0]["scalars"])
    lines = ["#define _POSIX_C_SOURCE 199309L", "#include <math.h>", "#include <stdio.h>", "#include <time.h>",
             f'#include "flapsym/{paper}.h"', f'#include "flapsym/{key}.h"', f"#define NPOINTS {POINTS}",
             "static volatile double sink;",
             "static double now(void) { struct timespec ts; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);"
             " return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec; }",
             f"static const {struct_type} P = {{{', '.join(lit(p[n]) for n in names)}}};",
             f"static const double U[NPOINTS][{n_u}] = {{"
             + ", ".join("{" + ", ".join(lit(v) for v in pt["u"]) + "}" for pt in pts) + "};",
             "static const double TV[NPOINTS] = {" + ", ".join(lit(pt["t"]) for pt in pts) + "};"]
    lines += [f"static const double S_{s}[NPOINTS] = {{" + ", ".join(lit(pt["scalars"][s]) for pt in pts) + "};"
              for s in scalars]
    timed = []
    trig = {short: calls_trig(paper, short) for short in folded}
    header = (GENERATED / "include" / "flapsym" / f"{paper}.h").read_text()
    for short in folded:
        g_call, n_out = _call(f"flapsym_{paper}_{short}", general[short], "P")
        f_call, _ = _call(f"flapsym_{key}_{short}", folded[short], None)
        calls = [("general", g_call), ("folded", f_call)]
        if trig[short]:
            calls.append(("no_trig", _call(f"{NO_TRIG}{short}", general[short], "P")[0]))
            # the general prototype renamed, after the headers that declare its types
            declared = re.search(rf"^int flapsym_{paper}_{short}(\(.*\);)$", header, re.M).group(1)
            lines.insert(lines.index(f'#include "flapsym/{key}.h"') + 1, f"int {NO_TRIG}{short}{declared}")
        for label, call in calls:
            lines.append(f"static double time_{label}_{short}(long n) {{ long i; double acc = 0, t0; double o[64];"
                         f" int status = 0; t0 = now(); for (i = 0; i < n; ++i) {{ int k = (int)(i & (NPOINTS - 1));"
                         f" status |= {call}; acc += o[0]; }} sink = acc + status; return (now() - t0) / (double)n; }}")
        lines.append(f"static double check_{short}(void) {{ double o[64], g[64], worst = 0, scale, e; int k, j;"
                     f" for (k = 0; k < NPOINTS; ++k) {{ if ({g_call} != 0) return INFINITY;"
                     f" for (j = 0; j < {n_out}; ++j) g[j] = o[j]; if ({f_call} != 0) return INFINITY; scale = 0;"
                     f" for (j = 0; j < {n_out}; ++j) if (fabs(g[j]) > scale) scale = fabs(g[j]);"
                     f" for (j = 0; j < {n_out}; ++j) {{ e = fabs(o[j] - g[j]) / (fabs(g[j]) + 1e-6 * scale + 1e-300);"
                     f" if (e > worst) worst = e; }} }} return worst; }}")
        timed.append(short)
    body = ["int main(void) { int r, j;"]
    for short in timed:
        body.append(f' printf("check {short} %.3e\\n", check_{short}());')
    # a function's timers in alternation, every round timing each once in turn: this machine's speed
    # drifts, and a label timed in a block of its own would see a spell the others do not
    for short in timed:
        labels = ("general", "folded") + (("no_trig",) if trig[short] else ())
        body.append(f" {{ double (*f[{len(labels)}])(long) = {{{', '.join(f'time_{lb}_{short}' for lb in labels)}}};"
                    f" double lo[{len(labels)}];"
                    f" for (j = 0; j < {len(labels)}; ++j) lo[j] = INFINITY;"
                    f" for (r = 0; r < {ROUNDS}; ++r) for (j = 0; j < {len(labels)}; ++j) {{"
                    f" double t = f[j]({ROUND_CALLS}); if (t < lo[j]) lo[j] = t; }}"
                    + "".join(f' printf("time {lb} {short} %.3f\\n", lo[{j}]);' for j, lb in enumerate(labels))
                    + " }")
    body.append(" return 0; }")
    return "\n".join(lines + body) + "\n", timed


def time_vehicle(key: str, paper: str, tmp: Path) -> dict:
    vehicle = load(ROOT / "flapsym" / "vehicles" / f"{key}.toml")
    p = model(paper).load("parameters")(vehicle)
    general = {n.removeprefix(f"flapsym_{paper}_"): v
               for n, v in prototypes(GENERATED / "include" / "flapsym" / f"{paper}.h").items()}
    folded = {n.removeprefix(f"flapsym_{key}_"): v
              for n, v in prototypes(GENERATED / "include" / "flapsym" / f"{key}.h").items()}
    src, timed = timing_source(key, paper, p, points(paper, p, random.Random(20261216)), general, folded)
    c = tmp / f"time_{key}.c"
    c.write_text(src)
    exe = tmp / f"time_{key}"
    no_trig = tmp / f"no_trig_{paper}.c"
    no_trig.write_text(without_trig((GENERATED / "src" / f"{paper}.c").read_text()))
    renames = [f"-Dflapsym_{paper}_{n}={NO_TRIG}{n}" for n in general]
    no_trig_obj = tmp / f"no_trig_{paper}.o"
    run(["gcc", *CFLAGS, *renames, "-I", str(GENERATED / "include"), "-c", str(no_trig), "-o", str(no_trig_obj)])
    run(["gcc", *CFLAGS, "-I", str(GENERATED / "include"), str(c), str(GENERATED / "src" / f"{paper}.c"),
         str(GENERATED / "src" / f"{key}.c"), str(no_trig_obj), "-o", str(exe), "-lm"])
    best: dict[tuple[str, str], float] = {}
    checks = {}
    for _ in range(RUNS):
        for line in run([str(exe)]).splitlines():
            kind, *rest = line.split()
            if kind == "check":
                checks[rest[0]] = float(rest[1])
            else:
                label, short, ns = rest
                best[label, short] = min(best.get((label, short), math.inf), float(ns))
    out = {}
    for short in timed:
        if not checks[short] <= 1e-12:
            raise AssertionError(f"{key}_{short} differs from {paper}_{short} by {checks[short]:.3e} (relative)")
        g, f = best["general", short], best["folded", short]
        out[short] = {"general_ns": round(g, 2), "folded_ns": round(f, 2), "ratio": round(f / g, 3),
                      "agreement": checks[short], "target": TARGETS.get(short), "folded_trig": calls_trig(key, short)}
        if ("no_trig", short) in best:
            trig = g - best["no_trig", short]
            out[short] |= {"general_no_trig_ns": round(best["no_trig", short], 2), "trig_ns": round(trig, 2),
                           "trig_share": round(trig / g, 3)}
    return out


def m4_sizes(key: str, paper: str, tmp: Path) -> dict:
    def sections(src: Path) -> tuple[int, int, dict[str, int]]:
        obj = tmp / f"{src.stem}_m4.o"
        run(["arm-none-eabi-gcc", *M4, "-I", str(GENERATED / "include"), "-c", str(src), "-o", str(obj)])
        text = rodata = 0
        for line in run(["arm-none-eabi-size", "-A", str(obj)]).splitlines():
            parts = line.split()
            if parts and (parts[0] == ".text" or parts[0].startswith(".text.")):
                text += int(parts[1])
            elif parts and parts[0].startswith(".rodata"):
                rodata += int(parts[1])
        symbols = {}
        for line in run(["arm-none-eabi-nm", "-S", "-t", "d", str(obj)]).splitlines():
            parts = line.split()
            if len(parts) == 4 and parts[2] in ("t", "T"):
                symbols[parts[3]] = int(parts[1])
        return text, rodata, symbols

    gt, gr, gs = sections(GENERATED / "src" / f"{paper}.c")
    ft, fr, fs = sections(GENERATED / "src" / f"{key}.c")
    return {"general_text": gt, "general_rodata": gr, "folded_text": ft, "folded_rodata": fr,
            "ratio": round(ft / gt, 3), "target": 0.5, "general_symbols": gs, "folded_symbols": fs}


def report(results: dict, loads: tuple[str, str], rounds: int, runs: int) -> str:
    """The section "## C folded for one vehicle", every number from this run."""
    lines = ["## C folded for one vehicle", "",
             f"Written by `python benchmarks/folded.py` (one run measures everything below) on "
             f"{time.strftime('%Y-%m-%d', time.gmtime())} on {machine()}. Load average at the start {loads[0]}; "
             f"at the end {loads[1]}.", "",
             "Each folded function (`generated/c/src/<vehicle>.c`) against the general function it stands for, "
             "called with the vehicle's parameter struct (the same doubles the folded library has as "
             f"constants), at the same {POINTS} admissible inputs about the vehicle's hover in turn, double, "
             f"gcc `{' '.join(CFLAGS)}`, both validated as published. A function's timers alternate: each of "
             f"{rounds} rounds ({ROUND_CALLS} calls each, on the thread's CPU-time clock) times every one of "
             f"them once in turn, each keeps its best round, and the best of {runs} process(es) is taken. Before "
             "the timing every folded output is checked against the general one at every input (within 1e-12 "
             "of its size plus a millionth of the function's largest output; the run stops otherwise). Beside "
             "them, for each general function that calls sin or cos, the same general source with every such "
             "call replaced by its argument: the general time less that is what the C library's sine and "
             "cosine take in it. `.text`: each source's Cortex-M4 float build (`" + " ".join(M4[:6]) + "`, "
             "the size-optimised build), the whole source and each function's symbol (`arm-none-eabi-nm -S`); "
             "the folded library's constants (E, E^-1, ...) are in `.rodata`.", "",
             "Targets (issue 15): the folded averaged wrench and its Jacobian at most 0.7 times the general "
             "functions' time; the folded set's Cortex-M4 `.text` at most half the general set's."]
    for key, entry in results.items():
        timing, m4 = entry["timing"], entry["cortex_m4"]
        oks = [t["ratio"] <= t["target"] for t in timing.values() if t["target"] is not None]
        if not isinstance(m4, str):
            oks.append(m4["ratio"] <= m4["target"])
        verdict = ("both targets met" if all(oks) else "both targets missed" if not any(oks)
                   else f"{sum(oks)} of {len(oks)} targets met")
        lines += ["", f"### {key} ({entry['paper']}, `vehicles/{key}.toml`): {verdict}", "",
                  "| function | general ns | folded ns | ratio | target | general without sin and cos, ns | "
                  "sin and cos, ns | their share of the general time | the folded source calls sin or cos |",
                  "| --- | ---: | ---: | ---: | --- | ---: | ---: | ---: | --- |"]
        for short, t in timing.items():
            target = "" if t["target"] is None else \
                f"<= {t['target']} {'met' if t['ratio'] <= t['target'] else 'missed'}"
            trig = (f"{t['general_no_trig_ns']:.2f} | {t['trig_ns']:.2f} | {t['trig_share']:.3f}"
                    if "trig_ns" in t else "none called | | ")
            lines.append(f"| {short} | {t['general_ns']:.2f} | {t['folded_ns']:.2f} | {t['ratio']:.3f} | {target} | "
                         f"{trig} | {'yes' if t['folded_trig'] else 'no'} |")
        floors = [f"`{short}` {t['trig_share']:.3f}" for short, t in timing.items()
                  if t["target"] is not None and "trig_ns" in t and t["folded_trig"]]
        if floors:
            lines += ["", "Where the folded function still calls sin or cos, their share of the general time is "
                      "a floor under its ratio while the arguments are inputs (folding removes only the calls of "
                      "parameters): " + ", ".join(floors) + "."]
        if isinstance(m4, str):
            lines += ["", f"Cortex-M4 `.text`: {m4}."]
            continue
        ok = m4["ratio"] <= m4["target"]
        lines += ["", f"Cortex-M4 `.text`: general set (`{entry['paper']}.c`) {m4['general_text']} bytes, folded set "
                  f"(`{key}.c`) {m4['folded_text']} bytes, ratio {m4['ratio']:.3f} (<= {m4['target']} "
                  f"{'met' if ok else 'missed'}); `.rodata` {m4['general_rodata']} bytes general, "
                  f"{m4['folded_rodata']} folded. Per function (the public functions' symbols; the static "
                  "helpers apart):", "",
                  "| function | general [B] | folded [B] | folded / general |", "| --- | ---: | ---: | ---: |"]
        gp, fp = f"flapsym_{entry['paper']}_", f"flapsym_{key}_"
        gs, fs = m4["general_symbols"], m4["folded_symbols"]
        for name in sorted((n for n in gs if n.startswith(gp)), key=lambda n: -gs[n]):
            short = name.removeprefix(gp)
            f = fs.get(fp + short)
            lines.append(f"| `{short}` | {gs[name]} | {f if f is not None else 'constants'} | "
                         f"{f'{f / gs[name]:.2f}' if f is not None else '-'} |")
        helpers = lambda syms, prefix: ", ".join(  # noqa: E731
            f"`{n}` {v}" for n, v in sorted(syms.items(), key=lambda kv: -kv[1]) if not n.startswith(prefix))
        lines += [f"| static helpers | {sum(v for n, v in gs.items() if not n.startswith(gp))} | "
                  f"{sum(v for n, v in fs.items() if not n.startswith(fp))} | |",
                  f"| whole set (`.text`) | {m4['general_text']} | {m4['folded_text']} | {m4['ratio']:.3f} |", "",
                  f"Static helpers: general {helpers(gs, gp) or 'none'}; folded {helpers(fs, fp) or 'none'}."]
    return "\n".join(lines) + "\n"


def parser():
    return timing_parser(__doc__.splitlines()[0], ROUNDS, RUNS)


def main(argv=None) -> int:
    global ROUNDS, RUNS
    args = parser().parse_args(argv)
    ROUNDS, RUNS = args.rounds, args.runs
    start = load_average()
    results = {}
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for path in default_files():
            key, paper = path.stem, load(path).paper
            entry = {"paper": paper, "timing": time_vehicle(key, paper, tmp)}
            if shutil.which("arm-none-eabi-gcc"):
                entry["cortex_m4"] = m4_sizes(key, paper, tmp)
            else:
                entry["cortex_m4"] = "skipped: arm-none-eabi-gcc not installed"
            results[key] = entry
    print(f"load average {load_average()}")
    met = True
    for key, entry in results.items():
        print(f"\n{key} ({entry['paper']} folded), gcc {' '.join(CFLAGS)}, ns per call (best of {RUNS} runs x "
              f"{ROUNDS} alternating rounds):")
        print(f"{'function':28} {'general':>10} {'folded':>10} {'ratio':>7} {'sin/cos':>8} {'share':>6}  target")
        for short, t in entry["timing"].items():
            ok = t["target"] is None or t["ratio"] <= t["target"]
            met &= ok
            target = "" if t["target"] is None else f"<= {t['target']} {'met' if ok else 'MISSED'}"
            trig = (f"{t['trig_ns']:8.2f} {t['trig_share']:6.3f}" if "trig_ns" in t else f"{'-':>8} {'-':>6}")
            print(f"{short:28} {t['general_ns']:10.2f} {t['folded_ns']:10.2f} {t['ratio']:7.3f} {trig}  {target}")
        print("sin/cos: the general time less the same source's with every sin and cos made its argument; share:"
              " of the general time")
        m4 = entry["cortex_m4"]
        if isinstance(m4, str):
            print(f"Cortex-M4 .text: {m4}")
        else:
            ok = m4["ratio"] <= m4["target"]
            met &= ok
            print(f"Cortex-M4 -Os float .text: general {m4['general_text']} B, folded {m4['folded_text']} B, ratio "
                  f"{m4['ratio']:.3f} (<= 0.5 {'met' if ok else 'MISSED'}); .rodata general {m4['general_rodata']} B, "
                  f"folded {m4['folded_rodata']} B")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    # a missed target is printed, not a failure (as the other benchmarks): `make benchmark` runs on
    print(f"\ntargets: {'all met' if met else 'some MISSED (above)'}")
    text = report(results, (start, load_average()), ROUNDS, RUNS)
    publish(text, args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
