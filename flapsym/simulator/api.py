"""`flapsym.simulate`: fly a model's generated functions from Python and get the time histories back.

``simulate(paper, "hover", ...)`` flies one hover flight, by the simulator's LQR (hover.py) or by a
controller of one's own (user_controller.py), from an initial error, with the force constants off by
given errors or both drawn from a seed as the batch draws them; ``simulate(paper, "open-loop", ...)``
is the open-loop measurement `flapsym simulate --scenario open-loop` makes (open_loop.py). Either
returns a `Simulation`: its histories as arrays with named columns and units, its summary, and save()
to NPZ or CSV. ``hover_design(paper, ...)`` gives what a controller of one's own may build on: the hover
trim, the LQR's gain and the allocation. Nothing here flies differently from the command: the LQR's
flight is `flights.Flight`'s, and its numbers are the command's.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from . import arguments
from .craft import Craft, craft as craft_of
from .flights import Flight, fly_all
from .histories import History, declared_columns, factor_label, of_flight, of_open_loop, save
from .hover import PERTURBATIONS, batch_draw, design, summary as hover_summary
from .integrate import TOLERANCE

SCENARIOS = ("hover", "open-loop")
DEFAULT_WINGBEATS = {"hover": 150, "open-loop": 20}  # as `flapsym simulate`'s
HOVER_ONLY = ("controller", "weights", "initial_error", "seed", "force_constant_errors", "sample_rate")


@dataclass(frozen=True)
class HoverDesign:
    """The vehicle at hover and the simulator's LQR: u = u_hover + allocation w, w = -gain (e, z) with e
    the error state (12) and z the integral of the position error (3); `inputs` the (name, unit) of each
    entry of u, `wings` which entries each wing's wingbeat start sets."""
    u_hover: np.ndarray
    period: float  # the wingbeat period at hover, s
    gain: np.ndarray  # n_w x 15
    allocation: np.ndarray  # n_u x n_w
    poles: np.ndarray  # the averaged closed loop's, rad/s
    inputs: tuple[tuple[str, str], ...]
    wings: tuple[tuple[int, ...], ...]


@dataclass
class Simulation:
    """What simulate() flew: `summary` (a dict, JSON-ready), `histories` (a list of
    flapsym.simulator.histories.History: one for hover, one per period for open loop, the nominal first)
    and, for hover, `design` (a HoverDesign). The first history's arrays are attributes too:

    - ``time`` (n,), s: every sample of the integration, t = 0 first;
    - ``state`` (n, 13): the state x as flight_dynamics takes it (position, velocity, quaternion body to
      fixed, body rates);
    - hover: ``error`` (n, 12), the error state about hover (m, m/s, rad, rad/s); ``inputs`` (n, n_u),
      the inputs in force from each sample on; ``starts`` (m,), the wingbeat starts, s; ``start_index``
      (m,), the sample at each; ``estimate`` (m, 12), the averaged error state the feedback read there;
      ``integral`` (m, 3), the integral it read, m s; ``limited`` (m, 1), whether the actuators limited
      the inputs it set;
    - open loop: ``averaged`` and ``transformed`` (n, 13), the averaged model from the same start and
      from the transformed one.

    ``columns[name]`` gives each array's (column name, unit)."""
    paper: str
    vehicle: str
    scenario: str
    summary: dict
    histories: list[History]
    design: HoverDesign | None = None

    @property
    def columns(self) -> dict[str, tuple[tuple[str, str], ...]]:
        return self.histories[0].columns

    def __getattr__(self, name: str):
        if name.startswith("_") or name == "histories":  # not there yet (a copy or unpickling)
            raise AttributeError(name)
        arrays = self.histories[0].arrays()
        if name not in arrays:
            raise AttributeError(f"a {self.scenario} Simulation has no {name!r}; its arrays: {', '.join(arrays)}")
        return arrays[name]

    def save(self, path) -> Path:
        """Write the histories and the summary to `path`: NPZ (.npz) or CSV (.csv, the histories only),
        whole or not at all (histories.save)."""
        return save(path, self.histories, self.summary)


