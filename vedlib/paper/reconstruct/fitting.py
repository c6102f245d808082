"""The published numbers as targets, vedlib's prediction of them from a set of unknowns, the
misfit, its least-squares fit and its sensitivities."""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ... import beams, design, dynamics, paper, sections, trains, twodof, ved
from ...beams import Beam
from ...sections import SectionFamily
from ...trains import Train
from ...ved import Material
from .admissible import (THICKNESS_RANGE, admissible_ranges, checked_heights, shape_efficiency,
                         shape_range)
from .unknowns import (PARAMETERS, REDESIGN_PARAMETERS, REFERENCE_HEIGHT, ScaledFamily, Unknowns,
                       build_retrofit)

__all__ = ["Target", "PAPER_TARGETS", "Setting", "paper_setting", "predict", "residuals", "Fit", "fit", "Rules", "Solver",
           "shape_penalties", "elasticities"]


@dataclass(frozen=True)
class Target:
    """One published number and how vedlib computes it.

    Attributes
    ----------
    key : str
        Key of the number in `vedlib.paper.numbers()`.
    kind : {"peak", "below", "height", "zeta_D", "optimum_area"}
        ``peak``: max over speeds of the retrofitted envelope [m/s²] at ``height``, ``temperature``;
        ``below``: the same, published only as an upper bound (residual 0 when under it);
        ``height``: the 2-DOF height for ζ_1-DOF = ``required_damping`` (Fig. 10a) [m];
        ``zeta_D``: the optimum ζ_D at ``height`` (Fig. 10b) [-];
        ``optimum_area``: the total shear area minimising the peak at ``height``, ``temperature``
        [m²] (bounded 1-D search; expensive, off by default in `fit`).
    height : float
        Auxiliary beam height [m] of the design the number belongs to.
    temperature : float
        Damper temperature [°C] (peaks and areas).
    margin : float
        ``below`` only: the fit holds the number under the bound by this relative margin [-], so
        that a penalty sitting on the bound cannot leave it a hair above (reported misfits ignore it).
    """

    key: str
    kind: str
    height: float = REFERENCE_HEIGHT
    temperature: float = 20.0
    margin: float = 0.0

    def __post_init__(self):
        if self.kind not in ("peak", "below", "height", "zeta_D", "optimum_area"):
            raise ValueError(f"kind must be one of 'peak', 'below', 'height', 'zeta_D', "
                             f"'optimum_area', got {self.kind!r}")


#: The published numbers of the retrofit and how each is computed.
PAPER_TARGETS = (
    Target("height", "height"),
    Target("zeta_D", "zeta_D", 1.07),
    Target("h107_peak_0C", "peak", 1.07, 0.0),
    Target("h107_peak_20C", "peak", 1.07, 20.0),
    Target("h107_peak_40C", "peak", 1.07, 40.0),
    Target("h120_peak_0C", "peak", 1.2, 0.0),
    Target("h120_peak_40C_below", "below", 1.2, 40.0, margin=1e-3),
    Target("optimum_area_0C", "optimum_area", 1.2, 0.0),
    Target("optimum_area_20C", "optimum_area", 1.2, 20.0),
)


@dataclass(frozen=True)
class Setting:
    """Everything a prediction needs besides the unknowns (the known inputs of the paper)."""

    deck: Beam
    train: Train
    speeds: np.ndarray
    base_family: SectionFamily
    material: Material
    G_E: float
    eta: float
    required_damping: float
    area_bounds: tuple = (0.005, 0.4)


def paper_setting(speeds=None, base_family: str = "aashto_pci") -> Setting:
    """The known inputs: Vinival (Table 1), HSLM-A2, the Fig. 7 speed grid, the material of Fig. 9,
    the paper's Kelvin constants (G_E, η of Fig. 9) and ζ_1-DOF = 5.5 % (Section 6.1)."""
    P = paper.numbers()
    s = paper.SPEEDS.copy() if speeds is None else np.asarray(speeds, float)
    return Setting(beams.load("vinival"), trains.hslm_a(2), s, sections.load(base_family),
                   ved.load("tsai-lee"), P["G_E"].value, P["eta"].value,
                   P["required_damping"].value)


