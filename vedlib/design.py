"""Dimensioning of the retrofit (Section 6): damping requirement, auxiliary beam, dampers.

* `damping_study`, `damping_requirement`: Fig. 8, the bare deck's peak as ζ_B grows and the ζ_B that
  brings it to a target.
* `height_sweep`, `optimum_curve`, `height_for_damping`: Fig. 10, the 2-DOF peak a_B over (h, ζ_D),
  the optimum ζ_D(h) and the effective damping ζ_1-DOF(h) of Eq. (23); the h for a required ζ.
* `damper_area`: the shear area that gives a supplemental ζ_D (Eqs 11, 16 inverted).
* `optimum_area`: the total shear area minimising the worst fractional peak at a temperature
  (Figs 13b–d).
* `dimension`: the paper's iterative procedure, automated, with a report of every iteration.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from . import _checks, rules as rules_mod, twodof, ved
from .beams import Beam
from .chain import ChainCheck, chain_check
from .dynamics import envelope
from .retrofit import Retrofit
from .trains import Train
from .constants import LIMIT_BALLASTED  # [m/s²], ballasted track (the paper, its ref. [5])


__all__ = ["LIMIT_BALLASTED", "damping_study", "damping_requirement", "height_sweep", "optimum_curve", "Procedure",
           "optimum_area", "AreaOptimum",
           "OptimumCurve", "height_for_damping", "damper_area", "dimension", "kelvin_fit", "candidate", "Search",
           "Design", "Iteration", "worst_peak", "worst_peaks", "chain_check", "ChainCheck"]


def damping_study(deck: Beam, train, speeds, damping_ratios, rules=None) -> np.ndarray:
    """Peak over ``speeds`` [m/s] of the bare deck's midspan acceleration [m/s²] per ζ_B (Fig. 8).

    ``rules`` (`vedlib.rules.Rules` or a preset's name; default the paper's): the modes counted.
    Each ζ_B is the deck's whole damping: the rules' interaction damping is not added to it.
    """
    z = np.atleast_1d(np.asarray(damping_ratios, float))
    r = dataclasses.replace(rules_mod.resolve(rules), interaction_damping=False)
    return np.array([envelope(dataclasses.replace(deck, damping_ratio=float(zz)), train, speeds,
                              rules=r).max() for zz in z])


def damping_requirement(deck: Beam, train, speeds, target: float, bracket=(0.0, 0.3),
                        rules=None) -> float:
    """Smallest ζ_B [-] for which the peak over ``speeds`` equals ``target`` [m/s²] (Fig. 8).

    The peak decreases monotonically with ζ_B; root found by Brent's method to 1e-6 in ζ_B.
    ``rules`` as `damping_study`: ζ_B is the deck's whole damping (interaction damping included).
    """
    target = _checks.positive("target", target, "m/s^2")
    f = lambda z: damping_study(deck, train, speeds, [z], rules)[0] - target
    lo, hi = bracket
    if f(lo) <= 0:
        return float(lo)
    if f(hi) > 0:
        raise ValueError(f"target {target} m/s^2 not reached with damping_ratio up to {hi}")
    from scipy.optimize import brentq   # deferred: start-up time
    return float(brentq(f, lo, hi, xtol=1e-6))


def height_sweep(deck: Beam, family, heights, zeta_Ds, eta: float, zeta_b=None,
                 quantity: str = "acceleration") -> np.ndarray:
    """Resonant peak of a_B (or A_B) of the 2-DOF model for each (h, ζ_D) (Fig. 10b).

    Returns an array of shape (len(heights), len(zeta_Ds)) [-]; μ(h), φ(h) from Eq. (24).
    """
    zb = family.damping_ratio if zeta_b is None else zeta_b
    h = np.atleast_1d(np.asarray(heights, float))
    z = np.atleast_1d(np.asarray(zeta_Ds, float))
    r = family.ratios(h, deck)
    out = np.empty((h.size, z.size))
    for i in range(h.size):
        for j in range(z.size):                 # by name: twodof takes φ before μ
            out[i, j] = twodof.resonance(phi=float(r.phi[i]), mu=float(r.mu[i]),
                                         zeta_D=float(z[j]), zeta_B=deck.damping_ratio,
                                         zeta_b=zb, eta=eta, quantity=quantity).value
    return out


@dataclass(frozen=True)
class OptimumCurve:
    """Optimum pairs (h, ζ_D) of Fig. 10b and the effective damping of Fig. 10a.

    Attributes (arrays of the shape of ``heights``)
    ----------
    heights : [m]; mu, phi : Eq. (24) [-]; zeta_D : optimum ζ_D [-]; peak_acceleration : the
    minimised resonant a_B [-]; amplification : resonant A_B at that ζ_D [-]; zeta_eff : Eq. (23) [-].
    """

    heights: np.ndarray
    mu: np.ndarray
    phi: np.ndarray
    zeta_D: np.ndarray
    peak_acceleration: np.ndarray
    amplification: np.ndarray
    zeta_eff: np.ndarray


def optimum_curve(deck: Beam, family, heights, eta: float, zeta_b=None) -> OptimumCurve:
    """For each h: the ζ_D minimising the resonant a_B, and ζ_1-DOF from the resonant A_B (Eq. 23)."""
    zb = family.damping_ratio if zeta_b is None else zeta_b
    h = np.atleast_1d(np.asarray(heights, float))
    mu, phi = family.ratios(h, deck)
    zD, pa, A = (np.empty(h.size) for _ in range(3))
    for i in range(h.size):
        model = twodof.TwoDof(phi=float(phi[i]), mu=float(mu[i]), zeta_D=0.0,
                              zeta_B=deck.damping_ratio, zeta_b=zb, eta=eta)
        zD[i], r = model.optimum_zeta_D()
        pa[i] = r.value
        A[i] = model.replace(zeta_D=zD[i]).resonance("amplification").value
    locks = np.flatnonzero(~(A >= 1.0))
    if locks.size:                    # Eq. (23) has no 1-DOF damping for an amplification < 1
        i = int(locks[0])
        raise ValueError(f"the girder of h = {h[i]:.4g} m locks the deck: its resonant amplification "
                         f"A_R = {A[i]:.3g} < 1 at the optimum zeta_D = {zD[i]:.3g}, where Eq. (23) "
                         f"gives no effective damping")
    return OptimumCurve(h, mu, phi, zD, pa, A, twodof.effective_damping(A))


def height_for_damping(deck: Beam, family, target: float, eta: float, zeta_b=None):
    """(h [m], ζ_D [-]) on the optimum curve whose effective damping ζ_1-DOF equals ``target``."""
    target = _checks.ratio("target", target)
    lo, hi = family.height_range
    f = lambda h: optimum_curve(deck, family, [h], eta, zeta_b).zeta_eff[0] - target
    f_lo, f_hi = f(lo), f(hi)
    if f_lo > 0 or f_hi < 0:
        raise ValueError(f"target {target} is outside the effective damping reachable with h in "
                         f"[{lo}, {hi}] m: zeta_1-DOF {f_lo + target:.4g} at h = {lo:g} m to "
                         f"{f_hi + target:.4g} at h = {hi:g} m (Eq. 23 at the optimum zeta_D)")
    from scipy.optimize import brentq   # deferred: start-up time
    h = brentq(f, lo, hi, xtol=1e-6)
    return float(h), float(optimum_curve(deck, family, [h], eta, zeta_b).zeta_D[0])


def damper_area(deck: Beam, zeta_D: float, G_E: float, eta: float, thickness: float, positions):
    """Total shear area Σ S [m²] of identical dampers at ``positions`` [m] giving ζ_D (Eqs 11, 16)."""
    zeta_D = _checks.nonnegative("zeta_D", zeta_D)
    C1, _ = twodof.kelvin_constants(G_E, eta, 1.0, thickness, positions, deck.length, deck.omega(1))
    n = len(np.atleast_1d(positions))
    C_D = zeta_D * deck.omega(1) * deck.mass_per_length * deck.length        # Eq. (16)
    return float(n * C_D / C1)


def worst_peak(deck: Beam, trains, speeds, retrofit, temperatures, refine: bool = False,
               limit: float | None = None, **options):
    """max over trains, speeds [m/s] of the retrofitted peak [m/s²], per temperature [°C]:
    over the grid's speeds, or with ``refine`` over the whole interval of ``speeds``
    (`vedlib.maxima.maximum`). With ``refine`` and a ``limit`` [m/s²], a temperature at which a
    train already exceeds the limit on the grid is not refined: its value is the grid's worst
    peak, a lower bound of the maximum that decides the check alike (`worst_peaks` says which)."""
    return worst_peaks(deck, trains, speeds, retrofit, temperatures, refine, limit,
                       **options)[0]


def worst_peaks(deck: Beam, trains, speeds, retrofit, temperatures, refine: bool = False,
                limit: float | None = None, **options) -> tuple:
    """`worst_peak` and, per temperature, whether its value is the maximum over the speed
    interval (True) or over the grid's speeds (False): ``(peaks, refined)``."""
    if not refine:
        peaks = np.array([max(envelope(deck, t, speeds, retrofit=retrofit, temperature=float(T),
                                       **options).max() for t in trains) for T in temperatures])
        return peaks, (False,) * len(peaks)
    from .maxima import checked_peak, maximum
    peaks, refined = [], []
    for T in temperatures:
        kw = dict(options, retrofit=retrofit, temperature=float(T))
        if limit is None:
            peaks.append(max(maximum(deck, t, speeds, **kw).acceleration for t in trains))
            refined.append(True)
            continue
        checks = [checked_peak(deck, t, speeds, limit, **kw) for t in trains]
        over = [p for p, r in checks if not r]
        # a train over the limit on the grid decides the temperature: the value is the grid's
        peaks.append(max(over) if over else max(p for p, _ in checks))
        refined.append(not over)
    return np.array(peaks), tuple(refined)


