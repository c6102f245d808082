"""The largest peak over a continuous speed interval, not over the points of a grid.

An envelope sampled on a grid of speeds misses the top of a resonance that falls between two
points: resonance peaks are a few km/h wide at 2 % damping and narrower at higher orders, so a
3.6 km/h grid can show a peak 9 % low and a 9 km/h grid 45 % low. `maximum` starts from the grid's
envelope, brackets every local maximum of it (the ends of the interval included) between its grid
neighbours, and zooms into each bracket until the speed of its top is known to ``tolerance``
(default 0.01 km/h). The first zoom step runs ``ZOOM_POINTS`` passages evenly spaced in each
bracket (so that a second bump within two grid steps is seen) and keeps the two spacings around
the best one; each later step runs the two midpoints of that bracket's halves and halves it again.
The passages of all brackets of a step go to the threads in one call of the front door
(`vedlib.dynamics.peaks`), bare or retrofitted, with every option and rule of a run.

What it cannot find: a resonance whose top lies between two grid points while the grid's envelope
has no local maximum next to it (a peak narrower than the grid step on a rising or falling
flank). The grid must resolve every resonance as a bump, however coarsely; the refinement then
finds its top.

Speeds in [m/s], accelerations in [m/s²], displacements in [m].
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks
from .modal import Peaks, check_speeds, check_train

__all__ = ["Maximum", "maximum", "maxima", "checked_peak", "SPEED_TOLERANCE", "ZOOM_POINTS",
           "local_maxima"]

#: Default speed tolerance [m/s]: the top of each peak is located to 0.01 km/h.
SPEED_TOLERANCE = 0.01 / 3.6
#: Passages evenly spaced in each bracket at the first zoom step: the bracket of two grid steps
#: shrinks to 2/7 of its width (then by half a step: about 6 + 2 x 7 passages from 3.6 km/h).
ZOOM_POINTS = 6
#: Passages per bracket in each later step: the bracket [x - h, x + h] gets x - h/2 and
#: x + h/2 (x itself is known), and shrinks to half its width.
FINE_POINTS = 3


@dataclass(frozen=True)
class Maximum:
    """One train's largest peaks over the speed interval of a grid.

    Attributes
    ----------
    train : str
        The train's name.
    acceleration : float
        Largest peak |midspan acceleration| over the interval [m/s²].
    speed : float
        The speed where it is reached [m/s], known to ``tolerance``.
    displacement : float
        Largest peak |midspan displacement| over the interval [m].
    displacement_speed : float
        The speed where that is reached [m/s], known to ``tolerance``.
    interval : (float, float)
        The speed interval searched, the first and last speed of the grid [m/s].
    tolerance : float
        The speed of each maximum is known to within this [m/s].
    temperature : float or None
        The dampers' temperature [°C]; None for the bare deck.
    grid_acceleration : float
        The largest peak acceleration on the grid's speeds alone [m/s²].
    grid_speed : float
        The grid speed of ``grid_acceleration`` [m/s].
    evaluations : int
        Passages run beyond the grid's.
    """

    train: str
    acceleration: float
    speed: float
    displacement: float
    displacement_speed: float
    interval: tuple
    tolerance: float
    temperature: float | None
    grid_acceleration: float
    grid_speed: float
    evaluations: int

    @property
    def speed_kmh(self) -> float:
        """``speed`` in [km/h]."""
        return 3.6 * self.speed

    @property
    def at_end(self) -> bool:
        """True if the maximum sits at an end of the interval: it may lie outside it."""
        lo, hi = self.interval
        return hi > lo and (self.speed - lo <= self.tolerance or hi - self.speed <= self.tolerance)

    @property
    def grid_shortfall(self) -> float:
        """How far the grid's largest peak falls short of the maximum, relative to it [-]."""
        return 1.0 - self.grid_acceleration / self.acceleration if self.acceleration > 0 else 0.0

    def margin(self, limit: float) -> float:
        """(limit - acceleration) / limit [-]: > 0 under the limit, < 0 over it."""
        limit = _checks.positive("limit", limit, "m/s²")
        return (limit - self.acceleration) / limit

    def verdict(self, limit: float, digits: int = 3) -> str:
        """The maximum against ``limit`` [m/s²] with its margin and basis, as a phrase:
        ``"6.158 m/s² at 219.05 km/h, 76.0 % over the limit 3.5 m/s² (maximum over 144–306
        km/h)"``."""
        m = self.margin(limit)
        side = "under" if m > 0 else ("over" if m < 0 else "at")
        lo, hi = (3.6 * x for x in self.interval)
        return (f"{self.acceleration:.{digits}f} m/s² at {self.speed_kmh:.2f} km/h, "
                f"{abs(100 * m):.1f} % {side} the limit {limit:g} m/s² "
                f"(maximum over {lo:g}–{hi:g} km/h)")


