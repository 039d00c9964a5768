"""Benchmark of each vehicle's generated hover controller (generated/c/src/<vehicle>_hover.c) against the
same controller written with CasADi's C.

For every hovering vehicle (robofly, mfi), in one run:
- a hover flight recorded with the Python API (runtime.hover_controller.HoverController flown by
  simulator.software_in_loop.GeneratedFlight, the state sampled at 2 kHz from the first nominal
  perturbation of simulator/hover.py, 60 nominal wingbeats): the sequence of sample(t, x) and update(t)
  calls the flight made;
- the peer: the controller's arithmetic as CasADi SX functions (the sample's accumulation; the update's
  mean, the averaged dynamics of generated/casadi/<paper>_averaged_flight_dynamics.casadi with the
  vehicle's p and body as numbers, the estimate, the error state, the command with the gain and hover
  inputs of derivation/hover_control.py, the limits with if_else, the wingbeat lengths), their C by
  casadi.CodeGenerator, wrapped in a small C controller with our struct (the same type), checks,
  statuses and bookkeeping, so that only the arithmetic differs;
- a check that both give the same inputs and statuses on the recorded sequence, before any timing;
- ns per call on this machine (gcc -O2 -std=c99, double) of `_sample` and `_update`, ours and the peer's,
  in alternating rounds on the recorded sequence, and their ratio (target: ours / CasADi < 1);
- the Cortex-M4 float build's `.text` and `.rodata` (arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb
  -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -ffunction-sections, -DFLAPSYM_SINGLE_PRECISION; CasADi's
  casadi_real=float), the whole objects and per function (target: ours / CasADi < 1 for `.text`).

The section is printed; with --write it replaces "## Hover controller against CasADi's C" in BENCHMARKS.md
(the rest kept).

    .venv/bin/python benchmarks/hover_controller.py [--write] [--json FILE] [--rounds N] [--runs N]
"""
from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from flapsym.derivation import hover_control  # noqa: E402
from flapsym.runtime.hover_controller import HoverController  # noqa: E402
from flapsym.runtime.models import model  # noqa: E402
from flapsym.runtime.vehicle_files import load  # noqa: E402
from flapsym.simulator import flights, hover  # noqa: E402
from flapsym.simulator.craft import craft  # noqa: E402
from flapsym.simulator.software_in_loop import GeneratedFlight  # noqa: E402
from sections import load_average, machine, publish, timing_parser  # noqa: E402

GENERATED = ROOT / "generated" / "c"
VEHICLES = {"robofly": "doman2009", "mfi": "schenato2003"}
CFLAGS = ["-O2", "-std=c99"]
M4 = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16", "-Os", "-ffunction-sections",
      "-std=c99", "-DFLAPSYM_SINGLE_PRECISION"]
RATE, WINGBEATS = 2000.0, 60  # the recorded flight: samples per second, nominal wingbeats
ROUNDS, ROUND_CALLS, RUNS = 41, 4000, 3  # best of ROUNDS rounds per process, best of RUNS processes
TARGET = 1.0  # ours / CasADi, below: time of sample and update, Cortex-M4 .text
# The two differ by round-off only (the same formulas in another order, CasADi's p from
# params_from_geometry in double where ours folds the vehicle's exact values): about 1e-16 of the inputs'
# size. Replayed in order, each keeps its own integral and its own last inputs (the averaged dynamics
# reads them), so the differences add up over the flight's ~100 updates, but the recorded states are not
# fed back. Bound: each input within 1e-12 of its largest size over the flight (each sum of a sample
# within 1e-12 of that sum's largest), and the same statuses.
AGREEMENT = 1e-12

# Our averaged dynamics' checks of the inputs it is given (the last update's), as in the generated C:
# FLAPSYM_ERR_NONFINITE when one is not finite, else FLAPSYM_ERR_DOMAIN outside the domain.
U_DOMAIN = {
    "doman2009": "(v[0] > 0) && (fabs(v[1]) < 0.5*v[0]) && (v[2] > 0) && (fabs(v[3]) < 0.5*v[2])",
    "schenato2003": "(v[0] > 0) && (v[0] < 1) && (v[1] > -1) && (v[3] > 0) && (v[3] < 1) && (v[4] > -1)",
}


def run(cmd: list[str], **kw) -> str:
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stdout}\n{done.stderr}")
    return done.stdout


def lit(x: float) -> str:
    return repr(float(x))  # the shortest decimal that round-trips the double


def rows(values: list[list[float]]) -> str:
    """A C initialiser's rows: {a, b}, {c, d}."""
    return ", ".join("{" + ", ".join(lit(v) for v in row) + "}" for row in values)


# ------------------------------------------------------------------------------ the recorded flight

class Recorder:
    """A HoverController that records every sample and update the flight makes (the sequence replayed)."""

    def __init__(self, inner: HoverController):
        self.inner, self.events = inner, []

    def init(self):
        self.events.clear()
        self.inner.init()

    def sample(self, t, x):
        self.events.append(("sample", float(t), [float(v) for v in x]))
        self.inner.sample(t, x)

    def update(self, t):
        u, limited = self.inner.update(t)
        self.events.append(("update", float(t), [float(v) for v in u], bool(limited)))
        return u, limited

    def next_start(self):
        return self.inner.next_start()

    def origins(self):
        return self.inner.origins()


def record(key: str, paper: str):
    """(craft, events): a hover flight with our controller through the Python API, at RATE."""
    c = craft(paper, load(model(paper).default_vehicle))
    recorder = Recorder(HoverController(key))
    flight = GeneratedFlight(c, hover.design(c), np.asarray(hover.PERTURBATIONS[0]), WINGBEATS, sample_rate=RATE,
                             controller=recorder)
    flights.fly_all([flight])
    if flight.failure is not None:
        raise RuntimeError(f"{key}: the recorded flight failed: {flight.failure}")
    return c, recorder.events


# ------------------------------------------------------------------------------ the CasADi peer

def controller_data(key: str, paper: str, c) -> dict:
    """What the controller's arithmetic needs: the gain and hover inputs as the generated C has them
    (derivation/hover_control.py, rounded to doubles once), the limits, wings, wingbeats, q_hover."""
    m = model(paper)
    (designed,) = hover_control.designs({key: load(m.default_vehicle)})
    plant, design = designed.plant, designed.design
    return {"gain": hover_control.doubles(design.gain), "u_hover": [float(sp.N(u, 30)) for u in plant.u_hover],
            "q_hover": [float(sp.N(q, 30)) for q in plant.q_hover], "inputs": list(plant.inputs),
            "wingbeats": list(plant.wingbeats), "limits": list(m.flight.limits),
            "wings": [list(w) for w in m.flight.wings],
            "shared": list(m.flight.shared_inputs), "p": np.asarray(c.p, float), "body": np.asarray(c.body, float)}


