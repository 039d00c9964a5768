"""Schenato, Campolo & Sastry 2003, rebuilt in SymPy from its stated definitions."""
from __future__ import annotations

import functools
import inspect


def cached(fn):
    """functools.lru_cache keyed on the bound arguments with defaults applied: f(x) and f(x, default)
    share one entry (plain lru_cache keys on the call as written and would derive twice)."""
    sig = inspect.signature(fn)
    inner = functools.lru_cache(maxsize=None)(fn)

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        bound = sig.bind(*args, **kwargs)
        bound.apply_defaults()
        return inner(*bound.args)

    wrapper.cache_clear = inner.cache_clear
    return wrapper
