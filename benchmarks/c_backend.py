"""Benchmark of the generated C (generated/c) against its peers, CasADi's C, wrenfold's and SymForce's C++, and
SymPy's lambdify/NumPy.

One run measures, for every function of doman2009 and of schenato2003:
- ns per call on this machine: ours (double, gcc -O2 -std=c99) against CasADi's own C of the same model
  expressions (built here from the SymPy expressions through the CasADi backend's Translator, with
  CasADi's cse, generated with its code generator and compiled with the same flags) and against wrenfold's
  and SymForce's C++ of the same expressions (peers.py; g++ -O2, each behind an extern "C" wrapper taking
  plain arrays, checked against CasADi's outputs first), against ours with the NULL and overflow checks
  removed and with every check removed (what the checks cost; both compared with ours validated at every
  point first, the same bytes or the run stops), and against lambdify/NumPy (one call with
  Python floats, and per point over a vector of points); the targets of issue 15 against the fastest peer
  (peer_report.py);
- arithmetic operation counts of every source, counted the same way (count_operations below);
- .text bytes per function of the Cortex-M4 float build (arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb
  -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -ffunction-sections), ours against CasADi's (casadi_real=float).
The section is printed; with --write it replaces "## C backend" in BENCHMARKS.md (the rest of the file kept).
The peers' sources are written to a temporary directory, never to generated/. A C++ peer that is not
installed (`pip install -e '.[bench]'`) or has no g++ or Eigen here is reported as skipped.
The script is long but one idea, one measurement: a run builds, times, counts and sizes every function of
both papers against the same peers and makes the one section of BENCHMARKS.md; what is not that run's
own is apart already (the C++ peers in peers.py, wrenfold_cpp.py and symforce_cpp.py, the section's
timing tables and targets in peer_report.py, the SymPy-to-CasADi translation in the CasADi backend).

    python benchmarks/c_backend.py [--quick] [--timing-only] [--write]
"""
from __future__ import annotations

import argparse
import math
import os
import platform
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, NamedTuple

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

from flapsym.codegen.backends.casadi.translator import Translator  # noqa: E402
from flapsym.derivation.doman2009 import model  # noqa: E402
from flapsym.derivation.doman2009 import symbols as s  # noqa: E402

import peer_report  # noqa: E402
import peers  # noqa: E402
from sections import publish, section_parser  # noqa: E402

GENERATED = ROOT / "generated" / "c"
CFLAGS = ["-O2", "-std=c99"]
M4 = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16", "-Os", "-ffunction-sections",
      "-std=c99"]
NAMES = ("params_from_geometry", "stroke", "instantaneous_wrench", "average_wrench", "average_wrench_jacobian",
         "hover_trim", "allocation")
GEOMETRY = (s.R, s.b, s.c, s.alpha, s.rho, s.w, s.dx_R, s.dz_R, s.dx_L, s.dz_L, s.A, s.eta)
POINTS = 64  # input sets cycled through, so no call sees the inputs of the previous one


# ------------------------------------------------------------------------------- the model, per function

def model_functions() -> dict[str, tuple[list[list[sp.Symbol]], list[sp.Expr]]]:
    """name -> (input groups in the C argument order, outputs in the C output order)."""
    P, U = list(model.PARAMS), list(model.INPUTS)
    lumped = model.lumped_from_geometry()
    phi, rate = model.stroke()
    wrench = model.periodic_wrench()  # each wing at t mod its own period, as our C
    reduced = sp.Mod(s.t, 2 * sp.pi / s.omega, evaluate=False)
    E, E_inv = model.allocation_matrices()
    return {
        "params_from_geometry": ([list(GEOMETRY)], [lumped.get(q, q) for q in P]),
        "stroke": ([P, [s.omega], [s.delta], [s.t]], [phi.xreplace({s.t: reduced}), rate.xreplace({s.t: reduced})]),
        "instantaneous_wrench": ([P, U, [s.t]], list(wrench)),
        "average_wrench": ([P, U], list(model.average_wrench())),
        "average_wrench_jacobian": ([P, U], list(model.average_wrench_jacobian())),
        "hover_trim": ([P, [s.m], [s.g]], [model.hover_frequency()] * 2 + [sp.Integer(0), model.hover_frequency(), sp.Integer(0)]),
        "allocation": ([P, [s.omega_0]], list(E) + list(E_inv)),
    }


# ------------------------------------------------------------------------------------ SymPy -> CasADi

def casadi_source(directory: Path, real: str, functions: dict) -> Path:
    """CasADi's C of name -> (input groups, outputs), written to directory/casadi_<real>.c: each function's
    expressions through the CasADi backend's own Translator (J1 by the series every backend prints), cse on."""
    cg = ca.CodeGenerator(f"casadi_{real}.c", {"with_header": True, "casadi_real": real})
    for name, (groups, outputs) in functions.items():
        sx = [ca.SX.sym(f"i{k}", len(g)) for k, g in enumerate(groups)]
        translate = Translator({sym: sx[k][j] for k, g in enumerate(groups) for j, sym in enumerate(g)})
        cg.add(ca.Function(name, sx, [ca.vertcat(*[translate(e) for e in outputs])], {"cse": True}))
    cg.generate(str(directory) + "/")
    return directory / f"casadi_{real}.c"


def generate_casadi(directory: Path, real: str) -> Path:
    """CasADi's C of doman2009's functions (model_functions)."""
    return casadi_source(directory, real, model_functions())


# ---------------------------------------------------------------------------------- operation counts

MATH = {"sin", "cos", "tan", "sqrt", "fmod", "fabs", "fmax", "fmin", "exp", "log", "pow", "atan2", "floor"}
MATH |= {m + "f" for m in MATH} | {"FLAPSYM_" + m.upper() for m in MATH}
TOKEN = re.compile(r"FLAPSYM_REAL\([^)]*\)|0[xX][0-9a-fA-F.]+[pP][+-]?\d+[fFlL]?|\d+\.\d*(?:[eE][+-]?\d+)?[fFlL]?"
                   r"|\.\d+(?:[eE][+-]?\d+)?[fFlL]?|\d+[eE][+-]?\d+[fFlL]?|\d+[uUlL]*|[A-Za-z_]\w*"
                   r"|->|\+\+|--|[+\-*/]=|==|!=|<=|>=|&&|\|\||\S")
TYPES = {"flapsym_real", "casadi_real", "casadi_int", "int", "double", "float", "const", "char", "void"}


def _preprocess(src: str) -> str:
    """Strip comments and directives; of #if/#ifdef/#ifndef keep the branch taken with no macros defined
    (the double build), except that `#ifndef X` is taken."""
    src = re.sub(r"/\*.*?\*/", "", src, flags=re.S)
    src = re.sub(r"//[^\n]*", "", src)
    out, stack = [], []
    for line in src.splitlines():
        d = line.strip()
        if d.startswith("#"):
            word = d[1:].strip().split()[0] if d[1:].strip() else ""
            if word in ("if", "ifdef"):
                stack.append(False)
            elif word == "ifndef":
                stack.append(True)
            elif word == "else":
                stack[-1] = not stack[-1]
            elif word == "endif":
                stack.pop()
            continue
        if all(stack):
            out.append(line)
    return "\n".join(out)