def casadi_functions(key: str, paper: str, d: dict) -> list[ca.Function]:
    """cas_<key>_accumulate, cas_<key>_estimate, cas_<key>_command: every piece of arithmetic our sample
    and update do, the same formulas, in SX (numbers folded in as SX builds them)."""
    W, nu = len(d["wings"]), len(d["u_hover"])
    dyn = ca.Function.load(str(ROOT / "generated" / "casadi" / f"{paper}_averaged_flight_dynamics.casadi"))
    opts = {"cse": True}
    def piece(lo, hi, t0, h1, h2, xb, x0, x1):
        """The integral over [lo, hi] of the parabola through (t0 - h1, xb), (t0, x0), (t0 + h2, x1) (the
        line through the last two where h1 is not positive): our controller's piece."""
        ul, uh = lo - t0, hi - t0
        w1 = 0.5 * (uh * uh - ul * ul)
        w2 = (uh * uh * uh - ul * ul * ul) / 3 - w1 * h2
        curved = ca.if_else(h1 > 0, 1 / (h1 * (h1 + h2)), 0)
        slope = (x1 - x0) * (1 / h2)
        bend = ((xb - x0) + slope * h1) * curved
        return x0 * (uh - ul) + slope * w1 + bend * w2

    # the sample: each wing's piece from max(its origin, the last sample) to t
    t, ts, tb, te = ca.SX.sym("t"), ca.SX.sym("t_sample"), ca.SX.sym("t_before"), ca.SX.sym("t_early")
    sampled = ca.SX.sym("sampled")
    x, xs, xb, xe = ca.SX.sym("x", 13), ca.SX.sym("x_sample", 13), ca.SX.sym("x_before", 13), ca.SX.sym("x_early", 13)
    origin, total = ca.SX.sym("origin", W), ca.SX.sym("sum", 13 * W)
    sums = []
    h1 = ca.if_else(sampled > 1, ts - tb, 0)
    for w in range(W):
        a = ca.if_else(origin[w] > ts, origin[w], ts)
        sums.append(total[13 * w:13 * (w + 1)] + ca.if_else(t > a, piece(a, t, ts, h1, t - ts, xb, xs, x), 0))
    accumulate = ca.Function(f"cas_{key}_accumulate", [t, ts, tb, sampled, x, xs, xb, origin, total],
                             [ca.vertcat(*sums)],
                             ["t", "t_sample", "t_before", "sampled", "x", "x_sample", "x_before", "origin", "sum"],
                             ["sum_out"], opts)
    # the update's estimate: the mean over the starting wing's wingbeat, carried half of it on
    o = ca.SX.sym("origin")
    s1, u = ca.SX.sym("sum", 13), ca.SX.sym("u", nu)
    span = t - o
    a = ca.if_else(o > ts, o, ts)
    curve = piece(a, t, tb, ca.if_else(sampled > 2, tb - te, 0), ts - tb, xe, xb, xs)
    closing = ca.if_else(t > a, ca.if_else(ca.logic_and(sampled > 1, ts > tb), curve, (t - a) * xs), 0)
    mean = (s1 + closing) * (1 / span)
    rate = dyn(d["p"], d["body"], u, mean)
    est = mean + (0.5 * span) * rate
    estimate = ca.Function(f"cas_{key}_estimate", [t, o, ts, tb, te, sampled, s1, xs, xb, xe, u], [mean, rate, est],
                           ["t", "origin", "t_sample", "t_before", "t_early", "sampled", "sum", "x_sample", "x_before",
                            "x_early", "u"], ["mean", "rate", "est"], opts)
    # the command: the error state, u_hover - gain (e, z) for the starting wings, the limits, wingbeats
    e, integral, position = ca.SX.sym("est", 13), ca.SX.sym("integral", 3), ca.SX.sym("position", 3)
    tu, started = ca.SX.sym("t_update"), ca.SX.sym("started")
    starting, previous = ca.SX.sym("starting", W), ca.SX.sym("u", nu)
    q = e[6:10] / ca.sqrt(ca.sumsqr(e[6:10]))
    hw, hx, hy, hz = d["q_hover"][0], -d["q_hover"][1], -d["q_hover"][2], -d["q_hover"][3]
    rel = [hw * q[0] - hx * q[1] - hy * q[2] - hz * q[3], hw * q[1] + hx * q[0] + hy * q[3] - hz * q[2],
           hw * q[2] - hx * q[3] + hy * q[0] + hz * q[1], hw * q[3] + hx * q[2] - hy * q[1] + hz * q[0]]
    sign = ca.if_else(rel[0] >= 0, 2, -2)
    ez = ca.vertcat(e[0:6], sign * rel[1], sign * rel[2], sign * rel[3], e[10:13],
                    integral + ca.if_else(started, (t - tu) * position, 0))
    gain = ca.DM(d["gain"])
    new = ca.DM(d["u_hover"]) - ca.mtimes(gain, ez)
    cmd = [previous[k] for k in range(nu)]
    any_starting = starting[0] if W == 1 else ca.logic_or(starting[0], starting[1])
    for w, inputs in enumerate(d["wings"]):
        for k in inputs:
            cmd[k] = ca.if_else(starting[w], new[k], previous[k])
    for k in d["shared"]:
        cmd[k] = ca.if_else(any_starting, new[k], previous[k])
    limited = ca.SX(0)
    for lim in d["limits"]:
        for bound, below in ((lim.lo, True), (lim.hi, False)):
            if bound is None:
                continue
            b = (bound if lim.per == "1" else bound * d["u_hover"][lim.input] if lim.per == "hover"
                 else bound * cmd[lim.per])
            out = cmd[lim.input] < b if below else cmd[lim.input] > b
            limited = ca.logic_or(limited, out)
            cmd[lim.input] = ca.if_else(out, b, cmd[lim.input])
    symbols = {str(s): cmd[k] for k, s in enumerate(d["inputs"])}
    lengths = []
    for wb in d["wingbeats"]:
        wb = sp.N(sp.sympify(wb), 30)
        lengths.append(float(wb) if not wb.free_symbols else
                       sp.lambdify([sp.Symbol(n) for n in symbols], wb, "math")(*symbols.values()))
    command = ca.Function(f"cas_{key}_command", [e, integral, position, t, tu, started, starting, previous],
                          [ca.vertcat(*cmd), ca.vertcat(*lengths), ez[12:15], limited],
                          ["est", "integral", "position", "t", "t_update", "started", "starting", "u"],
                          ["cmd", "length", "z", "limited"], opts)
    return [accumulate, estimate, command]


def generate_casadi(directory: Path, key: str, functions: list[ca.Function], real: str) -> Path:
    """CasADi's C of the three functions (and its header), casadi_real = real."""
    directory.mkdir(parents=True, exist_ok=True)
    cg = ca.CodeGenerator(f"cas_{key}.c", {"with_header": True, "casadi_real": real, "casadi_int": "int"})
    for f in functions:
        cg.add(f)
    cg.generate(str(directory) + "/")
    return directory / f"cas_{key}.c"


