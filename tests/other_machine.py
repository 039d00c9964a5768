"""The environment of another machine, for the cold regeneration that must still write the committed tree
(test_install.py's wheel runs under it): what differs between machines is never committed."""
from __future__ import annotations

import os
import platform

SEED = "97"  # neither the session's (conftest.py) nor Python's random one that wrote generated/


def other_machine() -> dict[str, str]:
    """An environment whose floating-point paths differ as another machine's would: NumPy's SIMD kernels
    above the baseline switched off, OpenBLAS on another kernel and thread count, another hash seed."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", PYTHONHASHSEED=SEED)
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # NumPy without runtime dispatch
        __cpu_dispatch__, __cpu_features__ = [], {}
    disabled = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    if disabled:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(disabled)
    if platform.machine() in ("x86_64", "AMD64"):
        env["OPENBLAS_CORETYPE"] = "Sandybridge"
    env.pop("OPENBLAS_L2_SIZE", None)
    return env
