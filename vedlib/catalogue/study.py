"""The study of one deck of the catalogue: the bare screening and the retrofit study.

`assess` runs on a worker (a thread or a dask process): it takes a deck and a `Study`, both
frozen records that pickle, and returns a `DeckResult`. Its envelopes run on ``workers`` threads
(default 1); an envelope's numbers do not depend on the threads, so neither do a deck's.
"""
from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np

from .. import (_checks, design, dynamics, maxima, retrofit, rules as rules_mod, sections,
               signature as signature_mod, trains as trains_mod)
from ..beams import Beam
from .decks import constants

__all__ = ["Study", "DeckResult", "assess", "default_trains", "base_retrofit", "section_family",
           "design_retrofit", "ruled_out_by_2dof", "MIN_SPEED", "LIMIT_BALLASTED"]

#: Lowest speed of the default range [m/s] (144 km/h, the paper's sweep starts there).
MIN_SPEED = 40.0
#: Limit of the peak deck acceleration [m/s²], ballasted track (EN 1990 Annex A2, A2.4.4.2.1).
LIMIT_BALLASTED = design.LIMIT_BALLASTED      # [m/s²], the one source in vedlib.design


def default_trains() -> tuple:
    """HSLM-A1..A10 (EN 1991-2 Annex E) and the real trains of ``data/trains``."""
    return tuple([trains_mod.hslm_a(k) for k in range(1, 11)] + trains_mod.real_trains())