def wrapper_source(key: str, paper: str, d: dict, functions: list[ca.Function]) -> str:
    """The peer controller: cas_<key>_hover_{init,sample,next_start,origins,update} on our struct, with our
    checks, statuses and commit, its arithmetic the CasADi functions'."""
    KEY, W, nu = key.upper(), len(d["wings"]), len(d["u_hover"])
    ours = (GENERATED / "src" / f"{key}_hover.c").read_text()
    tag = re.search(rf"#define FLAPSYM_{KEY}_HOVER_TAG \((0x[0-9A-F]+u)\)", ours).group(1)
    sz_w = max(int(f.sz_w()) for f in functions)
    sz_iw = max(int(f.sz_iw()) for f in functions)
    T, S, P = f"flapsym_{key}_hover", f"FLAPSYM_{KEY}_HOVER_STATES", f"cas_{key}_hover"
    return f"""/* The hover controller of {key} with CasADi's C for its arithmetic (benchmarks/hover_controller.py). */
#include <math.h>
#include <stddef.h>
#include "flapsym/{key}_hover.h"
#include "cas_{key}.h"

#define TAG ({tag})
#define W_SIZE {sz_w + 1}
#define IW_SIZE {sz_iw + 1}

static const flapsym_real U_HOVER[{nu}] = {{{', '.join(lit(v) for v in d['u_hover'])}}};

static int finite(flapsym_real t, const flapsym_real *x, int n)
{{
    flapsym_real zero = t * (flapsym_real)0;
    int i;
    for (i = 0; i < n; ++i) {{
        zero += x[i] * (flapsym_real)0;
    }}
    return zero == (flapsym_real)0;
}}

static int check_u(const flapsym_real v[{nu}])
{{
    if (finite((flapsym_real)0, v, {nu}) == 0) {{
        return FLAPSYM_ERR_NONFINITE;
    }}
    return ({U_DOMAIN[paper]}) ? FLAPSYM_OK : FLAPSYM_ERR_DOMAIN;
}}

int {P}_init({T} *c)
{{
    int i;
    int w;
    if (c == NULL) {{
        return FLAPSYM_ERR_NULL;
    }}
    c->tag = TAG;
    c->sampled = 0;
    c->started = 0;
    c->t_sample = 0;
    c->t_before = 0;
    c->t_early = 0;
    c->t_update = 0;
    for (i = 0; i < {S}; ++i) {{
        c->x_sample[i] = 0;
        c->x_before[i] = 0;
        c->x_early[i] = 0;
        for (w = 0; w < {W}; ++w) {{
            c->sum[w][i] = 0;
        }}
    }}
    for (w = 0; w < {W}; ++w) {{
        c->origin[w] = 0;
        c->length[w] = 0;
    }}
    for (i = 0; i < 3; ++i) {{
        c->position[i] = 0;
        c->integral[i] = 0;
    }}
    for (i = 0; i < {nu}; ++i) {{
        c->u[i] = U_HOVER[i];
    }}
    return FLAPSYM_OK;
}}

int {P}_sample({T} *c, flapsym_real t, const flapsym_real x[{S}])
{{
    int i;
    if ((c == NULL) || (x == NULL)) {{
        return FLAPSYM_ERR_NULL;
    }}
    if (c->tag != TAG) {{
        return FLAPSYM_ERR_TAG;
    }}
    if (finite(t, x, {S}) == 0) {{
        return FLAPSYM_ERR_NONFINITE;
    }}
    if (!(((x[6]*x[6]) + (x[7]*x[7]) + (x[8]*x[8]) + (x[9]*x[9])) > (flapsym_real)0)) {{
        return FLAPSYM_ERR_DOMAIN;
    }}
    if (((c->sampled != 0) && (t < c->t_sample)) || ((c->started != 0) && (t < c->t_update))) {{
        return FLAPSYM_ERR_TIME;
    }}
    if (c->started != 0) {{
        flapsym_real sum[{W * 13}];
        const casadi_real *arg[9];
        casadi_real *res[1];
        casadi_int iw[IW_SIZE];
        casadi_real work[W_SIZE];
        flapsym_real sampled = (flapsym_real)c->sampled;
        arg[0] = &t;
        arg[1] = &c->t_sample;
        arg[2] = &c->t_before;
        arg[3] = &sampled;
        arg[4] = x;
        arg[5] = c->x_sample;
        arg[6] = c->x_before;
        arg[7] = c->origin;
        arg[8] = &c->sum[0][0];
        res[0] = sum;
        (void)cas_{key}_accumulate(arg, res, iw, work, 0);
        for (i = 0; i < {W * 13}; ++i) {{
            (&c->sum[0][0])[i] = sum[i];
        }}
    }}
    for (i = 0; i < {S}; ++i) {{
        c->x_early[i] = c->x_before[i];
        c->x_before[i] = c->x_sample[i];
        c->x_sample[i] = x[i];
    }}
    c->t_early = c->t_before;
    c->t_before = c->t_sample;
    c->t_sample = t;
    c->sampled = (c->sampled < 3) ? (c->sampled + 1) : 3;
    return FLAPSYM_OK;
}}

int {P}_next_start(const {T} *c, flapsym_real *t)
{{
    flapsym_real next;
    int w;
    if ((c == NULL) || (t == NULL)) {{
        return FLAPSYM_ERR_NULL;
    }}
    if (c->tag != TAG) {{
        return FLAPSYM_ERR_TAG;
    }}
    if (c->sampled == 0) {{
        return FLAPSYM_ERR_NO_SAMPLE;
    }}
    if (c->started == 0) {{
        *t = c->t_sample;
        return FLAPSYM_OK;
    }}
    next = c->origin[0] + c->length[0];
    for (w = 1; w < {W}; ++w) {{
        if ((c->origin[w] + c->length[w]) < next) {{
            next = c->origin[w] + c->length[w];
        }}
    }}
    *t = next;
    return FLAPSYM_OK;
}}

int {P}_origins(const {T} *c, flapsym_real origin[{W}])
{{
    int w;
    if ((c == NULL) || (origin == NULL)) {{
        return FLAPSYM_ERR_NULL;
    }}
    if (c->tag != TAG) {{
        return FLAPSYM_ERR_TAG;
    }}
    if (c->started == 0) {{
        return FLAPSYM_ERR_NO_SAMPLE;
    }}
    for (w = 0; w < {W}; ++w) {{
        origin[w] = c->origin[w];
    }}
    return FLAPSYM_OK;
}}

int {P}_update({T} *c, flapsym_real t, flapsym_real u[{nu}])
{{
    flapsym_real starting[{W}];
    int first = -1;
    int i;
    int w;
    flapsym_real est[{S}];
    flapsym_real cmd[{nu}];
    flapsym_real length[{W}];
    flapsym_real z[3];
    flapsym_real limited;
    flapsym_real started;
    const casadi_real *arg[11];
    casadi_real *res[4];
    casadi_int iw[IW_SIZE];
    casadi_real work[W_SIZE];
    if ((c == NULL) || (u == NULL)) {{
        return FLAPSYM_ERR_NULL;
    }}
    if (c->tag != TAG) {{
        return FLAPSYM_ERR_TAG;
    }}
    if (finite(t, NULL, 0) == 0) {{
        return FLAPSYM_ERR_NONFINITE;
    }}
    if (c->sampled == 0) {{
        return FLAPSYM_ERR_NO_SAMPLE;
    }}
    if ((t < c->t_sample) || ((c->started != 0) && (t < c->t_update))) {{
        return FLAPSYM_ERR_TIME;
    }}
    for (w = 0; w < {W}; ++w) {{
        starting[w] = ((c->started == 0) || ((c->origin[w] + c->length[w]) <= t)) ? (flapsym_real)1 : (flapsym_real)0;
        if ((starting[w] != 0) && (first < 0)) {{
            first = w;
        }}
    }}
    if (first < 0) {{
        return FLAPSYM_ERR_NOT_DUE;
    }}
    if (c->started == 0) {{
        for (i = 0; i < {S}; ++i) {{
            est[i] = c->x_sample[i];
        }}
    }} else {{
        flapsym_real mean[{S}];
        flapsym_real rate[{S}];
        flapsym_real sampled = (flapsym_real)c->sampled;
        flapsym_real qq;
        int status = check_u(c->u);
        if (status != FLAPSYM_OK) {{
            return status;
        }}
        arg[0] = &t;
        arg[1] = &c->origin[first];
        arg[2] = &c->t_sample;
        arg[3] = &c->t_before;
        arg[4] = &c->t_early;
        arg[5] = &sampled;
        arg[6] = c->sum[first];
        arg[7] = c->x_sample;
        arg[8] = c->x_before;
        arg[9] = c->x_early;
        arg[10] = c->u;
        res[0] = mean;
        res[1] = rate;
        res[2] = est;
        (void)cas_{key}_estimate(arg, res, iw, work, 0);
        /* our averaged dynamics' checks: its state finite, |q|^2 above underflow, its result finite */
        if (finite((flapsym_real)0, mean, {S}) == 0) {{
            return FLAPSYM_ERR_NONFINITE;
        }}
        qq = (mean[6]*mean[6]) + (mean[7]*mean[7]) + (mean[8]*mean[8]) + (mean[9]*mean[9]);
        if (!(qq >= (FLAPSYM_MIN/FLAPSYM_EPSILON))) {{
            return FLAPSYM_ERR_SINGULAR;
        }}
        if (finite((flapsym_real)0, rate, {S}) == 0) {{
            return FLAPSYM_ERR_RANGE;
        }}
    }}
    started = (c->started != 0) ? (flapsym_real)1 : (flapsym_real)0;
    arg[0] = est;
    arg[1] = c->integral;
    arg[2] = c->position;
    arg[3] = &t;
    arg[4] = &c->t_update;
    arg[5] = &started;
    arg[6] = starting;
    arg[7] = c->u;
    res[0] = cmd;
    res[1] = length;
    res[2] = z;
    res[3] = &limited;
    (void)cas_{key}_command(arg, res, iw, work, 0);
    if (finite((flapsym_real)0, cmd, {nu}) == 0) {{
        return FLAPSYM_ERR_RANGE;
    }}
    /* commit: nothing above wrote the memory */
    for (i = 0; i < 3; ++i) {{
        if (limited == 0) {{
            c->integral[i] = z[i];
        }}
        c->position[i] = est[i];
    }}
    for (w = 0; w < {W}; ++w) {{
        if (starting[w] != 0) {{
            c->origin[w] = t;
            c->length[w] = length[w];
            for (i = 0; i < {S}; ++i) {{
                c->sum[w][i] = 0;
            }}
        }}
    }}
    for (i = 0; i < {nu}; ++i) {{
        c->u[i] = cmd[i];
        u[i] = cmd[i];
    }}
    c->t_update = t;
    c->started = 1;
    return (limited != 0) ? FLAPSYM_LIMITED : FLAPSYM_OK;
}}
"""


