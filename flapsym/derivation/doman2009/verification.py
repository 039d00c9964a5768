"""The doman2009 catalogue: every numbered equation 1-68 and Tables 1-4, printed against derived."""
from __future__ import annotations

import warnings

import sympy as sp

from . import allocation, cycle_average, flight, forces, frames, planform, printed, quadrature, sampling, split_cycle
from . import symbols as s
from ..catalogue import Catalogue, Check, Entry, compare, define

PAPER_FORM = {s.A: 1, s.eta: 0}  # the paper's stroke: amplitude 1 rad, no bias
WRENCH_TITLES = {0: "X force", 1: "Y force", 2: "Z force", 3: "rolling moment", 4: "pitching moment",
                 5: "yawing moment"}

CONVENTIONS = [
    "R_A^B maps components in frame A to frame B; rot_k(q) is the right-handed active rotation about axis k.",
    "The right spar turns about x_B by +phi, the left by -phi: phi > 0 moves either wing towards the ventral side.",
    "Upstroke: phidot < 0 (phi from +A to -A), Eq 21; downstroke: phidot > 0, Eq 22. Both wings start an upstroke at t = 0.",
    "The spar is the leading edge; the chord lies behind it, so x_cp < 0 (Eq 8's printed integrand omits the sign).",
    "Eq 7 takes alpha in degrees and its sine and cosine arguments are in degrees; the model's alpha is in radians.",
    "Generalised stroke phi = A cos(theta) + eta; the paper's results are A = 1 rad, eta = 0.",
    "Bob-weight: a shift zeta of the centre of gravity along z_B (ventral positive) turns both hinge offsets dz_R, dz_L into dz - zeta.",
    "Eqs 30-33 (extraction garbled) are read as the partial derivatives by omega_L, delta_L, omega_R, delta_R at omega = omega_0, delta = 0.",
]


def _paper(expr):
    """A derived form at the paper's stroke, with sigma and xi of each wing written out."""
    return sp.sympify(expr).subs(PAPER_FORM)


def _tied(expr):
    return sp.sympify(expr).subs(printed.tie_sigma())


def _cmp(cat: Catalogue, id: str, title: str, shown, derived, *, evaluate=None, **kw) -> Entry:
    def ev(x):
        x = evaluate(x) if evaluate else x
        return _tied(x)

    return cat.add(compare(id, title, shown, _tied(derived), sampling.point, evaluate=ev, **kw))


