"""The cortex_m4 backend: generated/cortex_m4/README.md covers every function generated/c exports with
consistent figures, the toolchain it names is the one measured with, and a regenerate without the Arm
toolchain stops before deriving, names the packages and writes nothing."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from flapsym.codegen import cache, pipeline
from flapsym.codegen.backends import cortex_m4
from flapsym.codegen.backends.cortex_m4 import headers, measure

ROOT = Path(__file__).resolve().parents[4]
GENERATED = ROOT / "generated"
TABLE = GENERATED / "cortex_m4" / "README.md"
INCLUDE = GENERATED / "c" / "include" / "flapsym"
# the float build's error bound: the C tests' float tolerance (tests/codegen/backends/c/test_c_backend.py),
# a few float roundings through sums of a few terms, or a phase reduced in float
FLOAT_ERROR = 1e-5


def rows(text: str) -> list[list[str]]:
    """The per-function table's rows, each cell without its backquotes."""
    found = re.findall(r"^\| `(flapsym\w*)` \| `(\w+)` \| (.*) \|$", text, re.M)
    return [[lib, fn, *[c.strip() for c in rest.split("|")]] for lib, fn, rest in found]


def test_every_exported_function_is_measured_once_with_consistent_figures():
    declared = {name for path in INCLUDE.glob("*.h")
                for name in re.findall(r"^(?:int|const char \*)\s*(flapsym_\w+)\(", path.read_text(), re.M)}
    table = rows(TABLE.read_text())
    measured = [r[1] for r in table]
    assert sorted(measured) == sorted(declared) and len(set(measured)) == len(measured)
    errors = []
    for lib, fn, frame, stack, text, instructions, error in table:
        assert int(stack.rstrip("*")) >= int(frame) >= 0 and int(text) > 0 and int(instructions) > 5, fn
        if error != "-":
            errors.append(float(error))
            assert 0 <= float(error) < FLOAT_ERROR, fn
    assert len(errors) >= len(table) - 6  # all but the status string and the controllers' init and sample
    assert any(e > 1e-8 for e in errors)  # the float build's rounding is seen, not compared away
    libraries = set(re.findall(r"^\| `(flapsym\w*)` \| \d+ \| \d+ \| \d+ \| \d+ \|$", TABLE.read_text(), re.M))
    assert libraries == {r[0] for r in table}


def test_the_table_names_the_toolchain_this_machine_measures_with():
    if not all(map(shutil.which, cortex_m4.TOOLS)):
        pytest.skip("the Arm toolchain or QEMU is missing (Debian: " + " ".join(cortex_m4.TOOLS.values()) + ")")
    assert f"Toolchain: {measure.toolchain()}." in TABLE.read_text()


def test_the_command_table_reads_a_large_output_in_pieces():
    """hover_linearisation's 12 x 12 A does not fit a reply: a static, read by commands of their own."""
    types = headers.structs(INCLUDE)
    fn = next(f for f in headers.prototypes(INCLUDE, "doman2009_flight.h", types)
              if f.name == "flapsym_doman2009_hover_linearisation")
    table = headers.command_table("robofly", [fn], types, with_status=False)
    pieces = -(-144 // headers.REPLY_VALUES)
    assert pieces > 1
    for piece in range(pieces):
        assert f'"{headers.read_name(fn.name, "A_hover", piece)}", 0,' in table


def test_without_a_folded_library_nothing_is_measured_and_the_table_says_why():
    text = cortex_m4.render([], {}, "tools")
    assert "Nothing is measured: no vehicle of this tree has a folded library" in text and "| library |" not in text


def test_the_cache_key_pins_the_programs_versions(monkeypatch):
    before = cache.input_key([])
    monkeypatch.setattr(pipeline, "program_versions", lambda: {"arm-none-eabi-gcc": "another"})
    assert cache.input_key([]) != before


def without_arm_tools(tmp_path: Path) -> dict:
    """An environment whose PATH holds a directory of links to every program of PATH but the cortex_m4
    backend's (the host compiler and the rest stay)."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for d in os.environ["PATH"].split(os.pathsep):
        if not os.path.isdir(d):
            continue
        for name in os.listdir(d):
            if name not in cortex_m4.TOOLS and not (bin_dir / name).exists():
                (bin_dir / name).symlink_to(os.path.join(d, name))
    return dict(os.environ, PATH=str(bin_dir), FLAPSYM_CACHE=str(tmp_path / "cache"))


@pytest.mark.parametrize("check", [False, True])
def test_a_regenerate_without_the_arm_toolchain_stops_before_deriving(tmp_path, check):
    out = tmp_path / "tree"
    done = subprocess.run([sys.executable, "-m", "flapsym", "regenerate", "--output", str(out),
                           *(["--check"] if check else [])], cwd=ROOT, env=without_arm_tools(tmp_path),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 1, done.stderr
    assert "arm-none-eabi-gcc" in done.stderr and "qemu-system-arm" in done.stderr, done.stderr
    assert "gcc-arm-none-eabi libnewlib-arm-none-eabi" in done.stderr and "Traceback" not in done.stderr
    assert "deriving" not in done.stderr  # said before the derivation, not after it
    assert not out.exists()
    if check:  # writes nothing at all (a regenerate takes the cache's lock)
        assert not (tmp_path / "cache").exists()
