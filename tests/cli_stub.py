"""The CLI with its derivation stood in for: the tests run this file's text with `python -c` (CLI_STUB in
project_copy.py), so the flapsym imported is the one in the working directory (a project copy, or the
checkout) or the interpreter's own (an installed wheel); the checkout's generated/ is never the default
output of a run in a copy.

    python -c "$(cat cli_stub.py)" MODE SOURCE HOLD ARGS...

runs `flapsym ARGS...` (flapsym.cli.main.main) with flapsym.codegen.pipeline patched as MODE says:

  tree    no derivation: verify gives no catalogue and generate_into copies the files of the tree SOURCE (the
          committed generated/; of the emitters asked for, if some are), in order; with HOLD (a path, "" for
          none) it stops half-way through them until HOLD exists (ten minutes at most): the run is caught
          mid-write, holding the lock
  record  the real derivation; verify also pickles the catalogues it returns to SOURCE (written whole), or,
          when the run's cache serves the tree, SOURCE gets the catalogues cached with it
  replay  no derivation: verify gives the catalogues pickled in SOURCE (those of the papers asked for)

Everything else (the lock, the cache, the atomic swap, the backends in record and replay) is the CLI's own.
In tree and replay, a derivation that gets past the stubbed verify fails (papers.build raises) instead of
running for minutes.
"""
import os
import pickle
import shutil
import sys
import time
from pathlib import Path

from flapsym.codegen import pipeline

mode, source, hold, *argv = sys.argv[1:]
source = Path(source)

if mode == "tree":
    def verify(selected=None, progress=None):
        return {}

    def generate_into(out, ctx, progress=None, only=None, given=None):
        files = sorted(p for p in source.rglob("*")
                       if p.is_file() and (only is None or p.relative_to(source).parts[0] in only))
        for i, path in enumerate(files):
            if hold and i == len(files) // 2:
                deadline = time.monotonic() + 600
                while not os.path.exists(hold) and time.monotonic() < deadline:
                    time.sleep(0.02)
            dest = out / path.relative_to(source)
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, dest)
        # what the real one returns: each emitter's result by name (its subdirectory stands in for it)
        return {name: out / name for name in sorted({p.relative_to(source).parts[0] for p in files})}

    pipeline.verify, pipeline.generate_into = verify, generate_into
elif mode == "record":
    derive = pipeline.verify

    def keep(cats):
        partial = source.with_name(source.name + ".partial")
        partial.write_bytes(pickle.dumps(cats))
        os.replace(partial, source)

    def verify(selected=None, progress=None):
        cats = derive(selected, progress)
        keep(cats)
        return cats

    from flapsym.codegen import cache, job

    served = job.run

    def run(*args, **kw):  # within the CLI's hold of the cache's lock: the entry cannot go meanwhile
        out = served(*args, **kw)
        if out.cache == "hit" and out.status == "ok":
            cats = cache.catalogues(kw["cache_root"], out.key)
            if cats is None:
                sys.exit(f"cli_stub (record): the cached tree {out.key[:12]} has no catalogues")
            keep(cats)
        return out

    pipeline.verify, job.run = verify, run
elif mode == "replay":
    def verify(selected=None, progress=None):
        cats = pickle.loads(source.read_bytes())
        return {paper: cats[paper] for paper in selected or cats}

    pipeline.verify = verify
else:
    sys.exit(f"cli_stub: unknown mode {mode!r}")

if mode != "record":  # should the CLI come to derive by another way than the patched verify: fail, not derive
    from flapsym.derivation import papers

    def build(paper):
        raise RuntimeError(f"cli_stub ({mode}): {paper} was about to be derived, past the stubbed verify")

    papers.build = build

from flapsym.cli.main import main  # noqa: E402  (after the patches, which main's commands import)

sys.exit(main(argv))
