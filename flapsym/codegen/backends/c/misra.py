"""MISRA C:2012 for the generated C: the guidelines' categories, the project's compliance record and the check.

This module is the one source of truth for MISRA: `CATEGORIES` classifies every rule of MISRA C:2012
(with Amendments 1 and 2, the rules cppcheck's addon knows) as mandatory, required or advisory;
`RECORD` is the compliance record of the generated library (codegen/backends/c/README.md prints it,
and tests/codegen/backends/c/test_c_misra.py checks that the README says the same); `check` runs
cppcheck's MISRA addon over every .c and .h file under a directory, once per build configuration of
`CONFIGURATIONS`. tests/codegen/backends/c/test_c_misra.py and benchmarks/misra.py both call it.

A deviation covers one advisory rule, and only where the record's `scope` says (the functions or macros
whose text it is about; an empty scope is the whole library). No mandatory or required rule is deviated.
"""
from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

MANDATORY, REQUIRED, ADVISORY = "mandatory", "required", "advisory"


def _rules(category: str, text: str) -> dict[str, str]:
    """{"10.4": category, ...} from "10.1-10.4 10.6" (ranges within one section)."""
    out = {}
    for item in text.split():
        first, _, last = item.partition("-")
        section, start = first.split(".")
        end = last.split(".")[1] if last else start
        out.update({f"{section}.{k}": category for k in range(int(start), int(end) + 1)})
    return out


# MISRA C:2012 (third edition) with Amendment 1 (12.5, 21.13-21.20, 22.7-22.10) and Amendment 2 (1.4,
# 21.21): every rule's category. A rule missing here is not classified: `category` raises.
CATEGORIES: dict[str, str] = {
    **_rules(MANDATORY, "9.1 12.5 13.6 17.3 17.4 17.6 19.1 21.13 21.17-21.20 22.2 22.4-22.6"),
    **_rules(REQUIRED, "1.1 1.3 1.4 2.1-2.2 3.1-3.2 4.1 5.1-5.8 6.1-6.2 7.1-7.4 8.1-8.6 8.8 8.10 8.12 8.14"
                       " 9.2-9.5 10.1-10.4 10.6-10.8 11.1-11.3 11.6-11.9 12.2 13.1-13.2 13.5 14.1-14.4 15.2-15.3"
                       " 15.6-15.7 16.1-16.7 17.1-17.2 17.7 18.1-18.3 18.6-18.8 20.2-20.4 20.6-20.9"
                       " 20.11-20.14 21.1-21.11 21.14-21.16 21.21 22.1 22.3 22.7-22.10"),
    **_rules(ADVISORY, "1.2 2.3-2.7 4.2 5.9 8.7 8.9 8.11 8.13 10.5 11.4-11.5 12.1 12.3-12.4 13.3-13.4 15.1"
                       " 15.4-15.5 17.5 17.8 18.4-18.5 19.2 20.1 20.5 20.10 21.12"),
}


def category(rule: str) -> str:
    try:
        return CATEGORIES[rule]
    except KeyError:
        raise KeyError(f"MISRA C:2012 rule {rule} has no category in codegen/backends/c/misra.py") from None


@dataclass(frozen=True)
class Guideline:
    """One entry of the compliance record: a rule cppcheck reported on the generated C at some time, its
    status now (`compliant`: the generator no longer produces it; `deviation`: documented, with its
    reason) and, for a deviation, the functions or macros of the generated C it covers."""
    rule: str
    status: str
    reason: str
    scope: tuple[str, ...] = ()

    @property
    def category(self) -> str:
        return category(self.rule)


# The template's static helpers: the same text in every source file that uses one.
TEMPLATE_HELPERS = ("flapsym_all_finite", "flapsym_bessel_j1", "flapsym_check_domains", "flapsym_combine",
                    "flapsym_store", "flapsym_wrap")

