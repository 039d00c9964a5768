"""Hover with the generated controller on the Cortex-M4 (processor in the loop): the firmware built from
generated/c for the vehicle (float, -Os, firmware/cortex-m4.cmake) runs the controller in QEMU while this
process flies the vehicle on the inputs it writes back; and the same flight with the same C in double on
the host (software_in_loop), against which the processor's flight is measured.

What it reports: convergence of both, the largest difference between them per state block, the
controller's .text and .rodata on the M4 (its object in the vehicle's folded library), the worst-case
stack of an update, and the instructions per update and per sample (QEMU's instruction count).
"""
from __future__ import annotations

import numpy as np

from .craft import Craft
from .firmware_measures import section_sizes, worst_stack
from .hover import BLOCKS, PERTURBATIONS, design, summary
from .flights import fly_all
from .plots import HoverTrace
from .processor_in_loop import Firmware, ProcessorInLoop, TableController
from .software_in_loop import GeneratedFlight

SAMPLE_STATES = 13


class FirmwareController(TableController):
    """The firmware's controller with the interface of runtime.hover_controller.HoverController; each
    call one request. It keeps the instructions of every update and sample it made."""
    where = "firmware"

    def __init__(self, pil: ProcessorInLoop):
        super().__init__()
        self.pil = pil
        self.update_instructions: list[float] = []
        self.sample_instructions: list[float] = []
        self._overhead = pil.call("nop").ticks  # the timer readings and the dispatch of an empty command

    def request(self, name: str, *inputs):
        return self.pil.call(name, *inputs)

    def accepted(self, name: str, reply) -> None:
        kept = {"hover_sample": self.sample_instructions, "hover_update": self.update_instructions}.get(name)
        if kept is not None:
            kept.append((reply.ticks - self._overhead) * self.pil.resolution)


def fly(craft: Craft, firmware: Firmware, host_controller, wingbeats: int, sample_rate: float,
        e0=PERTURBATIONS[0], timeout: float = 30.0, float_build=None) -> dict:
    """The first nominal perturbation flown with the controller on the processor and on the host
    (`host_controller`: the generated C in double, a HoverController), and what the processor costs;
    "traces" the two flights for plots.processor_plots. float_build (host_controller.BuiltController in
    float), if given, is flown beside them (one integration: the same steps) and measured against the M4."""
    d = design(craft)
    e0 = np.asarray(e0, float)
    host = GeneratedFlight(craft, d, e0, wingbeats, sample_rate=sample_rate, controller=host_controller)
    built = [] if float_build is None else [GeneratedFlight(craft, d, e0, wingbeats, sample_rate=sample_rate,
                                                            controller=float_build)]
    with ProcessorInLoop(firmware, timeout=timeout) as pil:
        remote = FirmwareController(pil)
        m4 = GeneratedFlight(craft, d, e0, wingbeats, sample_rate=sample_rate, controller=remote)
        fly_all([host, m4, *built])
    for f, where in ((host, "host"), (m4, "M4"), *((b, "host in float") for b in built)):
        if f.failure:
            raise RuntimeError(f"the hover flight with the controller on the {where} diverged: {f.failure}")
    (th, eh, esth, sh), (tm, em, estm, sm) = host.record(), m4.record()
    against_float_build = {}
    if built:  # the float build's flight at the M4's samples: the same times, unless a start moved
        tb, eb, *_ = built[0].record()
        same = len(tb) == len(tm) and bool(np.all(tb == tm))
        against_float_build = {"identical": same and bool(np.all(eb == em)), "same_samples": same,
                               "largest_difference": _largest_difference(tm, em, tb, eb)}
    scales = craft.weights["state"]
    difference = _largest_difference(th, eh, tm, em)  # the M4 flight's error at the host flight's samples
    largest = {name: float(np.linalg.norm(eh[:, rows], axis=1).max()) for name, rows in BLOCKS.items()}
    obj = firmware.controller_object
    sizes = section_sizes(obj)
    stack = worst_stack(firmware, f"flapsym_{firmware.vehicle}_hover_update")
    traces = [HoverTrace(1.0, craft.period, craft.period, t, e, {}, label)
              for t, e, label in ((th, eh, "host, double"), (tm, em, "Cortex-M4, float"))]
    return {
        "traces": traces,
        "wingbeats": wingbeats, "sample_rate_hz": sample_rate,
        "host": summary(th, eh, esth, sh, craft.period, scales),
        "cortex_m4": summary(tm, em, estm, sm, craft.period, scales),
        "largest_difference": difference, "largest_host_error": largest,
        "against_float_build": against_float_build,
        "updates": len(remote.update_instructions), "limited_updates": remote.limited,
        "text_bytes": sizes.get(".text", 0), "rodata_bytes": sizes.get(".rodata", 0),
        "worst_stack_bytes": stack.bytes,
        "instructions_per_update": {"mean": float(np.mean(remote.update_instructions)),
                                    "max": float(np.max(remote.update_instructions))},
        "instructions_per_sample": {"mean": float(np.mean(remote.sample_instructions)),
                                    "max": float(np.max(remote.sample_instructions))},
    }


def _largest_difference(t_at, e_at, t, e) -> dict:
    """Per block, the largest norm of the difference of flight (t, e), interpolated to the samples t_at,
    from the error states e_at there."""
    return {name: float(np.linalg.norm(np.column_stack([np.interp(t_at, t, e[:, j]) for j in range(rows.start, rows.stop)])
                                       - e_at[:, rows], axis=1).max()) for name, rows in BLOCKS.items()}
