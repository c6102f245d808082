"""The Kelvin (spring + dashpot) equivalent of the fractional damper and its hysteresis loop
(Fig. 9), and the fitting procedure that reproduces a published pair (G_E, eta)."""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import _checks
from .material import Material, check_range
from .history import _stress, stress


# --------------------------------------------------------------------------------------------
# Kelvin equivalent and hysteresis (Fig. 9)
# --------------------------------------------------------------------------------------------
def kelvin_damper(storage_modulus, loss_factor, shear_area, thickness, omega):
    """Kelvin constants (C_D [N s/m], K_D [N/m]) of a damper of the material (G_E [Pa], η [-]),
    Eq. (11): C_D = G_E η S / (ω h_VED) and K_D = C_D ω / η = G_E S / h_VED, for shear areas
    S [m²] (the paper's A_VED), layer thicknesses h_VED [m] (scalars or arrays) at the circular frequency ω [rad/s] (the deck's ω_B).

    The one source of Eq. (11): `vedlib.twodof.kelvin_constants` projects it on the deck's first
    mode, `vedlib.coupled.kelvin_matrices` on all modes. Unchecked: the callers check."""
    C_D = storage_modulus * loss_factor * shear_area / (omega * thickness)
    return C_D, C_D * omega / loss_factor


class Hysteresis(NamedTuple):
    """Stress-strain loop under gamma = gamma0 sin(omega t)."""

    time: np.ndarray  # t [s], (n_cycles * steps_per_cycle + 1,)
    strain: np.ndarray  # gamma [-]
    stress: np.ndarray  # tau [Pa]


class KelvinEquivalent(NamedTuple):
    """Kelvin (spring + dashpot) equivalent: tau ~= G_E gamma + (G_E eta / omega) dgamma/dt."""

    storage_modulus: float  # G_E [Pa]
    loss_factor: float  # eta [-]


def hysteresis(mat: Material, temperature: float, frequency: float, strain_amplitude: float,
               n_cycles: int = 10, steps_per_cycle: int = 200,
               history: str = "fast") -> Hysteresis:
    """Stress under the harmonic strain gamma = gamma0 sin(2 pi f t) from a virgin state (Fig. 9).

    Parameters
    ----------
    mat : Material
    temperature : float
        Temperature [degC].
    frequency : float
        Frequency f [Hz], > 0.
    strain_amplitude : float
        gamma0 [-], > 0.
    n_cycles : int
        Number of cycles, >= 1.
    steps_per_cycle : int
        Time steps per cycle, >= 4 (dt = 1 / (f steps_per_cycle)).
    history : {"fast", "full", "window"}
        History evaluation, see ``stress``.

    Returns
    -------
    Hysteresis
        ``(time [s], strain [-], stress [Pa])``, each of shape (n_cycles * steps_per_cycle + 1,).

    Warns
    -----
    ExtrapolationWarning
        If ``temperature`` is outside ``mat.temperature_range``.
    """
    check_range(mat, temperature, "ved.hysteresis")
    return _hysteresis(mat, temperature, frequency, strain_amplitude, n_cycles, steps_per_cycle,
                       history)


def _hysteresis(mat, temperature, frequency, strain_amplitude, n_cycles=10, steps_per_cycle=200,
                history="fast") -> Hysteresis:
    """`hysteresis` without the check of the temperature range."""
    f = _checks.positive("frequency", frequency, "Hz")
    g0 = _checks.positive("strain_amplitude", strain_amplitude, "-")
    n_cycles = _checks.count("n_cycles", n_cycles, 1)
    P = _checks.count("steps_per_cycle", steps_per_cycle, 4)
    dt = 1.0 / (f * P)
    n = np.arange(n_cycles * P + 1)
    t = n * dt
    g = g0 * np.sin(2.0 * np.pi * n / P)
    return Hysteresis(t, g, _stress(mat, g, dt, temperature, history=history))


