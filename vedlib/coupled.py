"""The retrofitted bridge: deck + auxiliary beam + discrete VEDs in modal space (Eqs 9–10).

Unknowns ξ = (ξ_1^B … ξ_{N_B}^B, ξ_1^b … ξ_{N_b}^b) (Eq. 10a); block-diagonal M, C, K of the two
beams (Eqs 10b–e); damper elongations D = R ξ (Eq. 10f); damper forces F_D = K_D D + F_V of the
fractional model (Eqs 6–7, 10g) or, in the linear variant, Kelvin constants K_D, C_D (Eq. 11 per
damper). Loads act on the deck modes only (Eq. 10h).

Note on Eq. (10e): the paper prints K_ii = ω_i² m L, but with the modal mass m L/2 of Eq. (10c) the
modal frequencies are right only with K_ii = ω_i² m L/2, which is what is assembled here.

The step of the integrator is `vedlib.corrector`.
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import NamedTuple

import numpy as np

from . import _checks
from ._parallel import own_lines, parallel_map
from .beams import Beam
from .corrector import Dampers, ModalMatrices, Records, predictor_corrector
from .energy import EnergyBalance, balance
from .integrate import newmark_linear
from .modal import (CUTOFF_FREQUENCY, ModalSetup, Passage, check_speeds, check_steps,
                    check_train, modal_setup)
from .moving_loads import LoadTable, load_table
from .retrofit import Retrofit
from .trains import Train
from .twodof import damper_constants
from .ved import HistoryState, check_range, initial_energies, modulus
from .constants import N_AUX_MODES, N_DECK_MODES  # the paper's 4 + 2 modes (Section 6.3)

__all__ = ["System", "assemble", "RunOptions", "passage", "envelope", "CoupledPassage",
           "repeated_passages", "RepeatedPassages", "kelvin_matrices", "energy_balance",
           "N_DECK_MODES", "N_AUX_MODES"]


@dataclass(frozen=True)
class RunOptions:
    """The numerical options of a retrofitted run; the defaults are the paper's model.

    Attributes
    ----------
    n_modes, n_aux_modes : int
        Deck modes N_B (default `N_DECK_MODES` = 4) and auxiliary-beam modes N_b (default
        `N_AUX_MODES` = 2), as in the paper.
    dt : float, optional
        Time step [s]; default 1/100 of the period of the highest counted deck mode.
    cutoff_frequency : float or None
        The deck response counts the deck modes under this frequency [Hz] (default 30).
    tail : float, optional
        Free vibration after the last axle leaves [s]; default 3 periods of the deck's mode 1.
    damper_model : {"fractional", "kelvin"}
        Tsai–Lee fractional dampers (predictor–corrector) or linear Kelvin dampers.
    kelvin : (float, float)
        (G_E [Pa], η [-]) of the Kelvin dampers; needed with ``damper_model="kelvin"``.
    history : {"fast", "full", "window"}
        Evaluation of the fractional history (`vedlib.ved.HistoryState`).
    memory : float
        Window [s] for ``history="window"``.
    tol, max_iter
        Corrector: relative change of G [-] that ends the iterations of a step, and their most.

    Every function that takes these options (`passage`, `envelope`, `repeated_passages`) also
    takes them one by one as keywords: ``passage(..., dt=1e-4)`` is
    ``passage(..., options=RunOptions(dt=1e-4))``.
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
        if self.damper_model not in ("fractional", "kelvin"):
            raise ValueError(f"damper_model must be 'fractional' or 'kelvin', got "
                             f"{self.damper_model!r}")
        if self.damper_model == "kelvin" and (self.kelvin is None or len(self.kelvin) != 2):
            raise ValueError(f"damper_model='kelvin' needs kelvin=(G_E [Pa], eta [-]), got "
                             f"{self.kelvin!r}")
        if self.history not in ("fast", "full", "window"):
            raise ValueError(f"history must be 'fast', 'full' or 'window', got {self.history!r}")
        object.__setattr__(self, "tol", _checks.positive("tol", self.tol))
        object.__setattr__(self, "max_iter", _checks.count("max_iter", self.max_iter))

    @classmethod
    def of(cls, options=None, **changes) -> "RunOptions":
        """``options`` (default: the defaults) with the ``changes`` given as keywords."""
        if options is None:
            options = cls()
        elif not isinstance(options, cls):
            raise ValueError(f"options must be a vedlib.coupled.RunOptions, got "
                             f"{type(options).__name__}")
        unknown = sorted(set(changes) - {f.name for f in fields(cls)})
        if unknown:
            raise TypeError(f"unknown option(s) {unknown}: the options of a retrofitted run are "
                            f"{[f.name for f in fields(cls)]}")
        return replace(options, **changes) if changes else options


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


