"""cffi builder of flapsym._native: the generated C library and its point loops, compiled for the Python
API (double precision, -O2). setup.py runs it (cffi_modules); it reads only generated/."""
from __future__ import annotations

import sys
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))
from flapsym import native_sources  # noqa: E402  (the package is not installed while it is being built)

GENERATED = ROOT / "generated"


def _cdef() -> str:
    """points.h without its comment, and the digest accessor."""
    text = (GENERATED / native_sources.HEADER).read_text()
    body = text[text.index("*/") + 2:]
    return body + "\nconst char *flapsym_native_digest(void);\n"


ffibuilder = FFI()
ffibuilder.cdef(_cdef())
ffibuilder.set_source(
    "flapsym._native",
    '#include <stddef.h>\n#include "points.h"\n'
    f'const char *flapsym_native_digest(void) {{ return "{native_sources.digest(GENERATED)}"; }}\n',
    sources=[f"generated/{s}" for s in native_sources.c_sources(GENERATED)],  # relative: setuptools runs in ROOT
    include_dirs=[f"generated/{d}" for d in native_sources.INCLUDE_DIRS],
    extra_compile_args=["-O2", "-std=c99"],
    libraries=["m"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