def function_bodies(src: str) -> dict[str, str]:
    src = _preprocess(src)
    bodies = {}
    # a definition starts a line: its return type (C, or C++ such as Eigen::Matrix<Scalar, 6, 1>), its name
    for m in re.finditer(r"^[A-Za-z_][\w \t\*:<>,]*?\b(\w+)\s*\(([^;{}]*)\)\s*\{", src, re.M):
        depth, i = 0, m.end() - 1
        for j in range(i, len(src)):
            depth += {"{": 1, "}": -1}.get(src[j], 0)
            if depth == 0:
                bodies[m.group(1)] = src[i + 1:j]
                break
    return bodies


def _is_int(tok: str) -> bool:
    return bool(re.fullmatch(r"\d+[uUlL]*", tok))


def _is_number(tok: str) -> bool:
    return tok.startswith("FLAPSYM_REAL(") or bool(re.fullmatch(r"[\d.][\w.+-]*", tok))


def count_operations(bodies: dict[str, str], name: str, memo: dict | None = None) -> tuple[int, int]:
    """(computation, checks): floating-point operations in a C function as written, binary + - * / and
    their compound assignments, negation of a non-literal, and one per call of a <math.h> function; a
    call of another function of the same file adds that function's counts (per call site). Operations
    inside the condition of an `if` (input checks, singularity and overflow tests, and any callee called
    there, and the status expression of a `return` of an error code, which only a failed check
    evaluates) are the second count. Not counted: comparisons, logic, the ternary, and integer or pointer
    arithmetic (an integer literal operand, or within [])."""
    memo = {} if memo is None else memo
    if name in memo:
        return memo[name]
    memo[name] = (0, 0)  # no recursion in either source; this only guards a cycle
    toks = TOKEN.findall(bodies[name])
    counts = [0, 0]
    bracket, paren, cond_depth, error_return = 0, 0, None, False
    for k, tok in enumerate(toks):
        prev = toks[k - 1] if k else ";"
        nxt = toks[k + 1] if k + 1 < len(toks) else ";"
        if tok == "return":
            end = toks.index(";", k)
            error_return = any(t.startswith("FLAPSYM_ERR_") for t in toks[k:end])
        elif tok == ";":
            error_return = False
        if tok == "(":
            paren += 1
            if prev == "if" and cond_depth is None:
                cond_depth = paren
        elif tok == ")":
            if cond_depth == paren:
                cond_depth = None
            paren -= 1
        if tok == "[":
            bracket += 1
        elif tok == "]":
            bracket -= 1
        if bracket:
            continue
        where = 1 if cond_depth is not None or error_return else 0
        if tok in ("+", "-", "*", "/"):
            operand_before = prev in (")", "]") or (re.fullmatch(r"\w+", prev) and prev not in TYPES) or \
                _is_number(prev)
            if operand_before:
                if not (_is_int(prev) or _is_int(nxt)):
                    counts[where] += 1
            elif tok == "-" and not _is_number(nxt):
                counts[where] += 1
        elif tok in ("+=", "-=", "*=", "/="):
            counts[where] += 0 if _is_int(nxt) else 1
        elif nxt == "(" and re.fullmatch(r"[A-Za-z_]\w*", tok):
            if tok in MATH:
                counts[where] += 1
            elif tok in bodies and tok != name:
                compute, check = count_operations(bodies, tok, memo)
                if where:
                    counts[1] += compute + check
                else:
                    counts[0] += compute
                    counts[1] += check
    memo[name] = (counts[0], counts[1])
    return memo[name]


# --------------------------------------------------------------------------------------------- inputs

def sample_points(rng: random.Random) -> list[dict]:
    pts = []
    for _ in range(POINTS):
        R = math.exp(rng.uniform(math.log(5e-3), math.log(5e-2)))
        k = math.exp(rng.uniform(math.log(1e-11), math.log(1e-7)))
        p = {"k_L": k, "k_D": k * rng.uniform(0.5, 2), "x_cp": -rng.uniform(0.02, 0.3) * R,
             "y_cp": rng.uniform(0.5, 0.8) * R, "alpha": rng.uniform(0.2, 1.4), "w": rng.uniform(0.05, 0.5) * R,
             "dx_R": rng.uniform(-0.3, 0.3) * R, "dz_R": rng.uniform(-0.1, 0.1) * R,
             "dx_L": rng.uniform(-0.3, 0.3) * R, "dz_L": rng.uniform(-0.1, 0.1) * R,
             "A": rng.uniform(0.3, 1.5), "eta": rng.uniform(-0.3, 0.3)}
        u = []
        for _ in range(2):
            om = math.exp(rng.uniform(math.log(2 * math.pi * 30), math.log(2 * math.pi * 800)))
            u += [om, rng.uniform(-0.45, 0.45) * om]
        g = {"R": R, "b": rng.uniform(0.1, 0.9) * R, "c": rng.uniform(0.1, 0.6) * R, "alpha": p["alpha"],
             "rho": rng.uniform(0.9, 1.3), "w": p["w"], "dx_R": 0.0, "dz_R": 0.0, "dx_L": 0.0, "dz_L": 0.0,
             "A": p["A"], "eta": p["eta"]}
        pts.append({"p": p, "g": g, "u": u, "t": rng.uniform(0, 4) * 2 * math.pi / u[0],
                    "m": math.exp(rng.uniform(math.log(2e-5), math.log(2e-3))), "grav": 9.80665,
                    "omega_0": u[0]})
    return pts


def c_arrays(rows: dict[str, list[list[float]]], vectors: dict[str, list[float]]) -> str:
    """C definitions of NPOINTS and of one array of doubles per name: rows of values, or one value a point."""
    def lit(x):
        return repr(float(x)) if x == x else "NAN"

    n = len(next(iter(rows.values())))
    text = [f"#define NPOINTS {n}"]
    for name, data in rows.items():
        text.append(f"static const double {name}[NPOINTS][{len(data[0])}] = {{"
                    + ",".join("{" + ",".join(lit(v) for v in r) + "}" for r in data) + "};")
    for name, data in vectors.items():
        text.append(f"static const double {name}[NPOINTS] = {{" + ",".join(lit(v) for v in data) + "};")
    return "\n".join(text) + "\n"


def doman_bench(points: list[dict]) -> Bench:
    pnames = [q.name for q in model.PARAMS]
    gnames = [q.name for q in GEOMETRY]
    arrays = c_arrays({"PV": [[pt["p"][n] for n in pnames] for pt in points],
                       "GV": [[pt["g"][n] for n in gnames] for pt in points],
                       "UV": [pt["u"] for pt in points]},
                      {name: [pt[key] for pt in points]
                       for name, key in (("TV", "t"), ("MV", "m"), ("GRV", "grav"), ("W0V", "omega_0"))})
    return Bench("doman2009", NAMES, OURS, CASADI_ARGS, generate_casadi, arrays,
                 {"P": ("params", "PV", pnames), "G": ("geometry", "GV", gnames)}, model_functions)


# ------------------------------------------------------------------------------------------- timing

