"""flapsym: derive, verify and regenerate the flapping-wing models.

Exit codes: 0 ok; 1 a derived result failed verification, or generated/ is stale (--check);
2 bad input (unknown paper, bad vehicle file, bad option).
"""
from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from pathlib import Path

import flapsym
from flapsym.runtime import locations
from flapsym.runtime import models

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class NoOutput(Exception):
    """Outside a checkout there is no default generated/: the user names one."""


def output_tree(args) -> Path:
    """--output DIR, or the checkout's generated/."""
    if getattr(args, "output", None):
        return Path(args.output).absolute()
    default = locations.default_output()
    if default is None:
        raise NoOutput(f"flapsym {args.command}: not running from a flapsym checkout, so there is no default "
                       "generated/; give --output DIR (a directory to create or rewrite)")
    return default


class Steps:
    """Progress of a long run: rich on stderr, silent with --quiet."""

    def __init__(self, quiet: bool):
        self.quiet = quiet
        self._progress = None
        self._task = None

    def __enter__(self):
        if not self.quiet:
            from rich.console import Console
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

            self._progress = Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                                      console=Console(stderr=True), transient=False)
            self._progress.start()
        return self

    def __call__(self, message: str) -> None:
        if self._progress is None:
            return
        if self._task is not None:
            self._progress.update(self._task, completed=1, total=1)
        self._task = self._progress.add_task(message, total=None)

    def __exit__(self, *exc) -> None:
        if self._progress is not None:
            if self._task is not None:
                self._progress.update(self._task, completed=1, total=1)
            self._progress.stop()


def _print_table(cats, out) -> None:
    from rich.console import Console
    from rich.table import Table

    for paper, cat in cats.items():
        table = Table(title=f"{paper}: {len(cat.entries)} entries, {len(cat.errata)} errata, {len(cat.failed)} failed")
        for col in ("id", "title", "verdict", "max quad rel err (points)"):
            table.add_column(col)
        for e in cat.entries:
            q = "" if e.quadrature is None else f"{e.quadrature.max_rel_error:.1e} ({e.quadrature.points})"
            table.add_row(e.id, e.title, "FAILED" if e.failed else e.verdict, q)
        console = Console(file=out, width=140)
        console.print(table)
        for e in cat.entries:  # the machine's own figures: printed here and in --json, never committed
            for c in e.checks:
                if c.measured:
                    console.print(f"measured {paper}:{e.id}: {c.name}: {c.measured}", highlight=False)
        for e in cat.errata:
            ce = e.counterexample or {}
            console.print(f"erratum {paper}:{e.id} ({e.title}): printed {ce.get('printed')} vs derived "
                          f"{ce.get('derived')} at {ce.get('at')}", highlight=False)


