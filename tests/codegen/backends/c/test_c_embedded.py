"""The C library off the desktop: under AddressSanitizer and UndefinedBehaviorSanitizer, and as a float
build for a Cortex-M4F running on QEMU (mps2-an386), compared with the host.

One probe program (tests/embedded/probe.c) calls every function at the points of a generated header
and prints each status and the bits of every output. It runs on the host in both precisions with
-fsanitize=address,undefined (any report fails the test), and cross-compiled with arm-none-eabi-gcc
-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os under QEMU with semihosting. The QEMU
run must print the same statuses as the host float run, and values that agree with it and with the
model within the float tolerance of tests/codegen/backends/c/test_c_backend.py (1e-5 of each output's natural scale):
newlib's sinf and glibc's sinf may differ in the last bit, so bit equality is not expected. The
time-dependent functions' scales take each wing's active half-stroke, as there; the points at the edge
(delta = 0.999 omega / 2, a downstroke 1000 times faster) must be meaningful comparisons, and the model
comparison must fail on results made wrong there (test_c_backend's MUTANTS).
"""
from __future__ import annotations

import math
import random
import struct
from pathlib import Path

import pytest

from c_library import GENERATED, ROOT, cmake_build, run, status_codes
from conftest import require_tool
from doman2009_reference import as_real, meaningful, reference, relative_errors
import schenato2003_probe
from test_c_backend import MUTANTS

EMBEDDED = Path(__file__).resolve().parents[3] / "embedded"
TOOLCHAIN = ROOT / "flapsym" / "simulator" / "firmware" / "cortex-m4.cmake"
SANITIZE = "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g"
CORTEX_M4 = "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
STATUS = status_codes()
FUNCTIONS = ("params_from_geometry", "stroke", "instantaneous_wrench", "average_wrench", "average_wrench_jacobian",
             "hover_trim", "allocation", "allocation_inverse")
PARAM_NAMES = ("k_L", "k_D", "x_cp", "y_cp", "alpha", "w", "dx_R", "dz_R", "dx_L", "dz_L", "A", "eta")
GEOMETRY_NAMES = ("R", "b", "c", "alpha", "rho", "w", "dx_R", "dz_R", "dx_L", "dz_L", "A", "eta")


def probe_points(single: bool, n_random: int = 30) -> list[dict]:
    """Admissible points like the hypothesis tests' (seeded), then one bad input per kind."""
    rng = random.Random(20091110)
    out = []
    for k in range(n_random):
        R = math.exp(rng.uniform(math.log(5e-3), math.log(5e-2)))
        kk = math.exp(rng.uniform(math.log(1e-11), math.log(1e-7)))
        p = {"k_L": kk, "k_D": kk * rng.uniform(0.5, 2), "x_cp": -rng.uniform(0.02, 0.3) * R,
             "y_cp": rng.uniform(0.5, 0.8) * R, "alpha": rng.uniform(0.2, 1.4), "w": rng.uniform(0.05, 0.5) * R,
             "dx_R": rng.uniform(-0.3, 0.3) * R, "dz_R": rng.uniform(-0.1, 0.1) * R,
             "dx_L": rng.uniform(-0.3, 0.3) * R, "dz_L": rng.uniform(-0.1, 0.1) * R,
             "A": [1.0, 3.0, 0.5, rng.uniform(0.3, 1.5)][k % 4], "eta": rng.uniform(-0.3, 0.3)}
        u = []
        for _ in range(2):
            om = math.exp(rng.uniform(math.log(2 * math.pi * 30), math.log(2 * math.pi * 800)))
            frac = [rng.uniform(-0.9, 0.9), 0.0, 0.999, -0.999][k % 4]
            u += [om, frac * om / 2]
        period = 2 * math.pi / u[0]
        geometry = {"R": R, "b": rng.uniform(0.1, 0.9) * R, "c": rng.uniform(0.1, 0.6) * R, "alpha": p["alpha"],
                    "rho": rng.uniform(0.9, 1.3), "w": p["w"], "dx_R": p["dx_R"], "dz_R": p["dz_R"],
                    "dx_L": p["dx_L"], "dz_L": p["dz_L"], "A": p["A"], "eta": p["eta"]}
        out.append({"p": p, "geometry": geometry, "u": u, "t": rng.uniform(-2, 2) * period,
                    "m": math.exp(rng.uniform(math.log(2e-5), math.log(2e-3))), "g": 9.80665,
                    "omega_0": u[0]})
    base = out[0]
    bad = [("p", "k_L", math.nan), ("p", "A", 3.5), ("u", 1, base["u"][0] / 2), ("u", 0, -1.0),
           ("t", None, math.inf), ("m", None, -1.0), ("omega_0", None, 0.0), ("geometry", "b", 1.0)]
    for arg, key, value in bad:
        point = {k: (dict(v) if isinstance(v, dict) else list(v) if isinstance(v, list) else v) for k, v in base.items()}
        if key is None:
            point[arg] = value
        else:
            point[arg][key] = value
        out.append(point)
    for point in out:  # the exact values the C program will hold
        for k, v in point.items():
            if isinstance(v, dict):
                point[k] = {a: as_real(b, single) for a, b in v.items()}
            elif isinstance(v, list):
                point[k] = [as_real(b, single) for b in v]
            else:
                point[k] = as_real(v, single)
    return out


