"""Processor in the loop: the generated hover controller built for the Cortex-M4 (float, -Os) runs in
QEMU while the host flies the vehicle on the inputs it writes back; the flight converges and stays
within a stated bound of the same controller in double on the host."""
from __future__ import annotations

import pytest

from conftest import require_tool
from flapsym.runtime.hover_controller import HoverController
from flapsym.runtime.models import model
from flapsym.runtime.vehicle_files import load
from flapsym.simulator.craft import craft
from flapsym.simulator.host_controller import BuiltController, build
from flapsym.simulator.hover_on_processor import fly
from flapsym.simulator.processor_in_loop import build_firmware

# The M4 runs the same C in float: its samples are the state rounded to float, its arithmetic and its
# wingbeat clock float (each wingbeat start an ulp of t, ~1e-7 s, from the host's), which the closed loop
# damps. Measured (2 kHz, RoboFly-class 90 wingbeats, MFI-class 60): the largest difference in a block at
# most 1.6e-3 (RoboFly-class attitude: its two wings' clocks) and 1.9e-6 (MFI-class, one clock) of the
# host's largest error in it. Bound: 1e-2 of it.
RELATIVE_BOUND = 1e-2
FLIGHTS = {"doman2009": ("robofly", 90), "schenato2003": ("mfi", 60)}
# The same C built for the host in float (host_controller.py, what the report's controller figures fly)
# is the M4's arithmetic with the host's C library: the RoboFly-class controller calls no libm function
# but sqrtf (exact in both) and gives the M4's flight bit for bit; the MFI-class estimator calls sinf and
# cosf, glibc's here and newlib's there, which differ in last bits. Measured (as above): its largest
# difference in a block at most 1.3e-6 of the host's largest error in it (the M4 against the host in
# double: 1.4e-6). Bound: 1e-4 of it.
FLOAT_BUILD_BOUND = 1e-4
IDENTICAL = {"robofly": True, "mfi": False}


@pytest.fixture(scope="module", params=sorted(FLIGHTS))
def flown(request, tmp_path_factory):
    for tool, package in (("cmake", "cmake"), ("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi"),
                          ("qemu-system-arm", "qemu-system-arm")):
        require_tool(tool, package)
    paper = request.param
    key, wingbeats = FLIGHTS[paper]
    c = craft(paper, load(model(paper).default_vehicle))
    work = tmp_path_factory.mktemp(f"hover-{key}")
    firmware = build_firmware(work, key)
    float_build = BuiltController(build(work / "host", key, single=True))
    return {"key": key, **fly(c, firmware, HoverController(key), wingbeats, 2000.0, float_build=float_build)}


def test_the_hover_flown_on_the_cortex_m4_converges_within_the_bound_of_the_host(flown):
    assert flown["host"]["converged"] and flown["cortex_m4"]["converged"], flown
    for block, difference in flown["largest_difference"].items():
        assert difference <= RELATIVE_BOUND * flown["largest_host_error"][block], (block, flown)


def test_the_controller_costs_are_measured(flown):
    assert 1000 < flown["text_bytes"] < 8192 and 0 < flown["rodata_bytes"] < 1024
    assert 100 < flown["worst_stack_bytes"] < 4096
    assert 100 < flown["instructions_per_update"]["mean"] <= flown["instructions_per_update"]["max"] < 50000
    assert 20 < flown["instructions_per_sample"]["mean"] < 5000
    assert flown["updates"] > flown["wingbeats"] / 2


def test_the_float_build_on_the_host_flies_as_the_cortex_m4(flown):
    """The report's float flight stands for the M4's: bit for bit where no libm function but sqrtf is
    called, else within FLOAT_BUILD_BOUND of the host's largest error per block."""
    against = flown["against_float_build"]
    assert against["identical"] == IDENTICAL[flown["key"]], against
    for block, difference in against["largest_difference"].items():
        assert difference <= FLOAT_BUILD_BOUND * flown["largest_host_error"][block], (block, against)
        assert (difference == 0.0) == IDENTICAL[flown["key"]], (block, against)