def local_maxima(values) -> np.ndarray:
    """Indices of the local maxima of ``values`` along a grid, its ends included (an end counts
    when it is not below its one neighbour)."""
    p = np.asarray(values, dtype=float)
    if p.size == 1:
        return np.array([0])
    left = np.r_[True, p[1:] >= p[:-1]]
    right = np.r_[p[:-1] >= p[1:], True]
    return np.flatnonzero(left & right)


def maximum(deck, train, speeds, *, retrofit=None, temperature: float = 20.0,
            tolerance: float = SPEED_TOLERANCE, grid: Peaks | None = None,
            **options) -> Maximum:
    """The largest peak acceleration and displacement of ``train`` over the speed interval
    [min(speeds), max(speeds)] [m/s], refined between the grid's points.

    Parameters
    ----------
    deck : vedlib.beams.Beam
    train : vedlib.trains.Train
    speeds : array_like
        The grid [m/s]: its envelope is computed (or taken from ``grid``) and every local maximum
        of it refined. Its first and last speeds bound the interval; a single speed is its own
        maximum.
    retrofit, temperature, **options
        As `vedlib.dynamics.peaks` (``workers``, ``initial_energy``, rules, modes, damper
        model, time step, ...).
    tolerance : float
        The speed of each maximum is located to within this [m/s], > 0 (default 0.01 km/h).
    grid : vedlib.modal.Peaks, optional
        The envelope already computed on ``speeds`` with the same arguments (it is not
        recomputed; it must be of the same length as ``speeds``).

    Returns
    -------
    Maximum
    """
    check_train(train)
    s = check_speeds(speeds)
    tol = _checks.positive("tolerance", tolerance, "m/s")
    evaluate = _evaluator(deck, train, retrofit, temperature, options)
    s, acc, disp = _sorted_grid(evaluate, s, grid)
    xs, a, d, n_runs = _zoom(evaluate, s, acc, disp, tol)
    i, k, g = int(np.argmax(a)), int(np.argmax(d)), int(np.argmax(acc))
    return Maximum(train.name, float(a[i]), float(xs[i]), float(d[k]), float(xs[k]),
                   (float(s[0]), float(s[-1])), tol,
                   None if retrofit is None else float(temperature),
                   float(acc[g]), float(s[g]), n_runs)


def maxima(deck, trains, speeds, **kwargs) -> dict:
    """`maximum` of each train of ``trains``: a dict name → `Maximum` (arguments as
    `maximum`, ``grid`` excepted)."""
    if "grid" in kwargs:
        raise ValueError("grid is one train's envelope: give it to maximum(), not maxima()")
    trains = list(trains)
    if not trains:
        raise ValueError("trains must hold at least one train, got none")
    return {t.name: maximum(deck, t, speeds, **kwargs) for t in trains}


def checked_peak(deck, train, speeds, limit: float, **kwargs) -> tuple:
    """The peak acceleration [m/s²] that decides a check against ``limit`` [m/s²], and whether
    it is the maximum over the interval: ``(value, True)`` with the refined `maximum` when the
    grid's speeds stay within the limit, ``(value, False)`` with the grid's largest peak when one
    of them already exceeds it. The maximum over the interval is never below the grid's, so a
    grid over the limit decides the check without refining (what a design search needs: most of
    its candidates fail, and each is refined only if it passes on the grid). Arguments as
    `maximum`."""
    limit = _checks.positive("limit", limit, "m/s²")
    options = dict(kwargs)
    retrofit, temperature = options.pop("retrofit", None), options.pop("temperature", 20.0)
    tolerance, grid = options.pop("tolerance", SPEED_TOLERANCE), options.pop("grid", None)
    check_train(train)
    s = check_speeds(speeds)
    tol = _checks.positive("tolerance", tolerance, "m/s")
    evaluate = _evaluator(deck, train, retrofit, temperature, options)
    s, acc, _ = _sorted_grid(evaluate, s, grid)
    if acc.max() > limit:
        return float(acc.max()), False
    # the acceleration's brackets only: the displacement's maximum does not decide the check
    _, a, _, _ = _zoom(evaluate, s, acc, None, tol)
    return float(np.max(a)), True