OURS = {  # the call of our function at point k, and the output summed into the sink
    "params_from_geometry": ("flapsym_doman2009_params_from_geometry(&G[k], &q);", "q.k_L"),
    "stroke": ("flapsym_doman2009_stroke(&P[k], UV[k][0], UV[k][1], TV[k], &o[0], &o[1]);", "o[0]"),
    "instantaneous_wrench": ("flapsym_doman2009_instantaneous_wrench(&P[k], UV[k], TV[k], o);", "o[0]"),
    "average_wrench": ("flapsym_doman2009_average_wrench(&P[k], UV[k], o);", "o[0]"),
    "average_wrench_jacobian": ("flapsym_doman2009_average_wrench_jacobian(&P[k], UV[k], o);", "o[0]"),
    "hover_trim": ("flapsym_doman2009_hover_trim(&P[k], MV[k], GRV[k], &o[0], &o[1]);", "o[0]"),
    "allocation": ("flapsym_doman2009_allocation(&P[k], W0V[k], o, o + 25);", "o[0]"),
}
CASADI_ARGS = {
    "params_from_geometry": ["GV[k]"],
    "stroke": ["PV[k]", "&UV[k][0]", "&UV[k][1]", "&TV[k]"],
    "instantaneous_wrench": ["PV[k]", "UV[k]", "&TV[k]"],
    "average_wrench": ["PV[k]", "UV[k]"],
    "average_wrench_jacobian": ["PV[k]", "UV[k]"],
    "hover_trim": ["PV[k]", "&MV[k]", "&GRV[k]"],
    "allocation": ["PV[k]", "&W0V[k]"],
}


def run(cmd, **kw):
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))}:\n{done.stdout}\n{done.stderr}")
    return done.stdout


def without_checks(src: str) -> str:
    """Our source with every check removed (NULL, finiteness, domain, singularity, overflow): what the
    checks cost, measured, not estimated."""
    src = re.sub(r"^ *(?:const int )?(status\w*) = flapsym_check_\w+\([^;]*\);\n *if \(\1 != FLAPSYM_OK\) \{\n"
                 r" *return \1;\n *\}\n", "", src, flags=re.M)
    return re.sub(r"^ *if \([^\n]*\) \{\n *return [^\n]*FLAPSYM_ERR_\w+;\n *\}\n", "", src, flags=re.M)


def input_checks_only(src: str) -> str:
    """Our source with only the checks the issue names: the inputs' finiteness and domains (and the
    singularity tests, which keep divisions by zero out). The NULL and overflow checks are removed."""
    return re.sub(r"^ *if \([^\n]*\) \{\n *return FLAPSYM_ERR_(?:NULL|RANGE);\n *\}\n", "", src, flags=re.M)


# Each function's timers run in alternation, ROUNDS rounds of at least ROUND_NS each (the count calibrated
# on ours), and each keeps its best round. The clock is the thread's CPU time: on the shared 2-core
# machine a round in which the thread was preempted is not charged the time it waited. Short rounds and
# many of them give the best round a chance to fall where the other work leaves the core alone.
CLOCK, ROUND_NS, ROUNDS = "CLOCK_THREAD_CPUTIME_ID", 2e6, 41
# The timing program runs this many times, a process each, and each timer keeps its best: a process
# can run one of its timers slower for its whole life (by up to half again, seen here), which no number
# of rounds within that process undoes.
RUNS = 3

# Timed beside ours, each under its own function names: ours with some checks removed.
VARIANTS = (("unchecked", without_checks), ("inputs", input_checks_only))
# The variants that only delete checks: at the benchmark's points (all admissible) each must give ours'
# outputs bit for bit, or their times are not of the same arithmetic and the run stops.
SAME_OUTPUTS = ("unchecked", "inputs")


class Timing(NamedTuple):
    """ns per call."""
    ours: float
    unchecked: float  # ours, without_checks
    inputs: float  # ours, input_checks_only
    peers: dict[str, float]  # every peer measured, by label: "casadi" and each C++ peer of peers.peers()
    settings: dict[str, str]  # each C++ peer's fastest setting, the one timed in peers
    variants: dict[str, float]  # ours, each of VARIANTS by label (unchecked and inputs among them)

    def fastest(self) -> tuple[str, float]:
        """(label, ns per call) of the fastest peer."""
        label = min(self.peers, key=self.peers.__getitem__)
        return label, self.peers[label]


@dataclass(frozen=True)
class Bench:
    """What the timing of one paper's functions needs."""
    paper: str
    names: tuple[str, ...]
    calls: dict[str, tuple[str, str]]  # name -> (our call at point k, the output summed into the sink)
    casadi_args: dict[str, list[str]]  # name -> CasADi's input pointers at point k
    casadi: Callable[[Path, str], Path]  # writes CasADi's C of the same expressions (directory, real)
    points: str  # C: NPOINTS and the point arrays
    structs: dict[str, tuple[str, str, list[str]]]  # our struct array -> (its type, point array, fields)
    functions: Callable[[], dict]  # name -> (input groups, outputs): the SymPy expressions the peers get


# A C++ peer agrees with CasADi when each output differs from CasADi's by at most AGREEMENT times (its size
# plus a millionth of the function's largest output, for outputs near zero): the same expressions.
AGREEMENT = 1e-9


