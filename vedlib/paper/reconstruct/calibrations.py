"""Stored calibrations (``data/calibrations/``): reading one, and writing the files of a fit (the
calibration, its section family and its retrofits)."""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass

from ... import paper, sections
from ..._data import read_toml, resolve
from .admissible import checked_heights
from .fitting import Fit, Rules, Setting
from .unknowns import ScaledFamily, Unknowns

__all__ = ["Calibration", "load", "records", "fit_starts", "UNMATCHED"]


@dataclass(frozen=True)
class Calibration:
    """A stored calibration: its unknowns, base family, and what was fitted to what.

    Attributes
    ----------
    name : str
    base_family : str
        Section family of ``data/sections/`` the unknowns scale.
    unknowns : Unknowns
    free : tuple of str
        Unknowns that were fitted (the others are the documented assumptions).
    fitted_to : tuple of str
        Keys of the published numbers (`vedlib.paper.numbers`) the fit used.
    notes : str
    """

    name: str
    base_family: str
    unknowns: Unknowns
    free: tuple
    fitted_to: tuple
    notes: str = ""

    def family(self) -> ScaledFamily:
        """The calibrated section family."""
        return ScaledFamily.of(sections.load(self.base_family), self.unknowns,
                               name=f"{self.name} (calibrated)")


def load(name: str = "vinival") -> Calibration:
    """The calibration ``name`` of ``data/calibrations/`` (or a TOML path in that schema)."""
    path = resolve("calibrations", name, ".toml")
    d = read_toml(path)
    try:
        u = d["unknowns"]
        unknowns = Unknowns(**{k: (tuple(v) if k == "positions" else v) for k, v in u.items()})
        return Calibration(str(d["name"]), str(d["base_family"]), unknowns,
                           tuple(d["free"]), tuple(d["fitted_to"]), str(d.get("notes", "")))
    except KeyError as exc:
        raise ValueError(f"{path}: missing field {exc.args[0]!r}") from None
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: {exc}") from None


def fit_starts(name: str = "vinival") -> dict:
    """The starts of the fit that wrote the calibration ``name`` and the cost each reached:
    {start: cost}, read from the file's record of its starts (`records`' ``start_note``; the
    kept fit is the least cost). Empty for a file that records none."""
    text = resolve("calibrations", name, ".toml").read_text(encoding="utf-8")
    m = re.search(r"^# calibrations mapped onto the base family\): (.*)$", text, flags=re.M)
    if m is None:
        return {}
    return {k: float(v) for k, v in re.findall(r"([\w.-]+): cost ([0-9.eE+-]+)", m.group(1))}


def _toml_value(v) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (tuple, list)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(float(v))


def _comment(text: str) -> str:
    return "\n".join("# " + line if line else "#" for line in text.splitlines())


#: A published number the fit does not match within this relative misfit is named in the records
#: (and called unmatched in Appendix A.5): a threshold for reporting a fit, not a tolerance of the
#: paper's figures or a design margin.
UNMATCHED = 0.05


def _unmatched(residuals: dict) -> str:
    """The line of the records that names what the fit cannot match within `UNMATCHED`."""
    miss = [f"{k} ({r:+.1%})" for k, r in residuals.items() if abs(r) > UNMATCHED]
    return (f"Not matched within {UNMATCHED:.0%}: " + (", ".join(miss) if miss else "none") + ".")


