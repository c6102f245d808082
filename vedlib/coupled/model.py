"""The retrofitted deck under one train, assembled once: `RetrofittedModel`, the base of one model
class per kind of device.

A model holds what every kind shares (the deck, the train, the retrofit, the temperature, the
`RunOptions`, the modal setup, the `System` of Eqs 10b–f and the load table of Eq. 10h) and runs
passages and envelopes at any speed. A kind of device is one subclass, declared with its name,
``class FractionalModel(RetrofittedModel, kind="fractional")``, that says what it adds to the
system (`device_arrays`), which options it needs (`check_options`) and how a passage is stepped
(`run`); the name is then a ``damper_model`` of `RunOptions` and `assemble` builds that class.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .. import _checks
from .._parallel import parallel_map
from ..beams import Beam
from ..constants import N_DECK_MODES
from ..modal import ModalSetup, Peaks, check_speeds, check_steps, check_train, modal_setup
from ..moving_loads import LoadTable, load_table
from ..retrofit import Retrofit
from ..trains import Train
from ..ved import initial_energies
from .assembly import System, assemble
from .options import DAMPER_MODELS, RunOptions
from .records import CoupledPassage, RepeatedPassages, Run

__all__ = ["RetrofittedModel"]


@dataclass(frozen=True)
class RetrofittedModel:
    """The retrofitted deck under one train at one temperature, assembled once (`assemble`):
    modal matrices, load table and the arrays of the devices, then passages at any speed.

    One subclass per kind of device (`DAMPER_MODELS`): `vedlib.coupled.FractionalModel`
    (Tsai–Lee dampers, the predictor–corrector of `vedlib.corrector`) and
    `vedlib.coupled.KelvinModel` (linear Kelvin dampers, Newmark).

    Attributes
    ----------
    deck : Beam
    train : vedlib.trains.Train
    retrofit : vedlib.retrofit.Retrofit
    temperature : float
        Ambient temperature of the dampers [°C].
    options : RunOptions
    setup : vedlib.modal.ModalSetup
    system : System
    tab : vedlib.moving_loads.LoadTable
    """

    #: The ``damper_model`` name of the class (set by its declaration).
    kind: ClassVar[str] = ""

    deck: Beam
    train: Train
    retrofit: Retrofit
    temperature: float
    options: RunOptions
    setup: ModalSetup
    system: System
    tab: LoadTable

    def __init_subclass__(cls, kind: str | None = None, **kwargs):
        super().__init_subclass__(**kwargs)
        if kind is not None:
            if kind in DAMPER_MODELS:
                raise ValueError(f"kind must be a new damper model name, got {kind!r} (already "
                                 f"{DAMPER_MODELS[kind].__name__})")
            cls.kind = kind
            DAMPER_MODELS[kind] = cls

    @staticmethod
    def assemble(deck: Beam, train, retrofit, temperature: float = 20.0,
                 options: RunOptions | None = None) -> "RetrofittedModel":
        """The model of the class ``options.damper_model`` names (`DAMPER_MODELS`) of ``train``
        on ``deck`` with ``retrofit`` at ``temperature`` [°C]."""
        if not isinstance(retrofit, Retrofit):
            raise ValueError(f"retrofit must be a vedlib.retrofit.Retrofit, got "
                             f"{type(retrofit).__name__}")
        check_train(train)
        T = _checks.finite("temperature", temperature, "degC")
        opts = RunOptions.of(options)
        n_deck = N_DECK_MODES if opts.n_modes is None else opts.n_modes
        setup = modal_setup(deck, n_deck, opts.dt, opts.cutoff_frequency, opts.tail)
        system = assemble(deck, retrofit, setup.n_modes, opts.n_aux_modes, opts.cutoff_frequency)
        tab = load_table(train, deck.length, system.n_deck)
        model = DAMPER_MODELS[opts.damper_model]
        return model(deck=deck, train=train, retrofit=retrofit, temperature=T, options=opts,
                     setup=setup, system=system, tab=tab,
                     **model.device_arrays(system, retrofit, deck, opts))

    @classmethod
    def check_options(cls, options: RunOptions) -> None:
        """Refuse ``options`` this kind cannot run (called by `RunOptions` when it is built)."""

    @classmethod
    def device_arrays(cls, system: System, retrofit, deck: Beam, options: RunOptions) -> dict:
        """The fields this kind adds to the model, by name, built from the assembled ``system``."""
        return {}

    def energies(self, initial_energy) -> np.ndarray:
        """The checked initial energies W_0 [J/m³], one per damper."""
        return initial_energies(initial_energy, len(self.retrofit.dampers))

    def extrapolated(self, what: str) -> bool:
        """Whether the dampers are used outside their material's temperature range (an
        `ExtrapolationWarning` naming ``what`` is then issued)."""
        return False

    def run(self, v: float, W0, store: bool, record: bool) -> Run:
        """One passage at ``v`` [m/s] from the damper energies ``W0`` [J/m³]; the midspan
        histories when ``store``, the modal records when ``record``."""
        raise NotImplementedError

    def steps(self, v, store: bool, record: bool) -> int:
        """The time steps of a passage at ``v`` [m/s], checked against the limit with the bytes a
        step stores (the midspan histories when ``store``, the modal records when ``record``)."""
        n, nd = self.system.M.shape[0], self.system.R.shape[0]
        stored = (24 if store else 0) + (8 * (3 * n + 2 * nd) if record else 0)  # [bytes/step]
        return check_steps(self.train, self.deck.length, v, self.setup.dt, self.setup.tail,
                           stored)

    def passage(self, speed: float, record: bool = False,
                initial_energy=0.0) -> CoupledPassage:
        """Midspan response at ``speed`` [m/s] (Eq. 9): see `vedlib.dynamics.passage`."""
        v = _checks.positive("speed", speed, "m/s")
        W0 = self.energies(initial_energy)
        extrapolated = self.extrapolated("a passage")
        r = self.run(v, W0, True, record)
        extra = {}
        if r.records is not None:
            extra = dict(modal_displacement=r.records.u, modal_velocity=r.records.vel,
                         modal_force=r.records.Q, damper_energy=r.records.W,
                         damper_force=r.records.F)
        return CoupledPassage(np.arange(r.displacement.size) * self.setup.dt, r.displacement,
                              r.acceleration, v, self.setup.dt, self.setup.n_modes,
                              self.system.counted_modes, extrapolated,
                              corrector_iterations=r.most_iterations,
                              mean_corrector_iterations=r.mean_iterations,
                              final_damper_energy=r.final_energy, **extra)

    def envelope(self, speeds, workers: int | None = None, initial_energy=0.0) -> np.ndarray:
        """Peak |midspan acceleration| [m/s²] at each of ``speeds`` [m/s] (flat array), every
        speed from the same ``initial_energy`` [J/m³], on ``workers`` threads."""
        return self.peaks(speeds, workers, initial_energy).acceleration

    def peaks(self, speeds, workers: int | None = None, initial_energy=0.0) -> Peaks:
        """`envelope` with the peak |midspan displacement| [m] at each speed."""
        s = check_speeds(speeds)
        W0 = self.energies(initial_energy)
        self.extrapolated("an envelope")
        check_steps(self.train, self.deck.length, s, self.setup.dt, self.setup.tail)

        def one(v):
            r = self.run(float(v), W0, False, False)
            return r.peak_acceleration, r.peak_displacement

        pa, pd = np.array(parallel_map(one, s, workers)).reshape(s.size, 2).T
        return Peaks(np.ascontiguousarray(pa), np.ascontiguousarray(pd))

    def repeated(self, speed: float, n_passages: int,
                 initial_energy=0.0) -> RepeatedPassages:
        """``n_passages`` passages at ``speed`` [m/s] in a row: see
        `vedlib.dynamics.repeated_passages`; only a kind whose dampers keep an energy state."""
        raise ValueError(f"repeated passages need damper_model='fractional' ({self.kind} "
                         f"dampers keep no energy from one passage to the next), got "
                         f"{self.kind!r}")
