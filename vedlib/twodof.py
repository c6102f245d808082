"""The 2-DOF harmonic model of Section 5: first modes of deck and auxiliary beam, Kelvin dampers.

Dimensionless parameters (Eqs 13–17): Ω = ω_f/ω_B, φ = ω_b/ω_B, μ = m_b/m_B,
ζ_D = C_D/(ω_B m_B L), κ_D = 2 K_D/(ω_B² m_B L) = 2 ζ_D / η (Eq. 22).
All functions broadcast over numpy arrays.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from . import _checks

__all__ = ["amplification", "acceleration", "effective_damping", "equivalent_frequency",
           "kelvin_constants", "supplemental_ratios", "resonance", "Resonance", "optimum_zeta_D",
           "complex_response"]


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


def amplification(Omega, phi, mu, zeta_D, zeta_B=0.02, zeta_b=0.005, eta=1.2):
    """Steady-state modal amplification A_B of the deck (Eq. 19), divided by the static deflection.

    Parameters
    ----------
    Omega : array_like
        Excitation frequency ratio ω_f/ω_B [-] (Eq. 14).
    phi : array_like
        Frequency ratio ω_b/ω_B [-] (Eq. 13), > 0.
    mu : array_like
        Mass ratio m_b/m_B [-] (Eq. 15), > 0.
    zeta_D : array_like
        Supplemental damping ratio C_D/(ω_B m_B L) [-] (Eq. 16), ≥ 0.
    zeta_B, zeta_b : array_like
        Modal damping ratios of deck and auxiliary beam [-], in [0, 1).
    eta : array_like
        Loss factor of the damper material [-], > 0; κ_D = 2 ζ_D/η (Eq. 22).

    Returns
    -------
    ndarray
        A_B [-], broadcast shape of the inputs.
    """
    W, phi, mu, zD, zB, zb, eta = _params(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta)
    kD = 2.0 * zD / eta                                                     # Eq. (22)
    W2 = W * W
    num = (mu * (phi ** 2 - W2) + kD) ** 2 + 4.0 * W2 * (zb * phi * mu + zD) ** 2
    E = (mu * (phi ** 2 - W2) * (1.0 - W2 + kD) + (1.0 - W2) * kD
         - 4.0 * W2 * (zb * phi * mu * (zB + zD) + zD * zB))                # Eq. (20a)
    F = (zb * phi * mu * (1.0 - W2 + kD) + mu * (phi ** 2 - W2) * (zB + zD)
         + zD * (1.0 - W2) + zB * kD)                                       # Eq. (20b)
    den = E * E + 4.0 * W2 * F * F
    # ζ_D = 0 uncouples the beams: Eq. (19) reduces to the deck alone, and is 0/0 at Ω = φ when
    # also ζ_b = 0; use the 1-DOF form there.
    one_dof = 1.0 / np.sqrt((1.0 - W2) ** 2 + 4.0 * W2 * zB * zB)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(zD == 0.0, one_dof, np.sqrt(num / den))             # Eq. (19)


def acceleration(Omega, phi, mu, zeta_D, zeta_B=0.02, zeta_b=0.005, eta=1.2):
    """Dimensionless steady-state deck acceleration a_B = Ω² A_B (Eq. 21); arguments as `amplification`."""
    return np.asarray(Omega, dtype=float) ** 2 * amplification(Omega, phi, mu, zeta_D, zeta_B, zeta_b, eta)


def complex_response(Omega, phi, mu, zeta_D, zeta_B=0.02, zeta_b=0.005, eta=1.2):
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
        A_VED [m²] and h_VED [m] of one damper.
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
    C_D = G_E * eta * S / (w * h) * float(np.sum(np.sin(np.pi * x / L) ** 2))
    return C_D, C_D * w / eta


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


def resonance(phi, mu, zeta_D, zeta_B=0.02, zeta_b=0.005, eta=1.2, quantity="acceleration",
              Omega_range=(0.2, 3.0)):
    """Largest peak over Ω of a_B (``quantity="acceleration"``) or A_B (``"amplification"``).

    A grid of 561 points over ``Omega_range`` brackets the local maxima; the three highest are
    refined by a bounded scalar search to ~1e-10 in Ω. Scalar parameters only.
    """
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


def optimum_zeta_D(phi, mu, eta, zeta_B=0.02, zeta_b=0.005, quantity="acceleration",
                   bounds=(0.0, 1.0)):
    """ζ_D that minimises the resonant peak of a_B (or A_B) over Ω (dotted line of Fig. 10b).

    At φ = 1 the in-phase mode of the two equal-frequency beams has no relative motion, so the
    dampers cannot reach it: beyond a small ζ_D the peak is flat (to 1e-4) and the minimiser may
    return any point of that plateau, up to the upper bound. Read the peak, not ζ_D, there.

    Returns
    -------
    (zeta_D_opt, Resonance)
        The optimum supplemental damping ratio [-] and the resonance it leaves.
    """
    lo, hi = bounds
    res = minimize_scalar(lambda z: resonance(phi, mu, z, zeta_B, zeta_b, eta, quantity).value,
                          bounds=(lo, hi), method="bounded", options={"xatol": 1e-9})
    z = float(res.x)
    return z, resonance(phi, mu, z, zeta_B, zeta_b, eta, quantity)
