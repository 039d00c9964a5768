"""Each command writes only what it names: `regenerate --check` nothing at all (not the cache's lock, not a
tree beside the target) unless told --fill-cache; `report --output DIR` (and its --pdf) only under DIR.
The derivation is stubbed (an emitter is the instant writing of a small tree) and the cache is the test's
own; a snapshot of every path's bytes and modification time catches a write even of a file or directory
made and removed again (its parent directory's time moves)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from flapsym.cli.main import main
from flapsym.codegen import cache, pipeline

TREE = {"python/points.h": "#define POINTS 3\n", "report/flapsym-derivations.tex": "report\n"}


def snapshot(root: Path, outside: Path | None = None) -> dict:
    """Every path below root (but not below `outside`): a directory's modification time, a file's with its bytes."""
    paths = [root, *root.rglob("*")]
    return {p: (p.stat().st_mtime_ns, p.read_bytes() if p.is_file() else None) for p in paths
            if outside is None or not p.is_relative_to(outside)}


@pytest.fixture
def stubbed(tmp_path, monkeypatch):
    """The CLI with its derivation stubbed; `emitted` lists each directory the emitters wrote into."""
    monkeypatch.setenv("FLAPSYM_CACHE", str(tmp_path / "cache"))
    monkeypatch.chdir(tmp_path)  # a write relative to the working directory lands in the snapshot too
    emitted = []

    def generate_into(out, ctx, progress=None, only=None, given=None):
        emitted.append(out)
        files = {rel: text for rel, text in TREE.items() if only is None or rel.split("/")[0] in only}
        for rel, text in files.items():
            (out / rel).parent.mkdir(parents=True, exist_ok=True)
            (out / rel).write_text(text)
        return {rel.split("/")[0]: out / rel.split("/")[0] for rel in files}

    monkeypatch.setattr(pipeline, "verify", lambda selected=None, progress=None: {})
    monkeypatch.setattr(pipeline, "check_verified", lambda ctx: None)
    monkeypatch.setattr(pipeline, "generate_into", generate_into)
    return emitted


def test_check_writes_nothing(tmp_path, stubbed):
    """On a cached tree, on a stale one, and deriving (a corrupt cache entry): nothing changes anywhere,
    the corrupt entry is left for a writing run, and the check's own tree is made outside tmp_path."""
    out = tmp_path / "out"
    assert main(["regenerate", "--output", str(out), "--quiet"]) == 0  # fills the cache, makes its lock
    before = snapshot(tmp_path)
    assert main(["regenerate", "--output", str(out), "--check", "--quiet"]) == 0
    assert snapshot(tmp_path) == before

    (out / "python/points.h").write_text("stale\n")
    before = snapshot(tmp_path)
    assert main(["regenerate", "--output", str(out), "--check", "--quiet"]) == 1
    assert snapshot(tmp_path) == before

    slot = next(p for p in cache.cache_dir(tmp_path / "cache").iterdir() if p.is_dir())
    (slot / "tree/python/points.h").write_text("stale\n")  # the entry now fails its manifest: a miss
    before, derived = snapshot(tmp_path), len(stubbed)
    assert main(["regenerate", "--output", str(out), "--check", "--quiet"]) == 1
    assert len(stubbed) == derived + 1 and not stubbed[-1].is_relative_to(tmp_path)
    assert snapshot(tmp_path) == before


def test_check_without_a_cache_creates_none(tmp_path, stubbed):
    out = tmp_path / "out"
    for rel, text in TREE.items():
        (out / rel).parent.mkdir(parents=True, exist_ok=True)
        (out / rel).write_text(text)
    before = snapshot(tmp_path)
    assert main(["regenerate", "--output", str(out), "--check", "--quiet"]) == 0
    assert snapshot(tmp_path) == before and not (tmp_path / "cache").exists()


def test_check_fills_the_cache_when_told(tmp_path, stubbed, capsys):
    """`make test` runs --check --fill-cache beside the tests, whose regeneration reuses what it derived."""
    out = tmp_path / "out"
    assert main(["regenerate", "--output", str(out), "--check", "--fill-cache", "--quiet"]) == 1  # all missing
    assert not out.exists()
    capsys.readouterr()
    assert main(["regenerate", "--output", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["cache"] == "hit" and len(stubbed) == 1
    assert main(["regenerate", "--output", str(out), "--fill-cache"]) == 2  # only with --check


def test_report_writes_only_under_its_output(tmp_path, stubbed, capsys):
    out, report = tmp_path / "out", tmp_path / "mine"
    assert main(["regenerate", "--output", str(out), "--quiet"]) == 0  # a cache with its lock
    report.mkdir()
    before = snapshot(tmp_path, outside=report)
    assert main(["report", "--output", str(report), "--quiet"]) == 0
    assert snapshot(tmp_path, outside=report) == before
    assert stubbed[-1].is_relative_to(report)  # the emitters' new tree too, not beside it
    assert sorted(p.relative_to(report).as_posix() for p in report.rglob("*")) == [
        "report", "report/flapsym-derivations.tex"]


def test_report_pdf_builds_under_its_output(tmp_path, stubbed, monkeypatch, capsys):
    from flapsym.codegen.backends.report import typeset

    built = []

    def build_pdf(source, build):  # latexmk stood in for: the PDF and its log where it was asked to build
        built.append(build)
        build.mkdir(parents=True)
        (build / "flapsym-derivations.log").write_text("")
        (build / "flapsym-derivations.pdf").write_bytes(b"%PDF")
        return build / "flapsym-derivations.pdf"

    monkeypatch.setattr(typeset, "require_tex", lambda: None)
    monkeypatch.setattr(typeset, "build_pdf", build_pdf)
    report = tmp_path / "mine"
    report.mkdir()
    before = snapshot(tmp_path, outside=report)
    assert main(["report", "--output", str(report), "--pdf", "--quiet"]) == 0
    assert built == [report / "build" / "report"]
    assert snapshot(tmp_path, outside=report) == before
