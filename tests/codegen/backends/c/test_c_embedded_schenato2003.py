"""schenato2003 off the desktop: the probe program of tests/codegen/backends/c/test_c_embedded.py also calls every
schenato2003 function (tests/embedded/probe_schenato2003.c). Its results under ASan + UBSan on the host,
in both precisions, and on a Cortex-M4F under QEMU must match the model (double 1e-12, float 1e-5 of
each output's natural scale, as in tests/codegen/backends/c/test_c_schenato2003.py) and, on QEMU, the host float run."""
from __future__ import annotations

import pytest

import schenato2003_probe as probe
from c_library import run, status_codes
from conftest import require_tool
from doman2009_reference import relative_errors
from schenato2003_reference import references
from test_c_embedded import SANITIZE, TOOLCHAIN, parse, probe_build

STATUS = status_codes()


def check_against_model(results: dict, pts: list[dict], single: bool) -> int:
    """Every OK result within tolerance of the model (either side of a half-stroke switch); returns how
    many outputs were compared."""
    tol = 1e-5 if single else 1e-12
    compared = 0
    for (name, k), (status, vals) in results.items():
        if status != STATUS["FLAPSYM_OK"]:
            continue
        best = min(float((relative_errors(vals, r.values, r.scales) / r.kappa).max())
                   for r in references(name, probe.inputs_of(name, pts[k]), single))
        assert best <= tol, (name, k, best)
        compared += len(vals)
    return compared


def check_bad_points(results: dict, n: int) -> None:
    for i, (_, _, _, name, code) in enumerate(probe.BAD):
        assert results[name, n - len(probe.BAD) + i][0] == STATUS[code], (name, code)


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_sanitizers_find_nothing_and_results_match_the_model(tmp_path, single):
    require_tool("cmake", "cmake")
    build = probe_build(tmp_path, single, SANITIZE)
    done = run([str(build / "probe")])
    assert done.returncode == 0, done.stderr[-3000:]
    assert "runtime error" not in done.stderr and "Sanitizer" not in done.stderr, done.stderr[-3000:]
    results = probe.results_of(parse(done.stdout, single))
    pts = probe.points(single)
    assert {name for name, _ in results} == set(probe.FUNCTIONS)
    assert check_against_model(results, pts, single) > 1000
    check_bad_points(results, len(pts))


def test_cortex_m4_on_qemu_matches_the_host(tmp_path):
    require_tool("cmake", "cmake")
    require_tool("arm-none-eabi-gcc", "gcc-arm-none-eabi libnewlib-arm-none-eabi")
    require_tool("qemu-system-arm", "qemu-system-arm")
    host = probe_build(tmp_path / "host", True, SANITIZE)
    host_done = run([str(host / "probe")])
    assert host_done.returncode == 0, host_done.stderr[-3000:]
    m4 = probe_build(tmp_path / "m4", True, toolchain=TOOLCHAIN, opt="-Os")
    done = run(["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-semihosting-config",
                "enable=on,target=native", "-kernel", str(m4 / "probe.elf")], timeout=120)
    assert done.returncode == 0, (done.stdout[-2000:], done.stderr[-2000:])
    target, host_results = probe.results_of(parse(done.stdout, True)), probe.results_of(parse(host_done.stdout, True))
    assert set(target) == set(host_results) and target
    pts = probe.points(True)
    worst = 0.0
    for key, (status, vals) in target.items():
        assert status == host_results[key][0], key
        if status == STATUS["FLAPSYM_OK"]:
            name, k = key
            ref = references(name, probe.inputs_of(name, pts[k]), True)[0]
            err = float((relative_errors(vals, host_results[key][1], ref.scales) / ref.kappa).max())
            worst = max(worst, err)
            assert err <= 1e-5, (key, err)
    assert check_against_model(target, pts, True) > 1000
    check_bad_points(target, len(pts))
    print(f"largest schenato2003 Cortex-M4 vs host float difference: {worst:.2e} of the natural scale")
