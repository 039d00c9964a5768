"""cffi builder of flapsym._native: the generated C library and its point loops, compiled for the Python
API (double precision, -O2). setup.py runs it (cffi_modules); it reads only generated/. How the module
is built (its flags, the vectorised loops compiled on their own) is flapsym.runtime.native_sources'."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))
from flapsym.runtime import native_sources  # noqa: E402  (the package is not installed while it is being built)

GENERATED = ROOT / "generated"
BUILD = ROOT / "build" / "native"


if __name__ == "__main__":  # an in-place build without pip: objects under build/native, the module into flapsym/
    import shutil

    built = Path(native_sources.builder(GENERATED, BUILD).compile(tmpdir=str(BUILD), verbose=True))
    shutil.copy2(built, ROOT / "flapsym" / built.name)
else:  # setuptools runs in ROOT; setup.py's build_ext compiles the kernels (kernels_object) first
    ffibuilder = native_sources.builder(GENERATED, BUILD, prefix="generated/", build_kernels=False)


def compile_kernels() -> None:
    native_sources.kernels_object(GENERATED, BUILD)
