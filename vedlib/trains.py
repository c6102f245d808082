"""Train load models: the HSLM-A universal trains of EN 1991-2 and real high-speed trains.

A train is a list of point loads (axles) at fixed distances from its first axle. It moves
over the bridge at constant speed; the load term of the equations of motion (Section 4 of
the paper) sums the axle loads ``P_j`` at the positions ``v t - p_j`` (the paper's ``P_k``,
``V t - d_k``).

Real trains are read from CSV files in ``data/trains/`` with the columns
``axle_position_m,axle_load_N`` and ``#`` comment lines in front. The comment lines
``# train: <name>``, ``# n_axles: <count>`` and ``# source: <reference>`` are read as
metadata; the axle count is checked against the rows.
"""
from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._checks import finite_array
from ._data import data_path

__all__ = ["Train", "hslm_a", "hslm_a_coach_length", "load", "available", "real_trains", "MISSING"]

#: Folder of the train files.
TRAINS_DIR = data_path("trains")

#: Table E.1 of EN 1991-2:2003 (one row per HSLM-A train).
_HSLM_FILE = TRAINS_DIR / "hslm_a.csv"

#: Column names of a train CSV file.
_COLUMNS = ("axle_position_m", "axle_load_N")

#: Metadata keys read from ``# key: value`` comment lines.
_META_KEYS = ("train", "n_axles", "source")

#: Trains of the paper (Section 6) whose axle lists could not be found in a public source.
MISSING: dict[str, str] = {
    name: ("axle list said to be tabulated in ERRI D214 (RP 9) and IAPF-2007 Annex C (neither "
           "read for vedlib); not found in any public source searched")
    for name in ("THALYS", "TGV", "ETR-Y", "VIRGIN")
}
MISSING["EUROSTAR"] = (
    "axle list said to be tabulated in ERRI D214 (RP 9) and IAPF-2007 Annex C (neither read for "
    "vedlib); not found in any public source searched (the public vehicle models of DanielCanteroNTNU/TTB-2D, "
    "TrainProp_Eurostar_*.m, describe a 9-coach multibody approximation, not this axle list)"
)

# Figure E.1 of EN 1991-2:2003, dimensions that do not depend on the train number [m].
_POWER_CAR = (0.0, 3.0, 14.0, 17.0)   # axles of a power car from its first axle: 3 m, 11 m, 3 m
_POWER_CAR_TO_END_COACH = 3.525        # last power-car axle to first end-coach axle


@dataclass(frozen=True, eq=False, repr=False)
class Train:
    """A train as a sequence of moving point loads.

    Parameters
    ----------
    name : str
        Name of the train, e.g. ``"HSLM-A2"``.
    axle_positions : array_like
        Distance of every axle from the first one [m]: starts at 0, non-decreasing.
    axle_loads : array_like
        Load of every axle [N], > 0; same length as ``axle_positions`` (at least 1).
    source : str, optional
        Where the data come from (standard, clause, public encoding).

    Notes
    -----
    Both arrays are stored as read-only float64 copies. Two trains are equal when name,
    source and all axle positions and loads are equal; trains can be used as dict keys.
    """

    name: str
    axle_positions: np.ndarray
    axle_loads: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.source, str):
            raise ValueError(f"source must be a string, got {self.source!r}")
        x = np.array(finite_array("axle_positions", self.axle_positions), dtype=np.float64)
        p = np.array(finite_array("axle_loads", self.axle_loads), dtype=np.float64)
        if x.size < 1:
            raise ValueError(f"axle_positions must hold at least 1 axle [m], got {x.size} axles")
        if p.size != x.size:
            raise ValueError(f"axle_loads must have the same length as axle_positions "
                             f"({x.size}), got {p.size}")
        if x[0] != 0.0:
            raise ValueError(f"axle_positions must start at 0 [m] (first axle), "
                             f"got {float(x[0])!r}")
        back = np.flatnonzero(np.diff(x) < 0)
        if back.size:
            i = int(back[0]) + 1
            raise ValueError(f"axle_positions must be non-decreasing [m], got {float(x[i])!r} "
                             f"after {float(x[i - 1])!r} at index {i}")
        bad = np.flatnonzero(~(p > 0))
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"axle_loads must be > 0 [N], got {float(p[i])!r} at index {i}")
        x.flags.writeable = False
        p.flags.writeable = False
        object.__setattr__(self, "axle_positions", x)
        object.__setattr__(self, "axle_loads", p)

    @property
    def n_axles(self) -> int:
        """Number of axles."""
        return int(self.axle_positions.size)

    @property
    def length(self) -> float:
        """Distance from the first to the last axle [m]."""
        return float(self.axle_positions[-1])

    @property
    def total_load(self) -> float:
        """Sum of all axle loads [N]."""
        return float(self.axle_loads.sum())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Train):
            return NotImplemented
        return (self.name == other.name and self.source == other.source
                and np.array_equal(self.axle_positions, other.axle_positions)
                and np.array_equal(self.axle_loads, other.axle_loads))

    def __hash__(self) -> int:
        return hash((self.name, self.source, self.axle_positions.tobytes(),
                     self.axle_loads.tobytes()))

    def __repr__(self) -> str:
        return (f"Train(name={self.name!r}, n_axles={self.n_axles}, length={self.length:g} m, "
                f"total_load={self.total_load:g} N)")