def _stopping_check(deck, trains, speeds, retrofit, proc, first, options):
    """`worst_peaks` at ``proc``'s temperatures, limit and refinement (a `Procedure`) that stops
    at the first temperature over the limit, the temperature of index ``first`` checked first:
    the others get NaN (`Procedure.stop_at_excess`). Whether every value is <= the limit is the
    same as the full check's, and each value it computes is the full check's."""
    temps = proc.temperatures
    peaks, refined = np.full(len(temps), np.nan), [False] * len(temps)
    for i in [first] + [k for k in range(len(temps)) if k != first]:
        p, r = worst_peaks(deck, trains, speeds, retrofit, [temps[i]], proc.refine, proc.limit,
                           **options)
        peaks[i], refined[i] = p[0], r[0]
        if p[0] > proc.limit:
            break
    return peaks, tuple(refined)


@dataclass(frozen=True)
class AreaOptimum:
    """Result of `optimum_area`.

    Attributes
    ----------
    shear_area : float
        Total shear area Σ S [m²] with the lowest worst peak found.
    peak : float
        Worst peak over trains and speeds at that area [m/s²].
    temperature : float
        [°C].
    bounds : (float, float)
        Search interval of Σ S [m²].
    at_lower_bound, at_upper_bound : bool
        The minimum sits on that end of the search interval: the optimum may lie beyond it.
    areas, peaks : ndarray, (n_evaluations,)
        Every area tried [m²] and its worst peak [m/s²], in the order evaluated.
    envelopes : dict
        Train name → peaks [m/s²] per speed at the optimum area.
    extrapolated : bool
        True if the fractional dampers were used outside their material's temperature range
        (`vedlib.ved.Material.temperature_range`).
    """

    shear_area: float
    peak: float
    temperature: float
    bounds: tuple
    at_lower_bound: bool
    at_upper_bound: bool
    areas: np.ndarray
    peaks: np.ndarray
    envelopes: dict = field(default_factory=dict)
    extrapolated: bool = False

    @property
    def evaluations(self) -> int:
        """Number of worst-peak evaluations (envelope sets) the search took."""
        return int(self.areas.size)


