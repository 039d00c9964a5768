"""The flapsym command line: verify, regenerate, report.

Exit codes: 0 ok; 1 a derived result failed verification, or generated/ is stale (--check);
2 bad input (unknown paper, bad vehicle file, bad option).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from derivation import papers

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def project_root() -> Path:
    return Path(__file__).resolve().parent.parent


def _print_table(cats, out) -> None:
    try:
        from rich.console import Console
        from rich.table import Table
    except ImportError:  # pragma: no cover - rich is a declared dependency
        Console = None
    for paper, cat in cats.items():
        rows = []
        for e in cat.entries:
            q = "" if e.quadrature is None else f"{e.quadrature.max_rel_error:.1e} ({e.quadrature.points})"
            status = "FAILED" if e.failed else e.verdict
            rows.append((e.id, e.title, status, q))
        if Console is None:
            for r in rows:
                print(" | ".join(r), file=out)
            continue
        table = Table(title=f"{paper}: {len(cat.entries)} entries, {len(cat.errata)} errata, "
                            f"{len(cat.failed)} failed")
        for col in ("id", "title", "verdict", "max quad rel err (points)"):
            table.add_column(col)
        for r in rows:
            table.add_row(*r)
        Console(file=out, width=140).print(table)


def cmd_verify(args) -> int:
    from codegen.pipeline import verify

    selected = [args.paper] if args.paper else None
    started = time.perf_counter()
    cats = verify(selected, progress=None if args.quiet else lambda m: print(m, file=sys.stderr))
    elapsed = time.perf_counter() - started
    if args.json:
        payload = cats[args.paper].to_json() if args.paper else {"papers": [c.to_json() for c in cats.values()]}
        Path(args.json).write_text(json.dumps(payload, indent=2) + "\n")
    if not args.quiet:
        _print_table(cats, sys.stdout)
        print(f"verified in {elapsed:.1f} s", file=sys.stderr)
    failed = [f"{p}:{e.id}" for p, c in cats.items() for e in c.failed]
    if failed:
        print("FAILED: " + ", ".join(failed), file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def cmd_regenerate(args) -> int:
    from codegen.pipeline import Context, VerificationFailed, regenerate, stale_files, verify

    log = (lambda m: None) if args.quiet else (lambda m: print(m, file=sys.stderr))
    root = project_root()
    cats = verify(None, progress=log)
    ctx = Context(catalogues=cats)
    if args.check:
        problems = stale_files(root, ctx, progress=log)
        for p in problems:
            print(p)
        if problems:
            print(f"generated/ is not current: {len(problems)} file(s); run `flapsym regenerate`", file=sys.stderr)
            return EXIT_FAILED
        log("generated/ is current")
        return EXIT_OK
    try:
        regenerate(root, ctx, progress=log)
    except VerificationFailed as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_FAILED
    log("generated/ written")
    return EXIT_OK


def cmd_report(args) -> int:
    """Render the report into generated/report/ from a fresh verification; with --pdf, build the PDF in
    build/report/ (outside generated/: the PDF is a build output)."""
    from codegen.pipeline import Context, verify

    log = (lambda m: None) if args.quiet else (lambda m: print(m, file=sys.stderr))
    typeset = None
    if args.pdf:  # before the slow derivation: say at once what is missing
        from codegen.report import typeset

        try:
            typeset.require_tex()
        except typeset.TexMissing as exc:
            print(f"flapsym report --pdf: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
    from codegen.report import write_report

    root = project_root()
    cats = verify(None, progress=log)
    failed = [f"{p}:{e.id}" for p, c in cats.items() for e in c.failed]
    if failed:
        print("verification failed, report not written: " + ", ".join(failed), file=sys.stderr)
        return EXIT_FAILED
    log("rendering the report")
    source = write_report(root, Context(catalogues=cats))
    print(source.relative_to(root) / "flapsym-derivations.tex")
    if typeset is not None:
        log("building the PDF with latexmk")
        try:
            pdf = typeset.build_pdf(source, root / "build" / "report")
        except typeset.TexFailed as exc:
            print(str(exc), file=sys.stderr)
            return EXIT_FAILED
        problems = typeset.overfull_boxes((pdf.with_suffix(".log")).read_text(errors="replace"))
        for width, line in problems:
            print(f"warning: {line}", file=sys.stderr)
        print(pdf.relative_to(root))
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="flapsym", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)

    v = sub.add_parser("verify", help="derive every equation and run every check")
    v.add_argument("--paper", choices=sorted(papers.PAPERS), help="one paper only (default: all)")
    v.add_argument("--json", metavar="FILE", help="write the catalogue as JSON")
    v.add_argument("--quiet", action="store_true", help="print nothing; the exit code tells")
    v.set_defaults(func=cmd_verify)

    r = sub.add_parser("regenerate", help="derive, verify and rewrite generated/ atomically")
    r.add_argument("--check", action="store_true", help="exit 1 listing stale files instead of writing")
    r.add_argument("--quiet", action="store_true")
    r.set_defaults(func=cmd_regenerate)

    rep = sub.add_parser("report", help="render the LaTeX report of the derivations into generated/report/")
    rep.add_argument("--pdf", action="store_true",
                     help="also build build/report/flapsym-derivations.pdf with latexmk (TeX Live from Debian)")
    rep.add_argument("--quiet", action="store_true")
    rep.set_defaults(func=cmd_report)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on bad usage: keep that meaning
        return int(exc.code or 0)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