# --------------------------------------------------------------------------- HSLM-A


@functools.lru_cache(maxsize=1)
def _hslm_table() -> dict[int, tuple[int, float, float, float]]:
    """Table E.1 from ``data/trains/hslm_a.csv``: k -> (N, D [m], d [m], P [N])."""
    _, rows = _read_table(_HSLM_FILE, ("k", "N", "D_m", "d_m", "P_kN"))
    table: dict[int, tuple[int, float, float, float]] = {}
    for lineno, rec in rows:
        k, n = rec["k"], rec["N"]
        for col, v in (("k", k), ("N", n)):
            if v != int(v) or v < 1:
                raise ValueError(f"{_HSLM_FILE}, line {lineno}: {col} must be an integer >= 1, "
                                 f"got {v!r}")
        for col in ("D_m", "d_m", "P_kN"):
            if not rec[col] > 0:
                raise ValueError(f"{_HSLM_FILE}, line {lineno}: {col} must be > 0, "
                                 f"got {rec[col]!r}")
        if int(k) in table:
            raise ValueError(f"{_HSLM_FILE}, line {lineno}: k must be unique, got {int(k)} twice")
        table[int(k)] = (int(n), rec["D_m"], rec["d_m"], rec["P_kN"] * 1e3)
    if sorted(table) != list(range(1, 11)):
        raise ValueError(f"{_HSLM_FILE}: k must cover 1..10 exactly, got {sorted(table)}")
    return table


def _hslm_positions(n: int, coach: float, bogie: float) -> np.ndarray:
    """Axle positions [m] of an HSLM-A train (Figure E.1 of EN 1991-2:2003).

    Power car (axles at 0, 3, 14, 17 m), 3.525 m to the end coach, end coach with one bogie
    of spacing ``bogie`` at its front, ``n`` intermediate coaches on ``n + 1`` articulated
    bogies at pitch ``coach``, then the mirrored end coach and power car. The gap between the
    end-coach bogie and the first articulated bogie is ``coach - 1.5 bogie - 3.525 / 2``.
    """
    gap = _POWER_CAR_TO_END_COACH
    x = list(_POWER_CAR)
    x += [_POWER_CAR[-1] + gap, _POWER_CAR[-1] + gap + bogie]              # end coach bogie
    first = _POWER_CAR[-1] + gap + coach - bogie / 2 - gap / 2               # 1st articulated axle
    for j in range(n + 1):                                                   # articulated bogies
        x += [first + j * coach, first + j * coach + bogie]
    rear = x[-1] + coach - 1.5 * bogie - gap / 2                             # rear end coach bogie
    x += [rear, rear + bogie]
    x += [x[-1] + gap + a for a in _POWER_CAR]                               # rear power car
    return np.array(x, dtype=np.float64)


