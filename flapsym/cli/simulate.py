"""`flapsym simulate`: fly a vehicle on the generated functions and report what averaging predicts.

Exit codes: 0 ok; 1 the run diverged (a state left its envelope or became non-finite: it says when and
why, and writes no figure); 2 bad input (paper, scenario, vehicle file, a non-positive wingbeat count).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from flapsym.runtime import locations, models

SCENARIOS = ("open-loop", "hover")


def _count(option: str, high: int, low: int = 1):
    """The argparse type of a whole-number option from low to high; its errors name the option and range."""
    def parse(text: str) -> int:
        import argparse

        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} must be a whole number, got {text!r}; allowed {low} to {high}") from None
        if not low <= n <= high:
            raise argparse.ArgumentTypeError(f"{option} must be between {low} and {high}, got {n}")
        return n
    return parse


CONTROLLERS = ("python", "generated", "cortex-m4")
DEFAULT_SAMPLE_RATE = 2000.0  # Hz: an IMU rate, some 15 to 35 samples a wingbeat of the shipped vehicles


def _rate(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--sample-rate must be a number of Hz, got {text!r}") from None
    if not (math.isfinite(value) and 10.0 <= value <= 1e6):
        raise argparse.ArgumentTypeError(f"--sample-rate must be within [10, 1e6] Hz, got {text}")
    return value


def add_parser(sub) -> None:
    s = sub.add_parser("simulate", help="fly a vehicle on the generated dynamics: instantaneous against averaged")
    s.add_argument("--paper", required=True, choices=models.flying())
    s.add_argument("--scenario", required=True, choices=SCENARIOS)
    s.add_argument("--vehicle", metavar="FILE", help="vehicle file (default: the model's own, "
                   + ", ".join(f"{n}: {locations.shown(models.model(n).default_vehicle)}" for n in models.flying()) + ")")
    s.add_argument("--functions", metavar="DIR",
                   help="the generated CasADi functions to fly (default: the checkout's generated/casadi, or the "
                        "copy installed with flapsym; a model of your own: its `regenerate --output` tree's casadi/)")
    s.add_argument("--wingbeats", type=_count("--wingbeats", 10000), default=None, metavar="N",
                   help="run length in wingbeats at the nominal period (default: open loop 20, hover 150)")
    s.add_argument("--batch", type=_count("--batch", 10000, low=0), default=100, metavar="N",
                   help="hover: random perturbations with +-10 %% force-constant errors (default 100; 0 skips the batch)")
    s.add_argument("--jobs", type=_count("--jobs", 64), default=1, metavar="N",
                   help="hover: processes flying its two groups of flights (the nominal ones, the batch) at "
                        "once (default 1; 2 shortens the wall time where two cores are free; the figures "
                        "are the same for any N)")
    s.add_argument("--controller", choices=CONTROLLERS, default="python",
                   help="hover: the feedback flown: the simulator's own (python, default), the generated C "
                        "controller of the vehicle (generated: generated/c/src/<vehicle>_hover.c through the "
                        "Python API), at the nominal period only, or that C built for the Cortex-M4 (float, -Os) "
                        "running in QEMU against the same on the host (cortex-m4: the first perturbation, "
                        "no batch; needs cmake, arm-none-eabi-gcc, qemu-system-arm)")
    s.add_argument("--sample-rate", type=_rate, default=None, metavar="HZ",
                   help="hover: the rate at which the controller is fed samples of the state (default with "
                        f"--controller generated: {DEFAULT_SAMPLE_RATE:g} Hz; python: at the kinks)")
    s.add_argument("--json", metavar="FILE", help="write the figures as JSON")
    s.add_argument("--plots", metavar="DIR", help="write the figures' plots (PNG) into DIR")
    s.add_argument("--output-histories", metavar="FILE",
                   help="write the flights' time histories to FILE, NPZ (.npz, with the figures) or CSV (.csv): "
                        "open loop each period's run, hover each nominal flight (not the batch's); whole or "
                        "not at all")
    s.add_argument("--quiet", action="store_true")
    s.set_defaults(func=cmd_simulate)


def vehicle_of(args, command: str):
    """The vehicle file of --vehicle (the model's own by default) and its path, or None having said why
    (unreadable, or another model's) on stderr."""
    from flapsym.runtime.vehicle_files import VehicleError, load

    path = Path(args.vehicle) if args.vehicle else models.model(args.paper).default_vehicle
    try:
        vehicle = load(path)
    except VehicleError as exc:
        print(f"flapsym {command}: {exc}", file=sys.stderr)
        return None, path
    if vehicle.paper != args.paper:
        print(f"flapsym {command}: {path}: key 'paper' is {vehicle.paper!r}, but --paper is {args.paper!r}",
              file=sys.stderr)
        return None, path
    return vehicle, path


def cmd_simulate(args) -> int:
    from flapsym.simulator.craft import FlightError, craft

    vehicle, path = vehicle_of(args, "simulate")
    if vehicle is None:
        return 2
    args.vehicle_stem = path.stem  # the --plots files' names
    if args.output_histories:
        from flapsym.simulator.histories import check_path

        if args.controller == "cortex-m4" and args.scenario == "hover":
            print("flapsym simulate: --output-histories: not with --controller cortex-m4 (its flights are "
                  "compared, not kept)", file=sys.stderr)
            return 2
        try:
            check_path(Path(args.output_histories))
        except ValueError as exc:
            print(f"flapsym simulate: --output-histories: {exc}", file=sys.stderr)
            return 2
    started = time.perf_counter()
    try:
        if args.scenario == "hover" and not models.model(args.paper).flight.hovers:
            print(f"flapsym simulate: model {args.paper} gives no allocation for a hover controller; it flies "
                  "--scenario open-loop only", file=sys.stderr)
            return 2
        if args.functions and not Path(args.functions).is_dir():
            print(f"flapsym simulate: --functions {args.functions}: no such directory", file=sys.stderr)
            return 2
        if args.scenario == "hover" and args.controller != "python":
            _generated_controller(args)  # the vehicle's generated controller exists, before anything is flown
        c = craft(args.paper, vehicle, args.functions)
        if args.scenario == "open-loop":
            result = _open_loop(c, args)
        elif args.controller == "cortex-m4":
            result = _processor(c, args)
        else:
            result = _hover(c, args)
    except FlightError as exc:
        print(f"flapsym simulate: the run diverged: {exc}", file=sys.stderr)
        return 1
    except GeneratedControllerMissing as exc:
        print(f"flapsym simulate: --controller generated: {exc}", file=sys.stderr)
        return 2
    histories = result.pop("histories", None)
    result["elapsed_s"] = round(time.perf_counter() - started, 2)
    if not args.quiet:
        if args.scenario == "open-loop":
            _print(result)
        elif args.controller == "cortex-m4":
            _print_processor(result)
        else:
            _print_hover(result)
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    if args.output_histories:
        from flapsym.simulator.histories import save

        save(Path(args.output_histories), histories, result)
    return 0


def _open_loop(c, args) -> dict:
    from flapsym.simulator.open_loop import FACTORS, measure

    def progress_factory():
        if args.quiet:
            return None, None
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        bar = Progress(TextColumn("open loop, T x {task.fields[k]}"), BarColumn(), TimeElapsedColumn(),
                       console=Console(stderr=True))
        task = bar.add_task("", total=len(FACTORS), k=FACTORS[0])
        return bar, lambda k: bar.update(task, advance=1, k=k)

    bar, step = progress_factory()
    if bar:
        bar.start()
    try:
        m = measure(c, wingbeats=args.wingbeats or 20, progress=step)
    finally:
        if bar:
            bar.stop()
    if args.plots:
        from flapsym.simulator.plots import open_loop_plots

        open_loop_plots(Path(args.plots), c, m, args.vehicle_stem)
    from flapsym.simulator.api import open_loop_histories, open_loop_summary

    result = open_loop_summary(c, m)
    if args.output_histories:
        result["histories"] = open_loop_histories(c, m, FACTORS)
    return result


def _print(result: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    periods = result["periods_s"]
    table = Table(title=f"{result['paper']} ({result['vehicle']}), open loop over {result['duration_s'] * 1e3:.1f} ms: "
                        "instantaneous against averaged")
    table.add_column("deviation")
    for T in periods:
        table.add_column(f"T = {T * 1e3:.3g} ms", justify="right")
    table.add_column("order (fitted)", justify="right")
    table.add_column("order (predicted)", justify="right")
    units = {"position": "m", "velocity": "m/s", "attitude": "rad", "rate": "rad/s"}
    for name, v in result["measures"].items():
        q = name.split("_")[0]
        table.add_row(f"{name.replace('_', ' ')} [{units[q]}]", *[f"{x:.3e}" for x in v["values"]],
                      f"{v['fitted_order']:.2f}", str(v["predicted_order"]))
    console = Console(width=140)
    console.print(table)
    console.print(f"integrator: {result['integrator']['method']}, tolerance {result['integrator']['tolerance']:g}; "
                  f"{result['elapsed_s']} s", highlight=False)


def _hover(c, args) -> dict:
    from flapsym.simulator.hover import measure
    from flapsym.simulator.integrate import TOLERANCE

    bar = None
    if not args.quiet:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        bar = Progress(TextColumn("hover: {task.fields[what]}"), BarColumn(), TimeElapsedColumn(),
                       console=Console(stderr=True))
        task = bar.add_task("", total=1.0, what="")
        bar.start()
    try:
        progress = None if bar is None else (lambda what, done: bar.update(task, completed=done, what=what))
        controller, rate = None, args.sample_rate
        if args.controller == "generated":
            controller, rate = _generated_controller(args), rate or DEFAULT_SAMPLE_RATE
        m = measure(c, wingbeats=args.wingbeats or 150, batch=args.batch, progress=progress,
                    jobs=args.jobs, controller=controller, sample_rate=rate, histories=bool(args.output_histories))
    finally:
        if bar:
            bar.stop()
    for n in m["nominal"]:
        for v in n["orders"].values():
            v["within_0_2"] = abs(v["fitted_order"] - v["predicted_order"]) <= 0.2
    if args.plots:
        from flapsym.simulator.plots import hover_plots

        hover_plots(Path(args.plots), c, args.wingbeats or 150, args.vehicle_stem)
    return {"paper": c.paper, "vehicle": c.name, "scenario": "hover",
            "controller": {"python": "the simulator's own (flapsym/simulator/hover.py)",
                           "generated": f"the generated C, flapsym_{_key(args)}_hover (double, the Python API)"}
            [args.controller], "sample_rate_hz": rate,
            "integrator": {"method": "CasADi CVODES (Adams) between consecutive kinks, each group's n flights "
                                     "as one system at tolerance / sqrt(n) (each flight's local error test "
                                     "at least as strict as alone)", "tolerance": TOLERANCE},
            **m}


class GeneratedControllerMissing(ValueError):
    pass


def _key(args) -> str:
    """The vehicle's key: its file's stem (the C prefix of its folded library and controller)."""
    return (Path(args.vehicle) if args.vehicle else models.model(args.paper).default_vehicle).stem


def _generated_controller(args):
    """A function giving a new generated controller of the vehicle (ValueError if none was generated)."""
    from flapsym.runtime.hover_controller import HoverController, declaration

    tree = Path(args.functions).parent if args.functions else None
    key = _key(args)
    try:
        declaration(key, tree)
    except ValueError as exc:
        raise GeneratedControllerMissing(str(exc)) from None
    return lambda: HoverController(key, tree)


def _processor(c, args) -> dict:
    """The hover flown with the generated controller on the Cortex-M4 in QEMU and in double on the host."""
    from flapsym.runtime.hover_controller import HoverController
    from flapsym.simulator.hover_on_processor import fly
    from flapsym.simulator.processor_in_loop import MissingTool, build_firmware

    tree = Path(args.functions).parent if args.functions else None
    key = _key(args)
    rate = args.sample_rate or DEFAULT_SAMPLE_RATE
    try:
        firmware = build_firmware(locations.cache_root() / "firmware" / key, key,
                                  generated_c=(tree / "c") if tree else None)
    except MissingTool as exc:
        raise GeneratedControllerMissing(f"the Cortex-M4 build needs {exc}") from None
    m = fly(c, firmware, HoverController(key, tree), args.wingbeats or c.flight.batch_wingbeats, rate)
    traces = m.pop("traces")
    if args.plots:
        from flapsym.simulator.plots import processor_plots

        processor_plots(Path(args.plots), c, traces, args.vehicle_stem)
    return {"paper": c.paper, "vehicle": c.name, "scenario": "hover", "controller":
            f"flapsym_{key}_hover on the Cortex-M4 (QEMU mps2-an386, float, -Os) against the host (double)", **m}


def _print_processor(result: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(width=140)
    console.print(f"{result['paper']} ({result['vehicle']}), hover: {result['controller']}, {result['wingbeats']} "
                  f"wingbeats, samples at {result['sample_rate_hz']:g} Hz", highlight=False)
    table = Table(title="the Cortex-M4's flight against the host's")
    for column in ("block", "largest difference", "of the host's largest error", "host's largest error"):
        table.add_column(column, justify="right")
    for block, d in result["largest_difference"].items():
        largest = result["largest_host_error"][block]
        table.add_row(block, f"{d:.3e}", f"{d / largest:.1e}", f"{largest:.3e}")
    console.print(table)
    console.print(f"converged: host {result['host']['converged']}, Cortex-M4 {result['cortex_m4']['converged']}; "
                  f"{result['updates']} updates ({result['limited_updates']} limited); controller .text "
                  f"{result['text_bytes']} B, .rodata {result['rodata_bytes']} B, worst-case stack of an update "
                  f"{result['worst_stack_bytes']} B; instructions per update {result['instructions_per_update']['mean']:.0f} "
                  f"(at most {result['instructions_per_update']['max']:.0f}), per sample "
                  f"{result['instructions_per_sample']['mean']:.0f}; {result['elapsed_s']} s", highlight=False)


def _print_hover(result: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(width=140)
    allocation = models.model(result["paper"]).flight.allocation_text
    console.print(f"{result['paper']} ({result['vehicle']}), hover: LQR on the averaged model at hover through "
                  f"{allocation}; controllability rank {result['controllability_rank']} of {result['states']} "
                  f"({result['virtual_inputs']} virtual inputs, input matrix rank {result['input_rank']}); "
                  f"uncontrollable directions: {result['uncontrollable_directions'] or 'none'} (held: "
                  f"{', '.join(result['held_states']) or 'none'}); closed-loop poles "
                  f"{result['closed_loop_poles_rad_s'][0]:.1f} to {result['closed_loop_poles_rad_s'][-1]:.1f} rad/s",
                  highlight=False)
    for k, n in enumerate(result["nominal"]):
        table = Table(title=f"perturbation {k + 1}: residual limit cycle (last 20 wingbeats)")
        table.add_column("T (ms)")
        table.add_column("converged")
        table.add_column("settling (s)", justify="right")
        blocks = list(n["runs"][0]["residual"])
        for name in blocks:
            table.add_column(name, justify="right")
        for r in n["runs"]:
            table.add_row(f"{r['period_s'] * 1e3:.3g}", str(r["converged"]), f"{r['settling_s']:.3f}",
                          *[f"{r['residual'][q]:.3e}" for q in blocks])
        if n["orders"]:  # flown at several periods
            table.add_row("order", "", "", *[f"{v['fitted_order']:.2f} (predicted {v['predicted_order']})"
                                             for v in n["orders"].values()])
        console.print(table)
    b = result["batch"]
    if not b["runs"]:
        console.print(f"batch: none flown (--batch 0); {result['elapsed_s']} s", highlight=False)
        return
    console.print(f"batch: {b['converged']} of {b['runs']} converged ({b['wingbeats']} wingbeats, force constants "
                  f"+-{b['force_constant_error'] * 100:.0f} %); worst residual "
                  + ", ".join(f"{k} {v:.3e}" for k, v in (b["worst_residual"] or {}).items())
                  + f"; {result['elapsed_s']} s", highlight=False)