# ------------------------------------------------------------------------------ timing on this machine

def harness_source(key: str, events: list, d: dict) -> str:
    """main(): both controllers over the recorded sequence (checks), then both timed in alternation.

    A call changes the controller's memory (an update starts wingbeats, a sample adds to the sums), so
    the timed calls start from snapshots of our controller's memory taken on the way through the
    sequence: each update from the memory it had in the flight, each run of samples between two updates
    from the memory at its start. The copy costs the same for both and is timed alone beside them (the
    restore rows), and taken off."""
    W, nu = len(d["wings"]), len(d["u_hover"])
    T = f"flapsym_{key}_hover"
    samples = [e for e in events if e[0] == "sample"]
    updates = [e for e in events if e[0] == "update"]
    seg_start, seg_len = [], []  # the runs of samples between updates, in sample indices
    n, previous = 0, None
    for e in events:
        if e[0] == "sample":
            if previous != "sample":
                seg_start.append(n)
                seg_len.append(0)
            seg_len[-1] += 1
            n += 1
        previous = e[0]
    order = "".join("s" if e[0] == "sample" else "u" for e in events)
    proto = (f"int cas_{key}_hover_init({T} *c);\nint cas_{key}_hover_sample({T} *c, double t, const double x[13]);\n"
             f"int cas_{key}_hover_update({T} *c, double t, double u[{nu}]);\n"
             f"int cas_{key}_hover_next_start(const {T} *c, double *t);\n")
    sample_passes = max(1, math.ceil(ROUND_CALLS / len(samples)))
    update_passes = max(1, math.ceil(ROUND_CALLS / len(updates)))
    L = ["#define _POSIX_C_SOURCE 199309L", "#include <math.h>", "#include <stdio.h>", "#include <string.h>",
         "#include <time.h>", f'#include "flapsym/{key}_hover.h"', proto,
         "#define KEEP(p) __asm__ __volatile__(\"\" : : \"r\"(p) : \"memory\")  /* the copy happens */",
         f"#define NS {len(samples)}", f"#define NU_EV {len(updates)}", f"#define NSEG {len(seg_start)}",
         f"#define NU {nu}", f"#define NE {len(events)}", f"#define W {W}",
         "static volatile double sink;",
         "static double now(void) { struct timespec ts; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);"
         " return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec; }",
         f'static const char ORDER[NE + 1] = "{order}";',
         "static const double TS[NS] = {" + ", ".join(lit(e[1]) for e in samples) + "};",
         "static const double XS[NS][13] = {" + rows([e[2] for e in samples]) + "};",
         "static const double TU[NU_EV] = {" + ", ".join(lit(e[1]) for e in updates) + "};",
         "static const double U_REC[NU_EV][NU] = {" + rows([e[2] for e in updates]) + "};",
         "static const int SEG_START[NSEG] = {" + ", ".join(map(str, seg_start)) + "};",
         "static const int SEG_LEN[NSEG] = {" + ", ".join(map(str, seg_len)) + "};",
         f"static {T} SNAP_S[NSEG], SNAP_U[NU_EV];",
         "static double U_OURS[NU_EV][NU], U_CAS[NU_EV][NU];",
         "static int ST_OURS[NU_EV], ST_CAS[NU_EV];", "static double T_OURS[NU_EV], T_CAS[NU_EV];",
         "static double worst_times(const double *a, const double *b) { double worst = 0; int k;"
         " for (k = 0; k < NU_EV; ++k) if (fabs(a[k] - b[k]) > worst) worst = fabs(a[k] - b[k]); return worst; }"]
    # the sequence in order with one controller, each update at the wingbeat start the controller gives
    # (it keeps the wings' clock: the peer's, ulps from ours, is its own); snapshots of ours on the way
    for who, prefix in (("ours", f"flapsym_{key}_hover"), ("cas", f"cas_{key}_hover")):
        snap = ("if (k < NSEG && SEG_START[k] == s) SNAP_S[k++] = c;", "SNAP_U[u] = c;") if who == "ours" else ("", "")
        L.append(f"static int replay_{who}(void) {{ {T} c; int e, s = 0, u = 0, k = 0, st;"
                 f" if ({prefix}_init(&c) != 0) return -100;"
                 f" for (e = 0; e < NE; ++e) {{ if (ORDER[e] == 's') {{ {snap[0]}"
                 f" if ((st = {prefix}_sample(&c, TS[s], XS[s])) < 0) return st; ++s; }}"
                 f" else {{ {snap[1]} if ((st = {prefix}_next_start(&c, &T_{who.upper()}[u])) < 0) return st;"
                 f" if ((ST_{who.upper()}[u] = {prefix}_update(&c, T_{who.upper()}[u], U_{who.upper()}[u])) < 0)"
                 f" return ST_{who.upper()}[u]; ++u; }} }} return 0; }}")
    L.append("static double worst_inputs(double a[NU_EV][NU], double b[NU_EV][NU]) { double worst = 0; int k, j;"
             " for (j = 0; j < NU; ++j) { double diff = 0, size = 0; for (k = 0; k < NU_EV; ++k) {"
             " if (fabs(a[k][j] - b[k][j]) > diff) diff = fabs(a[k][j] - b[k][j]);"
             " if (fabs(a[k][j]) > size) size = fabs(a[k][j]); }"
             " if (diff > 0 && diff / (size + 1e-300) > worst) worst = diff / (size + 1e-300); } return worst; }")
    # each update and each run of samples from the same snapshot, ours against the peer's
    L.append(f"static double from_snapshots(int *statuses) {{ double u1[NU_EV][NU]; int k, j, i, w;"
             f" double diff[W][13], size[W][13], worst = 0; *statuses = 0;"
             f" for (k = 0; k < NU_EV; ++k) {{ {T} c = SNAP_U[k];"
             f" if (cas_{key}_hover_update(&c, TU[k], u1[k]) != ST_OURS[k]) ++*statuses; }}"
             f" memset(diff, 0, sizeof diff); memset(size, 0, sizeof size);"
             f" for (j = 0; j < NSEG; ++j) {{ {T} a = SNAP_S[j], b = SNAP_S[j];"
             f" for (i = SEG_START[j]; i < SEG_START[j] + SEG_LEN[j]; ++i) {{"
             f" if (flapsym_{key}_hover_sample(&a, TS[i], XS[i]) != cas_{key}_hover_sample(&b, TS[i], XS[i]))"
             f" ++*statuses; }}"
             f" for (w = 0; w < W; ++w) for (i = 0; i < 13; ++i) {{"
             f" if (fabs(a.sum[w][i] - b.sum[w][i]) > diff[w][i]) diff[w][i] = fabs(a.sum[w][i] - b.sum[w][i]);"
             f" if (fabs(a.sum[w][i]) > size[w][i]) size[w][i] = fabs(a.sum[w][i]); }} }}"
             f" for (w = 0; w < W; ++w) for (i = 0; i < 13; ++i) if (diff[w][i] > 0 && diff[w][i] / size[w][i] > worst)"
             f" worst = diff[w][i] / size[w][i];"
             f" sink = worst; {{ double u_worst = worst_inputs(u1, U_OURS);"
             f" return u_worst > worst ? u_worst : worst; }} }}")
    for who, prefix in (("ours", f"flapsym_{key}_hover"), ("cas", f"cas_{key}_hover"), ("restore", None)):
        call_s = f"status |= {prefix}_sample(&c, TS[i], XS[i]);" if prefix else "KEEP(&c);"
        call_u = (f"status |= {prefix}_update(&c, TU[k], u); acc += u[0];" if prefix else "acc += c.u[0];")
        L.append(f"static double time_{who}_sample(void) {{ long p; int j, i, status = 0; double acc = 0, t0; {T} c;"
                 f" t0 = now(); for (p = 0; p < {sample_passes}; ++p) for (j = 0; j < NSEG; ++j) {{"
                 f" c = SNAP_S[j]; KEEP(&c);"
                 f" for (i = SEG_START[j]; i < SEG_START[j] + SEG_LEN[j]; ++i) {{ {call_s} }} acc += c.sum[0][0]; }}"
                 f" sink = acc + status; return (now() - t0) / ({sample_passes}.0 * NS); }}")
        L.append(f"static double time_{who}_update(void) {{ long p; int k, status = 0; double acc = 0, t0, u[NU];"
                 f" {T} c; t0 = now(); for (p = 0; p < {update_passes}; ++p) for (k = 0; k < NU_EV; ++k) {{"
                 f" c = SNAP_U[k]; KEEP(&c);"
                 f" {call_u} }} sink = acc + status; return (now() - t0) / ({update_passes}.0 * NU_EV); }}")
    labels = ["ours_sample", "cas_sample", "restore_sample", "ours_update", "cas_update", "restore_update"]
    L.append("int main(void) { int r, j, st, statuses; double lo[6];"
             f" double (*f[6])(void) = {{{', '.join('time_' + lb for lb in labels)}}};"
             ' if ((st = replay_ours()) != 0) { printf("fail ours %d\\n", st); return 1; }'
             ' if ((st = replay_cas()) != 0) { printf("fail cas %d\\n", st); return 1; }'
             ' printf("check recorded %.3e\\n", worst_inputs(U_OURS, (double (*)[NU])U_REC));'
             ' printf("check sequence %.3e\\n", worst_inputs(U_OURS, U_CAS));'
             ' printf("check recorded_clock %.3e\\n", worst_times(T_OURS, TU));'
             ' printf("check clock %.3e\\n", worst_times(T_OURS, T_CAS));'
             " statuses = 0; for (j = 0; j < NU_EV; ++j) statuses += ST_OURS[j] != ST_CAS[j];"
             ' printf("check sequence_statuses %d\\n", statuses);'
             ' printf("check snapshots %.3e\\n", from_snapshots(&statuses));'
             ' printf("check snapshot_statuses %d\\n", statuses);'
             " statuses = 0; for (j = 0; j < NU_EV; ++j) statuses += ST_OURS[j] == 1;"
             ' printf("count limited %d\\n", statuses);'
             # the labels in alternation, every round timing each once in turn: this machine's speed drifts
             f" for (j = 0; j < 6; ++j) lo[j] = INFINITY;"
             f" for (r = 0; r < {ROUNDS}; ++r) for (j = 0; j < 6; ++j) {{"
             " double t = f[j](); if (t < lo[j]) lo[j] = t; }"
             + "".join(f' printf("time {lb} %.3f\\n", lo[{j}]);' for j, lb in enumerate(labels)) + " return 0; }")
    return "\n".join(L) + "\n", {"samples": len(samples), "updates": len(updates), "runs_of_samples": len(seg_start),
                                 "sample_passes": sample_passes, "update_passes": update_passes}


