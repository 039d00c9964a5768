"""flapsym_status_string (generated/c/src/status.c), called from C in both precisions under ASan and UBSan:
every code of status.h gives its name and the meaning status.h states beside it, the same pointer on each
call; a code status.h does not define (next to the codes, far from them, INT_MIN and INT_MAX) gives the
one text for unknown codes."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from c_library import FLOAT_WARNINGS, GENERATED, WARNINGS, run, status_codes
from conftest import require_tool
from flapsym.codegen.backends.c import status

PROGRAM = Path(__file__).resolve().parent / "status_strings.c"
SANITIZE = "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
UNKNOWN_CODES = (2, -10, 42, -1000, 2147483647, -2147483648)


def header_meanings() -> dict[str, str]:
    """Each code's meaning as status.h's comment beside it gives it."""
    text = (GENERATED / "include" / "flapsym" / "status.h").read_text()
    return dict(re.findall(r"^#define (FLAPSYM_\w+) \(-?\d+\) /\* (.*) \*/$", text, re.M))


def strings(tmp: Path, single: bool, source: Path = GENERATED / "src" / "status.c") -> dict[int, str]:
    require_tool("gcc", "gcc")
    exe = tmp / ("status_float" if single else "status_double")
    cmd = ["gcc", *(FLOAT_WARNINGS if single else WARNINGS).split(), "-O1", *SANITIZE.split(),
           *(["-DFLAPSYM_SINGLE_PRECISION"] if single else []), f"-I{GENERATED / 'include'}", str(PROGRAM),
           str(source), "-o", str(exe)]
    built = subprocess.run(cmd, capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    codes = [*status_codes().values(), *UNKNOWN_CODES]
    done = run([str(exe), *map(str, codes)])
    assert done.returncode == 0 and not done.stderr, done.stdout + done.stderr
    lines = done.stdout.splitlines()
    assert lines[-1] == f"sizeof(flapsym_real) {4 if single else 8}"
    return {int(code): text for code, text in (line.split("\t") for line in lines[:-1])}


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_every_code_has_its_string_and_an_unknown_one_the_unknown_text(tmp_path, single):
    found = strings(tmp_path, single)
    codes = status_codes()
    meanings = header_meanings()
    assert set(meanings) == set(codes) and len(codes) == len(status.CODES)
    for name, value in codes.items():
        assert found[value] == f"{name}: {meanings[name]}" == status.string(name), name
    assert len({found[v] for v in codes.values()}) == len(codes)
    for value in UNKNOWN_CODES:
        assert found[value] == status.UNKNOWN, value


def test_a_string_table_with_a_code_missing_fails(tmp_path):
    """The check can fail: status.c with FLAPSYM_ERR_RANGE's case removed gives the unknown text for it."""
    text = (GENERATED / "src" / "status.c").read_text()
    case = re.search(r"    case FLAPSYM_ERR_RANGE:\n.*?break;\n", text, re.S).group(0)
    mutant = tmp_path / "status.c"
    mutant.write_text(text.replace(case, ""))
    found = strings(tmp_path, False, mutant)
    assert found[status_codes()["FLAPSYM_ERR_RANGE"]] == status.UNKNOWN