def bench_source(b: Bench, entries: list[str], functions: dict) -> str:
    """A C program timing ours, its VARIANTS, CasADi's C and the C++ peers' `entries` (each peer under each of
    its settings, through their wrappers) of every function, printing one line each: name, then ns per
    call of ours, CasADi's, each variant and each entry. Before the timing it prints, for each entry and
    function, `check <name> <entry> <largest difference>` from CasADi's outputs over every point
    (relative, as AGREEMENT)."""
    prefix = f"flapsym_{b.paper}_"
    lines = ["#define _POSIX_C_SOURCE 199309L", "#include <math.h>", "#include <stdio.h>", "#include <string.h>",
             "#include <time.h>", f'#include "flapsym/{b.paper}.h"', '#include "casadi_double.h"', '#include "points.h"',
             "static volatile double sink;",
             f"static double now(void) {{ struct timespec ts; clock_gettime({CLOCK}, &ts);"
             " return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec; }",
             "static double cw[100000]; static casadi_int ciw[10000];"]
    lines += [f"static {prefix}{kind} {name}[NPOINTS];" for name, (kind, _, _) in b.structs.items()]
    header = (GENERATED / "include" / "flapsym" / f"{b.paper}.h").read_text()
    protos = re.findall(rf"^int {prefix}\w+\(.*\)(?=;$)", header, re.M)
    lines += [proto.replace(prefix, f"{label}_", 1) + ";" for label, _ in VARIANTS for proto in protos]
    labels = ["ours"] + [label for label, _ in VARIANTS]
    for name in b.names:
        call, acc = b.calls[name]
        for label in labels:
            fn_call = call if label == "ours" else call.replace(prefix, f"{label}_")
            lines.append(f"static double time_{label}_{name}(long n) {{ long i; double acc = 0, t0; flapsym_real o[64];"
                         f" {prefix}params q; int status = 0; t0 = now();"
                         f" for (i = 0; i < n; ++i) {{ int k = (int)(i & (NPOINTS - 1)); status |= {fn_call}"
                         f" acc += {acc}; }} sink = acc + status; (void)q; return (now() - t0) / (double)n; }}")
        # a check-deleting variant against ours at every point: how many points ours refused (none should
        # be: the points are admissible) and how many the variant answered with other bytes (outputs or
        # status); both buffers start from the same bytes, so outputs a function leaves alone compare equal
        for label in SAME_OUTPUTS:
            lines.append(f"static void same_{label}_{name}(long *refused, long *differ) {{ flapsym_real o[64], ref[64];"
                         f" {prefix}params q, qref; int k, status, mine; *refused = 0; *differ = 0;"
                         f" for (k = 0; k < NPOINTS; ++k) {{ memset(o, 0, sizeof o); memset(&q, 0, sizeof q);"
                         f" status = {call} memcpy(ref, o, sizeof o); qref = q; memset(o, 0, sizeof o);"
                         f" memset(&q, 0, sizeof q); mine = {call.replace(prefix, f'{label}_')}"
                         f" if (status != 0) ++*refused; else if (mine != 0 || memcmp(o, ref, sizeof o) != 0"
                         f" || memcmp(&q, &qref, sizeof q) != 0) ++*differ; }} }}")
        args = b.casadi_args[name]
        lines.append(f"static double time_casadi_{name}(long n) {{ long i; double acc = 0, t0; double o[64];"
                     f" const double *arg[{len(args)}]; double *res[1]; casadi_int sz_arg, sz_res, sz_iw, sz_w;"
                     f" {name}_work(&sz_arg, &sz_res, &sz_iw, &sz_w);"
                     f" if (sz_w > 100000 || sz_iw > 10000 || sz_arg > {len(args)} || sz_res > 1) return -1.0;"
                     f" res[0] = o; t0 = now();"
                     f" for (i = 0; i < n; ++i) {{ int k = (int)(i & (NPOINTS - 1)); "
                     + " ".join(f"arg[{j}] = {a};" for j, a in enumerate(args))
                     + f" {name}(arg, res, ciw, cw, 0); acc += o[0]; }}"
                     f" sink = acc; return (now() - t0) / (double)n; }}")
        groups, outputs = functions[name]
        for entry in entries:
            call = f"{entry}_{name}({', '.join(args)}, o);"
            lines.append(peers.prototype(entry, name, groups))
            lines.append(f"static double time_{entry}_{name}(long n) {{ long i; double acc = 0, t0; double o[64];"
                         f" t0 = now(); for (i = 0; i < n; ++i) {{ int k = (int)(i & (NPOINTS - 1)); {call}"
                         f" acc += o[0]; }} sink = acc; return (now() - t0) / (double)n; }}")
            lines.append(f"static double check_{entry}_{name}(void) {{ double ref[64], o[64], worst = 0, scale, e;"
                         f" const double *arg[{len(args)}]; double *res[1]; int k, j; res[0] = ref;"
                         f" for (k = 0; k < NPOINTS; ++k) {{ "
                         + " ".join(f"arg[{j}] = {a};" for j, a in enumerate(args))
                         + f" {name}(arg, res, ciw, cw, 0); {call} scale = 0;"
                         f" for (j = 0; j < {len(outputs)}; ++j) if (fabs(ref[j]) > scale) scale = fabs(ref[j]);"
                         f" for (j = 0; j < {len(outputs)}; ++j) {{ e = fabs(o[j] - ref[j]) / (fabs(ref[j]) + 1e-6 * scale + 1e-300);"
                         f" if (e != e) return INFINITY; if (e > worst) worst = e; }} }} return worst; }}")
    m = len(labels) + 1 + len(entries)
    lines.append("typedef double (*timer)(long);")
    # all in alternation (ROUNDS rounds of at least ROUND_NS each), the best round of each: the machine is
    # shared, and alternation exposes every one to the same background load
    lines.append(f"static void best(timer *f, double *lo) {{ long n = 1000; double t; int r, j;"
                 f" for (j = 0; j < {m}; ++j) lo[j] = 1e300; while ((t = f[0](n)) * (double)n < {ROUND_NS:g}) n *= 4;"
                 f" for (r = 0; r < {ROUNDS}; ++r) for (j = 0; j < {m}; ++j) {{ t = f[j](n); if (t < lo[j]) lo[j] = t; }} }}")
    body = [f"int main(void) {{ int k; double lo[{m}];", "for (k = 0; k < NPOINTS; ++k) {"]
    body += ["  " + " ".join(f"{name}[k].{f} = {array}[k][{j}];" for j, f in enumerate(fields))
             for name, (_, array, fields) in b.structs.items()]
    body.append("}")
    body += [f'printf("check {name} {entry} %.3g\\n", check_{entry}_{name}());' for name in b.names for entry in entries]
    body += [f'{{ long refused, differ; same_{label}_{name}(&refused, &differ);'
             f' printf("same {name} {label} %ld %ld\\n", refused, differ); }}' for name in b.names for label in SAME_OUTPUTS]
    order = ["ours", "casadi"] + [label for label, _ in VARIANTS] + entries
    for name in b.names:
        body.append(f"{{ timer f[{m}] = {{" + ", ".join(f"time_{label}_{name}" for label in order) + "}; best(f, lo);"
                    f' printf("{name}' + " %.2f" * m + '\\n", ' + ", ".join(f"lo[{j}]" for j in range(m)) + "); }")
    body.append("return 0; }")
    return "\n".join(lines + body) + "\n"


def time_c(b: Bench, tmp: Path) -> dict[str, Timing]:
    """ns per call of every function of b: ours, CasADi's, the VARIANTS (built with CFLAGS) and each C++
    peer that is not skipped (its translation unit built by g++ with peers.CXXFLAGS) under its fastest
    setting, after checking that every C++ entry agrees with CasADi's outputs. The timing program runs
    RUNS times, a process each; every timer keeps its best. CasADi's C is left in
    tmp/<paper>/casadi_double.c and each peer's C++ in tmp/<paper>/<label>.cc, for the operation counts."""
    d = tmp / b.paper
    d.mkdir(parents=True, exist_ok=True)
    ours_c = GENERATED / "src" / f"{b.paper}.c"
    b.casadi(d, "double")
    (d / "points.h").write_text(b.points)
    cxx = [peer for peer in peers.peers() if peer.skipped is None]
    entries = [(peer, setting) for peer in cxx for setting in peer.settings]
    functions = b.functions()
    (d / "bench.c").write_text(bench_source(b, [peer.entry(setting) for peer, setting in entries], functions))
    objs = []
    for peer in cxx:
        src, obj = d / f"{peer.label}.cc", d / f"{peer.label}.o"
        src.write_text(peer.emit(b.paper, functions))
        run(["g++", *peers.CXXFLAGS, "-c", str(src), "-o", str(obj)])
        objs.append(str(obj))
    builds = [(ours_c, [])]
    # every public function of a variant is renamed, the timed ones and any other the header declares
    header = (GENERATED / "include" / "flapsym" / f"{b.paper}.h").read_text()
    public = re.findall(rf"^int flapsym_{b.paper}_(\w+)\(", header, re.M)
    for label, strip in VARIANTS:
        (d / f"{label}.c").write_text(strip(ours_c.read_text()))
        builds.append((d / f"{label}.c", [f"-Dflapsym_{b.paper}_{n}={label}_{n}" for n in public]))
    builds += [(d / "casadi_double.c", []), (d / "bench.c", [])]
    for src, extra in builds:
        obj = d / (src.stem + ".o")
        run(["gcc", *CFLAGS, *extra, "-I", str(GENERATED / "include"), "-I", str(d), "-c", str(src), "-o", str(obj)])
        objs.append(str(obj))
    run(["g++" if cxx else "gcc", *objs, "-o", str(d / "bench"), "-lm"])
    best, disagree, unlike = {}, set(), set()
    for _ in range(RUNS):
        for line in run([str(d / "bench")]).splitlines():
            if line.startswith("check "):
                _, name, entry, worst = line.split()
                if not float(worst) <= AGREEMENT:
                    disagree.add(f"{entry} {name}: {worst}")
                continue
            if line.startswith("same "):
                _, name, label, refused, differ = line.split()
                if int(refused) or int(differ):
                    unlike.add(f"{label} {name}: ours refused {refused} of {POINTS} points, the variant gave other "
                               f"bytes at {differ}")
                continue
            name, *ns = line.split()
            best[name] = [min(a, float(x)) for a, x in zip(best.get(name, [math.inf] * len(ns)), ns)]
        if unlike:  # stop after the first process: its times are not of the same outputs
            raise RuntimeError(f"{b.paper}: the check-deleting variants differ from ours: " + "; ".join(sorted(unlike)))
    print(f"{b.paper}: ours with checks removed ({', '.join(SAME_OUTPUTS)}) gave ours' status and output bytes at "
          f"every one of the {POINTS} points, every function, in each of {RUNS} processes", flush=True)
    if disagree:
        raise RuntimeError(f"{b.paper}: C++ peers differ from CasADi's outputs by more than {AGREEMENT}: "
                           + "; ".join(sorted(disagree)))
    out = {}
    for name, (ours, casadi, *rest) in best.items():
        variants = dict(zip([label for label, _ in VARIANTS], rest))
        times, settings = {"casadi": casadi}, {}
        for (peer, setting), t in zip(entries, rest[len(VARIANTS):]):
            if peer.label not in times or t < times[peer.label]:
                times[peer.label], settings[peer.label] = t, setting
        out[name] = Timing(ours, variants["unchecked"], variants["inputs"], times, settings, variants)
    return out


