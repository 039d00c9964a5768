"""cffi builder of flapsym._native: the generated C library and its point loops, compiled for the Python
API (double precision, -O2). setup.py runs it (cffi_modules); it reads only generated/.

generated/python/kernels.c (the vectorised loops) is compiled on its own, into an object linked into the
module, because its flags must not reach the library: where glibc's libmvec is there (x86-64 Linux),
-fopenmp-simd and sin and cos as plain functions let the compiler call their vector variants, and the
library keeps GCC's sin/cos builtins (it pairs sin and cos of one angle into one sincos call)."""
from __future__ import annotations

import ctypes.util
import platform
import sys
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))
from flapsym.runtime import native_sources  # noqa: E402  (the package is not installed while it is being built)

GENERATED = ROOT / "generated"
FLAGS = ["-O2", "-std=c99"]
VECTOR_FLAGS = ["-DFLAPSYM_POINTS_SIMD", "-fopenmp-simd", "-fno-builtin-sin", "-fno-builtin-cos", "-fno-math-errno"]
# The kernels' checks compare every lane's inputs unconditionally; GCC selects between them (a vector
# loop, no branch) only if a comparison may not trap. Values are IEEE's either way; the flags are unread.
KERNEL_FLAGS = ["-fno-trapping-math"]


def _cdef() -> str:
    """points.h without its comment, and the digest accessor."""
    text = (GENERATED / native_sources.HEADER).read_text()
    body = text[text.index("*/") + 2:]
    return body + "\nconst char *flapsym_native_digest(void);\n"


def vector_math() -> bool:
    """glibc's vector math library on x86-64 Linux (the vector variants the kernels' `declare simd` names)."""
    return sys.platform == "linux" and platform.machine() in ("x86_64", "AMD64") and bool(ctypes.util.find_library("mvec"))


def _kernels_object() -> tuple[str, bool]:
    """generated/python/kernels.c compiled with its own flags into build/native/; whether with vector math."""
    import setuptools  # noqa: F401  (its distutils, also where the standard library has none)
    from distutils.ccompiler import new_compiler
    from distutils.sysconfig import customize_compiler

    compiler = new_compiler()
    customize_compiler(compiler)
    vector = vector_math()
    flags = FLAGS + KERNEL_FLAGS + (VECTOR_FLAGS if vector else [])
    (obj,) = compiler.compile([str(GENERATED / native_sources.KERNELS)], output_dir=str(ROOT / "build" / "native"),
                              include_dirs=[str(GENERATED / d) for d in native_sources.INCLUDE_DIRS],
                              extra_postargs=flags)
    return obj, vector


def builder(root: str) -> FFI:
    """The cffi builder, its paths under `root` (setuptools wants them relative to the project, "", a
    build outside setuptools absolute)."""
    ffi = FFI()
    ffi.cdef(_cdef())
    obj, vector = _kernels_object()
    ffi.set_source(
        "flapsym._native",
        '#include <stddef.h>\n#include "points.h"\n'
        f'const char *flapsym_native_digest(void) {{ return "{native_sources.digest(GENERATED)}"; }}\n',
        sources=[f"{root}generated/{s}" for s in native_sources.c_sources(GENERATED)],
        include_dirs=[f"{root}generated/{d}" for d in native_sources.INCLUDE_DIRS],
        extra_compile_args=FLAGS,
        extra_objects=[obj],
        libraries=(["mvec"] if vector else []) + ["m"],
    )
    return ffi


if __name__ == "__main__":  # an in-place build without pip: objects under build/native, the module into flapsym/
    import shutil

    built = Path(builder(f"{ROOT}/").compile(tmpdir=str(ROOT / "build" / "native"), verbose=True))
    shutil.copy2(built, ROOT / "flapsym" / built.name)
else:
    ffibuilder = builder("")  # setuptools runs in ROOT
