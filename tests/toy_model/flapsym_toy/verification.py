"""The toy's catalogue: its cycle average checked against quadrature of the instantaneous wrench."""
from __future__ import annotations

import math
import random

import sympy as sp
from scipy.integrate import quad

from flapsym.derivation.catalogue import Catalogue, Entry, Quadrature, max_relative_error

from . import exports as e


def build_catalogue() -> Catalogue:
    cat = Catalogue(e.MODEL.name)
    average = e.average_wrench()
    entry = cat.add(Entry(id="average_wrench", title="Cycle-averaged wrench", verdict="definition",
                          derived=average, note="flapsym's README walks through this model"))
    instantaneous = sp.lambdify((e.t, e.k, e.R, e.A, e.omega), list(e.instantaneous_wrench()), "math")
    closed = sp.lambdify((e.k, e.R, e.A, e.omega), list(average), "math")
    rng = random.Random("toy")
    pairs = []
    for _ in range(4):
        p = (rng.uniform(1e-5, 1e-4), rng.uniform(5e-3, 2e-2), rng.uniform(0.3, 1.5), rng.uniform(200.0, 1200.0))
        period = 2 * math.pi / p[3]
        scale = max(abs(v) for v in closed(*p))
        for row in range(6):
            value = quad(lambda s: instantaneous(s, *p)[row], 0.0, period, limit=200,
                         epsabs=1e-14 * scale * period, epsrel=1e-13)[0]  # a zero mean: absolute
            pairs.append((closed(*p)[row], value / period, scale))
    entry.quadrature = Quadrature(4, max_relative_error(pairs))
    return cat
