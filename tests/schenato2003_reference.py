"""The schenato2003 model evaluated with mpmath, and each output's natural scale, for the C tests.

`reference(name, inputs)` gives a doman2009_reference.Reference (values, scales, kappa) for a C function's
inputs (as tests/c_library.Library.call takes them): the model's value of every output at exactly those
binary inputs (40 digits), the size each output is measured against, and the condition factor of the
time-dependent outputs. The scales are defined in tests/codegen/backends/c/test_c_schenato2003.py's docstring.
"""
from __future__ import annotations

from functools import lru_cache

import mpmath
import sympy as sp

from flapsym.derivation.schenato2003 import model
from flapsym.derivation.schenato2003 import symbols as s
from doman2009_reference import DIGITS, Reference, mp

PARAM_NAMES = tuple(q.name for q in model.PARAMS)
GEOMETRY_NAMES = ("rho_a", "C", "A_w", "L", "A_0", "T", "K_DC", "omega_n", "Q")


@lru_cache(maxsize=None)
def _functions():
    P, U = model.PARAMS, model.INPUTS
    B, B_pinv = model.input_map(), model.input_map_pinv()
    t_l, t_r = sp.symbols("t_l t_r", real=True)

    def retime(pw):  # each Piecewise belongs to one wing: it takes that wing's own (candidate) time
        return pw.xreplace({s.t: t_l if s.rho_l in pw.free_symbols else t_r})

    wrench = model.instantaneous_wrench().applyfunc(lambda e: e.replace(lambda x: isinstance(x, sp.Piecewise), retime))

    def f(args, exprs):
        return sp.lambdify(args, exprs, modules="mpmath")

    geometry = [s.TABLE[n].symbol for n in GEOMETRY_NAMES]
    # p from the paper's own statement F = rho_a C A_w L^2 / 4 (Eq 2's constant), the rest copied
    lumped = {s.F: s.rho_a * s.C * s.A_w * s.L**2 / 4}
    return {
        "params_from_geometry": f(geometry, [lumped.get(q, q) for q in P]),
        "stroke": f((s.rho, s.kappa, s.gamma, s.t, *P), list(model.stroke())),
        "instantaneous_wrench": f((t_l, t_r, *U, *P), list(wrench)),
        "average_wrench": f((*U, *P), list(model.average_wrench())),
        "average_wrench_jacobian": f((*U, *P), list(model.average_wrench_jacobian())),
        "input_map": f((s.A_0,), list(B) + list(B_pinv)),
        "hover_trim": f((s.m, s.g, *P), [model.hover_period()] + [s.HOVER[q] for q in U]
                        + list(sp.Matrix(P).subs(s.T, model.hover_period()))),
    }


def reduced_time(t: float, T: float):
    """t mod T in [0, T), exactly for the binary t and T."""
    r = mpmath.fmod(mp(t), mp(T))
    return r + mp(T) if r < 0 else r


def half_stroke_rates(p: dict, rho: float, kappa: float) -> tuple[float, float]:
    """|phidot| on the downstroke and on the upstroke: 2 A_0 (1 + kappa) / (T rho), / (T (1 - rho))."""
    a = 2 * p["A_0"] * (1 + kappa) / p["T"]
    return a / rho, a / (1 - rho)


def active_rate(p: dict, rho: float, kappa: float, tau) -> float:
    """|phidot| of the half-stroke the reduced time tau falls in (the downstroke on tau <= rho T): what
    C computes there. At the edges rho -> 0 and 1 the two rates differ by up to 1e9 in the tests; near
    a switch, where C may take either side, references() gives a candidate time on each."""
    down, up = half_stroke_rates(p, rho, kappa)
    return down if tau <= mp(p["T"]) * mp(rho) else up


def _pvec(p: dict) -> list:
    return [mp(p[n]) for n in PARAM_NAMES]


def wing_force(p: dict, u, wing: int) -> float:
    """F times the mean of phidot^2 over the wingbeat of one wing: 4 F A_0^2 (1 + kappa)^2 / (T^2 rho (1 - rho))."""
    rho, kappa = u[3 * wing], u[3 * wing + 1]
    return 4 * p["F"] * p["A_0"] ** 2 * (1 + kappa) ** 2 / (p["T"] ** 2 * rho * (1 - rho))


def candidate_times(t: float, T: float, rho: float, single: bool) -> list:
    """The reduced time, and when it lies within the rounding of t mod T and rho T of a half-stroke
    switch (to the upstroke at rho T, to the next downstroke at T = 0), a time just either side of that
    switch: the rate jumps there, and C may take either half-stroke."""
    tau = reduced_time(t, T)
    window = mp(8 * (2.0**-23 if single else 2.0**-52) * (abs(t) + T))
    out = [tau]
    switch = mp(T) * mp(rho)
    if abs(tau - switch) <= window:
        out += [switch - window, switch + window]
    if tau <= window or tau >= mp(T) - window:  # the wingbeat's end is the next one's start
        # 0 itself as well: C's wrap gives exactly 0 there (c_library's flapsym_wrap), the downstroke's
        # start, and the downstroke (rho T = 2^-20 T in the float tests) can be shorter than the window
        out += [mp(0), window, mp(T) - window]
    return out


