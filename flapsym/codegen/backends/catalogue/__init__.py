"""The catalogue backend: every verified model's catalogue as JSON (generated/catalogue/<model>.json):
per equation its id, printed and derived forms and the verdict of each check, without the figures a
machine measures differently (those go to `flapsym verify --json`)."""
from __future__ import annotations

import json
from pathlib import Path

from flapsym.codegen.pipeline import Context, emitter, write_text


@emitter("catalogue")
def emit(out: Path, ctx: Context) -> Path:
    for paper, cat in sorted(ctx.catalogues.items()):
        write_text(out / "catalogue" / f"{paper}.json", json.dumps(cat.to_json(), indent=2, sort_keys=False))
    return out / "catalogue"