def kelvin_equivalent(mat: Material, temperature: float, frequency: float,
                      strain_amplitude: float, n_cycles: int = 10, cycle: int | str = 2,
                      steps_per_cycle: int = 200, history: str = "fast") -> KelvinEquivalent:
    """Kelvin equivalent (G_E, eta) of the fractional damper under a harmonic strain (Fig. 9).

    The strain gamma = gamma0 sin(omega t) is applied from a virgin state (W = 0, no history) and
    tau ~= G_E gamma + (G_E eta / omega) dgamma/dt is fitted by least squares over the samples of
    the chosen cycle (or of all cycles), with the exact dgamma/dt = gamma0 omega cos(omega t).

    Which cycle. The fractional model has no steady state under this load: G keeps softening with
    the absorbed energy (for the paper's material at 20 degC, 12.8 Hz, gamma0 = 0.05, each cycle
    absorbs about 4.7e4 J/m^3 and lowers G and G_E by about 0.6 %), while eta stays at its
    frozen-G value omega^alpha sin(alpha pi/2) / (1 + omega^alpha cos(alpha pi/2)), independent
    of G. The first cycle is not representative: it starts from rest, and the start-up transient
    of the fractional derivative (the strain history before t = 0 is missing; it decays like
    t^(-1-alpha)) makes its G_E about 6 % low. From the second cycle on that transient is below
    0.3 %, less than one cycle of softening. The default ``cycle=2`` is therefore the first cycle
    of developed harmonic response, on the least softened material: the Kelvin model of the
    paper's Section 5 ignores the evolution of the material, so its constants are taken where the
    material has evolved least. Later cycles (or ``cycle="all"``, whose single fit over whole
    cycles equals the average of the per-cycle G' and G'') describe a progressively softened
    material; ``complex_modulus`` gives the frozen-G steady state at any energy.

    Parameters
    ----------
    mat : Material
    temperature : float
        Temperature [degC].
    frequency : float
        Frequency f [Hz], > 0.
    strain_amplitude : float
        gamma0 [-], > 0.
    n_cycles : int
        Cycles simulated, >= 1 (only those up to ``cycle`` matter for an integer ``cycle``).
    cycle : int or "all"
        Cycle fitted, 1-based, in [1, n_cycles]; ``"all"``: one fit over cycles 1 .. n_cycles.
    steps_per_cycle : int
        Time steps per cycle, >= 4; the discrete eta is low by
        O((2 pi / steps_per_cycle)^(2 - alpha)).
    history : {"fast", "full", "window"}
        History evaluation, see ``stress``.

    Returns
    -------
    KelvinEquivalent
        ``(storage_modulus G_E [Pa], loss_factor eta [-])``.

    Warns
    -----
    ExtrapolationWarning
        If ``temperature`` is outside ``mat.temperature_range``.
    """
    n_cycles = _checks.count("n_cycles", n_cycles, 1)
    if cycle == "all":
        first, last = 1, n_cycles
    elif isinstance(cycle, (int, np.integer)) and not isinstance(cycle, bool) \
            and 1 <= cycle <= n_cycles:
        first = last = int(cycle)
    else:
        raise ValueError(f"cycle must be an integer in [1, n_cycles={n_cycles}] or 'all', "
                         f"got {cycle!r}")
    check_range(mat, temperature, "ved.kelvin_equivalent")
    hy = _hysteresis(mat, temperature, frequency, strain_amplitude, last, steps_per_cycle,
                     history)
    return _kelvin_fit(hy.stress, int(steps_per_cycle), float(strain_amplitude), first, last)


def _kelvin_fit(stress, P, g0, first, last) -> KelvinEquivalent:
    """Least-squares Kelvin fit tau ~= G' gamma + G'' (dgamma/dt)/omega over cycles first..last
    (1-based) of a harmonic test with P steps per cycle: (G_E = G', eta = G''/G')."""
    sl = slice((first - 1) * P + 1, last * P + 1)  # whole periods: uniform samples of each cycle
    phase = 2.0 * np.pi * np.arange(stress.size)[sl] / P
    A = np.column_stack([g0 * np.sin(phase), g0 * np.cos(phase)])  # gamma, (dgamma/dt)/omega
    (G1, G2), *_ = np.linalg.lstsq(A, stress[sl], rcond=None)
    return KelvinEquivalent(float(G1), float(G2 / G1))


# --------------------------------------------------------------------------------------------
# Which fitting procedure gives a published (G_E, eta)
# --------------------------------------------------------------------------------------------
class KelvinProcedure(NamedTuple):
    """Kelvin constants of the harmonic test of Fig. 9 over fitting procedures.

    A procedure is a pair (steps per cycle P of the time discretisation, cycle k fitted).
    """

    steps_per_cycle: np.ndarray  # P [-], (n_P,)
    cycles: np.ndarray  # k [-], 1-based, (n_k,)
    storage_modulus: np.ndarray  # G_E [Pa], (n_P, n_k)
    loss_factor: np.ndarray  # eta [-], (n_P, n_k)


class ProcedureMatch(NamedTuple):
    """The procedure of a `KelvinProcedure` table closest to a target (G_E, eta)."""

    steps_per_cycle: int  # P [-] of the best procedure
    cycle: int  # k [-] of the best procedure (1-based)
    storage_modulus: float  # its G_E [Pa]
    loss_factor: float  # its eta [-]
    residuals: tuple  # (G_E / target - 1, eta / target - 1) [-]
    cost: np.ndarray  # squared relative misfit of every procedure, (n_P, n_k) [-]
    consistent: np.ndarray | None  # procedures within the targets' tolerance, (n_P, n_k) bool


def _counts(name, values, lo):
    """A 1-D int64 array of distinct integers >= lo, increasing (input order not required)."""
    a = np.atleast_1d(np.asarray(values))
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence of integers, got {values!r}")
    for v in a.tolist():
        _checks.count(name, v, lo)
    a = np.asarray(a, dtype=np.int64)
    if np.unique(a).size != a.size:
        raise ValueError(f"{name} must hold distinct integers, got {values!r}")
    return np.sort(a)


