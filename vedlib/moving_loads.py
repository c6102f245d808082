"""Moving axle loads on a simply supported span: the modal force vector Q(t) of Eq. (10h).

An axle at distance p_j behind the first one is at x_j(t) = v t - p_j and loads the span while
0 ≤ x_j ≤ L. For mode n the modal force is

    Q_n(t) = Σ_{j on span} P_j sin(nπ(vt - p_j)/L) = Im[ e^{inπvt/L} Σ_{j on span} P_j e^{-inπ p_j/L} ],

and because the axles on the span form a contiguous run of the sorted list, the sum is a difference
of two prefix sums: each step costs O(1) per mode whatever the number of axles (only the two ends
of the run move), and the phase e^{inπvt/L} advances by one complex rotation per step.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _checks
from ._jit import jit

__all__ = ["modal_force", "LoadTable", "load_table"]


class LoadTable(NamedTuple):
    """Prefix sums of P_k e^{-ijπ p_k/L} for modes j = 1..n_modes of a span L (arrays, for kernels).

    Attributes
    ----------
    positions : ndarray, (n_axles,)
        Axle distances p_k behind the first axle [m], non-decreasing.
    re, im : ndarray, (n_modes, n_axles + 1)
        Real and imaginary parts of the prefix sums [N]; column 0 is zero.
    length : float
        Span L [m].
    """

    positions: np.ndarray
    re: np.ndarray
    im: np.ndarray
    length: float


def load_table(train, length: float, n_modes: int) -> LoadTable:
    """The `LoadTable` of ``train`` on a span ``length`` [m] for ``n_modes`` modes."""
    p = np.ascontiguousarray(train.axle_positions, dtype=np.float64)
    P = np.ascontiguousarray(train.axle_loads, dtype=np.float64)
    j = np.arange(1, n_modes + 1)[:, None]
    z = P[None, :] * np.exp(-1j * j * np.pi * p[None, :] / length)
    pre = np.zeros((n_modes, p.size + 1), dtype=np.complex128)
    pre[:, 1:] = np.cumsum(z, axis=1)
    return LoadTable(p, np.ascontiguousarray(pre.real), np.ascontiguousarray(pre.imag), float(length))


@jit
def advance_window(pos, s, L, first, last):
    """Move the run [first, last] of axles on the span to front position s = V t [m]."""
    n = pos.size
    while last + 1 < n and pos[last + 1] <= s:
        last += 1
    while first < n and pos[first] < s - L:
        first += 1
    return first, last


@jit
def _modal_force_series(pos, pre_re, pre_im, L, v, t, out):
    """Q_j(t_i) of Eq. (10h) at the sorted times t (naive-rate reference for tests and plots)."""
    n_modes = pre_re.shape[0]
    first, last = 0, -1
    for i in range(t.size):
        s = v * t[i]
        first, last = advance_window(pos, s, L, first, last)
        for j in range(n_modes):
            a = (j + 1) * np.pi * s / L
            sr = pre_re[j, last + 1] - pre_re[j, first]
            si = pre_im[j, last + 1] - pre_im[j, first]
            out[i, j] = np.sin(a) * sr + np.cos(a) * si


def modal_force(train, length: float, speed: float, time, n_modes: int = 1) -> np.ndarray:
    """Modal forces Q_j(t) [N] of Eq. (10h), j = 1..n_modes, at times ``time`` [s] (sorted).

    Returns an array of shape (n_times, n_modes). The first axle enters the span at t = 0.
    """
    v = _checks.positive("speed", speed, "m/s")
    L = _checks.positive("length", length, "m")
    t = _checks.finite_array("time", time)
    if t.size > 1 and np.any(np.diff(t) < 0):
        raise ValueError("time must be non-decreasing")
    tab = load_table(train, L, int(n_modes))
    out = np.zeros((t.size, int(n_modes)))
    _modal_force_series(tab.positions, tab.re, tab.im, L, v, t, out)
    return out