def kelvin_matrices(system, retrofit, deck, kelvin):
    """C + Rᵀ C_D R and K + Rᵀ K_D R for Kelvin dampers (G_E [Pa], η [-]), Eq. (11) per damper
    (`vedlib.twodof.damper_constants`)."""
    G_E = _checks.positive("kelvin G_E", kelvin[0], "Pa")
    eta = _checks.positive("kelvin eta", kelvin[1])
    S = np.array([d.shear_area for d in retrofit.dampers])
    h = np.array([d.thickness for d in retrofit.dampers])
    CD, KD = damper_constants(G_E, eta, S, h, deck.omega(1))
    R = system.R
    return system.C + R.T @ (CD[:, None] * R), system.K + R.T @ (KD[:, None] * R)


def _prepare(deck, train, retrofit, temperature, opts, initial_energy, what):
    """Checked inputs of a run with the `RunOptions` ``opts``: (T, W0, setup, system, load
    table, extrapolated).

    ``extrapolated``: the fractional dampers are used outside their material's temperature range
    (an `ExtrapolationWarning` naming ``what`` is issued); the Kelvin variant does not use the
    temperature."""
    if not isinstance(retrofit, Retrofit):
        raise ValueError(f"retrofit must be a vedlib.retrofit.Retrofit, got {type(retrofit).__name__}")
    check_train(train)
    T = _checks.finite("temperature", temperature, "degC")
    W0 = initial_energies(initial_energy, len(retrofit.dampers))
    if opts.damper_model == "kelvin" and np.any(W0 != 0.0):
        raise ValueError(f"initial_energy applies to damper_model='fractional' only (Kelvin "
                         f"dampers have no energy state), got {initial_energy!r}")
    n_deck = N_DECK_MODES if opts.n_modes is None else opts.n_modes
    setup = modal_setup(deck, n_deck, opts.dt, opts.cutoff_frequency, opts.tail)
    system = assemble(deck, retrofit, setup.n_modes, opts.n_aux_modes, opts.cutoff_frequency)
    tab = load_table(train, deck.length, system.n_deck)
    extrapolated = opts.damper_model == "fractional" and check_range(retrofit.material, T, what)
    return T, W0, setup, system, tab, bool(extrapolated)


class _Run(NamedTuple):
    """The checked inputs shared by the passages of one call (`_prepare`)."""

    deck: Beam
    train: Train
    retrofit: Retrofit
    temperature: float      # [°C]
    setup: ModalSetup
    system: System
    tab: LoadTable
    options: RunOptions
    kernel_args: tuple      # (ModalMatrices, Dampers) of the fractional kernel, or (C, K)


def _kernel_args(deck, system, retrofit, opts):
    """What the kernel of ``opts.damper_model`` reads beyond the load table, built once a call:
    (`ModalMatrices`, `Dampers`) for fractional dampers, the Kelvin (C, K) of `kelvin_matrices`
    for linear ones."""
    if opts.damper_model == "kelvin":
        return kelvin_matrices(system, retrofit, deck, opts.kelvin)
    for name in ("M", "C", "K"):                      # the kernel reads their diagonals only
        A = getattr(system, name)
        if np.any(A != np.diag(np.diag(A))):
            raise ValueError(f"system.{name} must be diagonal (modal matrices, Eqs 10c-e) for "
                             f"the fractional dampers, got off-diagonal entries")
    return (ModalMatrices(system.M, system.C, system.K, system.R, system.w_out),
            Dampers(np.array([d.shear_area for d in retrofit.dampers]),
                    np.array([d.thickness for d in retrofit.dampers])))


