"""Each hovering vehicle's generated controller as CasADi functions (generated/casadi/<vehicle>_hover_*):
the arithmetic of the C controller's update (codegen/backends/c/hover_controller.py), for a user's own
tools (an optimiser, a closed-loop simulation in CasADi), with the same constants:

- `<vehicle>_hover_estimate(mean, span, u) -> x_est`: the averaged state at a wingbeat start from the
  mean of the state over the starting wing's wingbeat of length `span`, carried span / 2 on by the
  averaged dynamics at the inputs u;
- `<vehicle>_hover_feedback(x_est, z, u, starting) -> (u_new, limited)`: the inputs of the wings
  `starting` (1 or 0 per wing; the shared inputs when any starts) from the error state of x_est and the
  integral z of the position error, the others kept, all limited to the actuators' ranges (limited 1 if
  that changed any). The integral's Euler step and the samples' means are the caller's.
"""
from __future__ import annotations

from pathlib import Path

import casadi as ca

from flapsym.derivation import hover_control, papers


def _error_state(x, q_hover) -> ca.SX:
    """(dp, dv, dtheta, domega), dtheta = 2 vec(q_hover* q / |q|), the scalar part made positive."""
    q = x[6:10] / ca.norm_2(x[6:10])
    hw, hx, hy, hz = (float(c) for c in q_hover)
    w = hw * q[0] + hx * q[1] + hy * q[2] + hz * q[3]
    v = ca.vertcat(hw * q[1] - q[0] * hx - (hy * q[3] - hz * q[2]), hw * q[2] - q[0] * hy - (hz * q[1] - hx * q[3]),
                   hw * q[3] - q[0] * hz - (hx * q[2] - hy * q[1]))
    return ca.vertcat(x[0:6], ca.if_else(w >= 0, 2, -2) * v, x[10:13])


def feedback(key: str, flight, plant: hover_control.Plant, design: hover_control.Design) -> ca.Function:
    n = len(plant.inputs)
    x, z, u = ca.SX.sym("x_est", 13), ca.SX.sym("z", 3), ca.SX.sym("u", n)
    starting = ca.SX.sym("starting", len(flight.wings))
    gain = ca.DM(hover_control.doubles(design.gain))
    u_hover = ca.DM([float(v) for v in plant.u_hover])
    command = u_hover - ca.mtimes(gain, ca.vertcat(_error_state(x, plant.q_hover), z))
    cmd = [u[k] for k in range(n)]
    for w, inputs in enumerate(flight.wings):
        for k in inputs:
            cmd[k] = ca.if_else(starting[w] != 0, command[k], u[k])
    anyone = ca.mmax(starting) != 0
    for k in flight.shared_inputs:
        cmd[k] = ca.if_else(anyone, command[k], u[k])
    before = list(cmd)
    for lim in flight.limits:  # in order: a bound may follow an input limited before it
        scale = 1.0 if lim.per == "1" else float(plant.u_hover[lim.input]) if lim.per == "hover" else cmd[lim.per]
        if lim.lo is not None:
            cmd[lim.input] = ca.fmax(cmd[lim.input], lim.lo * scale)
        if lim.hi is not None:
            cmd[lim.input] = ca.fmin(cmd[lim.input], lim.hi * scale)
    limited = ca.logic_or(0, sum(ca.if_else(a != b, 1, 0) for a, b in zip(cmd, before)) > 0)
    return ca.Function(f"{key}_hover_feedback", [x, z, u, starting], [ca.vertcat(*cmd), limited],
                       ["x_est", "z", "u", "starting"], ["u_new", "limited"])


def estimate(key: str, paper: str, plant: hover_control.Plant, averaged: ca.Function) -> ca.Function:
    """`averaged`: the paper's generated averaged_flight_dynamics (p, body, u, x), its p and body the
    vehicle's at its hover trim."""
    inputs = papers.exports(paper).function("averaged_flight_dynamics").inputs
    p = ca.DM([float(plant.values[q.symbol]) for q in inputs[0].quantities])
    body = ca.DM([float(plant.values[q.symbol]) for q in inputs[1].quantities])
    mean, span, u = ca.SX.sym("mean", 13), ca.SX.sym("span"), ca.SX.sym("u", len(plant.inputs))
    x_est = mean + span / 2 * averaged(p, body, u, mean)
    return ca.Function(f"{key}_hover_estimate", [mean, span, u], [x_est], ["mean", "span", "u"], ["x_est"])


def emit(target: Path, vehicles: dict, averaged: dict[str, ca.Function]) -> list[str]:
    """Both functions of every hovering vehicle whose paper's averaged dynamics is in `averaged`, saved
    in target; their names."""
    names = []
    for d in hover_control.designs(vehicles):
        if d.paper not in averaged:
            continue
        for fn in (estimate(d.key, d.paper, d.plant, averaged[d.paper]), feedback(d.key, d.flight, d.plant, d.design)):
            fn.save(str(target / f"{fn.name()}.casadi"))
            names.append(fn.name())
    return names