def _bounded_minimum(f, lo: float, hi: float, xtol: float):
    """Minimise f on [lo, hi] by bounded Brent (golden section + parabolic steps) to ``xtol``.

    Brent never evaluates the ends; when the minimum found lies within 2 ``xtol`` of an end, f is
    evaluated there and the end is taken if it is no worse (then the flag of that end is set).
    Returns (x, f(x), at_lower, at_upper, xs, fs) with every evaluation in order.
    """
    xs, fs = [], []

    def g(x):
        x = float(x)
        y = float(f(x))
        xs.append(x)
        fs.append(y)
        return y

    from scipy.optimize import minimize_scalar   # deferred: start-up time
    minimize_scalar(g, bounds=(lo, hi), method="bounded", options={"xatol": xtol})
    i = int(np.argmin(fs))                  # the best point evaluated (Brent's result or better)
    x, y = xs[i], fs[i]
    at_lo = at_hi = False
    for end in (lo, hi):
        if abs(x - end) <= 2.0 * xtol:
            y_end = g(end)
            if y_end <= y:
                x, y = end, y_end
                at_lo, at_hi = end == lo, end == hi
    return x, y, at_lo, at_hi, np.array(xs), np.array(fs)


def optimum_area(deck: Beam, trains, speeds, retrofit, temperature: float,
                 bounds=(0.005, 1.0), xtol: float = 1e-3, **options) -> AreaOptimum:
    """Total shear area Σ S [m²] minimising the worst peak over ``trains`` and ``speeds`` (Fig. 13).

    The dampers of ``retrofit`` keep their places, thickness and proportions
    (`Retrofit.with_shear_area`); for each Σ S tried, the peak is the maximum over trains and
    speeds [m/s] of the fractional (or, with ``damper_model="kelvin"``, linear) envelope at
    ``temperature`` [°C] (`worst_peak`). The 1-D search is a bounded Brent minimisation on
    ``bounds`` [m²] to ``xtol`` [m²]. The worst peak is a maximum over a grid of speeds, so it has
    kinks where the governing speed changes; a search that lands on an end of ``bounds`` is
    flagged (``at_lower_bound``, ``at_upper_bound``): widen the bounds.

    Parameters
    ----------
    deck : Beam
    trains : Train or sequence of Train
    speeds : array_like
        [m/s].
    retrofit : vedlib.retrofit.Retrofit
    temperature : float
        [°C].
    bounds : (float, float)
        Search interval (lo, hi) of Σ S [m²], 0 <= lo < hi.
    xtol : float
        Absolute tolerance on Σ S [m²], > 0 and < hi - lo.
    **options
        Passed to `vedlib.dynamics.envelope` (n_modes, dt, damper_model, initial_energy, ...).

    Returns
    -------
    AreaOptimum
    """
    if not isinstance(retrofit, Retrofit):
        raise ValueError(f"retrofit must be a vedlib.retrofit.Retrofit, got {type(retrofit).__name__}")
    trains = [trains] if isinstance(trains, Train) else list(trains)
    if not trains:
        raise ValueError("trains must hold at least one train, got none")
    names = [getattr(t, "name", None) for t in trains]
    if len(set(names)) < len(names):
        raise ValueError(f"trains must have distinct names (they key the envelopes), got {names}")
    T = _checks.finite("temperature", temperature, "degC")
    try:
        lo, hi = bounds
    except (TypeError, ValueError):
        raise ValueError(f"bounds must be a pair (lo, hi) [m^2], got {bounds!r}") from None
    lo = _checks.nonnegative("bounds[0]", lo, "m^2")
    hi = _checks.finite("bounds[1]", hi, "m^2")
    if not hi > lo:
        raise ValueError(f"bounds must have lo < hi [m^2], got {bounds!r}")
    xtol = _checks.positive("xtol", xtol, "m^2")
    if not xtol < hi - lo:
        raise ValueError(f"xtol must be < hi - lo = {hi - lo!r} [m^2], got {xtol!r}")
    envs = {}

    def f(S):                               # the worst peak of `worst_peak`, envelopes kept
        envs[S] = {t.name: envelope(deck, t, speeds, retrofit=retrofit.with_shear_area(S),
                                    temperature=T, **options) for t in trains}
        return max(e.max() for e in envs[S].values())

    S, peak, at_lo, at_hi, xs, fs = _bounded_minimum(f, lo, hi, xtol)
    fractional = options.get("damper_model", "fractional") == "fractional"
    return AreaOptimum(float(S), float(peak), T, (lo, hi), bool(at_lo), bool(at_hi), xs, fs,
                       envs[S], bool(fractional and retrofit.material.extrapolated(T)))


