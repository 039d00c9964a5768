"""What the compiled module flapsym._native is built from: the generated C library and the Python API's
loops over it (generated/c/, generated/python/points.* and kernels.c), and a digest of those files. The build records
the digest in the module; in a checkout, `flapsym.runtime.points` compares it with generated/ as it is now, so a
module built before the last `flapsym regenerate` is noticed instead of silently used."""
from __future__ import annotations

import hashlib
from pathlib import Path

INCLUDE_DIRS = ("c/include", "python")
HEADER = "python/points.h"
KERNELS = "python/kernels.c"  # compiled on its own, with the flags of its vector loops (build_native.py)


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
