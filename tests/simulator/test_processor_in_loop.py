"""The processor-in-the-loop harness (flapsym/simulator/processor_in_loop.py, firmware/): the firmware built
for the Cortex-M4F and run on QEMU's mps2-an386, called from the host.

Floats cross the pipe as their bits, so the round trip is exact. The folded functions QEMU runs give the
host float build's bits where they do only IEEE arithmetic (both builds are ISO C99, so no contraction to
fused multiply-adds on either, and single precision throughout); where they call sinf and cosf, newlib's
and glibc's may differ in the last bit, so there the tolerance is a few float ulps of the output's scale.
The instruction counts are checked against a loop of known length, the stack against its static bound.
"""
from __future__ import annotations

import ctypes
import math
import random
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import require_tool
from flapsym.simulator import firmware_measures as measures
from flapsym.simulator.processor_in_loop import (UNTOUCHED, FirmwareError, FirmwareExited,
                                                 FirmwareTimeout, MissingTool, ProcessorInLoop, bits_float,
                                                 build_firmware, float_bits)

ROOT = Path(__file__).resolve().parents[2]
TABLES = Path(__file__).resolve().parent  # command tables of folded functions (pil_commands_<vehicle>.c)
GENERATED_C = ROOT / "generated" / "c"
HOVER = {"robofly": [384.0440818549415, 0.0, 384.0440818549415, 0.0], "mfi": [0.5, 0.0, 0.0, 0.5, 0.0, 0.0]}
INPUTS = {"robofly": 4, "mfi": 6}


def tools() -> None:
    require_tool("cmake", "cmake")
    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    require_tool("qemu-system-arm", "qemu-system-arm")


@pytest.fixture(scope="module")
def firmware(tmp_path_factory):
    tools()
    built = {}

    def of(vehicle: str):
        if vehicle not in built:
            built[vehicle] = build_firmware(tmp_path_factory.mktemp(f"pil-{vehicle}"), vehicle,
                                            commands=TABLES / f"pil_commands_{vehicle}.c")
        return built[vehicle]
    return of


@pytest.fixture(scope="module")
def robofly(firmware):
    with ProcessorInLoop(firmware("robofly")) as pil:
        yield pil


def host_float_library(vehicle: str, directory: Path) -> ctypes.CDLL:
    """The same folded source built for the host in float, ISO C99 as the firmware's."""
    require_tool("gcc", "gcc")
    library = directory / f"lib{vehicle}.so"
    subprocess.run(["gcc", "-std=c99", "-O2", "-shared", "-fPIC", "-DFLAPSYM_SINGLE_PRECISION",
                    f"-I{GENERATED_C / 'include'}", str(GENERATED_C / "src" / f"{vehicle}.c"), "-o", str(library), "-lm"],
                   check=True, capture_output=True)
    return ctypes.CDLL(str(library))


def host_call(library: ctypes.CDLL, function: str, inputs: list[float], scalars: list[float], outputs: int):
    """(status, output bits) of library.function(inputs[], *scalars, out[]) (of the stroke's two scalar
    outputs: *phi, *phidot), outputs filled as the firmware fills them."""
    out = (ctypes.c_uint32 * outputs)(*([UNTOUCHED] * outputs))
    args = ([(ctypes.c_float * len(inputs))(*inputs)] if inputs else []) + [ctypes.c_float(s) for s in scalars]
    pointer = ctypes.POINTER(ctypes.c_float)
    if function.endswith("_stroke"):
        args += [ctypes.cast(ctypes.byref(out, 4 * i), pointer) for i in range(outputs)]
    else:
        args.append(ctypes.cast(out, pointer))
    return getattr(library, function)(*args), tuple(out)


def points(vehicle: str, n: int) -> list[list[float]]:
    """Inputs about hover (seeded, as float32), then inputs outside the domain."""
    rng = random.Random(2026)
    hover = HOVER[vehicle]
    out = []
    for _ in range(n):
        if vehicle == "robofly":
            om_l, om_r = (hover[0] * rng.uniform(0.8, 1.2) for _ in range(2))
            out.append([om_l, rng.uniform(-0.45, 0.45) * om_l, om_r, rng.uniform(-0.45, 0.45) * om_r])
        else:
            out.append([rng.uniform(0.2, 0.8), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3),
                        rng.uniform(0.2, 0.8), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)])
    bad = list(hover)
    bad[0] = math.nan
    out += [bad, [-1.0] + list(hover[1:])]
    return [list(bits_float(float_bits([p]))) for p in out]