def _planform(cat: Catalogue, quad: dict) -> None:
    dl, dd = planform.elemental_lift_drag()
    cat.add(define("eq1", "Elemental lift dL/dy (blade element)", dl,
                   note="Blade-element model of the paper, adopted as stated; c(y) is the triangular chord."))
    cat.add(define("eq2", "Elemental drag dD/dy (blade element)", dd))
    lift, drag = planform.lift_drag_total()
    e = _cmp(cat, "eq3", "Total lift, span integral of Eq 1", s.rho / 2 * s.C_L * s.phidot**2 * s.I_A, lift)
    e.quadrature = quad["span"]["I_A"]
    e.note = f"I_A = int_0^R y^2 c(y) dy = {sp.sstr(planform.area_moment())} (derived by integration)."
    e = _cmp(cat, "eq4", "Total drag, span integral of Eq 2", s.rho / 2 * s.C_D * s.phidot**2 * s.I_A, drag)
    e.quadrature = quad["span"]["I_A"]
    kl, kd = planform.lumped_constants()
    cat.add(define("eq5", "Lumped constants k_L, k_D", sp.Matrix([kl, kd]),
                   printed=sp.Matrix([s.rho / 2 * s.C_L * s.I_A, s.rho / 2 * s.C_D * s.I_A]),
                   note="Definition; derived form has the planform's I_A substituted."))
    _cmp(cat, "eq6", "Lift and drag as k phidot^2", sp.Matrix([s.k_L * s.phidot**2, s.k_D * s.phidot**2]),
         sp.Matrix([lift, drag]).subs({s.rho * s.C_L * s.I_A: 2 * s.k_L, s.rho * s.C_D * s.I_A: 2 * s.k_D}))
    cd, cl = planform.sane_dickinson()
    cdp, clp = planform.sane_dickinson_printed()
    e = cat.add(define("eq7", "Sane & Dickinson lift and drag fits", sp.Matrix([cd, cl]), printed=sp.Matrix([cdp, clp]),
                       note="alpha_deg = 180 alpha / pi; the trigonometric arguments are in degrees."))
    at45 = [float(v.subs(s.alpha, sp.pi / 4)) for v in (cl, cd)]
    e.checks.append(Check("C_L, C_D at 45 deg against the published 1.8046, 1.7037",
                          abs(at45[0] - 1.8046) < 5e-5 and abs(at45[1] - 1.7037) < 5e-5,
                          f"C_L = {at45[0]:.5f}, C_D = {at45[1]:.5f}"))
    same = sp.simplify(sp.Matrix([cdp, clp]).subs(s.alpha_deg, s.alpha * 180 / sp.pi) - sp.Matrix([cd, cl]))
    e.checks.append(Check("degree form equals radian form", same == sp.zeros(2, 1)))
    xc, yc, zc = planform.centre_of_pressure()
    R, b, c = s.R, s.b, s.c
    e = _cmp(cat, "eq8", "Chordwise centre of pressure x_cp",
             -c / 5 * ((3 * b**2 + 2 * b * R + R**2) / (b**2 + b * R + R**2)), xc,
             note="The printed integrand (+c^2/2) lacks the sign of its printed result; with the chord behind the "
                  "leading edge the integrand is -c^2/2 and the result agrees.")
    e.quadrature = quad["span"]["x_cp"]
    e = _cmp(cat, "eq9", "Spanwise centre of pressure y_cp",
             sp.Rational(3, 5) * ((b**3 + b**2 * R + b * R**2 + R**3) / (3 * b**2 + 2 * b * R + R**2)), yc,
             note="Read 'bR^1' as bR^2 (extraction). The printed denominator 3b^2 + 2bR + R^2 is x_cp's "
                  "numerator; int y^2 c dy gives b^2 + bR + R^2.")
    e.quadrature = quad["span"]["y_cp"]
    _cmp(cat, "eq10", "Normal centre of pressure z_cp (flat plate)", sp.Integer(0), zc)


