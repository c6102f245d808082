"""The modal layer shared by the bare and the retrofitted deck: defaults, checks and records.

Both solvers, `vedlib.bare` (the bare deck) and `vedlib.coupled` (the retrofitted deck), behind
the front door `vedlib.dynamics`, take from here the defaults of a run (`modal_setup`:
modes, counted modes, time step, free-vibration tail), the count of its time steps (`n_steps`) and
its limit (`MAX_STEPS`, `check_steps`), the checks of a train and of speeds, and the `Passage`
record they return.

Conventions: the first axle enters the span at t = 0; displacement is positive downward, in the
direction of the loads; speeds in [m/s].
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import _checks
from ._jit import jit
from .beams import Beam
from .trains import Train
from .constants import CUTOFF_FREQUENCY  # [Hz]: modes counted, the paper's 30 Hz rule

__all__ = ["Passage", "Peaks", "ModalSetup", "modal_setup", "n_steps", "step_count", "check_steps", "check_train",
           "check_speeds", "CUTOFF_FREQUENCY", "STEPS_PER_PERIOD", "MIN_STEPS_PER_PERIOD",
           "TAIL_PERIODS", "MAX_STEPS"]

#: Default time steps per period of the highest counted mode.
STEPS_PER_PERIOD = 100
#: Coarsest accepted time step, in steps per period of the highest counted mode.
MIN_STEPS_PER_PERIOD = 10
#: Free vibration computed after the last axle leaves, in periods of the first mode.
TAIL_PERIODS = 3.0
#: Most time steps a passage may take: a passage (or the slowest speed of an envelope) that
#: would need more is refused before it starts, with the estimate (ValueError). For scale,
#: HSLM-A2 (399 m) over the Vinival deck at 1 km/h takes 1.9e6 steps at the default dt; 2e7
#: steps take about 30 s with dampers (1.3 us per step, fast history) and 0.5 GB for the three
#: stored histories of a `passage` (more with ``record=True``); an envelope keeps only the
#: peaks, in memory that does not grow with the steps. Read at each call: set
#: ``vedlib.modal.MAX_STEPS`` to allow longer runs.
MAX_STEPS = 20_000_000


@dataclass(frozen=True)
class Passage:
    """Midspan response of the deck to one passage.

    Attributes
    ----------
    time : ndarray, (n_steps,)
        Time [s]; the first axle enters at 0.
    midspan_displacement : ndarray, (n_steps,)
        Deck midspan displacement [m], positive downward.
    midspan_acceleration : ndarray, (n_steps,)
        Deck midspan acceleration [m/s²].
    speed : float
        Train speed [m/s].
    dt : float
        Time step [s].
    n_modes : int
        Deck modes integrated.
    counted_modes : int
        Deck modes counted in the response (those under the cut-off frequency).
    extrapolated : bool
        True if the dampers' material was used at a temperature outside the range its record
        states (`vedlib.ved.Material.temperature_range`): Eq. (3) extrapolated. Always False for
        the bare deck.
    """

    time: np.ndarray
    midspan_displacement: np.ndarray
    midspan_acceleration: np.ndarray
    speed: float
    dt: float
    n_modes: int
    counted_modes: int
    extrapolated: bool = False

    @property
    def peak_acceleration(self) -> float:
        """max |midspan acceleration| [m/s²]."""
        return float(np.max(np.abs(self.midspan_acceleration)))

    @property
    def peak_displacement(self) -> float:
        """max |midspan displacement| [m]."""
        return float(np.max(np.abs(self.midspan_displacement)))


class Peaks(NamedTuple):
    """Peaks of the deck's midspan response at each speed of an envelope.

    Attributes
    ----------
    acceleration : ndarray
        Peak |midspan acceleration| [m/s²] (of the counted modes), per speed.
    displacement : ndarray
        Peak |midspan displacement| [m] (of the counted modes), per speed.
    """

    acceleration: np.ndarray
    displacement: np.ndarray

    def reshape(self, shape) -> "Peaks":
        """Both arrays reshaped to ``shape``."""
        return Peaks(self.acceleration.reshape(shape), self.displacement.reshape(shape))


@dataclass(frozen=True)
class ModalSetup:
    """Modes, counted modes, time step and free-vibration tail of a run (resolved defaults)."""

    n_modes: int
    counted_modes: int
    dt: float
    tail: float


def modal_setup(beam: Beam, n_modes=None, dt=None, cutoff_frequency=CUTOFF_FREQUENCY, tail=None,
                extra_frequency: float = 0.0) -> ModalSetup:
    """Resolve the defaults of a run and check the time step.

    ``n_modes`` defaults to the modes under ``cutoff_frequency`` [Hz]; the response counts the
    integrated modes under that frequency (all of them if ``cutoff_frequency`` is None). ``dt``
    defaults to 1/`STEPS_PER_PERIOD` of the period of the highest counted frequency (or of
    ``extra_frequency`` [Hz] if higher, e.g. a coupled frequency); a dt coarser than
    1/`MIN_STEPS_PER_PERIOD` of that period is an error, since the sampled peak would be wrong.
    ``tail`` [s] defaults to `TAIL_PERIODS` periods of the first mode.
    """
    if not isinstance(beam, Beam):
        raise ValueError(f"beam must be a vedlib.beams.Beam, got {type(beam).__name__}")
    if cutoff_frequency is not None:
        cutoff_frequency = _checks.positive("cutoff_frequency", cutoff_frequency, "Hz")
    if n_modes is None:
        n_modes = beam.modes_below(cutoff_frequency if cutoff_frequency is not None else CUTOFF_FREQUENCY)
    n_modes = _checks.count("n_modes", n_modes)
    f = beam.frequency(np.arange(1, n_modes + 1))
    counted = n_modes if cutoff_frequency is None else max(1, int(np.sum(f < cutoff_frequency)))
    f_top = max(float(f[counted - 1]), float(extra_frequency))
    T_top = 1.0 / f_top
    if dt is None:
        dt = T_top / STEPS_PER_PERIOD
    else:
        dt = _checks.positive("dt", dt, "s")
        if dt > T_top / MIN_STEPS_PER_PERIOD:
            raise ValueError(
                f"dt must be <= {T_top / MIN_STEPS_PER_PERIOD:.3e} s ({MIN_STEPS_PER_PERIOD} steps per "
                f"period of the highest counted frequency, {f_top:.2f} Hz), got {dt!r}")
    if tail is None:
        tail = TAIL_PERIODS / beam.frequency(1)
    tail = _checks.nonnegative("tail", tail, "s")
    return ModalSetup(n_modes, counted, float(dt), float(tail))


def check_train(train) -> None:
    """Refuse anything but a `vedlib.trains.Train` with at least one axle (ValueError)."""
    if not isinstance(train, Train):
        raise ValueError(f"train must be a vedlib.trains.Train, got {type(train).__name__}")
    if train.n_axles < 1:
        raise ValueError(f"train must have at least one axle, got {train.n_axles}")


def n_steps(train, L: float, v: float, dt: float, tail: float) -> int:
    """Time steps of a passage at ``v`` [m/s]: from the first axle's entry at t = 0 to ``tail``
    [s] after the last axle leaves the span ``L`` [m], at ``dt`` [s], counting t = 0."""
    return step_count.py_func(float(train.axle_positions[-1]), L, v, dt, tail)   # no compile


@jit
def step_count(last_axle, L, v, dt, tail):
    """`n_steps` for the last axle ``last_axle`` [m] behind the first: the one formula, also
    called by the kernels that loop over speeds."""
    return int(math.ceil(((last_axle + L) / v + tail) / dt)) + 1


def check_steps(train, L, speeds, dt, tail, stored: int = 0):
    """Refuse, before it starts, a run whose slowest speed needs more than `MAX_STEPS` steps.

    ``stored``: bytes kept per step when the histories are stored (0 for peaks only), to state
    the memory in the message.
    """
    v = float(np.min(speeds))
    duration = (float(train.axle_positions[-1]) + L) / v + tail            # [s]
    x = duration / dt
    if math.isfinite(x) and x < 1e18:
        n = n_steps(train, L, v, dt, tail)
        if n <= MAX_STEPS:
            return n
        count = f"{n:,}"
    else:
        n, count = x, f"{x:.3g}"
    mem = f", {n * stored / 1e9:.3g} GB of stored histories" if stored else ""
    raise ValueError(
        f"speed {v!r} m/s needs {count} time steps (a passage of {duration:.4g} s at dt = "
        f"{dt:.4g} s{mem}), more than MAX_STEPS = {MAX_STEPS:,}: raise the speed, shorten the "
        f"train ({float(train.axle_positions[-1]):.4g} m between first and last axle) or the "
        f"tail ({tail:.4g} s), coarsen dt, or raise vedlib.dynamics.MAX_STEPS")


def check_speeds(speeds) -> np.ndarray:
    """The speeds [m/s] as a flat float64 array: at least one, each finite and > 0 (ValueError)."""
    s = _checks.finite_array("speeds", np.atleast_1d(np.asarray(speeds, dtype=object)).ravel()
                             if np.ndim(speeds) else [speeds])
    if s.size == 0:
        raise ValueError("speeds must hold at least one speed [m/s], got none")
    if np.any(s <= 0):
        raise ValueError(f"speeds must be > 0 [m/s], got {s[s <= 0][0]!r}")
    return s
