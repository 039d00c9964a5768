"""The C++ peers of benchmarks/c_backend.py: wrenfold and SymForce, given the same SymPy model expressions as
ours and CasADi's.

Each peer turns one paper's functions (name -> (input groups, outputs), as `model_functions()` in
c_backend.py gives them) into one C++ translation unit: the peer's generated functions, under each of its
settings (its optimisation options: the fastest counts, function by function), and for each an
`extern "C"` wrapper taking one plain array of doubles per input group and filling one array with the
outputs in order, which is how the timing program calls CasADi's C. g++ builds each unit with the same
-O2 as the C (CXXFLAGS); the wrapper is a function of its own unit, so it is never inlined into the
timing loop. A peer that cannot be imported here is reported as skipped, with the reason, never timed.
"""
from __future__ import annotations

import importlib
import shutil
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable

from flapsym.derivation.doman2009 import bessel_series

EIGEN = Path("/usr/include/eigen3")
CXXFLAGS = ["-O2", "-std=c++17", "-I", str(EIGEN)]
DOUBLE = "double"


@dataclass(frozen=True)
class Peer:
    """A peer, measured with each of its settings (the fastest one counts, function by function). The
    wrapper of a function under a setting is `<label>_<setting>_<function>` (entry(setting) + "_" + name)."""
    label: str
    title: str  # name and version, for the report
    emit: Callable[[str, dict], str] | None  # (paper, functions) -> the C++ translation unit, every setting
    function: Callable[[str, str, str], str] | None  # (paper, function, setting) -> its generated C++ function
    settings: dict[str, str]  # setting -> what it is; the first is the peer's default
    skipped: str | None = None  # why it is not measured here

    def entry(self, setting: str) -> str:
        return f"{self.label}_{setting}"


@lru_cache(maxsize=None)
def peers() -> tuple[Peer, ...]:
    """wrenfold and SymForce, each measured or skipped with its reason (looked up once)."""
    out = []
    for label, title, module in (("wrenfold", "wrenfold", "wrenfold_cpp"), ("symforce", "SymForce", "symforce_cpp")):
        reason = None
        if shutil.which("g++") is None:
            reason = "g++ not found"
        elif not (EIGEN / "Eigen" / "Core").exists():
            reason = f"Eigen headers not found in {EIGEN} (Debian: libeigen3-dev)"
        if reason is None:
            try:
                emitter = importlib.import_module(module)
            except ImportError as err:  # the package or one of its compiled parts
                reason = f"{title} does not import here ({err}); `pip install -e '.[bench]'` installs it"
        if reason is not None:
            out.append(Peer(label, title, None, None, {}, reason))
        else:
            out.append(Peer(label, f"{title} {emitter.version()}", emitter.emit, emitter.function, emitter.SETTINGS))
    return tuple(out)


def j1_horner(x):
    """J1(x) by the series the C uses (derivation/doman2009/bessel_series.py: x/2 times 2 J1(x)/x in y = x^2/4,
    the same number of terms), in Horner's rule, in the arithmetic of x (a peer's symbolic expression).
    Horner's rule, as CasADi's side has it: Estrin's tree, written in a symbolic system, is re-associated into
    powers of x (x^4, x^8, x^16, which SymForce prints as std::pow calls)."""
    coeffs = [float(c) for c in bessel_series.series(DOUBLE).coefficients]
    y = 0.25 * x * x
    acc = coeffs[-1]
    for c in reversed(coeffs[:-1]):
        acc = c + y * acc
    return 0.5 * x * acc


def wrapper(entry: str, name: str, groups: list, n_out: int, call: Callable[[list[str], str], str]) -> str:
    """The extern "C" entry `<entry>_<name>(const double *i0, ..., double *out)` of one function; call(args,
    out) is the C++ statement evaluating it, given each group's argument (a pointer, or the value of a
    group of one) and the output pointer."""
    params = ", ".join(f"const double *i{k}" for k in range(len(groups)))
    args = [f"i{k}" if len(g) > 1 else f"i{k}[0]" for k, g in enumerate(groups)]
    return (f'extern "C" __attribute__((noinline)) void {entry}_{name}({params}, double *out)\n'
            f"{{\n    {call(args, 'out')}\n}}  /* {n_out} outputs */\n")


def prototype(entry: str, name: str, groups: list) -> str:
    """The C declaration of a wrapper, for the timing program."""
    return f"void {entry}_{name}(" + ", ".join("const double *" for _ in groups) + ", double *out);"