def c_literal(x: float) -> str:
    if math.isnan(x):
        return "NAN"
    if math.isinf(x):
        return "INFINITY" if x > 0 else "-INFINITY"
    return ("-" if x < 0 else "") + f"FLAPSYM_REAL({abs(x).hex()})"  # hexadecimal: exact


def write_points(points: list[dict], directory: Path) -> Path:
    def struct_rows(key, names):
        return ",\n".join("    {" + ", ".join(c_literal(pt[key][n]) for n in names) + "}" for pt in points)

    def scalars(key):
        return ", ".join(c_literal(pt[key]) for pt in points)

    text = f"""/* Probe points written by tests/codegen/backends/c/test_c_embedded.py. */
#include <math.h>
#define PROBE_N {len(points)}
static const flapsym_doman2009_params probe_p[PROBE_N] = {{
{struct_rows("p", PARAM_NAMES)}
}};
static const flapsym_doman2009_geometry probe_geometry[PROBE_N] = {{
{struct_rows("geometry", GEOMETRY_NAMES)}
}};
static const flapsym_real probe_u[PROBE_N][4] = {{
{",".join(chr(10) + "    {" + ", ".join(c_literal(v) for v in pt["u"]) + "}" for pt in points)}
}};
static const flapsym_real probe_t[PROBE_N] = {{{scalars("t")}}};
static const flapsym_real probe_m[PROBE_N] = {{{scalars("m")}}};
static const flapsym_real probe_g[PROBE_N] = {{{scalars("g")}}};
static const flapsym_real probe_omega_0[PROBE_N] = {{{scalars("omega_0")}}};
"""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "probe_points.h").write_text(text)
    return directory


def parse(output: str, single: bool) -> dict:
    """{(function, point): (status, values)} from the probe's lines."""
    fmt, width = ("<f", 8) if single else ("<d", 16)
    out = {}
    lines = output.strip().splitlines()
    assert lines and lines[-1].startswith("done "), output[-2000:]
    for line in lines[:-1]:
        name, k, status, *bits = line.split()
        vals = [struct.unpack(fmt, bytes.fromhex(b.rjust(width, "0"))[::-1])[0] for b in bits]
        out[name, int(k)] = (int(status), vals)
    return out


def inputs_of(name: str, pt: dict) -> dict:
    return {
        "params_from_geometry": {"geometry": pt["geometry"]},
        "stroke": {"p": pt["p"], "omega": pt["u"][0], "delta": pt["u"][1], "t": pt["t"]},
        "instantaneous_wrench": {"p": pt["p"], "u": pt["u"], "t": pt["t"]},
        "average_wrench": {"p": pt["p"], "u": pt["u"]},
        "average_wrench_jacobian": {"p": pt["p"], "u": pt["u"]},
        "hover_trim": {"p": pt["p"], "m": pt["m"], "g": pt["g"]},
        "allocation": {"p": pt["p"], "omega_0": pt["omega_0"]},
    }[name]