@dataclass(frozen=True)
class Iteration:
    """One candidate of `dimension`: height h [m], total shear area S [m²], peaks per temperature
    [m/s²], accepted or not."""

    height: float
    shear_area: float
    peaks: tuple
    accepted: bool
    #: per temperature, whether the peak is the maximum over the speed interval (a refined
    #: design); False where the grid's speeds already exceeded the limit (not refined)
    refined: tuple = ()


@dataclass(frozen=True)
class Design:
    """Result of `dimension`: the retrofit chosen (or None) and every iteration tried.

    ``extrapolated`` is True if the material was used outside its temperature range
    (`vedlib.ved.Material.temperature_range`) at a checked or the reference temperature.
    ``temperatures`` [°C] are those of each iteration's ``peaks``, ``limit`` [m/s²] the limit
    they were checked against; ``refined`` is True if the peaks are maxima over the speed
    interval (`Procedure.refine`), False if over the grid's speeds.
    """

    retrofit: Retrofit | None
    height: float | None
    shear_area: float | None
    iterations: tuple = field(default_factory=tuple)
    start: tuple = ()
    extrapolated: bool = False
    temperatures: tuple = ()
    limit: float | None = None
    rules: rules_mod.Rules = rules_mod.PAPER
    refined: bool = False

    def report(self, rules: bool = True) -> str:
        """The iterations as a fixed-format table: the worst peak [m/s²] of each candidate at
        each temperature, and whether it meets the limit (the table of ``vedlib design``).

        Under rules other than the paper's the first line names them (``rules=False`` leaves it
        out, for an output that names them itself, as ``vedlib design`` does)."""
        lines = [] if self.rules.is_paper or not rules else [self.rules.describe()]
        if self.start:
            lines.append(f"start (2-DOF, Kelvin): h = {self.start[0]:.3f} m, zeta_D = "
                         f"{self.start[1]:.4f}, S = {self.start[2]:.4f} m^2")
        basis = ("maximum over the speed interval" if self.refined
                 else "over the grid's speeds")
        lines.append(f"worst peak over trains and speeds ({basis}) [m/s^2] at each damper "
                     f"temperature:")
        cols = [f"T={T:g}C" for T in self.temperatures]
        w = max(9, *(len(c) + 2 for c in cols))
        limit = "" if self.limit is None else f"  <= {self.limit:g}"
        lines.append(f"{'h [m]':>7} {'S [m^2]':>8}" + "".join(f"{c:>{w}}" for c in cols) + limit)
        grid_only = False
        for it in self.iterations:
            # refined: a value left on the grid (over the limit there already) is marked *
            cells = [f"{pk:{w}.4f}" if not self.refined
                     else f"{pk:{w - 1}.4f}{' ' if r else '*'}"
                     for pk, r in zip(it.peaks, it.refined or (True,) * len(it.peaks))]
            grid_only = grid_only or any(c.endswith("*") for c in cells)
            lines.append(f"{it.height:7.3f} {it.shear_area:8.4f}" + "".join(cells)
                         + f"  {'yes' if it.accepted else 'no'}")
        if grid_only:
            lines.append("* over the limit on the grid's speeds already, so not refined: the "
                         "maximum over the interval is at least this")
        if self.retrofit is None:
            lines.append("no candidate met the limit")
        else:
            worst = max(self.iterations[-1].peaks)
            margin = ("" if self.limit is None
                      else f": worst peak {worst:.4f} m/s^2, {(self.limit - worst) / self.limit:.1%} "
                           f"under the limit")
            lines.append(f"chosen: h = {self.height:.3f} m, S = {self.shear_area:.4f} m^2"
                         f"{margin}")
        return "\n".join(lines)