def test_the_round_trip_is_exact(robofly):
    """Every bit pattern (NaN payloads, subnormals, -0, infinities) comes back as the firmware parsed it."""
    rng = random.Random(1)
    special = [0x00000000, 0x80000000, 0x00000001, 0x807FFFFF, 0x7F800000, 0xFF800000, 0x7FC00000, 0x7F800001,
               0xFFFFFFFF, 0x3F800000, 0x7F7FFFFF]
    for _ in range(5):
        bits = special + [rng.getrandbits(32) for _ in range(48 - len(special))]
        reply = robofly.call_bits("echo", bits)
        assert reply.status == 0 and reply.bits == tuple(bits)
    assert robofly.echo().bits == ()
    # float inputs: rounded to float32 once on the host, seen as exactly that
    assert robofly.echo(0.1, [1e-45, 3.0]).outputs == tuple(float(np.float32(x)) for x in (0.1, 1e-45, 3.0))


def test_the_firmware_lists_its_commands(robofly):
    assert robofly.vehicle == "robofly"
    assert robofly.commands["average_wrench"] == (4, 6) and robofly.commands["instantaneous_wrench"] == (5, 6)
    assert {"nop", "echo", "spin", "stroke", "average_wrench_jacobian"} <= set(robofly.commands)


def calls_sine_or_cosine(vehicle: str, function: str) -> bool:
    """Whether the folded function's body calls sinf or cosf (directly or through its stroke helper)."""
    source = (GENERATED_C / "src" / f"{vehicle}.c").read_text()
    body = source[source.index(f"int flapsym_{vehicle}_{function}("):]
    body = body[:body.index("\n}\n")]
    return "FLAPSYM_SIN" in body or "FLAPSYM_COS" in body or "half_stroke(" in body


def cases(vehicle: str, pts: list[list[float]]):
    """(function, firmware inputs, host array inputs, host scalar inputs, outputs) at every point."""
    m = INPUTS[vehicle]
    wing = 2 if vehicle == "robofly" else 3  # one wing's stroke inputs: omega, delta / rho, kappa, gamma
    for k, u in enumerate(pts):
        period = 2 * math.pi / u[0] if vehicle == "robofly" and u[0] > 0 else 1.0 / 120
        t = float(np.float32((k / 7.0 - 1.0) * period))
        yield "average_wrench", u, u, [], 6
        yield "average_wrench_jacobian", u, u, [], 6 * m
        yield "instantaneous_wrench", u + [t], u, [t], 6
        yield "stroke", u[:wing] + [t], [], u[:wing] + [t], 2


@pytest.mark.parametrize("vehicle", sorted(INPUTS))
def test_folded_functions_on_qemu_match_the_host_float_build(firmware, vehicle, tmp_path):
    """Every folded function at points about hover and at two outside the domain: the same status, on an
    error every output left alone; doing IEEE arithmetic only, the same bits; calling sinf or cosf
    (newlib's on the Cortex-M4, glibc's on the host may differ in the last bit), within 4 float ulps of
    each output's scale (its largest magnitude over the points)."""
    library = host_float_library(vehicle, tmp_path)
    pts = points(vehicle, 20)
    found: dict[str, list] = {}
    with ProcessorInLoop(firmware(vehicle)) as pil:
        assert pil.vehicle == vehicle
        for function, inputs, array, scalars, outputs in cases(vehicle, pts):
            reply = pil.call(function, inputs)
            host = host_call(library, f"flapsym_{vehicle}_{function}", array, scalars, outputs)
            assert reply.status == host[0], (function, inputs)
            if reply.status < 0:
                assert all(reply.untouched) and reply.bits == host[1], (function, inputs)
            else:
                found.setdefault(function, []).append((reply.bits, host[1]))
    exact = 0
    for function, results in found.items():
        qemu, host = (np.array([bits_float(r[i]) for r in results]) for i in (0, 1))
        if not calls_sine_or_cosine(vehicle, function):
            exact += 1
            assert all(a == b for a, b in results), function
        scale = np.maximum(np.abs(host).max(axis=0), np.finfo(np.float32).tiny)
        ulps = np.abs(qemu - host) / (scale * np.finfo(np.float32).eps)
        assert ulps.max() <= 4, (function, ulps.max())
    assert set(found) == {"average_wrench", "average_wrench_jacobian", "instantaneous_wrench", "stroke"}
    assert exact >= (2 if vehicle == "robofly" else 0)  # robofly's averages are sine-free: compared to the bit


