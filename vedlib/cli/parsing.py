"""What the commands of `vedlib.cli` share: the parser, its errors, the checks of ranges, options
and output files, and the library defaults the help texts quote.

Standard library only, as every module of `vedlib.cli` at import time.
"""
from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import textwrap
from pathlib import Path

from .. import constants

__all__ = ["parse_range", "KMH", "LIMIT_BALLASTED", "LIMIT_HELP", "DEFAULT_SPEEDS", "EPILOG", "Formatter",
           "UsageError", "Parser", "number", "parse_speeds", "parse_omega", "parse_temperatures",
           "Temperatures", "check_run", "check_output", "positive_int", "rules_of", "rules_line",
           "add_rules", "counted_modes", "need_matplotlib", "png_axes", "add_trains",
           "finite_float", "load_trains", "add_command",
           "add_bridge_train_speeds", "add_temperatures", "add_refine"]

#: One km/h in m/s.
KMH = 1.0 / 3.6
LIMIT_HELP = ("limit of the peak deck acceleration [m/s^2] (default: the limit of the rules' "
              "track, see --track: 3.5 for ballasted track, EN 1990 Annex A2, A2.4.4.2.1; 5 "
              "for direct-fastened track); a limit given here replaces it")
#: Default speed range [km/h] (the paper's sweep, 40 to 85 m/s in 1 m/s steps), as START:STOP:STEP.
DEFAULT_SPEEDS = ":".join(f"{x:g}" for x in constants.SPEED_GRID_KMH)

EPILOG = ("Units: speeds [km/h] on the command line, converted to m/s; accelerations [m/s^2]; "
          "lengths [m]; temperatures [degC]. User mistakes exit with status 2 and one line "
          "'vedlib: error: ...' on stderr.")


class Formatter(argparse.RawDescriptionHelpFormatter):
    """Help with the default of every option that has one (not None, not a flag)."""

    def _get_help_string(self, action):
        h = action.help or ""
        if action.default not in (None, False, argparse.SUPPRESS) and "%(default)" not in h \
                and action.option_strings:
            h += " (default: %(default)s)"
        return h


class UsageError(ValueError):
    """A mistake on the command line (argparse's own errors, bad ranges, option conflicts)."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are raised, so that `main` prints them as one line."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # "-3:4:1" or "-5" is a (wrong or negative) value, not an option: no option starts with
        # a digit, so let such strings through to the checks, which name the rule broken.
        self._negative_number_matcher = re.compile(r"^-\d[\d.:,eE+-]*$|^-\.\d")

    def error(self, message: str):  # noqa: D401 - argparse API
        raise UsageError(f"{self.prog}: {message}")


# --------------------------------------------------------------------------------------------
# Values of options
# --------------------------------------------------------------------------------------------

def number(name: str, text: str) -> float:
    """``text`` as a finite number, or a `UsageError` naming the option ``name``."""
    try:
        v = float(text)
    except ValueError:
        raise UsageError(f"{name}: expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise UsageError(f"{name}: expected a finite number, got {text!r}")
    return v


def parse_range(text: str, name: str, unit: str, what: str, most: int) -> list:
    """Values [unit] from ``START:STOP:STEP`` (STOP included) or a comma list, each > 0 and
    finite; at most ``most`` of them (``what``: their name in the messages)."""
    text = text.strip()
    form = f"{name} must be START:STOP:STEP [{unit}] or a comma list, got {text!r}"
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise UsageError(form)
        start, stop, step = (number(name, p) for p in parts)
        if start <= 0:
            raise UsageError(f"{name}: START must be > 0 [{unit}], got {start!r}")
        if step <= 0:
            raise UsageError(f"{name}: STEP must be > 0 [{unit}], got {step!r}")
        if stop < start:
            raise UsageError(f"{name}: STOP must be >= START [{unit}], got {stop!r} < {start!r}")
        n = int(math.floor((stop - start) / step + 1e-9)) + 1
        if n > most:
            raise UsageError(f"{name}: at most {most} {what}, got {n}")
        return [start + step * k for k in range(n)]
    if not text:
        raise UsageError(form)
    values = [number(name, p) for p in text.split(",")]
    for v in values:
        if not v > 0:
            raise UsageError(f"{name}: every {what[:-1]} must be > 0 [{unit}], got {v!r}")
    return values


def parse_speeds(text: str, name: str = "--speeds"):
    """Speeds [km/h] from ``START:STOP:STEP`` (STOP included) or a comma list ``V1,V2,...``.

    Returns the speeds in km/h, a numpy array of shape (n,); each must be > 0 and finite.
    """
    import numpy as np

    return np.array(parse_range(text, name, "km/h", "speeds", 100000))


def parse_omega(text: str, name: str = "--omega"):
    """Frequency ratios Ω [-] from ``START:STOP:N`` (N points, both ends included), shape (N,)."""
    import numpy as np

    parts = text.strip().split(":")
    if len(parts) != 3:
        raise UsageError(f"{name} must be START:STOP:N, got {text!r}")
    start, stop = number(name, parts[0]), number(name, parts[1])
    try:
        n = int(parts[2])
    except ValueError:
        raise UsageError(f"{name}: N must be an integer >= 2, got {parts[2]!r}") from None
    if n < 2:
        raise UsageError(f"{name}: N must be an integer >= 2, got {n}")
    if not 0 < start < stop:
        raise UsageError(f"{name}: need 0 < START < STOP, got START={start!r}, STOP={stop!r}")
    return np.linspace(start, stop, n)


def parse_temperatures(text: str, name: str = "--temperatures") -> list[float]:
    """Temperatures [°C] from a comma list ``0,20,40``."""
    parts = [p for p in text.split(",") if p.strip()]
    if not parts:
        raise UsageError(f"{name} must be a comma list of temperatures [degC], got {text!r}")
    return [number(name, p) for p in parts]


class Temperatures(argparse.Action):
    """``--temperatures 0,20,40``; repeated (or as ``--temperature T``) the lists add up."""

    def __call__(self, parser, namespace, values, option_string=None):
        got = list(getattr(namespace, self.dest, None) or [])
        setattr(namespace, self.dest, got + parse_temperatures(values, option_string or self.dest))


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {v}")
    return v


def finite_float(text: str) -> float:
    """argparse type: a finite number."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


