"""The equations as the paper prints them, transcribed from the extracted text (best reading where
the extraction is garbled; each such reading is named in the catalogue entry's note).

Nothing here is used by the derivation: these forms exist only to be compared with it.
"""
from __future__ import annotations

import sympy as sp

from . import symbols as s

sinc = sp.sinc  # sin(x)/x, as the paper defines it after Eq 10
SINC = sinc(s.A_0 / 4)  # every sinc of Eqs 9-11 reads sinc(A_0/4)


def eq1_rhs() -> sp.Matrix:
    """Eq 1: (dp, dv, dR row by row, domega) with the printed omega-hat."""
    w = sp.Matrix([s.omega_x, s.omega_y, s.omega_z])
    what = sp.Matrix([[0, s.omega_z, -s.omega_y], [-s.omega_z, 0, s.omega_x], [s.omega_y, -s.omega_x, 0]])
    R = sp.Matrix(s.R_ENTRIES)
    v = sp.Matrix([s.v_x, s.v_y, s.v_z])
    f = sp.Matrix([s.f_x, s.f_y, s.f_z])
    J = sp.Matrix([[s.J_xx, s.J_xy, s.J_xz], [s.J_xy, s.J_yy, s.J_yz], [s.J_xz, s.J_yz, s.J_zz]])
    tau = sp.Matrix([s.tau_x, s.tau_y, s.tau_z])
    g_vec = sp.Matrix([0, 0, s.g])
    return sp.Matrix.vstack(v, R * f / s.m - s.c * v - g_vec, (R * what).reshape(9, 1),
                            J.inv() * (tau - w.cross(J * w)))


