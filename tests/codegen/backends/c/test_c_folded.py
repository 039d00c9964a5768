"""Each vehicle's folded C library (generated/c/src/<vehicle>.c) against the SymPy model at the vehicle.

One probe program per vehicle (tests/folded_probe.py) is linked through the CMake option an embedded
user sets (FLAPSYM_VEHICLE=<vehicle>, flapsym::vehicle) and run: on the host in both precisions with
-Werror and -fsanitize=address,undefined (any report fails), and as the -Os float build for a
Cortex-M4F on QEMU (mps2-an386), which must give the host float run's statuses and agree with the model.

Tolerances, against each output's natural scale (the scales of tests/codegen/backends/c/test_c_backend.py, through
tests/doman2009_reference.py and tests/schenato2003_reference.py, times their condition factor for the
time-dependent outputs): 1e-12 in double, 1e-5 in float, as for the general library; the folded
constants are the model's values rounded once, to within 1e-15 of their scale in double (a few units
of the last place) and 1e-6 in float (a float's half-unit is 6e-8 relative).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from c_library import ROOT, cmake_build, run
from conftest import require_tool
from doman2009_reference import relative_errors
import folded_probe
from folded_probe import FILL, STATUS, VEHICLES
from test_c_embedded import CORTEX_M4, SANITIZE, TOOLCHAIN, parse

PROJECT = Path(__file__).resolve().parents[3] / "embedded" / "folded"


def probe_build(tmp: Path, key: str, single: bool, flags: str = "", toolchain: Path | None = None,
                opt: str = "-O2") -> Path:
    pts, _ = folded_probe.points(key)
    tmp.mkdir(parents=True, exist_ok=True)
    source = tmp / f"probe_{key}.c"
    source.write_text(folded_probe.probe_source(key, pts))
    definitions = {"PROBE_SOURCE": source, "FLAPSYM_VEHICLE": key}
    if toolchain:  # the CPU flags of the toolchain file's CMAKE_C_FLAGS_INIT: restated, as C flags are given
        definitions["CMAKE_TOOLCHAIN_FILE"] = toolchain
        flags = f"{CORTEX_M4} {flags}"
    if flags:
        definitions["CMAKE_EXE_LINKER_FLAGS"] = flags
    return cmake_build(tmp / "build", single, f"{opt} {flags}", source=PROJECT, definitions=definitions)


def check(results: dict, key: str, single: bool, tol: float) -> int:
    """Every admissible point OK and within tol of the model; every bad point refused with its status,
    outputs untouched; NULL refused; the constants the model's. Returns the number of values compared."""
    paper = VEHICLES[key]
    pts, bad = folded_probe.points(key)
    functions = sorted({name for name, _ in results if ":" not in name})
    assert functions, results
    compared = 0
    for name in functions:
        for k, pt in enumerate(pts):
            status, vals = results[name, k]
            if k >= folded_probe.N_GOOD:
                what, where, code = bad[k - folded_probe.N_GOOD]
                if folded_probe.reads(paper, name, where):
                    assert status == STATUS[code], (name, what, status)
                    assert all(v == FILL for v in vals), (name, what, "an output was written")
                    continue
            assert status == STATUS["FLAPSYM_OK"], (name, k, status)
            refs = folded_probe.references(key, name, pt, single)
            worst = min(float((relative_errors(vals, r.values, r.scales) / r.kappa).max()) for r in refs)
            assert worst <= tol, (name, k, worst)
            compared += len(vals)
    nulls = [key_ for key_ in results if key_[0].startswith("null:")]
    assert len(nulls) >= 2 * len(functions)
    for key_ in nulls:
        status, vals = results[key_]
        assert status == STATUS["FLAPSYM_ERR_NULL"], key_
        assert all(v == FILL for v in vals), (key_, "an output was written")
    consts = folded_probe.constant_references(key)
    assert {n for n, _ in results if n.startswith("const:")} == {f"const:{c}" for c in consts}
    for cname, (ref, scale) in consts.items():
        got = results[f"const:{cname}", 0][1]
        err = relative_errors(got, ref, scale)
        assert err.max() <= (1e-6 if single else 1e-15), (cname, float(err.max()))
        compared += len(got)
    return compared


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
@pytest.mark.parametrize("key", sorted(VEHICLES))
def test_folded_library_under_sanitizers_matches_the_model(tmp_path, key, single):
    require_tool("cmake", "cmake")
    build = probe_build(tmp_path, key, single, SANITIZE)
    done = run([str(build / "probe")])
    assert done.returncode == 0, done.stderr[-3000:]
    assert "runtime error" not in done.stderr and "Sanitizer" not in done.stderr, done.stderr[-3000:]
    assert check(parse(done.stdout, single), key, single, 1e-5 if single else 1e-12) > 300