def hover_design(paper: str, vehicle=None, functions=None, weights=None) -> HoverDesign:
    """The hover trim and the simulator's LQR of `paper`'s vehicle (the model's own file if None, a
    path or a flapsym.Vehicle), on the generated functions in `functions` (default: generated/casadi),
    with `weights` overriding the vehicle file's (see simulate)."""
    c, file = _craft(paper, "hover", vehicle, functions)
    tuned, Q, R = arguments.weights(c, file, weights)
    return _design(c, design(tuned, Q, R))


def simulate(paper: str, scenario: str = "hover", *, vehicle=None, functions=None, wingbeats: int | None = None,
             controller: Callable | None = None, weights=None, initial_error=None, seed: int | None = None,
             force_constant_errors=None, sample_rate: float | None = None) -> Simulation:
    """Fly `paper`'s vehicle on its generated functions and return the histories and the summary.

    Parameters
    ----------
    paper : str
        A registered model the simulator flies (``flapsym simulate --help`` lists them).
    scenario : str
        ``"hover"``: one flight under feedback; ``"open-loop"``: the instantaneous against the averaged
        model at T, T/2, T/4, T/8, as ``flapsym simulate --scenario open-loop`` flies them.
    vehicle : None, path or flapsym.Vehicle
        The vehicle file (None: the model's own).
    functions : None or path
        The directory of generated CasADi functions (None: generated/casadi, or the copy installed with
        flapsym), with the declaration beside it (``../python/<paper>.json``).
    wingbeats : int
        The run's length in nominal wingbeats, 1 to 10000 (None: hover 150, open loop 20).
    controller : None or callable
        Hover only. None: the simulator's LQR. A callable ``controller(t, estimate, integral, starting)``
        returning the inputs u, called at each wingbeat start (flapsym.simulator.user_controller says
        what each argument is).
    weights : None or mapping
        Hover only: the vehicle file's Bryson scales of the LQR overridden by their keys
        (``hover_position_error``, ..., ``hover_input_<w>``), or ``"Q"`` (15 x 15: the error state, then
        the integral) and ``"R"`` (per virtual input) in their place. The summary's convergence is
        judged on the vehicle file's own state scales whatever the weights.
    initial_error : None or array of 12
        Hover only: the error state at t = 0 (position, velocity, attitude as a rotation vector, rate;
        m, m/s, rad, rad/s). None: the command's first nominal perturbation (hover.PERTURBATIONS[0]).
    seed : None or int
        Hover only: draw the initial error and the force constants' errors as the command's batch draws
        its first member with this seed (the command's batch is seed 2003); an initial_error or
        force_constant_errors given as well takes the place of its draw.
    force_constant_errors : None, float or array
        Hover only: the relative errors of the force constants, which the design ignores (one for all,
        or one per constant; each within (-1, 1)). None: none.
    sample_rate : None or float
        Hover only, Hz: the feedback's estimate integrated over samples at k / sample_rate (None: over
        the integration's own intervals).

    Returns
    -------
    Simulation
        A diverged flight (a state left its envelope) returns what it flew, its summary's
        ``"diverged"`` the reason (None otherwise).

    Raises
    ------
    ValueError
        A bad argument, named with what is allowed; a controller's answer of the wrong length, not
        finite or outside the declared domains, named by its field and range.
    """
    if scenario not in SCENARIOS:
        raise ValueError(f"scenario must be one of {', '.join(SCENARIOS)}, got {scenario!r}")
    n = arguments.count("wingbeats", DEFAULT_WINGBEATS[scenario] if wingbeats is None else wingbeats,
                        *arguments.WINGBEATS)
    if scenario == "open-loop":
        given = [k for k, v in zip(HOVER_ONLY, (controller, weights, initial_error, seed, force_constant_errors,
                                                sample_rate)) if v is not None]
        if given:
            raise ValueError(f"{', '.join(given)}: for scenario 'hover' only")
        c, _ = _craft(paper, scenario, vehicle, functions)
        return _open_loop(c, n)
    c, file = _craft(paper, scenario, vehicle, functions)
    tuned, Q, R = arguments.weights(c, file, weights)
    controller = arguments.controller(controller)
    rate = arguments.sample_rate(sample_rate)
    seed = arguments.seed(seed)
    e0, scales = np.asarray(PERTURBATIONS[0], float), np.ones(len(c.force_constants))
    if seed is not None:
        e0, scales = batch_draw(np.random.default_rng(seed), len(c.force_constants))
    if initial_error is not None:
        e0 = arguments.initial_error(initial_error)
    if force_constant_errors is not None:
        scales = arguments.force_scales(c, force_constant_errors)
    figures = {"paper": c.paper, "vehicle": c.name, "scenario": "hover",
               "controller": "the simulator's LQR (flapsym/simulator/hover.py)" if controller is None
               else f"your own ({getattr(controller, '__name__', type(controller).__name__)})",
               "period_s": c.period, "wingbeats": n, "seed": seed, "sample_rate_hz": rate,
               "initial_error": e0.tolist(), "force_scale": np.asarray(scales, float).tolist()}
    return _hover(c, design(tuned, Q, R), e0, n, scales, rate, controller, figures)