def _run_one(run: _Run, v, W0, store, record):
    """One passage at ``v`` [m/s] from the damper energies ``W0`` [J/m³]; returns (peak acc, peak
    disp, disp, acc, records or None, iterations, W_end)."""
    deck, train, retrofit, T, setup, system, tab, opts, kernel_args = run
    n = system.M.shape[0]
    nd = system.R.shape[0]
    stored = (24 if store else 0) + (8 * (3 * n + 2 * nd) if record else 0)   # [bytes per step]
    n_steps = check_steps(train, deck.length, v, setup.dt, setup.tail, stored)
    disp = np.empty(n_steps if store else 0)
    acc = np.empty(n_steps if store else 0)
    if opts.damper_model == "kelvin":
        if record:
            raise ValueError("record=True is available with damper_model='fractional' only")
        C, K = kernel_args
        pa, pd = newmark_linear(system.M, C, K, system.w_out, tab, v, setup.dt, n_steps, disp, acc)
        return pa, pd, disp, acc, None, (1, 1.0), None
    st = HistoryState.new(retrofit.material, setup.dt, nd, n_steps, opts.history, opts.memory,
                          initial_energy=W0)
    matrices, dampers = kernel_args
    m = n_steps if record else 0
    recs = (np.zeros((m, n)), np.zeros((m, n)), np.zeros((m, n)), np.zeros((m, nd)), np.zeros((m, nd)))
    status = own_lines(np.zeros(5))                     # written at every step
    pa, pd = predictor_corrector(matrices, dampers, tab, v, setup.dt, n_steps, st, T, opts.tol,
                                 opts.max_iter, Records(disp, acc, *recs), status)
    if status[0] != 0:
        step = int(status[1])
        why = ("the corrector did not converge" if status[0] == 1 else
               "the implicit energy update of a damper failed")
        raise RuntimeError(
            f"{why} at step {step} (t = {step * setup.dt:.4f} s, speed {v:.3f} m/s, "
            f"T = {T} degC) after {int(status[2])} iterations, max |dG|/G = {status[3]:.3e} "
            f"> tol = {opts.tol:.1e}: reduce dt or raise max_iter")
    iterations = (int(status[2]), status[4] / max(n_steps - 1, 1))     # most, mean per step
    return pa, pd, disp, acc, recs if record else None, iterations, st.energy.copy()


def passage(deck: Beam, train, speed: float, retrofit, temperature: float = 20.0, *,
            record: bool = False, initial_energy=0.0, options: RunOptions | None = None,
            **changes) -> CoupledPassage:
    """Midspan response of the retrofitted deck to one passage (Eq. 9).

    Parameters
    ----------
    deck : Beam
    train : vedlib.trains.Train
    speed : float
        [m/s], > 0.
    retrofit : vedlib.retrofit.Retrofit
    temperature : float
        Ambient temperature of the dampers [°C].
    record : bool
        Also return modal displacements, velocities, forces and damper energies and forces.
    initial_energy : float or array_like, shape (n_dampers,)
        Energy W_0 [J/m³] already absorbed by each damper (a scalar: the same for all), finite
        and >= 0, e.g. the ``final_damper_energy`` of the previous train: Eq. (3) softens G with
        W and has no recovery, so the dampers start this passage softened. The deck, the
        auxiliary beam and the strain history start at rest. Default 0 (virgin dampers).
        Fractional dampers only.
    options : RunOptions, optional
        Modes, time step, damper model, history and corrector (default: the paper's model);
        each may also be given as a keyword (``n_modes=``, ``dt=``, ``damper_model=``,
        ``kelvin=``, ``history=``, ``tol=``, ...), which replaces it in ``options``.
    """
    v = _checks.positive("speed", speed, "m/s")
    opts = RunOptions.of(options, **changes)
    T, W0, setup, system, tab, extrapolated = _prepare(deck, train, retrofit, temperature, opts,
                                                       initial_energy, "a passage")
    run = _Run(deck, train, retrofit, T, setup, system, tab, opts,
               _kernel_args(deck, system, retrofit, opts))
    pa, pd, disp, acc, recs, iters, W_end = _run_one(run, v, W0, True, record)
    extra = {}
    if recs is not None:
        extra = dict(modal_displacement=recs[0], modal_velocity=recs[1], modal_force=recs[2],
                     damper_energy=recs[3], damper_force=recs[4])
    return CoupledPassage(np.arange(disp.size) * setup.dt, disp, acc, v, setup.dt, setup.n_modes,
                          system.counted_modes, extrapolated, corrector_iterations=iters[0],
                          mean_corrector_iterations=iters[1],
                          final_damper_energy=W_end, **extra)