def predict(unknowns: Unknowns, setting: Setting, targets=PAPER_TARGETS,
            envelopes: dict | None = None) -> dict:
    """vedlib's value of each target for ``unknowns``: a dict key → value (units of the target).

    ``envelopes``: a dict that predictions of one ``setting`` share, {(retrofit, temperature):
    envelope}: a design that two sets of unknowns build alike (the 1.07 m design does not depend
    on the exponent shifts) is then integrated once."""
    fam = ScaledFamily.of(setting.base_family, unknowns)
    deck = setting.deck
    out = {}
    cache = {} if envelopes is None else envelopes

    def envelope(h, T):
        rf = build_retrofit(unknowns, fam, h, setting.material, deck)
        if (rf, T) not in cache:
            cache[rf, T] = dynamics.envelope(deck, setting.train, setting.speeds, retrofit=rf,
                                             temperature=T)
        return cache[rf, T]

    for t in targets:
        if t.kind in ("peak", "below"):
            out[t.key] = float(envelope(t.height, t.temperature).max())
        elif t.kind == "height":
            out[t.key] = _design_height(deck, fam, setting)
        elif t.kind == "zeta_D":
            r = fam.ratios(t.height, deck)
            out[t.key] = twodof.TwoDof(phi=float(r.phi), mu=float(r.mu), zeta_D=0.0,
                                       zeta_B=deck.damping_ratio, zeta_b=fam.damping_ratio,
                                       eta=setting.eta).optimum_zeta_D()[0]
        else:
            rf = build_retrofit(unknowns, fam, t.height, setting.material, deck)
            out[t.key] = design.optimum_area(deck, setting.train, setting.speeds, rf,
                                             t.temperature, bounds=setting.area_bounds,
                                             xtol=2e-3).shear_area
    return out


def _design_height(deck, fam, setting):
    """h [m] of Fig. 10a for ζ_1-DOF = required damping; the end of the family's range when the
    target lies beyond it (so that a fit sees a finite, growing misfit instead of an error)."""
    try:
        return design.height_for_damping(deck, fam, setting.required_damping, setting.eta)[0]
    except ValueError:
        lo, hi = fam.height_range
        z_lo = design.optimum_curve(deck, fam, [lo], setting.eta).zeta_eff[0]
        return lo if z_lo > setting.required_damping else hi


def _references(published: dict | None) -> dict:
    """Reference value of each key: ``published``, or the paper's (`vedlib.paper.numbers`)."""
    if published is None:
        return {k: v.value for k, v in paper.numbers().items()}
    return dict(published)


def _misfit(predicted: dict, t: Target, refs: dict, margin: float = 0.0) -> float:
    """(ours − reference)/reference of ``t``; a ``below`` target counts only above its bound less
    ``margin`` [-]."""
    if t.key not in refs:
        raise ValueError(f"published has no value for target {t.key!r}")
    r = (predicted[t.key] - refs[t.key]) / refs[t.key]
    return max(r + margin, 0.0) if t.kind == "below" else r


def residuals(predicted: dict, targets=PAPER_TARGETS, published: dict | None = None) -> dict:
    """Relative misfit (ours − paper)/paper of each target; a ``below`` target counts only above.

    ``published`` maps keys to reference values (default: the paper's, `vedlib.paper.numbers`).
    """
    refs = _references(published)
    return {t.key: _misfit(predicted, t, refs) for t in targets}


@dataclass(frozen=True)
class Fit:
    """Result of `fit`.

    Attributes
    ----------
    unknowns : Unknowns
        The calibrated unknowns.
    free : tuple of str
        The unknowns that were fitted.
    targets : tuple of Target
        The published numbers fitted.
    predicted, residuals : dict
        vedlib's value and relative misfit of every target of ``targets``.
    cost : float
        Σ r² / 2 over the fitted targets.
    n_evaluations : int
    start : Unknowns
    """

    unknowns: Unknowns
    free: tuple
    targets: tuple
    predicted: dict
    residuals: dict
    cost: float
    n_evaluations: int
    start: Unknowns


def shape_penalties(family: SectionFamily, heights, rule, weight: float = 10.0,
                    margin: float = 1e-3, band=None) -> list:
    """Penalty residuals of the shape rule of `fit` at each height [m] (0 inside the rule).

    ``rule``: ``"families"``: I / (A h²) within `shape_range` (the real families' span at that
    height), held inside by the relative ``margin``; a number: I / (A h²) at least that number
    (1/12: a solid rectangle); None: no rule (an empty list). ``band``: `shape_range` of
    ``heights`` when the caller has it (`fit` reads the families once, not at every evaluation).
    """
    if rule is None:
        return []
    rho = shape_efficiency(family, heights)
    if isinstance(rule, str):
        if rule != "families":
            raise ValueError(f"shape rule must be 'families', a least I/(A h^2) or None, got {rule!r}")
        band = shape_range(heights) if band is None else np.asarray(band, float)
        lo, hi = band[:, 0] * (1 + margin), band[:, 1] * (1 - margin)
        return [weight * (max(0.0, 1.0 - q / a) + max(0.0, q / b - 1.0))
                for q, a, b in zip(rho, lo, hi)]
    return [weight * max(0.0, 1.0 - q / float(rule)) for q in rho]


@dataclass(frozen=True)
class Rules:
    """What a fit holds admissible (see `fit`): ``bounds`` {unknown: (lo, hi)} over the
    defaults, the section's ``shape`` rule and the ``growth_heights`` of its growth rule."""

    bounds: dict | None = None
    shape: object = "families"
    growth_heights: tuple | None = None


@dataclass(frozen=True)
class Solver:
    """The least-squares solver of `fit`: scipy's ``x_scale`` (default "jac"), the relative step
    ``diff_step`` of its forward differences and its ``max_evaluations``."""

    x_scale: object = None
    diff_step: float = 1e-3
    max_evaluations: int = 200