def references(name: str, inputs: dict, single: bool) -> list[Reference]:
    """reference(), and for the time-dependent functions near a half-stroke switch, the model just
    either side of the switch as well: a C result is right if it matches one of them."""
    if name not in ("stroke", "instantaneous_wrench"):
        return [reference(name, inputs)]
    p = inputs["p"]
    if name == "stroke":
        taus = [(tau,) for tau in candidate_times(inputs["t"], p["T"], inputs["rho"], single)]
    else:
        u = inputs["u"]
        taus = [(a, b) for a in candidate_times(inputs["t"], p["T"], u[0], single)
                for b in candidate_times(inputs["t"], p["T"], u[3], single)]
    return [reference(name, inputs, at) for at in taus]


def reference(name: str, inputs: dict, at: tuple | None = None) -> Reference:
    """The model's outputs of the C function `name` at `inputs` (at the reduced times `at` instead of t
    mod T when given: (tau,) for the stroke, (tau_l, tau_r) for the wrench), with their natural scales."""
    f = _functions()[name]
    kappa_, quantities = 1.0, None
    with mpmath.workdps(DIGITS):
        if name == "stroke":
            p, rho, kappa, t = inputs["p"], inputs["rho"], inputs["kappa"], inputs["t"]
            tau = at[0] if at else reduced_time(t, p["T"])
            ref = f(mp(rho), mp(kappa), mp(inputs["gamma"]), tau, *_pvec(p))
            rate = active_rate(p, rho, kappa, tau)
            scale = [p["A_0"] * (abs(inputs["gamma"]) + 1 + kappa), rate]
            # tau = t mod T is rounded to eps (|t| + T); the angle moves by the rate of the half-stroke
            # tau falls in times that (the other half-stroke's rate is not computed there)
            kappa_ = max(1.0, rate * (abs(t) + p["T"]) / (p["A_0"] * (abs(inputs["gamma"]) + 1 + kappa)))
            quantities = [0, 1]
        elif name == "instantaneous_wrench":
            p, u, t = inputs["p"], inputs["u"], inputs["t"]
            taus = at or (reduced_time(t, p["T"]),) * 2
            ref = f(*taus, *[mp(x) for x in u], *_pvec(p))
            # each wing at the rate of the half-stroke its time falls in: its force F phidot^2 there, and
            # its angle's condition w.r.t. t, that rate times the rounding eps (|t| + T) of t mod T
            rates = [active_rate(p, u[3 * w], u[3 * w + 1], taus[w]) for w in (0, 1)]
            forces = [p["F"] * r * r for r in rates]
            conditions = [max(1.0, r * (abs(t) + p["T"])) for r in rates]
            force = sum(forces)
            scale = [force] * 3 + [force * p["L"]] * 3
            # the wrench sums the wings, so its error is at most the sum of theirs: tol times
            # sum_W F_W kappa_W, written as the scale sum_W F_W times its force-weighted mean kappa
            kappa_ = sum(F * k for F, k in zip(forces, conditions)) / force
            quantities = [0, 0, 0, 1, 1, 1]
        elif name == "average_wrench":
            p, u = inputs["p"], inputs["u"]
            ref = f(*[mp(x) for x in u], *_pvec(p))
            force = wing_force(p, u, 0) + wing_force(p, u, 1)
            scale = [force] * 3 + [force * p["L"]] * 3
        elif name == "average_wrench_jacobian":
            p, u = inputs["p"], inputs["u"]
            ref = f(*[mp(x) for x in u], *_pvec(p))
            scale = []
            for i in range(6):
                for j in range(6):
                    w = j // 3
                    rho, kappa, gamma = u[3 * w:3 * w + 3]
                    # how far the input moves before the wing's average changes by its own size:
                    # rho: its distance to 0 or 1; kappa: 1 + kappa; gamma: 1 / A_0 (the phase A_0 gamma)
                    reach = [min(rho, 1 - rho), 1 + kappa, 1 / p["A_0"]][j % 3]
                    scale.append(wing_force(p, u, w) * (1 if i < 3 else p["L"]) *
                                 max(1.0, p["A_0"] * (1 + kappa + abs(gamma))) / reach)
        elif name == "params_from_geometry":
            g = inputs["geometry"]
            ref = f(*[mp(g[n]) for n in GEOMETRY_NAMES])
            scale = [abs(float(r)) for r in ref]  # products and copies: each field against its own size
        elif name == "input_map":
            p = inputs["p"]
            ref = f(mp(p["A_0"]))
            # dimensionless matrices whose entries are at most a few (A_0 <= pi/2): each entry against
            # the larger of 1 and its own magnitude
            scale = [max(1.0, abs(float(r))) for r in ref]
        elif name == "hover_trim":
            p = inputs["p"]
            ref = f(mp(inputs["m"]), mp(inputs["g"]), *_pvec(p))
            # T; u (numbers of order one); p at the hover period, each field against its own size
            scale = [float(ref[0])] + [1.0] * 6 + [max(abs(float(r)), 1e-300) for r in ref[7:]]
        else:
            raise KeyError(name)
    return Reference([float(r) for r in ref], scale, kappa_, quantities=quantities)