def check_against_model(results: dict, points: list[dict], single: bool) -> tuple[int, int]:
    """Every OK result within the tolerance of the model; returns how many outputs were compared, and at
    how many points stroke and instantaneous_wrench were meaningful (doman2009_reference.meaningful)."""
    tol = 1e-5 if single else 1e-12
    compared = checked = 0
    for k, pt in enumerate(points):
        for name in FUNCTIONS[:-1]:
            status, vals = results[name, k]
            if status != STATUS["FLAPSYM_OK"]:
                continue
            if name == "allocation":
                vals = vals + results["allocation_inverse", k][1]
            ref = reference(name, inputs_of(name, pt), single)
            if name == "allocation" and ref.conditioning > 30:
                continue  # as in test_c_backend: a near-singular E is not a float accuracy test
            err = relative_errors(vals, ref.values, ref.scales)
            assert err.max() <= tol * ref.kappa, (name, k, float(err.max()))
            compared += len(vals)
            checked += name in ("stroke", "instantaneous_wrench") and meaningful(ref, tol)
    return compared, checked


# Of the 30 points' 60 stroke and wrench results, at least this many must be meaningful: all 60 are, in
# both precisions (with the faster half-stroke's rate wherever t lies 59 in double, 46 in float). The
# points are seeded and meaningful() reads the model alone, so only a change of the points moves these.
MEANINGFUL = {False: 58, True: 58}


def probe_build(tmp: Path, single: bool, flags: str = "", toolchain: Path | None = None, opt: str = "-O2") -> Path:
    definitions = {"PROBE_POINTS_DIR": write_points(probe_points(single), tmp / "points")}
    schenato2003_probe.write_points(schenato2003_probe.points(single), tmp / "points")
    if toolchain:  # the CPU flags of the toolchain file's CMAKE_C_FLAGS_INIT: restated, as C flags are given
        definitions["CMAKE_TOOLCHAIN_FILE"] = toolchain
        flags = f"{CORTEX_M4} {flags}"
    if flags:
        definitions["CMAKE_EXE_LINKER_FLAGS"] = flags
    return cmake_build(tmp / "build", single, f"{opt} {flags}", source=EMBEDDED, definitions=definitions)


@pytest.fixture(scope="module")
def sanitized(tmp_path_factory):
    """The probe built under ASan + UBSan and run, by precision, once a module: the sanitizer test and the
    tests against the host float results read the same run."""
    runs = {}

    def of(single: bool):
        if single not in runs:
            require_tool("cmake", "cmake")
            build = probe_build(tmp_path_factory.mktemp("probe-float" if single else "probe-double"), single, SANITIZE)
            runs[single] = run([str(build / "probe")])
        return runs[single]
    return of


@pytest.fixture(scope="module")
def host_float(sanitized):
    done = sanitized(True)
    assert done.returncode == 0 and "runtime error" not in done.stderr and "ERROR" not in done.stderr, done.stderr
    return parse(done.stdout, True)


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_sanitizers_find_nothing_and_results_match_the_model(sanitized, single):
    """ASan + UBSan (every report is fatal) over every function, good and bad inputs alike."""
    done = sanitized(single)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "runtime error" not in done.stderr and "Sanitizer" not in done.stderr, done.stderr[-3000:]
    results = parse(done.stdout, single)
    points = probe_points(single)
    compared, checked = check_against_model(results, points, single)
    assert compared > 1000 and checked >= MEANINGFUL[single], (compared, checked)
    # the bad points (the last eight) fail with their codes, for the functions that read the bad input
    n = len(points)
    expected = {("p", "k_L"): "FLAPSYM_ERR_NONFINITE", ("p", "A"): "FLAPSYM_ERR_DOMAIN"}
    assert results["average_wrench", n - 8][0] == STATUS[expected["p", "k_L"]]
    assert results["allocation", n - 7][0] == STATUS[expected["p", "A"]]
    assert results["average_wrench", n - 6][0] == STATUS["FLAPSYM_ERR_DOMAIN"]  # delta_L = omega_L / 2
    assert results["stroke", n - 5][0] == STATUS["FLAPSYM_ERR_DOMAIN"]  # omega = -1
    assert results["instantaneous_wrench", n - 4][0] == STATUS["FLAPSYM_ERR_NONFINITE"]  # t = inf
    assert results["hover_trim", n - 3][0] == STATUS["FLAPSYM_ERR_DOMAIN"]  # m = -1
    assert results["allocation", n - 2][0] == STATUS["FLAPSYM_ERR_DOMAIN"]  # omega_0 = 0
    assert results["params_from_geometry", n - 1][0] == STATUS["FLAPSYM_ERR_DOMAIN"]  # b > R