@pytest.mark.parametrize("key", sorted(VEHICLES))
def test_folded_library_on_cortex_m4_matches_the_host(tmp_path, key):
    require_tool("cmake", "cmake")
    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    require_tool("qemu-system-arm", "qemu-system-arm")
    host = probe_build(tmp_path / "host", key, True)
    host_results = parse(run([str(host / "probe")]).stdout, True)
    target = probe_build(tmp_path / "m4", key, True, toolchain=TOOLCHAIN, opt="-Os")
    nm = run(["arm-none-eabi-nm", "-u", str(target / "flapsym" / f"libflapsym_{key}.a")])
    undefined = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip().startswith("U")}
    assert not {u for u in undefined if u.startswith("__aeabi_d") or u == "__aeabi_f2d"}, undefined
    done = run(["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-semihosting-config",
                "enable=on,target=native", "-kernel", str(target / "probe.elf")], timeout=120)
    assert done.returncode == 0, (done.stdout[-2000:], done.stderr[-2000:])
    results = parse(done.stdout, True)
    assert set(results) == set(host_results)
    for k, (status, _) in results.items():
        assert status == host_results[k][0], k
    assert check(results, key, True, 1e-5) > 300


def test_flapsym_vehicle_names_a_vehicle(tmp_path):
    """A FLAPSYM_VEHICLE that no vehicle file gave stops the configuration, naming the choices."""
    require_tool("cmake", "cmake")
    source = tmp_path / "probe.c"
    source.write_text("int main(void) { return 0; }\n")
    with pytest.raises(RuntimeError, match=r"FLAPSYM_VEHICLE=nosuch names no vehicle; one of:.* robofly"):
        cmake_build(tmp_path / "build", False, source=PROJECT,
                    definitions={"PROBE_SOURCE": source, "FLAPSYM_VEHICLE": "nosuch"})


def test_a_vehicle_value_outside_the_declared_domain_stops_folding():
    """The vehicle schema admits A up to J1's first zero (3.83 rad); the model's C, and so its folding,
    only to 3 rad: folding names the file, the quantity and the domain."""
    from flapsym.codegen.backends.c import doman2009
    from flapsym.codegen.backends.c.folded import FoldError, folded_library
    from flapsym.runtime.vehicle_files import load

    v = load(ROOT / "flapsym" / "vehicles" / "robofly.toml")
    v.values["stroke_amplitude"] = 3.5
    with pytest.raises(FoldError, match=r"vehicles/robofly.toml: A = 3.5 rad is outside the domain 0 < A <= 3"):
        folded_library("robofly", v, doman2009.interface())
    with pytest.raises(FoldError, match="names its C library"):
        folded_library("doman2009", load(ROOT / "flapsym" / "vehicles" / "robofly.toml"), doman2009.interface())