def _frames(cat: Catalogue) -> None:
    checks = frames.table1_axis_checks()
    e = cat.add(define("table1", "Coordinate frame definitions", None,
                       note="Each spar axis at phi = 0 and each planform z axis against the sense Table 1 states."))
    e.checks.extend(Check(name, ok) for name, ok in checks)
    pr, de = frames.table2_printed(), frames.table2_derived()
    names = list(pr)
    e = _cmp(cat, "table2", "Rotation matrices", sp.Matrix.vstack(*[pr[n] for n in names]),
             sp.Matrix.vstack(*[de[n] for n in names]),
             note="Derived: R_RWS^RWR = rot_x(phi) rot_y(-pi/2); R_LWS^LWR = rot_x(-phi) rot_x(pi) rot_y(-pi/2); "
                  "planform rot_y(alpha) or rot_y(pi - alpha). Stacked in the order " + ", ".join(names) + ".")
    for n in names:
        ortho, det = frames.is_proper_rotation(de[n])
        e.checks.append(Check(f"{n} is a proper rotation (orthonormal, det +1)", ortho and det))
    t3 = forces.table3_printed()
    cases = list(t3)
    _cmp(cat, "eq11", "Force chain F^B = R_R^B R_S^R F^S (right wing upstroke)", t3[("R", "U")][1],
         forces.body_force("R", "U"))
    _cmp(cat, "table3", "Forces in the spar and body frames, both wings, both strokes",
         sp.Matrix.vstack(*[sp.Matrix.vstack(*t3[k]) for k in cases]),
         sp.Matrix.vstack(*[sp.Matrix.vstack(forces.spar_force(*k), forces.body_force(*k)) for k in cases]),
         note="Spar-frame forces derived: drag against the motion along x_WS, lift along the leading edge's "
              "out-of-plane tilt; order RWU, RWD, LWU, LWD, spar then body.")
    t4 = forces.table4_printed()
    _cmp(cat, "eq12", "Centre-of-pressure chain (right wing upstroke)", t4[("R", "U")],
         forces.body_centre_of_pressure("R", "U"))
    cat.add(define("eq13", "Root hinge offsets", sp.Matrix.hstack(forces.root_offset("R"), forces.root_offset("L")),
                   note="Definition: the body origin is at the fuselage mid-width."))
    _cmp(cat, "table4", "Centres of pressure in the body frame",
         sp.Matrix.vstack(*[t4[k] for k in cases]),
         sp.Matrix.vstack(*[forces.body_centre_of_pressure(*k) for k in cases]))
    cat.add(define("eq14", "Moments as cross products r_cp^B x F^B",
                   sp.Matrix.hstack(*[forces.body_moment(*k) for k in cases]),
                   note="Definition; columns RWU, RWD, LWU, LWD, simplified with sin^2 + cos^2 = 1."))
    mp = forces.moments_printed()
    for eq, key in zip(("eq15", "eq16", "eq17", "eq18"), cases):
        wing = "right" if key[0] == "R" else "left"
        stroke = "upstroke" if key[1] == "U" else "downstroke"
        kw = {}
        if eq == "eq18":
            kw = {"readable": False, "note": "Extraction repeats a stray line ('[L_LWU cos a + D_LWU sin a] x_cp sin phi') "
                                             "before the first row; the best reading drops it, and then agrees."}
        _cmp(cat, eq, f"Instantaneous moments, {wing} wing {stroke}", mp[key], forces.body_moment(*key), **kw)


def _split_cycle(cat: Catalogue) -> None:
    pr = split_cycle.printed()
    om, t = s.omega, s.t
    sol = split_cycle.solve_sigma_xi()
    up, down = split_cycle.stroke_angle()
    rate_u, rate_d = split_cycle.stroke_rate()
    cat.add(define("eq19", "Wing position forcing function", s.A * sp.cos(om * t) + s.eta, printed=pr["eq19"],
                   note="Generalised to phi = A cos(omega t) + eta; the paper's is A = 1 rad, eta = 0."))
    _cmp(cat, "eq20", "Wing rate, derivative of Eq 19", pr["eq20"], sp.diff(_paper(s.A * sp.cos(om * t) + s.eta), t))
    cat.add(define("eq21", "Upstroke position command", up, printed=pr["eq21"],
                   note="0 <= t < pi / (omega - delta)."))
    e = _cmp(cat, "eq22", "Downstroke position command", pr["eq22"], _paper(down))
    e.note = "pi / (omega - delta) <= t < 2 pi / omega; sigma and xi from Eqs 23-24."
    e = _cmp(cat, "eq23", "Downstroke frequency shift sigma", pr["eq23"], sol[s.sigma],
             note="Derived by solving phase continuity at t1 (Eq 25) and closure at 2 pi / omega together.")
    _cmp(cat, "eq24", "Downstroke phase shift xi", pr["eq24"], sol[s.xi])
    th_u, th_d = split_cycle.phases()
    t1 = split_cycle.upstroke_end()
    e = _cmp(cat, "eq25", "Compatibility: the phase is pi where the frequency changes", pr["eq25"],
             sp.simplify(th_d.subs(t, t1)))
    closes = sp.simplify(th_d.subs(t, split_cycle.period()) - 2 * sp.pi) == 0
    continuous = sp.simplify(th_u.subs(t, t1) - th_d.subs(t, t1)) == 0
    e.checks.append(Check("constant period: the downstroke phase reaches 2 pi at t = 2 pi / omega", closes))
    e.checks.append(Check("upstroke and downstroke phases meet at t1", continuous))
    _cmp(cat, "eq26", "Upstroke rate", pr["eq26"], _paper(rate_u))
    _cmp(cat, "eq27", "Downstroke rate", pr["eq27"], _paper(rate_d))


