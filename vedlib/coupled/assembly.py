"""The coupled system of the retrofitted bridge in modal space: deck + auxiliary beam (Eqs 9–10).

Unknowns ξ = (ξ_1^B … ξ_{N_B}^B, ξ_1^b … ξ_{N_b}^b) (Eq. 10a); block-diagonal M, C, K of the two
beams (Eqs 10b–e); damper elongations D = R ξ (Eq. 10f). Loads act on the deck modes only
(Eq. 10h, `vedlib.moving_loads`). What the devices add to these matrices is their model's
(`vedlib.coupled.fractional`, `vedlib.coupled.kelvin`).

Note on Eq. (10e): the paper prints K_ii = ω_i² m L, but with the modal mass m L/2 of Eq. (10c) the
modal frequencies are right only with K_ii = ω_i² m L/2, which is what is assembled here.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..beams import Beam
from ..constants import N_AUX_MODES, N_DECK_MODES
from ..modal import CUTOFF_FREQUENCY

__all__ = ["System", "assemble"]


@dataclass(frozen=True)
class System:
    """Modal matrices of the retrofitted bridge (Eqs 10b–10f).

    Attributes
    ----------
    M, C, K : ndarray, (n, n)
        Mass [kg], damping [N s/m], stiffness [N/m] of the two beams, n = n_deck + n_aux.
    R : ndarray, (n_dampers, n)
        Elongations D = R ξ [m] (Eq. 10f).
    n_deck, n_aux : int
    w_out : ndarray, (n,)
        Midspan weights sin(jπ/2) of the counted deck modes (0 elsewhere).
    counted_modes : int
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    R: np.ndarray
    n_deck: int
    n_aux: int
    w_out: np.ndarray
    counted_modes: int


def assemble(deck: Beam, retrofit, n_deck: int = N_DECK_MODES, n_aux: int = N_AUX_MODES,
             cutoff_frequency=CUTOFF_FREQUENCY) -> System:
    """M, C, K (Eqs 10b–e) and R (Eq. 10f) for ``n_deck`` deck and ``n_aux`` auxiliary modes."""
    retrofit.check_deck(deck)
    n_deck, n_aux = _checks.count("n_deck", n_deck), _checks.count("n_aux", n_aux)
    aux = retrofit.auxiliary_beam
    jB = np.arange(1, n_deck + 1)
    jb = np.arange(1, n_aux + 1)
    mB, mb = deck.modal_mass, aux.modal_mass
    wB, wb = deck.omega(jB), aux.omega(jb)
    M = np.diag(np.concatenate([np.full(n_deck, mB), np.full(n_aux, mb)]))              # (10c)
    C = np.diag(np.concatenate([2 * deck.damping_ratio * wB * mB,
                                2 * aux.damping_ratio * wb * mb]))                       # (10d)
    K = np.diag(np.concatenate([wB ** 2 * mB, wb ** 2 * mb]))                            # (10e)
    x = retrofit.positions[:, None]
    R = np.hstack([np.sin(jB[None, :] * np.pi * x / deck.length),
                   -np.sin(jb[None, :] * np.pi * x / aux.length)])                        # (10f)
    if cutoff_frequency is None:
        counted = n_deck
    else:
        counted = max(1, int(np.sum(deck.frequency(jB) < cutoff_frequency)))
    w_out = np.zeros(n_deck + n_aux)
    w_out[:counted] = np.sin(jB[:counted] * np.pi / 2)
    return System(M, C, K, np.ascontiguousarray(R), int(n_deck), int(n_aux), w_out, counted)