def cmd_verify(args) -> int:
    from flapsym.codegen.pipeline import verify

    started = time.perf_counter()
    with Steps(args.quiet) as steps:
        cats = verify([args.paper] if args.paper else None, progress=steps)
    elapsed = time.perf_counter() - started
    if args.json:
        # with the measured errors, which generated/catalogue/ leaves out (they differ between machines)
        payload = (cats[args.paper].to_json(measured=True) if args.paper
                   else {"papers": [c.to_json(measured=True) for c in cats.values()]})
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
    from flapsym.codegen.generated_tree import held, locked

    try:
        target = output_tree(args)
    except NoOutput as exc:
        print(exc, file=sys.stderr)
        return EXIT_BAD_INPUT
    if target.exists() and not target.is_dir():
        print(f"flapsym regenerate: --output {args.output} exists and is not a directory", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.fill_cache and not args.check:
        print("flapsym regenerate: --fill-cache is for --check (a regenerate fills the cache anyway)", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.check and not args.fill_cache:  # writes nothing: shares the lock with other readers
        with held(locations.cache_root(), shared=True):
            return _regenerate(args, target)
    with locked(locations.cache_root()):
        return _regenerate(args, target)


def _regenerate(args, target: Path) -> int:
    from flapsym.codegen import job

    started = time.perf_counter()
    label = args.output.rstrip("/") if args.output else "generated"  # files are named as the user knows the tree
    files = [Path(f) for f in args.vehicle] if args.vehicle else None
    with Steps(args.quiet or args.json) as steps:
        out = job.run(target, files, check=args.check, fill_cache=not args.check or args.fill_cache,
                      cache_root=None if args.no_cache else locations.cache_root(),
                      label=label, papers=args.paper, progress=steps)
    report = {"command": "regenerate", "check": bool(args.check), "cache": out.cache}
    if out.papers is not None:
        report["papers"] = out.papers

    def finish(code: int, **extra) -> int:
        report.update(status=out.status, exit_code=code, seconds=round(time.perf_counter() - started, 3), **extra)
        if args.json:
            print(json.dumps(report, indent=2))
        return code

    if out.status == "bad_input":
        print(f"flapsym: bad vehicle file: {out.error}", file=sys.stderr)
        return finish(EXIT_BAD_INPUT, error=out.error)
    if out.status in ("verification_failed", "missing_tool"):
        print(out.error if out.status == "verification_failed" else f"flapsym regenerate: {out.error}",
              file=sys.stderr)
        return finish(EXIT_FAILED, **({"error": out.error} if out.status == "missing_tool" else {}))
    if out.status == "stale":
        if not args.json:
            for p in out.problems:
                print(p)
                if p.partition(": ")[2] in out.differences:
                    print("    first difference at " + out.differences[p.partition(": ")[2]])
        fix = (f"run `flapsym regenerate --output {label}`" if args.output
               else "run `make regenerate` (or `flapsym regenerate`) and commit generated/")
        print(f"{label}/ is not current: {len(out.problems)} file(s). To fix: {fix}. If nothing in flapsym/ changed, "
              "this machine computes a committed number differently: please report it.", file=sys.stderr)
        return finish(EXIT_FAILED, problems=out.problems, differences=out.differences)
    if not args.quiet and not args.json:
        print(f"{label}/ is current" if args.check else f"{label}/ written", file=sys.stderr)
    return finish(EXIT_OK)


def cmd_report(args) -> int:
    """Render the report into generated/report/ (or DIR/report/ with --output DIR) from the catalogues
    cached for unchanged inputs (the last regenerate's) or else a fresh verification, its flight figures
    flown on that tree's CasADi functions; with --pdf, build the PDF in the checkout's build/report/ (or
    DIR/build/report/: nothing is written outside the DIR named). The cache is read, never written."""
    log = (lambda m: None) if args.quiet else (lambda m: print(m, file=sys.stderr))
    typeset = None
    if args.pdf:  # before the slow derivation: say at once what is missing
        from flapsym.codegen.backends.report import typeset

        try:
            typeset.require_tex()
        except typeset.TexMissing as exc:
            print(f"flapsym report --pdf: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
    try:
        target = output_tree(args)
    except NoOutput as exc:
        print(exc, file=sys.stderr)
        return EXIT_BAD_INPUT
    from flapsym.codegen import job
    from flapsym.codegen.generated_tree import held

    functions = target / "casadi"  # the tree's own functions, else the checkout's or the installed ones
    functions = functions if functions.is_dir() else locations.generated_data() / "casadi"
    with held(locations.cache_root(), shared=False):  # it writes the tree: no check reads it meanwhile
        out = job.run(target, only=("report",), given={"casadi": functions}, progress=log,
                      cache_root=None if args.no_cache else locations.cache_root())
    if out.status == "bad_input":
        print(f"flapsym: bad vehicle file: {out.error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if out.status == "missing_tool":
        print(f"flapsym report: {out.error}", file=sys.stderr)
        return EXIT_FAILED
    if out.status == "verification_failed":
        failed = [f"{p}:{e}" for p, s in (out.papers or {}).items() for e in s["failed"]]
        print("verification failed, report not written: " + ", ".join(failed), file=sys.stderr)
        return EXIT_FAILED
    print(locations.shown(out.tree / "flapsym-derivations.tex"))
    if typeset is not None:
        log("building the PDF with latexmk")
        try:
            pdf = typeset.build_pdf(out.tree, pdf_build(args, target))
        except typeset.TexFailed as exc:
            print(str(exc), file=sys.stderr)
            return EXIT_FAILED
        problems = typeset.overfull_boxes((pdf.with_suffix(".log")).read_text(errors="replace"))
        for width, line in problems:
            print(f"warning: {line}", file=sys.stderr)
        print(locations.shown(pdf))
    return EXIT_OK


def pdf_build(args, target: Path) -> Path:
    """Where `report --pdf` builds: the checkout's build/report/, or DIR/build/report/ for --output DIR."""
    return (target if args.output else target.parent) / "build" / "report"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="flapsym", description=__doc__.splitlines()[0],
                                     epilog="exit codes: 0 ok, 1 verification failed, generated/ stale or a program "
                                            "it runs missing, 2 bad input")
    parser.add_argument("--version", action="version", version=f"flapsym {flapsym.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    v = sub.add_parser("verify", help="derive every equation and run every check")
    v.add_argument("--paper", choices=models.names(), help="one paper only (default: all)")
    v.add_argument("--json", metavar="FILE", help="write the catalogue as JSON")
    v.add_argument("--quiet", action="store_true", help="print nothing; the exit code tells")
    v.set_defaults(func=cmd_verify)

    r = sub.add_parser("regenerate", help="derive, verify and rewrite generated/ atomically")
    r.add_argument("--check", action="store_true",
                   help="exit 1 listing stale, missing or extra files; writes nothing (not even the cache)")
    r.add_argument("--fill-cache", action="store_true",
                   help="with --check: keep what it derived in the cache, for the next run (make test does)")
    r.add_argument("--no-cache", action="store_true", help="derive everything again even if no input changed")
    r.add_argument("--vehicle", action="append", metavar="FILE",
                   help=f"vehicle file to use instead of the shipped `{locations.shown(locations.VEHICLES)}/*.toml` (repeatable)")
    r.add_argument("--paper", action="append", choices=models.names(), metavar="MODEL",
                   help="derive only this model (repeatable; one of " + ", ".join(models.names()) + "): a tree of its "
                        "files alone, e.g. a model of your own's, with --output DIR")
    r.add_argument("--output", metavar="DIR",
                   help="the tree to write or --check (default: the checkout's generated/; required elsewhere)")
    r.add_argument("--quiet", action="store_true", help="no progress or messages")
    r.add_argument("--json", action="store_true", help="print a JSON summary of the run on stdout")
    r.set_defaults(func=cmd_regenerate)

    rep = sub.add_parser("report", help="render the LaTeX report of the derivations into generated/report/")
    rep.add_argument("--pdf", action="store_true",
                     help="also build build/report/flapsym-derivations.pdf with latexmk (TeX Live from Debian); "
                          "with --output DIR, DIR/build/report/")
    rep.add_argument("--output", metavar="DIR",
                     help="write DIR/report/ (default: the checkout's generated/report/; required elsewhere)")
    rep.add_argument("--no-cache", action="store_true", help="derive and verify again even if no input changed")
    rep.add_argument("--quiet", action="store_true")
    rep.set_defaults(func=cmd_report)

    from .simulate import add_parser as add_simulate

    add_simulate(sub)
    from .stability import add_parser as add_stability

    add_stability(sub)
    return parser


def _terminate(signum, frame):  # noqa: ARG001
    # SIGTERM unwinds like Ctrl-C, so temporary trees are removed and generated/ is left as it was
    raise SystemExit(128 + signum)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on bad usage: keep that meaning
        return int(exc.code or 0)
    signal.signal(signal.SIGTERM, _terminate)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
