"""Passage of a train over the deck, bare or retrofitted: the one front door of every run.

The deck is a simply supported Bernoulli–Euler beam solved by modal superposition; the axles are
constant moving forces (Eq. 10h). Every run enters here, with or without a retrofit: `passage`,
`envelope` and `peaks`, `envelopes` of several trains, `repeated_passages` of one train over the
same dampers and the `energy_balance` of a recorded passage. The front door checks the arguments,
applies the rules of the check once (``rules=``, `vedlib.rules`) and hands the run to an
assembled model: `vedlib.bare.BareModel` without a retrofit (uncoupled modes, exact recurrence or
Newmark) or, with one, the `vedlib.coupled.RetrofittedModel` of its devices (Eq. 9: fractional
dampers by the predictor–corrector of `vedlib.corrector`, or linear Kelvin dampers).

Every function takes the bridge as ``deck`` (the CLI's ``--bridge``), then the train and the
speed(s) [m/s]; what is computed comes as keywords (``retrofit``, ``temperature`` [°C],
``rules``), how it is computed as the run's options by name (``**options``: modes, time step,
integrator, damper model, history, and the dampers' ``initial_energy`` [J/m³]).

Conventions: the first axle enters the span at t = 0; displacement is positive downward, in the
direction of the loads; speeds in [m/s].
"""
from __future__ import annotations

import sys
import types

import numpy as np

from . import _checks, bare, modal, rules as rules_mod
from .bare import BareModel
from .beams import Beam
from .coupled import CoupledPassage, RepeatedPassages, RetrofittedModel, RunOptions, assemble
from .energy import EnergyBalance, balance
from .modal import (CUTOFF_FREQUENCY, MIN_STEPS_PER_PERIOD, STEPS_PER_PERIOD,
                    TAIL_PERIODS, ModalSetup, Passage, Peaks, check_speeds, check_train,
                    modal_setup)
from .rules import Rules

__all__ = ["Passage", "Peaks", "CoupledPassage", "RepeatedPassages", "EnergyBalance", "passage",
           "envelope", "peaks", "envelopes", "repeated_passages", "energy_balance", "ModalSetup",
           "modal_setup", "CUTOFF_FREQUENCY", "STEPS_PER_PERIOD", "MIN_STEPS_PER_PERIOD",
           "TAIL_PERIODS", "MAX_STEPS", "BARE_OPTIONS"]

#: The options of a run of the bare deck (`BareModel.assemble`); `passage` takes ``method`` too.
BARE_OPTIONS = ("n_modes", "dt", "cutoff_frequency", "tail")


def passage(deck: Beam, train, speed: float, *, retrofit=None, temperature: float = 20.0,
            rules: Rules | str | None = None, record: bool = False, **options) -> Passage:
    """Midspan response of ``deck`` to ``train`` at ``speed`` [m/s] (Eq. 9 with a retrofit).

    Parameters
    ----------
    deck : Beam
        The bridge's deck.
    train : vedlib.trains.Train
        Axle positions [m] and loads [N].
    speed : float
        Train speed [m/s], > 0.
    retrofit : vedlib.retrofit.Retrofit, optional
        Auxiliary beam and dampers; None is the bare deck.
    temperature : float
        Ambient temperature of the dampers [°C] (retrofit only).
    rules : vedlib.rules.Rules or str, optional
        The rules of the check, a `Rules` or a preset's name (``"paper"``, ``"en1990"``): the
        modes counted and the deck's interaction damping, applied here once. Default (None) the
        paper's, which changes none of the options below.
    record : bool
        With a retrofit: also return the modal displacements, velocities and forces and the
        dampers' energies and forces (`CoupledPassage`, fractional dampers only), the input of
        `energy_balance`.
    **options
        The run's options, by name. For every deck: ``n_modes`` (deck modes integrated; default
        the modes under ``cutoff_frequency``, 4 with a retrofit), ``dt`` (time step [s]; default
        1/100 of the period of the highest counted mode, see `modal_setup`),
        ``cutoff_frequency`` (the response counts the modes under it [Hz]; default 30 Hz),
        ``tail`` (free vibration after the last axle leaves [s]; default 3 periods of mode 1).
        Bare deck only: ``method``, ``"exact"`` (default; exact recurrence for a load linear
        within a step) or ``"newmark"`` (average acceleration, second order in dt). With a
        retrofit: every field of `vedlib.coupled.RunOptions` (``n_aux_modes``,
        ``damper_model``, ``kelvin``, ``history``, ``tol``, ...), and ``initial_energy``, the
        energy W_0 [J/m³] already absorbed by each damper (a scalar: the same for all; finite,
        >= 0; default 0, virgin dampers), e.g. the ``final_damper_energy`` of the previous
        train: Eq. (3) softens G with W and has no recovery, so the dampers start the passage
        softened (the beams and the strain history start at rest; fractional dampers only).

    Returns
    -------
    Passage
        A `CoupledPassage` with a retrofit.
    """
    if not isinstance(record, bool):
        raise ValueError(f"record must be True or False, got {record!r}")
    if retrofit is not None:                    # checked once, by the coupled model
        W0 = options.pop("initial_energy", 0.0)
        model = _retrofitted_model(deck, train, retrofit, temperature, rules, options)
        return model.passage(speed, record, W0)
    if record:
        raise ValueError("record=True applies only with a retrofit (the records are the modal "
                         "and damper histories of the coupled system), got record=True")
    v = _checks.positive("speed", speed, "m/s")
    check_train(train)
    method = options.pop("method", "exact")
    return _bare_model(deck, train, rules, options).passage(v, method)


