"""The fractional check that `assess` skips: a girder tried on a deck the 2-DOF estimate rules out.

`assess` follows the paper's procedure: a deck whose damping requirement (Section 6.1) exceeds
what the deepest girder supplies in the 2-DOF model (Eq. 23 at the optimum ζ_D of Fig. 10b), or
whose girder locks it (a resonant amplification below 1, where Eq. 23 has no effective damping),
is reported "no retrofit" without a fractional run. `girder_check` runs it: the girder of height
h (default the deepest of the family) with damper areas ``area_factors`` × the 2-DOF area at h
(Eq. 11), each checked with the fractional dampers over the study's trains, speeds and
temperatures. The trains go in the order of their bare peaks, largest first, and a factor stops
at the first train that exceeds the limit. With ``Study.refine`` the peaks checked are maxima over
the speed interval (`vedlib.maxima`), not over the grid's speeds.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks, design, dynamics, twodof
from ..beams import Beam
from .study import Study, base_retrofit, ruled_out_by_2dof, section_family

__all__ = ["GirderCheck", "girder_check", "ruled_out"]


@dataclass(frozen=True)
class GirderCheck:
    """A girder with a range of damper areas, checked with the fractional dampers.

    Attributes
    ----------
    height : float
        Auxiliary-beam height h [m].
    zeta_D : float
        The 2-DOF optimum ζ_D at h (Fig. 10b) [-].
    shear_area : float
        Total damper shear area Σ S [m²] giving that ζ_D (Eq. 11): the 2-DOF area.
    area_factors : ndarray, (n,)
        The areas tried, as multiples of ``shear_area`` [-].
    peak : ndarray, (n,)
        Worst peak acceleration [m/s²] over the trains checked, the speeds and the temperatures.
    trains_checked : ndarray of int, (n,)
        Trains checked, largest bare peak first, up to the first that exceeds the limit (all
        when none does).
    saved : ndarray of bool, (n,)
        Every train at every speed and temperature within the limit.
    governing : str
        Name of the train of the largest bare peak (checked first).
    """

    height: float
    zeta_D: float
    shear_area: float
    area_factors: np.ndarray
    peak: np.ndarray
    trains_checked: np.ndarray
    saved: np.ndarray
    governing: str

    @property
    def smallest_saving_factor(self) -> float | None:
        """The smallest area factor that saves the deck, or None."""
        ok = self.area_factors[self.saved]
        return float(ok.min()) if ok.size else None


def girder_check(deck: Beam, study: Study, height: float | None = None,
                 area_factors=(1.0, 2.0, 4.0), workers: int = 1) -> GirderCheck:
    """The girder of ``height`` [m] (default the deepest of `section_family`) under ``deck``
    with ``area_factors`` × its 2-DOF damper area, checked with the fractional dampers.

    The material, damper places and thickness are those of `base_retrofit`; the Kelvin fit of
    step 1 of `vedlib.design.dimension` gives η for the 2-DOF optimum. ``workers``: threads of
    each envelope (the same numbers whatever the count).
    """
    if not isinstance(study, Study):
        raise ValueError(f"study must be a vedlib.catalogue.Study, got {type(study).__name__}")
    workers = _checks.count("workers", workers)
    fam = section_family(deck)
    lo, hi = fam.height_range
    h = hi if height is None else _checks.finite("height", height, "m")
    if not lo <= h <= hi:
        raise ValueError(f"height must be within the section family's range [{lo:g}, {hi:g}] m, "
                         f"got {height!r}")
    factors = np.array([_checks.positive("area_factors", f, "-") for f in area_factors])
    if factors.size == 0:
        raise ValueError("area_factors must hold at least one factor, got none")
    base = base_retrofit(deck)
    G_E, eta = design.kelvin_fit(deck, base.material)
    # the optimum zeta_D at h straight from the 2-DOF model (Fig. 10b): design.optimum_curve
    # refuses a girder that locks the deck (no Eq. 23), one of the decks this check is for
    r = fam.ratios(np.array([h]), deck)
    zD, _ = twodof.TwoDof(phi=float(r.phi[0]), mu=float(r.mu[0]), zeta_D=0.0,
                          zeta_B=study.rules.damping(deck), zeta_b=fam.damping_ratio,
                          eta=eta).optimum_zeta_D()
    S = design.damper_area(deck, zD, G_E, eta, base.dampers[0].thickness, base.positions)  # Eq. (11)
    speeds = study.speeds
    bare = dynamics.envelopes(deck, study.trains, speeds, workers=workers, rules=study.rules)
    order = sorted(range(len(study.trains)), key=lambda i: -bare[study.trains[i].name].max())
    opts = {"rules": study.rules} | ({} if study.n_modes is None else {"n_modes": study.n_modes})
    peak, checked = np.empty(factors.size), np.empty(factors.size, dtype=np.int64)
    for k, f in enumerate(factors):
        rf = design.candidate(deck, fam, base, h, f * S)
        worst, n = 0.0, 0
        for i in order:
            worst = max(worst, float(design.worst_peak(deck, [study.trains[i]], speeds, rf,
                                                       study.temperatures, study.refine,
                                                       study.limit, workers=workers,
                                                       **opts).max()))
            n += 1
            if worst > study.limit:
                break
        peak[k], checked[k] = worst, n
    saved = (peak <= study.limit) & (checked == len(study.trains))
    return GirderCheck(float(h), float(zD), float(S), factors, peak, checked, saved,
                       study.trains[order[0]].name)


def ruled_out(ds) -> list:
    """Indices of the decks of a catalogue Dataset that the 2-DOF estimate ruled out (status
    "no retrofit", no fractional check run), the decks for `girder_check`."""
    status = ds["status"].values.astype(str)
    reasons = ds["reason"].values.astype(str)
    return [i for i in range(status.size)
            if status[i] == "no retrofit" and ruled_out_by_2dof(reasons[i])]
