"""A probe program for one vehicle's folded C library (generated/c/src/<vehicle>.c), and the model it is
checked against.

The probe calls every folded function at seeded admissible points and at bad ones, with every output
first filled with 12345, and prints `<function> <point> <status> <hex bits of every output>` (the bits
also when the call failed, so that a test sees the outputs were left alone); then each function with
NULL for each pointer in turn (`null:<function>:<argument> 0 <status>`), and each constant
(`const:<name> 0 0 <bits>`). The reference is the SymPy model of the vehicle's paper (40-digit mpmath,
tests/doman2009_reference.py, tests/schenato2003_reference.py) at the vehicle's parameters: the doubles
codegen/backends/vehicles derives from the vehicle file, which the folded library has as constants.
"""
from __future__ import annotations

import math
import random
import re
from pathlib import Path

from c_library import GENERATED, header_prototypes, status_codes
from flapsym.runtime.models import model
from flapsym.runtime.vehicle_files import load
import doman2009_reference
import schenato2003_reference

ROOT = Path(__file__).resolve().parent.parent
VEHICLES = {path.stem: load(path).paper for path in sorted((ROOT / "flapsym" / "vehicles").glob("*.toml"))}
STATUS = status_codes()
FILL = 12345.0
N_GOOD = 24


def parameters(key: str) -> dict:
    v = load(ROOT / "flapsym" / "vehicles" / f"{key}.toml")
    return model(v.paper).load("parameters")(v)


def vehicle(key: str):
    return load(ROOT / "flapsym" / "vehicles" / f"{key}.toml")


def _named(paper: str, u: list[float], t: float) -> dict:
    """A point: u, t, and the scalars of the stroke (one wing's inputs, the first of u)."""
    names = ("omega", "delta") if paper == "doman2009" else ("rho", "kappa", "gamma")
    return {"u": list(u), "t": t, **dict(zip(names, u))}


# (what, index of u or "t", value, expected status); a function not reading that input expects OK
BAD = {
    "doman2009": [("delta_L = omega_L / 2", 1, None, "FLAPSYM_ERR_DOMAIN"), ("omega_L NaN", 0, math.nan, "FLAPSYM_ERR_NONFINITE"),
                  ("t infinite", "t", math.inf, "FLAPSYM_ERR_NONFINITE"), ("omega_R < 0", 2, -1.0, "FLAPSYM_ERR_DOMAIN")],
    "schenato2003": [("rho_l = 1", 0, 1.0, "FLAPSYM_ERR_DOMAIN"), ("kappa_l = -1", 1, -1.0, "FLAPSYM_ERR_DOMAIN"),
                     ("gamma_l NaN", 2, math.nan, "FLAPSYM_ERR_NONFINITE"), ("t infinite", "t", math.inf, "FLAPSYM_ERR_NONFINITE"),
                     ("rho_r = 0", 3, 0.0, "FLAPSYM_ERR_DOMAIN")],
}


def points(key: str) -> tuple[list[dict], list[tuple[str, object, str]]]:
    """N_GOOD admissible points about the vehicle's hover (seeded), then one per BAD entry."""
    paper = VEHICLES[key]
    p = parameters(key)
    rng = random.Random(20261216)
    out = []
    for _ in range(N_GOOD):
        if paper == "doman2009":
            u = []
            for _ in range(2):
                om = 2 * math.pi * 120 * rng.uniform(0.5, 1.5)
                u += [om, rng.uniform(-0.95, 0.95) * om / 2]
            t = rng.uniform(-2, 2) * 2 * math.pi / u[0]
        else:
            u = [x for _ in range(2) for x in (rng.uniform(0.1, 0.9), rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6))]
            t = rng.uniform(-2, 2) * p["T"]
        out.append(_named(paper, u, t))
    bad = []
    for what, where, value, code in BAD[paper]:
        u, t = list(out[0]["u"]), out[0]["t"]
        if where == "t":
            t = value
        else:
            u[where] = u[where - 1] / 2 if value is None else value
        out.append(_named(paper, u, t))
        bad.append((what, where, code))
    return out, bad


def reads(paper: str, function: str, where) -> bool:
    """Whether a folded function reads the input a bad point changed."""
    if where == "t":
        return function in ("stroke", "instantaneous_wrench")
    if function == "stroke":
        return where < (2 if paper == "doman2009" else 3)
    return True


def _literal(x: float) -> str:
    if math.isnan(x):
        return "NAN"
    if math.isinf(x):
        return "INFINITY" if x > 0 else "-INFINITY"
    return ("-" if x < 0 else "") + f"FLAPSYM_REAL({abs(x).hex()})"  # hexadecimal: exact


def constants(key: str) -> dict[str, int]:
    """{name: number of values} of the folded header's constants."""
    header = (GENERATED / "include" / "flapsym" / f"{key}.h").read_text()
    return {m.group(1): int(m.group(2) or 1)
            for m in re.finditer(r"^extern const flapsym_real (\w+)(?:\[(\d+)\])?;$", header, re.M)}


