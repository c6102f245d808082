"""The retrofitted bridge: deck + auxiliary beam + discrete devices in modal space (Eqs 9–10).

The models behind the front door `vedlib.dynamics` (``dynamics.passage(deck, train, v,
retrofit=rf)`` and its envelopes, repeated passages and energy balance), one room each:

- `options`: the numerical options of a run (`RunOptions`) and the damper models they name;
- `assembly`: the coupled system of the two beams, M, C, K and R (`System`, `assemble`,
  Eqs 10b–f);
- `records`: what a run returns (`CoupledPassage`, `RepeatedPassages`, `Run`);
- `model`: `RetrofittedModel`, assembled once per deck, train, retrofit and temperature,
  then passages at any speed; the base of one class per kind of device:
- `fractional`: Tsai–Lee fractional dampers (`FractionalModel`, Eqs 3–8, the
  predictor–corrector of `vedlib.corrector`);
- `kelvin`: linear Kelvin dampers (`KelvinModel`, Eq. 11, Newmark; `kelvin_matrices`).

A new kind of device is one class in a module of its own, ``class XModel(RetrofittedModel,
kind="x")``, imported below.
"""
from ..constants import N_AUX_MODES, N_DECK_MODES  # the paper's 4 + 2 modes (Section 6.3)
from .assembly import System, assemble
from .options import DAMPER_MODELS, RunOptions
from .records import CoupledPassage, RepeatedPassages, Run
from .model import RetrofittedModel
from .fractional import FractionalModel
from .kelvin import KelvinModel, kelvin_matrices

__all__ = ["System", "assemble", "RunOptions", "DAMPER_MODELS", "RetrofittedModel",
           "FractionalModel", "KelvinModel", "kelvin_matrices", "Run", "CoupledPassage",
           "RepeatedPassages", "N_DECK_MODES", "N_AUX_MODES"]
