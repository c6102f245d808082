"""A tuned mass on the deck: its record and Den Hartog's tuning (closed forms, no time integration).

A tuned mass m_t on a spring and a dashpot at the section x [m] of the deck is, for the deck's
first mode, a second degree of freedom on a primary oscillator of modal mass m L/2 (Eq. 10c):
its effective mass ratio is μ = m_t sin²(πx/L) / (m L/2). For an undamped primary under a
harmonic force, Den Hartog's tuning (J. P. Den Hartog, *Mechanical Vibrations*, 4th ed., Dover,
1985, the damped vibration absorber; the fixed points of Hahnkamm, 1932; see J. Dayou, "The
fixed-points theory revisited with new applications", Proc. IMechE Part C, doi
10.1243/09544062JMES1895) is

    f_t / f_1 = 1 / (1 + μ),     c / (2 m_t ω_1) = sqrt(3 μ / (8 (1 + μ)³)),

which in the tuned mass's own damping ratio ζ_t = c / (2 m_t ω_t) is ζ_t = sqrt(3 μ / (8 (1 + μ))).
Every curve of the primary's amplification then passes through two fixed points, of equal height
sqrt(1 + 2/μ) at that tuning, whatever the damping.

This module is the first piece of the tuned-mass device (issue 38): the record and the tuning.
The runs through the front door (`vedlib.dynamics`) are not yet there.
Frequencies in [Hz], masses in [kg], positions in [m].
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _checks
from .beams import Beam

__all__ = ["TunedMass", "DenHartog", "den_hartog", "amplification", "tune"]


@dataclass(frozen=True)
class TunedMass:
    """One tuned mass on the deck.

    Attributes
    ----------
    position : float
        Section x [m] from the left support.
    mass : float
        m_t [kg], > 0.
    frequency : float
        f_t = sqrt(k_t/m_t)/(2π) [Hz], > 0.
    damping_ratio : float
        ζ_t = c_t / (2 m_t ω_t) [-], in [0, 1).
    """

    position: float
    mass: float
    frequency: float
    damping_ratio: float

    def __post_init__(self):
        object.__setattr__(self, "position", _checks.finite("position", self.position, "m"))
        object.__setattr__(self, "mass", _checks.positive("mass", self.mass, "kg"))
        object.__setattr__(self, "frequency",
                           _checks.positive("frequency", self.frequency, "Hz"))
        z = _checks.nonnegative("damping_ratio", self.damping_ratio, "-")
        if z >= 1.0:
            raise ValueError(f"damping_ratio must be < 1 (an underdamped tuned mass), got {z!r}")
        object.__setattr__(self, "damping_ratio", z)

    @property
    def stiffness(self) -> float:
        """k_t = m_t ω_t² [N/m]."""
        return self.mass * (2.0 * math.pi * self.frequency) ** 2

    @property
    def damping(self) -> float:
        """c_t = 2 ζ_t m_t ω_t [N s/m]."""
        return 2.0 * self.damping_ratio * self.mass * 2.0 * math.pi * self.frequency

    def check_deck(self, deck: Beam) -> None:
        """Raise if the tuned mass is not on the span of ``deck``."""
        _on_span(self.position, deck)


def _on_span(x: float, deck: Beam) -> float:
    """``x`` [m] if it is inside the span of ``deck``, else ValueError naming it."""
    if not 0.0 < x < deck.length:
        raise ValueError(f"position must be inside the span (0, {deck.length:g}) m, got {x!r}")
    return x


@dataclass(frozen=True)
class DenHartog:
    """Den Hartog's tuning of a tuned mass of effective mass ratio μ on an undamped primary.

    Attributes
    ----------
    mass_ratio : float
        μ [-].
    frequency_ratio : float
        f_t / f_1 = 1/(1 + μ) [-].
    damping_ratio : float
        The tuned mass's own ζ_t = c/(2 m_t ω_t) = sqrt(3μ/(8(1 + μ))) [-].
    primary_damping_ratio : float
        Den Hartog's c/(2 m_t ω_1) = sqrt(3μ/(8(1 + μ)³)) [-] (the same dashpot).
    fixed_point_amplification : float
        sqrt(1 + 2/μ) [-], the height of both fixed points at this tuning.
    fixed_point_ratios : (float, float)
        Forcing ratios ω/ω_1 of the two fixed points, sqrt((1 ∓ sqrt(μ/(2 + μ)))/(1 + μ)) [-].
    """

    mass_ratio: float
    frequency_ratio: float
    damping_ratio: float
    primary_damping_ratio: float
    fixed_point_amplification: float
    fixed_point_ratios: tuple


def den_hartog(mass_ratio: float) -> DenHartog:
    """Den Hartog's optimum for the effective mass ratio μ = ``mass_ratio`` [-], > 0."""
    mu = _checks.positive("mass_ratio", mass_ratio, "-")
    s = math.sqrt(mu / (2.0 + mu))
    return DenHartog(mu, 1.0 / (1.0 + mu), math.sqrt(3.0 * mu / (8.0 * (1.0 + mu))),
                     math.sqrt(3.0 * mu / (8.0 * (1.0 + mu) ** 3)), math.sqrt(1.0 + 2.0 / mu),
                     (math.sqrt((1.0 - s) / (1.0 + mu)), math.sqrt((1.0 + s) / (1.0 + mu))))


