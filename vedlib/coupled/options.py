"""The numerical options of a retrofitted run (`RunOptions`), and the damper models they name.

`DAMPER_MODELS` maps each ``damper_model`` name to its model class: a class of
`vedlib.coupled.model` registers itself there by the ``kind`` it declares, so that a new kind of
device is one class (`vedlib.coupled.fractional`, `vedlib.coupled.kelvin`).
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace
from functools import cached_property

from .. import _checks
from ..constants import N_AUX_MODES
from ..modal import CUTOFF_FREQUENCY
from ..ved import HistoryMethod

__all__ = ["RunOptions", "DAMPER_MODELS"]

#: The model class of each ``damper_model`` name, in the order the classes were defined (filled
#: by `vedlib.coupled.model.RetrofittedModel.__init_subclass__`).
DAMPER_MODELS: dict = {}


@dataclass(frozen=True)
class RunOptions:
    """The numerical options of a retrofitted run; the defaults are the paper's model.

    Attributes
    ----------
    n_modes, n_aux_modes : int
        Deck modes N_B (default `vedlib.constants.N_DECK_MODES` = 4) and auxiliary-beam modes
        N_b (default `vedlib.constants.N_AUX_MODES` = 2), as in the paper.
    dt : float, optional
        Time step [s]; default 1/100 of the period of the highest counted deck mode.
    cutoff_frequency : float or None
        The deck response counts the deck modes under this frequency [Hz] (default 30).
    tail : float, optional
        Free vibration after the last axle leaves [s]; default 3 periods of the deck's mode 1.
    damper_model : str
        The model class of the dampers, a name of `DAMPER_MODELS`: ``"fractional"`` (Tsai–Lee
        dampers, predictor–corrector) or ``"kelvin"`` (linear Kelvin dampers).
    kelvin : (float, float)
        (G_E [Pa], η [-]) of the Kelvin dampers; needed with ``damper_model="kelvin"``.
    history : {"fast", "full", "window"}
        Evaluation of the fractional history (`vedlib.ved.HistoryState`).
    memory : float
        Window [s] for ``history="window"``.
    tol, max_iter
        Corrector: relative change of G [-] that ends the iterations of a step, and their most.

    `vedlib.coupled.RetrofittedModel.assemble` takes the record; the front door
    (`vedlib.dynamics.passage`, `envelope`, `peaks`, `repeated_passages`) takes its fields one by
    one as keywords: ``dynamics.passage(..., retrofit=rf, dt=1e-4)`` runs the model
    ``RetrofittedModel.assemble(..., options=RunOptions(dt=1e-4))``.
    """

    n_modes: int | None = None
    n_aux_modes: int = N_AUX_MODES
    dt: float | None = None
    cutoff_frequency: float | None = CUTOFF_FREQUENCY
    tail: float | None = None
    damper_model: str = "fractional"
    kelvin: tuple | None = None
    history: str = "fast"
    memory: float = 1.0
    tol: float = 1e-10
    max_iter: int = 50

    def __post_init__(self):
        model = DAMPER_MODELS.get(self.damper_model)
        if model is None:
            names = [repr(k) for k in DAMPER_MODELS]
            listed = " or ".join([", ".join(names[:-1]), names[-1]] if len(names) > 1 else names)
            raise ValueError(f"damper_model must be {listed}, got {self.damper_model!r}")
        model.check_options(self)                        # what its model needs, e.g. kelvin
        self.history_method                              # checks history and memory
        object.__setattr__(self, "tol", _checks.positive("tol", self.tol))
        object.__setattr__(self, "max_iter", _checks.count("max_iter", self.max_iter))

    @cached_property
    def history_method(self) -> HistoryMethod:
        """The `vedlib.ved.HistoryMethod` of ``history`` and ``memory`` (built once)."""
        return HistoryMethod(self.history, self.memory)

    @classmethod
    def names(cls) -> list:
        """The names of the options, in the order of the record."""
        return [f.name for f in fields(cls)]

    @classmethod
    def of(cls, options=None, /, **changes) -> "RunOptions":
        """``options`` (default: the defaults) with the ``changes`` given as keywords."""
        if options is None:
            options = cls()
        elif not isinstance(options, cls):
            raise ValueError(f"options must be a vedlib.coupled.RunOptions, got "
                             f"{type(options).__name__}")
        unknown = sorted(set(changes) - set(cls.names()))
        if unknown:
            raise TypeError(f"unknown option(s) {unknown}: the options of a retrofitted run are "
                            f"{cls.names()}")
        return replace(options, **changes) if changes else options
