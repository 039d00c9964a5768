"""What the toy exports, declared once for every backend (C, CasADi, the Python API, the report), and
the model behind each output: SymPy."""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from flapsym.derivation import flight as rigid
from flapsym.derivation.exports import (
    POSITIVE, Component, Domain, Export, Output, PaperExports, Quantity, Record, record_input, scalar_input,
    vector_input,
)

from .description import MODEL

# symbols, with their assumptions, in one place
rho, S, C, R, A = sp.symbols("rho S C R A", positive=True)
k, omega = sp.symbols("k omega", positive=True)
t = sp.Symbol("t", real=True)
m, g = rigid.m, rigid.g

AMPLITUDE = Domain(sp.Integer(0), sp.pi / 2, hi_closed=True, why="the stroke stays within the half-plane")
GEOMETRY = Record("geometry", "the wing: air density, area, lift coefficient, centre of pressure, amplitude", (
    Quantity(rho, "kg/m^3", "air density", POSITIVE), Quantity(S, "m^2", "wing area", POSITIVE),
    Quantity(C, "1", "lift coefficient", POSITIVE), Quantity(R, "m", "centre of pressure from the root", POSITIVE),
    Quantity(A, "rad", "stroke amplitude", AMPLITUDE)))
PARAMS = Record("params", "the lumped model: lift constant, centre of pressure, amplitude", (
    Quantity(k, "kg/m", "lift constant, L = k (R phidot)^2", POSITIVE), GEOMETRY.fields[3], GEOMETRY.fields[4]))
OMEGA = Quantity(omega, "rad/s", "flapping frequency", POSITIVE)
U = vector_input("u", (OMEGA,), "the wing input {omega}")
WRENCH = tuple(Component(n, u) for n, u in (("f_x", "N"), ("f_y", "N"), ("f_z", "N"),
                                            ("tau_x", "N m"), ("tau_y", "N m"), ("tau_z", "N m")))


def stroke() -> tuple[sp.Expr, sp.Expr]:
    phi = A * sp.sin(omega * t)
    return phi, sp.diff(phi, t)


def instantaneous_wrench() -> sp.Matrix:
    """Lift k (R phidot)^2 along z_b at the centre of pressure, R sin(phi) along y_b: a roll torque."""
    phi, phidot = stroke()
    lift = k * (R * phidot) ** 2
    return sp.Matrix([0, 0, lift, R * sp.sin(phi) * lift, 0, 0])


def average_wrench() -> sp.Matrix:
    """The cycle average: cos^2 averages to 1/2; the roll torque is odd over half a wingbeat (t -> t +
    pi/omega flips sin(phi) and keeps the lift), so it averages to zero (the catalogue checks both)."""
    return sp.Matrix([0, 0, k * R**2 * A**2 * omega**2 / 2, 0, 0, 0])


def hover_frequency() -> sp.Expr:
    return sp.sqrt(2 * m * g / k) / (R * A)


@lru_cache(maxsize=None)
def exports() -> PaperExports:
    P = record_input("p", PARAMS)
    XDOT = rigid.state_rate_components()
    state = vector_input("x", rigid.STATE_QUANTITIES, "the rigid body's state (13)")
    return PaperExports(
        MODEL.name, MODEL.citation, "A single wing at the centre of mass: its lift and roll torque.",
        (GEOMETRY, PARAMS, rigid.BODY),
        (
            Export("params_from_geometry", "Lumped model from the wing.", "k = rho S C / 2",
                   (record_input("geometry", GEOMETRY),),
                   (Output("p", lambda: sp.Matrix([rho * S * C / 2, R, A]), "the lumped model",
                           tuple(Component(q.name, q.unit) for q in PARAMS.fields), kind="record", record=PARAMS),)),
            Export("average_wrench", "Cycle-averaged body wrench.", "the average of the lift and its torque",
                   (P, U), (Output("wrench", average_wrench, "{f_x, f_y, f_z, tau_x, tau_y, tau_z}", WRENCH),)),
            Export("hover_trim", "The frequency at which the averaged lift equals the weight.", "f_z = m g",
                   (P, scalar_input(Quantity(m, "kg", "mass", POSITIVE)),
                    scalar_input(Quantity(g, "m/s^2", "gravity", POSITIVE))),
                   (Output("omega_0", hover_frequency, "hover frequency", (Component("omega_0", "rad/s"),),
                           kind="scalar"),
                    Output("u", lambda: sp.Matrix([hover_frequency()]), "the trim input", (Component("omega", "rad/s"),)))),
            Export("flight_dynamics", "State derivative in flight at time t.", "Newton-Euler, instantaneous wrench",
                   (P, record_input("body", rigid.BODY), U, scalar_input(Quantity(t, "s", "time")), state),
                   (Output("xdot", lambda: rigid.driven_by(instantaneous_wrench()), "d/dt of the state", XDOT),),
                   unit="flight"),
            Export("averaged_flight_dynamics", "State derivative of the averaged vehicle.",
                   "Newton-Euler, averaged wrench",
                   (P, record_input("body", rigid.BODY), U, state),
                   (Output("xdot", lambda: rigid.driven_by(average_wrench()), "d/dt of the state", XDOT),),
                   unit="flight"),
        ),
    )
