"""The rules of a deck-acceleration check, as named choices with their sources.

A check of the peak deck acceleration of a railway bridge under high-speed trains makes three
choices that the paper makes one way (Section 6):

- **modes counted** in the deck acceleration: the paper counts the modes under 30 Hz; the rule
  that secondary sources quote from EN 1990 Annex A2 (A2.4.4.2.1) counts the frequencies up to
  the greatest of 30 Hz, 1.5 times the fundamental frequency and the frequency of the third mode
  (not confirmed in the standard's text); or a number of modes;
- **additional damping** for vehicle–bridge interaction: none (the paper), or the Δζ(L) of
  EN 1991-2 6.4.6.3.1 as a public implementation gives its coefficients, added to the deck's
  damping for spans under 30 m (its conditions of use not confirmed);
- **track**: ballasted (limit 3.5 m/s², the paper's, its ref. [5]) or direct-fastened (5 m/s², as
  secondary sources quote EN 1990 A2; not confirmed).

`Rules` records them; `PAPER` and `EN1990` are the presets (`PRESETS`, `preset`). The
coefficients, limits and the texts they come from are in ``data/rules/en1990.toml`` (read once;
its comments cite each source and say what was and was not confirmed). A run applies the rules
once, at the front door that runs the kernels (`vedlib.dynamics`, `apply`): `Rules.deck`
adds Δζ to the deck's damping (both beams' models read the deck's ζ) and `Rules.options` sets the
modes counted (and so the time step: 1/100 of the period of the highest counted mode, see
`vedlib.modal.modal_setup`). The paper's preset changes nothing: its runs are today's defaults.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

from . import _checks
from ._data import data_path, read_toml
from .beams import Beam
from .constants import CUTOFF_FREQUENCY, MODES_RULES, N_DECK_MODES, RULES_PRESETS, TRACKS

__all__ = ["Rules", "PAPER", "EN1990", "PRESETS", "preset", "MODES_RULES", "TRACKS",
           "additional_damping", "track_limit", "en1990_frequency", "apply", "resolve"]

# MODES_RULES: the named rules for the modes counted (an int N is the third kind: the first N
# modes); TRACKS: those of EN 1990 A2.4.4.2.1 with a limit (both in vedlib.constants, for the
# command line).


@lru_cache(maxsize=1)
def _record() -> dict:
    """``data/rules/en1990.toml``: the limits and the coefficients of Δζ(L) (read once)."""
    return read_toml(data_path("rules", "en1990.toml"))


def track_limit(track: str) -> float:
    """Limit of the peak deck acceleration [m/s²] on ``track``: ballasted 3.5 (the paper, its ref.
    [5]); direct-fastened 5.0 (EN 1990 A2.4.4.2.1 as secondary sources quote it, unconfirmed)."""
    if track not in TRACKS:
        raise ValueError(f"track must be one of {list(TRACKS)}, got {track!r}")
    return float(_record()["track_limits"][track])


def additional_damping(length: float) -> float:
    """Δζ [-] attributed to EN 1991-2 6.4.6.3.1 (Figure 6.15) for a span ``length`` L [m], with
    the coefficients of a public implementation (data/rules/en1990.toml; the standard's text was
    not read).

    Δζ = (a L − b L²) / (1 − c L − d L² + e L³) [%] for L < 30 m, 0 from 30 m on; returned as a
    ratio (percent / 100). The formula's numerator vanishes at L = a/b = 29.2 m and is negative up
    to 30 m; a negative additional damping has no meaning, so vedlib takes Δζ = 0 there (max(0, ·)),
    its own choice.
    """
    L = _checks.positive("length", length, "m")
    c = _record()["interaction_damping"]
    if L >= c["max_span"]:
        return 0.0
    num = c["a"] * L - c["b"] * L ** 2
    den = 1.0 - c["c"] * L - c["d"] * L ** 2 + c["e"] * L ** 3
    return max(0.0, num / den) / 100.0


def en1990_frequency(deck: Beam) -> float:
    """The highest frequency [Hz] counted by the rule secondary sources quote from EN 1990
    A2.4.4.2.1 (unconfirmed): max(30 Hz, 1.5 f1, f3)."""
    m = _record()["modes"]
    return max(float(m["min_frequency"]), float(m["fundamental_factor"]) * deck.frequency(1),
               float(deck.frequency(int(m["mode"]))))


@dataclass(frozen=True)
class Rules:
    """The choices of a deck-acceleration check, each by name.

    Attributes
    ----------
    name : str
        Label printed with every output (a preset's name, or the preset and what was changed).
    modes : {"30 Hz", "en1990"} or int
        Modes counted in the deck acceleration: those under `CUTOFF_FREQUENCY` (30 Hz, the
        paper); those up to max(30 Hz, 1.5 f1, f3) (EN 1990 A2.4.4.2.1 as quoted, unconfirmed); or
        the first N.
    interaction_damping : bool
        Add EN 1991-2's Δζ(L) to the deck's damping (spans under 30 m; `additional_damping`).
    track : {"ballasted", "direct-fastened"}
        The track, whose limit is `limit`.
    """

    name: str = "paper"
    modes: str | int = "30 Hz"
    interaction_damping: bool = False
    track: str = "ballasted"

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty str, got {self.name!r}")
        if isinstance(self.modes, bool) or not (self.modes in MODES_RULES
                                                or isinstance(self.modes, int)):
            raise ValueError(f"modes must be one of {list(MODES_RULES)} or a number of modes "
                             f"(int >= 1), got {self.modes!r}")
        if isinstance(self.modes, int):
            _checks.count("modes", self.modes)
        if not isinstance(self.interaction_damping, bool):
            raise ValueError(f"interaction_damping must be True or False, got "
                             f"{self.interaction_damping!r}")
        track_limit(self.track)                                   # checks the track

    @classmethod
    def of(cls, base: "str | Rules" = "paper", **changes) -> "Rules":
        """The preset ``base`` (a name of `PRESETS` or a `Rules`) with ``changes`` (fields by
        name); the name says what was changed, e.g. ``"en1990, track direct-fastened"``."""
        rules = preset(base) if isinstance(base, str) else base
        if not isinstance(rules, cls):
            raise ValueError(f"base must be a preset name {sorted(PRESETS)} or a Rules, got "
                             f"{type(base).__name__}")
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(cls)} - {"name"})
        if unknown or "name" in changes:
            bad = unknown or ["name"]
            raise TypeError(f"unknown rule(s) {bad}: the rules are modes, interaction_damping, "
                            f"track")
        changed = {k: v for k, v in changes.items() if getattr(rules, k) != v}
        if not changed:
            return rules
        label = ", ".join(f"{k.replace('_', ' ')} {_word(v)}" for k, v in changed.items())
        return dataclasses.replace(rules, name=f"{rules.name}, {label}", **changed)

    @property
    def limit(self) -> float:
        """Limit of the peak deck acceleration [m/s²] of the track (`track_limit`)."""
        return track_limit(self.track)

    @property
    def is_paper(self) -> bool:
        """Whether a run under these rules is the paper's (no option or damping changed)."""
        return self.modes == "30 Hz" and not self.interaction_damping

    def frequency(self, deck: Beam) -> float:
        """The highest frequency [Hz] the rules count on ``deck``: 30 Hz (modes under it),
        max(30 Hz, 1.5 f1, f3) (modes up to it), or f_N (the first N modes)."""
        if self.modes == "30 Hz":
            return CUTOFF_FREQUENCY
        if self.modes == "en1990":
            return en1990_frequency(deck)
        return float(deck.frequency(self.modes))

    def counted_modes(self, deck: Beam) -> int:
        """Modes of ``deck`` counted in the deck acceleration."""
        if self.modes == "30 Hz":
            return deck.modes_below(CUTOFF_FREQUENCY)
        if isinstance(self.modes, int):
            return self.modes
        f_max = en1990_frequency(deck)
        n = int(math.floor(math.sqrt(f_max / deck.frequency(1)))) + 1   # f_n = n² f1
        while deck.frequency(n) > f_max:
            n -= 1
        return n

    def damping(self, deck: Beam) -> float:
        """The deck's damping ratio under the rules [-]: ζ, plus Δζ(L) with the interaction
        damping."""
        return deck.damping_ratio + (additional_damping(deck.length)
                                     if self.interaction_damping else 0.0)

    def deck(self, deck: Beam) -> Beam:
        """``deck`` with the damping of the rules (`damping`); ``deck`` itself without Δζ."""
        if not isinstance(deck, Beam):
            raise ValueError(f"deck must be a vedlib.beams.Beam, got {type(deck).__name__}")
        if not self.interaction_damping:
            return deck
        return dataclasses.replace(deck, damping_ratio=self.damping(deck))

    def options(self, deck: Beam, options: dict, retrofitted: bool = False) -> dict:
        """The run ``options`` with the modes the rules count (unchanged for the 30 Hz rule).

        The counted modes are passed to the solvers as a cut-off just above the highest counted
        frequency (their rule is "under the cut-off"; these rules count "up to" it), and the
        deck modes integrated raised to them if needed (a retrofit integrates `N_DECK_MODES`).
        ``cutoff_frequency`` given beside such rules is refused: two rules for one choice.
        """
        if self.modes == "30 Hz":
            return dict(options)
        if options.get("cutoff_frequency", CUTOFF_FREQUENCY) != CUTOFF_FREQUENCY:
            raise ValueError(f"cutoff_frequency and rules {self.name!r} (modes {self.modes!r}) "
                             f"both choose the modes counted; give one of them, got "
                             f"cutoff_frequency={options['cutoff_frequency']!r}")
        k = self.counted_modes(deck)
        out = dict(options, cutoff_frequency=math.nextafter(float(deck.frequency(k)), math.inf))
        given = options.get("n_modes")
        if given is not None and _checks.count("n_modes", given) < k:
            raise ValueError(f"n_modes must be >= the {k} modes rules {self.name!r} count, got "
                             f"{given!r}")
        if given is None and (not retrofitted or k > N_DECK_MODES):
            out["n_modes"] = k
        return out

    def unconfirmed(self) -> list:
        """The choices of these rules that no public text that can be cited confirms (the
        ``status`` of ``data/rules/en1990.toml``): a run under them is a sensitivity."""
        rec, out = _record(), []
        if self.modes == "en1990" and rec["modes"]["status"] == "unconfirmed":
            out.append("modes up to max(30 Hz, 1.5 f1, f3)")
        if self.interaction_damping and rec["interaction_damping"]["status"] == "unconfirmed":
            out.append("interaction damping")
        if rec["track_limits"][f"status_{self.track}"] == "unconfirmed":
            out.append(f"{self.track} limit {self.limit:g} m/s^2")
        return out

    def describe(self) -> str:
        """One line naming every choice, e.g. for a table's header; the choices no citable text
        confirms are listed as such (see `unconfirmed`)."""
        modes = {"30 Hz": "modes under 30 Hz",
                 "en1990": "modes up to max(30 Hz, 1.5 f1, f3)"}.get(self.modes,
                                                                      f"first {self.modes} modes")
        damping = "EN 1991-2 interaction damping" if self.interaction_damping else \
            "no interaction damping"
        text = f"rules {self.name}: {modes}; {damping}; {self.track} track, limit {self.limit:g} m/s^2"
        doubt = self.unconfirmed()
        return text + (f" (not confirmed in a citable text: {', '.join(doubt)})" if doubt else "")

    def on_deck(self, deck: Beam) -> str:
        """What the rules give on ``deck``: the modes counted up to which frequency, and the
        deck's damping."""
        k = self.counted_modes(deck)
        return (f"on this deck: {k} mode{'s' * (k > 1)} counted, f{k} = "
                f"{deck.frequency(k):.1f} Hz; damping {100 * self.damping(deck):.3f} %")

    def applied(self, deck: Beam) -> str:
        """`describe` followed by `on_deck`."""
        return f"{self.describe()} ({self.on_deck(deck)})"

    def record(self) -> dict:
        """The rules as a flat dict of str, bool and numbers (CSV header, TOML, attributes)."""
        return {"rules": self.name, "rules_modes": str(self.modes),
                "rules_interaction_damping": self.interaction_damping,
                "rules_track": self.track, "rules_limit": self.limit}


def _word(value) -> str:
    return {True: "on", False: "off"}.get(value, str(value)) if isinstance(value, bool) \
        else str(value)


#: The paper's reading of the standards (Section 6): modes under 30 Hz, the deck's damping as
#: given, ballasted track (3.5 m/s²). Its runs are vedlib's defaults, bit for bit.
PAPER = Rules("paper", "30 Hz", False, "ballasted")
#: The rules as secondary sources quote EN 1990 A2.4.4.2.1 and EN 1991-2 6.4.6.3.1 (not read in
#: the standards' texts; data/rules/en1990.toml says what each source confirms):
#: modes up to max(30 Hz, 1.5 f1, f3), Δζ(L) for spans under 30 m, ballasted track.
EN1990 = Rules("en1990", "en1990", True, "ballasted")
#: The presets by name.
PRESETS = {"paper": PAPER, "en1990": EN1990}


def preset(name: str) -> Rules:
    """The preset ``name`` of `PRESETS`."""
    if name not in PRESETS:
        raise ValueError(f"rules must be one of {sorted(PRESETS)}, got {name!r}")
    return PRESETS[name]


def apply(deck: Beam, rules, options: dict, retrofitted: bool = False) -> tuple:
    """(deck, options, rules) of a front-door call: ``rules`` (a `Rules`, a preset's name or None
    for `PAPER`) resolved by `resolve` and applied once, to the deck's damping (`Rules.deck`) and
    the modes counted among the run's ``options`` (`Rules.options`; a new dict)."""
    rules = resolve(rules)
    if rules.is_paper:
        return deck, dict(options), rules
    return rules.deck(deck), rules.options(deck, options, retrofitted), rules


def resolve(rules) -> Rules:
    """``rules`` as a `Rules`: None is `PAPER`, a str a preset's name."""
    if rules is None:
        return PAPER
    if isinstance(rules, str):
        return preset(rules)
    if not isinstance(rules, Rules):
        raise ValueError(f"rules must be a vedlib.rules.Rules or a preset name "
                         f"{sorted(PRESETS)}, got {type(rules).__name__}")
    return rules
