"""A matrix and its inverse through the matrix's own entries, for sparse matrices with closed forms.

The closed form of a 5x5 inverse, written in the model's parameters, repeats long polynomials; written
in the matrix's entries it is a few 2x2 determinants (the blocks of the sparsity pattern). The rows are
equilibrated first (each divided by the sum of its entries' magnitudes, as numerical practice has it
before an inversion), so the products the inverse forms stay far from overflow and underflow even in
float for a vehicle of a few milligrams: M^-1 = (D Mhat)^-1 = Mhat^-1 D^-1. The irreducible factors of det Mhat are
the singularity guards.
"""
from __future__ import annotations

import sympy as sp

from .program import Let, Program, check_equal


def inverse_program(M: sp.Matrix, M_inv: sp.Matrix, name: str = "M") -> Program:
    """Program whose results are M (row-major) then M^-1, proven equal to M_inv; guards: the row scales
    and the factors of the determinant of the equilibrated matrix, described in M's entries."""
    n = M.rows
    pattern = [(i, j) for i in range(n) for j in range(n) if M[i, j] != 0]
    e = {ij: sp.Symbol(f"e{ij[0]}_{ij[1]}", real=True) for ij in pattern}
    big = [sp.Symbol(f"rownorm{i}", real=True) for i in range(n)]
    inv_big = [sp.Symbol(f"invrow{i}", real=True) for i in range(n)]
    m = {ij: sp.Symbol(f"m{ij[0]}_{ij[1]}", real=True) for ij in pattern}
    row_max = [sp.Add(*[sp.Abs(e[ij]) for ij in pattern if ij[0] == i]) for i in range(n)]
    if any(r == 0 for r in row_max):
        raise ValueError(f"{name} has a zero row")
    S = sp.Matrix(n, n, lambda i, j: m.get((i, j), 0))
    S_inv = S.inv(method="LU").applyfunc(lambda x: sp.factor(sp.cancel(x)))
    forward = sp.Matrix(n, n, lambda i, j: e.get((i, j), 0))
    inverse = sp.Matrix(n, n, lambda i, j: S_inv[i, j] * inv_big[j])
    factors = [f for f, _ in sp.factor_list(sp.factor(S.det()))[1] if f.free_symbols]
    # a factor that the entries' signs keep from zero (a single entry such as -A k_L omega_0) needs no check
    values = {m[ij]: M[ij] for ij in pattern}
    guards = [f for f in factors if f.xreplace(values).is_zero is not False]
    names = {m[ij]: sp.Symbol(f"{name}[{ij[0]}][{ij[1]}]") for ij in pattern}
    # a row holding an entry the parameters' signs keep from zero cannot have a zero norm
    unknown_rows = [i for i in range(n) if all(M[ij].is_zero is not False for ij in pattern if ij[0] == i)]
    program = Program(
        (Let(tuple(e[ij] for ij in pattern), tuple(M[ij] for ij in pattern), f"the nonzero entries of {name}"),
         Let(tuple(big), tuple(row_max), "each row's 1-norm"),
         Let(tuple(inv_big), tuple(1 / b for b in big)),
         Let(tuple(m[ij] for ij in pattern), tuple(e[ij] * inv_big[ij[0]] for ij in pattern),
             "the equilibrated entries")),
        tuple(list(forward) + list(inverse)),
        guards=tuple(big[i] for i in unknown_rows) + tuple(guards),
        guard_text=tuple(f"the 1-norm of row {i} of {name}" for i in unknown_rows) +
        tuple(f"the factor {sp.sstr(g.xreplace(names))} of det {name} (rows equilibrated)" for g in guards),
    )
    # the identity holds for any nonzero row scales: prove it with the scales left as symbols (their
    # sums of magnitudes would only make the proof expand)
    unscaled = Program(tuple(st for st in program.steps if st.targets != tuple(big)), program.results)
    check_equal(unscaled, list(M) + list(M_inv), f"{name} and its inverse")
    return program