def _averaging(cat: Catalogue, quad: dict) -> None:
    G = sp.Function("G")
    cat.add(define("eq28", "Cycle average of a generalised force", sp.Integral(G(s.t), (s.t, 0, 2 * sp.pi / s.omega))
                   * s.omega / (2 * sp.pi)))
    e = cat.add(define("eq29", "Cycle average split at the frequency change",
                       s.omega / (2 * sp.pi) * (sp.Integral(G(s.t), (s.t, 0, sp.pi / (s.omega - s.delta)))
                                                + sp.Integral(G(s.t), (s.t, sp.pi / (s.omega - s.delta), 2 * sp.pi / s.omega)))))
    e.quadrature = _worst(quad["averages"].values())
    e.note = "Quadrature: all six averaged components of both wings, general A and eta."
    jac = allocation.hover_derivatives()
    for eq, col, name in (("eq30", 0, "omega_L"), ("eq31", 1, "delta_L"), ("eq32", 2, "omega_R"), ("eq33", 3, "delta_R")):
        e = cat.add(define(eq, f"Control derivatives with respect to {name} at hover", jac[:, col],
                           note="Definition (garbled in the extraction: 'omega_s' for omega_o, duplicated lines); "
                                "derived column of d(X, Y, Z, L, M, N)/du at omega = omega_0, delta = 0."))
        e.quadrature = quad["jacobian"]
    ders = cycle_average.definite_integrals()
    prd = printed.definite_integrals()
    for i, eq in enumerate(("eq34", "eq35", "eq36", "eq37", "eq38", "eq39"), start=1):
        key = f"I{i}"
        e = _cmp(cat, eq, f"Definite integral {key}", prd[key], ders[key])
        e.quadrature = quad["I"][key]