def kelvin_procedure(mat: Material, temperature: float, frequency: float,
                     strain_amplitude: float, steps_per_cycle, cycles,
                     history: str = "fast") -> KelvinProcedure:
    """Kelvin constants (G_E, eta) for every procedure (steps per cycle P, fitted cycle k).

    For each P the harmonic test of ``hysteresis`` (gamma = gamma0 sin(omega t) from a virgin
    state, dt = 1/(f P)) is run once over max(cycles) cycles, and each requested cycle k is fitted
    as by ``kelvin_equivalent(..., n_cycles=k, cycle=k, steps_per_cycle=P)`` (the same numbers to
    better than 1e-10 relative: the history kernel of a longer run is built for more steps).
    G_E falls with k (the material softens with the absorbed energy, Eq. 3); eta falls as P gets
    coarse (the L1 scheme of Eq. 5 under-estimates the loss, by O((2 pi / P)^(2 - alpha))) and
    tends, for fine steps and a developed cycle, to the frozen-G value of ``complex_modulus``.
    Cost: sum over P of max(cycles) * P steps of ``stress``.

    Parameters
    ----------
    mat : Material
    temperature : float
        Temperature [degC].
    frequency : float
        Frequency f [Hz], > 0.
    strain_amplitude : float
        gamma0 [-], > 0.
    steps_per_cycle : array_like of int
        Values of P [-], distinct integers >= 4 (sorted on return).
    cycles : array_like of int
        Cycles k fitted [-], distinct integers >= 1 (sorted on return).
    history : {"fast", "full", "window"}
        History evaluation, see ``stress``.

    Returns
    -------
    KelvinProcedure
        ``steps_per_cycle`` (n_P,), ``cycles`` (n_k,), ``storage_modulus`` G_E [Pa] and
        ``loss_factor`` eta [-], each (n_P, n_k).

    Warns
    -----
    ExtrapolationWarning
        If ``temperature`` is outside ``mat.temperature_range``.
    """
    Ps = _counts("steps_per_cycle", steps_per_cycle, 4)
    ks = _counts("cycles", cycles, 1)
    g0 = _checks.positive("strain_amplitude", strain_amplitude, "-")
    check_range(mat, temperature, "ved.kelvin_procedure")
    G = np.empty((Ps.size, ks.size))
    eta = np.empty((Ps.size, ks.size))
    for i, P in enumerate(Ps):
        hy = _hysteresis(mat, temperature, frequency, g0, int(ks[-1]), int(P), history)
        for j, k in enumerate(ks):
            G[i, j], eta[i, j] = _kelvin_fit(hy.stress, int(P), g0, int(k), int(k))
    return KelvinProcedure(Ps, ks, G, eta)


def match_procedure(procedures: KelvinProcedure, storage_modulus: float, loss_factor: float,
                    tolerance=None) -> ProcedureMatch:
    """The procedure (P, k) whose Kelvin constants best match a target (G_E, eta).

    Least squares in relative error: the procedure minimising
    (G_E(P, k) / G_E* - 1)^2 + (eta(P, k) / eta* - 1)^2 over the table (integer P and k).

    Parameters
    ----------
    procedures : KelvinProcedure
        The table of ``kelvin_procedure``.
    storage_modulus : float
        Target G_E* [Pa], > 0.
    loss_factor : float
        Target eta* [-], > 0.
    tolerance : (float, float), optional
        Half-widths (dG [Pa], d_eta [-]) of the targets, e.g. half a unit of their last printed
        digit: ``consistent`` then marks the procedures with |G_E - G_E*| <= dG and
        |eta - eta*| <= d_eta. None: ``consistent`` is None.

    Returns
    -------
    ProcedureMatch
    """
    if not isinstance(procedures, KelvinProcedure):
        raise ValueError(f"procedures must be a KelvinProcedure (from kelvin_procedure), "
                         f"got {type(procedures).__name__}")
    G_t = _checks.positive("storage_modulus", storage_modulus, "Pa")
    eta_t = _checks.positive("loss_factor", loss_factor, "-")
    rG = procedures.storage_modulus / G_t - 1.0
    re = procedures.loss_factor / eta_t - 1.0
    cost = rG**2 + re**2
    i, j = np.unravel_index(int(np.argmin(cost)), cost.shape)
    consistent = None
    if tolerance is not None:
        if np.ndim(tolerance) != 1 or len(tolerance) != 2:
            raise ValueError(f"tolerance must be a pair (dG [Pa], d_eta [-]), got {tolerance!r}")
        dG = _checks.nonnegative("tolerance[0]", tolerance[0], "Pa")
        de = _checks.nonnegative("tolerance[1]", tolerance[1], "-")
        consistent = ((np.abs(procedures.storage_modulus - G_t) <= dG)
                      & (np.abs(procedures.loss_factor - eta_t) <= de))
    return ProcedureMatch(int(procedures.steps_per_cycle[i]), int(procedures.cycles[j]),
                          float(procedures.storage_modulus[i, j]),
                          float(procedures.loss_factor[i, j]), (float(rG[i, j]), float(re[i, j])),
                          cost, consistent)