def time_lambdify(functions: dict, points: list[dict], env, quick: bool) -> dict[str, tuple[float, float]]:
    """(ns per call with Python floats, ns per point over a vector of points) of lambdify/NumPy, for each
    name -> (input groups, outputs) of `functions`; env(name, groups, point) gives every input's value."""
    out = {}
    n_vec = 2000 if quick else 20000
    for name, (groups, outputs) in functions.items():
        args = [sym for g in groups for sym in g]
        f = sp.lambdify(args, outputs, modules=["numpy", "scipy"])
        values = [[e[a] for a in args] for e in (env(name, groups, pt) for pt in points)]
        reps = 200 if quick else 2000
        t0 = time.perf_counter()
        for r in range(reps):
            f(*values[r % len(values)])
        per_call = (time.perf_counter() - t0) / reps * 1e9
        cols = [np.resize(np.array([v[j] for v in values]), n_vec) for j in range(len(args))]
        best = math.inf
        for _ in range(3):
            t0 = time.perf_counter()
            f(*cols)
            best = min(best, (time.perf_counter() - t0) / n_vec * 1e9)
        out[name] = (per_call, best)
    return out


def doman_env(name: str, groups, pt: dict) -> dict:
    env = {**{q: pt["p"][q.name] for q in model.PARAMS}, **dict(zip(model.INPUTS, pt["u"])),
           **{q: pt["g"][q.name] for q in GEOMETRY if q.name in ("R", "b", "c", "rho")},
           s.omega: pt["u"][0], s.delta: pt["u"][1], s.t: pt["t"], s.m: pt["m"], s.g: pt["grav"],
           s.omega_0: pt["omega_0"]}
    if name == "params_from_geometry":
        env.update({q: pt["g"][q.name] for q in GEOMETRY})
    return env


# ------------------------------------------------------------------------------------ Cortex-M4 sizes

def symbol_sizes(obj: Path) -> dict[str, int]:
    out = {}
    for line in run(["arm-none-eabi-nm", "-S", "--size-sort", "-t", "d", str(obj)]).splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in ("t", "T"):
            out[parts[3]] = int(parts[1])
    return out


def text_size(obj: Path) -> int:
    """Bytes of the object's .text sections only (Berkeley `size` counts .rodata as text too)."""
    total = 0
    for line in run(["arm-none-eabi-size", "-A", str(obj)]).splitlines():
        parts = line.split()
        if parts and (parts[0] == ".text" or parts[0].startswith(".text.")):
            total += int(parts[1])
    return total


def image_size(elf: Path) -> int:
    """Berkeley `size` text of a linked image: its code and its read-only data, both in flash."""
    return int(run(["arm-none-eabi-size", str(elf)]).splitlines()[1].split()[0])


def rodata_size(obj: Path) -> int:
    """Bytes of the object's .rodata sections (constant tables; with -ffunction-sections, -fdata-sections
    off, one section per object)."""
    total = 0
    for line in run(["arm-none-eabi-size", "-A", str(obj)]).splitlines():
        parts = line.split()
        if parts and parts[0].startswith(".rodata"):
            total += int(parts[1])
    return total


def m4_sizes(tmp: Path) -> dict:
    ours_o = tmp / "ours_m4.o"
    run(["arm-none-eabi-gcc", *M4, "-DFLAPSYM_SINGLE_PRECISION", "-I", str(GENERATED / "include"), "-c",
         str(GENERATED / "src" / "doman2009.c"), "-o", str(ours_o)])
    cas_dir = tmp / "m4"
    cas_dir.mkdir()
    cas_c = generate_casadi(cas_dir, "float")
    cas_o = tmp / "casadi_m4.o"
    run(["arm-none-eabi-gcc", *M4, "-c", str(cas_c), "-o", str(cas_o)])
    unchecked_c = tmp / "unchecked_m4.c"
    unchecked_c.write_text(without_checks((GENERATED / "src" / "doman2009.c").read_text()))
    unchecked_o = tmp / "unchecked_m4.o"
    run(["arm-none-eabi-gcc", *M4, "-DFLAPSYM_SINGLE_PRECISION", "-I", str(GENERATED / "include"), "-c",
         str(unchecked_c), "-o", str(unchecked_o)])
    ours, theirs = symbol_sizes(ours_o), symbol_sizes(cas_o)
    per_ours = {n: ours.get(f"flapsym_doman2009_{n}", 0) for n in NAMES}
    shared_ours = {k: v for k, v in ours.items() if not k.startswith("flapsym_doman2009_")}
    # CasADi: the entry point and the casadi_fN it calls (static, possibly inlined into the entry)
    per_theirs = {}
    fn_index = {n: k for k, n in enumerate(NAMES)}
    for n in NAMES:
        per_theirs[n] = theirs.get(n, 0) + theirs.get(f"casadi_f{fn_index[n]}", 0) + \
            theirs.get(f"cg_f{fn_index[n]}", 0)
    computational = set(NAMES) | {f"casadi_f{k}" for k in range(len(NAMES))} | {f"cg_f{k}" for k in range(len(NAMES))}
    helpers_theirs = {k: v for k, v in theirs.items() if k.startswith(("casadi_", "cg_")) and k not in computational
                      and not re.search(r"_(n_in|n_out|name_|sparsity|work|default_in|incref|decref|checkout|release"
                                        r"|casadi_version|casadi_int_size|casadi_real_size)", k)}
    linked = {}
    for who, obj, calls in (("ours", ours_o, _m4_main_ours()), ("casadi", cas_o, _m4_main_casadi())):
        main_c = tmp / f"main_{who}.c"
        main_c.write_text(calls)
        elf = tmp / f"{who}.elf"
        run(["arm-none-eabi-gcc", *M4, "-DFLAPSYM_SINGLE_PRECISION", "-I", str(GENERATED / "include"),
             "-I", str(cas_dir), str(main_c), str(obj), "--specs=nosys.specs", "-Wl,--gc-sections", "-o", str(elf),
             "-lm"])
        linked[who] = image_size(elf)
    return {"ours": per_ours, "ours_shared": shared_ours, "ours_total": text_size(ours_o),
            "ours_rodata": rodata_size(ours_o), "casadi_rodata": rodata_size(cas_o),
            "ours_unchecked_total": text_size(unchecked_o),
            "casadi": per_theirs, "casadi_helpers": helpers_theirs,
            "casadi_total_computational": sum(per_theirs.values()) + sum(helpers_theirs.values()),
            "casadi_total": text_size(cas_o), "linked": linked}