def build_peer(key: str, paper: str, d: dict, directory: Path, real: str) -> tuple[Path, Path]:
    """(CasADi's C, the wrapper's C) of the peer, in directory."""
    functions = casadi_functions(key, paper, d)
    cas_c = generate_casadi(directory, key, functions, real)
    wrapper = directory / f"cas_{key}_hover.c"
    wrapper.write_text(wrapper_source(key, paper, d, functions))
    return cas_c, wrapper


def time_vehicle(key: str, paper: str, d: dict, events: list, tmp: Path) -> dict:
    cas_c, wrapper = build_peer(key, paper, d, tmp / f"{key}_double", "double")
    src, counts = harness_source(key, events, d)
    c = tmp / f"time_{key}.c"
    c.write_text(src)
    exe = tmp / f"time_{key}"
    run(["gcc", *CFLAGS, "-I", str(GENERATED / "include"), "-I", str(cas_c.parent), str(c),
         str(GENERATED / "src" / f"{key}_hover.c"), str(cas_c), str(wrapper), "-o", str(exe), "-lm"])
    best: dict[str, float] = {}
    checks: dict[str, float] = {}
    for _ in range(RUNS):
        for line in run([str(exe)]).splitlines():
            kind, name, value = line.split()
            if kind == "fail":
                raise RuntimeError(f"{key}: the replay of {name}'s controller failed with status {value}")
            if kind in ("check", "count"):
                checks[name] = float(value)
            else:
                best[name] = min(best.get(name, math.inf), float(value))
    # both fly the same before anything is timed (the run stops otherwise)
    for name in ("recorded", "sequence", "snapshots"):
        if not checks[name] <= AGREEMENT:
            raise AssertionError(f"{key}: {name}: the controllers differ by {checks[name]:.3e} (relative)")
    for name in ("sequence_statuses", "snapshot_statuses"):
        if checks[name] != 0:
            raise AssertionError(f"{key}: {int(checks[name])} calls returned different statuses ({name})")
    out = {"checks": checks, "counts": counts, "gross_ns": {k: round(v, 2) for k, v in best.items()}}
    for call in ("sample", "update"):
        restore = best[f"restore_{call}"]
        ours, cas = best[f"ours_{call}"] - restore, best[f"cas_{call}"] - restore
        out[call] = {"ours_ns": round(ours, 2), "casadi_ns": round(cas, 2), "restore_ns": round(restore, 2),
                     "ratio": round(ours / cas, 3), "met": ours / cas < TARGET}
    return out