def envelope(deck: Beam, train, speeds, *, retrofit=None, temperature: float = 20.0,
             rules: Rules | str | None = None, workers: int | None = None,
             **options) -> np.ndarray:
    """Peak |midspan acceleration| [m/s²] of ``train`` on ``deck`` at each of ``speeds`` [m/s].

    Same arguments and options as `passage` (with a retrofit every speed starts from the same
    ``initial_energy`` [J/m³]); no ``record`` and no ``method`` (the bare deck's envelope is the
    exact recurrence). Speeds are split over ``workers`` threads (default: the CPUs available;
    the kernels release the GIL). Returns an array of the shape of ``speeds``.
    """
    if retrofit is not None:
        return peaks(deck, train, speeds, retrofit=retrofit, temperature=temperature,
                     rules=rules, workers=workers, **options).acceleration
    return _bare_envelope(deck, train, speeds, rules, workers, options)


def peaks(deck: Beam, train, speeds, *, retrofit=None, temperature: float = 20.0,
          rules: Rules | str | None = None, workers: int | None = None, **options) -> Peaks:
    """`envelope` with the peak |midspan displacement| [m] at each speed: a `Peaks` of two
    arrays of the shape of ``speeds`` (the displacement of the modes counted, as the
    acceleration). Same arguments as `envelope`."""
    s = check_speeds(speeds)
    if retrofit is not None:                    # checked once, by the coupled model
        W0 = options.pop("initial_energy", 0.0)
        model = _retrofitted_model(deck, train, retrofit, temperature, rules, options)
        out = model.peaks(s, workers, W0)
    else:
        check_train(train)
        out = bare.peaks([_bare_model(deck, train, rules, options)], s, workers)[0]
    return out.reshape(np.shape(speeds)) if np.ndim(speeds) else out


def repeated_passages(deck: Beam, train, speed: float, n_passages: int, *, retrofit,
                      temperature: float = 20.0, rules: Rules | str | None = None,
                      **options) -> RepeatedPassages:
    """``n_passages`` passages of ``train`` at ``speed`` [m/s] over ``retrofit``, each over the
    dampers as the previous one left them (fractional dampers).

    Passage k + 1 starts with the energy W [J/m³] that passage k ended with (its
    ``final_damper_energy``): the modulus of Eq. (3) softens with W and never recovers, so the
    dampers grow softer train after train. Each passage starts with the beams at rest and no strain
    history (the fractional memory of a train minutes earlier is dropped). Real elastomers recover
    between trains (they cool and re-stiffen), which Eq. (3) does not model: the softening after
    many passages is an upper bound.

    Parameters
    ----------
    deck, train, speed, retrofit, temperature, rules
        As `passage`; ``retrofit`` is required.
    n_passages : int
        Passages in a row, >= 1.
    **options
        As `passage` with a retrofit, fractional dampers only; ``initial_energy`` is W [J/m³]
        before the first passage (default 0, virgin dampers).

    Returns
    -------
    RepeatedPassages
    """
    _checks.positive("speed", speed, "m/s")
    _checks.count("n_passages", n_passages)
    W0 = options.pop("initial_energy", 0.0)
    model = _retrofitted_model(deck, train, retrofit, temperature, rules, options)
    return model.repeated(speed, n_passages, W0)


