"""flapsym: derive, verify and regenerate the flapping-wing models.

Exit codes: 0 ok; 1 a derived result failed verification, or generated/ is stale (--check);
2 bad input (unknown paper, bad vehicle file, bad option).
"""
from __future__ import annotations

import argparse
import json
import shutil
import signal
import sys
import time
from pathlib import Path

from derivation.papers import PAPERS

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def project_root() -> Path:
    return Path(__file__).resolve().parent.parent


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


def _summary(cats) -> dict:
    return {p: {"entries": len(c.entries), "errata": [e.id for e in c.errata], "failed": [e.id for e in c.failed]}
            for p, c in cats.items()}


def cmd_verify(args) -> int:
    from codegen.pipeline import verify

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
    from codegen.generated_tree import locked

    with locked(project_root()):
        return _regenerate(args)


def _regenerate(args) -> int:
    from codegen import cache
    from codegen.generated_tree import compare_trees, first_difference, install, new_tree, recover
    from codegen.vehicles import VehicleError, default_files, load_all

    started = time.perf_counter()
    root = project_root()
    report = {"command": "regenerate", "check": bool(args.check)}
    differences: dict[str, str] = {}

    def compare(fresh: Path) -> list[str]:
        """Stale, missing and extra files; for each stale one, where it first differs (while fresh exists)."""
        found = compare_trees(fresh, target)
        for problem in found:
            kind, _, name = problem.partition(": ")
            if kind == "stale":
                rel = Path(name).relative_to("generated")
                differences[name] = first_difference(fresh / rel, target / rel)
        return found

    def finish(code: int, status: str, **extra) -> int:
        report.update(status=status, exit_code=code, seconds=round(time.perf_counter() - started, 3), **extra)
        if args.json:
            print(json.dumps(report, indent=2))
        return code

    recover(root)
    files = [Path(f) for f in args.vehicle] if args.vehicle else default_files(root)
    try:
        vehicles = load_all(files)
    except VehicleError as exc:
        print(f"flapsym: bad vehicle file: {exc}", file=sys.stderr)
        return finish(EXIT_BAD_INPUT, "bad_input", error=str(exc))
    key = cache.input_key(root, files, {"vehicles": [f.name for f in files]})
    target = root / "generated"
    cached = None if args.no_cache else cache.lookup(root, key)
    report["cache"] = "off" if args.no_cache else ("hit" if cached else "miss")

    with Steps(args.quiet or args.json) as steps:
        if cached is not None:
            steps("inputs unchanged: using the cached tree")
            problems = compare(cached)
            if problems and not args.check:
                steps("installing the cached tree")
                tmp = new_tree(root)
                try:
                    shutil.copytree(cached, tmp, dirs_exist_ok=True)
                    install(root, tmp)
                finally:
                    shutil.rmtree(tmp, ignore_errors=True)
                problems = []
        else:
            from codegen.pipeline import Context, VerificationFailed, check_verified, generate_into, regenerate, verify

            cats = verify(None, progress=steps)
            report["papers"] = _summary(cats)
            ctx = Context(catalogues=cats, vehicles=vehicles)
            try:
                if args.check:
                    check_verified(ctx)
                    tmp = new_tree(root)
                    try:
                        generate_into(tmp, ctx, progress=steps)
                        if not args.no_cache:
                            cache.store(root, key, tmp)
                        problems = compare(tmp)
                    finally:
                        shutil.rmtree(tmp, ignore_errors=True)
                else:
                    store = None if args.no_cache else (lambda tree: cache.store(root, key, tree))
                    regenerate(root, ctx, progress=steps, on_generated=store)
                    problems = []
            except VerificationFailed as exc:
                print(str(exc), file=sys.stderr)
                return finish(EXIT_FAILED, "verification_failed")
    if args.check and problems:
        if not args.json:
            for p in problems:
                print(p)
                if p.partition(": ")[2] in differences:
                    print("    first difference at " + differences[p.partition(": ")[2]])
        print(f"generated/ is not current: {len(problems)} file(s). To fix: run `make regenerate` (or `flapsym "
              "regenerate`) and commit generated/. If nothing in derivation/, codegen/, templates/ or vehicles/ "
              "changed, this machine computes a committed number differently: please report it.", file=sys.stderr)
        return finish(EXIT_FAILED, "stale", problems=problems, differences=differences)
    if not args.quiet and not args.json:
        print("generated/ is current" if args.check else "generated/ written", file=sys.stderr)
    return finish(EXIT_OK, "ok")


def cmd_report(args) -> int:
    """Render the report into generated/report/ from a fresh verification; with --pdf, build the PDF in
    build/report/ (outside generated/: the PDF is a build output)."""
    log = (lambda m: None) if args.quiet else (lambda m: print(m, file=sys.stderr))
    typeset = None
    if args.pdf:  # before the slow derivation: say at once what is missing
        from codegen.report import typeset

        try:
            typeset.require_tex()
        except typeset.TexMissing as exc:
            print(f"flapsym report --pdf: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
    from codegen.vehicles import VehicleError, default_files, load_all

    root = project_root()
    try:
        vehicles = load_all(default_files(root))
    except VehicleError as exc:
        print(f"flapsym: bad vehicle file: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from codegen.generated_tree import locked

    with locked(root, "flapsym report"):
        return _report(args, root, vehicles, typeset, log)


def _report(args, root: Path, vehicles: dict, typeset, log) -> int:
    from codegen.pipeline import Context, verify
    from codegen.report import write_report

    cats = verify(None, progress=log)
    failed = [f"{p}:{e.id}" for p, c in cats.items() for e in c.failed]
    if failed:
        print("verification failed, report not written: " + ", ".join(failed), file=sys.stderr)
        return EXIT_FAILED
    log("rendering the report")
    source = write_report(root, Context(catalogues=cats, vehicles=vehicles))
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
    parser = argparse.ArgumentParser(prog="flapsym", description=__doc__.splitlines()[0],
                                     epilog="exit codes: 0 ok, 1 verification failed or generated/ stale, 2 bad input")
    sub = parser.add_subparsers(dest="command", required=True)

    v = sub.add_parser("verify", help="derive every equation and run every check")
    v.add_argument("--paper", choices=sorted(PAPERS), help="one paper only (default: all)")
    v.add_argument("--json", metavar="FILE", help="write the catalogue as JSON")
    v.add_argument("--quiet", action="store_true", help="print nothing; the exit code tells")
    v.set_defaults(func=cmd_verify)

    r = sub.add_parser("regenerate", help="derive, verify and rewrite generated/ atomically")
    r.add_argument("--check", action="store_true", help="exit 1 listing stale or missing files instead of writing")
    r.add_argument("--no-cache", action="store_true", help="derive everything again even if no input changed")
    r.add_argument("--vehicle", action="append", metavar="FILE",
                   help="vehicle file to use instead of vehicles/*.toml (repeatable)")
    r.add_argument("--quiet", action="store_true", help="no progress or messages")
    r.add_argument("--json", action="store_true", help="print a JSON summary of the run on stdout")
    r.set_defaults(func=cmd_regenerate)

    rep = sub.add_parser("report", help="render the LaTeX report of the derivations into generated/report/")
    rep.add_argument("--pdf", action="store_true",
                     help="also build build/report/flapsym-derivations.pdf with latexmk (TeX Live from Debian)")
    rep.add_argument("--quiet", action="store_true")
    rep.set_defaults(func=cmd_report)

    from .flight.command import add_parser as add_simulate

    add_simulate(sub)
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