@pytest.fixture(scope="module")
def cortex_m4(tmp_path_factory):
    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    require_tool("cmake", "cmake")
    return probe_build(tmp_path_factory.mktemp("probe-m4"), True, toolchain=TOOLCHAIN, opt="-Os")


def test_float_build_for_cortex_m4_uses_no_double_arithmetic(cortex_m4):
    """The float library calls float functions only: no double helpers (__aeabi_d*, __aeabi_f2d) and
    no double sin/cos/sqrt/floor/fmod."""
    done = run(["arm-none-eabi-nm", "-u", str(cortex_m4 / "flapsym" / "libflapsym.a")])
    assert done.returncode == 0, done.stderr
    undefined = {line.split()[-1] for line in done.stdout.splitlines() if line.strip().startswith("U")}
    assert undefined, done.stdout
    assert not {u for u in undefined if u.startswith("__aeabi_d") or u == "__aeabi_f2d"}, undefined
    assert not undefined & {"sin", "cos", "sqrt", "floor", "fmod", "fabs", "fmax"}, undefined
    assert {"sinf", "cosf"} <= undefined


def test_cortex_m4_on_qemu_matches_the_host(cortex_m4, host_float):
    require_tool("qemu-system-arm", "qemu-system-arm")
    done = run(["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-semihosting-config",
                "enable=on,target=native", "-kernel", str(cortex_m4 / "probe.elf")], timeout=120)
    assert done.returncode == 0, (done.stdout[-2000:], done.stderr[-2000:])
    target = parse(done.stdout, True)
    assert set(target) == set(host_float)
    points = probe_points(True)
    worst = 0.0
    for key, (status, vals) in target.items():
        host_status, host_vals = host_float[key]
        assert status == host_status, key
        if key[0].startswith(schenato2003_probe.PREFIX):
            continue  # compared in tests/codegen/backends/c/test_c_embedded_schenato2003.py
        if status == STATUS["FLAPSYM_OK"] and vals:
            name, k = key
            ref_name = "allocation" if name == "allocation_inverse" else name
            ref = reference(ref_name, inputs_of(ref_name, points[k]), True)
            scales = ref.scales[25:] if name == "allocation_inverse" else ref.scales[:len(vals)]
            if ref_name == "allocation" and ref.conditioning > 30:
                continue
            err = relative_errors(vals, host_vals, scales)
            worst = max(worst, float(err.max()))
            assert err.max() <= 1e-5 * ref.kappa, (key, float(err.max()))
    compared, checked = check_against_model(target, points, True)
    assert compared > 1000 and checked >= MEANINGFUL[True], (compared, checked)
    print(f"largest Cortex-M4 vs host float difference: {worst:.2e} of the natural scale")


@pytest.mark.parametrize("name, wrong", [(n, w) for n, ws in MUTANTS.items() for w in ws],
                         ids=[w.__name__ for ws in MUTANTS.values() for w in ws])
def test_a_wrong_result_at_the_edge_fails_the_comparison(host_float, name, wrong):
    """The host float results made wrong as test_c_backend's mutants make them (in the slow half-stroke
    of a wing at the edge, where the faster half-stroke's rate made the tolerance blind) fail the model
    comparison."""
    points = probe_points(True)
    results, mutated = dict(host_float), 0
    for k, pt in enumerate(points):
        status, vals = host_float[name, k]
        if status == STATUS["FLAPSYM_OK"]:
            out = {"phi": vals[:1], "phidot": vals[1:]} if name == "stroke" else {"wrench": list(vals)}
            wrong(inputs_of(name, pt), out)
            results[name, k] = (status, [v for buf in out.values() for v in buf])
            mutated += results[name, k][1] != vals
    assert mutated
    with pytest.raises(AssertionError, match=name):
        check_against_model(results, points, True)


def test_library_builds_in_both_precisions_from_its_own_cmakelists(tmp_path):
    """generated/c/CMakeLists.txt on its own (not through a parent project), strict warnings."""
    require_tool("cmake", "cmake")
    for single in (False, True):
        build = cmake_build(tmp_path / str(single), single, source=GENERATED)
        assert (build / "libflapsym.a").exists()