def hslm_a(k: int) -> Train:
    """The universal train HSLM-Ak of EN 1991-2 (as the public encodings give it).

    Parameters
    ----------
    k : int
        Train number, an integer in 1..10.

    Returns
    -------
    Train
        ``2 N + 14`` axles, all with the point force ``P`` of Table E.1 [N].

    Notes
    -----
    N, D, d and P are those of ``data/trains/hslm_a.csv``: the table EN 1991-2 gives for the
    HSLM-A trains (its Table E.1 and Figure E.1, as the public encodings below cite them; the
    standard itself was not read for vedlib). The geometry is that of the encodings: power cars with axles at 0, 3, 14 and 17 m, 3.525 m between the last
    power-car axle and the first end-coach axle, one bogie (axle spacing d) at the outer end
    of each end coach, N intermediate coaches of length D carried by N + 1 articulated
    bogies at pitch D, and a train symmetric about its middle. This reproduces the public
    encodings in Kawkabi1/HSR_Bridge_dynamic, ``MATLAB_FEM/HSLMA.m`` (after R. Karoumi,
    KTH, 2003, prEN 1991-2:2002), michalzeg/TrainLoad,
    ``src/TrainLoad.Web/TrainLoadClientApp/src/common/trainLoadBuilders/HSLMABuilder.ts``,
    and antonioaro/SincBridgeDynamics.jl, ``src/TRAIN_MODELS.jl`` (explicit positions of
    A1..A10).
    """
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= 10:
        raise ValueError(f"k must be an integer in 1..10, got {k!r}")
    return _hslm_train(int(k))


def hslm_a_coach_length(k: int) -> float:
    """Coach length D [m] of HSLM-Ak (EN 1991-2 Table E.1): the regular axle-group spacing, the
    characteristic length of its resonance speeds v = f D / i (i = 1, 2, ...)."""
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= 10:
        raise ValueError(f"k must be an integer in 1..10, got {k!r}")
    return float(_hslm_table()[int(k)][1])


@functools.lru_cache(maxsize=None)
def _hslm_train(k: int) -> Train:
    n, coach, bogie, force = _hslm_table()[k]
    x = _hslm_positions(n, coach, bogie)
    return Train(name=f"HSLM-A{k}", axle_positions=x, axle_loads=np.full(x.size, force),
                 source=(f"HSLM-A{k} (N={n}, D={coach:g} m, d={bogie:g} m, P={force / 1e3:g} kN)"
                         " of EN 1991-2, as the public encodings of data/trains/hslm_a.csv give"
                         " it; the standard itself was not read"))


# --------------------------------------------------------------------------- CSV files