# ------------------------------------------------------------------------------ Cortex-M4 sizes

OURS_CALLS = ("init", "sample", "next_start", "origins", "update")


def object_sizes(obj: Path) -> tuple[int, int, dict[str, int], list[str]]:
    """(.text, .rodata, {function symbol: bytes}, undefined symbols) of an object."""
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
    undefined = sorted(line.split()[-1] for line in run(["arm-none-eabi-nm", "-u", str(obj)]).splitlines()
                       if line.strip())
    return text, rodata, symbols, undefined


def linked_sizes(key: str, nu: int, tmp: Path, ours_o: Path, peer_os: list[Path], peer_dir: Path) -> dict:
    """`.text` a firmware gains by calling the five functions (a program calling each once, linked with
    newlib's nosys specs and --gc-sections, less the same program calling none): the objects' code that
    is reached and what it pulls in from libm and libgcc (CasADi's float C calls the double sqrt, sin, cos)."""
    out = {}
    for who, objs, prefix in (("none", [], None), ("ours", [ours_o], f"flapsym_{key}_hover"),
                              ("casadi", peer_os, f"cas_{key}_hover")):
        calls = "" if prefix is None else (
            f"{prefix}_init(&c); {prefix}_sample(&c, 0.0f, x); {prefix}_next_start(&c, &t);"
            f" {prefix}_update(&c, t, u); {prefix}_origins(&c, u);")
        main = tmp / f"main_{key}_{who}.c"
        main.write_text(f'#include "flapsym/{key}_hover.h"\n'
                        + "".join(f"int cas_{key}_hover_{n};\n" for n in (
                            f"init(flapsym_{key}_hover *c)",
                            f"sample(flapsym_{key}_hover *c, float t, const float x[13])",
                            f"next_start(const flapsym_{key}_hover *c, float *t)",
                            f"update(flapsym_{key}_hover *c, float t, float u[{nu}])",
                            f"origins(const flapsym_{key}_hover *c, float o[])"))
                        + f"static flapsym_{key}_hover c; volatile float sink;\n"
                        f"int main(void) {{ float x[13] = {{0}}, u[{nu}] = {{0}}, t = 0; x[6] = 1; {calls}"
                        " sink = u[0] + t; return 0; }\n")
        elf = tmp / f"{key}_{who}.elf"
        run(["arm-none-eabi-gcc", *M4, "-I", str(GENERATED / "include"), "-I", str(peer_dir), str(main),
             *map(str, objs), "--specs=nosys.specs", "-Wl,--gc-sections", "-o", str(elf), "-lm"])
        out[who] = sum(int(line.split()[1]) for line in run(["arm-none-eabi-size", "-A", str(elf)]).splitlines()
                       if line.split() and line.split()[0] == ".text")
    return {"ours": out["ours"] - out["none"], "casadi": out["casadi"] - out["none"], "program": out["none"]}


