"""Control derivatives at hover (Eqs 30-33), hover trim, and the 5x5 allocation with a bob-weight.

Part II of the paper (not available) adds a bob-weight that moves the centre of gravity for pitch
control. flapsym models it as a shift zeta of the centre of gravity along z_B: moments are then taken
about a point zeta lower, so both root hinges' z offsets become dz_R - zeta and dz_L - zeta. The lift,
along x_B, then acts with an arm in z and gives a pitching moment -zeta * (total lift) to first order.
"""
from __future__ import annotations

from functools import lru_cache
from itertools import combinations

import sympy as sp

from . import cycle_average
from .symbols import INPUTS, WRENCH_NAMES, dz_L, dz_R, delta_L, delta_R, g, m, omega_0, omega_L, omega_R, zeta

HOVER = {omega_L: omega_0, omega_R: omega_0, delta_L: 0, delta_R: 0}
ALLOCATED_OUTPUTS = ("X", "Z", "L", "M", "N")
ALLOCATION_INPUTS = (omega_L, delta_L, omega_R, delta_R, zeta)


@lru_cache(maxsize=None)
def hover_frequency() -> sp.Expr:
    """omega_0 at which the total cycle-averaged lift X (both wings, delta = 0, equal frequencies)
    equals the weight m g, solved in closed form (the positive root)."""
    x_total = cycle_average.average_wrench()[0].subs(HOVER)
    roots = [r for r in sp.solve(sp.Eq(x_total, m * g), omega_0) if r.is_positive is not False]
    positive = [r for r in roots if sp.ask(sp.Q.positive(r)) is not False]
    if len(positive) != 1:
        raise RuntimeError(f"hover frequency: expected one positive root, got {roots}")
    return sp.simplify(positive[0])


@lru_cache(maxsize=None)
def hover_derivatives() -> sp.Matrix:
    """Eqs 30-33: the 6x4 Jacobian of the averaged wrench at hover, as a function of omega_0."""
    jac = cycle_average.average_wrench_jacobian()
    return jac.subs(HOVER).applyfunc(sp.factor)


@lru_cache(maxsize=None)
def wrench_with_bob_weight() -> sp.Matrix:
    """The averaged wrench about the centre of gravity displaced by zeta along z_B."""
    return cycle_average.average_wrench().subs({dz_R: dz_R - zeta, dz_L: dz_L - zeta}, simultaneous=True)


@lru_cache(maxsize=None)
def effectiveness() -> sp.Matrix:
    """5x5 control effectiveness at hover: d(X, Z, roll, pitch, yaw) / d(omega_L, delta_L, omega_R,
    delta_R, zeta) at omega = omega_0, delta = 0, zeta = 0."""
    rows = [WRENCH_NAMES.index(n) for n in ALLOCATED_OUTPUTS]
    wrench = wrench_with_bob_weight()
    full = sp.Matrix([wrench[i] for i in rows]).jacobian(sp.Matrix(ALLOCATION_INPUTS))
    return full.subs(HOVER).subs(zeta, 0).applyfunc(sp.factor)


@lru_cache(maxsize=None)
def effectiveness_inverse() -> sp.Matrix:
    return effectiveness().inv(method="ADJ").applyfunc(sp.factor)


def effectiveness_determinant() -> sp.Expr:
    return sp.factor(effectiveness().det())


def wing_settable_outputs() -> list[tuple[str, ...]]:
    """The sets of four averaged outputs that the four wing inputs alone can set independently (a
    non-singular 4x4 block of the hover Jacobian), out of all six components."""
    jac = hover_derivatives()
    settable = []
    for rows in combinations(range(6), 4):
        minor = sp.factor(jac.extract(list(rows), list(range(4))).det())
        if minor != 0:
            settable.append(tuple(WRENCH_NAMES[i] for i in rows))
    return settable


def inputs_of() -> tuple:
    return INPUTS