RECORD: tuple[Guideline, ...] = (
    Guideline("2.2", "compliant", "no operation without effect: the byte offsets of a size-optimised build's "
              "checked values print as `0u`, `sizeof(flapsym_real)`, `2u*sizeof(flapsym_real)`, ..., not as "
              "`0*sizeof(..)` and `1*sizeof(..)`."),
    Guideline("2.5", "deviation", "`real.h` defines only the <math.h> and <float.h> macros some generated "
              "source uses, a source the singularity tolerance only when it has guards; the build's choice is "
              "`FLAPSYM_COMPACT`, defined 1 or 0 (a macro defined in an excluded block counts as unused). "
              "One macro of `real.h`, shared by both builds, is used by one build only: `FLAPSYM_FLOOR`, the "
              "-O2 build's wingbeat phase t - P floor(t/P) in line, which the size-optimised build leaves "
              "to fmod alone: on the Cortex-M4 (no rounding instruction: floorf is a library call) the "
              "floor form takes the doman2009 set's `.text` from 4066 to 4122 bytes, over its 4 KiB.",
              ("FLAPSYM_FLOOR",)),
    Guideline("5.6", "compliant", "the type of a size-optimised build's domain tables is named after its "
              "source file (`flapsym_domain_doman2009`): no typedef name is defined in two files."),
    Guideline("5.7", "compliant", "as 5.6 (cppcheck takes a typedef's name for its anonymous struct's tag)."),
    Guideline("5.9", "deviation", "every source file carries its own copy of each static helper of the "
              "template that it uses, with the same name and the same text (fixed text of "
              "`codegen/backends/c/templates/src/paper.c.j2`): each file builds alone, and the -O2 build inlines them "
              "(`flapsym_wrap` in `wrench`). Two different functions of one name, the confusion the rule "
              "guards against, cannot arise; the checks generated per paper, which differ, are named after "
              "their file (`flapsym_check_doman2009_u`).", TEMPLATE_HELPERS),
    Guideline("8.9", "compliant", "a table of domain bounds used by one function is defined in that "
              "function (`static const`, block scope)."),
    Guideline("10.4", "compliant", "the byte offsets of checked values are unsigned throughout (`2u*sizeof"
              "(flapsym_real)`, not `2*sizeof(flapsym_real)`, int times size_t)."),
    Guideline("11.5", "deviation", "the size-optimised build checks any struct's or array's values against "
              "their bounds by one shared loop over a table of (bounds, byte offset): the loop takes the "
              "values as `const void *` and reads each as the flapsym_real at its `offsetof` from their first "
              "byte (char arithmetic within the object, the strictly conforming way to address a struct's "
              "fields from a table), through the two conversions from `void *` that the rule advises "
              "against. Checking in line needs no conversion, but the in-line build at `-Os` "
              "(`FLAPSYM_INLINE_CHECKS`, which also sums the averages' terms and E's entries in line) makes "
              "the Cortex-M4 `.text` of the doman2009 set 5696 bytes against 4074 (measured before hover_trim took one square root; the set is 4066 bytes now), over its 4 KiB budget; the "
              "-O2 build checks in line.", ("flapsym_check_domains",)),
    Guideline("12.1", "compliant", "every operand of a binary operator that is itself a binary operation is "
              "parenthesised (`a + (b*c)`, `(x > 0) && (y > 0)`, `(s == 0) ? a : b`)."),
    Guideline("12.3", "compliant", "one declaration per statement (branch targets, guards and scales, the "
              "table type's members)."),
    Guideline("15.5", "deviation", "each function returns as soon as a check fails, with that check's "
              "status, before any output is written; the stores and `return FLAPSYM_OK` come last, after "
              "every check. A single exit nests the rest of the function in one `else` per check (seven deep "
              "in `allocation`) and stops the domain loop on a flag: measured on the doman2009 source so rewritten, the "
              "Cortex-M4 `-Os` `.text` grew from 4074 to 4094 bytes (20 bytes, measured when 22 were left under 4 KiB; 30 are left now) "
              "(`flapsym_check_domains`, `flapsym_all_finite` +8 each, `stroke` +4), for no change of "
              "behaviour."),
    Guideline("18.4", "compliant", "no `+` or `-` on a pointer: the second result block is stored from "
              "`&r[25]`, the domain loop reads `&base[d[i].offset]`."),
    Guideline("20.10", "deviation", "`FLAPSYM_REAL(x)` pastes the `f` suffix to a literal (`x##f`) in the "
              "single-precision build, so that each constant is the float nearest its decimal text: "
              "converting the double literal instead (`(float)(x)`) rounds twice and can differ from it in "
              "the last place. The library's only `#` or `##`.", ("FLAPSYM_REAL",)),
)
DEVIATIONS: dict[str, Guideline] = {g.rule: g for g in RECORD if g.status == "deviation"}