@dataclass(frozen=True)
class Search:
    """The candidates of the fractional check of `dimension`: heights from the 2-DOF estimate
    upward in steps of ``height_step`` [m] up to ``max_height`` [m] (default: the top of the
    section family's range), and at each height the shear areas ``area_factors`` × the 2-DOF
    estimate, smallest first."""

    area_factors: tuple = (0.5, 0.75, 1.0, 1.25, 1.5)
    height_step: float = 0.05
    max_height: float | None = None

    def __post_init__(self):
        factors = tuple(float(f) for f in self.area_factors)
        if not factors or any(not (f > 0.0 and math.isfinite(f)) for f in factors):
            raise ValueError(f"area_factors must hold finite values > 0, got {self.area_factors!r}")
        object.__setattr__(self, "area_factors", factors)
        object.__setattr__(self, "height_step",
                           _checks.positive("height_step", self.height_step, "m"))
        if self.max_height is not None:
            object.__setattr__(self, "max_height",
                               _checks.positive("max_height", self.max_height, "m"))


def kelvin_fit(deck: Beam, material, reference_temperature: float = 20.0) -> tuple:
    """(G_E [Pa], η [-]) of step 1 of `dimension`: the Kelvin equivalent of ``material`` at
    ``reference_temperature`` [°C], the deck's f1 and γ = 0.05 (Fig. 9)."""
    ke = ved.kelvin_equivalent(material, reference_temperature, deck.frequency(1), 0.05)
    return ke.storage_modulus, ke.loss_factor