def _read_table(path: Path, columns: tuple[str, ...]) -> tuple[dict[str, list[str]],
                                                                list[tuple[int, dict]]]:
    """Read a comma-separated file with ``#`` comments; return metadata and numeric rows.

    Every row is ``(line number, {column: float})``. Errors name the file, the line and
    the rule broken.
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: cannot read the file ({exc})") from None
    meta: dict[str, list[str]] = {}
    index: dict[str, int] | None = None
    width = 0
    rows: list[tuple[int, dict]] = []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            key, sep, value = line[1:].partition(":")
            key = key.strip().lower()
            if sep and key in _META_KEYS:
                meta.setdefault(key, []).append(value.strip())
            continue
        cells = [c.strip() for c in line.split(",")]
        if index is None:
            missing = [c for c in columns if c not in cells]
            if missing:
                raise ValueError(f"{path}, line {lineno}: missing column(s) {missing}: the header "
                                 f"must name {list(columns)}, got {cells}")
            index = {c: cells.index(c) for c in columns}
            width = len(cells)
            continue
        if len(cells) != width:
            raise ValueError(f"{path}, line {lineno}: must hold {width} comma-separated values "
                             f"like the header, got {len(cells)}")
        rec = {}
        for c, i in index.items():
            try:
                v = float(cells[i])
            except ValueError:
                raise ValueError(f"{path}, line {lineno}: {c} must be a number, "
                                 f"got {cells[i]!r}") from None
            if not math.isfinite(v):
                raise ValueError(f"{path}, line {lineno}: {c} must be finite, got {cells[i]!r}")
            rec[c] = v
        rows.append((lineno, rec))
    if index is None:
        raise ValueError(f"{path}: no header line naming {list(columns)}")
    if not rows:
        raise ValueError(f"{path}: must hold at least 1 data row, got none")
    return meta, rows


def _read_train_csv(path: Path) -> Train:
    """A train from a CSV file with the columns ``axle_position_m,axle_load_N``."""
    path = Path(path)
    meta, rows = _read_table(path, _COLUMNS)
    x: list[float] = []
    p: list[float] = []
    for lineno, rec in rows:
        xi, pi = rec["axle_position_m"], rec["axle_load_N"]
        if not x and xi != 0.0:
            raise ValueError(f"{path}, line {lineno}: axle_position_m of the first axle must be "
                             f"0 [m], got {xi!r}")
        if x and xi < x[-1]:
            raise ValueError(f"{path}, line {lineno}: axle_position_m must be non-decreasing "
                             f"[m], got {xi!r} after {x[-1]!r}")
        if not pi > 0:
            raise ValueError(f"{path}, line {lineno}: axle_load_N must be > 0 [N], got {pi!r}")
        x.append(xi)
        p.append(pi)
    if "n_axles" in meta:
        stated = meta["n_axles"][0]
        if not stated.isdigit() or int(stated) != len(x):
            raise ValueError(f"{path}: the header states n_axles: {stated}, but the file holds "
                             f"{len(x)} axle rows")
    name = meta["train"][0] if meta.get("train") and meta["train"][0] else path.stem
    source = " ".join(meta.get("source", [])) or str(path)
    return Train(name=name, axle_positions=x, axle_loads=p, source=source)


def _key(name: str) -> str:
    """Case- and separator-insensitive form of a train name: 'TALGO AV' -> 'TALGO_AV'."""
    return re.sub(r"[\s\-_]+", "_", name.strip()).upper()


@functools.lru_cache(maxsize=1)
def _real_files() -> dict[str, Path]:
    """Real-train files of ``data/trains/`` by normalised train name, in file-name order."""
    files: dict[str, Path] = {}
    for f in sorted(TRAINS_DIR.glob("*.csv")):
        if f == _HSLM_FILE:
            continue
        files[_key(_read_train_csv(f).name)] = f
    return files


@functools.lru_cache(maxsize=None)
def _real_train(path: Path) -> Train:
    return _read_train_csv(path)


_HSLM_NAME = re.compile(r"HSLM_?A_?(\d+)")


def available() -> list[str]:
    """Names accepted by :func:`load`: HSLM-A1..HSLM-A10, then the real trains of ``data/``.

    Returns
    -------
    list of str
        ``['HSLM-A1', ..., 'HSLM-A10', 'ICE2', 'TALGO AV']`` with the data shipped.

    Notes
    -----
    Of the real trains of the paper (THALYS, TGV, ETR-Y, ICE2, EUROSTAR, VIRGIN and the
    Spanish "TAV", taken here as the TALGO AV of IAPF-2007), only ICE2 and TALGO AV are
    available: their axle lists are those of
    IAPF-2007 Annex C as encoded in the public xcfem/xc project. THALYS, TGV, ETR-Y,
    EUROSTAR and VIRGIN are tabulated in ERRI D214 (RP 9) and IAPF-2007 Annex C, but no
    public source of their axle lists was found; see :data:`MISSING`.
    """
    return [f"HSLM-A{k}" for k in range(1, 11)] + [t.name for t in real_trains()]


def real_trains() -> list[Train]:
    """The real trains of ``data/trains/``, in file-name order.

    Returns
    -------
    list of Train
        One train per CSV file (ICE2 and TALGO AV with the data shipped).
    """
    return [_real_train(f) for f in _real_files().values()]


def load(name: str | Path) -> Train:
    """A train by name or from a user's CSV file.

    Parameters
    ----------
    name : str or pathlib.Path
        ``'HSLM-A1'`` .. ``'HSLM-A10'``, the name of a real train of ``data/trains/``
        (``'ICE2'``, ``'TALGO AV'``; case, spaces, hyphens and underscores do not matter), or
        the path to a CSV file with the columns ``axle_position_m,axle_load_N`` (positions
        [m] from the first axle, non-decreasing; loads [N], > 0; ``#`` comment lines allowed).

    Returns
    -------
    Train

    Raises
    ------
    ValueError
        Unknown name (the message lists :func:`available`), a train of the paper without
        public data (see :data:`MISSING`), or a CSV file breaking the schema (the message
        names the file, the line and the rule).
    """
    if isinstance(name, str) and name.strip():
        key = _key(name)
        m = _HSLM_NAME.fullmatch(key)
        if m and 1 <= int(m.group(1)) <= 10:
            return hslm_a(int(m.group(1)))
        files = _real_files()
        if key in files:
            return _real_train(files[key])
        for missing, reason in MISSING.items():
            if _key(missing) == key:
                raise ValueError(f"train {name!r} has no data: {reason}; "
                                 f"expected one of {available()}")
    if isinstance(name, (str, Path)):
        p = Path(name)
        if p.suffix.lower() == ".csv":
            if not p.is_file():
                raise ValueError(f"train file {str(p)!r} not found")
            return _read_train_csv(p)
    raise ValueError(f"train {name!r} not found: expected one of {available()} "
                     f"or a path to a .csv file with columns {','.join(_COLUMNS)}")