@pytest.mark.parametrize("key", sorted(VEHICLES))
def test_folded_functions_take_only_what_the_vehicle_leaves_open(key):
    """No parameter struct: every argument is a real number or an array of them (the wing inputs, the
    time, the outputs), and the averaged wrench takes u and writes the wrench only."""
    from c_library import GENERATED, header_prototypes

    protos = header_prototypes(GENERATED / "include" / "flapsym" / f"{key}.h")
    assert {f"flapsym_{key}_average_wrench", f"flapsym_{key}_average_wrench_jacobian"} <= set(protos)
    for proto in protos.values():
        assert all(t in ("flapsym_real", "flapsym_real[]", "flapsym_real*") for t, _, _ in proto.params), proto
    assert [name for _, name, _ in protos[f"flapsym_{key}_average_wrench"].params] == ["u", "wrench"]


def test_the_folded_size_optimised_build_keeps_the_general_ones_shared_subroutines():
    """The size-optimised build calls shared subroutines where the -O2 build has them in line; a folded
    function keeps that second program (its calls folded, renamed for the vehicle), or its Cortex-M4
    code is the in-line program's: robofly's set grew from 1928 to 2164 bytes of .text that way, over
    half the general set's 4066 (issue 15's target)."""
    from flapsym.codegen.backends.c import doman2009
    from flapsym.codegen.backends.c.folded import folded_library
    from flapsym.codegen.backends.c.program import Call
    from flapsym.runtime.vehicle_files import load

    general = doman2009.interface()
    folded = folded_library("robofly", load(ROOT / "flapsym" / "vehicles" / "robofly.toml"), general).interface
    by_name = {fn.name: fn for fn in general.functions}
    checked = 0
    for fn in folded.functions:
        compact = by_name[fn.name].compact_program
        if compact is None:
            assert fn.compact_program is None, fn.name
            continue
        assert fn.compact_program is not None, fn.name
        calls = [st.sub.name for st in fn.compact_program.steps if isinstance(st, Call)]
        kept = [st for st in compact.steps if isinstance(st, Call) and st.sub.name == "flapsym_half_stroke"]
        if kept:
            assert calls == ["flapsym_robofly_half_stroke"] * len(kept), (fn.name, calls)
            checked += 1
    assert checked == 2  # stroke and the instantaneous wrench
    source = (ROOT / "generated" / "c" / "src" / "robofly.c").read_text()
    # its definition, the stroke's call and one per wing in the instantaneous wrench
    assert source.count("flapsym_robofly_half_stroke(") == 4


def _cortex_m4_text(source: Path, tmp: Path) -> int:
    """.text bytes of one generated source in the size-optimised Cortex-M4 float build (the flags of
    benchmarks/folded.py and BENCHMARKS.md; literal pools are in .text)."""
    obj = tmp / f"{source.stem}.o"
    done = run(["arm-none-eabi-gcc", *CORTEX_M4.split(), "-Os", "-ffunction-sections", "-std=c99",
                "-DFLAPSYM_SINGLE_PRECISION", "-I", str(ROOT / "generated" / "c" / "include"), "-c", str(source),
                "-o", str(obj)])
    assert done.returncode == 0, done.stderr
    sizes = run(["arm-none-eabi-size", "-A", str(obj)])
    assert sizes.returncode == 0, sizes.stderr
    return sum(int(line.split()[1]) for line in sizes.stdout.splitlines()
               if line.split() and (line.split()[0] == ".text" or line.split()[0].startswith(".text.")))


def test_cortex_m4_text_budgets_hold(tmp_path):
    """The met size targets, so a generator change cannot lose them unseen: the general doman2009 set
    within 4 KiB of .text (4066 bytes when this test was written) and robofly's folded set at most half
    of it (1928). Exact byte counts depend on the toolchain's version; CI installs Debian's, as here.
    mfi's folded set is not held to half (its parameters are scale factors: BENCHMARKS.md, "Folded")."""
    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    src = ROOT / "generated" / "c" / "src"
    general = _cortex_m4_text(src / "doman2009.c", tmp_path)
    folded = _cortex_m4_text(src / "robofly.c", tmp_path)
    assert general <= 4096, general
    assert folded <= general / 2, (folded, general)
    assert _cortex_m4_text(src / "mfi.c", tmp_path) < _cortex_m4_text(src / "schenato2003.c", tmp_path)
