"""Retrofit records: the auxiliary beam, the damper material and the dampers (Figs 3 and 11).

A retrofit is loaded from ``data/retrofits/<name>.toml`` (or a user's TOML in that schema): the
auxiliary beam from a section family and height h (`vedlib.sections`), the Tsai–Lee material
(`vedlib.ved`), and a list of dampers, each at a section x [m] from the left support, the same
section on deck and auxiliary beam (Eq. 10f with x^B = x^b).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import _checks, sections, ved
from ._data import names, read_toml, resolve
from .beams import Beam
from .beams import from_dict as beam_from_dict
from .ved import Material

__all__ = ["Damper", "Retrofit", "load", "available", "from_dict", "record", "reference"]

#: The TOML schema of ``data/retrofits/``, read by `from_dict` and written by `record`.
SCHEMA = """\
name; notes; material (a name in data/materials/ or a path);
  [auxiliary_beam]: section_family (a name in data/sections/ or a path), height [m], length [m]
    (or the beam's own fields: mass_per_length [kg/m], flexural_rigidity [N m^2], ...);
  [[dampers]]: position [m from the left support, same section on deck and auxiliary beam],
    shear_area [m^2], thickness [m]."""


@dataclass(frozen=True)
class Damper:
    """One viscoelastic damper linking deck and auxiliary beam.

    Attributes
    ----------
    position : float
        Section x [m] from the left support, on both beams.
    shear_area : float
        Shear area S [m²] of the viscoelastic layers (Eq. 7a), ≥ 0 (0 disconnects the beams).
    thickness : float
        Thickness h_VED [m] of the layers (Eq. 8; the book keeps h for the beam's height), > 0.
    """

    position: float
    shear_area: float
    thickness: float

    def __post_init__(self):
        object.__setattr__(self, "position", _checks.finite("position", self.position, "m"))
        object.__setattr__(self, "shear_area", _checks.nonnegative("shear_area", self.shear_area, "m^2"))
        object.__setattr__(self, "thickness", _checks.positive("thickness", self.thickness, "m"))


@dataclass(frozen=True)
class Retrofit:
    """Auxiliary beam + VED material + dampers.

    Attributes
    ----------
    auxiliary_beam : Beam
        The auxiliary beam (members acting as one), same span as the deck.
    material : vedlib.ved.Material
        The Tsai–Lee fractional material of the dampers.
    dampers : tuple of Damper
    name : str
    section_height : float or None
        Height h [m] of the auxiliary members when built from a section family.
    notes : str
        Rationale and sources of the record.
    """

    auxiliary_beam: Beam
    material: Material
    dampers: tuple
    name: str = ""
    section_height: float | None = None
    notes: str = ""

    def __post_init__(self):
        if not isinstance(self.auxiliary_beam, Beam):
            raise ValueError(f"auxiliary_beam must be a vedlib.beams.Beam, got {type(self.auxiliary_beam).__name__}")
        d = tuple(self.dampers)
        if len(d) == 0:
            raise ValueError("dampers must hold at least one Damper, got none")
        for i, x in enumerate(d):
            if not isinstance(x, Damper):
                raise ValueError(f"dampers[{i}] must be a Damper, got {type(x).__name__}")
            L = self.auxiliary_beam.length
            if not 0.0 < x.position < L:
                raise ValueError(f"dampers[{i}].position must be inside the span (0, {L}) m, got {x.position!r}")
        object.__setattr__(self, "dampers", d)

    @property
    def positions(self) -> np.ndarray:
        """Damper sections x_Di [m], shape (n_dampers,)."""
        return np.array([d.position for d in self.dampers])

    @property
    def total_shear_area(self) -> float:
        """Σ S_i [m²]."""
        return float(sum(d.shear_area for d in self.dampers))

    def with_shear_area(self, total: float) -> "Retrofit":
        """The same retrofit with every damper's area scaled so that Σ S_i = ``total`` [m²]."""
        total = _checks.nonnegative("total", total, "m^2")
        s = self.total_shear_area
        if s == 0.0:
            new = tuple(replace(d, shear_area=total / len(self.dampers)) for d in self.dampers)
        else:
            new = tuple(replace(d, shear_area=d.shear_area * total / s) for d in self.dampers)
        return replace(self, dampers=new)

    def with_thickness(self, thickness: float) -> "Retrofit":
        """The same retrofit with every damper of thickness ``thickness`` [m]."""
        return replace(self, dampers=tuple(replace(d, thickness=thickness) for d in self.dampers))

    def check_deck(self, deck: Beam) -> None:
        """Raise if this retrofit does not fit ``deck`` (both beams rest on the abutments)."""
        La, L = self.auxiliary_beam.length, deck.length
        if abs(La - L) > 1e-9 * L:
            raise ValueError(f"auxiliary_beam.length must equal the deck's span {L} m (both rest on "
                             f"the abutments), got {La} m")


def from_dict(d: dict, source: str = "", deck_length: float | None = None) -> Retrofit:
    """A `Retrofit` from a TOML table in the schema of ``data/retrofits/``."""
    where = f"{source}: " if source else ""
    try:
        aux = d["auxiliary_beam"]
        L = float(aux.get("length", deck_length if deck_length is not None else np.nan))
        if "section_family" in aux:
            fam = sections.load(aux["section_family"])
            h = _checks.positive("auxiliary_beam.height", aux["height"], "m")
            beam = fam.beam(h, L)
        else:
            beam, h = beam_from_dict({k: v for k, v in aux.items()}), None
        mat = ved.load(d.get("material", "tsai-lee"))
        dampers = tuple(Damper(position=x["position"], shear_area=x["shear_area"],
                               thickness=x["thickness"]) for x in d["dampers"])
        return Retrofit(beam, mat, dampers, name=str(d.get("name", "")), section_height=h,
                        notes=str(d.get("notes", "")))
    except KeyError as exc:
        raise ValueError(f"{where}missing field {exc.args[0]!r}") from None
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{where}{exc}") from None


def load(name: str | Path) -> Retrofit:
    """The retrofit ``name`` of ``data/retrofits/`` (``"vinival-h107"``, ``"vinival-h120"``) or a TOML path."""
    path = resolve("retrofits", name, ".toml")
    return from_dict(read_toml(path), source=str(path))


def available() -> list[str]:
    """Names of the retrofits in ``data/retrofits/``."""
    return names("retrofits")


def reference(name_or_path: str) -> str:
    """A record as a written file refers to it: a bundled name as is, a user's file by full path."""
    p = Path(str(name_or_path))
    return str(p.resolve()) if p.suffix == ".toml" and p.is_file() else str(name_or_path)


def _toml_string(text: str) -> str:
    import json
    return json.dumps(str(text), ensure_ascii=False)     # a JSON string is a TOML basic string


def record(retrofit: Retrofit, deck: Beam, *, name: str, material: str, section_family: str,
           notes: str = "", source: str = "") -> str:
    """``retrofit`` on ``deck`` as a TOML record in the schema of ``data/retrofits/`` (`SCHEMA`),
    its auxiliary beam given by ``section_family`` (a name or path) at its ``section_height``, its
    material by ``material`` (a name or path): the text that `load` reads back.

    The record is read back before it is returned and must give the same retrofit, field for
    field (RuntimeError otherwise)."""
    from . import __version__
    if retrofit.section_height is None:
        raise ValueError(f"retrofit must have a section_height (an auxiliary beam of a section "
                         f"family), got {retrofit.name!r} without one")
    lines = [f"# {source}" if source else "# A retrofit written by vedlib.retrofit.record.",
             *(f"# {line}" for line in ("Schema: " + SCHEMA).splitlines()),
             f"# Source: vedlib {__version__}.",
             f"name = {_toml_string(name)}", f"material = {_toml_string(material)}",
             f"notes = {_toml_string(notes)}", "", "[auxiliary_beam]",
             f"section_family = {_toml_string(section_family)}",
             f"height = {float(retrofit.section_height)!r}",
             f"length = {float(deck.length)!r}"]
    for d in retrofit.dampers:
        lines += ["", "[[dampers]]", f"position = {float(d.position)!r}",
                  f"shear_area = {float(d.shear_area)!r}", f"thickness = {float(d.thickness)!r}"]
    text = "\n".join(lines) + "\n"
    import tomllib
    back = from_dict(tomllib.loads(text), source="the written record")
    a, b = back.auxiliary_beam, retrofit.auxiliary_beam
    if not (a.length == b.length and a.mass_per_length == b.mass_per_length
            and a.flexural_rigidity == b.flexural_rigidity and a.damping_ratio == b.damping_ratio
            and back.material == retrofit.material and back.dampers == retrofit.dampers):
        raise RuntimeError("the retrofit record does not read back as the retrofit")
    back.check_deck(deck)
    return text
