"""CasADi's own C for the saved functions (Function.generate), for the C backend's benchmark.

This is build output, not part of generated/: it is written from the committed .casadi files into
build/casadi_c/ (one <function>.c and .h each, CasADi's calling convention: caller-provided work arrays).

    python -m flapsym.codegen.backends.casadi.c_sources [OUT_DIR]
"""
from __future__ import annotations

import sys
from pathlib import Path

import casadi as ca

from flapsym.runtime import locations

ROOT = locations.checkout() or Path.cwd()  # the benchmark runs in a checkout
SOURCE = ROOT / "generated" / "casadi"
BUILD = ROOT / "build" / "casadi_c"


def generate_c(out_dir: Path = BUILD, source: Path = SOURCE) -> dict[str, tuple[Path, Path]]:
    """Write <name>.c and <name>.h for every <name>.casadi in source; returns name -> (c, h)."""
    files = sorted(Path(source).glob("*.casadi"))
    if not files:
        raise FileNotFoundError(f"no .casadi files in {source}: run `flapsym regenerate` first")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = {}
    for path in files:
        fn = ca.Function.load(str(path))
        generator = ca.CodeGenerator(f"{fn.name()}.c", {"with_header": True})
        generator.add(fn)
        generator.generate(str(out_dir) + "/")
        written[fn.name()] = (out_dir / f"{fn.name()}.c", out_dir / f"{fn.name()}.h")
    return written


if __name__ == "__main__":
    for name, (c_file, _) in generate_c(Path(sys.argv[1]) if len(sys.argv) > 1 else BUILD).items():
        print(f"{name}: {c_file}")
