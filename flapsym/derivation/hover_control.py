"""The hover controller, designed when generated: an LQR with integral action on position, on the
averaged model linearised at hover, commanding the virtual input w through u = u_hover + M w.

The design is the simulator's (simulator/hover.py, with SciPy) done so that its committed constants are
the same on every machine: the Jacobians are exact (SymPy, at the vehicle's exact values), and all that
follows (the controllable subspace, the Riccati solution, the gain, the closed-loop poles) is mpmath's
software arithmetic at DIGITS digits, no LAPACK and no libm; only then is the gain rounded to doubles.
An entry below 10^-(DIGITS/2) of the gain's largest is a structural zero of the exact system (it would be
exactly zero in exact arithmetic) and is printed as 0.

Error state e = (dp, dv, dtheta, domega), dtheta = 2 vec(q_hover* q) (simulator/flights.py's); the
Riccati equation is solved in Bryson-scaled coordinates (each state over its allowed error, each input
over its allowed size), where Q and R are identities and the Hamiltonian is well scaled.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import mpmath
import sympy as sp

from . import flight

DIGITS = 60
RANK_TOLERANCE = mpmath.mpf(10) ** (-DIGITS // 3)  # a singular value below this (relative) is zero
ZERO = mpmath.mpf(10) ** (-DIGITS // 2)  # a gain entry below this of the largest is a structural zero


@dataclass(frozen=True)
class Plant:
    """A vehicle at hover as its controller sees it, exact (SymPy): the averaged dx/dt with the vehicle's
    values in (free symbols: the state and the inputs), the trim, the allocation and the wingbeats."""
    rhs: sp.Matrix  # 13 rows, in flight.STATE and `inputs`
    inputs: tuple[sp.Symbol, ...]
    u_hover: tuple[sp.Expr, ...]
    q_hover: tuple[sp.Expr, ...]
    allocation: sp.Matrix  # M of u = u_hover + M w: len(inputs) x len(w)
    wingbeats: tuple[sp.Expr, ...]  # each wing's wingbeat length (s) in the inputs
    values: dict  # symbol -> the exact number the vehicle fixes (p, the body, the trim)


@dataclass(frozen=True)
class Design:
    """The LQR at DIGITS digits (mpmath matrices): w = -K (e, z), z the integral of the position error."""
    A: mpmath.matrix  # 12 x 12, d e/dt = A e + B w
    B: mpmath.matrix
    K: mpmath.matrix  # n_w x 15
    gain: mpmath.matrix  # M K: u = u_hover - gain (e, z)
    rank: int  # of the controllability matrix of (A, B)
    held: tuple[int, ...]  # error-state rows outside the controllable subspace
    poles: tuple  # of the closed loop (augmented), mpc, sorted by modulus
    riccati_residual: mpmath.mpf  # |A'P + PA - PBB'P + I| / |I|, scaled coordinates


def _mp(m) -> mpmath.matrix:
    m = sp.Matrix(m)
    return mpmath.matrix([[mpmath.mpf(sp.Float(sp.N(e, DIGITS + 10), DIGITS + 10)) if e != 0 else mpmath.mpf(0)
                           for e in m.row(i)] for i in range(m.rows)])


def attitude_of(q_hover, theta) -> sp.Matrix:
    """The attitude of the error state's theta: q = q_hover (1, theta / 2) / |.| (simulator/flights.state_of)."""
    dq = sp.Matrix([1, *(a / 2 for a in theta)])
    return flight.quaternion_product(q_hover, dq / sp.sqrt(sum(c**2 for c in dq)))


