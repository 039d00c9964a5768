"""Control derivatives at hover (Eqs 30-33), hover trim, and the 5x5 allocation with a bob-weight.

Part II of the paper (not available) adds a bob-weight that moves the centre of gravity for pitch
control. flapsym models it as a shift zeta of the centre of gravity along z_B: moments are then taken
about a point zeta lower, so both root hinges' z offsets become dz_R - zeta and dz_L - zeta. The lift,
along x_B, then acts with an arm in z and gives a pitching moment -zeta * (total lift) to first order.
"""
from __future__ import annotations

from functools import lru_cache
import math
from itertools import combinations

import sympy as sp

from . import cycle_average
from .symbols import WRENCH_NAMES, dz_L, dz_R, delta_L, delta_R, g, m, omega_0, omega_L, omega_R, zeta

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
    return sp.ImmutableMatrix(jac.subs(HOVER).applyfunc(sp.factor))


@lru_cache(maxsize=None)
def wrench_with_bob_weight() -> sp.Matrix:
    """The averaged wrench about the centre of gravity displaced by zeta along z_B."""
    return sp.ImmutableMatrix(cycle_average.average_wrench().subs({dz_R: dz_R - zeta, dz_L: dz_L - zeta}, simultaneous=True))


@lru_cache(maxsize=None)
def effectiveness() -> sp.Matrix:
    """5x5 control effectiveness at hover: d(X, Z, roll, pitch, yaw) / d(omega_L, delta_L, omega_R,
    delta_R, zeta) at omega = omega_0, delta = 0, zeta = 0. The zeta column is d/d(zeta) of the wrench
    about the displaced centre of gravity (both hinge offsets dz lowered by zeta)."""
    rows = [WRENCH_NAMES.index(n) for n in ALLOCATED_OUTPUTS]
    wings = hover_derivatives()
    bob = [sp.factor(sp.diff(wrench_with_bob_weight()[i], zeta).subs(zeta, 0).subs(HOVER)) for i in rows]
    return sp.ImmutableMatrix(sp.Matrix.hstack(sp.Matrix([list(wings.row(i)) for i in rows]), sp.Matrix(bob)))


@lru_cache(maxsize=None)
def effectiveness_pattern() -> tuple[sp.Matrix, dict]:
    """E with each structurally non-zero entry replaced by a symbol E_ij, and the map back.

    Inverting the sparse pattern is fast and exact for any values with det != 0; substituting the
    entries afterwards gives E^-1 without expanding the entries' own expressions."""
    E = effectiveness()
    pattern = sp.zeros(5, 5)
    entries = {}
    for i in range(5):
        for j in range(5):
            if E[i, j] != 0:
                sym = sp.Symbol(f"E_{i}{j}", real=True)
                pattern[i, j] = sym
                entries[sym] = E[i, j]
    return sp.ImmutableMatrix(pattern), entries


@lru_cache(maxsize=None)
def pattern_inverse() -> sp.Matrix:
    pattern, _ = effectiveness_pattern()
    return sp.ImmutableMatrix(sp.Matrix(pattern).inv(method="ADJ").applyfunc(sp.factor))


@lru_cache(maxsize=None)
def effectiveness_inverse() -> sp.Matrix:
    _, entries = effectiveness_pattern()
    return sp.ImmutableMatrix(pattern_inverse().xreplace(entries))


def inverse_identity_holds() -> bool:
    """E E^-1 = I, proven on the symbolic pattern (hence for every E with this sparsity, det != 0)."""
    pattern, _ = effectiveness_pattern()
    return (sp.Matrix(pattern) * sp.Matrix(pattern_inverse())).applyfunc(sp.cancel) == sp.eye(5)


def effectiveness_determinant() -> sp.Expr:
    """det E, from the determinant of the sparsity pattern factor by factor (a direct det of E and
    its factorisation take seconds)."""
    pattern, entries = effectiveness_pattern()
    det = sp.factor(sp.Matrix(pattern).det(method="berkowitz"))
    return sp.Mul(*[sp.factor(f.xreplace(entries)) for f in sp.Mul.make_args(det)])


def wing_settable_outputs(substitutions: dict | None = None, witness: dict | None = None) -> list[tuple[str, ...]]:
    """The sets of four averaged outputs that the four wing inputs alone can set independently (a
    4x4 block of the hover Jacobian that is not identically singular), out of all six components.

    A minor that is non-zero at one admissible witness point is not identically zero; one that
    vanishes there is proven identically zero symbolically (or the witness was unlucky: an error)."""
    jac = hover_derivatives().subs(substitutions or {})
    point = witness or _witness()
    settable = []
    for rows in combinations(range(6), 4):
        block = sp.Matrix(jac.extract(list(rows), list(range(4))))
        minor = block.det(method="berkowitz")
        value = complex(minor.xreplace(point).evalf(30))
        # Hadamard's bound: |det| <= product of row norms; 1e-20 of it is far above 30-digit round-off
        bound = 1.0
        for r in range(4):
            bound *= math.sqrt(sum(abs(complex(x.xreplace(point).evalf(30))) ** 2 for x in block.row(r)))
        if abs(value) > 1e-20 * bound:
            settable.append(tuple(WRENCH_NAMES[i] for i in rows))
        elif sp.factor(minor) != 0:
            raise RuntimeError(f"minor {rows} vanishes at the witness point but not identically")
    return settable


def _witness() -> dict:
    import random

    from . import sampling

    return {k: sp.Float(v, 30) for k, v in sampling.point(random.Random("allocation-witness")).items()}
