"""The output arrays of large batches, taken from buffers that earlier calls returned and the caller let go.

Writing a fresh array of many megabytes costs a page fault and the kernel's zeroing of every page: on
the project machine, 36 doubles a point written into fresh memory took 2.6 times as long as into memory
written before, about as long as computing them. A sweep calls the same function on batches of one size
over and over, so the buffer of the last batch is reused for the next. A buffer is reused only when
nothing but this module refers to it (every array handed out is a view of it, and holds it), so an
array a caller still has is never written over.
"""
from __future__ import annotations

import math
import sys
import threading

import numpy as np

MIN_BYTES = 1 << 20  # below this NumPy's allocator reuses memory itself
MAX_IDLE_BYTES = 1 << 29  # idle buffers beyond this are freed, the most recently used kept

_lock = threading.Lock()
_buffers: list[np.ndarray] = []  # owned here, each a 1-D byte array; the most recently used last


def _count_alone() -> int:
    """What getrefcount says of an array only a list refers to, asked as _idle asks it (the count of the
    argument itself differs between Python versions)."""
    probe = [np.empty(1, np.uint8)]
    return sys.getrefcount(probe[0])


_ALONE = _count_alone()


def _idle(k: int) -> bool:
    # no reference but the list's: no view of it lives anywhere
    return sys.getrefcount(_buffers[k]) == _ALONE


def empty(shape: tuple[int, ...], dtype=float) -> np.ndarray:
    """An uninitialised C-contiguous array, like np.empty: a view of an idle buffer of at least its size
    (and at most twice) when one is there, else of a new buffer kept for later calls."""
    dtype = np.dtype(dtype)
    nbytes = math.prod(shape) * dtype.itemsize
    if nbytes < MIN_BYTES:
        return np.empty(shape, dtype)
    with _lock:
        found = next((k for k in range(len(_buffers) - 1, -1, -1)
                      if nbytes <= _buffers[k].nbytes <= 2 * nbytes and _idle(k)), None)
        buffer = _buffers.pop(found) if found is not None else np.empty(nbytes, np.uint8)
        array = buffer[:nbytes].view(dtype).reshape(shape)
        _buffers.append(buffer)
        _trim(MAX_IDLE_BYTES)
    return array


def _trim(limit: int) -> int:
    """Free the least recently used idle buffers while the idle ones hold more than `limit` bytes; the
    bytes freed."""
    idle = [k for k in range(len(_buffers)) if _idle(k)]
    total = sum(_buffers[k].nbytes for k in idle)
    freed = 0
    for k in idle:
        if total - freed <= limit:
            break
        freed += _buffers[k].nbytes
        _buffers[k] = None  # type: ignore[call-overload]
    _buffers[:] = [b for b in _buffers if b is not None]
    return freed


def release() -> int:
    """Free every idle buffer now; the bytes freed."""
    with _lock:
        return _trim(0)