def _m4_main_ours() -> str:
    return """#include "flapsym/doman2009.h"
static volatile flapsym_real in[64];
int main(void)
{
    flapsym_doman2009_params p = {in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], in[8], in[9], in[10], in[11]};
    flapsym_doman2009_geometry g = {in[12], in[13], in[14], in[15], in[16], in[17], in[18], in[19], in[20], in[21], in[22], in[23]};
    flapsym_real u[4] = {in[24], in[25], in[26], in[27]}, o[50];
    int s = flapsym_doman2009_params_from_geometry(&g, &p);
    s |= flapsym_doman2009_stroke(&p, u[0], u[1], in[28], &o[0], &o[1]);
    s |= flapsym_doman2009_instantaneous_wrench(&p, u, in[28], o);
    s |= flapsym_doman2009_average_wrench(&p, u, o);
    s |= flapsym_doman2009_average_wrench_jacobian(&p, u, o);
    s |= flapsym_doman2009_hover_trim(&p, in[29], in[30], &o[0], &o[1]);
    s |= flapsym_doman2009_allocation(&p, in[31], o, o + 25);
    in[32] = o[0];
    return s;
}
"""


def _m4_main_casadi() -> str:
    calls = []
    for n in NAMES:
        k = len(CASADI_ARGS[n])
        calls.append(f"    {{ const float *arg[{k}] = {{" + ", ".join(["x"] * k) + f"}}; float *res[1] = {{o}}; "
                     f"s |= {n}(arg, res, iw, w, 0); }}")
    return ('#include "casadi_float.h"\nstatic volatile float in[64];\nstatic float x[64], o[64], w[4096];\n'
            "static casadi_int iw[64];\nint main(void)\n{\n    int s = 0, i;\n"
            "    for (i = 0; i < 64; ++i) x[i] = in[i];\n" + "\n".join(calls) + "\n    in[0] = o[0];\n    return s;\n}\n")


# ----------------------------------------------------------------------------------- schenato2003

S_NAMES = ("stroke", "instantaneous_wrench", "average_wrench", "average_wrench_jacobian", "input_map")
S_OURS = {
    "stroke": ("flapsym_schenato2003_stroke(&P[k], UV[k][0], UV[k][1], UV[k][2], TV[k], &o[0], &o[1]);", "o[0]"),
    "instantaneous_wrench": ("flapsym_schenato2003_instantaneous_wrench(&P[k], UV[k], TV[k], o);", "o[0]"),
    "average_wrench": ("flapsym_schenato2003_average_wrench(&P[k], UV[k], o);", "o[0]"),
    "average_wrench_jacobian": ("flapsym_schenato2003_average_wrench_jacobian(&P[k], UV[k], o);", "o[0]"),
    "input_map": ("flapsym_schenato2003_input_map(&P[k], o, o + 30);", "o[0]"),
}
S_CASADI_ARGS = {
    "stroke": ["PV[k]", "&UV[k][0]", "&UV[k][1]", "&UV[k][2]", "&TV[k]"],
    "instantaneous_wrench": ["PV[k]", "UV[k]", "&TV[k]"],
    "average_wrench": ["PV[k]", "UV[k]"],
    "average_wrench_jacobian": ["PV[k]", "UV[k]"],
    "input_map": ["&PV[k][2]"],
}


def schenato_functions() -> dict[str, tuple[list[list[sp.Symbol]], list[sp.Expr]]]:
    """name -> (input groups in the C argument order, outputs): the model expressions the C backend and
    codegen/backends/casadi/schenato2003.py both generate from; time reduced modulo T as our C does."""
    from flapsym.derivation.schenato2003 import model as sm
    from flapsym.derivation.schenato2003 import symbols as ss

    P, U = list(sm.PARAMS), list(sm.INPUTS)
    reduced = {sm.t: sp.Mod(sm.t, ss.T, evaluate=False)}
    phi, rate = sm.stroke()
    return {
        "stroke": ([P, [ss.rho], [ss.kappa], [ss.gamma], [sm.t]], [phi.xreplace(reduced), rate.xreplace(reduced)]),
        "instantaneous_wrench": ([P, U, [sm.t]], list(sm.periodic_wrench())),
        "average_wrench": ([P, U], list(sm.average_wrench())),
        "average_wrench_jacobian": ([P, U], list(sm.average_wrench_jacobian())),
        "input_map": ([[ss.A_0]], list(sm.input_map()) + list(sm.input_map_pinv())),
    }


def schenato_casadi(directory: Path, real: str) -> Path:
    """CasADi's C of schenato2003's functions (schenato_functions), as generate_casadi's."""
    return casadi_source(directory, real, schenato_functions())


def schenato_points(rng: random.Random) -> list[dict]:
    pts = []
    for _ in range(POINTS):
        T = 1 / math.exp(rng.uniform(math.log(50), math.log(300)))
        p = [math.exp(rng.uniform(math.log(1e-7), math.log(1e-5))), rng.uniform(5e-3, 2e-2),
             rng.uniform(0.3, 1.5), T, 1.0, 2 * math.pi / T, 2.0]
        u = [rng.uniform(0.3, 0.7), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3),
             rng.uniform(0.3, 0.7), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)]
        pts.append({"p": p, "u": u, "t": rng.uniform(0, 1) * T})
    return pts


def schenato_bench(points: list[dict]) -> Bench:
    from flapsym.derivation.schenato2003 import model as sm

    arrays = c_arrays({"PV": [pt["p"] for pt in points], "UV": [pt["u"] for pt in points]},
                      {"TV": [pt["t"] for pt in points]})
    return Bench("schenato2003", S_NAMES, S_OURS, S_CASADI_ARGS, schenato_casadi, arrays,
                 {"P": ("params", "PV", [q.name for q in sm.PARAMS])}, schenato_functions)


def schenato_measure(tmp: Path, points: list[dict], quick: bool) -> dict:
    """Timing, operation counts, lambdify and Cortex-M4 sizes of schenato2003, as for doman2009."""
    from flapsym.derivation.schenato2003 import model as sm

    timing = time_c(schenato_bench(points), tmp)
    tmp = tmp / "schenato2003"
    (tmp / "m4").mkdir(parents=True)
    ours_c = GENERATED / "src" / "schenato2003.c"
    ops = operation_counts("schenato2003", S_NAMES, tmp, timing)
    # Cortex-M4 float build
    ours_o, cas_o, unchecked_o = tmp / "ours_m4.o", tmp / "casadi_m4.o", tmp / "unchecked_m4.o"
    run(["arm-none-eabi-gcc", *M4, "-DFLAPSYM_SINGLE_PRECISION", "-I", str(GENERATED / "include"), "-c",
         str(ours_c), "-o", str(ours_o)])
    run(["arm-none-eabi-gcc", *M4, "-DFLAPSYM_SINGLE_PRECISION", "-I", str(GENERATED / "include"), "-c",
         str(tmp / "unchecked.c"), "-o", str(unchecked_o)])
    run(["arm-none-eabi-gcc", *M4, "-c", str(schenato_casadi(tmp / "m4", "float")), "-o", str(cas_o)])
    ours, theirs = symbol_sizes(ours_o), symbol_sizes(cas_o)
    per_theirs = {n: theirs.get(n, 0) + theirs.get(f"casadi_f{k}", 0) for k, n in enumerate(S_NAMES)}
    sizes = {"ours": {n: ours.get(f"flapsym_schenato2003_{n}", 0) for n in S_NAMES},
             "ours_shared": {k: v for k, v in ours.items() if not k.startswith("flapsym_schenato2003_")},
             "ours_total": text_size(ours_o), "ours_rodata": rodata_size(ours_o),
             "ours_unchecked_total": text_size(unchecked_o), "casadi": per_theirs,
             "casadi_total_computational": sum(per_theirs.values()), "casadi_total": text_size(cas_o)}
    def env(name, groups, pt):
        out = {**dict(zip(sm.PARAMS, pt["p"])), **dict(zip(sm.INPUTS, pt["u"])), sm.t: pt["t"]}
        out.update(zip(groups[1] + groups[2] + groups[3] if name == "stroke" else [], pt["u"][:3]))
        return out

    lamb = time_lambdify(schenato_functions(), points, env, quick)
    return {"timing": timing, "ops": ops, "sizes": sizes, "lamb": lamb}


