"""The Python API's C (generated/python: the point loops and the vectorised kernels) compiles without a
warning under the C library's own warning flags, with and without the vector path; the module's build
(flapsym.runtime.native_sources) uses fewer flags, so a warning there would otherwise pass unseen."""
from __future__ import annotations

import subprocess

import pytest

from c_library import ROOT, WARNINGS
from conftest import require_tool
from flapsym.runtime import native_sources

GENERATED = ROOT / "generated"


@pytest.mark.parametrize("vector", [False, True], ids=["scalar", "vector"])
@pytest.mark.parametrize("source", ["python/points.c", native_sources.KERNELS])
def test_the_api_c_compiles_without_a_warning(source, vector):
    gcc = require_tool("gcc", "gcc")
    flags = native_sources.FLAGS + native_sources.KERNEL_FLAGS + (native_sources.VECTOR_FLAGS if vector else [])
    includes = [f"-I{GENERATED / d}" for d in native_sources.INCLUDE_DIRS]
    done = subprocess.run([gcc, *WARNINGS.split(), *flags, *includes, "-fsyntax-only", str(GENERATED / source)],
                          capture_output=True, text=True)
    assert done.returncode == 0 and not done.stderr, done.stderr[-3000:]