def _hover(c: Craft, d, e0, n: int, scales, rate, controller, figures: dict) -> Simulation:
    """One hover flight, by the design's LQR or by `controller`, with its summary and histories."""
    if controller is None:
        flight = Flight(c, d, e0, n, scales, sample_rate=rate)
    else:
        from .user_controller import UserFlight

        flight = UserFlight(c, d, e0, n, scales, sample_rate=rate, controller=controller)
    fly_all([flight])
    if flight.failure:
        figures.update(converged=False, diverged=flight.failure, flown_s=float(flight.t))
    else:
        figures.update(hover_summary(*flight.record(), c.period, state_scale=c.weights["state"]), diverged=None)
    history = of_flight(flight, attributes={"period_s": c.period, "initial_error": figures["initial_error"],
                                            "force_scale": figures["force_scale"]})
    return Simulation(c.paper, c.name, "hover", figures, [history], _design(c, d))


def _craft(paper, scenario: str, vehicle, functions) -> tuple[Craft, object]:
    arguments.model(paper, scenario)
    file = arguments.vehicle(paper, vehicle)
    return craft_of(paper, file, arguments.functions(functions)), file


def _design(c: Craft, d) -> HoverDesign:
    return HoverDesign(c.u_hover.copy(), c.period, d.K, d.M, d.poles, declared_columns(c)["inputs"], c.wings)


def _open_loop(c: Craft, wingbeats: int) -> Simulation:
    from .open_loop import FACTORS, measure

    m = measure(c, wingbeats=wingbeats)
    return Simulation(c.paper, c.name, "open-loop", open_loop_summary(c, m), open_loop_histories(c, m, FACTORS))


def open_loop_histories(c: Craft, m: dict, factors) -> list[History]:
    """Each open-loop run's histories (m: open_loop.measure's, flown at `factors`), labelled by period."""
    return [of_open_loop(c, run, factor_label(k), {"factor": k, "inputs": c.scaled(k).inputs(m["inputs_offset"]).tolist()})
            for k, run in zip(factors, m["runs"])]


def open_loop_summary(c: Craft, m: dict) -> dict:
    """The open-loop measurement's figures as `flapsym simulate --json` writes them (but the time taken)."""
    return {
        "paper": c.paper, "vehicle": c.name, "scenario": "open-loop",
        "integrator": {"method": "CasADi CVODES (Adams) between consecutive kinks", "tolerance": TOLERANCE},
        "periods_s": m["periods_s"], "duration_s": m["duration_s"], "wingbeats_at_nominal": m["wingbeats_at_nominal"],
        "inputs_offset": m["inputs_offset"],
        "measures": {k: {**v, "within_0_2": abs(v["fitted_order"] - v["predicted_order"]) <= 0.2}
                     for k, v in m["measures"].items()},
    }