def test_bad_requests_are_refused_and_the_firmware_goes_on(robofly):
    with pytest.raises(FirmwareError, match="unknown command nosuch"):
        robofly.call("nosuch")
    with pytest.raises(FirmwareError, match="average_wrench takes 4 inputs, got 3"):
        robofly.average_wrench([1.0, 2.0, 3.0])
    with pytest.raises(FirmwareError, match="too many inputs"):
        robofly.echo([1.0] * 49)
    assert robofly.request("average_wrench 1 3F800000 0 0 0").startswith("error input not 8 lower-case hex digits")
    assert robofly.request("average_wrench 0").startswith("error repeat count")
    assert robofly.request("x" * 5000) == "error line too long"
    assert robofly.average_wrench(HOVER["robofly"]).status == 0
    with pytest.raises(AttributeError):
        robofly.nosuch  # noqa: B018 - only the firmware's commands are methods


def test_exit_codes_timeouts_and_missing_tools(firmware, monkeypatch, tmp_path):
    pil = ProcessorInLoop(firmware("robofly"))
    assert pil.close(5) == 5  # the firmware's exit code is QEMU's
    pil = ProcessorInLoop(firmware("robofly"))
    assert pil.request("quit 3") == "bye 3"
    with pytest.raises(FirmwareExited, match="exited with 3"):
        pil.request("nop 1")
    pil.close()
    pil = ProcessorInLoop(firmware("robofly"), timeout=5)
    with pytest.raises(FirmwareTimeout, match=r"no reply to 'spin 100000000 4b800000' within 1 s; QEMU stopped"):
        pil.call("spin", 2.0 ** 24, repeat=100_000_000, timeout=1)
    assert pil.returncode is not None
    pil.close()
    with pytest.raises(MissingTool, match="no-such-qemu not found on PATH"):
        ProcessorInLoop(firmware("robofly"), qemu="no-such-qemu")
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(MissingTool, match=r"cmake not found on PATH \(Debian: apt-get install cmake\)"):
        build_firmware(tmp_path / "build")


def test_instruction_counts_are_exact(robofly, firmware):
    """spin(n) runs a two-instruction loop n times: 2n instructions more than spin(0), to the timer's
    resolution (40 ns ticks at 1024 ns an instruction under -icount shift=10: 1/25.6 instruction)."""
    res = robofly.resolution
    assert res == 40 / 1024
    for n in (1, 10, 1000, 12345):
        extra = robofly.instructions("spin", n) - robofly.instructions("spin", 0)
        assert abs(extra - 2 * n) <= 2 * res, (n, extra)
    assert abs(robofly.instructions("nop")) <= res
    one = robofly.instructions("average_wrench", HOVER["robofly"])
    many = robofly.instructions("average_wrench", HOVER["robofly"], repeat=100)
    assert 50 < one < 5000 and abs(one - many) <= 2 * res, (one, many)
    # a coarser virtual clock counts the same instructions, to its own coarser resolution
    coarse = ProcessorInLoop(firmware("robofly"), icount_shift=0)
    assert coarse.resolution == 40
    assert abs(coarse.instructions("spin", 10000) - coarse.instructions("spin", 0) - 20000) <= 2 * 40
    assert coarse.close() == 0