def amplification(mass_ratio: float, frequency_ratio: float, damping_ratio: float,
                  forcing_ratio) -> np.ndarray:
    """|x_1| / (F/k_1) of an undamped primary (mass M, stiffness k_1) with a tuned mass (μ M,
    f_t = ``frequency_ratio`` f_1, own damping ratio ``damping_ratio``) under a harmonic force of
    circular frequency ``forcing_ratio`` ω_1 (array_like) [-]: Den Hartog's closed form

        |x_1|/x_st = sqrt(((f² - g²)² + (2 ζ_t f g)²) /
                          ((g² - 1)(g² - f²) - μ f² g²)² + (2 ζ_t f g)² (g² - 1 + μ g²)²)
    """
    mu = _checks.positive("mass_ratio", mass_ratio, "-")
    f = _checks.positive("frequency_ratio", frequency_ratio, "-")
    z = _checks.nonnegative("damping_ratio", damping_ratio, "-")
    g = _checks.finite_array("forcing_ratio", np.atleast_1d(np.asarray(forcing_ratio, float)))
    if np.any(g < 0):
        raise ValueError(f"forcing_ratio must be >= 0, got {g[g < 0][0]!r}")
    g2, f2, d = g * g, f * f, 2.0 * z * f * g
    num = (f2 - g2) ** 2 + d ** 2
    den = ((g2 - 1.0) * (g2 - f2) - mu * f2 * g2) ** 2 + d ** 2 * (g2 - 1.0 + mu * g2) ** 2
    return np.sqrt(num / den)


def tune(deck: Beam, mass_ratio: float, position: float | None = None) -> TunedMass:
    """The tuned mass of Den Hartog's tuning for the first mode of ``deck`` at ``position`` [m]
    (default midspan): the effective mass ratio ``mass_ratio`` μ [-] of the first modal mass
    m L/2 (Eq. 10c), so m_t = μ (m L/2) / sin²(πx/L), f_t = f_1/(1 + μ), ζ_t of `den_hartog`.
    The deck's own damping is not in the tuning (Den Hartog's primary is undamped)."""
    if not isinstance(deck, Beam):
        raise ValueError(f"deck must be a vedlib.beams.Beam, got {type(deck).__name__}")
    x = _on_span(0.5 * deck.length if position is None
                 else _checks.finite("position", position, "m"), deck)
    opt = den_hartog(mass_ratio)
    phi = math.sin(math.pi * x / deck.length)
    return TunedMass(x, opt.mass_ratio * deck.modal_mass / phi ** 2,
                     opt.frequency_ratio * float(deck.frequency(1)), opt.damping_ratio)