@dataclass(frozen=True)
class Study:
    """What is computed for each deck.

    Attributes
    ----------
    line_speed : float
        Line speed [m/s], > 0: the speeds run from `MIN_SPEED` (144 km/h) to 1.2 × line_speed
        (EN 1991-2 6.4.6.2: up to 1.2 × the maximum line speed).
    speed_step : float
        Step of the speeds [m/s], > 0 (default 1 m/s, the paper's).
    trains : tuple of Train
        Default `default_trains`.
    limit : float, optional
        Limit of the peak deck acceleration [m/s²] (default: the rules' track limit, 3.5 m/s²
        for the paper's ballasted track).
    temperatures : tuple of float
        Damper temperatures [°C] of the retrofit check.
    search : vedlib.design.Search
        The candidates of the fractional check.
    screen_only : bool
        Only the bare screening.
    design_trains : int, optional
        The design checks first this many trains, those of the largest bare peaks (default: every
        train); the retrofitted peaks are then computed for every train, and a train that exceeds
        the limit joins the checked ones and the design is redone (so a "retrofit" keeps every
        train under the limit).
    n_modes : int, optional
        Deck modes of the retrofitted runs (default `vedlib.coupled.N_DECK_MODES`).
    rules : vedlib.rules.Rules or str
        The rules of every check (modes counted, interaction damping, track; default the
        paper's): the bare screening, the damping requirement (then the deck's whole damping),
        the 2-DOF estimate (the deck's damping under the rules) and the fractional runs.
    screen : {None, "lir", "der"}
        Clear decks without time integration: a deck whose largest estimate E of
        `vedlib.signature` (the first mode, every train and speed) has ``screen_margin`` x E
        <= limit is "within limit" (its bare peaks NaN, its reason naming the screen); the
        others are studied as without it. The paper's rules only.
    screen_margin : float, optional
        The margin of the screen, >= 1 (default: ``data/catalogue/screen.toml``, fitted so that
        the screen clears no deck over the limit on the grids that file names).
    refine : bool
        Every peak checked (bare, the design's candidates, the retrofitted peaks) is the
        maximum over the whole speed interval (`vedlib.maxima`), not over the grid's speeds
        (default False); the damping requirement stays on the grid.
    """

    line_speed: float
    speed_step: float = 1.0
    trains: tuple = dataclasses.field(default_factory=default_trains)
    limit: float | None = None
    temperatures: tuple = (0.0, 20.0, 40.0)
    search: design.Search = design.Search()
    screen_only: bool = False
    design_trains: int | None = None
    n_modes: int | None = None
    rules: rules_mod.Rules | str = rules_mod.PAPER
    screen: str | None = None
    screen_margin: float | None = None
    refine: bool = False

    def __post_init__(self):
        if not isinstance(self.refine, bool):
            raise ValueError(f"refine must be True or False, got {self.refine!r}")
        v = _checks.positive("line_speed", self.line_speed, "m/s")
        if not 1.2 * v >= MIN_SPEED:
            raise ValueError(f"line_speed must be >= {MIN_SPEED / 1.2:.4g} m/s (1.2 x line_speed "
                             f"reaches the lowest speed {MIN_SPEED:g} m/s = 144 km/h), got "
                             f"{self.line_speed!r}")
        object.__setattr__(self, "line_speed", v)
        object.__setattr__(self, "speed_step", _checks.positive("speed_step", self.speed_step, "m/s"))
        ts = tuple(self.trains)
        if not ts:
            raise ValueError("trains must hold at least one train, got none")
        names = [t.name for t in ts]
        if len(set(names)) < len(names):
            raise ValueError(f"trains must have distinct names, got {names}")
        object.__setattr__(self, "trains", ts)
        object.__setattr__(self, "rules", rules_mod.resolve(self.rules))
        limit = self.rules.limit if self.limit is None else self.limit
        object.__setattr__(self, "limit", _checks.positive("limit", limit, "m/s^2"))
        temps = tuple(_checks.finite("temperatures", T, "degC") for T in self.temperatures)
        if not temps:
            raise ValueError("temperatures must hold at least one temperature [degC], got none")
        object.__setattr__(self, "temperatures", temps)
        if not isinstance(self.search, design.Search):
            raise ValueError(f"search must be a vedlib.design.Search, got {type(self.search).__name__}")
        if self.design_trains is not None:
            object.__setattr__(self, "design_trains", _checks.count("design_trains", self.design_trains))
        if self.n_modes is not None:
            object.__setattr__(self, "n_modes", _checks.count("n_modes", self.n_modes))
        self._check_screen()

    def _check_screen(self) -> None:
        if self.screen is None:
            if self.screen_margin is not None:
                raise ValueError(f"screen_margin applies only with a screen, got "
                                 f"{self.screen_margin!r} with screen=None")
            return
        if self.screen not in signature_mod.METHODS:
            raise ValueError(f"screen must be None or one of {list(signature_mod.METHODS)}, got "
                             f"{self.screen!r}")
        if not self.rules.is_paper:
            raise ValueError(f"screen is fitted under the paper's rules only "
                             f"(data/catalogue/screen.toml), got rules {self.rules.name!r}")
        margin = (constants()["screen"]["margins"][self.screen] if self.screen_margin is None
                  else self.screen_margin)
        margin = _checks.finite("screen_margin", margin)
        if margin < 1:
            raise ValueError(f"screen_margin must be >= 1 (an estimate is no bound), got "
                             f"{margin!r}")
        object.__setattr__(self, "screen_margin", margin)

    @property
    def speeds(self) -> np.ndarray:
        """Speeds [m/s]: MIN_SPEED, MIN_SPEED + step, ... and 1.2 × line_speed itself.

        The interval of the check ends at 1.2 × line_speed: where the steps do not land on it,
        it is the last speed (a shorter last step), so that the maxima cover the whole interval.
        """
        top = 1.2 * self.line_speed
        n = int(np.floor((top - MIN_SPEED) / self.speed_step + 1e-9)) + 1
        v = MIN_SPEED + self.speed_step * np.arange(n)
        if top - v[-1] > 1e-9 * top:
            v = np.append(v, top)
        return v

    @property
    def train_names(self) -> tuple:
        return tuple(t.name for t in self.trains)


@dataclass(frozen=True)
class DeckResult:
    """The study of one deck.

    Attributes
    ----------
    bare_peak : ndarray, (n_trains,)
        Peak midspan acceleration of the bare deck over the speeds [m/s²], per train.
    bare_speed : ndarray, (n_trains,)
        The speed of that peak [m/s].
    status : str
        "within limit", "screened" (exceeds; screening only), "retrofit" (a design met the
        limit) or "no retrofit".
    reason : str
        Why no retrofit was found, or "".
    required_damping : float
        ζ of the damping requirement (Section 6.1) [-], NaN if not computed.
    height, shear_area : float
        The design: auxiliary-beam height h [m] and total damper shear area Σ S [m²] (NaN when
        none).
    members : int
        Girders of the auxiliary beam (0 when not computed).
    thickness : float
        Damper thickness [m] (NaN when none).
    retrofit_peak : ndarray, (n_trains, n_temperatures)
        Peak acceleration of the retrofitted deck [m/s²] (NaN when no design).
    iterations : int
        Candidates checked by the fractional design.
    """

    bare_peak: np.ndarray
    bare_speed: np.ndarray
    status: str
    reason: str = ""
    required_damping: float = float("nan")
    height: float = float("nan")
    shear_area: float = float("nan")
    members: int = 0
    thickness: float = float("nan")
    retrofit_peak: np.ndarray | None = None
    iterations: int = 0


