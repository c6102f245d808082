"""The retrofitted deck with linear Kelvin dampers (Eq. 11 per damper): `KelvinModel`.

Each damper is a spring K_D and a dashpot C_D of constant (G_E, η) (`vedlib.ved.kelvin_damper`),
added to the beams' matrices through the elongations D = R ξ (`kelvin_matrices`); the coupled
linear system is stepped by Newmark (`vedlib.integrate.newmark_linear`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..integrate import LinearSystem, newmark_linear
from ..ved import kelvin_damper
from .assembly import System
from .model import RetrofittedModel
from .options import RunOptions
from .records import Run

__all__ = ["KelvinModel", "kelvin_matrices"]


def kelvin_matrices(system: System, retrofit, deck, kelvin) -> tuple:
    """C + Rᵀ C_D R [N s/m] and K + Rᵀ K_D R [N/m] for Kelvin dampers ``kelvin`` = (G_E [Pa],
    η [-]), Eq. (11) per damper (`vedlib.ved.kelvin_damper`)."""
    G_E = _checks.positive("kelvin G_E", kelvin[0], "Pa")
    eta = _checks.positive("kelvin eta", kelvin[1])
    S = np.array([d.shear_area for d in retrofit.dampers])
    h = np.array([d.thickness for d in retrofit.dampers])
    CD, KD = kelvin_damper(G_E, eta, S, h, deck.omega(1))
    R = system.R
    return system.C + R.T @ (CD[:, None] * R), system.K + R.T @ (KD[:, None] * R)


@dataclass(frozen=True)
class KelvinModel(RetrofittedModel, kind="kelvin"):
    """`RetrofittedModel` with linear Kelvin dampers (Eq. 11 per damper), stepped by Newmark.

    Extra attributes: ``C``, ``K`` (n, n), the damping [N s/m] and stiffness [N/m] of the beams
    with the dampers added (`kelvin_matrices`). The temperature is not used.
    """

    C: np.ndarray
    K: np.ndarray

    @classmethod
    def check_options(cls, options: RunOptions) -> None:
        if options.kelvin is None or len(options.kelvin) != 2:
            raise ValueError(f"damper_model='kelvin' needs kelvin=(G_E [Pa], eta [-]), got "
                             f"{options.kelvin!r}")

    @classmethod
    def device_arrays(cls, system: System, retrofit, deck, options: RunOptions) -> dict:
        """``C`` and ``K`` of the beams with the dampers (`kelvin_matrices`)."""
        C, K = kelvin_matrices(system, retrofit, deck, options.kelvin)
        return dict(C=C, K=K)

    def energies(self, initial_energy) -> np.ndarray:
        W0 = super().energies(initial_energy)
        if np.any(W0 != 0.0):
            raise ValueError(f"initial_energy applies to damper_model='fractional' only (Kelvin "
                             f"dampers have no energy state), got {initial_energy!r}")
        return W0

    def run(self, v: float, W0, store: bool, record: bool) -> Run:
        if record:
            raise ValueError("record=True is available with damper_model='fractional' only")
        n_steps = self.steps(v, store, record)
        disp = np.empty(n_steps if store else 0)
        acc = np.empty(n_steps if store else 0)
        pa, pd = newmark_linear(LinearSystem(self.system.M, self.C, self.K, self.system.w_out),
                                self.tab, v, self.setup.dt, n_steps, disp, acc)
        return Run(pa, pd, disp, acc, None, 1, 1.0, None)
