"""The dynamic signature of a train and the estimates DER and LIR of a deck's resonant peak.

A train crossing a simply supported deck at speed v excites the deck's first mode (frequency
f_1) with the wavelength λ = v / f_1 [m]. The two simplified methods attributed to the ERRI
D214 committee, DER (decomposition of the excitation at resonance) and LIR (residual influence
line), write the peak midspan acceleration of that mode as a product of three factors: a
constant of the deck's mass, a factor A of the deck alone (through L/λ) and the train's
*signature* G(λ), a function of its axle list alone (j the imaginary unit):

- the signature (both methods; axle k at x_k from the first, load P_k, ζ the deck's damping)::

      S_k(λ)   = | Σ_{n<=k} P_n exp(2πj x_n / λ) |                                [N]
      G(λ)     = max_k  (1 - exp(-a_k)) / a_k · S_k(λ),   a_k = 2π ζ x_k / λ       (DER)
      G_LIR(λ) = max_k | Σ_{n<=k} P_n exp((j - ζ) 2π (x_k - x_n) / λ) |             (LIR)

  undamped, both are max_k S_k(λ), which `signature` returns for ζ = 0;
- the deck factors, r = L / λ::

      A(r)     = | cos(π r) / ((2 r)² - 1) |                      (DER; zeros at r = 1.5, 2.5, ...)
      A_LIR(r) = 2 r · | 1 + exp((j - ζ) 2π r) | / | 4 r² - 1 |   (LIR; 4 r A(r) when ζ = 0)

- the estimates of the peak midspan acceleration of mode 1 (m the mass per length [kg/m])::

      a_DER = 8 / (m λ) · A(L/λ) · G(λ)        a_LIR = 2 / (m L) · A_LIR(L/λ) · G_LIR(λ)

  and of the displacement, a / ω_1². Undamped, the two are equal.

Source. These are the formulas of CALDINTAV 3.0 (K. Nguyen Gia, J. M. Goicolea, Universidad
Politécnica de Madrid; GPL-3.0), an open implementation of these methods, functions ``DER``
and ``LIR`` of ``caldintav/functions.py`` (github.com/khanh-nguyen-gia/caldintav, the file at
commit edbcebac8e50fac7181849f899b7fd662468e842), written again here from their mathematics (no
code taken). Its user guide (``caldintav/user_guide.pdf``, 2017) says CALDINTAV originates from
J. Domínguez's PhD thesis (UPM, 2001), where, with the ERRI D214 report (RP 9, 1999), the methods
were published; neither text, nor EN 1991-2 Annex E, could be read here. Two differences of
writing, not of value: CALDINTAV's DER signature is (2π/λ) · G(λ) with the constant 4/(π m)
(here G is in newtons, so that its undamped value is the modulus of the axle-load phasor sum);
its LIR factor is written with K = λ/(2L) = 1/(2r), as K √(e^{-2πζ/K} + 1 + 2 cos(π/K)
e^{-πζ/K}) / (1 - K²), of which A_LIR is the modulus. The undamped signature is also the ``_DTS``
of SincBridgeDynamics.jl (github.com/antonioaro/SincBridgeDynamics.jl, ``src/train_load.jl``,
commit 61289c6), which cites no source either.

What the methods assume, and what `tests/test_signature.py` checks against the time integration:
one mode (the first; the midspan value of its shape is 1), constant moving forces, and, for LIR,
the free vibrations left by the axles that have crossed the span: with ζ = 0 the vibration a
train leaves behind is exactly a_LIR of its last axle. With damping LIR's deck factor neglects
the damping of the forced part of each passage; near λ = 2L (r = 1/2, where a single load's
half-sine of force is in resonance with the mode) its |4r² - 1| vanishes while the damped
numerator does not, so a_LIR grows without bound there (infinite at r = 1/2 exactly): an
overestimate, on the safe side, where the undamped factor is finite.
"""
from __future__ import annotations

import math

import numpy as np

