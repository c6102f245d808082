"""What an unknown may be: ranges spanned by real girder families and damper layers, and the shape
of a section a structural engineer would accept as a girder."""
from __future__ import annotations

import numpy as np

from ... import sections
from ...sections import SectionFamily
from .unknowns import REFERENCE_HEIGHT, growth_exponents

__all__ = ["REAL_FAMILIES", "MIN_SHAPE_EFFICIENCY", "THICKNESS_RANGE", "DESIGN_HEIGHTS", "AT_BOUND",
           "admissible_ranges", "shape_efficiency", "shape_range", "checked_heights", "at_bound"]

#: Real girder families of ``data/sections/`` whose span of properties defines what is admissible.
REAL_FAMILIES = ("aashto_pci", "ndor_nu", "txdot_tx", "fdot_fib")

#: A solid rectangle's I / (A h²) [-]: every girder and box does better. The shape rule of the
#: stored calibration ``vinival-rectangle-rule`` (``--shape rectangle``), kept to regenerate it.
MIN_SHAPE_EFFICIENCY = 1.0 / 12.0

#: Admissible damper layer thickness [m]: bonded viscoelastic layers of 5-50 mm (building and
#: bridge VEDs; Tsai and Lee's damper, the paper's ref. [23], is of this kind).
THICKNESS_RANGE = (0.005, 0.05)

#: The paper's two designs [m] (Figs 10 and 13a): the reference height and the redesign.
DESIGN_HEIGHTS = (REFERENCE_HEIGHT, 1.2)


#: A value closer to a bound of its admissible range than this fraction of the range's span sits
#: at that bound [-]: the fit holds its penalised rules inside by relative margins of 1e-3 and
#: stops at a tolerance, so a bound it pushes against leaves it a little inside, not on it.
AT_BOUND = 0.02


def at_bound(value: float, bounds, tolerance: float = AT_BOUND) -> str:
    """Which bound of ``bounds`` = (lo, hi) ``value`` sits at: "lower", "upper" or "" (neither),
    "at" meaning within ``tolerance`` times the span hi - lo (a value outside the range counts as
    at the bound it crossed)."""
    lo, hi = (float(b) for b in bounds)
    if not hi > lo:
        raise ValueError(f"bounds must be (lo, hi) with hi > lo, got {tuple(bounds)!r}")
    x, tol = float(value), float(tolerance) * (hi - lo)
    if x - lo <= tol and x - lo <= hi - x:
        return "lower"
    if hi - x <= tol:
        return "upper"
    return ""


def checked_heights(base: SectionFamily, design_heights=DESIGN_HEIGHTS) -> tuple:
    """The heights [m] at which a calibrated family is tabulated and checked: the base family's
    tabulated heights and the design heights, sorted."""
    return tuple(sorted({*map(float, base.heights), *map(float, design_heights)}))


def _covering(families, h0: float, h1: float) -> list:
    """The families whose tabulated range holds [h0, h1]."""
    return [f for f in families if f.height_range[0] <= h0 + 1e-12 and h1 <= f.height_range[1] + 1e-12]


def admissible_ranges(base: SectionFamily, families=REAL_FAMILIES, heights=None,
                      margin: float = 0.15) -> dict:
    """Admissible range of each unknown of `PARAMETERS`, from real girder families.

    The section at the first height (h_ref) may have any area and second moment within the span
    of the real ``families`` (``data/sections/`` names) there, widened by ``margin`` either side.
    Its growth must stay a real family's: on every interval between consecutive ``heights``
    [m] (default `checked_heights`: the base family's tabulated heights and the two designs) the
    exponents d ln A / d ln h and d ln I / d ln h lie within the span of the families that cover
    that interval (no margin). An exponent shift acts on every interval alike, so its range is
    the intersection of the intervals' ranges. Returned as bounds of the scale factors and
    exponent shifts relative to ``base``; thickness: `THICKNESS_RANGE`.

    ``heights=(1.07, 1.2)`` (`DESIGN_HEIGHTS`) checks the growth between the two designs only,
    the rule of the stored calibration ``vinival-rectangle-rule`` (``--growth designs``).
    """
    hs = checked_heights(base) if heights is None else tuple(float(h) for h in heights)
    if len(hs) < 2 or any(b <= a for a, b in zip(hs[:-1], hs[1:])):
        raise ValueError(f"heights must be at least two increasing values [m], got {heights!r}")
    fams = [sections.load(f) for f in families]
    h_ref = REFERENCE_HEIGHT if hs[0] <= REFERENCE_HEIGHT <= hs[-1] else hs[0]
    out = {}
    for i, (name, q) in enumerate((("area", "area"), ("inertia", "second_moment"))):
        vals = [float(getattr(f, q)(h_ref)) for f in _covering(fams, h_ref, h_ref)]
        ref = float(getattr(base, q)(h_ref))
        out[f"{name}_scale"] = ((1 - margin) * min(vals) / ref, (1 + margin) * max(vals) / ref)
        lo, hi = -np.inf, np.inf
        for h0, h1 in zip(hs[:-1], hs[1:]):
            cover = _covering(fams, h0, h1)
            if not cover:
                raise ValueError(f"no family of {list(families)} covers heights {h0:g}-{h1:g} m")
            ps = [growth_exponents(f, h0, h1)[i] for f in cover]
            p0 = growth_exponents(base, h0, h1)[i]
            lo, hi = max(lo, min(ps) - p0), min(hi, max(ps) - p0)
        if lo > hi:
            raise ValueError(f"the families' {name} growth ranges do not overlap over heights {hs}")
        out[f"{name}_exponent_shift"] = (float(lo), float(hi))
    out["thickness"] = THICKNESS_RANGE
    return out


def shape_efficiency(family: SectionFamily, heights) -> np.ndarray:
    """I / (A h²) [-] of one member at each height [m]: 1/12 for a solid rectangle, about 0.11-0.14
    for precast I girders (more for hollow boxes); the bending stiffness a section gets from its
    area at a given depth."""
    h = np.atleast_1d(np.asarray(heights, float))
    return np.asarray(family.second_moment(h) / (family.area(h) * h ** 2), float)


def shape_range(heights, families=REAL_FAMILIES) -> np.ndarray:
    """The span (least, greatest) of I / (A h²) [-] of the real ``families`` at each height [m],
    over the families whose tabulated range holds that height (their own log-log
    interpolation): an array of shape (len(heights), 2). A height no family covers is an error."""
    fams = [sections.load(f) for f in families]
    out = []
    for h in np.atleast_1d(np.asarray(heights, float)):
        cover = _covering(fams, h, h)
        if not cover:
            raise ValueError(f"no family of {list(families)} covers the height {h:g} m")
        rho = [float(shape_efficiency(f, h)[0]) for f in cover]
        out.append((min(rho), max(rho)))
    return np.array(out)
