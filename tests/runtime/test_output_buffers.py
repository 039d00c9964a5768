"""The reused output buffers of large batches: an array a caller holds is never written over, a released
one is reused, the idle memory stays bounded."""
from __future__ import annotations

import gc
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import flapsym.schenato2003 as schenato2003
from flapsym.runtime import output_buffers

BIG = (1 << 18, 6)  # 12 MiB of doubles: above MIN_BYTES


@pytest.fixture(autouse=True)
def empty_pool():
    output_buffers.release()
    yield
    output_buffers.release()


def test_a_held_array_is_never_handed_out_again():
    first = output_buffers.empty(BIG)
    second = output_buffers.empty(BIG)
    assert not np.shares_memory(first, second)


def test_a_released_array_is_reused_and_small_ones_are_numpys():
    first = output_buffers.empty(BIG)
    address = first.ctypes.data
    del first
    gc.collect()
    assert output_buffers.empty(BIG).ctypes.data == address
    small = output_buffers.empty((10, 6))
    assert small.base is None and small.shape == (10, 6)


def test_a_view_of_a_result_keeps_its_buffer():
    first = output_buffers.empty(BIG)
    first[:] = 7.0
    column = first[:, 2]
    assert np.shares_memory(column, first)  # the view is of the pool's memory, not a copy
    address = first.ctypes.data
    del first
    second = output_buffers.empty(BIG)
    assert second.ctypes.data != address and not np.shares_memory(second, column)
    second[:] = -1.0  # written over, the held buffer would show it in the view
    assert column.ctypes.data == address + 2 * column.itemsize and np.all(column == 7.0)


def test_arrays_taken_at_once_by_many_threads_are_all_distinct():
    with ThreadPoolExecutor(8) as pool:
        arrays = list(pool.map(lambda _: output_buffers.empty(BIG), range(16)))
    for k, a in enumerate(arrays):
        assert all(not np.shares_memory(a, b) for b in arrays[k + 1:])


def test_idle_memory_stays_under_its_bound(monkeypatch):
    monkeypatch.setattr(output_buffers, "MAX_IDLE_BYTES", 3 * (1 << 21))
    held = [output_buffers.empty((1 << 18 << k,)) for k in range(4)]  # 2, 4, 8 and 16 MiB
    del held
    output_buffers.empty((1 << 17,))  # a call trims what the released arrays left idle
    assert output_buffers.release() <= 3 * (1 << 21) + (1 << 20)


def test_a_result_a_caller_holds_survives_the_next_calls():
    p = np.array([1.2e-9, 7.15e-3, 1.05, 1 / 150, 1.0, 2 * np.pi * 150, 3.0])
    rng = np.random.default_rng(3)
    u = np.column_stack([rng.uniform(0.3, 0.7, 1 << 16), rng.uniform(-0.2, 0.2, (1 << 16, 2)),
                         rng.uniform(0.3, 0.7, 1 << 16), rng.uniform(-0.2, 0.2, (1 << 16, 2))])
    first = schenato2003.average_wrench(p, u)
    kept = first.copy()
    for scale in (0.9, 1.1, 1.2):
        again = schenato2003.average_wrench(p, u * [1, scale, scale, 1, scale, scale])
        assert not np.shares_memory(first, again)
    assert np.array_equal(first, kept)
    del first, again
    gc.collect()
    assert np.array_equal(schenato2003.average_wrench(p, u), kept)  # a reused buffer holds new values