# The builds the library is compiled in: (name, the macros cppcheck defines). FLAPSYM_INLINE_CHECKS
# selects the in-line checks explicitly (the -O2 build), FLAPSYM_COMPACT_CHECKS the size-optimised one
# (-Os, as on the Cortex-M4); each configuration is checked alone (a -D limits cppcheck to it).
CONFIGURATIONS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("double", ("FLAPSYM_INLINE_CHECKS",)),
    ("double, size-optimised", ("FLAPSYM_COMPACT_CHECKS",)),
    ("float", ("FLAPSYM_INLINE_CHECKS", "FLAPSYM_SINGLE_PRECISION")),
    ("float, size-optimised", ("FLAPSYM_COMPACT_CHECKS", "FLAPSYM_SINGLE_PRECISION")),
)
ARGUMENTS = ("--std=c99", "--language=c", "--enable=style", "--inline-suppr", "-q")
TEMPLATE = "{file}\t{line}\t{column}\t{severity}\t{id}"


@dataclass(frozen=True)
class Finding:
    file: str  # relative to the directory checked
    line: int
    column: int
    rule: str
    where: str = ""  # the function or macro whose text holds it ("" at file scope)

    @property
    def category(self) -> str:
        return category(self.rule)

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}: MISRA C:2012 rule {self.rule} ({self.category})" + \
            (f" in {self.where}" if self.where else "")


def cppcheck_version(cppcheck: str = "cppcheck") -> str:
    return subprocess.run([cppcheck, "--version"], capture_output=True, text=True, check=True).stdout.strip()


def sources(root: Path) -> list[Path]:
    """Every .c and .h file under root, sorted."""
    return sorted(p for p in Path(root).rglob("*") if p.suffix in (".c", ".h") and p.is_file())


_DEFINE = re.compile(r"#\s*define\s+(\w+)")
_DEFINITION = re.compile(r"^[A-Za-z_][\w\s\*]*?\b(\w+)\s*\(")  # a function's head, at column 0


def _where(lines: list[str], line: int) -> str:
    """The macro defined on `line`, or the function whose definition holds it ("" outside every one)."""
    text = lines[line - 1] if 0 < line <= len(lines) else ""
    m = _DEFINE.match(text.lstrip())
    if m:
        return m.group(1)
    for k in range(line - 1, -1, -1):
        t = lines[k]
        if t.startswith("}") and k < line - 1:
            return ""  # the end of an earlier definition: file scope
        m = _DEFINITION.match(t)
        if m and not t.rstrip().endswith(";") and not t.startswith("typedef"):
            return m.group(1)
    return ""


def _addon(directory: Path) -> Path:
    """The addon's configuration: misra.py with a rules file naming each rule and its category (our own
    one-line texts, not MISRA's). With it every finding has its own message; without one the addon
    prints one message for every rule, and cppcheck shows one finding per location, hiding a second
    rule broken by the same token."""
    rules = directory / "misra-rules.txt"
    lines = ["Appendix A Summary of guidelines"]
    for rule, cat in sorted(CATEGORIES.items(), key=lambda kv: tuple(int(x) for x in kv[0].split("."))):
        lines += [f"Rule {rule} {cat.capitalize()}", f"MISRA C:2012 rule {rule} ({cat})"]
    rules.write_text("\n".join(lines) + "\n")
    addon = directory / "misra.json"
    addon.write_text(json.dumps({"script": "misra.py", "args": [f"--rule-texts={rules}"]}))
    return addon