def probe_source(key: str, pts: list[dict]) -> str:
    protos = header_prototypes(GENERATED / "include" / "flapsym" / f"{key}.h")
    n_u = len(pts[0]["u"])
    scalars = sorted({n for p in protos.values() for t, n, _ in p.params if t == "flapsym_real"})
    lines = [f"/* The probe of flapsym/{key}.h, written by tests/folded_probe.py. */", "#include <math.h>",
             "#include <stdio.h>", "#include <string.h>", "", f'#include "flapsym/{key}.h"', "",
             f"#define PROBE_N {len(pts)}",
             f"static const flapsym_real probe_u[PROBE_N][{n_u}] = {{"
             + ", ".join("{" + ", ".join(_literal(v) for v in pt["u"]) + "}" for pt in pts) + "};"]
    lines += [f"static const flapsym_real probe_{s}[PROBE_N] = {{" + ", ".join(_literal(pt[s]) for pt in pts) + "};"
              for s in scalars]
    lines += ["", "static void print_bits(const char *name, int k, int status, const flapsym_real *v, int n)", "{",
              "    int i;", '    printf("%s %d %d", name, k, status);', "    for (i = 0; i < n; ++i) {",
              "#ifdef FLAPSYM_SINGLE_PRECISION", "        unsigned long bits = 0;",
              "        memcpy(&bits, &v[i], sizeof v[i]);", '        printf(" %08lx", bits);', "#else",
              "        unsigned long long bits = 0;", "        memcpy(&bits, &v[i], sizeof v[i]);",
              '        printf(" %016llx", bits);', "#endif", "    }", '    printf("\\n");', "}", "",
              "static void fill(flapsym_real *o, int n)", "{", "    int i;", "    for (i = 0; i < n; ++i) {",
              f"        o[i] = FLAPSYM_REAL({FILL});", "    }", "}", "", "int main(void)", "{", "    int k;",
              "    int status;", "    flapsym_real o[64];", "    for (k = 0; k < PROBE_N; ++k) {"]
    nulls = []
    for name, proto in protos.items():
        short = name.removeprefix(f"flapsym_{key}_")
        args, offset = [], 0
        for t, pname, n in proto.params:
            if t == "flapsym_real":
                args.append(f"probe_{pname}[k]")
            elif pname == "u":
                args.append("probe_u[k]")
            else:
                args.append(f"&o[{offset}]")
                offset += n or 1
        lines += [f"        fill(o, {offset});", f"        status = {name}({', '.join(args)});",
                  f'        print_bits("{short}", k, status, o, {offset});']
        for j, (t, pname, _) in enumerate(proto.params):
            if t != "flapsym_real":
                nulled = [("NULL" if i == j else a).replace("[k]", "[0]") for i, a in enumerate(args)]
                nulls += [f"    fill(o, {offset});", f"    status = {name}({', '.join(nulled)});",
                          f'    print_bits("null:{short}:{pname}", 0, status, o, {offset});']
    lines += ["    }", *nulls]
    for cname, n in constants(key).items():
        lines.append(f'    print_bits("const:{cname}", 0, 0, {"&" if n == 1 and "[" not in cname else ""}{cname}, {n});')
    lines += ['    printf("done %d\\n", PROBE_N);', "    return 0;", "}"]
    return "\n".join(lines) + "\n"


def references(key: str, function: str, pt: dict, single: bool) -> list:
    """The model's outputs of a folded function at a point, with their scales: one Reference, or for
    schenato2003's time-dependent functions near a half-stroke switch, one each side of it."""
    paper, p = VEHICLES[key], parameters(key)
    inputs = {**pt, "p": p}
    if paper == "doman2009":
        return [doman2009_reference.reference(function, inputs, single)]
    return schenato2003_reference.references(function, inputs, single)


def constant_references(key: str) -> dict[str, tuple[list[float], list[float]]]:
    """{constant: (the model's values, their scales)} at the vehicle."""
    paper, p, v = VEHICLES[key], parameters(key), vehicle(key)
    m, g = v.values["mass"], v.values["gravity"]
    out = {}
    if paper == "doman2009":
        trim = doman2009_reference.reference("hover_trim", {"p": p, "m": m, "g": g})
        out[f"flapsym_{key}_hover_trim_omega_0"] = (trim.values[:1], trim.scales[:1])
        out[f"flapsym_{key}_hover_trim_u"] = (trim.values[1:], trim.scales[1:])
        alloc = doman2009_reference.reference("allocation", {"p": p, "omega_0": trim.values[0]})
        out[f"flapsym_{key}_allocation_E"] = (alloc.values[:25], alloc.scales[:25])
        out[f"flapsym_{key}_allocation_E_inv"] = (alloc.values[25:], alloc.scales[25:])
        names = [q.name for q in doman2009_reference.model.PARAMS]
        out[f"flapsym_{key}_params_from_geometry_p"] = ([p[n] for n in names], [max(abs(p[n]), 1e-300) for n in names])
    else:
        imap = schenato2003_reference.reference("input_map", {"p": p})
        out[f"flapsym_{key}_input_map_B"] = (imap.values[:30], imap.scales[:30])
        out[f"flapsym_{key}_input_map_B_pinv"] = (imap.values[30:], imap.scales[30:])
        trim = schenato2003_reference.reference("hover_trim", {"p": p, "m": m, "g": g})
        out[f"flapsym_{key}_hover_trim_T"] = (trim.values[:1], trim.scales[:1])
        out[f"flapsym_{key}_hover_trim_u"] = (trim.values[1:7], trim.scales[1:7])
        out[f"flapsym_{key}_hover_trim_p_hover"] = (trim.values[7:], trim.scales[7:])
        names = [q.name for q in schenato2003_reference.model.PARAMS]
        out[f"flapsym_{key}_params_from_geometry_p"] = ([p[n] for n in names], [max(abs(p[n]), 1e-300) for n in names])
    return out