def test_sizes_read_from_the_build(firmware):
    fw = firmware("robofly")
    library = measures.section_sizes(fw.library)
    symbols = measures.symbol_sizes(fw.library)
    assert library[".text"] == sum(s.size for s in symbols.values() if s.kind == "text") > 500
    assert library[".rodata"] >= sum(s.size for s in symbols.values() if s.kind == "rodata")
    assert measures.symbol_sizes(fw.library, ["flapsym_robofly_allocation_E_inv"])["flapsym_robofly_allocation_E_inv"] \
        == measures.Symbol("rodata", 25 * 4)
    linked = measures.symbol_sizes(fw.elf, ["flapsym_robofly_average_wrench", "sinf"])
    assert linked["flapsym_robofly_average_wrench"] == symbols["flapsym_robofly_average_wrench"]
    assert measures.section_sizes(fw.elf)[".text"] > library[".text"]
    with pytest.raises(KeyError, match="flapsym_robofly_allocation_E_inv"):  # unused: dropped by --gc-sections
        measures.symbol_sizes(fw.elf, ["flapsym_robofly_allocation_E_inv"])


def test_stack_bounds_hold_the_measured_stack(robofly, firmware):
    """The painted stack a call used is at most its static bound; average_wrench's chain has no branch
    to a deeper callee, so there the two agree. instantaneous_wrench's bound runs through newlib's
    large-argument reduction in sinf and cosf (frames read from the disassembly)."""
    fw = firmware("robofly")
    bound = measures.worst_stack(fw, "average_wrench")
    assert [name for name, _ in bound.chain][:2] == ["average_wrench", "flapsym_robofly_average_wrench"]
    assert robofly.average_wrench(HOVER["robofly"]).stack_bytes == bound.bytes
    deep = measures.worst_stack(fw, "instantaneous_wrench")
    assert deep.from_disassembly and set(deep.from_disassembly) <= {name for name, _ in deep.chain}
    used = robofly.instantaneous_wrench(HOVER["robofly"], 1e-3).stack_bytes
    assert 0 < used <= deep.bytes < robofly.stack_painted
    with pytest.raises(RuntimeError, match="indirect call"):
        measures.worst_stack(fw, "main")  # the dispatch calls through the table


def test_a_static_helper_counts_with_the_frame_of_its_own_file(firmware):
    """Each generated source has its own copy of the template's static helpers (flapsym_check_domains): the
    call graph keeps each under its file (the general library is built beside the folded one), and the bare
    name of a helper several files define is refused rather than resolved to one of them."""
    fw = firmware("robofly")
    frames, calls = measures._call_graph(fw.build_dir)
    copies = sorted(t for t in frames if t.endswith(":flapsym_check_domains"))
    assert len(copies) >= 2 and any(c.endswith("robofly.c:flapsym_check_domains") for c in copies), copies
    below = {t for t in calls["flapsym_robofly_stroke"] if t.endswith(":flapsym_check_domains")}
    assert len(below) == 1 and next(iter(below)).endswith("/robofly.c:flapsym_check_domains"), below
    with pytest.raises(RuntimeError, match="names a static function of several files"):
        measures.worst_stack(fw, "flapsym_check_domains")


def test_a_command_added_to_a_table_is_a_method(firmware, tmp_path):
    """A command table of one's own: a row and an adapter function; the build is reused until it changes."""
    table = (TABLES / "pil_commands_robofly.c").read_text()
    table = table.replace("const pil_command pil_commands[] = {", """static int negate(const flapsym_real *in, flapsym_real *out)
{
    out[0] = -in[0];
    return in[0] < 0 ? 1 : 0;
}

const pil_command pil_commands[] = {
    {"negate", 1, 1, negate},""")
    source = tmp_path / "commands.c"
    source.write_text(table)
    built = build_firmware(tmp_path / "build", "robofly", commands=source)
    stamp = built.elf.stat().st_mtime_ns
    assert build_firmware(tmp_path / "build", "robofly", commands=source).elf.stat().st_mtime_ns == stamp
    with ProcessorInLoop(built) as pil:
        assert pil.commands["negate"] == (1, 1)
        assert pil.negate(2.5).outputs == (-2.5,) and pil.negate(-1.0).status == 1
    source.write_text(table.replace("-in[0]", "in[0]"))
    with ProcessorInLoop(build_firmware(tmp_path / "build", "robofly", commands=source)) as pil:
        assert pil.negate(2.5).outputs == (2.5,)
