"""The papers flapsym derives, and where each one's catalogue is built."""
from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the CLI reads PAPERS without importing SymPy
    from .catalogue import Catalogue

# paper id -> module with `build_catalogue() -> Catalogue`
PAPERS = {
    "doman2009": "flapsym.derivation.doman2009.verification",
    "schenato2003": "flapsym.derivation.schenato2003.verification",
}


# paper id -> module whose `exports()` declares the functions the paper exports to every backend
EXPORTS = {
    "doman2009": "flapsym.derivation.doman2009.exports",
    "schenato2003": "flapsym.derivation.schenato2003.exports",
}


def exports(paper: str):
    """The paper's declaration of its exported functions (a derivation.exports.PaperExports)."""
    if paper not in EXPORTS:
        raise ValueError(f"paper must be one of {sorted(EXPORTS)}, got {paper!r}")
    return import_module(EXPORTS[paper]).exports()


def available() -> list[str]:
    """Paper ids whose package is present (schenato2003 may be absent in a partial checkout)."""
    out = []
    for paper, module in PAPERS.items():
        try:
            import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name and module.startswith(exc.name):
                continue
            raise
        out.append(paper)
    return out


def build(paper: str) -> "Catalogue":
    if paper not in PAPERS:
        raise ValueError(f"paper must be one of {sorted(PAPERS)}, got {paper!r}")
    return import_module(PAPERS[paper]).build_catalogue()