@lru_cache(maxsize=None)
def error_maps(q_hover: tuple) -> tuple[sp.Matrix, sp.Matrix]:
    """(G, H): dx/de (13 x 12) of x = state_of(e) and de/dx (12 x 13) of e = error_state(x), at hover,
    exact: q = attitude_of(q_hover, dtheta) and dtheta = 2 vec(q_hover* q / |q|)."""
    th = sp.symbols("theta_1:4", real=True)
    q = attitude_of(q_hover, th)
    dqdth = q.jacobian(th).subs({a: 0 for a in th}).applyfunc(sp.nsimplify)
    G = sp.zeros(13, 12)
    G[0:6, 0:6] = sp.eye(6)
    G[6:10, 6:9] = dqdth
    G[10:13, 9:12] = sp.eye(3)
    qs = sp.Matrix(flight.QUATERNION)
    conj = [q_hover[0], -q_hover[1], -q_hover[2], -q_hover[3]]
    rel = flight.quaternion_product(conj, qs / sp.sqrt(sum(c**2 for c in qs)))
    dthdq = (2 * rel[1:4, 0]).jacobian(qs).subs(dict(zip(flight.QUATERNION, q_hover))).applyfunc(sp.simplify)
    H = sp.zeros(12, 13)
    H[0:6, 0:6] = sp.eye(6)
    H[6:9, 6:10] = dthdq
    H[9:12, 10:13] = sp.eye(3)
    return G, H


def at_hover(rhs: sp.Matrix, inputs, u_hover, q_hover) -> tuple[sp.Matrix, sp.Matrix]:
    """(A, B) of de/dt = A e + B du at rest at the hover attitude q_hover and the inputs u_hover, exact:
    H (d f / dx) G and H (d f / du), in whatever rhs and u_hover leave free (each entry over a common
    denominator: a fraction of the terms and far cheaper than simplify)."""
    x = sp.Matrix(flight.STATE)
    at = dict(zip(flight.STATE, [0] * 6 + list(q_hover) + [0] * 3))
    at.update(dict(zip(inputs, u_hover)))
    G, H = error_maps(tuple(q_hover))
    Ax = rhs.jacobian(x).xreplace(at)
    Bu = rhs.jacobian(sp.Matrix(inputs)).xreplace(at)
    return (H * Ax * G).applyfunc(sp.together), (H * Bu).applyfunc(sp.together)


def linearised(plant: Plant) -> tuple[sp.Matrix, sp.Matrix]:
    """(A, B) of de/dt = A e + B w at hover, exact: `at_hover`'s, B through the allocation M."""
    A, Bu = at_hover(plant.rhs, plant.inputs, plant.u_hover, plant.q_hover)
    return A, Bu * plant.allocation


def _diag(values) -> mpmath.matrix:
    d = mpmath.zeros(len(values))
    for i, v in enumerate(values):
        d[i, i] = v
    return d


def controllable_subspace(A: mpmath.matrix, B: mpmath.matrix) -> tuple[int, mpmath.matrix, mpmath.matrix]:
    """(rank, orthonormal basis of the controllable subspace, of its complement) from the SVD of
    [B, AB, ..., A^(n-1) B], each block scaled to norm 1 (A^k B grows like |A|^k)."""
    n = A.rows
    blocks, Ak_B = [], B
    for _ in range(n):
        blocks.append(Ak_B / max(mpmath.mnorm(Ak_B, "F"), mpmath.mpf(10) ** -300))
        Ak_B = A * Ak_B
    C = mpmath.matrix(n, n * B.cols)
    for k, b in enumerate(blocks):
        for i in range(n):
            for j in range(B.cols):
                C[i, k * B.cols + j] = b[i, j]
    U, S, _ = mpmath.svd_r(C)
    rank = sum(1 for s in S if s > S[0] * RANK_TOLERANCE)
    return rank, U[:, 0:rank], U[:, rank:n] if rank < n else mpmath.matrix(n, 0)