@functools.cache
def _base() -> retrofit.Retrofit:
    return retrofit.load(constants()["decks"]["retrofit"]["base"])


def section_family(deck: Beam) -> sections.SectionFamily:
    """The auxiliary girders for ``deck``: the family of ``data/catalogue/decks.toml``, two
    members per Vinival deck mass (n = 2 max(1, round(m / 9754)); assumption, see that file)."""
    r = constants()["decks"]
    fam = sections.load(r["retrofit"]["section_family"])
    ratio = deck.mass_per_length / r["masses"]["reference_mass"]
    return dataclasses.replace(fam, n_members=r["retrofit"]["reference_members"] * max(1, round(ratio)))


def base_retrofit(deck: Beam) -> retrofit.Retrofit:
    """The base retrofit of `vedlib.design.dimension` for ``deck``: the material and damper
    thickness of the base record, one damper at the fraction ``damper_position`` of the span
    (midspan), the auxiliary beam of `section_family` at its lowest height."""
    base = _base()
    fam = section_family(deck)
    x = constants()["decks"]["retrofit"]["damper_position"] * deck.length
    damper = retrofit.Damper(position=x, shear_area=base.total_shear_area,
                             thickness=base.dampers[0].thickness)
    h = fam.height_range[0]
    return retrofit.Retrofit(fam.beam(h, deck.length), base.material, (damper,),
                             name=f"catalogue base for {deck.name}", section_height=h,
                             notes="scaled as data/catalogue/decks.toml says")


def design_retrofit(deck: Beam, height: float, shear_area: float) -> retrofit.Retrofit:
    """The retrofit of height h [m] and total shear area Σ S [m²] for ``deck``: the candidate
    `vedlib.design.dimension` tries there (`vedlib.design.candidate`), e.g. from a stored design."""
    return design.candidate(deck, section_family(deck), base_retrofit(deck), height, shear_area)


# The reasons of `assess` for a deck the 2-DOF estimate rules out (no fractional run): the girder
# locks the deck or the procedure fails there, or the requirement is beyond the deepest girder.
_TWO_DOF = "2-DOF estimate: "
_BEYOND = " of the deepest girder (h = "


def ruled_out_by_2dof(reason: str) -> bool:
    """True for a reason of `assess` that stopped at the 2-DOF estimate (Section 6.2), before
    any fractional check: `vedlib.catalogue.girder_check` runs that check."""
    return reason.startswith(_TWO_DOF) or _BEYOND in reason


def _distinct(a: float, b: float) -> tuple:
    """``a`` and ``b`` printed with 4 decimals, or with as many more (up to 12) as make the two
    texts differ."""
    for d in range(4, 13):
        x, y = f"{a:.{d}f}", f"{b:.{d}f}"
        if x != y:
            break
    return x, y