def records(result: Fit, setting: Setting, name: str = "vinival",
            heights=(("h107", 1.07), ("h120", 1.2)), weights: dict | None = None,
            rules: Rules = Rules(), start_note: str = "documented") -> dict:
    """The text of the files of a calibration: {relative path: TOML text}.

    ``calibrations/<name>.toml`` (the unknowns and what they were fitted to),
    ``sections/<name>-calibrated.toml`` (the calibrated family, tabulated exactly) and
    ``retrofits/<name>-<tag>-calibrated.toml`` for each (tag, height [m]) of ``heights``.
    ``rules`` are the admissible rules the fit used (`vedlib.paper.reconstruct.fitting.Rules`).
    """
    bounds, shape, growth_heights = rules.bounds, rules.shape, rules.growth_heights
    u = result.unknowns
    base = setting.base_family
    fam = ScaledFamily.of(base, u).tabulated(extra_heights=[h for _, h in heights],
                                            name=f"{name}-calibrated")
    P = paper.numbers()
    fitted = ", ".join(t.key for t in result.targets)
    tabulated = checked_heights(base)
    grid = tabulated if growth_heights is None else tuple(growth_heights)
    if isinstance(shape, str):
        shape_rule = ("I/(A h^2) within the real families' span at every tabulated height "
                      f"({', '.join(f'{h:g}' for h in tabulated)} m)")
    elif shape is None:
        shape_rule = "none"
    else:
        shape_rule = f"I/(A h^2) >= {shape:.6g} at the design heights"
    redesign = [n for n in result.free if n.startswith("redesign_")]
    res = "\n".join(f"  {k}: paper {P[k].value:g} {P[k].unit}, vedlib {v:.4g} ({result.residuals[k]:+.2%})"
                    for k, v in result.predicted.items())
    why = (f"Calibrated by vedlib.paper.reconstruct.fit (least squares of the relative misfits, unknowns\n"
           f"bounded to their admissible ranges) to the paper's published numbers: {fitted}.\n"
           f"Fitted unknowns: {', '.join(result.free)}; the others keep the documented assumptions\n"
           f"(shear area 0.12 m^2 of Fig. 13 in one merged damper at midspan). Base section family:\n"
           f"data/sections/{base.name.replace('-', '_')}.toml ({base.name}).\n"
           f"Known inputs: Vinival (Table 1), HSLM-A2, speeds 144-306 km/h in 3.6 km/h steps (Fig. 7),\n"
           f"the material of Fig. 9, the paper's Kelvin constants G_E = {setting.G_E:g} Pa and\n"
           f"eta = {setting.eta:g} for the 2-DOF numbers, zeta_1-DOF = {setting.required_damping:g}.\n"
           f"Starts of the fit (documented = the AASHTO girders at h_ref, names = stored\n"
           f"calibrations mapped onto the base family): {start_note}.\n"
           f"Weights (default 1): {dict(weights or {})}; admissible ranges replaced: "
           f"{dict(bounds or {})}.\n"
           f"Admissible section: growth exponents of A and I within the real families' span on every\n"
           f"interval of heights {', '.join(f'{h:g}' for h in grid)} m; shape: {shape_rule}.\n"
           + (f"Hypothesis beyond the paper's text (it keeps the dampers of Fig. 11 in both designs):\n"
              f"the dampers of the design at h != h_ref differ ({', '.join(redesign)}).\n"
              if redesign else "") +
           f"Result of the fit (relative misfit):\n{res}\n"
           f"{_unmatched(result.residuals)}\n"
           f"Regenerate with: python -m vedlib.paper.reconstruct (options as above) --write")
    cal = [_comment(f"Calibration '{name}': the paper's unknown inputs reconstructed from its published "
                    f"numbers.\nSchema: name; base_family (data/sections/); free (unknowns fitted); "
                    f"fitted_to (keys of\n  data/paper_numbers.toml); [unknowns]: the fields of "
                    f"vedlib.paper.reconstruct.Unknowns (SI: thickness,\n  shear_area [m^2], positions [m], "
                    f"reference_height [m]; scale factors and exponent shifts [-]).\n" + why),
           f"name = {_toml_value(name)}", f"base_family = {_toml_value(base.name.replace('-', '_'))}",
           f"free = {_toml_value(result.free)}",
           f"fitted_to = {_toml_value(tuple(t.key for t in result.targets))}", "", "[unknowns]"]
    cal += [f"{f.name} = {_toml_value(getattr(u, f.name))}" for f in dataclasses.fields(Unknowns)
            if getattr(u, f.name) is not None]
    sec = [_comment(f"Auxiliary-beam section family of the calibration '{name}' (vedlib.paper.reconstruct).\n"
                    "Schema: as data/sections/aashto_pci.toml (name, density [kg/m^3], youngs_modulus [Pa],\n"
                    "  damping_ratio [-], n_members [-], [[types]] name, height [m], area [m^2],\n"
                    "  second_moment [m^4]).\n"
                    f"Generated from data/calibrations/{name}.toml: the base family scaled at h_ref and bent "
                    "in growth,\n  A(h) = a_A A_base(h) (h/h_ref)^dA, I(h) = a_I I_base(h) (h/h_ref)^dI, "
                    "tabulated at the base\n  heights and the design heights, where the log-log "
                    "interpolation reproduces it exactly.\n"
                    "These are not the properties of a catalogue girder: they are the section that makes "
                    "the model\n  reproduce the paper's numbers (see the calibration file)."),
           f"name = {_toml_value(fam.name)}", f"density = {fam.density!r}",
           f"youngs_modulus = {fam.youngs_modulus!r}", f"damping_ratio = {fam.damping_ratio!r}",
           f"n_members = {fam.n_members}"]
    for h, A, I in zip(fam.heights, fam.areas, fam.second_moments):
        sec += ["", "[[types]]", f'name = "h = {h:.4f} m"', f"height = {h!r}", f"area = {A!r}",
                f"second_moment = {I!r}"]
    out = {f"calibrations/{name}.toml": "\n".join(cal) + "\n",
           f"sections/{name}-calibrated.toml": "\n".join(sec) + "\n"}
    n = len(u.positions)
    for tag, h in heights:
        rec = [_comment(f"Retrofit of the paper's design h = {h:g} m with the unknowns of the calibration "
                        f"'{name}'.\nSchema: as data/retrofits/vinival-h107.toml.\n"
                        f"Calibrated values: the section family (data/sections/{name}-calibrated.toml) "
                        f"and the damper\n  thickness, fitted to {fitted}\n"
                        f"  (data/calibrations/{name}.toml). Paper's values: h, the total shear area "
                        f"0.12 m^2.\nAssumed (not fitted): one merged damper at midspan, as in "
                        f"vinival-{tag}.\nThe documented-assumption record vinival-{tag} stays as it is."),
               f'name = "{name}-{tag}-calibrated"', 'material = "tsai-lee"',
               f'notes = "Paper\'s design h = {h:g} m; section family and damper thickness '
               f'calibrated to the paper\'s published numbers (see file)."',
               "", "[auxiliary_beam]", f'section_family = "{name}-calibrated"', f"height = {h!r}",
               f"length = {setting.deck.length!r}"]
        area, thickness = u.dampers_at(h)
        for x in u.positions:
            rec += ["", "[[dampers]]", f"position = {x!r}", f"shear_area = {area / n!r}",
                    f"thickness = {thickness!r}"]
        out[f"retrofits/{name}-{tag}-calibrated.toml"] = "\n".join(rec) + "\n"
    return out