def care(A: mpmath.matrix, B: mpmath.matrix) -> mpmath.matrix:
    """P of A'P + PA - P B B' P + I = 0 (Q = R = I), stabilising: by the sign function of the Hamiltonian
    H = [[A, -BB'], [-I, -A']] (Newton's iteration with determinant scaling, real arithmetic: a few times
    faster than its eigenvectors in complex), whose stable invariant subspace [I; P] solves
    [W12; W22 + I] P = -[W11 + I; W21] for W = sign(H)."""
    n = A.rows
    Z = mpmath.zeros(2 * n)
    BBt = B * B.T
    for i in range(n):
        for j in range(n):
            Z[i, j], Z[i, n + j] = A[i, j], -BBt[i, j]
            Z[n + i, j], Z[n + i, n + j] = (-1 if i == j else 0), -A[j, i]
    tolerance = mpmath.mpf(10) ** (-(mpmath.mp.dps - 10))
    for _ in range(200):
        scale = abs(mpmath.det(Z)) ** (mpmath.mpf(-1) / (2 * n))
        nxt = (Z * scale + mpmath.inverse(Z) / scale) / 2
        done = mpmath.mnorm(nxt - Z, 1) <= tolerance * mpmath.mnorm(Z, 1)
        Z = nxt
        if done:
            break
    else:
        raise ValueError("the sign function of the Hamiltonian did not converge: no stabilising solution")
    lhs = mpmath.matrix(2 * n, n)
    rhs = mpmath.matrix(2 * n, n)
    for i in range(n):
        for j in range(n):
            lhs[i, j], lhs[n + i, j] = Z[i, n + j], Z[n + i, n + j] + (1 if i == j else 0)
            rhs[i, j], rhs[n + i, j] = -(Z[i, j] + (1 if i == j else 0)), -Z[n + i, j]
    P = mpmath.inverse(lhs.T * lhs) * (lhs.T * rhs)  # the normal equations: lhs has full column rank
    return mpmath.matrix([[(P[i, j] + P[j, i]) / 2 for j in range(n)] for i in range(n)])


def design(plant: Plant, weights: dict) -> Design:
    """The LQR of `plant` with the vehicle file's Bryson scales (`weights`: "state" 12, "integral" 1,
    "input" one per virtual input), on the controllable subspace of the system with integral action."""
    with mpmath.workdps(DIGITS):
        A_exact, B_exact = linearised(plant)
        A, B = _mp(A_exact), _mp(B_exact)
        nw = B.cols
        Aa = mpmath.zeros(15)
        Ba = mpmath.zeros(15, nw)
        for i in range(12):
            for j in range(12):
                Aa[i, j] = A[i, j]
            for j in range(nw):
                Ba[i, j] = B[i, j]
        for i in range(3):
            Aa[12 + i, i] = 1
        S = _diag([mpmath.mpf(float(v)) for v in [*weights["state"], *(tuple(weights["integral"]) * 3)]])
        D = _diag([mpmath.mpf(float(v)) for v in weights["input"]])
        Si = mpmath.inverse(S)
        As, Bs = Si * Aa * S, Si * Ba * D
        rank, _, V_unc = controllable_subspace(Si[0:12, 0:12] * A * S[0:12, 0:12], Si[0:12, 0:12] * B * D)
        _, Vc, _ = controllable_subspace(As, Bs)
        Ac, Bc = Vc.T * As * Vc, Vc.T * Bs
        P = care(Ac, Bc)
        I = mpmath.eye(Ac.rows)
        residual = mpmath.mnorm(Ac.T * P + P * Ac - P * Bc * Bc.T * P + I, "F") / mpmath.mnorm(I, "F")
        Ks = Bc.T * P * Vc.T
        K = D * Ks * Si
        largest = max(abs(K[i, j]) for i in range(K.rows) for j in range(K.cols))
        for i in range(K.rows):
            for j in range(K.cols):
                if abs(K[i, j]) < largest * ZERO:
                    K[i, j] = 0
        M = _mp(plant.allocation)
        poles = mpmath.eig(Ac - Bc * Bc.T * P)[0]
        held = sorted({i for c in range(V_unc.cols) for i in range(12) if abs(V_unc[i, c]) > mpmath.mpf("1e-3")})
        return Design(A, B, K, M * K, rank, tuple(held),
                      tuple(sorted(poles, key=lambda p: (abs(p), mpmath.re(p), mpmath.im(p)))), residual)