def _averages(cat: Catalogue, quad: dict) -> None:
    freqs = printed.frequencies()
    ev = lambda x: cycle_average.evaluate_time_integrals(x, freqs)  # noqa: E731
    ints = {printed.I[k]: v for k, v in cycle_average.definite_integrals().items()}
    ints = {k: v.subs({s.omega: s.omega_R, s.delta: s.delta_R}, simultaneous=True) for k, v in ints.items()}
    ev_i = lambda x: sp.sympify(x).subs(ints)  # noqa: E731
    avg = {w: cycle_average.wing_average(w) for w in ("R", "L")}
    paper = {w: avg[w].subs(PAPER_FORM) for w in avg}
    inst_r = {k: forces.body_wrench("R", k) for k in ("U", "D")}
    (om, de), t = s.inputs("R"), s.t
    sg, xs = printed.SIGMAS["R"], printed.XIS["R"]
    phi_u, phi_d = sp.cos((om - de) * t), sp.cos((om + sg) * t + xs)
    rate_u, rate_d = sp.diff(phi_u, t), sp.diff(phi_d, t)
    t1, period = sp.pi / (om - de), 2 * sp.pi / om

    def substituted(i):
        """Eq 29 with Table 3 / Eqs 15-16 component i and Eqs 6, 21-22, 26-27 substituted, as printed."""
        gu = inst_r["U"][i].subs({s.phi: phi_u, s.phidot: rate_u}, simultaneous=True)
        gd = inst_r["D"][i].subs({s.phi: phi_d, s.phidot: rate_d}, simultaneous=True)
        return om / (2 * sp.pi) * (sp.Integral(gu, (t, 0, t1)) + sp.Integral(gd, (t, t1, period)))

    groups = [
        (0, "eq40", "eq41", "eq42", "eq43", "eq44", printed.x_force()),
        (1, "eq45", "eq46", None, "eq47", "eq48", printed.y_force()),
        (2, "eq49", "eq50", "eq51", "eq52", "eq53", printed.z_force()),
        (3, "eq54", "eq55", "eq56", "eq57", "eq58", printed.roll()),
        (4, "eq59", "eq60", "eq61", "eq62", "eq63", printed.pitch()),
        (5, "eq64", "eq65", "eq66", "eq67", "eq68", printed.yaw()),
    ]
    garbled = {
        "eq41": "The downstroke integral's lower limit reads pi/omega_RW; read as pi/(omega_RW - delta_RW) as in Eq 40.",
        "eq50": "The downstroke integral's lower limit reads pi/omega_RW; read as pi/(omega_RW - delta_RW) as in Eq 49.",
        "eq60": "Downstroke limits read 2pi/omega to 2pi/omega and one bracket is lost; read as in Eq 59 and Eq 61.",
        "eq65": "Limits lost ('0 to omega - delta', 'pi/omega'), lines repeated and a stray cos(alpha) on a y_cp term; "
                "read term by term as Eq 66 lists them.",
    }
    for i, e_sub, e_int, e_I, e_r, e_l, pr in groups:
        title = WRENCH_TITLES[i]
        e = _cmp(cat, e_sub, f"Averaged {title}, right wing: Eq 29 with the instantaneous model",
                 substituted(i), paper["R"][i], evaluate=ev,
                 note="The instantaneous component as derived in Table 3 / Eqs 15-16, substituted as the paper says.")
        e.quadrature = quad["averages"][("R", i)]
        e = _cmp(cat, e_int, f"Averaged {title}, right wing: the half-stroke integrals", pr[e_int], paper["R"][i],
                 evaluate=ev, readable=e_int not in garbled, note=garbled.get(e_int, ""))
        e.quadrature = quad["averages"][("R", i)]
        if e_I:
            _cmp(cat, e_I, f"Averaged {title}, right wing, in terms of I1-I6", pr[e_I], paper["R"][i], evaluate=ev_i)
        e = _cmp(cat, e_r, f"Averaged {title}, right wing, closed form", pr[e_r], paper["R"][i])
        e.quadrature = quad["averages"][("R", i)]
        e.note = (e.note + " " if e.note else "") + _general_note(avg["R"][i])
        e = _cmp(cat, e_l, f"Averaged {title}, left wing, closed form", pr[e_l], paper["L"][i])
        e.quadrature = quad["averages"][("L", i)]
        e.note = (e.note + " " if e.note else "") + _general_note(avg["L"][i])
    cat["eq68"].note = ("Printed with omega_RW, delta_RW, sigma_RW inside the bracket; the left wing's yawing moment "
                        "depends on its own omega_LW, delta_LW. " + cat["eq68"].note)


def _general_note(expr) -> str:
    return f"General A, eta: {sp.sstr(expr)}."


