"""Input validation shared by the public wrappers: errors name argument, rule and value."""
from __future__ import annotations

import math

import numpy as np


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float after checking it is finite and > 0."""
    v = finite(name, value, unit)
    if not v > 0:
        raise ValueError(f"{name} must be > 0{_u(unit)}, got {value!r}")
    return v


def nonnegative(name: str, value, unit: str = "") -> float:
    v = finite(name, value, unit)
    if v < 0:
        raise ValueError(f"{name} must be >= 0{_u(unit)}, got {value!r}")
    return v


def ratio(name: str, value, lo: float = 0.0, hi: float = 1.0, hi_open: bool = True) -> float:
    """A dimensionless number in [lo, hi) (or [lo, hi])."""
    v = finite(name, value, "")
    if v < lo or (v >= hi if hi_open else v > hi):
        rule = f"in [{lo}, {hi})" if hi_open else f"in [{lo}, {hi}]"
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    return v


def finite(name: str, value, unit: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a real number{_u(unit)}, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite{_u(unit)}, got {value!r}")
    return v


def count(name: str, value, lo: int = 1) -> int:
    """Return ``value`` as int after checking it is an integer (not a bool) >= ``lo``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lo:
        raise ValueError(f"{name} must be an integer >= {lo}, got {value!r}")
    return int(value)


def finite_array(name: str, value, ndim: int = 1) -> np.ndarray:
    """A float64 array of the given dimension with only finite entries."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of real numbers, got {value!r}") from None
    if a.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = a[~np.isfinite(a)].ravel()[0]
        raise ValueError(f"{name} must hold finite numbers only, got {bad!r}")
    return a


def _u(unit: str) -> str:
    return f" [{unit}]" if unit else ""
