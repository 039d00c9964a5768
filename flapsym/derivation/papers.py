"""The models flapsym derives (the registry of flapsym.runtime.models): each one's declared exports and
its catalogue, built on request."""
from __future__ import annotations

from typing import TYPE_CHECKING

from flapsym.runtime import models

if TYPE_CHECKING:
    from .catalogue import Catalogue
    from .exports import PaperExports


def names() -> list[str]:
    """Every registered model, by name."""
    return models.names()


def exports(paper: str) -> "PaperExports":
    """The model's declaration of its exported functions (a derivation.exports.PaperExports)."""
    return models.model(paper).load("exports")()


def build(paper: str) -> "Catalogue":
    """The model's catalogue, derived and verified now."""
    return models.model(paper).load("catalogue")()
