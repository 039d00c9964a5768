"""A matrix and its inverse through the matrix's own entries, by Gauss-Jordan elimination on its
sparsity pattern.

The closed form of a 5x5 inverse, written in the model's parameters, repeats long polynomials; even
written in the matrix's entries, the expanded cofactors multiply four or five entries and divide by
products of determinants, which overflows float for a vehicle of a few milligrams. Elimination instead
names every updated entry: each intermediate is a ratio of entries or a Schur complement, of the size of
the entries themselves, and the steps needed are few because the pattern is nearly block-triangular.

Pivots are chosen on the pattern alone (Markowitz's least fill-in), preferring entries the parameters'
signs keep from zero. A pivot that is not such an entry (a Schur complement) is a singularity guard: it
is tested against the sum of its own terms' magnitudes, which does not depend on the rows' scales.
"""
from __future__ import annotations

from itertools import count

import sympy as sp

from .program import Let, Program, check_equal


def inverse_program(M: sp.Matrix, M_inv: sp.Matrix, name: str = "M", prelude: tuple = (),
                    entries: dict | None = None) -> Program:
    """Program whose results are M (row-major) then M^-1, proven equal to M_inv; guards: the pivots that
    the parameters' signs do not keep from zero. `entries` may give M's nonzero entries in terms of
    what the `prelude` steps compute (proven equal to M's)."""
    n = M.rows
    pattern = [(i, j) for i in range(n) for j in range(n) if M[i, j] != 0]
    e = {ij: sp.Symbol(f"e{ij[0]}_{ij[1]}", real=True) for ij in pattern}
    for i in range(n):
        if not any(ij[0] == i for ij in pattern):
            raise ValueError(f"{name} has a zero row")
    nonzero = {e[ij] for ij in pattern if M[ij].is_zero is False}
    # [M | I] in the entries' symbols; rows are eliminated in place
    work = [[e.get((i, j), sp.Integer(0)) for j in range(n)] + [sp.Integer(int(i == k)) for k in range(n)]
            for i in range(n)]
    given = entries or {}
    steps = [*prelude, Let(tuple(e[ij] for ij in pattern), tuple(given.get(ij, M[ij]) for ij in pattern),
                           f"the nonzero entries of {name}")]
    head = len(steps)
    if entries:
        check_equal(Program(tuple(steps), tuple(e[ij] for ij in pattern)), [M[ij] for ij in pattern],
                    f"the entries of {name}")
    guards, guard_text, definitions = [], [], {}
    names = (sp.Symbol(f"q{k}", real=True) for k in count())
    rows, cols, where = set(range(n)), set(range(n)), {}
    for _ in range(n):
        def fill(ij):
            i, j = ij
            return ((sum(1 for c in cols if work[i][c] != 0) - 1) * (sum(1 for r in rows if work[r][j] != 0) - 1))
        candidates = [(i, j) for i in sorted(rows) for j in sorted(cols) if work[i][j] != 0]
        if not candidates:
            raise ValueError(f"{name} is structurally singular")
        i, j = min(candidates, key=lambda ij: (work[ij[0]][ij[1]] not in nonzero, fill(ij), ij))
        pivot = work[i][j]
        if pivot not in nonzero:
            guards.append(definitions.get(pivot, pivot))
            guard_text.append(f"the pivot of row {i}, column {j} of {name} in Gauss-Jordan elimination")
        inv = next(names)
        steps.append(Let((inv,), (1 / pivot,)))
        targets, values = [], []
        work[i] = [sp.Integer(1) if k == j else v * inv for k, v in enumerate(work[i])]
        for r in range(n):
            if r != i and work[r][j] != 0:
                f = work[r][j]
                work[r] = [sp.Integer(0) if k == j else v - f * work[i][k] for k, v in enumerate(work[r])]
        # every updated entry gets its own name, so later steps build on it rather than on its expansion
        for r in range(n):
            for k in range(2 * n):
                v = work[r][k]
                if not (v.is_Symbol or v.is_Number):
                    s = next(names)
                    targets.append(s)
                    values.append(v)
                    definitions[s] = v
                    work[r][k] = s
        steps.append(Let(tuple(targets), tuple(values)))
        rows.remove(i)
        cols.remove(j)
        where[j] = i
    inverse = [work[where[j]][n + k] for j in range(n) for k in range(n)]
    S = sp.Matrix(n, n, lambda a, b: e.get((a, b), 0))
    program = Program(tuple(steps), tuple(list(S) + inverse), guards=tuple(guards), guard_text=tuple(guard_text))
    # the proof in the entries' symbols (S X = I is a rational identity in them), then that the model's
    # M_inv is that inverse at M's entries
    in_entries = Program(tuple(steps[head:]), tuple(inverse))
    X = sp.Matrix(n, n, in_entries.flatten())
    if (S * X - sp.eye(n)).applyfunc(lambda x: sp.cancel(sp.together(x))) != sp.zeros(n, n):
        raise AssertionError(f"{name}: the elimination does not invert {name}")
    check_equal(Program(tuple(steps[:head]), tuple(S.inv(method="LU").applyfunc(sp.cancel))), list(M_inv),
                f"{name}^-1")
    return program
