"""generated/c beyond add_subdirectory: installed with `cmake --install` (the commands of generated/c/README.md)
and found by a consumer project with find_package (tests/c_package/CMakeLists.txt), and built without CMake
from the plain source list generated/c/sources.mk alone (tests/c_package/firmware.mk). Both precisions.

The consumer (tests/c_package/consumer.c) runs the general library and the RoboFly-class folded library at
that vehicle's hover trim: their averaged lift must be the weight m g, within 1e-5 relative in float (the
float tolerance of the other C tests: a few float roundings of a sum of a few terms) and 1e-12 in double.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from c_library import GENERATED, ROOT, run
from conftest import require_tool
from flapsym.codegen.backends.c import status
from flapsym.runtime.vehicle_files import load

PROJECT = ROOT / "tests" / "c_package"
README = GENERATED / "README.md"
LISTS = ("FLAPSYM_SOURCES", "FLAPSYM_ROBOFLY_SOURCES")
PRECISIONS = pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
TOLERANCE = {False: 1e-12, True: 1e-5}


def shell_blocks(path: Path) -> list[str]:
    return re.findall(r"^```sh\n(.*?)^```$", path.read_text(), re.S | re.M)


def checked(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert done.returncode == 0, (cmd, done.stdout[-3000:], done.stderr[-3000:])
    return done


@pytest.fixture(scope="module")
def prefixes(tmp_path_factory) -> dict[bool, Path]:
    """generated/c installed in each precision: float by generated/c/README.md's commands as written (from a
    folder holding a copy of generated/c, as the checkout's root does), double the same way without the
    precision option."""
    require_tool("cmake", "cmake")
    root = tmp_path_factory.mktemp("package")
    (blocks,) = shell_blocks(README)
    commands = [line for line in blocks.splitlines() if line.strip() and not line.startswith("#")]
    assert len(commands) == 3 and "-DFLAPSYM_SINGLE_PRECISION=ON" in commands[0], commands
    out = {}
    for single in (True, False):
        work = root / ("float" if single else "double")
        shutil.copytree(GENERATED, work / "generated" / "c")
        for command in commands:
            if not single:
                command = command.replace(" -DFLAPSYM_SINGLE_PRECISION=ON", "")
            checked(["sh", "-c", command], cwd=work)
        out[single] = work / "build" / "flapsym-install"
    return out


def consumer(prefix: Path, build: Path, **definitions) -> subprocess.CompletedProcess:
    """Configure the consumer project against the prefix (not built); the configure run."""
    args = ["cmake", "-S", str(PROJECT), "-B", str(build), f"-DCMAKE_PREFIX_PATH={prefix}",
            "-DCMAKE_BUILD_TYPE=Release", *(f"-D{k}={v}" for k, v in definitions.items())]
    return subprocess.run(args, capture_output=True, text=True)


def check_output(text: str, single: bool) -> None:
    lines = dict(line.split(" ", 1) for line in text.splitlines())
    flag = int(single)
    assert lines["real"] == f"{4 if single else 8} bytes, code single {flag}, package single {flag}"
    assert lines["general"] == lines["folded"] == lines["hover"] == f"0 {status.string('FLAPSYM_OK')}"
    assert lines["refused"] == f"{status.VALUE['FLAPSYM_ERR_DOMAIN']} {status.string('FLAPSYM_ERR_DOMAIN')}"
    assert lines["untouched"] == "1" and lines["unknown"] == status.UNKNOWN
    vehicle = load(ROOT / "flapsym" / "vehicles" / "robofly.toml")
    weight = vehicle.values["mass"] * vehicle.values["gravity"]
    for value in re.fullmatch(r"general (\S+) folded (\S+)", lines["lift"]).groups():
        assert abs(float(value) - weight) <= TOLERANCE[single] * weight, (value, weight)


def test_the_install_holds_every_library_its_headers_and_the_package_config(prefixes):
    built = re.findall(r"^add_library\((flapsym\w*) STATIC", (GENERATED / "CMakeLists.txt").read_text(), re.M)
    assert {"flapsym", "flapsym_status", "flapsym_robofly", "flapsym_mfi"} <= set(built)
    for single, prefix in prefixes.items():
        libraries = {p.name for p in prefix.rglob("*.a")}
        assert libraries == {f"lib{name}.a" for name in built}, libraries
        headers = sorted(p.name for p in (prefix / "include" / "flapsym").glob("*.h"))
        assert headers == sorted(p.name for p in (GENERATED / "include" / "flapsym").glob("*.h"))
        (config,) = prefix.rglob("flapsymConfig.cmake")
        assert (config.parent / "flapsymConfigVersion.cmake").is_file()
        targets = (config.parent / "flapsymTargets.cmake").read_text()
        # the precision travels as the targets' public compile definition
        assert ("INTERFACE_COMPILE_DEFINITIONS \"FLAPSYM_SINGLE_PRECISION\"" in targets) == single
        assert "flapsym::flapsym_robofly" in targets and "generated/c" not in targets  # the prefix's, not the tree's


@PRECISIONS
def test_a_consumer_finds_the_package_and_runs(prefixes, tmp_path, single):
    require_tool("cmake", "cmake")
    configured = consumer(prefixes[single], tmp_path / "build")
    assert configured.returncode == 0, configured.stdout + configured.stderr
    checked(["cmake", "--build", str(tmp_path / "build")])
    check_output(run([str(tmp_path / "build" / "consumer")]).stdout, single)


def test_a_vehicle_not_installed_or_another_minor_version_is_not_found(prefixes, tmp_path):
    missing = consumer(prefixes[True], tmp_path / "missing", CONSUMER_COMPONENTS="nosuch")
    assert missing.returncode != 0 and "no folded library of nosuch in this package" in missing.stderr, missing.stderr
    newer = consumer(prefixes[True], tmp_path / "newer", CONSUMER_VERSION="0.2")
    assert newer.returncode != 0 and "compatible with requested version" in newer.stderr, newer.stderr


def make_firmware(tmp: Path, program: Path, lists, single: bool, tree: Path = GENERATED) -> subprocess.CompletedProcess:
    """The program built by firmware.mk from the lists of tree's sources.mk alone."""
    require_tool("make", "make")
    require_tool("gcc", "gcc")
    extra = "-DFLAPSYM_SINGLE_PRECISION -Wdouble-promotion" if single else ""
    return subprocess.run(["make", "-f", str(PROJECT / "firmware.mk"), f"GENERATED_C={tree}", f"BUILD={tmp}",
                           f"PROGRAM={program}", f"LISTS={' '.join(lists)}",
                           f"EXTRA_CFLAGS={extra} -DCONSUMER_PACKAGE_SINGLE={int(single)}"],
                          capture_output=True, text=True)


