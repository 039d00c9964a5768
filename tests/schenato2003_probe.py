"""The schenato2003 points of the embedded probe (tests/embedded/probe_schenato2003.c): seeded
admissible points like the hypothesis tests', then one bad input per kind, written as exact
hexadecimal literals into probe_points_schenato2003.h."""
from __future__ import annotations

import math
import random
from pathlib import Path

from doman2009_reference import as_real
from schenato2003_reference import PARAM_NAMES

PREFIX = "schenato2003_"
FUNCTIONS = ("stroke", "instantaneous_wrench", "average_wrench", "average_wrench_jacobian", "input_map")
# one bad value per kind: (argument, key, value, the function that must reject it, expected code)
BAD = (("p", "F", math.nan, "average_wrench", "FLAPSYM_ERR_NONFINITE"),
       ("p", "A_0", 2.0, "input_map", "FLAPSYM_ERR_DOMAIN"),
       ("u", 0, 1.0, "average_wrench", "FLAPSYM_ERR_DOMAIN"),
       ("u", 1, -1.5, "stroke", "FLAPSYM_ERR_DOMAIN"),
       ("t", None, math.inf, "instantaneous_wrench", "FLAPSYM_ERR_NONFINITE"),
       ("p", "T", 0.0, "average_wrench_jacobian", "FLAPSYM_ERR_DOMAIN"))


def points(single: bool, n_random: int = 30) -> list[dict]:
    rng = random.Random(20031209)
    out = []
    for k in range(n_random):
        T = 1 / math.exp(rng.uniform(math.log(50.0), math.log(300.0)))
        p = {"F": math.exp(rng.uniform(math.log(1e-10), math.log(1e-7))),
             "L": math.exp(rng.uniform(math.log(5e-3), math.log(3e-2))),
             "A_0": [1.0, 1.5, 0.5, rng.uniform(0.3, 1.5)][k % 4], "T": T, "K_DC": 0.05,
             "omega_n": 2 * math.pi * 150, "Q": 3.0}
        u = []
        for _ in range(2):
            u += [[0.5, 0.05, 0.95, rng.uniform(0.1, 0.9)][k % 4], rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)]
        out.append({"p": p, "u": u, "t": rng.uniform(-2, 2) * T})
    for arg, key, value, _, _ in BAD:
        pt = {k: (dict(v) if isinstance(v, dict) else list(v) if isinstance(v, list) else v)
              for k, v in out[0].items()}
        if key is None:
            pt[arg] = value
        else:
            pt[arg][key] = value
        out.append(pt)
    for pt in out:  # the exact values the C program will hold
        pt["p"] = {a: as_real(b, single) for a, b in pt["p"].items()}
        pt["u"] = [as_real(b, single) for b in pt["u"]]
        pt["t"] = as_real(pt["t"], single)
    return out


def inputs_of(name: str, pt: dict) -> dict:
    return {
        "stroke": {"p": pt["p"], "rho": pt["u"][0], "kappa": pt["u"][1], "gamma": pt["u"][2], "t": pt["t"]},
        "instantaneous_wrench": {"p": pt["p"], "u": pt["u"], "t": pt["t"]},
        "average_wrench": {"p": pt["p"], "u": pt["u"]},
        "average_wrench_jacobian": {"p": pt["p"], "u": pt["u"]},
        "input_map": {"p": pt["p"]},
    }[name]


def write_points(pts: list[dict], directory: Path) -> Path:
    from test_c_embedded import c_literal

    rows = ",\n".join("    {" + ", ".join(c_literal(pt["p"][n]) for n in PARAM_NAMES) + "}" for pt in pts)
    u = ",\n".join("    {" + ", ".join(c_literal(v) for v in pt["u"]) + "}" for pt in pts)
    text = f"""/* Probe points written by tests/schenato2003_probe.py. */
#include <math.h>
#define SCHENATO_N {len(pts)}
static const flapsym_schenato2003_params schenato_p[SCHENATO_N] = {{
{rows}
}};
static const flapsym_real schenato_u[SCHENATO_N][6] = {{
{u}
}};
static const flapsym_real schenato_t[SCHENATO_N] = {{{", ".join(c_literal(pt["t"]) for pt in pts)}}};
"""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "probe_points_schenato2003.h").write_text(text)
    return directory


def results_of(parsed: dict) -> dict:
    """The schenato2003 lines of a parsed probe run, keyed (function, point), input_map's B^+ joined to B."""
    out = {}
    for (name, k), (status, vals) in parsed.items():
        if name.startswith(PREFIX) and name != PREFIX + "input_map_pinv":
            fn = name[len(PREFIX):]
            if fn == "input_map":
                vals = vals + parsed[PREFIX + "input_map_pinv", k][1]
            out[fn, k] = (status, vals)
    return out