def candidate(deck: Beam, family, base_retrofit, height: float, shear_area: float) -> Retrofit:
    """The retrofit `dimension` tries at girder height ``height`` [m] and total damper shear area
    ``shear_area`` [m²]: ``base_retrofit`` (material, dampers' places and thickness) with the
    auxiliary beam of ``family`` at that height under ``deck``."""
    return dataclasses.replace(base_retrofit, auxiliary_beam=family.beam(height, deck.length),
                               section_height=height,
                               name=f"h={height:.3f}").with_shear_area(shear_area)


@dataclass(frozen=True)
class Procedure:
    """The choices of `dimension` (Sections 6.1–6.3), each of them by name.

    Attributes
    ----------
    temperatures : tuple of float
        Damper temperatures [°C] of the fractional check (default the paper's 0, 20, 40).
    limit : float, optional
        Limit of the worst peak deck acceleration [m/s²] (default: the rules' track limit,
        `LIMIT_BALLASTED` for the paper's).
    required_damping : float
        Effective damping ζ_1-DOF [-] of the 2-DOF estimate (default the paper's 5.5 %).
    kelvin : (float or None, float or None) or None
        Kelvin pair (G_E [Pa], η [-]) of the estimate; None (either or both): fitted to the
        material at ``reference_temperature`` [°C] (default 20).
    search : Search
        The candidates of the fractional check.
    rules : vedlib.rules.Rules or str
        The rules of the check (modes counted, interaction damping, track; default the paper's):
        the 2-DOF estimate takes the deck's damping under them, the fractional runs apply them.
        ``required_damping`` is then the effective damping under these rules (the paper's 5.5 %
        is for its own).
    refine : bool
        Check each candidate on the maximum over the whole interval of the speeds
        (`vedlib.maxima`), not over the grid's points (default False: the grid, as the paper).
    stop_at_excess : bool
        A candidate's check stops at its first temperature over the limit, the one that failed
        the previous candidate first; its other peaks are NaN (default False: every peak of
        every candidate). The design chosen is the same, only the rejected records are shorter.
    """

    temperatures: tuple = (0.0, 20.0, 40.0)
    limit: float | None = None
    required_damping: float = 0.055
    kelvin: tuple | None = None
    reference_temperature: float = 20.0
    search: Search = Search()
    rules: rules_mod.Rules | str = rules_mod.PAPER
    refine: bool = False
    stop_at_excess: bool = False

    def __post_init__(self):
        for name in ("refine", "stop_at_excess"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        object.__setattr__(self, "temperatures", tuple(self.temperatures))
        object.__setattr__(self, "rules", rules_mod.resolve(self.rules))
        limit = self.rules.limit if self.limit is None else self.limit
        object.__setattr__(self, "limit", _checks.positive("limit", limit, "m/s^2"))
        if not isinstance(self.search, Search):
            raise ValueError(f"search must be a vedlib.design.Search, got "
                             f"{type(self.search).__name__}")
        k = self.kelvin
        if k is not None and (np.ndim(k) != 1 or len(k) != 2):
            raise ValueError(f"kelvin must be a pair (G_E [Pa], eta [-]), either may be None, "
                             f"got {k!r}")

    @classmethod
    def split(cls, procedure, options: dict) -> tuple:
        """(``procedure`` (default `Procedure()`) with the fields named in ``options`` replaced,
        the other ``options``): the choices given as keywords beside the run options."""
        names = {f.name for f in dataclasses.fields(cls)}
        mine = {k: v for k, v in options.items() if k in names}
        base = cls() if procedure is None else procedure
        if not isinstance(base, cls):
            raise ValueError(f"procedure must be a vedlib.design.Procedure, got "
                             f"{type(base).__name__}")
        rest = {k: v for k, v in options.items() if k not in names}
        return (dataclasses.replace(base, **mine) if mine else base), rest


def dimension(deck: Beam, trains, speeds, family, base_retrofit, procedure=None,
              **options) -> Design:
    """The paper's dimensioning procedure (Sections 6.1–6.3), automated.

    ``procedure``: a `Procedure` (default: the paper's choices); its fields may also be given as
    keywords (``temperatures=``, ``limit=``, ``required_damping=``, ``kelvin=``,
    ``reference_temperature=``, ``search=``, ``rules=``, ``refine=``, ``stop_at_excess=``),
    which replace them. The other keywords are the run
    options of `vedlib.coupled.RunOptions` (and ``workers``).

    1. Kelvin properties ``kelvin`` = (G_E [Pa], η [-]) of the material at
       ``reference_temperature``, the deck's f1 and γ = 0.05 (Fig. 9), unless given (either may
       be None: fitted).
    2. 2-DOF estimate: h on the optimum curve with ζ_1-DOF = ``required_damping`` (Fig. 10a), its
       optimum ζ_D (Fig. 10b) and the shear area that gives it (Eq. 11) with the dampers of
       ``base_retrofit`` (positions, thickness).
    3. Fractional check over the candidates of ``search`` (`Search`: heights from the estimate
       upward, shear areas as multiples of the estimate, smallest first); accept the first (h, S)
       whose worst peak over ``trains``, ``speeds`` and ``temperatures`` is ≤ ``limit`` [m/s²].
    Returns a `Design` with every iteration.
    """
    proc, options = Procedure.split(procedure, options)
    temperatures, limit, search = proc.temperatures, proc.limit, proc.search
    required_damping, reference_temperature = proc.required_damping, proc.reference_temperature
    rules = proc.rules
    estimated = rules.deck(deck)                    # the 2-DOF estimate's deck damping zeta_B
    options = dict(options, rules=rules)            # applied by the fractional runs
    G_E, eta = (None, None) if proc.kelvin is None else proc.kelvin
    kelvin_fitted = eta is None or G_E is None
    if kelvin_fitted:
        fit = kelvin_fit(deck, base_retrofit.material, reference_temperature)
        G_E = fit[0] if G_E is None else G_E
        eta = fit[1] if eta is None else eta
    h0, zD0 = height_for_damping(estimated, family, required_damping, eta)
    thick = base_retrofit.dampers[0].thickness
    S0 = damper_area(deck, zD0, G_E, eta, thick, base_retrofit.positions)
    iters = []
    fractional = options.get("damper_model", "fractional") == "fractional"
    used = (list(temperatures) if fractional else []) + ([reference_temperature] if kelvin_fitted
                                                          else [])
    extrapolated = any(base_retrofit.material.extrapolated(float(T)) for T in used)
    checked = tuple(float(T) for T in temperatures)
    hi = family.height_range[1] if search.max_height is None else search.max_height
    h = h0
    first = 0                                       # the temperature checked first
    while h <= hi + 1e-12:
        for f in sorted(search.area_factors):
            rf = candidate(deck, family, base_retrofit, h, f * S0)
            if proc.stop_at_excess:
                peaks, refined = _stopping_check(deck, trains, speeds, rf, proc, first, options)
            else:
                peaks, refined = worst_peaks(deck, trains, speeds, rf, temperatures,
                                             proc.refine, limit, **options)
            ok = bool(np.all(peaks <= limit))
            if proc.stop_at_excess and not ok:
                first = int(np.nanargmax(peaks))    # the one that failed: first next time
            iters.append(Iteration(float(h), float(f * S0), tuple(float(p) for p in peaks), ok,
                                   refined))
            if ok:
                return Design(rf, float(h), float(f * S0), tuple(iters), (h0, zD0, S0),
                              extrapolated, checked, float(limit), rules, proc.refine)
        h += search.height_step
    return Design(None, None, None, tuple(iters), (h0, zD0, S0), extrapolated, checked,
                  float(limit), rules, proc.refine)