def schenato_report(m: dict) -> list[str]:
    timing, ops, sizes, lamb = m["timing"], m["ops"], m["sizes"], m["lamb"]
    lines = ["### schenato2003", "",
             "The same measurements (64 random admissible input sets: 0.3 <= rho <= 0.7, |kappa|, |gamma| <= 0.3, "
             "T from 1/300 to 1/50 s, 0 <= t < T). CasADi's functions are built from the same SymPy model "
             "expressions through the CasADi backend's `Translator` (`codegen/backends/casadi/`), `cse` on, with "
             "t reduced modulo T as ours does; the C++ peers get the same expressions. The peers' `input_map` "
             "takes A_0 alone; ours reads and checks it from the params struct.", ""]
    lines += peer_report.timing_table(S_NAMES, timing, peers.peers())
    lines += ["", "lambdify/NumPy, the same expressions:", ""] + lambdify_table(S_NAMES, lamb)
    lines += ["", "Arithmetic operations (`count_operations`, as above):", ""] + ops_table(S_NAMES, ops)
    lines += ["", "Cortex-M4 float build (flags as above), `.text` bytes per function:", "",
              "| function | ours | CasADi |", "| --- | ---: | ---: |"]
    for n in S_NAMES:
        lines.append(f"| `{n}` | {sizes['ours'][n]} | {sizes['casadi'][n]} |")
    shared = ", ".join(f"`{k}` {v}" for k, v in sorted(sizes["ours_shared"].items(), key=lambda kv: -kv[1]))
    lines += ["", f"Ours, shared static helpers: {shared}.",
              f"Total of the whole schenato2003 set: ours `.text` {sizes['ours_total']} bytes and `.rodata` "
              f"{sizes['ours_rodata']} bytes ({sizes['ours_unchecked_total']} bytes of `.text` with the checks "
              f"removed); CasADi {sizes['casadi_total_computational']} bytes of computation, {sizes['casadi_total']} "
              "bytes with its interface functions.", ""]
    more = [f"`{n}`" for n in S_NAMES if ops[n][0][0] > ops[n][1][0]]
    lines += ["Other targets for schenato2003:", "",
              "- arithmetic operations no higher than CasADi's: " + ("met for every function." if not more else
                                                                     "missed by " + ", ".join(more) + "."), ""]
    return lines


# ------------------------------------------------------------------------------------------- report

def load_average() -> str:
    """The 1, 5 and 15 minute load averages and the number of cores."""
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f}, {five:.2f}, {fifteen:.2f} (1, 5, 15 min) on {os.cpu_count()} cores"


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    gcc = run(["gcc", "-dumpfullversion"]).strip()
    arm = run(["arm-none-eabi-gcc", "-dumpfullversion"]).strip()
    return f"{cpu}; gcc {gcc}, arm-none-eabi-gcc {arm}, CasADi {ca.__version__}, SymPy {sp.__version__}, NumPy {np.__version__}"


def lambdify_table(names, lamb) -> list[str]:
    """lambdify/NumPy: ns per call with Python floats, and ns per point over a vector of points."""
    lines = ["| function | lambdify ns/call | lambdify ns/point (vector) |", "| --- | ---: | ---: |"]
    return lines + [f"| `{n}` | {lamb[n][0]:,.0f} | {lamb[n][1]:,.1f} |" for n in names]


def operation_counts(paper: str, names, directory: Path, timing: dict[str, Timing]) -> dict:
    """name -> (ours (computation, checks), CasADi's (computation, checks), {C++ peer: operations}), each
    counted by count_operations in the sources time_c left in directory; a C++ peer's under the setting
    timed (its branch conditions are its computation)."""
    ours = function_bodies((GENERATED / "src" / f"{paper}.c").read_text())
    casadi = function_bodies((directory / "casadi_double.c").read_text())
    cxx = [(p, function_bodies((directory / f"{p.label}.cc").read_text())) for p in peers.peers() if p.skipped is None]
    return {n: (count_operations(ours, f"flapsym_{paper}_{n}"), count_operations(casadi, n),
                {p.label: sum(count_operations(bodies, p.function(paper, n, timing[n].settings[p.label])))
                 for p, bodies in cxx})
            for n in names}


def ops_table(names, ops) -> list[str]:
    cxx = [p for p in peers.peers() if p.skipped is None]
    lines = ["| function | ours | CasADi | " + " | ".join(peer_report.title(p.label) for p in cxx)
             + " | ratio ours/CasADi | ours: in checks |",
             "| --- | ---: | ---: | " + " | ".join("---:" for _ in cxx) + " | ---: | ---: |"]
    for n in names:
        (o, chk), (c, _), theirs = ops[n]
        lines.append(f"| `{n}` | {o} | {c} | " + " | ".join(str(theirs[p.label]) for p in cxx)
                     + f" | {o / c:.2f} | {chk} |")
    return lines


def targets(ops, sizes) -> list[str]:
    """The other targets of doman2009 (operations, Cortex-M4 size), each met or missed."""
    more = [f"`{n}`" for n in NAMES if ops[n][0][0] > ops[n][1][0]]
    total = sizes["ours_total"]
    return [
        "Other targets for doman2009:", "",
        "- arithmetic operations no higher than CasADi's: " + ("met for every function." if not more else
                                                               "missed by " + ", ".join(more) + "."),
        "- `.text` of the whole doman2009 set below 4 KiB on the Cortex-M4: "
        + (f"met ({total} bytes)." if total < 4096 else
           f"missed: {total} bytes, {sizes['casadi_total_computational'] / total:.1f} times smaller than "
           f"CasADi's. Without its checks the same code is {sizes['ours_unchecked_total']} bytes "
           + ("(within the target): the NULL, input, singularity and overflow checks take the other "
              f"{total - sizes['ours_unchecked_total']} bytes." if sizes["ours_unchecked_total"] < 4096 else
              f"(above the target as well; the checks take {total - sizes['ours_unchecked_total']} bytes).")),
        "",
    ]


def timing_method() -> str:
    return (f"Timing: each function over {POINTS} random admissible input sets in turn, double precision; ours "
            "and CasADi's C built by gcc `-O2 -std=c99`, the C++ peers by g++ `" + " ".join(peers.CXXFLAGS[:2])
            + "`, each peer's functions in a translation unit of their own and called, as ours, through a "
            "function taking and filling plain arrays (CasADi: its entry point; the C++ peers: an `extern "
            "\"C\"` wrapper, never inlined into the loop). All of one function's timers run in alternation, "
            f"{ROUNDS} rounds of at least {ROUND_NS / 1e6:g} ms each, on the thread's CPU-time clock (a round "
            f"is not charged the time the thread waited for the core); the program runs {RUNS} times, a process "
            "each, and every timer keeps its best round of all. Before the timing, every C++ peer's outputs are "
            f"checked against CasADi's at every input set (each within {AGREEMENT:g} times its size plus a "
            "millionth of the function's largest output), and ours with checks removed (both variants below) "
            "against ours validated: the same status and the same output bytes at every input set, every one "
            "of which ours accepts (the run stops otherwise). Bessel J1: ours by "
            "Estrin's scheme, every peer by the same series (the same terms) by Horner's rule, in its own "
            "terms.")


