"""A matrix and its inverse through the matrix's own entries, for sparse matrices with closed forms.

The closed form of a 5x5 inverse, written in the model's parameters, repeats long polynomials; written
in the matrix's entries it is a few 2x2 determinants (the blocks of the sparsity pattern). Each row is
first divided by its symbolic content (the common factor of its entries, e.g. A^2 k_L omega_0), so the
entries the inverse multiplies together are of moderate size even in float; then
M^-1 = (D M')^-1 = M'^-1 D^-1. The irreducible factors of det M' are the singularity guards.
"""
from __future__ import annotations

import sympy as sp

from .program import Let, Program, check_equal


def row_content(row: list[sp.Expr]) -> sp.Expr:
    nonzero = [e for e in row if e != 0]
    if not nonzero:
        raise ValueError("a zero row: the matrix is singular")
    content = sp.factor_terms(sp.gcd_list(nonzero))
    return content if sp.sympify(content).could_extract_minus_sign() is False else -content


def inverse_program(M: sp.Matrix, M_inv: sp.Matrix, name: str = "M") -> Program:
    """Program whose results are M (row-major) then M^-1, proven equal to M_inv; guards: the factors of
    the determinant in the scaled entries, described in terms of M's entries."""
    n = M.rows
    content = [row_content(list(M.row(i))) for i in range(n)]
    c_syms = [sp.Symbol(f"row{i}", real=True) for i in range(n)]
    entries, values = [], []
    S = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            if M[i, j] == 0:
                continue
            scaled = sp.factor(sp.cancel(M[i, j] / content[i]))
            if scaled.is_number:  # +-1 after scaling: no variable, no multiplication
                S[i, j] = scaled
                continue
            e = sp.Symbol(f"m{i}_{j}", real=True)
            S[i, j] = e
            entries.append(e)
            values.append(scaled)
    S_inv = S.inv(method="LU").applyfunc(lambda e: sp.factor(sp.cancel(e)))
    inv = sp.Matrix(n, n, lambda i, j: S_inv[i, j] / c_syms[j])
    forward = sp.Matrix(n, n, lambda i, j: c_syms[i] * S[i, j])
    # a factor that the parameters' signs keep away from zero (-A k_L omega_0) needs no check
    env = dict(zip(entries, values))
    det_factors = [f for f, _ in sp.factor_list(sp.factor(S.det()))[1]
                   if f.free_symbols and f.xreplace(env).is_zero is not False]
    # describe each guard in M's own entries: the factor of det M that is a multiple of it
    names = sp.Matrix(n, n, lambda i, j: sp.Symbol(f"{name}[{i}][{j}]") if M[i, j] != 0 else 0)
    unscaled = {names[i, j]: c_syms[i] * S[i, j] for i in range(n) for j in range(n) if M[i, j] != 0}
    texts = []
    for f in det_factors:
        for g, _ in sp.factor_list(names.det())[1]:
            ratio = sp.cancel(g.xreplace(unscaled) / f)
            if g.free_symbols and ratio.free_symbols <= set(c_syms):
                texts.append(f"the factor {sp.sstr(g)} of det {name}")
                break
        else:
            raise AssertionError(f"no factor of det {name} matches the guard {f}")
    program = Program(
        (Let(tuple(c_syms), tuple(content), "each row's common factor"),
         Let(tuple(entries), tuple(values), "the entries divided by their row's factor")),
        tuple(list(forward) + list(inv)),
        guards=tuple(det_factors),
        guard_text=tuple(texts),
    )
    check_equal(program, list(M) + list(M_inv), f"{name} and its inverse")
    return program