# --------------------------------------------------------------------------------------------
# Checks before any computation, so that a mistake costs no time
# --------------------------------------------------------------------------------------------

def check_run(args) -> tuple:
    """(speeds [km/h], limit [m/s^2], rules) of a run over trains and speeds, ``--speeds``,
    ``--modes``, ``--limit`` and the rules' options checked in this order; the limit defaults to
    the rules' track limit."""
    speeds_kmh = parse_speeds(args.speeds)
    if args.modes is not None and args.modes < 1:
        raise UsageError(f"--modes must be an integer >= 1, got {args.modes}")
    if args.limit is not None and not args.limit > 0:
        raise UsageError(f"--limit must be > 0 [m/s^2], got {args.limit!r}")
    rules = rules_of(args)
    return speeds_kmh, rules.limit if args.limit is None else args.limit, rules


def rules_of(args):
    """The `vedlib.rules.Rules` of ``--rules`` with the overrides ``--counted-modes``,
    ``--interaction-damping`` and ``--track``."""
    from .. import rules
    changes = {}
    if args.counted_modes is not None:
        changes["modes"] = args.counted_modes
    if args.interaction_damping is not None:
        changes["interaction_damping"] = args.interaction_damping == "on"
    if args.track is not None:
        changes["track"] = args.track
    return rules.Rules.of(args.rules, **changes)


def rules_line(rules, limit: float) -> str:
    """The line an output prints to name its rules, and the limit if ``--limit`` replaced the
    rules' own."""
    text = rules.describe()
    if limit != rules.limit:
        text += f"; limit {limit:g} m/s^2 given by --limit (the rules': {rules.limit:g})"
    return text


def check_output(option: str, path: str, suffix: str | None = None) -> Path:
    """An output file of ``option``: checked before any computation, so a mistake costs no time."""
    p = Path(path)
    if suffix is not None and p.suffix != suffix:
        raise UsageError(f"{option} must name a {suffix} file, got {path!r}")
    if p.is_dir():
        raise UsageError(f"{option} must name a file, got the folder {path!r}")
    parent = p.parent
    if not parent.is_dir():
        raise UsageError(f"{option}: the folder {str(parent)!r} of {path!r} does not exist")
    if not os.access(parent, os.W_OK):
        raise UsageError(f"{option}: the folder {str(parent)!r} of {path!r} is not writable")
    return p


def need_matplotlib(option: str) -> None:
    """A `UsageError` naming ``option`` when matplotlib (the extra ``vedlib[plot]``) is absent."""
    import importlib.util
    if importlib.util.find_spec("matplotlib") is None:
        raise UsageError(f"{option} needs matplotlib, which is not installed: "
                         f"pip install \"vedlib[plot]\" (or pip install matplotlib)")


