"""The regenerate cache serves a tree only while it matches its manifest. Fast: cache.store/lookup on tiny
synthetic trees, and the CLI with the derivation stubbed to write a fixed tree (no real derivation)."""
from __future__ import annotations

import json
from types import SimpleNamespace

import pytest

from flapsym.codegen import cache

KEY = "0123456789abcdef" * 4
TREE = {"python/points.h": "#define POINTS 3\n", "c/flapsym.c": "int flapsym;\n", "README.md": "generated\n"}


def write_tree(root, files=TREE):
    for rel, text in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    return root


def read_tree(root):
    return {p.relative_to(root).as_posix(): p.read_text() for p in root.rglob("*") if p.is_file()}


@pytest.fixture
def stored(tmp_path):
    """A cache holding TREE under KEY; returns (cache root, the slot)."""
    root = tmp_path / "cache"
    cache.store(root, KEY, write_tree(tmp_path / "fresh"))
    return root, cache.cache_dir(root) / KEY


def test_a_good_tree_is_served(stored, capsys):
    root, slot = stored
    assert json.loads((slot / "manifest.json").read_text())["sha256"].keys() == TREE.keys()
    tree = cache.lookup(root, KEY)
    assert tree == slot / "tree" and read_tree(tree) == TREE
    assert capsys.readouterr().err == ""


def test_an_absent_key_is_a_plain_miss(tmp_path, capsys):
    assert cache.lookup(tmp_path, KEY) is None
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("corrupt, detail", [
    (lambda slot: (slot / "tree/python/points.h").open("a").write("#define POINTS 4\n"), "changed: python/points.h"),
    (lambda slot: (slot / "tree/c/flapsym.c").unlink(), "missing: c/flapsym.c"),
    (lambda slot: (slot / "tree/python/extra.py").write_text(""), "extra: python/extra.py"),
    (lambda slot: (slot / "manifest.json").unlink(), "no manifest"),
    (lambda slot: (slot / "manifest.json").write_text('{"sha256": '), "unreadable manifest"),
], ids=["changed", "missing", "extra", "no-manifest", "unreadable-manifest"])
def test_a_tree_that_fails_its_manifest_is_dropped(stored, capsys, corrupt, detail):
    root, slot = stored
    corrupt(slot)
    assert cache.lookup(root, KEY) is None
    assert capsys.readouterr().err == f"flapsym: cached tree {KEY[:12]} failed its manifest ({detail}); deriving afresh\n"
    assert not slot.exists()


def stand_in(n: int) -> SimpleNamespace:  # what the job reads of a catalogue, n entries of it
    return SimpleNamespace(entries=list(range(n)), errata=[], failed=[])


CATALOGUES = {"doman2009": stand_in(2), "schenato2003": stand_in(3)}


def test_the_catalogues_are_kept_with_their_tree(tmp_path):
    root = tmp_path / "cache"
    cache.store(root, KEY, write_tree(tmp_path / "fresh"), CATALOGUES)
    assert cache.lookup(root, KEY) is not None
    assert cache.catalogues(root, KEY) == CATALOGUES
    assert cache.catalogues(root, "f" * 64) is None  # no entry
    cache.store(root, KEY, write_tree(tmp_path / "fresh"))  # stored without: none served
    assert cache.lookup(root, KEY) is not None and cache.catalogues(root, KEY) is None


def test_the_kept_emitters_results_are_kept_with_their_tree(tmp_path):
    root = tmp_path / "cache"
    cache.store(root, KEY, write_tree(tmp_path / "fresh"), CATALOGUES, {"stability": {"doman2009": [1.5]}})
    assert cache.lookup(root, KEY) is not None
    assert cache.results(root, KEY) == {"stability": {"doman2009": [1.5]}}
    cache.store(root, KEY, write_tree(tmp_path / "fresh"), CATALOGUES)  # stored without: none served
    assert cache.results(root, KEY) is None and cache.catalogues(root, KEY) == CATALOGUES


@pytest.mark.parametrize("corrupt, detail", [
    (lambda slot: (slot / cache.CATALOGUES).open("ab").write(b"\0"), "changed: catalogues.pickle"),
    (lambda slot: (slot / cache.CATALOGUES).unlink(), "missing: catalogues.pickle"),
    (lambda slot: (slot / cache.RESULTS).open("ab").write(b"\0"), "changed: results.pickle"),
], ids=["changed", "missing", "results changed"])
def test_an_entry_whose_catalogues_fail_the_manifest_is_dropped(tmp_path, capsys, corrupt, detail):
    root = tmp_path / "cache"
    cache.store(root, KEY, write_tree(tmp_path / "fresh"), CATALOGUES, {"stability": {}})
    corrupt(cache.cache_dir(root) / KEY)
    assert cache.lookup(root, KEY) is None
    assert f"failed its manifest ({detail})" in capsys.readouterr().err
    assert not (cache.cache_dir(root) / KEY).exists()


def test_an_interrupted_store_is_not_served(tmp_path, monkeypatch, capsys):
    """Interrupted after the copy, before the manifest: the slot holds the whole tree but is refused."""
    def interrupted(tree):
        raise KeyboardInterrupt

    monkeypatch.setattr(cache, "_hashes", interrupted)
    with pytest.raises(KeyboardInterrupt):
        cache.store(tmp_path, KEY, write_tree(tmp_path / "fresh"))
    monkeypatch.undo()
    assert read_tree(cache.cache_dir(tmp_path) / KEY / "tree") == TREE
    assert cache.lookup(tmp_path, KEY) is None
    assert "(no manifest)" in capsys.readouterr().err


