"""The records of retrofitted runs: a passage (`CoupledPassage`), a run as the kernel left it
(`Run`, the joint between a model class and `vedlib.coupled.model.RetrofittedModel`) and passages
in a row (`RepeatedPassages`)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..corrector import Records
from ..modal import Passage

__all__ = ["CoupledPassage", "Run", "RepeatedPassages"]


@dataclass(frozen=True)
class CoupledPassage(Passage):
    """`Passage` of the retrofitted deck, with the modal records when asked for (``record=True``).

    Extra attributes (None unless recorded)
    ---------------------------------------
    modal_displacement, modal_velocity : ndarray, (n_steps, n)
        ξ [m] and ξ̇ [m/s].
    modal_force : ndarray, (n_steps, n)
        Q(t) [N] (zero on the auxiliary modes).
    damper_energy : ndarray, (n_steps, n_dampers)
        Work absorbed per unit volume W = ∫τ dγ [J/m³] of each damper, counted from the
        ``initial_energy`` of the passage (row 0).
    damper_force : ndarray, (n_steps, n_dampers)
        F_D [N] of each damper (Eq. 6).
    corrector_iterations : int
        Largest number of corrector iterations taken by a step.
    mean_corrector_iterations : float
        Corrector iterations per step, on average over the passage.
    final_damper_energy : ndarray, (n_dampers,)
        W [J/m³] of each damper at the end of the passage, recorded or not (fractional dampers
        only): the ``initial_energy`` of a next passage over the same dampers.
    """

    modal_displacement: np.ndarray | None = None
    modal_velocity: np.ndarray | None = None
    modal_force: np.ndarray | None = None
    damper_energy: np.ndarray | None = None
    damper_force: np.ndarray | None = None
    corrector_iterations: int = 0
    mean_corrector_iterations: float = 0.0
    final_damper_energy: np.ndarray | None = None


@dataclass(frozen=True)
class Run:
    """One passage of a `vedlib.coupled.RetrofittedModel` (``run``), as the kernel left it.

    Attributes
    ----------
    peak_acceleration, peak_displacement : float
        Peak |midspan acceleration| [m/s²] and |midspan displacement| [m].
    displacement, acceleration : ndarray
        Midspan histories [m], [m/s²] of length n_steps, or of length 0 when not stored.
    records : vedlib.corrector.Records or None
        The modal and damper histories, when recorded (fractional dampers).
    most_iterations : int
        Corrector iterations of the step that took the most (1 for Kelvin dampers).
    mean_iterations : float
        Corrector iterations per step (1.0 for Kelvin dampers).
    final_energy : ndarray or None
        W [J/m³] of each damper at the end (fractional dampers).
    """

    peak_acceleration: float
    peak_displacement: float
    displacement: np.ndarray
    acceleration: np.ndarray
    records: Records | None
    most_iterations: int
    mean_iterations: float
    final_energy: np.ndarray | None


@dataclass(frozen=True)
class RepeatedPassages:
    """Passages of one train in a row over the same dampers (`vedlib.dynamics.repeated_passages`).

    Attributes
    ----------
    peak_acceleration : ndarray, (n_passages,)
        Peak |midspan acceleration| [m/s²] of each passage.
    peak_displacement : ndarray, (n_passages,)
        Peak |midspan displacement| [m] of each passage.
    initial_energy : ndarray, (n_passages, n_dampers)
        W [J/m³] of each damper at the start of each passage (row 0: the given initial energy).
    initial_modulus : ndarray, (n_passages, n_dampers)
        G [Pa] of Eq. (3) at that energy and the temperature: the modulus of the first step.
    final_energy : ndarray, (n_dampers,)
        W [J/m³] after the last passage.
    speed : float
        [m/s].
    temperature : float
        [°C].
    extrapolated : bool
        True if ``temperature`` is outside the temperature range of the dampers' material
        (`vedlib.ved.Material.temperature_range`): Eq. (3) extrapolated.
    """

    peak_acceleration: np.ndarray
    peak_displacement: np.ndarray
    initial_energy: np.ndarray
    initial_modulus: np.ndarray
    final_energy: np.ndarray
    speed: float
    temperature: float
    extrapolated: bool = False

    @property
    def n_passages(self) -> int:
        """Number of passages."""
        return int(self.peak_acceleration.size)