def fit(setting: Setting, start: Unknowns | None = None, free=PARAMETERS,
        targets=tuple(t for t in PAPER_TARGETS if t.kind != "optimum_area"),
        weights: dict | None = None, rules: Rules = Rules(), solver: Solver = Solver(),
        published: dict | None = None) -> Fit:
    """Least-squares fit of the ``free`` unknowns to the published ``targets``.

    Residuals are the relative misfits of `residuals` times ``weights`` (default 1); the unknowns
    stay inside ``rules.bounds`` (default `admissible_ranges` of the base family with its
    ``growth_heights``; the redesign unknowns of `REDESIGN_PARAMETERS` within `THICKNESS_RANGE`
    and the setting's ``area_bounds``), so the result is physically admissible by construction
    and a residual that stays large says that no admissible set reproduces that number together
    with the others. Trust-region reflective least squares (scipy; ``solver``), forward
    differences of relative step ``solver.diff_step``. ``published`` replaces the paper's numbers (e.g. numbers
    synthesised by vedlib itself, to check that the fit recovers known unknowns).

    Beyond the bounds, the section must have a girder's shape: ``rules.shape="families"`` (default)
    holds I / (A h²) within the real families' span (`shape_range`) at every height of
    `checked_heights` (the tabulated heights of the calibrated family); a number is a least
    I / (A h²) at the heights of ``targets`` only (1/12, the rule of the stored ``vinival-rectangle-rule``);
    None lifts the condition (a study beyond admissibility). See `shape_penalties`.
    """
    from scipy.optimize import least_squares
    bounds, shape, growth_heights = rules.bounds, rules.shape, rules.growth_heights
    start = Unknowns() if start is None else start
    free = tuple(free)
    for n in free:
        if n not in PARAMETERS + REDESIGN_PARAMETERS:
            raise ValueError(f"free must name unknowns of {list(PARAMETERS + REDESIGN_PARAMETERS)}, "
                             f"got {n!r}")
    targets = tuple(targets)
    if not targets:
        raise ValueError("targets must hold at least one Target, got none")
    w = {t.key: 1.0 for t in targets} | dict(weights or {})
    b = (admissible_ranges(setting.base_family, heights=growth_heights)
         | {"redesign_thickness": THICKNESS_RANGE, "redesign_shear_area": setting.area_bounds}
         | dict(bounds or {}))
    lo = np.array([b[n][0] for n in free])
    hi = np.array([b[n][1] for n in free])
    x0 = np.clip(start.vector(free), lo, hi)
    count = [0]

    design_heights = sorted({t.height for t in targets})
    if isinstance(shape, str):
        heights = checked_heights(setting.base_family, design_heights)
        band = shape_range(heights) if shape == "families" else None
    else:
        heights, band = design_heights, None
    refs = _references(published)

    def fun(x):
        count[0] += 1
        u = start.with_vector(x, free)
        p = predict(u, setting, targets)
        out = [w[t.key] * _misfit(p, t, refs, t.margin) for t in targets]   # bounds with margin
        out += shape_penalties(ScaledFamily.of(setting.base_family, u), heights, shape, band=band)
        return np.array(out)

    sol = least_squares(fun, x0, bounds=(lo, hi), diff_step=solver.diff_step,
                        max_nfev=solver.max_evaluations, xtol=1e-6, ftol=1e-8,
                        x_scale=solver.x_scale if solver.x_scale is not None else "jac")
    u = start.with_vector(sol.x, free)
    pred = predict(u, setting, targets)
    return Fit(u, free, targets, pred, residuals(pred, targets, published), float(sol.cost),
               count[0], start)


def elasticities(unknowns: Unknowns, setting: Setting, names=PARAMETERS,
                 targets=tuple(t for t in PAPER_TARGETS if t.kind != "optimum_area"),
                 step: float = 0.02) -> dict:
    """Sensitivity of each target to each unknown: ∂ ln(target) / ∂ ln(unknown) [-].

    Central differences of relative step ``step``; for the exponent shifts (which may be 0) the
    derivative is taken per unit shift, ∂ ln(target) / ∂ shift. Returns {(target, unknown): value}.
    """
    out = {}
    envelopes = {}      # shared: the designs that a step leaves alike are integrated once
    for n in names:
        x = float(unknowns.value(n))
        if n.endswith("_shift"):
            lo, hi, dx = x - step * 5, x + step * 5, step * 10
        else:
            lo, hi, dx = x * (1 - step), x * (1 + step), math.log((1 + step) / (1 - step))
        p_lo = predict(dataclasses.replace(unknowns, **{n: lo}), setting, targets, envelopes)
        p_hi = predict(dataclasses.replace(unknowns, **{n: hi}), setting, targets, envelopes)
        for t in targets:
            out[t.key, n] = (math.log(p_hi[t.key]) - math.log(p_lo[t.key])) / dx
    return out