from . import _checks
from ._jit import jit
from .constants import SIGNATURE_METHODS
from .beams import Beam
from .modal import Peaks, check_speeds, check_train

__all__ = ["METHODS", "SOURCE", "signature", "deck_factor", "lir_deck_factor", "estimate",
           "estimates"]

#: The estimates, by name (`vedlib.constants.SIGNATURE_METHODS`).
METHODS = SIGNATURE_METHODS

#: Where the formulas come from (see the module's docstring).
SOURCE = ("CALDINTAV 3.0 (K. Nguyen Gia, J. M. Goicolea, UPM), caldintav/functions.py, "
          "functions DER and LIR, github.com/khanh-nguyen-gia/caldintav at commit "
          "edbcebac8e50fac7181849f899b7fd662468e842")


def _method(method: str) -> bool:
    """True for LIR, False for DER; anything else is an error naming the choices."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    return method == "lir"


def _wavelengths(wavelengths) -> np.ndarray:
    lam = _checks.finite_array("wavelengths", np.asarray(wavelengths, dtype=np.float64).ravel())
    if lam.size == 0:
        raise ValueError("wavelengths must hold at least one wavelength [m], got none")
    if np.any(lam <= 0):
        raise ValueError(f"wavelengths must be > 0 [m], got {float(lam[lam <= 0][0])!r}")
    return lam


def _zeta(zeta) -> float:
    return _checks.ratio("zeta", zeta)


@jit
def _turns(gaps, k2, zeta, lir, turn):
    """Per gap (k2 = 2π/λ): cos and sin of its turn k2 · gap, damped by exp(-ζ k2 gap) for
    LIR, and that damping factor (rows of ``turn``)."""
    for g in range(gaps.size):
        phase = k2 * gaps[g]
        decay = math.exp(-zeta * phase)
        weight = decay if lir else 1.0
        turn[g, 0] = math.cos(phase) * weight
        turn[g, 1] = math.sin(phase) * weight
        turn[g, 2] = decay


@jit
def _train_signature(x, p, gap_of, turn, k2, zeta, lir):
    """G at one wavelength (k2 = 2π/λ) of the axles x, p: the phasor sum carried axle by axle
    (turned by its gap's turn, plus the next load), S_k (or LIR's form) at each axle; DER's
    damped form weighs S_k by (1 - e_k) / a_k, a_k = ζ k2 x_k, e_k = exp(-a_k) carried as the
    product of the gaps' factors (the series of (1 - e^-a)/a under a = 0.05). The largest square
    is kept, its root taken once."""
    re = p[0]
    im = 0.0
    best = re * re
    damped = not lir and zeta > 0.0
    e = 1.0
    for k in range(1, x.size):
        g = gap_of[k]
        c, s = turn[g, 0], turn[g, 1]
        re, im = re * c - im * s + p[k], re * s + im * c
        value = re * re + im * im
        if damped:
            e *= turn[g, 2]
            a = zeta * k2 * (x[k] - x[0])
            if a > 0.05:
                w = (1.0 - e) / a
            else:                       # Σ (-a)^n / (n+1)!, n <= 8: error under 1e-18
                w = 1.0
                for n in range(9, 1, -1):
                    w = 1.0 - a / n * w
            value *= w * w
        if value > best:
            best = value
    return math.sqrt(best)


@jit
def _signature_kernel(x, p, gaps, gap_of, lam, zeta, lir):
    """G(λ) of the module's docstring at each wavelength ``lam`` [m]: DER's form (``lir``
    False) or LIR's."""
    turn = np.empty((gaps.size, 3))
    out = np.empty(lam.size)
    for j in range(lam.size):
        k2 = 2.0 * math.pi / lam[j]
        _turns(gaps, k2, zeta, lir, turn)
        out[j] = _train_signature(x, p, gap_of, turn, k2, zeta, lir)
    return out


@jit
def _deck_factor(r):
    """A(r) = |cos(π r) / ((2r)² - 1)| as (π/2) |sinc(r - 1/2)| / (2r + 1): finite at 1/2."""
    u = math.pi * (r - 0.5)
    sinc = 1.0 if u == 0.0 else math.sin(u) / u
    return 0.5 * math.pi * abs(sinc) / (2.0 * r + 1.0)