def _run(cppcheck: str, root: Path, defines: tuple[str, ...], include: str | None, max_configs: bool) -> list[Finding]:
    """cppcheck's MISRA addon over a private copy of root (the addon writes its dump files beside the
    sources, so concurrent runs must not share them)."""
    with tempfile.TemporaryDirectory(prefix="flapsym-misra-") as tmp:
        copy = Path(tmp) / "tree"
        shutil.copytree(root, copy)
        files = [str(p.relative_to(copy)) for p in sources(copy)]
        args = [cppcheck, f"--addon={_addon(Path(tmp))}", *ARGUMENTS, f"--template={TEMPLATE}",
                *[f"-D{d}" for d in defines]]
        if max_configs:
            args.append("--max-configs=1")
        if include is not None:
            args += ["-I", include]
        proc = subprocess.run(args + files, cwd=copy, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"cppcheck failed ({proc.returncode}): {proc.stderr.strip()}")
        findings = []
        texts: dict[str, list[str]] = {}
        for row in proc.stderr.splitlines():
            parts = row.split("\t")
            if len(parts) != 5:
                raise RuntimeError(f"unexpected cppcheck output: {row!r}")
            file, line, column, severity, ident = parts
            if ident.startswith("misra-c2012-"):
                rule = ident.removeprefix("misra-c2012-")
                category(rule)  # every rule reported is classified
                if file not in texts:
                    texts[file] = (copy / file).read_text().splitlines()
                findings.append(Finding(file, int(line), int(column), rule, _where(texts[file], int(line))))
            elif ident.startswith("misra") or severity == "error":
                # the addon's own trouble (misra-config) or a file cppcheck could not analyse
                raise RuntimeError(f"cppcheck: {row}")
        return sorted(set(findings), key=lambda f: (f.file, f.line, f.column, f.rule))


@dataclass
class Report:
    """Findings per configuration, and their union (a finding in several configurations counted once)."""
    per_configuration: dict[str, list[Finding]]

    @property
    def findings(self) -> list[Finding]:
        return sorted({f for fs in self.per_configuration.values() for f in fs},
                      key=lambda f: (f.file, f.line, f.column, f.rule))

    def counts(self, findings: list[Finding] | None = None) -> Counter:
        """Findings by category."""
        return Counter(f.category for f in (self.findings if findings is None else findings))

    def rules(self, findings: list[Finding] | None = None) -> Counter:
        return Counter(f.rule for f in (self.findings if findings is None else findings))

    def violations(self) -> list[Finding]:
        """Findings the record does not allow: every mandatory or required one, and an advisory one
        outside its rule's deviation."""
        return [f for f in self.findings if not allowed(f)]


def allowed(finding: Finding) -> bool:
    d = DEVIATIONS.get(finding.rule)
    return d is not None and finding.category == ADVISORY and (not d.scope or finding.where in d.scope)


def check(root: Path, include: str | None = "include",
          configurations: tuple[tuple[str, tuple[str, ...]], ...] = CONFIGURATIONS,
          cppcheck: str = "cppcheck") -> Report:
    """cppcheck's MISRA addon over every .c and .h under root, per configuration (`include`: the include
    directory, relative to root). A configuration without macros checks cppcheck's first configuration
    only (`--max-configs=1`), as for a third party's code."""
    root = Path(root)
    if not sources(root):
        raise FileNotFoundError(f"no .c or .h files under {root}")
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = {name: pool.submit(_run, cppcheck, root, defines, include, not defines)
                for name, defines in configurations}
        return Report({name: job.result() for name, job in jobs.items()})


def compliance_table() -> list[str]:
    """The compliance record as the Markdown table of codegen/backends/c/README.md."""
    lines = ["| rule | category | status | reason |", "| --- | --- | --- | --- |"]
    for g in sorted(RECORD, key=lambda g: tuple(int(x) for x in g.rule.split("."))):
        where = f" Covers: {', '.join(f'`{s}`' for s in g.scope)}." if g.scope else ""
        lines.append(f"| {g.rule} | {g.category} | {g.status} | {g.reason}{where} |")
    return lines


def main(argv=None) -> int:
    """python -m flapsym.codegen.backends.c.misra [DIR]: the findings over DIR (default generated/c) in every build, each
    marked when the record does not allow it; exit status 1 when one is not allowed."""
    import argparse

    from flapsym.runtime import locations

    parser = argparse.ArgumentParser(description=main.__doc__.splitlines()[0])
    parser.add_argument("directory", nargs="?", type=Path, default=(locations.default_output() or Path("generated")) / "c")
    args = parser.parse_args(argv)
    report = check(args.directory)
    for f in report.findings:
        print(f, "" if allowed(f) else "NOT ALLOWED")
    for name, findings in report.per_configuration.items():
        counts = report.counts(findings)
        print(f"{name}: " + ", ".join(f"{counts[c]} {c}" for c in (MANDATORY, REQUIRED, ADVISORY)))
    print(f"{len(report.violations())} findings the record does not allow")
    return 1 if report.violations() else 0


if __name__ == "__main__":
    raise SystemExit(main())