def firmware(tmp: Path, program: Path, lists, single: bool) -> Path:
    """The executable make_firmware builds (which must succeed)."""
    done = make_firmware(tmp, program, lists, single)
    assert done.returncode == 0, (lists, done.stdout[-3000:], done.stderr[-3000:])
    return tmp / "program"


@PRECISIONS
def test_a_firmware_built_from_the_source_list_alone_runs(tmp_path, single):
    """The consumer again, from the two libraries' lists (their shared src/status.c once, by $(sort))."""
    check_output(run([str(firmware(tmp_path, PROJECT / "consumer.c", LISTS, single))]).stdout, single)


def test_a_list_without_one_of_its_sources_does_not_link(tmp_path):
    """The firmware test can fail: sources.mk with the hover controller's source left out of its list."""
    tree = shutil.copytree(GENERATED, tmp_path / "c")
    text = (tree / "sources.mk").read_text()
    line = " \\\n    $(FLAPSYM_DIR)/src/robofly_hover.c"
    assert line in text
    (tree / "sources.mk").write_text(text.replace(line, ""))
    done = make_firmware(tmp_path / "build", PROJECT / "consumer.c", LISTS, True, tree)
    assert done.returncode != 0 and "undefined reference to `flapsym_robofly_hover_init'" in done.stderr, done.stderr


def declared(header: str) -> tuple[list[str], list[str]]:
    """The functions a header declares, and its constants as pointers to their first value."""
    text = (GENERATED / "include" / "flapsym" / header).read_text()
    functions = re.findall(r"^(?:int|const char \*)\s*(flapsym_\w+)\(", text, re.M)
    constants = [name if array else f"&{name}"
                 for name, array in re.findall(r"^extern const flapsym_real (flapsym_\w+)(\[\d+\])?;", text, re.M)]
    return functions, constants


@PRECISIONS
def test_each_list_defines_everything_its_headers_declare(tmp_path, single):
    """For each list of sources.mk, a program holding the address of every function and constant the
    library's headers declare (its sources' stems, and status.h), linked from that list alone: a source
    missing from a list is an undefined reference. The tables have external linkage, so no optimisation
    drops them (and their references) unused."""
    text = (GENERATED / "sources.mk").read_text()
    lists = dict(re.findall(r"^(FLAPSYM_\w*SOURCES) := ((?:.*\\\n)*.*)$", text, re.M))
    assert set(LISTS) | {"FLAPSYM_STATUS_SOURCES", "FLAPSYM_MFI_SOURCES"} <= set(lists)
    for name, value in lists.items():
        stems = re.findall(r"\$\(FLAPSYM_DIR\)/src/(\w+)\.c", value)
        assert "status" in stems, name
        headers = [f"{stem}.h" for stem in stems]
        functions, constants = [], []
        for header in headers:
            f, c = declared(header)
            functions += f
            constants += c
        assert "flapsym_status_string" in functions and len(functions) > (len(stems) - 1), name
        program = tmp_path / f"{name.lower()}.c"
        program.write_text("\n".join([
            "#include <stdio.h>", '#include "flapsym/real.h"', *(f'#include "flapsym/{h}"' for h in headers),
            "typedef void (*any_function)(void);",
            "extern const any_function flapsym_test_functions[];",
            "const any_function flapsym_test_functions[] = {" + ", ".join(f"(any_function){f}" for f in functions) + "};",
            "extern const flapsym_real *const flapsym_test_constants[];",
            "const flapsym_real *const flapsym_test_constants[] = {" + ", ".join(constants or ["0"]) + "};",
            f'int main(void) {{ printf("{len(functions)} {len(constants)}\\n"); return 0; }}', ""]))
        exe = firmware(tmp_path / name, program, [name], single)
        assert run([str(exe)]).stdout.split() == [str(len(functions)), str(len(constants))], name
