"""The quadrant table at the paper's own operating points (140, 150, 165 Hz; d = 0.4, 0.5, 0.6) under
the candidate sign conventions: the entry operating_quadrants."""
from __future__ import annotations

import numpy as np

from .. import operating_points, printed, pwm_map
from ...catalogue import Catalogue, Entry, Table
from .common import check


def _sign_text(pair) -> str:
    return "(" + ", ".join("0" if v == 0 else f"{v:+d}" for v in pair) + ")"


def _ratio_text(v: float) -> str:
    # zeros of the half-wave symmetry come out at round-off level, which differs between machines
    return "0" if abs(v) <= operating_points.ZERO else f"{v:.4g}"


def _quadrant_text(key, reference: str = "150") -> str:
    return f"omega_0 {key[0]} 2 pi {reference}, d {key[1]} 0.5"


def add(cat: Catalogue, n: dict) -> None:
    """The quadrant table at the paper's own operating points (3x3 grid), under candidate conventions."""
    op, table = operating_points, printed.QUADRANTS
    g, switch = n["operating_grid"], n["reversal_at_switch"]
    readings = [op.read(c, g, table) for c in op.conventions(switch)]
    stated = readings[0]  # as stated, quadrants measured from 150 Hz (the catalogue's conventions)
    unreproduced = [k for k in table if not any(r.reproduces(k, table) for r in readings)]
    holds = len(stated.reproduced(table)) == len(table)

    grid_rows = []
    for (f, d), w in g.items():
        key = op.quadrant(f, d, pwm_map.NOMINAL_HZ)
        fx, ty = op.normalised(w)
        where = ("on the line d = 0.5" if d == pwm_map.NOMINAL_DUTY else "on the line 150 Hz") if key is None \
            else _quadrant_text(key)
        grid_rows.append([f"{f:.0f}", f"{d:g}", where, f"{w[0] * 1e3:.4g}", _ratio_text(fx), _ratio_text(ty),
                          _sign_text(op.signs(w)), "no entry" if key is None else _sign_text(table[key])])

    def cell(reading, key):
        pts = reading.points[key]
        if not pts:
            return "no point"
        return ("yes: " if reading.reproduces(key, table) else "no: ") + ", ".join(
            f"{f:.0f} Hz, {d:g} {_sign_text(sg)}" for (f, d), sg in pts)

    conv_rows = [[r.convention.sign_name, r.convention.reference_name] + [cell(r, k) for k in table]
                 + [f"{len(r.reproduced(table))} of {len(table)}"] for r in readings]
    square = [[f"{f:.0f} Hz"] + [_sign_text(op.signs(g[(f, d)])) + "; printed " + (
        "no entry" if op.quadrant(f, d, pwm_map.NOMINAL_HZ) is None
        else _sign_text(table[op.quadrant(f, d, pwm_map.NOMINAL_HZ)])) for d in op.DUTIES] for f in op.FREQUENCIES_HZ]
    full: dict = {}  # sign convention -> the frequencies from which it reproduces the whole table
    for r in readings:
        if len(r.reproduced(table)) == len(table):
            full.setdefault(r.convention.sign_name, []).append(r.convention.reference_name)
    best = max(len(r.reproduced(table)) for r in readings)
    both_and_mirror = {op.SIGN_CONVENTIONS[3][0], op.SIGN_CONVENTIONS[4][0]}

    # the counterexample: an entry no convention reproduces, else one the stated conventions do not
    bad = unreproduced or [k for k in table if not stated.reproduces(k, table)]
    ce = None
    if bad:
        (f, d), sg = stated.points[bad[0]][0]
        fx, ty = op.normalised(g[(f, d)])
        ce = {"at": {"frequency_hz": f, "duty": d},
              "printed": f"(sign f_x, sign tau_y) = {_sign_text(table[bad[0]])} for {_quadrant_text(bad[0])}",
              "derived": f"{_sign_text(sg)}: f_x/f_z = {_ratio_text(fx)}, tau_y/(L f_z) = {_ratio_text(ty)}"}

    sym = [abs(v) for f in op.FREQUENCIES_HZ for v in op.normalised(g[(f, pwm_map.NOMINAL_DUTY)])]
    mirror = max(float(np.max(np.abs(g[(f, round(1 - d, 12))] * np.array([1, -1, -1]) - g[(f, d)]) / g[(f, d)][0]))
                 for f, d in g)
    clear = min(abs(v) for (f, d), w in g.items() if d != pwm_map.NOMINAL_DUTY for v in op.normalised(w))
    s140, s145 = n["slopes_140"], n["slopes"][145.0]
    second = n["tau_y_second_change"]
    row = {f: [op.signs(g[(f, d)]) for d in op.DUTIES] for f in op.FREQUENCIES_HZ}
    like_165 = row[150.0] == row[165.0]
    differ_140 = [name for i, name in enumerate(("f_x", "tau_y"))
                  if any(a[i] != b[i] for a, b in zip(row[140.0], row[150.0]))]
    probes = sorted({pwm_map.NOMINAL_HZ + sg * r[0] for r in n["quadrants"] for sg in (-1, 1)})

    def below(freqs):
        return [f"{f:g} Hz" for f in freqs if f < switch]

    e = Entry(
        id="operating_quadrants",
        title="Signs of f_x and tau_y at the paper's operating points (140, 150, 165 Hz; d = 0.4, 0.5, 0.6)",
        verdict="agrees" if holds else "erratum",
        printed=str({_quadrant_text(k): v for k, v in table.items()}),
        derived="; ".join(f"{f:.0f} Hz, d = {d:g}: {_sign_text(op.signs(w))}" for (f, d), w in g.items()),
        counterexample=None if holds else ce,
        checks=[
            check("f_x and tau_y vanish at d = 0.5 at 140, 150 and 165 Hz (half-wave symmetry), within 1e-12 of f_z "
                  "and L f_z", max(sym) <= op.ZERO, "", max(sym)),
            check("d -> 1 - d reverses f_x and tau_y and keeps f_z at every operating point (half-wave symmetry: "
                  "the d -> 1 - d convention is the one reversing both outputs), within 1e-10 of f_z",
                  mirror <= 1e-10, "", mirror),
            check("off the line d = 0.5, |f_x|/f_z and |tau_y|/(L f_z) are at least 1e-3: every derived sign is "
                  "decided far above round-off", clear >= 1e-3, f"smallest {clear:.3g}"),
            check("d(tau_y)/dd at d = 0.5 changes sign again between 140 and 145 Hz, so at 140 Hz tau_y has the "
                  f"sign it has above the {switch:.2f} Hz change",
                  s140[2] * s145[2] < 0 < s140[2] * n["slopes"][150.0][2], f"at {second:.2f} Hz")],
        note=("The mean wrench on the exact steady state at each of the paper's operating points (the text after "
              "Fig 6 names them), f_z in mN. The lines d = 0.5 and 150 Hz are the printed table's boundaries: it has "
              "no entry there. On d = 0.5 the derivation gives f_x = tau_y = 0 (half-wave symmetry) at every "
              f"frequency; at 150 Hz the signs {'equal' if like_165 else 'differ from'} those at 165 Hz, and those "
              f"at 140 Hz differ from them in {' and '.join(differ_140) or 'nothing'} (tau_y's duty slope changes "
              f"sign at {switch:.2f} Hz and again at {second:.2f} Hz). Each candidate convention is derived "
              "by transforming the model's outputs (the sense of x_b, of the pitch torque) or its input (d -> 1 - d), "
              f"with the quadrants measured from 150 Hz or from {switch:.2f} Hz (where the symmetric drive switches "
              "at the stroke reversals and the duty slopes change sign, see quadrant_table); the last table "
              "gives the entries each reproduces. "
              + (f"All {len(table)} are reproduced by " + "; by ".join(
                  f"'{k}' (quadrants measured from {' or '.join(v)})" for k, v in full.items())
                 + (" (one reading: by the half-wave symmetry d -> 1 - d reverses both outputs, see the checks)."
                    if both_and_mirror <= full.keys() and mirror <= 1e-10 else ".")
                 if full else f"No convention reproduces the whole table (at most {best} entries).")
              + " Printed entries no convention reproduces (errata whatever the convention): "
              + (", ".join(_quadrant_text(k) for k in unreproduced) if unreproduced else "none")
              + f". The verdict is that of the catalogue's stated conventions ({len(stated.reproduced(table))} of "
              f"{len(table)} reproduced); as in eq5 and eq15, a convention that reconciles the printed form is named, "
              "not adopted: the derivation's signs stand and the report shows both. Of the frequencies "
              f"quadrant_table probes ({', '.join(f'{f:g}' for f in probes)} Hz) {' and '.join(below(probes)) or 'none'} "
              f"lie below the sign change; of the operating points, {' and '.join(below(op.FREQUENCIES_HZ)) or 'none'}."),
        tables=[Table("Derived (sign f_x, sign tau_y) on the 3x3 grid, and the printed entry of the point's quadrant "
                      "(omega_0 against 2 pi 150, d against 0.5)",
                      ["frequency"] + [f"d = {d:g}" for d in op.DUTIES], square),
                Table("Mean wrench at the operating points: derived signs (0 below 1e-12) and the printed entry of "
                      "the point's quadrant",
                      ["frequency (Hz)", "duty d", "quadrant", "f_z (mN)", "f_x/f_z", "tau_y/(L f_z)",
                       "derived (sign f_x, sign tau_y)", "printed"], grid_rows),
                Table("The printed entries under each candidate convention: the operating points in the entry's "
                      "quadrant (ref the frequency the convention measures quadrants from) and the signs the "
                      "convention gives there",
                      ["convention", "ref"] + [f"omega_0 {k[0]} ref, d {k[1]} 0.5: printed {_sign_text(v)}"
                                               for k, v in table.items()]
                      + ["entries reproduced"], conv_rows)])
    cat.add(e)
