"""The catalogue as labelled arrays: an `xarray.Dataset`, written to a Zarr store deck by deck.

xarray and zarr are imported when a catalogue is built or opened, never by ``import vedlib``
(extra ``vedlib[catalogue]``). The store's attribute ``grid`` (JSON) describes the grid and the
study; a rerun on the same store computes only the decks whose ``computed`` flag is False, and a
store of another grid is refused.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .. import rules as rules_mod
from .decks import Grid
from .study import DeckResult, Study

__all__ = ["empty_dataset", "describe", "open_store", "write_deck", "fill", "STATUSES"]

#: The values of the variable ``status``.
STATUSES = ("not computed", "within limit", "screened", "retrofit", "no retrofit")
_STATUS_WIDTH = 16
_REASON_WIDTH = 200


def describe(grid: Grid, study: Study) -> dict:
    """What identifies a catalogue: the decks, trains, speeds, limit, temperatures, search, and
    rules other than the paper's (a store of the paper's rules keeps the identity it had before
    rules were a choice)."""
    t = grid.table()
    s = study.search
    ruled = {} if study.rules == rules_mod.PAPER else {"rules": study.rules.record()}
    if study.screen is not None:              # a store without a screen keeps its identity
        ruled["screen"] = [study.screen, study.screen_margin]
    if study.refine:                          # nor a store of the grid's maxima
        ruled["refine"] = True
    return ruled | {"span": t["span"].tolist(), "frequency": t["frequency"].tolist(),
            "mass_per_length": t["mass_per_length"].tolist(), "deck_type": grid.deck_type,
            "train": list(study.train_names), "speed": study.speeds.tolist(),
            "limit": study.limit, "temperature": list(study.temperatures),
            "screen_only": study.screen_only, "design_trains": study.design_trains,
            "n_modes": study.n_modes,
            "search": [list(s.area_factors), s.height_step, s.max_height]}


def empty_dataset(grid: Grid, study: Study):
    """The Dataset of ``grid`` × ``study`` with nothing computed (NaN, ``computed`` False)."""
    import xarray as xr

    t = grid.table()
    n, k, nT = len(t["span"]), len(study.trains), len(study.temperatures)
    nan = lambda *shape: np.full(shape, np.nan)
    deck = ("deck",)
    ds = xr.Dataset(
        {"bare_peak": (("deck", "train"), nan(n, k), {"units": "m/s^2",
                       "long_name": "peak midspan acceleration of the bare deck over the speeds"}),
         "bare_speed": (("deck", "train"), nan(n, k), {"units": "m/s",
                        "long_name": "speed of the bare peak"}),
         "exceeds": (deck, np.zeros(n, bool), {"long_name": "bare peak of some train > limit"}),
         "status": (deck, np.full(n, STATUSES[0], dtype=f"<U{_STATUS_WIDTH}"),
                    {"long_name": "; ".join(STATUSES)}),
         "reason": (deck, np.full(n, "", dtype=f"<U{_REASON_WIDTH}"),
                    {"long_name": "why no retrofit was found, or that the screen cleared "
                                  "the deck"}),
         "required_damping": (deck, nan(n), {"units": "1", "long_name":
                              "damping ratio bringing the governing peak to 0.7 x limit (Section 6.1)"}),
         "height": (deck, nan(n), {"units": "m", "long_name": "auxiliary-beam height h"}),
         "shear_area": (deck, nan(n), {"units": "m^2", "long_name": "total damper shear area"}),
         "damper_volume": (deck, nan(n), {"units": "m^3",
                           "long_name": "damper volume: shear area x thickness"}),
         "members": (deck, np.zeros(n, np.int64), {"units": "1",
                     "long_name": "girders of the auxiliary beam"}),
         "iterations": (deck, np.zeros(n, np.int64), {"units": "1",
                        "long_name": "candidates of the fractional design checked"}),
         "retrofit_peak": (("deck", "train", "temperature"), nan(n, k, nT), {"units": "m/s^2",
                           "long_name": "peak midspan acceleration of the retrofitted deck"}),
         "computed": (deck, np.zeros(n, bool), {"long_name": "the deck's study is stored"})},
        coords={"span": (deck, t["span"], {"units": "m"}),
                "frequency": (deck, t["frequency"], {"units": "Hz", "long_name": "first natural frequency"}),
                "mass_per_length": (deck, t["mass_per_length"], {"units": "kg/m"}),
                "damping_ratio": (deck, t["damping_ratio"], {"units": "1",
                                  "long_name": "EN 1991-2 Table 6.6"}),
                "band_position": (deck, t["band_position"], {"long_name":
                                  "index of the frequency across the band of EN 1991-2 Fig. 6.10"}),
                "train": ("train", np.array(study.train_names)),
                "speed": ("speed", study.speeds, {"units": "m/s", "long_name": "speeds computed"}),
                "temperature": ("temperature", np.array(study.temperatures),
                                {"units": "degC", "long_name": "damper temperature"})},
        attrs={"title": "vedlib catalogue of simply supported decks",
               "limit": study.limit, "limit_units": "m/s^2", "line_speed": study.line_speed,
               "line_speed_units": "m/s", "deck_type": grid.deck_type,
               "sources": "data/catalogue/en1991_2.toml, data/catalogue/decks.toml"
                          + ("" if study.rules.is_paper else ", data/rules/en1990.toml")
                          + ("" if study.screen is None else ", data/catalogue/screen.toml"),
               **study.rules.record(), "rules_description": study.rules.describe(),
               "screen": study.screen or "none",
               "screen_margin": study.screen_margin or float("nan"),
               "peaks_basis": ("maximum over the speed interval (vedlib.maxima)" if study.refine
                               else "maximum over the speeds of the grid"),
               "grid": json.dumps(describe(grid, study))})
    return ds


def _chunks(ds) -> dict:
    return {name: {"chunks": tuple(1 if d == "deck" else ds.sizes[d] for d in v.dims)}
            for name, v in ds.data_vars.items()}


def open_store(path, grid: Grid, study: Study):
    """The Dataset of the store ``path`` for ``grid`` × ``study``: created if absent, else
    checked to be the same catalogue (ValueError if not: it is never overwritten)."""
    import xarray as xr

    p = Path(path)
    want = describe(grid, study)
    if p.exists():
        try:
            ds = xr.open_zarr(p, consolidated=False, chunks=None)
        except Exception as exc:                # not a store, or a broken one: never overwritten
            raise ValueError(f"store {str(p)!r} exists and is not a vedlib catalogue "
                             f"({type(exc).__name__}); it is not overwritten: choose another "
                             f"path or delete it") from None
        got = json.loads(ds.attrs.get("grid", "null") or "null")
        if got != want:
            diff = sorted(k for k in want if not isinstance(got, dict) or got.get(k) != want[k])
            raise ValueError(f"store {str(p)!r} belongs to a different grid (differs in "
                             f"{', '.join(diff) or 'everything'}); it is not overwritten: "
                             f"choose another path or delete it")
        return ds
    if not p.parent.is_dir():
        raise ValueError(f"store must be a path in an existing folder, got {str(p)!r}")
    ds = empty_dataset(grid, study)
    ds.to_zarr(p, mode="w-", encoding=_chunks(ds), consolidated=False, zarr_format=2)
    return xr.open_zarr(p, consolidated=False, chunks=None)


def fill(ds, i: int, r: DeckResult) -> None:
    """Put the result of deck ``i`` into the in-memory Dataset ``ds``."""
    ds["bare_peak"][i] = r.bare_peak
    ds["bare_speed"][i] = r.bare_speed
    ds["exceeds"][i] = r.status not in ("within limit",)
    ds["status"][i] = r.status
    ds["reason"][i] = r.reason[:_REASON_WIDTH]
    ds["required_damping"][i] = r.required_damping
    ds["height"][i] = r.height
    ds["shear_area"][i] = r.shear_area
    ds["damper_volume"][i] = r.shear_area * r.thickness
    ds["members"][i] = r.members
    ds["iterations"][i] = r.iterations
    ds["retrofit_peak"][i] = r.retrofit_peak
    ds["computed"][i] = True


def write_deck(path, template, i: int, r: DeckResult) -> None:
    """Write the result of deck ``i`` into its region of the store ``path``."""
    one = template.isel(deck=slice(i, i + 1)).copy(deep=True)
    fill(one, 0, r)
    one = one.drop_vars([c for c in one.coords])
    one.to_zarr(path, region={"deck": slice(i, i + 1)}, consolidated=False)
