"""The retrofitted deck with Tsai–Lee fractional dampers (Eqs 3–8, 10g): `FractionalModel`.

Damper forces F_D = K_D D + F_V of the fractional model (Eqs 6–7), G softened by the absorbed
energy W (Eq. 3); each step is the predictor–corrector of `vedlib.corrector`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..corrector import CorrectorStatus, Dampers, ModalMatrices, Records, Settings, \
    predictor_corrector
from ..modal import check_steps
from ..ved import HistoryState, check_range, modulus
from .assembly import System
from .model import RetrofittedModel
from .records import RepeatedPassages, Run

__all__ = ["FractionalModel"]


@dataclass(frozen=True)
class FractionalModel(RetrofittedModel, kind="fractional"):
    """`RetrofittedModel` with Tsai–Lee fractional dampers (Eqs 3–8), stepped by
    `vedlib.corrector.predictor_corrector`.

    Extra attributes: ``matrices`` (`vedlib.corrector.ModalMatrices`) and ``dampers``
    (`vedlib.corrector.Dampers`), the arrays the kernel reads beyond the load table.
    """

    matrices: ModalMatrices
    dampers: Dampers

    @classmethod
    def device_arrays(cls, system: System, retrofit, deck, options) -> dict:
        """``matrices`` and ``dampers`` of ``system`` and ``retrofit``."""
        matrices, dampers = cls.kernel_arrays(system, retrofit)
        return dict(matrices=matrices, dampers=dampers)

    @staticmethod
    def kernel_arrays(system: System, retrofit) -> tuple:
        """(`ModalMatrices`, `Dampers`) of ``system`` and ``retrofit``; M, C, K must be diagonal."""
        for name in ("M", "C", "K"):                      # the kernel reads their diagonals only
            A = getattr(system, name)
            if np.any(A != np.diag(np.diag(A))):
                raise ValueError(f"system.{name} must be diagonal (modal matrices, Eqs 10c-e) "
                                 f"for the fractional dampers, got off-diagonal entries")
        return (ModalMatrices(system.M, system.C, system.K, system.R, system.w_out),
                Dampers(np.array([d.shear_area for d in retrofit.dampers]),
                        np.array([d.thickness for d in retrofit.dampers])))

    def extrapolated(self, what: str) -> bool:
        return bool(check_range(self.retrofit.material, self.temperature, what))

    def run(self, v: float, W0, store: bool, record: bool) -> Run:
        n_steps = self.steps(v, store, record)
        n, nd = self.system.M.shape[0], self.system.R.shape[0]
        opts = self.options
        st = HistoryState.new(self.retrofit.material, self.setup.dt, nd, n_steps,
                              opts.history_method, initial_energy=W0)
        h = n_steps if store else 0
        m = n_steps if record else 0
        records = Records(np.empty(h), np.empty(h), np.zeros((m, n)), np.zeros((m, n)),
                          np.zeros((m, n)), np.zeros((m, nd)), np.zeros((m, nd)))
        status = CorrectorStatus.new_status()
        settings = Settings(v, self.setup.dt, n_steps, self.temperature, opts.tol, opts.max_iter)
        pa, pd = predictor_corrector(self.matrices, self.dampers, self.tab, st, settings, records,
                                     status)
        report = CorrectorStatus.read(status)
        report.raise_if_failed(self.setup.dt, v, self.temperature, opts.tol)
        return Run(pa, pd, records.disp, records.acc, records if record else None,
                   report.iterations, report.mean_iterations(n_steps), st.energy.copy())

    def repeated(self, speed: float, n_passages: int,
                 initial_energy=0.0) -> RepeatedPassages:
        """``n_passages`` passages at ``speed`` [m/s] in a row, each from the energies W [J/m³]
        the previous one ended with: see `vedlib.dynamics.repeated_passages`."""
        v = _checks.positive("speed", speed, "m/s")
        n = _checks.count("n_passages", n_passages)
        W = self.energies(initial_energy)
        extrapolated = self.extrapolated("repeated passages")
        check_steps(self.train, self.deck.length, v, self.setup.dt, self.setup.tail)
        pa, pd = np.empty(n), np.empty(n)
        W_start = np.empty((n, W.size))
        for k in range(n):
            W_start[k] = W
            r = self.run(v, W, False, False)
            pa[k], pd[k], W = r.peak_acceleration, r.peak_displacement, r.final_energy
        G_start = np.asarray(modulus(self.retrofit.material, self.temperature, W_start),
                             dtype=float).reshape(W_start.shape)
        return RepeatedPassages(pa, pd, W_start, G_start, W, v, self.temperature, extrapolated)
