"""MISRA C:2012 over the generated C: cppcheck's MISRA addon, in every build configuration of
codegen/backends/c/misra.py, over every .c and .h file under generated/c (whatever libraries it holds). No
mandatory or required finding; an advisory one only under a deviation of the compliance record, within
its scope; and the record, as codegen/backends/c/README.md prints it, the same as the module's."""
from __future__ import annotations

import pytest

from c_library import GENERATED, ROOT
from flapsym.codegen.backends.c import misra
from conftest import require_tool

README = ROOT / "flapsym" / "codegen" / "backends" / "c" / "README.md"


@pytest.fixture(scope="module")
def report() -> misra.Report:
    require_tool("cppcheck", "cppcheck")
    return misra.check(GENERATED)


def _listing(findings) -> str:
    return "\n".join(str(f) for f in findings)


def test_every_generated_file_is_checked():
    files = [p.relative_to(GENERATED).as_posix() for p in misra.sources(GENERATED)]
    assert {p for p in files if p.endswith(".c")} >= {"src/doman2009.c", "src/schenato2003.c"}
    assert "include/flapsym/real.h" in files and "include/flapsym/status.h" in files


def test_no_mandatory_or_required_finding(report):
    for name, findings in report.per_configuration.items():
        severe = [f for f in findings if f.category in (misra.MANDATORY, misra.REQUIRED)]
        assert not severe, f"{name} build:\n{_listing(severe)}"


def test_advisory_findings_only_under_a_documented_deviation(report):
    assert not report.violations(), _listing(report.violations())


def test_every_deviation_is_still_needed(report):
    # a deviation the code no longer needs is a compliant rule: the record must say so
    reported = {f.rule for f in report.findings}
    assert set(misra.DEVIATIONS) <= reported, set(misra.DEVIATIONS) - reported


def test_the_record_deviates_from_advisory_rules_only():
    for g in misra.RECORD:
        assert g.status in ("compliant", "deviation")
        assert g.category in (misra.MANDATORY, misra.REQUIRED, misra.ADVISORY)
        if g.status == "deviation":
            assert g.category == misra.ADVISORY, g.rule


def test_readme_prints_the_record():
    text = README.read_text()
    table = misra.compliance_table()
    start = text.index(table[0])
    assert text[start:].splitlines()[:len(table)] == table, "run the README's table from misra.compliance_table()"


def test_the_check_finds_what_it_should(tmp_path):
    # the addon works: an early return (15.5, advisory) and int plus unsigned (10.4, required) are found
    require_tool("cppcheck", "cppcheck")
    (tmp_path / "probe.c").write_text(
        "int flapsym_probe(int a, unsigned int b);\n"
        "int flapsym_probe(int a, unsigned int b)\n{\n"
        "    if (a > 0) {\n        return 1;\n    }\n"
        "    return (int)(a + b);\n}\n")
    found = misra.check(tmp_path, include=None, configurations=(("plain", ("FLAPSYM_PROBE",)),))
    assert {"10.4", "15.5"} <= {f.rule for f in found.findings}
    assert any(f.category == misra.REQUIRED for f in found.violations())
    assert all(f.where == "flapsym_probe" for f in found.findings)
