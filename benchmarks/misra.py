"""MISRA C:2012 findings of the generated C against CasADi's C of the same functions (cppcheck's MISRA addon).

Ours: every .c and .h under generated/c, in each build configuration of codegen/backends/c/misra.py (double and
float, in-line and size-optimised checks), and their union (a finding in several configurations counted
once). CasADi's: the C the C backend's benchmark times (benchmarks/c_backend.py: CasADi's code generator
over the same SymPy model expressions, cse on), one file per paper, each checked alone (the two define
the same external names, so they are not one program) with casadi_real double and float; the two papers'
counts are summed. Categories are MISRA's (codegen/backends/c/misra.py); "deviated" counts the advisory findings
under a deviation of our compliance record. The section is printed; with --write it replaces
"## MISRA C:2012" in BENCHMARKS.md.

    python benchmarks/misra.py [--write] [--generated DIR] [--before REVISION]
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from flapsym.codegen.backends.c import misra  # noqa: E402
from sections import publish, section_parser  # noqa: E402

GENERATED = ROOT / "generated" / "c"
PAPER_UNITS = {"doman2009", "schenato2003", "real", "status"}  # what CasADi's C of the same functions stands for
CASADI_CONFIGURATIONS = (("double", ("casadi_real=double",)), ("float", ("casadi_real=float",)))
CATEGORIES = (misra.MANDATORY, misra.REQUIRED, misra.ADVISORY)


def casadi_reports(tmp: Path) -> dict[str, misra.Report]:
    """paper -> the report over CasADi's C of that paper's functions."""
    import c_backend

    out = {}
    for paper, generate in (("doman2009", c_backend.generate_casadi), ("schenato2003", c_backend.schenato_casadi)):
        directory = tmp / paper
        directory.mkdir()
        generate(directory, "double")  # casadi_real is a macro: the file serves both precisions
        out[paper] = misra.check(directory, include=None, configurations=CASADI_CONFIGURATIONS)
    return out


def row(label: str, findings: list[misra.Finding], ours: bool = True) -> str:
    """Counts by category; for ours now also those under a deviation of the record (not applicable to
    CasADi's C or to an earlier revision)."""
    counts = Counter(f.category for f in findings)
    deviated = str(sum(1 for f in findings if misra.allowed(f))) if ours else "-"
    return (f"| {label} | " + " | ".join(str(counts[c]) for c in CATEGORIES)
            + f" | {deviated} | {len(findings)} |")


def plain(root: Path) -> Counter:
    """Findings by category of the plain invocation, `cppcheck --addon=misra --std=c99 --enable=style
    --inline-suppr -I include src/*.c` (no rules file: one finding per location; cppcheck's own choice
    of configurations), in a copy of root."""
    with tempfile.TemporaryDirectory(prefix="flapsym-misra-plain-") as tmp:
        copy = Path(tmp) / "tree"
        shutil.copytree(root, copy)
        done = subprocess.run(["cppcheck", "--addon=misra", "--std=c99", "--enable=style", "--inline-suppr", "-q",
                               "-I", "include", "--template={id}", *sorted(str(p.relative_to(copy))
                                                                          for p in copy.glob("src/*.c"))],
                              cwd=copy, capture_output=True, text=True, check=True)
    return Counter(misra.category(i.removeprefix("misra-c2012-")) for i in done.stderr.split()
                   if i.startswith("misra-c2012-"))


def tree_at(revision: str, tmp: Path) -> Path:
    """generated/c as committed at a revision, extracted under tmp."""
    archive = subprocess.run(["git", "archive", revision, "generated/c"], cwd=ROOT, capture_output=True, check=True)
    subprocess.run(["tar", "-x", "-C", str(tmp)], input=archive.stdout, check=True)
    return tmp / "generated" / "c"


def top_rules(findings: list[misra.Finding], n: int = 8) -> str:
    counts = Counter(f.rule for f in findings)
    return ", ".join(f"{rule} ({misra.category(rule)}) {k}" for rule, k in counts.most_common(n))


def report(ours: misra.Report, casadi: dict[str, misra.Report], version: str,
           before: tuple[str, misra.Report, Path] | None = None) -> str:
    lines = ["## MISRA C:2012", "",
             f"Measured by `python benchmarks/misra.py` with {version}'s MISRA addon (given our one-line name "
             "of each rule and its category; the rule texts are MISRA's), over every `.c` and `.h` file of "
             "`generated/c` in each build configuration, and over CasADi's C of the same functions (the C "
             "`benchmarks/c_backend.py` times, one file per paper, each checked alone, `casadi_real` double "
             "and float; the papers' counts summed). The categories are MISRA's (`codegen/backends/c/misra.py`); "
             "\"deviated\" counts our advisory findings under a deviation of the compliance record "
             "(`codegen/backends/c/README.md`, \"MISRA C:2012 compliance\").", "",
             "| C, configuration | mandatory | required | advisory | deviated | total |",
             "| --- | ---: | ---: | ---: | ---: | ---: |"]
    if before is not None:
        revision, old, _ = before
        for name, findings in old.per_configuration.items():
            lines.append(row(f"ours at {revision}, {name}", findings, ours=False))
        lines.append(row(f"ours at {revision}, all four (each finding once)", old.findings, ours=False))
    for name, findings in ours.per_configuration.items():
        lines.append(row(f"ours, {name}", findings))
    lines.append(row("ours, all four (each finding once)", ours.findings))
    for name, _ in CASADI_CONFIGURATIONS:
        lines.append(row(f"CasADi, {name}", [f for r in casadi.values() for f in r.per_configuration[name]],
                         ours=False))
    lines += [""]
    counts = {"now": plain(GENERATED)} | ({f"at {before[0]}": plain(before[2])} if before is not None else {})
    lines.append("The plain invocation (`cppcheck --addon=misra --std=c99 --enable=style --inline-suppr -I "
                 "include src/*.c`: no rule names, so one finding per location, in cppcheck's own choice of "
                 "configurations) shows " + "; ".join(
                     f"{sum(c.values())} ({', '.join(f'{c[k]} {k}' for k in CATEGORIES if c[k])}) {when}"
                     for when, c in counts.items()) + ".")
    lines.append("")
    extra = [f for f in ours.findings if Path(f.file).stem not in PAPER_UNITS]
    lines.append("Ours includes sources CasADi's count has no counterpart of: each vehicle's folded library "
                 "(`src/<vehicle>.c` and its header) and each paper's flight unit (`src/<paper>_flight.c` and "
                 f"its header): {len(extra)} of our {len(ours.findings)} findings (all four configurations, "
                 f"each once) are theirs, by rule: {top_rules(extra, 20) or 'none'}.")
    lines.append("")
    if before is not None:
        lines.append(f"Ours at {before[0]} by rule: {top_rules(before[1].findings, 20)}.")
    lines += [f"Ours by rule: {top_rules(ours.findings, 20) or 'none'}.",
              f"CasADi's by rule (double): "
              f"{top_rules([f for r in casadi.values() for f in r.per_configuration['double']], 12)}, ..."]
    return "\n".join(lines) + "\n"


def parser() -> argparse.ArgumentParser:
    parser = section_parser(__doc__.splitlines()[0])
    parser.add_argument("--generated", type=Path, default=None,
                        help="another generated C tree to count (default: generated/c); not with --write")
    parser.add_argument("--before", metavar="REVISION", default=None,
                        help="also count generated/c as committed at REVISION (a git revision)")
    return parser


def main(argv=None) -> int:
    options = parser()
    args = options.parse_args(argv)
    if args.generated is not None and args.write:
        options.error("--generated counts another tree than BENCHMARKS.md's: not with --write")
    if shutil.which("cppcheck") is None:
        print("cppcheck not found; install the Debian package cppcheck", file=sys.stderr)
        return 2
    ours = misra.check(args.generated or GENERATED)
    with tempfile.TemporaryDirectory(prefix="flapsym-misra-casadi-") as tmp:
        casadi = casadi_reports(Path(tmp))
        old = tree_at(args.before, Path(tmp)) if args.before else None
        before = (args.before, misra.check(old), old) if old is not None else None
        text = report(ours, casadi, misra.cppcheck_version(), before)
    publish(text, args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