@dataclass(frozen=True)
class VehicleDesign:
    """One vehicle file's hover controller as designed: what every backend prints of it."""
    key: str  # the vehicle file's stem
    vehicle: object  # runtime.vehicle_files.VehicleFile
    flight: object  # its model's runtime.flight_description.FlightDescription
    plant: Plant
    design: Design

    @property
    def paper(self) -> str:
        return self.vehicle.paper


_DESIGNS: dict = {}


def designs(vehicles: dict) -> list[VehicleDesign]:
    """The design of every vehicle file (by key) whose model hovers and declares its plant ("hover_plant"),
    each designed once per process (the C, CasADi and the report all read it)."""
    from flapsym.runtime.models import model
    from flapsym.runtime.vehicle_files import hover_weights

    out = []
    for key, v in sorted(vehicles.items()):
        m = model(v.paper)
        if m.flight is None or not m.flight.hovers or not m.has("hover_plant"):
            continue
        memo = (v.paper, v.file, tuple(sorted(v.values.items())))
        if memo not in _DESIGNS:
            plant = m.load("hover_plant")(v)
            _DESIGNS[memo] = (plant, design(plant, hover_weights(v, m.flight.virtual_inputs)))
        out.append(VehicleDesign(key, v, m.flight, *_DESIGNS[memo]))
    return out


def upper_poles(d: Design) -> list[tuple[mpmath.mpf, mpmath.mpf]]:
    """(real, imaginary part) of each closed-loop pole with imaginary part >= 0 (a conjugate pair once), a
    real pole's round-off imaginary part as 0, by modulus."""
    out = []
    for p in d.poles:
        im = mpmath.im(p) if abs(mpmath.im(p)) >= abs(p) * ZERO else mpmath.mpf(0)
        if im >= 0:
            out.append((mpmath.re(p), im))
    return out


def doubles(m: mpmath.matrix) -> list[list[float]]:
    """An mpmath matrix as the doubles nearest its entries (each rounded once, from DIGITS digits)."""
    return [[float(m[i, j]) for j in range(m.cols)] for i in range(m.rows)]


# ------------------------------------------------------------------ the linearisation as an export

ERROR_STATE = (("p_x", "m"), ("p_y", "m"), ("p_z", "m"), ("v_x", "m/s"), ("v_y", "m/s"), ("v_z", "m/s"),
               ("theta_x", "rad"), ("theta_y", "rad"), ("theta_z", "rad"),
               ("omega_x", "rad/s"), ("omega_y", "rad/s"), ("omega_z", "rad/s"))
_RATE = {"m": "m/s", "m/s": "m/s^2", "rad": "rad/s", "rad/s": "rad/s^2"}
LINEARISATION_NOTES = (
    "Error state e = (p, v, theta, omega^b): position and velocity (fixed frame), theta = 2 vec(q_hover* q) "
    "(body axes, rad; q = q_hover (1, theta/2)/|.| to first order) and the body rates: the coordinates "
    "the hover controller is designed in. A is d(de/dt)/de, B is d(de/dt)/du, at rest at the hover "
    "attitude and the trim the function computes from p and body (an equilibrium of the averaged "
    "dynamics).",)


def linearisation_outputs(rhs, inputs, u_hover, q_hover, input_components) -> tuple:
    """The declared outputs A (12 x 12) and B (12 x len(inputs)) of `at_hover` for a model's export;
    rhs and u_hover are builders (called once, when a backend first asks)."""
    from .exports import Component, Output

    @lru_cache(maxsize=None)
    def both():
        return at_hover(rhs(), inputs, u_hover(), q_hover)

    states = tuple(Component(n, u) for n, u in ERROR_STATE)
    rates = tuple(Component(f"d{n}", _RATE[u]) for n, u in ERROR_STATE)
    return (Output("A_hover", lambda: both()[0], "d(de/dt)/de at hover, 12 x 12 row-major", rates, states),
            Output("B_hover", lambda: both()[1], f"d(de/dt)/du at hover, 12 x {len(inputs)} row-major", rates,
                   tuple(input_components)))