# The CLI: verify, check_verified and generate_into stubbed (pipeline.regenerate, kept real, calls the
# stubs through the module), so a "derivation" is the instant writing of TREE.

@pytest.fixture
def cli(tmp_path, monkeypatch, capsys):
    from flapsym.cli.main import main
    from flapsym.codegen import pipeline

    monkeypatch.setenv("FLAPSYM_CACHE", str(tmp_path / "cache"))
    derived = []

    def generate_into(out, ctx, progress=None, only=None, given=None):
        derived.append(out)
        write_tree(out)

    monkeypatch.setattr(pipeline, "verify", lambda selected=None, progress=None: {})
    monkeypatch.setattr(pipeline, "check_verified", lambda ctx: None)
    monkeypatch.setattr(pipeline, "generate_into", generate_into)
    out = tmp_path / "out"

    def run(*extra):
        code = main(["regenerate", "--output", str(out), "--json", *extra])
        captured = capsys.readouterr()
        return code, json.loads(captured.out), captured.err

    run.out, run.derived = out, derived
    run.slot = lambda: next(p for p in cache.cache_dir(tmp_path / "cache").iterdir() if p.is_dir())
    return run


def test_a_corrupted_cached_file_is_derived_afresh(cli):
    code, report, _ = cli()
    assert (code, report["cache"], len(cli.derived)) == (0, "miss", 1)
    code, report, _ = cli()
    assert (code, report["cache"], len(cli.derived)) == (0, "hit", 1)  # control: a good tree is served

    key = cli.slot().name
    (cli.slot() / "tree/python/points.h").open("a").write("#define POINTS 4\n")
    (cli.out / "python/points.h").write_text("stale\n")  # so that a served copy would be installed
    code, report, err = cli()
    assert (code, report["cache"], len(cli.derived)) == (0, "miss", 2)
    assert f"cached tree {key[:12]} failed its manifest (changed: python/points.h); deriving afresh" in err
    assert read_tree(cli.out) == TREE
    assert cache.lookup(cli.slot().parent.parent, key) is not None  # stored again, whole


def test_check_names_a_stale_file_a_corrupted_cache_would_hide(cli, capsys):
    cli()
    stale = "#define POINTS 4\n"
    (cli.out / "python/points.h").write_text(stale)
    (cli.slot() / "tree/python/points.h").write_text(stale)  # the cache now agrees with the stale file

    from flapsym.cli.main import main

    code = main(["regenerate", "--output", str(cli.out), "--check"])
    captured = capsys.readouterr()
    assert code == 1
    assert f"stale: {cli.out}/python/points.h" in captured.out.splitlines()
    assert "failed its manifest (changed: python/points.h)" in captured.err
    assert len(cli.derived) == 2
    assert (cli.out / "python/points.h").read_text() == stale  # --check writes nothing


def test_some_emitters_run_from_the_cached_catalogues(tmp_path, monkeypatch):
    """A job of some emitters only (flapsym report's) derives nothing when the cache holds the catalogues
    of the same inputs: the emitters get those; with no cache (--no-cache) it verifies afresh."""
    from flapsym.codegen import job, pipeline

    verified, emitted_from = [], []
    monkeypatch.setattr(pipeline, "verify", lambda selected=None, progress=None: verified.append(1) or CATALOGUES)
    monkeypatch.setattr(pipeline, "check_verified", lambda ctx: None)

    def generate_into(out, ctx, progress=None, only=None, given=None):
        emitted_from.append(ctx.catalogues)
        (out / "report").mkdir(parents=True, exist_ok=True)
        (out / "report" / "r.tex").write_text("report\n")
        return {"report": out / "report"}

    monkeypatch.setattr(pipeline, "generate_into", generate_into)
    root, target = tmp_path / "cache", tmp_path / "out"
    first = job.run(target, cache_root=root, only=("report",))
    assert (first.cache, len(verified)) == ("miss", 1)  # nothing cached: derived (a part is not stored)
    cache.store(root, first.key, write_tree(tmp_path / "fresh"), {"cached": stand_in(1)})
    second = job.run(target, cache_root=root, only=("report",))
    assert (second.status, second.cache, len(verified)) == ("ok", "hit", 1)
    assert emitted_from[-1] == {"cached": stand_in(1)} and (target / "report" / "r.tex").read_text() == "report\n"
    job.run(target, cache_root=None, only=("report",))
    assert len(verified) == 2 and emitted_from[-1] == CATALOGUES


def test_the_key_changes_with_the_firmwares_c_sources(tmp_path, monkeypatch):
    """The hover_in_loop backend flies the firmware's command table built for the host: a change to a .c
    or .h of the package is a change of the inputs, as a .py's is."""
    import shutil

    package = tmp_path / "flapsym"
    for d in cache.SOURCE_DIRS:
        (package / d).mkdir(parents=True)
    shutil.copytree(cache.PACKAGE / "simulator" / "firmware", package / "simulator" / "firmware")
    monkeypatch.setattr(cache, "PACKAGE", package)
    before = cache.input_key([])
    assert cache.input_key([]) == before
    for name in ("host_library.c", "processor_in_loop.h"):
        path = package / "simulator" / "firmware" / name
        path.write_text(path.read_text() + "\n/* changed */\n")
        assert cache.input_key([]) != before, name
        before = cache.input_key([])