@contextlib.contextmanager
def png_axes(path, title: str):
    """The axes of a 7 x 4 in figure titled ``title``: drawn on in the ``with`` block, then
    gridded, given a legend and written to ``path`` as a 120 dpi PNG (matplotlib's Agg); the
    figure is closed either way."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    try:
        yield ax
        ax.set_title(title, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(path, format="png", dpi=120)
    finally:
        plt.close(fig)


def load_trains(names):
    """The trains of the ``--train`` options (`vedlib.trains.load`)."""
    from .. import trains
    return [trains.load(n) for n in names]


# --------------------------------------------------------------------------------------------
# Options and defaults shared by the commands
# --------------------------------------------------------------------------------------------

#: Limit of the peak deck acceleration [m/s^2] for ballasted track, EN 1990 Annex A2
#: (A2.4.4.2.1), `vedlib.constants.LIMIT_BALLASTED`; 5 m/s^2 for direct-fastened track.
LIMIT_BALLASTED = constants.LIMIT_BALLASTED


def add_command(sub, name: str, summary: str, description: str,
                epilog: str = EPILOG) -> argparse.ArgumentParser:
    """The parser of the command ``name`` on the subparsers ``sub`` (`Formatter`, ``epilog``)."""
    return sub.add_parser(name, formatter_class=Formatter, epilog=epilog, help=summary,
                          description=description)


def add_trains(p: argparse.ArgumentParser) -> None:
    """``--train``, repeated: the trains of a command (`load_trains` reads them)."""
    p.add_argument("--train", required=True, action="append", metavar="NAME|PATH.csv",
                   help="train: HSLM-A1..HSLM-A10, ICE2, 'TALGO AV', or a CSV file with columns "
                        "axle_position_m,axle_load_N; repeat for several trains")


def add_bridge_train_speeds(p: argparse.ArgumentParser) -> None:
    """``--bridge``, ``--train`` (repeated) and ``--speeds`` of a run over trains and speeds."""
    p.add_argument("--bridge", required=True, metavar="NAME|PATH.toml",
                   help="bridge of data/bridges (e.g. vinival) or a TOML file in that schema")
    add_trains(p)
    p.add_argument("--speeds", default=DEFAULT_SPEEDS, metavar="START:STOP:STEP",
                   help="speeds [km/h], STOP included, or a comma list V1,V2,...")


def counted_modes(text: str):
    """argparse type of ``--counted-modes``: ``30Hz``, ``en1990`` or a number of modes >= 1."""
    t = text.strip().lower().replace(" ", "")
    if t == "30hz":
        return "30 Hz"
    if t == "en1990":
        return "en1990"
    try:
        n = int(t)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected 30Hz, en1990 or a number of modes >= 1, "
                                         f"got {text!r}")
    return n


def add_rules(p: argparse.ArgumentParser) -> None:
    """``--rules`` (a preset of `vedlib.rules`) and the options that change one of its choices."""
    g = p.add_argument_group(
        "rules of the check",
        textwrap.fill(  # the formatter keeps descriptions as written (raw)
        "The modes counted in the deck acceleration, the interaction damping of short spans and "
        "the track (its limit). 'paper': modes under 30 Hz, no interaction damping, ballasted "
        "track (the paper's Section 6). 'en1990': the rules as found in public secondary "
        "sources for EN 1990 Annex A2 (modes up to max(30 Hz, 1.5 f1, f3)) and EN 1991-2 "
        "6.4.6.3.1 (additional damping for spans under 30 m), ballasted track; see "
        "data/rules/en1990.toml for what was confirmed. Every output names the rules applied.",
        78))
    g.add_argument("--rules", choices=constants.RULES_PRESETS, default="paper",
                   help="the preset of rules")
    g.add_argument("--counted-modes", dest="counted_modes", type=counted_modes,
                   metavar="30Hz|en1990|N",
                   help="replace the preset's modes counted: those under 30 Hz, those up to "
                        "max(30 Hz, 1.5 f1, f3), or the first N")
    g.add_argument("--interaction-damping", dest="interaction_damping", choices=("on", "off"),
                   help="replace the preset's choice of EN 1991-2's additional damping for "
                        "spans under 30 m")
    g.add_argument("--track", choices=constants.TRACKS,
                   help="replace the preset's track (and so the default --limit)")


def add_temperatures(p: argparse.ArgumentParser, default: str) -> None:
    """``--temperatures`` (alias ``--temperature``) of the dampers, default as ``default`` says."""
    p.add_argument("--temperatures", "--temperature", dest="temperatures", action=Temperatures,
                   metavar="T1,T2,...",
                   help=f"damper temperatures [degC]{default}; --temperature T, repeated, also "
                        "works")


def add_refine(p, what: str) -> None:
    """``--refine``: ``what`` (the peaks a command checks) as maxima over the whole speed
    interval (`vedlib.maxima`), not over the grid's points."""
    p.add_argument("--refine", action="store_true",
                   help=f"{what} the maximum over the whole speed interval, not over the grid's "
                        f"speeds: each local maximum of an envelope (and its ends) refined until "
                        f"its speed is known to 0.01 km/h (vedlib.maxima)")