@jit
def _lir_deck_factor(r, zeta):
    """A_LIR(r) = 2r |1 + exp((j - ζ) 2π r)| / |4r² - 1|; 4 r A(r) for ζ = 0, inf at r = 1/2."""
    if zeta == 0.0:
        return 4.0 * r * _deck_factor(r)
    e = math.exp(-2.0 * math.pi * zeta * r)
    num = math.hypot(1.0 + e * math.cos(2.0 * math.pi * r), e * math.sin(2.0 * math.pi * r))
    den = abs(4.0 * r * r - 1.0)
    return 2.0 * r * num / den if den > 0.0 else math.inf


@jit
def _factors(r, zeta, lir):
    out = np.empty(r.size)
    for i in range(r.size):
        out[i] = _lir_deck_factor(r[i], zeta) if lir else _deck_factor(r[i])
    return out


@jit
def _estimates_kernel(decks, axles, gap_of, gaps, starts, speeds, lir):
    """Peak acceleration [m/s²] of mode 1, DER (``lir`` False) or LIR, of each deck (rows L
    [m], m [kg/m], f_1 [Hz], ζ [-]) under each train (axles [x, P] from starts[t] to
    starts[t+1], their gaps' indices into ``gaps``) at each speed [m/s]: (decks, trains, speeds).
    The turns of all gaps are computed once per deck and speed."""
    n_d, n_t, n_s = decks.shape[0], starts.size - 1, speeds.size
    out = np.empty((n_d, n_t, n_s))
    turn = np.empty((gaps.size, 3))
    for i in range(n_d):
        L, m, f1, zeta = decks[i, 0], decks[i, 1], decks[i, 2], decks[i, 3]
        for j in range(n_s):
            lam = speeds[j] / f1
            k2 = 2.0 * math.pi / lam
            _turns(gaps, k2, zeta, lir, turn)
            if lir:
                front = 2.0 / (m * L) * _lir_deck_factor(L / lam, zeta)
            else:
                front = 8.0 / (m * lam) * _deck_factor(L / lam)
            for t in range(n_t):
                a, b = starts[t], starts[t + 1]
                out[i, t, j] = front * _train_signature(axles[a:b, 0], axles[a:b, 1],
                                                        gap_of[a:b], turn, k2, zeta, lir)
    return out


def signature(train, wavelengths, zeta: float = 0.0, *, method: str = "der") -> np.ndarray:
    """The dynamic signature G(λ) [N] of ``train`` at each of ``wavelengths`` [m].

    Parameters
    ----------
    train : vedlib.trains.Train
        The axle list.
    wavelengths : float or array_like
        λ [m], each > 0.
    zeta : float
        Damping ratio of the deck [-], in [0, 1): weighs the axles as the deck forgets them.
    method : {"der", "lir"}
        The damped form of DER or of LIR (module docstring); the same for ζ = 0.

    Returns
    -------
    ndarray of the shape of ``wavelengths`` (a 1-element array for a scalar).
    """
    check_train(train)
    lam = _wavelengths(wavelengths)
    lir = _method(method)
    axles, gap_of, gaps, _ = _train_table((train,))
    g = _signature_kernel(axles[:, 0], axles[:, 1], gaps, gap_of, lam, _zeta(zeta), lir)
    return g.reshape(np.shape(wavelengths)) if np.ndim(wavelengths) else g


def deck_factor(ratio) -> np.ndarray:
    """DER's deck factor A(r) = |cos(π r) / ((2r)² - 1)| [-] at r = L/λ (each > 0).

    Written as (π/2) |sinc(r - 1/2)| / (2r + 1), its value at r = 1/2 (π/4) included; zero at
    r = 3/2, 5/2, ...: the spans on which a train's axle spacing λ cancels its own excitation.
    """
    out = _factors(_ratios(ratio), 0.0, False)
    return out.reshape(np.shape(ratio)) if np.ndim(ratio) else out


