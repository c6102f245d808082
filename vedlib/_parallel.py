"""Threads for the sweeps: the numba kernels release the GIL (``nogil=True``), so a thread pool
runs them on all cores without copying data to other processes."""
from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ._checks import count

_POOLS: dict = {}

#: Bytes of padding on each side of `own_lines` arrays: two 64-byte cache lines (the adjacent-line
#: prefetcher fetches lines in pairs).
LINE_PAD = 128


def own_lines(a) -> np.ndarray:
    """A C-contiguous copy of ``a`` alone in its cache lines (`LINE_PAD` bytes of padding on
    each side).

    For the small arrays a kernel writes at every step (damper state, status): threads allocate
    them side by side, and two arrays of different threads in one 64-byte line make every write
    of one thread evict the line from the other's core (false sharing). Measured on 2 cores: the
    Fig. 12 envelopes 1.65x on 2 threads without the padding, 1.8x with it.
    """
    a = np.asarray(a)
    pad = LINE_PAD // a.itemsize
    buf = np.zeros(a.size + 2 * pad, dtype=a.dtype)
    out = buf[pad:pad + a.size].reshape(a.shape)
    out[...] = a
    return out


def default_workers() -> int:
    """The CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:          # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def parallel_map(f, items, workers: int | None = None) -> list:
    """``[f(x) for x in items]`` on ``workers`` threads (default: the CPUs), in order."""
    items = list(items)
    n = default_workers() if workers is None else int(workers)
    if n < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")
    if n == 1 or len(items) <= 1:
        return [f(x) for x in items]
    pool = _POOLS.get(n)
    if pool is None:
        pool = _POOLS[n] = ThreadPoolExecutor(max_workers=n, thread_name_prefix="vedlib")
    return list(pool.map(f, items))


def check_executor(executor, workers):
    """``workers`` checked (a count >= 1, or None) against ``executor`` (None or a
    ``concurrent.futures.Executor``): the one check of every runner on the executor contract."""
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ValueError(f"executor must be a concurrent.futures.Executor (with submit), "
                         f"got {type(executor).__name__}")
    if workers is None:
        return None
    if executor is not None:
        raise ValueError("workers sizes the default thread pool: give workers or executor, not both")
    return count("workers", workers)