def report(timing, lamb, ops, sizes, schenato: dict, loads: tuple[str, str]) -> str:
    results = {"doman2009": timing, "schenato2003": schenato["timing"]}
    lines = ["## C backend", "",
             "Written by `python benchmarks/c_backend.py` (one run measures everything below; `make benchmark` "
             f"installs the peers, the `bench` extra) on {time.strftime('%Y-%m-%d', time.gmtime())} on {machine()}. Load average at the start of the run "
             f"{loads[0]}; at the end {loads[1]}.", "",
             "Peers, each given the same SymPy model expressions as our generator (`model_functions`, "
             "`schenato_functions` in the script):", ""]
    lines += peer_report.peers_paragraph(peers.peers(), ca.__version__)
    lines += ["", timing_method(), "",
              "Variants of ours show what the checks cost, measured, not estimated (the peers check nothing): "
              "\"input checks only\" is the same source with the NULL and overflow checks deleted, keeping each "
              "input's finiteness and domain and the singularity tests (`input_checks_only`); \"checks removed\" "
              "has every check deleted (`without_checks`): the arithmetic alone. \"validation costs\" is ours "
              "validated minus ours with no check. Ratios are to the fastest peer of the same function.", "",
              "Targets (issue 15), every function of both papers, in this run:", ""]
    lines += peer_report.targets(results, peers.peers())
    lines += ["", "### doman2009", "",
              "Ours inverts E by Gauss-Jordan elimination on its pattern and, in this `-O2` build, checks and "
              "stores each result in line.", ""]
    lines += peer_report.timing_table(NAMES, timing, peers.peers())
    lines += ["", "lambdify/NumPy, the same expressions (one call with Python floats, and per point over a "
              "NumPy vector):", ""] + lambdify_table(NAMES, lamb)
    lines += ["", "Arithmetic operations in the source, counted the same way for all (`count_operations`: "
              "+ - * / and compound assignments, negation, one per <math.h> or std:: call, callees counted per "
              "call site, every branch counted; CasADi evaluates both sides of a branch anyway). Operations in "
              "our `if` conditions (the input checks, the singularity and overflow tests) are counted apart; "
              "the peers check nothing (a C++ peer's branch conditions are counted in its total):", ""]
    lines += ops_table(NAMES, ops)
    lines += ["", "Cortex-M4 float build, `arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard "
              "-mfpu=fpv4-sp-d16 -Os -ffunction-sections`, `.text` bytes per function (ours: the public "
              "function; its shared static helpers listed below. CasADi, `casadi_real=float`: the entry "
              "point and its `casadi_fN`):", "",
              "| function | ours | CasADi |", "| --- | ---: | ---: |"]
    for n in NAMES:
        lines.append(f"| `{n}` | {sizes['ours'][n]} | {sizes['casadi'][n]} |")
    shared = ", ".join(f"`{k}` {v}" for k, v in sorted(sizes["ours_shared"].items(), key=lambda kv: -kv[1]))
    helpers = ", ".join(f"`{k}` {v}" for k, v in sorted(sizes["casadi_helpers"].items(), key=lambda kv: -kv[1])) or "none"
    target = "meets" if sizes["ours_total"] < 4096 else "misses"
    lines += ["", f"Ours, shared static helpers: {shared}.",
              f"Total `.text` of the whole doman2009 set: ours {sizes['ours_total']} bytes ({target} the "
              f"4 KiB target), plus {sizes['ours_rodata']} bytes of `.rodata`: built with `-Os` the sources "
              "check struct and many-value inputs against their constant bounds from `static const` tables by "
              "one shared loop (`FLAPSYM_COMPACT_CHECKS`, `flapsym_check_domains`), sum the averages' terms "
              "from tables of index triples (`flapsym_combine`) and take E's entries from the averages' "
              "coefficient subroutine; the `-O2` build timed above does each in line (codegen/backends/c/README.md, "
              f"\"Two builds from one source\"); literal pools are in `.text` and counted there. CasADi {sizes['casadi_rodata']} bytes of `.rodata` and {sizes['casadi_total_computational']} bytes of computation "
              f"(helpers: {helpers}), {sizes['casadi_total']} bytes with its interface functions "
              "(names, sparsity patterns, work sizes).",
              f"Linked into a program calling every function (`--specs=nosys.specs -Wl,--gc-sections`, "
              f"newlib's libm included; code and read-only data, as `size` reports text): ours {sizes['linked']['ours']} bytes, CasADi "
              f"{sizes['linked']['casadi']} bytes (CasADi's float code still calls the double `sin`, `cos`, "
              "`sqrt` and `fmod`, which brings in double-precision software floating point).", ""]
    lines += targets(ops, sizes)
    lines += schenato_report(schenato)
    return "\n".join(lines)


def parser() -> argparse.ArgumentParser:
    parser = section_parser(__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer lambdify repetitions")
    parser.add_argument("--generated", type=Path, default=None,
                        help="another generated C tree to measure (default: generated/c)")
    parser.add_argument("--timing-only", action="store_true", help="C timings only (for quick comparisons)")
    return parser


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    if args.generated is not None:
        globals()["GENERATED"] = args.generated.resolve()
    for tool in ("gcc", "arm-none-eabi-gcc"):
        if shutil.which(tool) is None:
            print(f"{tool} not found", file=sys.stderr)
            return 2
    for peer in peers.peers():
        if peer.skipped is not None:
            print(f"{peer.title}: skipped, {peer.skipped}", file=sys.stderr)
    points = sample_points(random.Random(2009))
    start = load_average()
    print(f"load average {start}")
    with tempfile.TemporaryDirectory(prefix="flapsym-bench-") as tmp:
        tmp = Path(tmp)
        timing = time_c(doman_bench(points), tmp)
        if args.timing_only:
            more = time_c(schenato_bench(schenato_points(random.Random(2003))), tmp)
            print(f"load average {load_average()}")
            for paper, times in (("doman2009", timing), ("schenato2003", more)):
                for n, t in times.items():
                    label, fastest = t.fastest()
                    each = "  ".join(f"{peer_report.title(k)} {v:6.1f}" + (f" ({t.settings[k]})" if k in t.settings else "")
                                     for k, v in t.peers.items())
                    print(f"{paper:12s} {n:24s} {each}  ours {t.ours:6.1f} ns, ratio to the fastest peer "
                          f"({peer_report.title(label)}) {t.ours / fastest:.2f}, input checks only "
                          f"{t.inputs / fastest:.2f}, none {t.unchecked / fastest:.2f}")
            print("\n".join(peer_report.targets({"doman2009": timing, "schenato2003": more}, peers.peers())))
            return 0
        ops = operation_counts("doman2009", NAMES, tmp / "doman2009", timing)
        sizes = m4_sizes(tmp)
        schenato = schenato_measure(tmp, schenato_points(random.Random(2003)), args.quick)
    lamb = time_lambdify(model_functions(), points, doman_env, args.quick)
    text = report(timing, lamb, ops, sizes, schenato, (start, load_average()))
    publish(text, args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