def lir_deck_factor(ratio, zeta: float = 0.0) -> np.ndarray:
    """LIR's deck factor A_LIR(r) = 2r |1 + exp((j - ζ) 2π r)| / |4r² - 1| [-] at r = L/λ (j the
    imaginary unit).

    4 r A(r) for ζ = 0 (computed so, finite at r = 1/2); with ζ > 0 infinite at r = 1/2 (see the
    module's docstring).
    """
    out = _factors(_ratios(ratio), _zeta(zeta), True)
    return out.reshape(np.shape(ratio)) if np.ndim(ratio) else out


def _ratios(ratio) -> np.ndarray:
    r = _checks.finite_array("ratio", np.asarray(ratio, dtype=np.float64).ravel())
    if np.any(r <= 0):
        raise ValueError(f"ratio L/λ must be > 0 [-], got {float(r[r <= 0][0])!r}")
    return r


def _deck(deck) -> None:
    if not isinstance(deck, Beam):
        raise ValueError(f"deck must be a vedlib.beams.Beam, got {type(deck).__name__}")


def estimate(deck: Beam, train, speeds, *, method: str = "der") -> Peaks:
    """DER's or LIR's estimate of the peak midspan response of ``deck``'s first mode.

    Parameters
    ----------
    deck : vedlib.beams.Beam
        The deck: span L [m], mass m [kg/m], f_1 [Hz] and its damping ratio ζ [-] (the whole
        damping: add Δζ first, e.g. with ``rules.EN1990.deck(deck)``, to count it).
    train : vedlib.trains.Train
    speeds : float or array_like
        Speeds [m/s], each > 0.
    method : {"der", "lir"}

    Returns
    -------
    vedlib.modal.Peaks
        Acceleration [m/s²] and displacement [m] per speed, of the shape of ``speeds`` (a
        1-element array for a scalar); compare with `vedlib.dynamics.peaks` of the first mode
        (``n_modes=1``).
    """
    a = estimates([deck], [train], speeds, method=method)[0, 0]
    out = Peaks(a, a / float(deck.omega(1)) ** 2)
    return out.reshape(np.shape(speeds)) if np.ndim(speeds) else out


def estimates(decks, trains, speeds, *, method: str = "der") -> np.ndarray:
    """The estimated peak acceleration [m/s²] of many decks under many trains at once.

    Returns an array (decks, trains, speeds) of `estimate`'s accelerations; ``decks`` and
    ``trains`` are sequences, ``speeds`` [m/s] one array for all. One kernel call for all.
    """
    decks, trains = list(decks), list(trains)
    if not decks:
        raise ValueError("decks must hold at least one deck, got none")
    if not trains:
        raise ValueError("trains must hold at least one train, got none")
    for d in decks:
        _deck(d)
    for t in trains:
        check_train(t)
    lir = _method(method)
    s = check_speeds(speeds)
    rows = np.array([[d.length, d.mass_per_length, float(d.frequency(1)), d.damping_ratio]
                     for d in decks])
    return _estimates_kernel(rows, *_train_table(tuple(trains)), s, lir)


def _train_table(trains: tuple) -> tuple:
    """The trains as the kernel reads them: axles [x, P] one train after the other, each axle's
    index into the distinct gaps of all trains (-1 for a train's first axle), those gaps, and
    the first axle of each train (and the end)."""
    gaps = [np.diff(t.axle_positions) for t in trains]
    unique, index = np.unique(np.concatenate(gaps), return_inverse=True)
    starts = np.cumsum([0] + [t.n_axles for t in trains]).astype(np.int64)
    gap_of = np.full(starts[-1], -1, dtype=np.int64)
    done = 0
    for i, g in enumerate(gaps):
        gap_of[starts[i] + 1:starts[i + 1]] = index[done:done + g.size]
        done += g.size
    axles = np.concatenate([np.column_stack([t.axle_positions, t.axle_loads]) for t in trains])
    return axles, gap_of, unique, starts