def linearisation_error(rhs: sp.Matrix, inputs, u_hover, q_hover, A: sp.Matrix, B: sp.Matrix, point: dict,
                        digits: int = 40) -> float:
    """The largest difference of A and B from central differences of H f(x(e), u) at hover (f the averaged
    dx/dt, x(e) the error state's map, H its inverse's Jacobian, at `point`: symbol -> number), relative to
    each matrix's largest entry; in mpmath at `digits` digits, steps of 10^-(digits/3) of each
    coordinate's scale (truncation and round-off both far below 1e-20)."""
    with mpmath.workdps(digits):
        e, du = sp.symbols("e_0:12", real=True), sp.symbols("du_0:%d" % len(inputs), real=True)
        x = list(e[0:6]) + list(attitude_of(q_hover, e[6:9])) + list(e[9:12])
        _, H = error_maps(tuple(q_hover))
        numbers = {k: sp.Float(v, digits) for k, v in point.items()}
        rate = (H * rhs.xreplace(dict(zip(flight.STATE, x)))
                .xreplace({i: sp.sympify(u).xreplace(numbers) + d for i, u, d in zip(inputs, u_hover, du)})
                .xreplace(numbers))
        f = sp.lambdify([e, du], list(rate), "mpmath")
        A_n = _mp(A.xreplace(numbers))
        B_n = _mp(B.xreplace(numbers))
        zero_e, zero_u = [mpmath.mpf(0)] * 12, [mpmath.mpf(0)] * len(inputs)
        u_sizes = [max(abs(mpmath.mpf(str(sp.N(sp.sympify(u).xreplace(numbers), digits)))), 1) for u in u_hover]
        worst = mpmath.mpf(0)
        for exact, sizes, call in ((A_n, [1] * 12, lambda v: f(v, zero_u)), (B_n, u_sizes, lambda v: f(zero_e, v))):
            n = len(sizes)
            scale = max(max(abs(exact[i, j]) for i in range(12) for j in range(n)), mpmath.mpf(10) ** -digits)
            for j in range(n):
                h = sizes[j] * mpmath.mpf(10) ** (-digits // 3)
                plus = [h if k == j else 0 for k in range(n)]
                minus = [-h if k == j else 0 for k in range(n)]
                column = [(a - b) / (2 * h) for a, b in zip(call(plus), call(minus))]
                worst = max(worst, max(abs(column[i] - exact[i, j]) for i in range(12)) / scale)
        return float(worst)


def linearisation_entry(export, rhs, inputs, u_hover, q_hover, point: dict, hover: str):
    """The catalogue entry of a model's hover_linearisation export: A and B against central differences
    of the averaged dynamics at a random admissible vehicle (`point`), `hover` saying where it is taken."""
    from .catalogue import QUADRATURE_TOLERANCE, Check, Entry, measured_text

    A, B = export.output("A_hover").values(), export.output("B_hover").values()
    err = linearisation_error(rhs, inputs, u_hover, q_hover, A, B, point)
    return Entry("hover_linearisation", "The averaged dynamics linearised at hover (A and B)", "definition",
                 derived=A, checks=[Check(
                     "A and B equal central differences of the averaged de/dt = H f(x(e), u) at hover, at a random "
                     "admissible vehicle (p and body)", err <= QUADRATURE_TOLERANCE,
                     f"mpmath at 40 digits, steps of 1e-13 of each coordinate's size; relative to each matrix's "
                     f"largest entry, within {QUADRATURE_TOLERANCE:.0e}", measured_text(err))],
                 note="Not in the paper. de/dt = A e + B du of the averaged flight dynamics about hover (" + hover
                      + "), e = (p, v, theta, omega^b) with theta = 2 vec(q_hover* q): the coordinates the hover "
                      "controller is designed in. A (A_hover of the export) is shown; B_hover is the export's.")