def assess(deck: Beam, study: Study, workers: int = 1) -> DeckResult:
    """The study of one deck: bare screening, then (if it exceeds the limit and not
    ``screen_only``) the damping requirement, the automated design and the retrofitted peaks.

    ``workers``: threads of each envelope's speeds (>= 1; the same numbers whatever the count).
    """
    workers = _checks.count("workers", workers)
    speeds = study.speeds
    nan_rf = np.full((len(study.trains), len(study.temperatures)), np.nan)
    if study.screen is not None:
        e = signature_mod.estimates([deck], study.trains, speeds, method=study.screen).max()
        if study.screen_margin * e <= study.limit:
            nan_k = np.full(len(study.trains), np.nan)
            return DeckResult(nan_k, nan_k, "within limit",
                              f"cleared by the {study.screen.upper()} screen: "
                              f"{study.screen_margin:g} x {e:.4f} <= {study.limit:g} m/s^2",
                              retrofit_peak=nan_rf)
    if study.refine:
        mx = maxima.maxima(deck, study.trains, speeds, workers=workers, rules=study.rules)
        bare = np.array([mx[n].acceleration for n in study.train_names])
        vmax = np.array([mx[n].speed for n in study.train_names])
    else:
        env = dynamics.envelopes(deck, study.trains, speeds, workers=workers, rules=study.rules)
        bare = np.array([env[n].max() for n in study.train_names])
        vmax = np.array([speeds[int(np.argmax(env[n]))] for n in study.train_names])
    if bare.max() <= study.limit:
        return DeckResult(bare, vmax, "within limit", retrofit_peak=nan_rf)
    if study.screen_only:
        return DeckResult(bare, vmax, "screened", retrofit_peak=nan_rf)
    r = constants()["decks"]["retrofit"]
    order = np.argsort(-bare, kind="stable")
    governing = study.trains[int(order[0])]
    fam = section_family(deck)
    base = base_retrofit(deck)
    common = dict(members=fam.n_members, thickness=base.dampers[0].thickness, retrofit_peak=nan_rf)
    try:                                                    # Section 6.1, Fig. 8
        zeta = design.damping_requirement(deck, governing, speeds, r["target_fraction"] * study.limit,
                                          bracket=(study.rules.damping(deck),
                                                   r["max_required_damping"]),
                                          rules=study.rules)
    except ValueError:
        return DeckResult(bare, vmax, "no retrofit",
                          f"damping requirement: {governing.name} stays over "
                          f"{r['target_fraction'] * study.limit:.3g} m/s^2 with a damping ratio up "
                          f"to {r['max_required_damping']:g}", **common)
    # the smallest girder may already give more than the requirement: start the design there
    kelvin = design.kelvin_fit(deck, base.material)          # step 1 of design.dimension, once
    lo, hi = fam.height_range
    try:
        z_lo, z_hi = design.optimum_curve(study.rules.deck(deck), fam, [lo, hi],
                                          kelvin[1]).zeta_eff
    except ValueError as exc:               # e.g. a girder that locks the deck (A_R < 1)
        return DeckResult(bare, vmax, "no retrofit", f"{_TWO_DOF}{exc}", zeta, **common)
    if zeta > z_hi:
        a, b = _distinct(zeta, z_hi)
        return DeckResult(bare, vmax, "no retrofit",
                          f"damping requirement {a} beyond the {b}{_BEYOND}{hi:g} m, "
                          "2-DOF)", zeta, **common)
    target = max(zeta, z_lo * (1.0 + 1e-9))
    k = len(study.trains) if study.design_trains is None else study.design_trains
    checked = sorted(int(i) for i in order[:k])
    opts = {} if study.n_modes is None else {"n_modes": study.n_modes}
    tried = 0
    top = fam.height_range[1] if study.search.max_height is None else study.search.max_height
    while True:
        # design for the trains checked (Sections 6.2-6.3); a train left out that then exceeds
        # the limit joins them and the design is redone
        try:
            d = design.dimension(deck, [study.trains[i] for i in checked], speeds, fam, base,
                                 temperatures=study.temperatures, limit=study.limit,
                                 required_damping=target, search=study.search,
                                 kelvin=kelvin, workers=workers, rules=study.rules,
                                 refine=study.refine, stop_at_excess=True, **opts)
        except ValueError as exc:
            return DeckResult(bare, vmax, "no retrofit", f"{_TWO_DOF}{exc}", zeta,
                              iterations=tried, **common)
        tried += len(d.iterations)
        if d.retrofit is None:
            return DeckResult(bare, vmax, "no retrofit",
                              f"no candidate of h {d.start[0]:.3f}-{top:.3f} m met the limit "
                              f"({tried} tried)", zeta, iterations=tried, **common)
        rf = d.retrofit
        # per train, its worst peak at each temperature (refined as design.worst_peak says)
        peaks = np.array([design.worst_peak(deck, [t], speeds, rf, study.temperatures,
                                            study.refine, study.limit, workers=workers,
                                            rules=study.rules, **opts)
                          for t in study.trains])
        over = [i for i in range(len(study.trains)) if peaks[i].max() > study.limit]
        if not over:
            return DeckResult(bare, vmax, "retrofit", "", zeta, d.height, d.shear_area,
                              fam.n_members, common["thickness"], peaks, tried)
        checked = sorted(set(checked) | set(over))

