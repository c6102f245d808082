"""The 2-DOF harmonic model of Section 5: first modes of deck and auxiliary beam, Kelvin dampers.

Dimensionless parameters (Eqs 13–17): Ω = ω_f/ω_B, φ = ω_b/ω_B, μ = m_b/m_B,
ζ_D = C_D/(ω_B m_B L), κ_D = 2 K_D/(ω_B² m_B L) = 2 ζ_D / η (Eq. 22).
`amplification`, `acceleration`, `complex_response` and `peak_count` broadcast over numpy arrays;
the searches (`resonance`, `peaks`, `optimum_zeta_D`) take single values. `TwoDof` holds the
parameters by name (`TwoDof.of`: from a retrofit); `TwoDofSystem` the masses, dampings and
stiffnesses of Fig. 4; Eq. (11) of one damper is `vedlib.ved.kelvin_damper`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from . import _checks
from ._jit import jit
from .constants import TWODOF_ETA as ETA, TWODOF_ZETA_B as ZETA_B, TWODOF_ZETA_b as ZETA_b
from .ved import kelvin_damper

__all__ = ["TwoDof", "TwoDofSystem", "amplification", "acceleration", "onedof_amplification", "effective_damping", "equivalent_frequency",
           "kelvin_constants", "supplemental_ratios", "resonance", "Resonance", "optimum_zeta_D",
           "complex_response", "peak_count", "peaks", "peak_map", "PeakMap"]


def _params(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta):
    """Validate and broadcast the six parameters of Eq. (19) and the loss factor."""
    out = []
    for name, v, rule in (("Omega", Omega, ">=0"), ("phi", phi, ">0"), ("mu", mu, ">0"),
                          ("zeta_D", zeta_D, ">=0"), ("zeta_B", zeta_B, "[0,1)"),
                          ("zeta_b", zeta_b, "[0,1)"), ("eta", eta, ">0")):
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a real number or an array of them, got {v!r}") from None
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} must be finite, got {v!r}")
        if rule == ">0" and np.any(a <= 0):
            raise ValueError(f"{name} must be > 0, got {v!r}")
        if rule == ">=0" and np.any(a < 0):
            raise ValueError(f"{name} must be >= 0, got {v!r}")
        if rule == "[0,1)" and np.any((a < 0) | (a >= 1)):
            raise ValueError(f"{name} must be in [0, 1), got {v!r}")
        out.append(a)
    return out


def amplification(Omega, phi, mu, zeta_D, zeta_B=ZETA_B, zeta_b=ZETA_b, eta=ETA):
    """Steady-state modal amplification A_B of the deck (Eq. 19), divided by the static deflection.

    Parameters (array_like, broadcast against each other)
    ----------
    Omega : excitation frequency ratio ω_f/ω_B [-] (Eq. 14), ≥ 0.
    phi, mu : frequency ratio ω_b/ω_B (Eq. 13) and mass ratio m_b/m_B (Eq. 15) [-], > 0.
    zeta_D : supplemental damping ratio C_D/(ω_B m_B L) [-] (Eq. 16), ≥ 0.
    zeta_B, zeta_b : modal damping ratios of deck and auxiliary beam [-], in [0, 1).
    eta : loss factor of the damper material [-], > 0; κ_D = 2 ζ_D/η (Eq. 22).

    Returns
    -------
    ndarray
        A_B [-], broadcast shape of the inputs; ``inf`` at the resonance of an undamped mode
        (e.g. ζ_D = ζ_B = 0 at Ω = 1), whose steady state is unbounded.
    """
    return _response(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta, False)


def _response(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta, acc):
    """A_B (``acc`` False) or a_B on broadcast arrays: `_response_point` (Eqs 19-22, the one
    source of Eq. 19) at every point, after the checks of `_params`."""
    args = np.broadcast_arrays(*_params(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta))
    # copies: a broadcast view is not writeable, which numba's typing of a tuple warns about
    flat = tuple(np.array(a, dtype=float).ravel() for a in args)
    out = np.empty(flat[0].size)
    _response_array(flat, acc, out)
    return out.reshape(args[0].shape)[()]     # a numpy scalar for scalar arguments


def _onedof_den(W2, zeta):
    """|1 − Ω² + 2iζΩ|² of the damped 1-DOF oscillator, for W2 = Ω²."""
    return (1.0 - W2) ** 2 + 4.0 * W2 * zeta * zeta


def onedof_amplification(Omega, zeta):
    """Steady-state dynamic amplification 1/|1 − Ω² + 2iζΩ| of a damped 1-DOF oscillator under
    a harmonic load, divided by the static deflection [-]: the deck alone of Eq. (19) (φ → ∞ or
    ζ_D = 0), and the 1-DOF system of Eq. (23), whose peak is 1/(2ζ√(1-ζ²)) at Ω = √(1-2ζ²).

    ``Omega`` [-] is ω_f/ω of the oscillator, ≥ 0; ``zeta`` [-] its damping ratio, in [0, 1);
    they broadcast. ``inf`` at Ω = 1 with ζ = 0.
    """
    W = np.asarray(Omega, dtype=float)
    z = np.asarray(zeta, dtype=float)
    if not np.all(np.isfinite(W)) or np.any(W < 0):
        raise ValueError(f"Omega must be finite and >= 0, got {Omega!r}")
    if not np.all(np.isfinite(z)) or np.any((z < 0) | (z >= 1)):
        raise ValueError(f"zeta must be in [0, 1), got {zeta!r}")
    den = _onedof_den(W * W, z)
    A2 = np.full(den.shape, np.inf)
    np.divide(1.0, den, out=A2, where=den > 0.0)
    return np.sqrt(A2)


def acceleration(Omega, phi, mu, zeta_D, zeta_B=ZETA_B, zeta_b=ZETA_b, eta=ETA):
    """Dimensionless steady-state deck acceleration a_B = Ω² A_B (Eq. 21); arguments as `amplification`."""
    return _response(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta, True)


def complex_response(Omega, phi, mu, zeta_D, zeta_B=ZETA_B, zeta_b=ZETA_b, eta=ETA):
    """Complex amplitudes (X_B, X_b) of Eq. (18) by a direct 2×2 solve (the check of Eq. 19).

    The load is a unit static deflection on the deck mode; |X_B| equals `amplification`.
    """
    W, phi, mu, zD, zB, zb, eta = _params(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta)
    kD = 2.0 * zD / eta
    a11 = 1.0 + kD - W ** 2 + 2j * W * (zB + zD)
    a12 = -kD - 2j * W * zD
    a22 = phi ** 2 * mu + kD - mu * W ** 2 + 2j * W * (zb * phi * mu + zD)
    det = a11 * a22 - a12 * a12
    return a22 / det, -a12 / det


def effective_damping(A_R):
    """Damping ratio of the 1-DOF system with the same resonant amplification A_R (Eq. 23) [-].

    Inverts A_R = 1/(2ζ√(1-ζ²)); requires A_R ≥ 1.
    """
    A = np.asarray(A_R, dtype=float)
    if not np.all(np.isfinite(A)) or np.any(A < 1.0):
        raise ValueError(f"A_R must be finite and >= 1 (a resonant amplification), got {A_R!r}")
    return np.sqrt((A - np.sqrt(A * A - 1.0)) / (2.0 * A))


def equivalent_frequency(A_R, Omega_R, omega_B):
    """Circular frequency ω_1-DOF [rad/s] of the equivalent 1-DOF system (Eq. 23).

    ``Omega_R`` is the excitation frequency ratio at resonance, ``omega_B`` [rad/s] the deck's ω_1.
    """
    A = np.asarray(A_R, dtype=float)
    if not np.all(np.isfinite(A)) or np.any(A <= 1.0):
        raise ValueError(f"A_R must be finite and > 1, got {A_R!r}")
    return np.asarray(Omega_R, dtype=float) * omega_B * (A * A / (A * A - 1.0)) ** 0.25


def kelvin_constants(G_E, eta, shear_area, thickness, positions, length, omega_B):
    """Kelvin constants (C_D [N s/m], K_D [N/m]) of a set of identical dampers (Eq. 11).

    Parameters
    ----------
    G_E : float
        Storage modulus of the material [Pa].
    eta : float
        Loss factor [-].
    shear_area, thickness : float
        S [m²] (the paper's A_VED) and h_VED [m] of one damper.
    positions : array_like
        Damper positions x_Di [m] along the span.
    length : float
        Span L [m].
    omega_B : float
        Deck's fundamental circular frequency [rad/s].
    """
    G_E = _checks.positive("G_E", G_E, "Pa")
    eta = _checks.positive("eta", eta)
    S = _checks.nonnegative("shear_area", shear_area, "m^2")
    h = _checks.positive("thickness", thickness, "m")
    L = _checks.positive("length", length, "m")
    w = _checks.positive("omega_B", omega_B, "rad/s")
    x = _checks.finite_array("positions", positions)
    if np.any((x <= 0) | (x >= L)):
        raise ValueError(f"positions must lie inside the span (0, {L}) [m], got {x.tolist()}")
    C_D, K_D = kelvin_damper(G_E, eta, S, h, w)                     # Eq. (11), one damper
    shape = float(np.sum(np.sin(np.pi * x / L) ** 2))              # on the deck's mode 1
    return C_D * shape, K_D * shape


def supplemental_ratios(C_D, K_D, beam):
    """(ζ_D, κ_D) of Eqs (16)–(17) for Kelvin constants C_D [N s/m], K_D [N/m] on deck ``beam``."""
    w = beam.omega(1)
    mL = beam.mass_per_length * beam.length
    return C_D / (w * mL), 2.0 * K_D / (w * w * mL)


@dataclass(frozen=True)
class Resonance:
    """Peak of a steady-state response over Ω: ``Omega`` [-] where it occurs, ``value`` [-]."""
    Omega: float
    value: float


_GRID = np.linspace(0.2, 3.0, 561)


def resonance(phi, mu, zeta_D, zeta_B=ZETA_B, zeta_b=ZETA_b, eta=ETA, quantity="acceleration",
              Omega_range=(0.2, 3.0)):
    """Largest peak over Ω of a_B (``quantity="acceleration"``) or A_B (``"amplification"``).

    A grid of 561 points over ``Omega_range`` brackets the local maxima; the three highest are
    refined by a bounded scalar search to ~1e-10 in Ω. Scalar parameters only.
    """
    from scipy.optimize import minimize_scalar   # deferred: start-up time
    f = {"acceleration": acceleration, "amplification": amplification}.get(quantity)
    if f is None:
        raise ValueError(f"quantity must be 'acceleration' or 'amplification', got {quantity!r}")
    lo, hi = Omega_range
    grid = _GRID if (lo, hi) == (0.2, 3.0) else np.linspace(lo, hi, 561)
    vals = f(grid, phi, mu, zeta_D, zeta_B, zeta_b, eta)
    # local maxima of the grid; refine the three highest (two peaks can be nearly equal)
    inner = np.flatnonzero((vals[1:-1] >= vals[:-2]) & (vals[1:-1] >= vals[2:])) + 1
    cands = np.concatenate(([int(np.argmax(vals))], inner[np.argsort(vals[inner])[::-1][:3]]))
    best = Resonance(float(grid[cands[0]]), float(vals[cands[0]]))
    for i in np.unique(cands):
        a, b = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
        res = minimize_scalar(lambda W: -float(f(W, phi, mu, zeta_D, zeta_B, zeta_b, eta)),
                              bounds=(a, b), method="bounded", options={"xatol": 1e-10})
        if -res.fun > best.value:
            best = Resonance(float(res.x), float(-res.fun))
    return best


def optimum_zeta_D(phi, mu, eta, zeta_B=ZETA_B, zeta_b=ZETA_b, quantity="acceleration",
                   bounds=(0.0, 1.0)):
    """ζ_D that minimises the resonant peak of a_B (or A_B) over Ω (dotted line of Fig. 10b).

    ``quantity="acceleration"`` minimises the peak of a_B (Eq. 21), ``"amplification"`` that of
    A_B (Eq. 19); the two optima differ (Section 5.2, conclusion ii). Other arguments as
    `resonance`; ``bounds`` [-] is the search interval of ζ_D.

    At φ = 1 the in-phase mode of the two equal-frequency beams has no relative motion, so the
    dampers cannot reach it: beyond a small ζ_D the peak is flat (to 1e-4) and the minimiser may
    return any point of that plateau, up to the upper bound. Read the peak, not ζ_D, there.

    Returns
    -------
    (zeta_D_opt, Resonance)
        The optimum supplemental damping ratio [-] and the resonance it leaves.
    """
    _quantity_flag(quantity)
    lo, hi = bounds
    from scipy.optimize import minimize_scalar   # deferred: start-up time
    res = minimize_scalar(lambda z: resonance(phi, mu, z, zeta_B, zeta_b, eta, quantity).value,
                          bounds=(lo, hi), method="bounded", options={"xatol": 1e-9})
    z = float(res.x)
    return z, resonance(phi, mu, z, zeta_B, zeta_b, eta, quantity)


# Number of peaks of the response over Ω (Section 5.2, conclusion iii) -------------------------
#: Default Ω grid of `peak_count` and `peaks`: 5001 points, spacing 1e-3, on [0, 5].
PEAK_GRID = np.linspace(0.0, 5.0, 5001)


@jit
def _response_point(W, phi, mu, zD, zB, zb, eta, acc):
    """a_B (acc) or A_B at one Ω: Eqs (19)-(22), the one source of Eq. (19)."""
    W2 = W * W
    if zD == 0.0:
        # ζ_D = 0 (so κ_D = 0) uncouples the beams: num and den of Eq. (19) share the factor
        # μ²[(φ² − Ω²)² + 4Ω²ζ_b²φ²], which is 0 at Ω = φ when also ζ_b = 0 (0/0). Divided out:
        # the deck alone, 1/|1 − Ω² + 2iζ_BΩ|.
        num = 1.0
        den = (1.0 - W2) ** 2 + 4.0 * W2 * zB * zB
    else:
        kD = 2.0 * zD / eta                                                 # Eq. (22)
        num = (mu * (phi * phi - W2) + kD) ** 2 + 4.0 * W2 * (zb * phi * mu + zD) ** 2
        E = (mu * (phi * phi - W2) * (1.0 - W2 + kD) + (1.0 - W2) * kD
             - 4.0 * W2 * (zb * phi * mu * (zB + zD) + zD * zB))            # Eq. (20a)
        F = (zb * phi * mu * (1.0 - W2 + kD) + mu * (phi * phi - W2) * (zB + zD)
             + zD * (1.0 - W2) + zB * kD)                                   # Eq. (20b)
        den = E * E + 4.0 * W2 * F * F
    # den = 0 is left only at the resonance of an undamped mode (ζ_D = ζ_B = 0 at Ω = 1, or the
    # in-phase mode of φ = 1 with ζ_B = ζ_b = 0): the steady state is unbounded, A_B = ∞.
    A = math.sqrt(num / den) if den > 0.0 else math.inf                     # Eq. (19)
    return W2 * A if acc else A                                             # Eq. (21)


@jit
def _response_array(flat, acc, out):
    """`_response_point` at every point of the flat arrays ``flat`` = (Ω, φ, μ, ζ_D, ζ_B, ζ_b,
    η) (one Eq. 19 for all callers)."""
    W, phi, mu, zD, zB, zb, eta = flat
    for i in range(W.size):
        out[i] = _response_point(W[i], phi[i], mu[i], zD[i], zB[i], zb[i], eta[i], acc)


@jit
def _count_maxima(v, threshold, where):
    """Interior local maxima of ``v`` (n,) whose prominence is >= ``threshold``; a flat top counts
    once. The prominence is the height above the higher of the lowest points that separate the
    maximum from a higher value (or from the end of ``v``) on each side. Their indices (the
    first of a flat top) go to ``where`` (n,), in order; returns how many."""
    n = v.size
    count = 0
    k = 1
    while k < n - 1:
        if v[k] > v[k - 1]:
            r = k                                       # a plateau k..r counts once
            while r + 1 < n and v[r + 1] == v[k]:
                r += 1
            if r + 1 < n and v[r + 1] < v[k]:
                left = v[k]
                i = k - 1
                while i >= 0 and v[i] <= v[k]:
                    left = min(left, v[i])
                    i -= 1
                right = v[k]
                i = r + 1
                while i < n and v[i] <= v[k]:
                    right = min(right, v[i])
                    i += 1
                if v[k] - max(left, right) >= threshold:
                    where[count] = k
                    count += 1
            k = r + 1
        else:
            k += 1
    return count


@jit
def _count_peaks(params, grid, acc, min_prominence, out, v, where):
    """Peaks of the response on ``grid`` for each row (φ, μ, ζ_D, ζ_B, ζ_b, η) of ``params``
    (m, 6), counted when their prominence is >= ``min_prominence`` × the curve's highest value;
    written into ``out`` (m,). ``v`` (n,) and ``where`` (n,) are work buffers."""
    for j in range(params.shape[0]):
        vmax = 0.0
        for k in range(grid.size):
            v[k] = _response_point(grid[k], params[j, 0], params[j, 1], params[j, 2],
                                   params[j, 3], params[j, 4], params[j, 5], acc)
            vmax = max(vmax, v[k])
        out[j] = _count_maxima(v, min_prominence * vmax if min_prominence > 0.0 else 0.0, where)


def _peak_grid(Omega):
    if Omega is None:
        return PEAK_GRID
    W = _checks.finite_array("Omega", Omega)
    if W.size < 3:
        raise ValueError(f"Omega must hold at least 3 points, got {W.size}")
    if W[0] < 0 or np.any(np.diff(W) <= 0):
        raise ValueError(f"Omega must be >= 0 and strictly increasing, got {Omega!r}")
    return np.ascontiguousarray(W)


#: The options of a peak search (`peak_count`, `peaks`, `peak_map`) and their defaults.
PEAK_SEARCH = {"quantity": "acceleration", "Omega": None, "min_prominence": 0.0}


def _peak_search(search) -> tuple:
    """(acceleration?, Ω grid, relative prominence) of the peak-search keywords ``search``."""
    if unknown := sorted(set(search) - set(PEAK_SEARCH)):
        raise TypeError(f"unknown option(s) {unknown}: the options of a peak search are "
                        f"{list(PEAK_SEARCH)}")
    opts = PEAK_SEARCH | search
    rel = _checks.ratio("min_prominence", opts["min_prominence"], 0.0, 1.0, hi_open=False)
    return _quantity_flag(opts["quantity"]), _peak_grid(opts["Omega"]), rel


def _quantity_flag(quantity):
    if quantity not in ("acceleration", "amplification"):
        raise ValueError(f"quantity must be 'acceleration' or 'amplification', got {quantity!r}")
    return quantity == "acceleration"


def peak_count(phi, mu, zeta_D, zeta_B=ZETA_B, zeta_b=ZETA_b, eta=ETA, **search):
    """Number of peaks (local maxima) of a_B(Ω) (or A_B) over a grid of Ω (Eqs 19, 21).

    The response is evaluated on the grid ``Omega`` and its interior local maxima are counted
    (a maximum at either end of the grid is not a peak; a flat top counts once). A maximum counts
    only if its prominence, its height above the higher of the lowest points that separate it
    from a higher value (or from the end of the grid) on each side, is at least
    ``min_prominence`` times the curve's highest value: 0 counts every local maximum, 0.01 leaves
    out wiggles of less than 1 % of the peak. Two peaks closer than the grid spacing merge.

    Parameters
    ----------
    phi, mu, zeta_D, zeta_B, zeta_b, eta : array_like
        φ, μ, ζ_D, ζ_B, ζ_b, η [-] as in `amplification`; broadcast against each other.
    **search
        The options of the search (`PEAK_SEARCH`), by name:
    quantity : {"acceleration", "amplification"}
        Count the peaks of a_B (Eq. 21) or of A_B (Eq. 19).
    Omega : array_like, optional
        Strictly increasing grid of Ω >= 0 [-], shape (n,), n >= 3. Default `PEAK_GRID`, 5001
        points on [0, 5]: it must reach beyond the highest resonance (Ω ≈ φ or above).
    min_prominence : float
        Smallest prominence of a counted peak, relative to the curve's highest value [-], in
        [0, 1].

    Returns
    -------
    ndarray of int
        Number of peaks, broadcast shape of the parameters.
    """
    _, *p = _params(0.0, phi, mu, zeta_D, zeta_B, zeta_b, eta)
    acc, grid, rel = _peak_search(search)
    p = np.broadcast_arrays(*p)
    shape = p[0].shape
    params = np.ascontiguousarray(np.stack([a.ravel() for a in p], axis=1))
    out = np.empty(params.shape[0], dtype=np.int64)
    _count_peaks(params, grid, acc, rel, out, np.empty(grid.size), np.empty(grid.size, np.int64))
    return out.reshape(shape)


def peaks(phi, mu, zeta_D, zeta_B=ZETA_B, zeta_b=ZETA_b, eta=ETA,
          **search) -> tuple[Resonance, ...]:
    """The peaks that `peak_count` counts, each refined between its grid neighbours.

    Scalar parameters only; arguments as `peak_count`. Each maximum found on the grid is refined
    by a bounded scalar search between its two neighbours (to ~1e-10 in Ω).

    Returns
    -------
    tuple of Resonance
        One per peak, in increasing Ω: ``Omega`` [-] and ``value`` [-] of a_B (or A_B).
    """
    for name, v in (("phi", phi), ("mu", mu), ("zeta_D", zeta_D), ("zeta_B", zeta_B),
                    ("zeta_b", zeta_b), ("eta", eta)):
        if np.ndim(v) != 0:
            raise ValueError(f"{name} must be a single number, got shape {np.shape(v)}")
    acc, grid, rel = _peak_search(search)
    f = acceleration if acc else amplification
    v = np.ascontiguousarray(f(grid, phi, mu, zeta_D, zeta_B, zeta_b, eta), dtype=float)
    top = float(v.max())
    where = np.empty(grid.size, np.int64)
    n = _count_maxima(v, rel * top if rel > 0.0 else 0.0, where)
    from scipy.optimize import minimize_scalar   # deferred: start-up time
    out = []
    for k in where[:n]:
        if not np.isfinite(v[k]):
            out.append(Resonance(float(grid[k]), math.inf))
            continue
        res = minimize_scalar(lambda W: -float(f(W, phi, mu, zeta_D, zeta_B, zeta_b, eta)),
                              bounds=(grid[k - 1], grid[k + 1]), method="bounded",
                              options={"xatol": 1e-10})
        best = (float(res.x), -float(res.fun)) if -res.fun > v[k] else (float(grid[k]), float(v[k]))
        out.append(Resonance(*best))
    return tuple(out)


@dataclass(frozen=True)
class PeakMap:
    """Number of peaks of the response over Ω on a grid of (φ, μ) and of damping samples."""
    phi: np.ndarray            #: frequency ratios φ [-], shape (n_phi,)
    mu: np.ndarray             #: mass ratios μ [-], shape (n_mu,)
    zeta_D: float              #: supplemental damping ratio ζ_D [-]
    eta: float                 #: loss factor η [-]
    zeta_B: np.ndarray         #: deck damping samples ζ_B [-], shape (n_B,)
    zeta_b: np.ndarray         #: auxiliary-beam damping samples ζ_b [-], shape (n_b,)
    min_prominence: float      #: relative prominence of a counted peak [-]
    counts: np.ndarray         #: number of peaks, shape (n_phi, n_mu, n_B, n_b)

    @property
    def fewest(self) -> np.ndarray:
        """Fewest peaks over the damping samples, shape (n_phi, n_mu)."""
        return self.counts.min(axis=(2, 3))

    @property
    def most(self) -> np.ndarray:
        """Most peaks over the damping samples, shape (n_phi, n_mu)."""
        return self.counts.max(axis=(2, 3))

    def extremes(self, phi_range=None, mu_range=None) -> tuple[int, int]:
        """(fewest, most) peaks over the grid points with φ and μ in the closed ranges given
        (default: all) and over all damping samples."""
        i = self._inside("phi_range", self.phi, phi_range)
        j = self._inside("mu_range", self.mu, mu_range)
        c = self.counts[np.ix_(i, j)]
        return int(c.min()), int(c.max())

    def smallest_mu_with(self, n: int = 2, phi_range=None):
        """Smallest μ of the grid [-] at which some φ (in the closed ``phi_range``, default all)
        and some damping sample give at least ``n`` peaks; None if none does."""
        n = _checks.count("n", n, lo=0)
        i = self._inside("phi_range", self.phi, phi_range)
        hit = np.flatnonzero(np.any(self.counts[i] >= n, axis=(0, 2, 3)))
        return float(self.mu[hit[0]]) if hit.size else None

    @staticmethod
    def _inside(name, values, bounds):
        if bounds is None:
            return np.arange(values.size)
        lo, hi = bounds
        idx = np.flatnonzero((values >= lo) & (values <= hi))
        if idx.size == 0:
            raise ValueError(f"{name} must contain at least one grid point, got {bounds!r}")
        return idx


def peak_map(phi, mu, zeta_D, zeta_B=ZETA_B, zeta_b=ZETA_b, eta=ETA, **search) -> PeakMap:
    """`peak_count` on the grid of every φ × μ × ζ_B × ζ_b given.

    ``phi`` (n_phi,), ``mu`` (n_mu,) [-]; ``zeta_B``, ``zeta_b`` [-] a value or 1-D arrays of
    samples (e.g. the ends of a range); ``zeta_D``, ``eta`` [-] single values; other arguments as
    `peak_count`.
    """
    axes = []
    for name, v in (("phi", phi), ("mu", mu), ("zeta_B", zeta_B), ("zeta_b", zeta_b)):
        if np.ndim(v) > 1:
            raise ValueError(f"{name} must be a number or 1-dimensional, got shape {np.shape(v)}")
        axes.append(_checks.finite_array(name, np.atleast_1d(v)))
    zD = _checks.nonnegative("zeta_D", zeta_D)
    e = _checks.positive("eta", eta)
    ph, m, zB, zb = axes
    counts = peak_count(ph[:, None, None, None], m[None, :, None, None], zD,
                        zB[None, None, :, None], zb[None, None, None, :], e, **search)
    return PeakMap(ph, m, zD, e, zB, zb, float(_peak_search(search)[2]), counts)


@dataclass(frozen=True)
class TwoDof:
    """The 2-DOF model of Section 5 by its parameters (Eqs 13–17, 22), so that no call depends on
    their order: ``TwoDof(phi=1.9, mu=0.1, zeta_D=0.12).resonance()``.

    Attributes: φ ``phi``, μ ``mu``, ζ_D ``zeta_D``, ζ_B ``zeta_B``, ζ_b ``zeta_b``, η ``eta`` [-]
    (defaults: Section 5's ζ_B = 2 %, ζ_b = 0.5 %, η = 1.2), checked as `amplification` does.
    """

    phi: float
    mu: float
    zeta_D: float
    zeta_B: float = ZETA_B
    zeta_b: float = ZETA_b
    eta: float = ETA

    def __post_init__(self):
        _params(0.0, *self._args())

    def _args(self) -> tuple:          # (φ, μ, ζ_D, ζ_B, ζ_b, η): the functions' order
        return self.phi, self.mu, self.zeta_D, self.zeta_B, self.zeta_b, self.eta

    def replace(self, **changes) -> "TwoDof":
        """This model with the parameters ``changes`` (by name) replaced."""
        return replace(self, **changes)

    def amplification(self, Omega):
        """A_B(Ω) [-] (Eq. 19)."""
        return amplification(Omega, *self._args())

    def acceleration(self, Omega):
        """a_B(Ω) [-] (Eq. 21)."""
        return acceleration(Omega, *self._args())

    def resonance(self, quantity: str = "acceleration", Omega_range=(0.2, 3.0)) -> Resonance:
        """The largest peak over Ω: see `resonance`."""
        return resonance(*self._args(), quantity, Omega_range)

    def optimum_zeta_D(self, quantity: str = "acceleration", bounds=(0.0, 1.0)):
        """(ζ_D, Resonance) minimising the resonant peak at this φ, μ, ζ_B, ζ_b, η (this model's
        ζ_D is not used): see `optimum_zeta_D`."""
        return optimum_zeta_D(self.phi, self.mu, self.eta, self.zeta_B, self.zeta_b, quantity,
                              bounds)

    def peak_count(self, **search):
        """Number of peaks of the response over Ω: see `peak_count`."""
        return peak_count(*self._args(), **search)

    @classmethod
    def of(cls, deck, retrofit, kelvin) -> "TwoDof":
        """The 2-DOF model of ``retrofit`` on ``deck`` with Kelvin dampers ``kelvin`` = (G_E [Pa],
        η [-]): φ (Eq. 13), μ (Eq. 15), ζ_D (Eqs 11, 16), the beams' ζ_B and ζ_b."""
        s = TwoDofSystem.of(deck, retrofit, kelvin)
        wB, aux = deck.omega(1), retrofit.auxiliary_beam
        return cls(phi=aux.omega(1) / wB,                                          # Eq. (13)
                   mu=aux.mass_per_length / deck.mass_per_length,                  # Eq. (15)
                   zeta_D=s.C_D / (wB * deck.mass_per_length * deck.length),       # Eq. (16)
                   zeta_B=deck.damping_ratio, zeta_b=aux.damping_ratio, eta=float(kelvin[1]))


@dataclass(frozen=True)
class TwoDofSystem:
    """The physical 2-DOF system of Fig. 4: modal masses [kg], dampings [N s/m] and stiffnesses
    [N/m] of the first modes of deck (B) and auxiliary beam (b), and the Kelvin constants of all
    dampers on mode 1 (Eq. 11; None without a Kelvin pair)."""

    M_B: float
    C_B: float
    K_B: float
    M_b: float
    C_b: float
    K_b: float
    C_D: float | None = None
    K_D: float | None = None

    @classmethod
    def of(cls, deck, retrofit, kelvin=None) -> "TwoDofSystem":
        """The system of ``retrofit`` on ``deck``; ``kelvin`` = (G_E [Pa], η [-]) or None."""
        wB, aux = deck.omega(1), retrofit.auxiliary_beam
        wb = aux.omega(1)
        C_D = K_D = None
        if kelvin is not None:
            C_D = K_D = 0.0
            for d in retrofit.dampers:                                              # Eq. (11)
                c, k = kelvin_constants(kelvin[0], kelvin[1], d.shear_area, d.thickness,
                                        [d.position], deck.length, wB)
                C_D, K_D = C_D + c, K_D + k
        return cls(deck.modal_mass, 2 * deck.damping_ratio * wB * deck.modal_mass,
                   wB ** 2 * deck.modal_mass, aux.modal_mass,
                   2 * aux.damping_ratio * wb * aux.modal_mass, wb ** 2 * aux.modal_mass,
                   C_D, K_D)