def envelope(deck: Beam, train, speeds, retrofit, temperature: float = 20.0, *,
             workers: int | None = None, initial_energy=0.0, options: RunOptions | None = None,
             **changes) -> np.ndarray:
    """Peak |midspan acceleration| [m/s²] of the retrofitted deck at each speed [m/s].

    Options as `passage` (``options`` and keywords); every speed starts from the same
    ``initial_energy`` W_0 [J/m³]. Speeds
    run on ``workers`` threads (default: the CPUs available); the kernels release the GIL, so
    threads run in parallel.
    """
    s = check_speeds(speeds)
    opts = RunOptions.of(options, **changes)
    T, W0, setup, system, tab, _ = _prepare(deck, train, retrofit, temperature, opts,
                                            initial_energy, "an envelope")
    check_steps(train, deck.length, s, setup.dt, setup.tail)   # the slowest speed, before all
    run = _Run(deck, train, retrofit, T, setup, system, tab, opts,
               _kernel_args(deck, system, retrofit, opts))

    def one(v):
        return _run_one(run, float(v), W0, False, False)[0]

    out = np.array(parallel_map(one, s, workers))
    return out.reshape(np.shape(speeds)) if np.ndim(speeds) else out


@dataclass(frozen=True)
class RepeatedPassages:
    """Passages of one train in a row over the same dampers (`repeated_passages`).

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


def repeated_passages(deck: Beam, train, speed: float, retrofit, n_passages: int,
                      temperature: float = 20.0, initial_energy=0.0, *,
                      options: RunOptions | None = None, **changes) -> RepeatedPassages:
    """``n_passages`` passages of ``train`` at ``speed`` [m/s], each over the dampers as the
    previous one left them.

    Passage k + 1 starts with the energy W [J/m³] that passage k ended with (its
    ``final_damper_energy``): the modulus of Eq. (3) softens with W and never recovers, so the
    dampers grow softer train after train. Each passage starts with the beams at rest and no strain
    history (the fractional memory of a train minutes earlier is dropped). Real elastomers recover
    between trains (they cool and re-stiffen), which Eq. (3) does not model: the softening after
    many passages is an upper bound.

    Parameters
    ----------
    deck, train, speed, retrofit, temperature
        As `passage` (fractional dampers).
    n_passages : int
        Passages in a row, >= 1.
    initial_energy : float or array_like, shape (n_dampers,)
        W [J/m³] before the first passage (default 0, virgin dampers), finite and >= 0.
    options, changes
        As `passage`, fractional dampers only.

    Returns
    -------
    RepeatedPassages
    """
    v = _checks.positive("speed", speed, "m/s")
    n = _checks.count("n_passages", n_passages)
    opts = RunOptions.of(options, **changes)
    if opts.damper_model != "fractional":
        raise ValueError(f"repeated passages need damper_model='fractional' (Kelvin dampers keep "
                         f"no energy from one passage to the next), got {opts.damper_model!r}")
    T, W, setup, system, tab, extrapolated = _prepare(deck, train, retrofit, temperature, opts,
                                                      initial_energy, "repeated passages")
    check_steps(train, deck.length, v, setup.dt, setup.tail)
    pa, pd = np.empty(n), np.empty(n)
    W_start = np.empty((n, W.size))
    run = _Run(deck, train, retrofit, T, setup, system, tab, opts,
               _kernel_args(deck, system, retrofit, opts))
    for k in range(n):
        W_start[k] = W
        pa[k], pd[k], *_, W = _run_one(run, v, W, False, False)
    G_start = np.asarray(modulus(retrofit.material, T, W_start), dtype=float).reshape(W_start.shape)
    return RepeatedPassages(pa, pd, W_start, G_start, W, v, T, extrapolated)


def energy_balance(passage: CoupledPassage, deck: Beam, retrofit) -> EnergyBalance:
    """`vedlib.energy.EnergyBalance` [J] of a passage over ``deck`` and ``retrofit`` recorded
    with ``record=True``: work of the loads, kinetic, strain, structural, dampers, residual."""
    if not isinstance(passage, CoupledPassage) or passage.modal_displacement is None:
        raise ValueError(f"passage must be a CoupledPassage recorded with record=True, got "
                         f"{type(passage).__name__}{' without records' * isinstance(passage, CoupledPassage)}")
    n, nd = passage.modal_displacement.shape[1], passage.damper_energy.shape[1]
    system = assemble(deck, retrofit, passage.n_modes, n - passage.n_modes)
    if system.R.shape[0] != nd:
        raise ValueError(f"retrofit must have the passage's {nd} dampers, got {system.R.shape[0]}")
    volume = np.array([d.shear_area * d.thickness for d in retrofit.dampers])         # [m³]
    return balance(passage.modal_displacement, passage.modal_velocity, passage.modal_force,
                   system.M, system.C, system.K, passage.damper_energy, volume)