def m4_sizes(key: str, paper: str, d: dict, tmp: Path) -> dict:
    include = ["-I", str(GENERATED / "include")]
    ours_o = tmp / f"{key}_hover_m4.o"
    run(["arm-none-eabi-gcc", *M4, *include, "-c", str(GENERATED / "src" / f"{key}_hover.c"), "-o", str(ours_o)])
    cas_c, wrapper = build_peer(key, paper, d, tmp / f"{key}_float", "float")
    cas_o, wrap_o = tmp / f"cas_{key}_m4.o", tmp / f"cas_{key}_hover_m4.o"
    run(["arm-none-eabi-gcc", *M4, "-c", str(cas_c), "-o", str(cas_o)])
    run(["arm-none-eabi-gcc", *M4, *include, "-I", str(cas_c.parent), "-c", str(wrapper), "-o", str(wrap_o)])
    linked = linked_sizes(key, len(d["u_hover"]), tmp, ours_o, [cas_o, wrap_o], cas_c.parent)
    # CasADi's float C still calls the double sqrt, sin and cos (PITFALLS.md): the same source with its
    # calls made float, beside it, to show what that costs (not CasADi's output: a fairer floor for it)
    float_c = cas_c.with_name(f"{cas_c.stem}_float_math.c")
    float_c.write_text(re.sub(r"\b(sqrt|sin|cos)\(", r"\1f(", cas_c.read_text()))
    float_o = tmp / f"cas_{key}_float_math_m4.o"
    run(["arm-none-eabi-gcc", *M4, "-c", str(float_c), "-o", str(float_o)])
    float_text = object_sizes(float_o)[0] + object_sizes(wrap_o)[0]
    float_linked = linked_sizes(key, len(d["u_hover"]), tmp, ours_o, [float_o, wrap_o], cas_c.parent)["casadi"]
    ot, orod, osym, _ = object_sizes(ours_o)
    ct, crod, csym, cundef = object_sizes(cas_o)
    wt, wrod, wsym, _ = object_sizes(wrap_o)
    # which casadi_fN is which function: CasADi writes "/* name:(...) */" above each
    src = cas_c.read_text()
    index = {m.group(1): m.group(2) for m in re.finditer(r"/\* (\w+):\(.*?\*/\nstatic int casadi_f(\d+)\(", src)}
    stem = cas_c.stem
    arithmetic = {}  # each CasADi function's code: its entry point and its casadi_fN (possibly in line)
    for name, k in index.items():
        arithmetic[name] = csym.get(name, 0) + csym.get(f"{stem}_f{k}", 0)
    interface = {n: v for n, v in csym.items() if n not in arithmetic and not re.fullmatch(rf"{stem}_f\d+", n)}
    per = {}
    for call in OURS_CALLS:
        theirs = wsym.get(f"cas_{key}_hover_{call}", 0)
        parts = {"sample": ["accumulate"], "update": ["estimate", "command"]}.get(call, [])
        theirs += sum(arithmetic[f"cas_{key}_{p}"] for p in parts)
        per[call] = {"ours": osym.get(f"flapsym_{key}_hover_{call}", 0), "casadi": theirs,
                     "casadi_parts": {p: arithmetic[f"cas_{key}_{p}"] for p in parts}}
    ours_static = {n: v for n, v in osym.items() if not any(n == f"flapsym_{key}_hover_{c}" for c in OURS_CALLS)}
    wrap_static = {n: v for n, v in wsym.items() if not any(n == f"cas_{key}_hover_{c}" for c in OURS_CALLS)}
    peer_text = ct + wt
    used = peer_text - sum(interface.values())
    return {"ours_text": ot, "ours_rodata": orod, "casadi_text": peer_text, "casadi_rodata": crod + wrod,
            "casadi_generated_text": ct, "wrapper_text": wt, "casadi_interface_text": sum(interface.values()),
            "casadi_used_text": used, "ratio": round(ot / peer_text, 3), "ratio_used": round(ot / used, 3),
            "met": ot / peer_text < TARGET, "met_used": ot / used < TARGET, "per_function": per,
            "ours_static": ours_static, "wrapper_static": wrap_static, "linked": linked,
            "float_math": {"text": float_text, "linked": float_linked},
            "casadi_double": [u for u in cundef
                              if u.startswith(("__aeabi_d", "__aeabi_f2d")) or u in ("sqrt", "sin", "cos")]}


# ------------------------------------------------------------------------------ the report

def verdict(ratio: float) -> str:
    if ratio < TARGET:
        return f"< {TARGET:g} met by {TARGET - ratio:.3f}"
    return f"< {TARGET:g} missed by {ratio - TARGET:.3f}"


