"""The doman2009 model evaluated with mpmath, and each output's natural scale, for the C tests.

`reference(name, inputs)` gives (values, scales, kappa) for a C function's inputs (the dicts and lists
that tests/c_library.Library.call takes): the model's value of every output at exactly those binary
inputs (40 digits), the size each output is measured against, and the condition factor of
time-dependent outputs. The scales are defined in tests/codegen/backends/c/test_c_backend.py's docstring.
`meaningful(ref, tol)` says whether a comparison at tol could have seen an error as large as what it
compares (the property tests count those examples).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import mpmath
import numpy as np
import sympy as sp

from flapsym.derivation.doman2009 import model
from flapsym.derivation.doman2009 import symbols as s

DIGITS = 40
GEOMETRY_ORDER = ("R", "b", "c", "alpha", "rho", "w", "dx_R", "dz_R", "dx_L", "dz_L", "A", "eta")


def _lambdify(args, exprs):
    return sp.lambdify(args, exprs, modules="mpmath")


@lru_cache(maxsize=None)
def _functions():
    lumped = model.lumped_from_geometry()
    t_L, t_R = sp.symbols("t_L t_R", real=True)

    def retime(pw):  # each Piecewise belongs to one wing: it takes that wing's own reduced time
        return pw.xreplace({s.t: t_L if s.omega_L in pw.free_symbols else t_R})

    wrench = model.instantaneous_wrench().applyfunc(
        lambda e: e.replace(lambda x: isinstance(x, sp.Piecewise), retime))
    E, E_inv = model.allocation_matrices()
    P, U = model.PARAMS, model.INPUTS
    return {
        "params_from_geometry": _lambdify([s.TABLE[n].symbol for n in GEOMETRY_ORDER],
                                          [lumped.get(q, q) for q in P]),
        "stroke": _lambdify((s.omega, s.delta, s.t, s.A, s.eta), list(model.stroke())),
        "instantaneous_wrench": _lambdify((t_L, t_R, *U, *P), list(wrench)),
        "average_wrench": _lambdify((*U, *P), list(model.average_wrench())),
        "average_wrench_jacobian": _lambdify((*U, *P), list(model.average_wrench_jacobian())),
        "hover_trim": _lambdify((s.m, s.g, *P), [model.hover_frequency()] * 3 + [0, 0]),
        "allocation": _lambdify((s.omega_0, *P), list(E) + list(E_inv)),
    }


def mp(x: float):
    return mpmath.mpf(float(x))


def as_real(x: float, single: bool) -> float:
    return float(np.float32(x)) if single else float(x)


def reduced_time(t: float, omega: float):
    """t mod 2 pi / omega in [0, period), exactly for the binary t and omega."""
    period = 2 * mpmath.pi / mp(omega)
    r = mpmath.fmod(mp(t), period)
    return r + period if r < 0 else r


def rates(omega: float, delta: float) -> tuple[float, float]:
    """Half-stroke oscillator frequencies (omega - delta, omega (omega - delta) / (omega - 2 delta))."""
    return omega - delta, omega * (omega - delta) / (omega - 2 * delta)


def rounding_window(t: float, period: float, single: bool) -> float:
    """How far the C function's reduced time (and its switch time) may lie from the exact ones: t mod
    period is rounded to a few eps (|t| + period) (the rounded period times the wingbeats counted, and
    the subtraction); 8 of them, as schenato2003_reference.candidate_times."""
    return 8 * (2.0**-23 if single else 2.0**-52) * (abs(t) + period)


def active_rate(t: float, omega: float, delta: float, single: bool) -> float:
    """The oscillator frequency of the half-stroke t falls in: Omega_U before t1 = pi / (omega - delta),
    Omega_D after. Within the rounding of C's reduced time of a switch (t1, or the wingbeat's start and
    end) C may compute either side, so there the larger of the two. At the edge delta -> omega / 2 the
    two differ by omega / (omega - 2 delta), up to 1e9 in the tests: the other half-stroke's rate would
    scale the tolerance of what C computes here by that much (its square for the forces)."""
    up, down = rates(omega, delta)
    with mpmath.workdps(DIGITS):
        tau, period = reduced_time(t, omega), 2 * mpmath.pi / mp(omega)
        t1 = mpmath.pi / (mp(omega) - mp(delta))
        window = mp(rounding_window(t, float(period), single))
        if abs(tau - t1) <= window or tau <= window or tau >= period - window:
            return max(up, down)
        return up if tau < t1 else down


def lever(p: dict) -> float:
    return abs(p["x_cp"]) + p["y_cp"] + p["w"] / 2 + max(abs(p["dx_L"]), abs(p["dx_R"])) + \
        max(abs(p["dz_L"]), abs(p["dz_R"]))


def average_scale(p: dict, u) -> list[float]:
    """Per wing: the cycle average of (k_L + k_D) phidot^2."""
    out = []
    for om, de in ((u[0], u[1]), (u[2], u[3])):
        up, down = rates(om, de)
        out.append((p["k_L"] + p["k_D"]) * p["A"] ** 2 * om * (up + down) / 4)
    return out


def _pvec(p: dict) -> list:
    return [mp(p[q.name]) for q in model.PARAMS]


@dataclass
class Reference:
    values: list[float]  # the model's outputs, in the C output order (allocation: E then E^-1)
    scales: list[float]  # the natural scale of each
    kappa: float = 1.0  # condition factor of time-dependent outputs (multiplies the tolerance)
    conditioning: float = 1.0  # allocation: largest dimensionless entry of E^-1
    # the quantity each output belongs to (stroke: angle, rate; wrench: forces, moments), for meaningful()
    quantities: list[int] | None = None


def meaningful(ref: Reference, tol: float) -> bool:
    """Whether every quantity's tolerance tol * scale * kappa is below the quantity's size at this point
    (its largest |value| over its outputs): whether an error as large as the quantity itself would fail.
    Outputs without quantities are each their own."""
    groups = ref.quantities or list(range(len(ref.values)))
    for g in set(groups):
        members = [i for i, q in enumerate(groups) if q == g]
        if tol * ref.kappa * max(ref.scales[i] for i in members) >= max(abs(ref.values[i]) for i in members):
            return False
    return True


def reference(name: str, inputs: dict, single: bool = False) -> Reference:
    """The model's outputs of the C function `name` at `inputs`, with their natural scales (single: the
    C function computed in float, whose reduced time rounds more near a half-stroke switch)."""
    f = _functions()[name]
    kappa, conditioning, quantities = 1.0, 1.0, None
    with mpmath.workdps(DIGITS):
        if name == "params_from_geometry":
            g = inputs["geometry"]
            ref = f(*[mp(g[k]) for k in GEOMETRY_ORDER])
            scale = [max(abs(float(r)), 1e-300) for r in ref]
        elif name == "stroke":
            p, om, de, t = inputs["p"], inputs["omega"], inputs["delta"], inputs["t"]
            ref = f(mp(om), mp(de), reduced_time(t, om), mp(p["A"]), mp(p["eta"]))
            rate = active_rate(t, om, de, single)
            scale = [p["A"] + abs(p["eta"]), p["A"] * rate]
            # t mod 2 pi / omega carries a rounding of eps (|t| + 2 pi / omega), which the half-stroke t
            # falls in turns into a phase error of its own rate times that (the other one is not computed)
            kappa = max(1.0, rate * (abs(t) + 2 * math.pi / om))
            quantities = [0, 1]
        elif name == "instantaneous_wrench":
            p, u, t = inputs["p"], inputs["u"], inputs["t"]
            ref = f(reduced_time(t, u[0]), reduced_time(t, u[2]), *[mp(x) for x in u], *_pvec(p))
            # each wing at the rate of the half-stroke t falls in for it: its peak force there, and the
            # conditioning of its own phase (its rate times the rounding of t mod its own period)
            wings = [(active_rate(t, om, de, single), om) for om, de in ((u[0], u[1]), (u[2], u[3]))]
            forces = [(p["k_L"] + p["k_D"]) * p["A"] ** 2 * rate * rate for rate, _ in wings]
            conditions = [max(1.0, rate * (abs(t) + 2 * math.pi / om)) for rate, om in wings]
            force = sum(forces)
            scale = [force] * 3 + [force * lever(p)] * 3
            # the wrench is the two wings' sum, so its error is at most the sum of theirs: tol times
            # sum_W F_W kappa_W, written as the scale sum_W F_W times its force-weighted mean kappa
            kappa = sum(F * k for F, k in zip(forces, conditions)) / force
            quantities = [0, 0, 0, 1, 1, 1]
        elif name == "average_wrench":
            p, u = inputs["p"], inputs["u"]
            ref = f(*[mp(x) for x in u], *_pvec(p))
            force = sum(average_scale(p, u))
            scale = [force] * 3 + [force * lever(p)] * 3
        elif name == "average_wrench_jacobian":
            p, u = inputs["p"], inputs["u"]
            ref = f(*[mp(x) for x in u], *_pvec(p))
            per_wing = average_scale(p, u)
            dist = [u[0] - 2 * abs(u[1]), u[2] - 2 * abs(u[3])]
            scale = [per_wing[j // 2] / dist[j // 2] * (1 if i < 3 else lever(p)) for i in range(6) for j in range(4)]
        elif name == "hover_trim":
            p = inputs["p"]
            w0, _, _, zero, _ = f(mp(inputs["m"]), mp(inputs["g"]), *_pvec(p))
            ref = [w0, w0, zero, w0, zero]  # omega_0, then u = {omega_0, 0, omega_0, 0}
            scale = [float(w0)] * 5
        elif name == "allocation":
            p, omega_0 = inputs["p"], inputs["omega_0"]
            ref = f(mp(omega_0), *_pvec(p))
            ell = lever(p)
            S = (p["k_L"] + p["k_D"]) * p["A"] ** 2 * omega_0**2
            rows = [S, S, S * ell, S * ell, S * ell]
            cols = [omega_0] * 4 + [ell]
            inv = [float(x) for x in ref[25:]]
            c = max(1.0, max(abs(inv[j * 5 + i]) * rows[i] / cols[j] for i in range(5) for j in range(5)))
            scale = [rows[i] / cols[j] for i in range(5) for j in range(5)] + \
                [c * cols[j] / rows[i] for j in range(5) for i in range(5)]
            conditioning = c
        else:
            raise KeyError(name)
    return Reference([float(r) for r in ref], scale, kappa, conditioning, quantities)


def relative_errors(got, ref, scale) -> np.ndarray:
    return np.abs(np.asarray(got, float) - np.asarray(ref, float)) / np.asarray(scale, float)