def _evaluator(deck, train, retrofit, temperature, options):
    """The peaks of ``train`` at an array of speeds [m/s], through the front door."""
    from .dynamics import peaks as front_door          # deferred: dynamics imports the solvers

    kw = dict(options)
    if retrofit is not None:
        kw.update(retrofit=retrofit, temperature=temperature)
    return lambda v: front_door(deck, train, v, **kw)


def _sorted_grid(evaluate, s, grid) -> tuple:
    """The grid's speeds [m/s] in increasing order, each once, with their peak accelerations
    and displacements: ``grid`` (checked against ``s``) or, if None, the envelope run on ``s``."""
    if grid is None:
        grid = evaluate(s)
    else:
        if not isinstance(grid, Peaks):
            raise ValueError(f"grid must be a vedlib.modal.Peaks, got {type(grid).__name__}")
        if np.size(grid.acceleration) != s.size or np.size(grid.displacement) != s.size:
            raise ValueError(f"grid must hold one peak per speed ({s.size}), got "
                             f"{np.size(grid.acceleration)} accelerations and "
                             f"{np.size(grid.displacement)} displacements")
    order = np.argsort(s, kind="stable")
    s = s[order]
    acc = np.asarray(grid.acceleration, dtype=float).ravel()[order]
    disp = np.asarray(grid.displacement, dtype=float).ravel()[order]
    keep = np.r_[True, np.diff(s) > 0]                  # a speed given twice counts once
    return s[keep], acc[keep], disp[keep]


def _zoom(evaluate, s, acc, disp, tol, points: int = ZOOM_POINTS) -> tuple:
    """Every speed evaluated (the grid's and the brackets'), their peaks and the passages run.

    A bracket [lo, hi] around a local maximum of one quantity (0: acceleration, 1: displacement;
    ``disp`` None: the acceleration's alone)
    gets ``points`` evenly spaced passages at the first step and ``FINE_POINTS`` (its two new
    midpoints) at each later one, h = (hi - lo)/(k + 1) apart, and shrinks to [x - h, x + h]
    around the best speed x evaluated in it, until h <= tol. All brackets of a step are
    evaluated in one call; a speed already run is not run again.
    """
    xs, a, d = list(s), list(acc), list(acc if disp is None else disp)
    brackets = []
    for q, p in ((0, acc),) + (() if disp is None else ((1, disp),)):
        for i in local_maxima(p):
            lo, hi = s[max(i - 1, 0)], s[min(i + 1, s.size - 1)]
            if hi > lo:
                brackets.append((float(lo), float(hi), q))
    brackets = sorted(set(brackets))
    runs, k = 0, points
    while brackets:
        steps = [(hi - lo) / (k + 1) for lo, hi, _ in brackets]
        new = np.unique(np.concatenate([lo + h * np.arange(1, k + 1)
                                        for (lo, _, _), h in zip(brackets, steps)]))
        known = np.sort(np.asarray(xs))          # a speed already run is not run again
        j = np.clip(np.searchsorted(known, new), 1, known.size - 1)
        near = np.minimum(np.abs(known[j] - new), np.abs(known[j - 1] - new))
        new = new[near > 1e-9]
        k = FINE_POINTS                          # after the first step: halve the bracket
        if new.size:
            out = evaluate(new)
            runs += new.size
            xs.extend(new.tolist())
            a.extend(np.asarray(out.acceleration, dtype=float).ravel().tolist())
            d.extend(np.asarray(out.displacement, dtype=float).ravel().tolist())
        X, P = np.asarray(xs), (np.asarray(a), np.asarray(d))
        nxt = []
        for (lo, hi, q), h in zip(brackets, steps):
            inside = (X >= lo) & (X <= hi)
            x = X[inside][int(np.argmax(P[q][inside]))]
            if h > tol:
                nxt.append((max(lo, x - h), min(hi, x + h), q))
        brackets = nxt
    return np.asarray(xs), np.asarray(a), np.asarray(d), runs