def _hover_and_allocation(cat: Catalogue, quad: dict) -> None:
    w0 = allocation.hover_frequency()
    e = cat.add(define("hover_trim", "Hover frequency: total averaged lift equals weight", w0,
                       note="Not printed in the paper; derived by solving X(omega_0, omega_0, delta = 0) = m g."))
    e.quadrature = quad["hover"]
    jac = cycle_average.average_wrench_jacobian()
    e = cat.add(define("jacobian", "Averaged-wrench Jacobian at any operating point", jac,
                       note="d(X, Y, Z, L, M, N)/d(omega_L, delta_L, omega_R, delta_R); quadrature by Leibniz's rule "
                            "(the integrand vanishes at each stroke reversal)."))
    e.quadrature = quad["jacobian"]
    E, Einv = allocation.effectiveness(), allocation.effectiveness_inverse()
    det = allocation.effectiveness_determinant()
    ident = allocation.inverse_identity_holds()
    settable = allocation.wing_settable_outputs()
    at_paper = _settable_at_paper()
    e = cat.add(define(
        "allocation", "5x5 hover effectiveness (omega_L, delta_L, omega_R, delta_R, zeta) -> (X, Z, L, M, N)",
        E, printed=None,
        note=("Part II is not available: the bob-weight is modelled as a centre-of-gravity shift zeta along z_B, "
              "i.e. dz_R -> dz_R - zeta and dz_L -> dz_L - zeta; dM/dzeta = -(total lift) = -m g at hover. "
              f"det E = {sp.sstr(det)}. Four wing inputs alone (A = 1, eta = 0): they set independently any of "
              f"{', '.join('(' + ', '.join(x) + ')' for x in at_paper)}; Y is identically zero and, with "
              "symmetric hinges (dx_L = dx_R, dz = 0), pitch moves only with Z, so the bob-weight is needed "
              "for pitch. With eta != 0 the sets are " + "; ".join("(" + ", ".join(x) + ")" for x in settable) + ".")))
    e.checks.append(Check("E E^-1 = I (symbolic, on E's sparsity pattern)", ident))
    e.checks.append(Check("det E != 0 on the admissible domain (J1(A) > 0 for 0 < A < 3.8, |eta| < pi/2)",
                          det != 0, sp.sstr(det)))
    e.quadrature = quad["effectiveness"]
    cat.add(define("allocation_inverse", "Inverse of the 5x5 hover effectiveness", Einv))


def _settable_at_paper() -> list[tuple[str, ...]]:
    return allocation.wing_settable_outputs({s.A: 1, s.eta: 0, s.dz_R: 0, s.dz_L: 0, s.dx_L: s.dx_R})


def _worst(quads):
    quads = list(quads)
    worst = max(quads, key=lambda q: q.max_rel_error)
    return type(worst)(points=worst.points, max_rel_error=worst.max_rel_error)


def run_quadrature() -> dict:
    with warnings.catch_warnings():
        # scipy warns of round-off on the integrals that vanish (I2, I5): their errors are reported anyway
        warnings.simplefilter("ignore")
        return {
            "span": quadrature.span_integrals(),
            "I": quadrature.definite_integrals(),
            "averages": quadrature.cycle_averages(),
            "jacobian": quadrature.jacobian(),
            "hover": quadrature.hover(),
            "effectiveness": quadrature.effectiveness(),
        }


def build_catalogue() -> Catalogue:
    cat = Catalogue("doman2009", conventions=list(CONVENTIONS))
    quad = run_quadrature()
    _planform(cat, quad)
    _frames(cat)
    _split_cycle(cat)
    _averaging(cat, quad)
    _averages(cat, quad)
    _hover_and_allocation(cat, quad)
    for entry in flight.catalogue_entries():
        cat.add(entry)
    cat.add(_linearisation_entry())
    order = {f"eq{i}": i for i in range(1, 69)}
    order.update({"table1": 10.5, "table2": 10.6, "table3": 11.5, "table4": 13.5, "flight_dynamics": 2000,
                  "averaged_flight_dynamics": 2001, "hover_linearisation": 2002})
    cat.entries.sort(key=lambda e: order.get(e.id, 1000))
    return cat


def _linearisation_entry():
    """The catalogue entry of the exported hover_linearisation (derivation/hover_control.py's check)."""
    from ..hover_control import linearisation_entry
    from .exports import _hover_inputs, exports
    from .flight import FLIGHT_INPUTS, HOVER_QUATERNION, averaged, frozen_state_point

    point, _, _ = frozen_state_point("doman2009-hover-linearisation")
    return linearisation_entry(exports().function("hover_linearisation"), averaged(), FLIGHT_INPUTS,
                               [*_hover_inputs(), 0], HOVER_QUATERNION, point,
                               "attitude q = (cos(pi/4), 0, -sin(pi/4), 0), both wings at omega_0, delta = zeta = 0")
