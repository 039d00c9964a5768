"""What a compiled module of the Python API is built from, and how: the generated C library and the
Python API's loops over it (a tree's c/, python/points.* and kernels.c), and a digest of those files.

flapsym._native is built so from generated/ when flapsym is installed (build_native.py); the build
records the digest in the module, and in a checkout `flapsym.runtime.points` compares it with generated/
as it is now, so a module built before the last `flapsym regenerate` is noticed instead of silently used.
A tree of another model's (a model package registered beside flapsym, regenerated into a directory of
its own) is compiled the same way on first use, into the cache (`compiled`).

generated/python/kernels.c (the vectorised loops) is compiled on its own, into an object linked into the
module, because its flags must not reach the library: where glibc's libmvec is there (x86-64 Linux),
-fopenmp-simd and sin and cos as plain functions let the compiler call their vector variants, and the
library keeps GCC's sin/cos builtins (it pairs sin and cos of one angle into one sincos call).
"""
from __future__ import annotations

import ctypes.util
import hashlib
import importlib.util
import os
import platform
import sys
from pathlib import Path

INCLUDE_DIRS = ("c/include", "python")
HEADER = "python/points.h"
KERNELS = "python/kernels.c"  # compiled on its own, with the flags of its vector loops


def c_sources(generated: Path) -> list[str]:
    """The sources compiled, relative to generated/: every file of the C library, and the loops."""
    return [*(p.relative_to(generated).as_posix() for p in sorted((generated / "c" / "src").glob("*.c"))),
            "python/points.c"]


def files(generated: Path) -> list[Path]:
    """Every file the build reads, in a fixed order."""
    headers = sorted((generated / "c" / "include").rglob("*.h"))
    return [*(generated / s for s in c_sources(generated)), generated / KERNELS, *headers, generated / HEADER]


def digest(generated: Path) -> str:
    h = hashlib.sha256()
    for path in files(generated):
        h.update(path.relative_to(generated).as_posix().encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


FLAGS = ["-O2", "-std=c99"]
VECTOR_FLAGS = ["-DFLAPSYM_POINTS_SIMD", "-fopenmp-simd", "-fno-builtin-sin", "-fno-builtin-cos", "-fno-math-errno"]
# The kernels' checks compare every lane's inputs unconditionally; GCC selects between them (a vector
# loop, no branch) only if a comparison may not trap. Values are IEEE's either way; the flags are unread.
KERNEL_FLAGS = ["-fno-trapping-math"]


def cdef(generated: Path) -> str:
    """points.h without its comment, and the digest accessor: what cffi declares."""
    text = (generated / HEADER).read_text()
    body = text[text.index("*/") + 2:]
    return body + "\nconst char *flapsym_native_digest(void);\n"


def vector_math() -> bool:
    """glibc's vector math library on x86-64 Linux (the vector variants the kernels' `declare simd` names)."""
    return sys.platform == "linux" and platform.machine() in ("x86_64", "AMD64") and bool(ctypes.util.find_library("mvec"))


def kernels_object(generated: Path, build_dir: Path, build: bool = True) -> tuple[str, bool]:
    """The tree's python/kernels.c compiled with its own flags into build_dir (with build False, only
    where it will be); whether with vector math."""
    import setuptools  # noqa: F401  (its distutils, also where the standard library has none)
    from distutils.ccompiler import new_compiler
    from distutils.sysconfig import customize_compiler

    compiler = new_compiler()
    customize_compiler(compiler)
    vector = vector_math()
    flags = FLAGS + KERNEL_FLAGS + (VECTOR_FLAGS if vector else [])
    source = [str(generated / KERNELS)]
    if not build:  # the path compile() gives it
        (obj,) = compiler.object_filenames(source, output_dir=str(build_dir))
        return obj, vector
    (obj,) = compiler.compile(source, output_dir=str(build_dir),
                              include_dirs=[str(generated / d) for d in INCLUDE_DIRS], extra_postargs=flags)
    return obj, vector


def builder(generated: Path, build_dir: Path, module: str = "flapsym._native", prefix: str | None = None,
            build_kernels: bool = True):
    """The cffi builder of a module over the tree `generated`; its sources named as `prefix` + their path
    in the tree (setuptools wants them relative to the project; None: absolute). With build_kernels False
    the kernels' object is only named: setup.py compiles it when it builds the extension (every setup.py
    run constructs the builder, an sdist's too)."""
    from cffi import FFI

    prefix = f"{generated}/" if prefix is None else prefix
    ffi = FFI()
    ffi.cdef(cdef(generated))
    obj, vector = kernels_object(generated, build_dir, build=build_kernels)
    ffi.set_source(
        module,
        '#include <stddef.h>\n#include "points.h"\n'
        f'const char *flapsym_native_digest(void) {{ return "{digest(generated)}"; }}\n',
        sources=[f"{prefix}{s}" for s in c_sources(generated)],
        include_dirs=[f"{prefix}{d}" for d in INCLUDE_DIRS],
        extra_compile_args=FLAGS,
        extra_objects=[obj],
        libraries=(["mvec"] if vector else []) + ["m"],
    )
    return ffi


def compiled(generated: Path, cache: Path):
    """The Python API's compiled module for the tree `generated`, built on first use below `cache` (by
    the tree's digest: a regenerated tree is built again) and loaded. Needs a C compiler."""
    key = digest(generated)[:16]
    name = f"_flapsym_points_{key}"
    build_dir = cache / "native" / key
    built = sorted(build_dir.glob(f"{name}.*.so")) + sorted(build_dir.glob(f"{name}.*.pyd"))
    if not built:
        build_dir.mkdir(parents=True, exist_ok=True)
        built = [Path(builder(generated, build_dir, name).compile(tmpdir=str(build_dir)))]
    spec = importlib.util.spec_from_file_location(name, os.fspath(built[0]))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