def omega_hat(w: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([[0, w[2], -w[1]], [-w[2], 0, w[0]], [w[1], -w[0], 0]])


def eq2_magnitude() -> sp.Expr:
    return s.rho_a * s.C * sp.sin(s.alpha) * s.A_w * sp.Symbol("v_w", positive=True) ** 2 / 2


def eq5(wing: str) -> sp.Matrix:
    """Eq 5 for the left wing; the right wing 'only the sign in the y-component is flipped'."""
    ph, rate = s.wing_state(wing)
    q = rate * sp.Abs(rate)
    ys = 1 if wing == "l" else -1
    return s.F * sp.Matrix([-q * sp.cos(ph), ys * q * sp.sin(ph), rate**2])


def eq5_constant() -> sp.Expr:
    return s.rho_a * s.C * s.A_w * s.L**2 / 4


def eq6() -> sp.Matrix:
    """Eq 6 as extracted: f_x and f_y read cos(phi_l), sin(phi_l) in the right wing's term; tau_z reads
    '|phidot_l| |phidot_l| - |phidot_r| |phidot_r|', read as phidot |phidot| (the dots are lost)."""
    pl, pr, ql, qr = s.phi_l, s.phi_r, s.phidot_l, s.phidot_r
    al, ar = sp.Abs(ql), sp.Abs(qr)
    F, L = s.F, s.L
    return sp.Matrix([
        F * (-al * ql * sp.cos(pl) - ar * qr * sp.cos(pl)),
        F * (al * ql * sp.sin(pl) - ar * qr * sp.sin(pl)),
        F * (ql**2 + qr**2),
        F * L * (ql**2 * sp.cos(pl) - qr**2 * sp.cos(pr)),
        F * L * (-ql**2 * sp.sin(pl) - qr**2 * sp.sin(pr)),
        F * L * (al * ql - ar * qr),
    ])


def eq4() -> sp.Matrix:
    """Eq 4's two stroke lines (downstroke, upstroke); the extraction adds a stray case '0, 0 <= t <= T'
    to phi's cases (theta = 0 run into it), dropped in this reading."""
    A0, k, r, g, T, t = s.A_0, s.kappa, s.rho, s.gamma, s.T, s.t
    return sp.Matrix([A0 * (1 + k) * (1 - 2 * t / (r * T)) + g * A0,
                      A0 * (1 + k) * (2 * (t - r * T) / ((1 - r) * T) - 1) + g * A0])


def _wing_terms(wing: str):
    r, k, g = s.wing_inputs(wing)
    return r, k, g, (1 + k) ** 2 / (r * (1 - r))


def _sinc_default(wing: str) -> sp.Expr:
    return SINC


def eq9(sinc_of=_sinc_default) -> sp.Matrix:
    """Eq 9 as extracted: a bracket of four lines and no third row. Read as (f_x, f_y): lines 1 + 3 and
    lines 2 + 4; the f_z row is lost. `sinc_of(wing)` replaces each wing's sinc(A_0/4) (to test readings)."""
    rl, kl, gl, ml = _wing_terms("l")
    rr, kr, gr, mr = _wing_terms("r")
    sl, sr = sinc_of("l"), sinc_of("r")
    pre = 4 * s.F * s.A_0**2 / s.T**2
    return pre * sp.Matrix([
        sl * sp.cos(gl * s.A_0) * ml * (1 - 2 * rl) + sr * sp.cos(gr * s.A_0) * mr * (1 - 2 * rr),
        -sl * sp.sin(gl * s.A_0) * ml * (1 - 2 * rl) + sr * sp.sin(gr * s.A_0) * mr * (1 - 2 * rr),
    ])


def eq10(sinc_of=_sinc_default) -> sp.Matrix:
    """Eq 10 as extracted, read the same way: (tau_x, tau_y) from lines 1 + 3 and 2 + 4; tau_z lost."""
    rl, kl, gl, ml = _wing_terms("l")
    rr, kr, gr, mr = _wing_terms("r")
    sl, sr = sinc_of("l"), sinc_of("r")
    pre = 4 * s.F * s.L * s.A_0**3 / s.T**2
    return pre * sp.Matrix([
        sl * sp.cos(gl * s.A_0) * ml + sr * sp.cos(gr * s.A_0) * mr,
        -2 * sl * sp.sin(gl * s.A_0) * ml / s.A_0 - 2 * sr * sp.sin(gr * s.A_0) * mr / s.A_0,
    ])


def eq11() -> sp.Matrix:
    """(w_1, ..., w_5) in terms of nu."""
    half = sp.Rational(1, 2)
    return sp.Matrix([
        -SINC * ((s.rho_l - half) + (s.rho_r - half)),
        s.kappa_l + s.kappa_r,
        -SINC * (s.kappa_l - s.kappa_r),
        -SINC * (s.gamma_l + s.gamma_r),
        (s.rho_l - half) - (s.rho_r - half),
    ])


def eq12_scales() -> tuple[sp.Expr, sp.Expr]:
    return 32 * s.F * s.A_0**2 / s.T**2, 32 * s.F * s.L * s.A_0**3 / s.T**2


def eq12() -> sp.Matrix:
    """Eq 12 with Eq 11's w substituted: (f_x, f_y, f_z, tau_x, tau_y, tau_z)."""
    w = eq11()
    f0, tau0 = eq12_scales()
    return sp.Matrix([f0 * w[0], 0, f0 + f0 * w[1], tau0 * w[2], tau0 * w[3], tau0 * w[4]])


def pseudo_inverse(B: sp.Matrix) -> sp.Matrix:
    """The text after Eq 12: B^dagger = (B^T B)^-1 B^T."""
    return (B.T * B).inv() * B.T


def eq13() -> tuple[sp.Matrix, sp.Matrix]:
    """Eq 13 best reading: d/dt (phi, phidot) = A (phi, phidot) + (0, K_DC) v; the extracted left side
    reads (phidot, phi): its second entry lost a dot."""
    A = sp.Matrix([[0, 1], [-s.omega_n**2, -s.omega_n / s.Q]])
    return A, sp.Matrix([0, s.K_DC])


def eq14() -> sp.Matrix:
    return s.K_DC * s.omega_n**2 / (s.s**2 + s.omega_n / s.Q * s.s + s.omega_n**2) * sp.Matrix([1, s.s])


def eq15() -> sp.Matrix:
    """Eq 15's map from (f_x, f_z, tau) to (m d2p_x, m (d2p_z + g), J_y d2vartheta); the torque is
    printed tau_z^b, read as the pitch torque tau_y (the only torque of the x-z plane, Eq 19)."""
    th = s.vartheta
    return sp.Matrix([[sp.cos(th), -sp.sin(th), 0], [sp.sin(th), sp.cos(th), 0], [0, 0, 1]])


def eq16() -> sp.Piecewise:
    T = 2 * sp.pi / s.omega_0
    return sp.Piecewise((s.V_0, s.t < s.d * T), (-s.V_0, True))


def table1() -> sp.Matrix:
    """Rows DC and n-th coefficient; columns v, phi, phidot; F(n j omega_0) from Eq 14."""
    Fs = eq14()
    at = {s.s: sp.I * s.n * s.omega_0}
    vdc = 2 * s.V_0 * (s.d - sp.Rational(1, 2))
    vn = 2 * sp.sin(sp.pi * s.d * s.n) / (sp.pi * s.n)
    return sp.Matrix([[vdc, s.K_DC * vdc, 0], [vn, vn * Fs[0].subs(at), vn * Fs[1].subs(at)]])


def eq18_integrand() -> sp.Matrix:
    """Eq 18's integrand times F: the left side is printed (f_x, f_y, tau_y); the rows are, by content,
    those of (f_z, f_x, tau_y), the order of Eq 19."""
    q = s.phidot
    return s.F * sp.Matrix([q**2, -q * sp.Abs(q) * sp.cos(s.phi), q**2 * sp.sin(s.phi)])


def eq20() -> sp.Matrix:
    return sp.Matrix([[0, 1], [-s.omega_n**2, -s.omega_n / s.Q]])


def eq21() -> sp.Matrix:
    root = sp.sqrt(1 - 4 * s.Q**2)
    return sp.Matrix([s.omega_n * (-1 + root) / (2 * s.Q), s.omega_n * (-1 - root) / (2 * s.Q)])


def eq21_approximation() -> tuple[sp.Expr, sp.Expr]:
    """(real part, imaginary part) of the approximation -omega_n/(2Q) +- j omega_n."""
    return -s.omega_n / (2 * s.Q), s.omega_n


def time_constant() -> sp.Expr:
    """2Q/omega_n = T Q / pi (T the resonant period)."""
    return 2 * s.Q / s.omega_n


# The quadrant table after Fig 5: (omega_0 vs 2 pi 150, d vs 0.5) -> (sign f_x, sign tau_y)
QUADRANTS = {(">", ">"): (-1, 1), ("<", ">"): (1, 1), ("<", "<"): (-1, -1), (">", "<"): (1, -1)}
