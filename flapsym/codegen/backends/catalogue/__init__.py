"""The catalogue backend: every verified model's catalogue as JSON (generated/catalogue/<model>.json):
per equation its id, printed and derived forms and the verdict of each check, then the Floquet entries
of the stability backend, without the figures a machine measures differently (those go to
`flapsym verify --json`, and the Floquet ones to `flapsym stability --json`)."""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from flapsym.codegen.pipeline import Context, emitter, write_text
from flapsym.derivation.catalogue import Catalogue


@emitter("catalogue", needs=("stability",))
def emit(out: Path, ctx: Context, stability: dict) -> Path:
    """Each catalogue with the Floquet entries of its model's stability analysis after its own."""
    for paper, cat in sorted(with_stability(ctx.catalogues, stability).items()):
        write_text(out / "catalogue" / f"{paper}.json", json.dumps(cat.to_json(), indent=2, sort_keys=False))
    return out / "catalogue"


def with_stability(catalogues: dict[str, Catalogue], stability: dict) -> dict[str, Catalogue]:
    """The catalogues, each followed by the entries of its model's stability analysis (stability
    backend's), if it has one."""
    return {paper: replace(cat, entries=cat.entries + (stability[paper].entries if paper in stability else []))
            for paper, cat in catalogues.items()}
