"""The thorax as a second-order system: Eq 13's state space, Eq 14's transfer functions, the transient
of Eqs 20-21 and the claim on its time constant."""
from __future__ import annotations

import math

import sympy as sp

from .. import printed, thorax
from .. import symbols as s
from ...catalogue import Catalogue
from .common import check, claim, cmp, zero


def add(cat: Catalogue, quad: dict) -> None:
    A, b = thorax.state_space()
    Ap, bp = printed.eq13()
    e = cmp(cat, "eq13", "Thorax in the time domain: d/dt (phi, phidot) = A (phi, phidot) + b v",
            sp.Matrix.hstack(Ap, bp), sp.Matrix.hstack(A, b), readable=False,
            note="Best reading: the extracted left side is (phidot, phi), read as (phidot, phi''). A agrees; the "
                 "input column does not (eq13_input).")
    e = cmp(cat, "eq13_input", "Thorax input column b", bp, b,
            note="Printed (0, K_DC): the static deflection would then be K_DC v / omega_n^2, not the DC gain K_DC "
                 "the text, Eq 14 and Table I's DC row use. Reconciled if Eq 13's K_DC stands for "
                 "K_DC omega_n^2 (a scale, not a sign, convention).")
    Fs = thorax.transfer_functions()
    e = cmp(cat, "eq14", "Transfer functions (Phi/V, Phidot/V) = (F(s), s F(s))", printed.eq14(), Fs,
            note="Derived as (s I - A)^-1 b, the Laplace transform at zero initial state.")
    ch = thorax.characteristics()
    e.checks.append(check("DC gain F(0) = K_DC", ch["dc_gain"] == s.K_DC))
    e.checks.append(check("|F(j omega_n)| = K_DC Q (the quality factor's meaning)", sp.simplify(ch["resonant_gain"] - s.K_DC * s.Q) == 0))
    e.checks.append(check("|Fdot(j omega)| peaks at omega = omega_n exactly", ch["velocity_peak"] == [s.omega_n]))

    e = cmp(cat, "eq20", "Transient dynamics matrix", printed.eq20(), thorax.free_response_matrix(),
            note="By superposition the difference of two solutions obeys the unforced system.")
    lam = thorax.eigenvalues()
    e = cmp(cat, "eq21", "Eigenvalues of the transient", printed.eq21(), sp.Matrix(lam),
            note="Roots of det(lambda I - A).")
    re, im = thorax.underdamped_eigenvalues()
    ap_re, ap_im = printed.eq21_approximation()
    im_err = float(abs(im - ap_im).subs({s.Q: 3, s.omega_n: 1}))
    e.checks.append(check("real part -omega_n/(2Q) exact", sp.simplify(re - ap_re) == 0))
    e.checks.append(check("imaginary part ~ omega_n at Q = 3: relative error below 2 %", im_err < 0.02,
                          f"|omega_n sqrt(4Q^2 - 1)/(2Q) - omega_n| / omega_n = {im_err:.4f} at Q = 3"))

    tau = thorax.time_constant()
    Tn = 2 * sp.pi / s.omega_n
    ratio = float((tau / Tn).subs(s.Q, 3))
    f_limit = 150.0 * math.pi / 3.0
    tau_num = float(tau.subs({s.Q: 3, s.omega_n: 2 * math.pi * 150}))
    periods = {f: 1.0 / f for f in (140.0, 150.0, 165.0)}
    holds = ratio < 1
    e = claim("time_constant", "Time constant 2Q/omega_n = T Q / pi < T since Q = 3 < pi", holds,
              printed_form=printed.time_constant(), derived_form=tau,
              numbers={"printed": "2Q/omega_n < T", "derived": f"tau/T = {ratio:.4f}"},
              checks=[check("tau = 2Q/omega_n = (2 pi/omega_n) Q/pi (symbolic)",
                            zero(tau - printed.time_constant()) and zero(tau - Tn * s.Q / sp.pi)),
                      check("tau < T at the resonant period, Q = 3", holds, f"tau = {tau_num * 1e3:.4f} ms, "
                            f"T = {1e3 / 150:.4f} ms, tau/T = Q/pi = {ratio:.4f}")],
              note=(f"Holds at the resonant period. Against the drive period 2 pi/omega_0 it holds only below "
                    f"150 pi/3 = {f_limit:.2f} Hz: " + ", ".join(
                        f"{f:.0f} Hz: tau/T = {tau_num / T:.3f}" for f, T in periods.items())
                    + " (Fig. 6 uses 165 Hz). One period shrinks a transient by exp(-pi/Q) = "
                    f"{math.exp(-math.pi / 3):.3f}."))
    cat.add(e)