def report(results: dict, loads: tuple[str, str], rounds: int, runs: int) -> str:
    """The section "## Hover controller against CasADi's C", every number from this run."""
    lines = ["## Hover controller against CasADi's C", "",
             f"Written by `python benchmarks/hover_controller.py` (one run measures everything below) on "
             f"{time.strftime('%Y-%m-%d', time.gmtime())} on {machine('CasADi ' + ca.__version__)}. Load average at the start {loads[0]}; "
             f"at the end {loads[1]}.", "",
             "Each vehicle's generated hover controller (`generated/c/src/<vehicle>_hover.c`) against the same "
             "controller with CasADi's C for its arithmetic. The peer: the sample's accumulation (each wing's "
             "piece since the last sample, the parabola through it and the two before), the update's estimate (the mean over the starting wing's wingbeat, carried half a "
             "wingbeat on by `generated/casadi/<paper>_averaged_flight_dynamics.casadi` with the vehicle's p "
             "and body as numbers) and its command (the error state from the quaternion, u = u_hover - gain "
             "(e, z) for the starting wings with the gain and hover inputs of `derivation/hover_control.py` "
             "rounded to doubles as ours are, the actuators' limits in order with `if_else`, the wingbeat "
             "lengths) as three CasADi SX functions (`cse` on), their C by `casadi.CodeGenerator`, called from "
             "a small C controller (in the script) on our struct type with our checks, statuses, anti-windup "
             "and commit, so only the arithmetic differs. The sequence: a hover flight recorded through the "
             "Python API (`HoverController` flown by `GeneratedFlight`, the state sampled at "
             f"{RATE:g} Hz, the first nominal perturbation of `simulator/hover.py`, {WINGBEATS} nominal "
             "wingbeats): its sample and update calls. Before any timing both replay it in order, each "
             "updating at the wingbeat start it gives itself (each keeps the wings' clock), and each update "
             "and each run of samples is also replayed on the peer from our controller's memory at that "
             f"point: every input within {AGREEMENT:g} of its largest size over the flight, every sum within "
             f"{AGREEMENT:g} of its largest, the same statuses, or the run stops (the two differ by round-off, "
             "the same formulas in another order). Time: double, gcc `" + " ".join(CFLAGS) + "`, each call "
             "from a copy of our controller's memory where the flight had it (an update from the memory before "
             "it, a run of samples from the memory at its start); the copies alone are timed beside them and "
             "taken off (the restore column). The six timers alternate: each of "
             f"{rounds} rounds (at least {ROUND_CALLS} calls each, on the thread's CPU-time clock) times every one "
             f"of them once in turn, each keeps its best round, and the best of {runs} process(es) is taken. "
             "Cortex-M4: the float build (`" + " ".join(M4[:6]) + " -DFLAPSYM_SINGLE_PRECISION`; CasADi's "
             "`casadi_real=float`), `.text` and `.rodata` of our whole object against CasADi's generated C "
             "plus the wrapper, per function by symbol (`arm-none-eabi-nm -S`; a peer call counts its wrapper "
             "function and the CasADi functions it calls); and what a firmware gains in `.text` by calling the "
             "five functions (linked with newlib's nosys specs and `--gc-sections`, less the same program "
             "calling none: CasADi's interface functions drop out, libm's and libgcc's code comes in).", "",
             f"Targets: ours / CasADi below {TARGET:g} for the update's and the sample's time and for Cortex-M4 "
             "`.text` (\"faster and smaller than that\")."]
    for key, entry in results.items():
        timing, m4 = entry["timing"], entry["cortex_m4"]
        if isinstance(timing, str):
            lines += ["", f"### {key} ({entry['paper']}): skipped", "", timing]
            continue
        oks = [timing["sample"]["met"], timing["update"]["met"]]
        if not isinstance(m4, str):
            oks.append(m4["met"])
        verdict_text = ("all targets met" if all(oks) else "all targets missed" if not any(oks)
                        else f"{sum(oks)} of {len(oks)} targets met")
        ch, n = timing["checks"], timing["counts"]
        lines += ["", f"### {key} ({entry['paper']}, `vehicles/{key}.toml`): {verdict_text}", "",
                  f"Recorded: {n['samples']} samples and {n['updates']} updates ({int(ch['limited'])} limited), "
                  f"{n['runs_of_samples']} runs of samples. Agreement: in order, the inputs within "
                  f"{ch['sequence']:.2e} of their largest, the wingbeat starts within {ch['clock']:.2e} s; from "
                  f"our memory, inputs and sums within {ch['snapshots']:.2e}; statuses the same at every call. "
                  f"Our C compiled here gives the recorded inputs and starts to {ch['recorded']:.1e} and "
                  f"{ch['recorded_clock']:.1e} s.", "",
                  "| call | ours ns | CasADi ns | ours / CasADi | target | restore ns (taken off) |",
                  "| --- | ---: | ---: | ---: | --- | ---: |"]
        for call in ("sample", "update"):
            t = timing[call]
            lines.append(f"| `_{call}` | {t['ours_ns']:.2f} | {t['casadi_ns']:.2f} | {t['ratio']:.3f} | "
                         f"{verdict(t['ratio'])} | {t['restore_ns']:.2f} |")
        if isinstance(m4, str):
            lines += ["", f"Cortex-M4: {m4}."]
            continue
        lines += ["", f"Cortex-M4 float build: `.text` ours {m4['ours_text']} bytes, CasADi {m4['casadi_text']} "
                  f"(its generated C {m4['casadi_generated_text']}, of which {m4['casadi_interface_text']} its "
                  f"interface functions nothing calls, and the wrapper {m4['wrapper_text']}), ratio "
                  f"{m4['ratio']:.3f} ({verdict(m4['ratio'])}); without CasADi's interface functions "
                  f"{m4['casadi_used_text']}, ratio {m4['ratio_used']:.3f}. `.rodata` ours {m4['ours_rodata']}, "
                  f"CasADi {m4['casadi_rodata']}. Linked into a firmware: ours adds {m4['linked']['ours']} bytes of "
                  f"`.text`, CasADi's {m4['linked']['casadi']} (ratio "
                  f"{m4['linked']['ours'] / m4['linked']['casadi']:.3f}); CasADi's float object calls "
                  + ", ".join(f"`{u}`" for u in m4["casadi_double"]) + " (double precision); with those calls "
                  f"made float in its source (`sqrtf`, `sinf`, `cosf`: not what CasADi writes, a floor for it) "
                  f"{m4['float_math']['text']} bytes of `.text` and {m4['float_math']['linked']} linked (ratios "
                  f"{m4['ours_text'] / m4['float_math']['text']:.3f}, "
                  f"{m4['linked']['ours'] / m4['float_math']['linked']:.3f}). Per function:", "",
                  "| function | ours [B] | CasADi [B] | of which CasADi's generated C | ours / CasADi |",
                  "| --- | ---: | ---: | --- | ---: |"]
        for call, f in m4["per_function"].items():
            parts = ", ".join(f"`{p}` {v}" for p, v in f["casadi_parts"].items()) or "none"
            ratio = f"{f['ours'] / f['casadi']:.2f}" if f["casadi"] else "-"
            lines.append(f"| `{call}` | {f['ours']} | {f['casadi']} | {parts} | {ratio} |")
        statics = lambda syms: ", ".join(  # noqa: E731
            f"`{k}` {v}" for k, v in sorted(syms.items(), key=lambda kv: -kv[1])) or "none"
        lines += [f"| static helpers | {sum(m4['ours_static'].values())} | {sum(m4['wrapper_static'].values())} | | |",
                  f"| whole object(s) (`.text`) | {m4['ours_text']} | {m4['casadi_text']} | "
                  f"{m4['casadi_generated_text']} | {m4['ratio']:.3f} |", "",
                  f"Static helpers: ours {statics(m4['ours_static'])} (the averaged dynamics is in line in "
                  f"`update`); the wrapper's {statics(m4['wrapper_static'])}."]
    return "\n".join(lines) + "\n"


def parser():
    return timing_parser(__doc__.splitlines()[0], ROUNDS, RUNS)


def main(argv=None) -> int:
    global ROUNDS, RUNS
    args = parser().parse_args(argv)
    ROUNDS, RUNS = args.rounds, args.runs
    start = load_average()
    results = {}
    with tempfile.TemporaryDirectory() as directory:
        tmp = Path(directory)
        for key, paper in VEHICLES.items():
            c, events = record(key, paper)
            d = controller_data(key, paper, c)
            entry = {"paper": paper}
            try:
                entry["timing"] = time_vehicle(key, paper, d, events, tmp)
            except (RuntimeError, OSError) as error:  # a peer that cannot be built is skipped, never beaten
                entry["timing"] = f"skipped: the peer could not be built or run ({str(error).splitlines()[0]})"
            if not shutil.which("arm-none-eabi-gcc"):
                entry["cortex_m4"] = "skipped: arm-none-eabi-gcc not installed"
            else:
                try:
                    entry["cortex_m4"] = m4_sizes(key, paper, d, tmp)
                except RuntimeError as error:
                    entry["cortex_m4"] = f"skipped: the float build failed ({str(error).splitlines()[0]})"
            results[key] = entry
    print(f"load average {load_average()}")
    met = True
    for key, entry in results.items():
        timing, m4 = entry["timing"], entry["cortex_m4"]
        print(f"\n{key} ({entry['paper']}), gcc {' '.join(CFLAGS)}, ns per call (best of {RUNS} runs x {ROUNDS} "
              "alternating rounds, the memory's copy taken off):")
        if isinstance(timing, str):
            print(timing)
            met = False
        else:
            print(f"checks: {json.dumps(timing['checks'])}")
            for call in ("sample", "update"):
                t = timing[call]
                met &= t["met"]
                print(f"{call:8} ours {t['ours_ns']:8.2f}  CasADi {t['casadi_ns']:8.2f}  ratio {t['ratio']:.3f}  "
                      f"(restore {t['restore_ns']:.2f})  {verdict(t['ratio'])}")
        if isinstance(m4, str):
            print(f"Cortex-M4: {m4}")
        else:
            met &= m4["met"]
            print(f"Cortex-M4 -Os float .text: ours {m4['ours_text']} B, CasADi {m4['casadi_text']} B "
                  f"(without its interface functions {m4['casadi_used_text']}), ratio {m4['ratio']:.3f} "
                  f"{verdict(m4['ratio'])}; .rodata ours {m4['ours_rodata']} B, CasADi {m4['casadi_rodata']} B; "
                  f"linked: ours +{m4['linked']['ours']} B, CasADi +{m4['linked']['casadi']} B")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    # a missed target is printed, not a failure (as the other benchmarks)
    print(f"\ntargets: {'all met' if met else 'some MISSED or skipped (above)'}")
    text = report(results, (start, load_average()), ROUNDS, RUNS)
    publish(text, args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