def energy_balance(passage: CoupledPassage, deck: Beam, *, retrofit,
                   rules: Rules | str | None = None) -> EnergyBalance:
    """`vedlib.energy.EnergyBalance` [J] of a passage over ``deck`` and ``retrofit`` recorded
    with ``record=True``: work of the loads, kinetic, strain, structural, dampers, residual.

    ``deck``, ``retrofit`` and ``rules`` are those of the passage: the structural term reads the
    deck's damping under the rules (`vedlib.rules.Rules.deck`)."""
    deck = rules_mod.resolve(rules).deck(deck)
    if not isinstance(passage, CoupledPassage) or passage.modal_displacement is None:
        recorded = " without records" * isinstance(passage, CoupledPassage)
        raise ValueError(f"passage must be a CoupledPassage recorded with record=True, got "
                         f"{type(passage).__name__}{recorded}")
    n, nd = passage.modal_displacement.shape[1], passage.damper_energy.shape[1]
    system = assemble(deck, retrofit, passage.n_modes, n - passage.n_modes)
    if system.R.shape[0] != nd:
        raise ValueError(f"retrofit must have the passage's {nd} dampers, got {system.R.shape[0]}")
    volume = np.array([d.shear_area * d.thickness for d in retrofit.dampers])         # [m³]
    return balance(passage.modal_displacement, passage.modal_velocity, passage.modal_force,
                   system.M, system.C, system.K, passage.damper_energy, volume)


def _retrofitted_model(deck, train, retrofit, temperature, rules, options) -> RetrofittedModel:
    """The `RetrofittedModel` of a front-door call (its rules applied once); ``options`` are the
    fields of `RunOptions` by name."""
    if "method" in options:
        raise ValueError(f"method applies only to the bare deck (with a retrofit, damper_model "
                         f"chooses the integrator), got method={options['method']!r}")
    deck, options, _ = rules_mod.apply(deck, rules, options, retrofitted=True)
    return RetrofittedModel.assemble(deck, train, retrofit, temperature,
                                     RunOptions.of(None, **options))


def _bare_model(deck, train, rules, options) -> BareModel:
    """The `BareModel` of a front-door call (its rules applied); the dampers' options are errors
    without dampers."""
    deck, options, _ = rules_mod.apply(deck, rules, options)
    if "initial_energy" in options:
        raise ValueError(f"initial_energy applies only with a retrofit (the bare deck has no "
                         f"dampers), got {options['initial_energy']!r}")
    extra = sorted(set(options) - set(BARE_OPTIONS))
    if extra:
        if set(extra) <= set(RunOptions.names()):
            raise ValueError(f"options {extra} apply only with a retrofit")
        raise TypeError(f"unknown option(s) {extra}: the options of a run are {list(BARE_OPTIONS)}"
                        f" and, with a retrofit, those of vedlib.coupled.RunOptions")
    return BareModel.assemble(deck, train, **options)


def _bare_envelope(deck, train, speeds, rules, workers, options) -> np.ndarray:
    """`envelope` of the bare deck: the peak accelerations only (no displacement summed)."""
    s = check_speeds(speeds)
    check_train(train)
    out = bare.envelopes([_bare_model(deck, train, rules, options)], s, workers)[0]
    return out.reshape(np.shape(speeds)) if np.ndim(speeds) else out


def envelopes(deck: Beam, trains, speeds, *, rules: Rules | str | None = None,
              workers: int | None = None, **options) -> dict:
    """`envelope` of each train of ``trains``: a dict name → peaks [m/s²] per speed.

    Without a retrofit all trains go to the threads in one dispatch (see `envelope` for the
    arguments and options).
    """
    trains = list(trains)
    if not trains:
        raise ValueError("trains must hold at least one train, got none")
    for t in trains:
        check_train(t)
    names = [t.name for t in trains]
    if len(set(names)) < len(names):
        dup = sorted({x for x in names if names.count(x) > 1})
        raise ValueError(f"trains must have distinct names (they key the result), got {dup} twice")
    if options.get("retrofit") is None and set(options) <= {*BARE_OPTIONS, "retrofit",
                                                             "temperature"}:
        s = check_speeds(speeds)
        ruled, run, _ = rules_mod.apply(deck, rules, {k: v for k, v in options.items()
                                                      if k in BARE_OPTIONS})
        first = BareModel.assemble(ruled, trains[0], **run)
        models = [first] + [first.with_train(t) for t in trains[1:]]   # one deck assembly
        out = bare.envelopes(models, s, workers)
        shape = np.shape(speeds) if np.ndim(speeds) else (s.size,)
        return {t.name: p.reshape(shape) for t, p in zip(trains, out)}
    return {t.name: envelope(deck, t, speeds, rules=rules, workers=workers, **options)
            for t in trains}


class _Module(types.ModuleType):
    """`MAX_STEPS` read and set here is `vedlib.modal.MAX_STEPS`, the one limit of both solvers."""

    @property
    def MAX_STEPS(self) -> int:
        return modal.MAX_STEPS

    @MAX_STEPS.setter
    def MAX_STEPS(self, value: int) -> None:
        modal.MAX_STEPS = value


sys.modules[__name__].__class__ = _Module
