"""Beyond Vinival: a catalogue of simply supported decks, which exceed the deck-acceleration limit,
which an auxiliary beam and VEDs save, and how large the retrofit must be.

A package:

- `decks`: the deck families (spans, first frequencies across the band of EN 1991-2 Fig. 6.10,
  masses per length, damping of EN 1991-2 Table 6.6) as a `Grid` of `vedlib.beams.Beam`.
- `study`: what is computed for each deck (`Study`, `assess`): bare envelopes per train, and for
  the decks over the limit the damping requirement, `vedlib.design.dimension` and the
  retrofitted peaks at each damper temperature.
- `store`: the results as an `xarray.Dataset`, written to Zarr deck by deck (resume).
- `check`: `girder_check`, the fractional check `assess` skips for a deck the 2-DOF estimate
  rules out (a girder with a range of damper areas), and `ruled_out`, those decks of a catalogue.

`run` maps `assess` over the decks on any ``concurrent.futures.Executor`` (the contract of
`vedlib.sweep`: threads by default, ``distributed.Client(...).get_executor()`` for a cluster). Each
deck is one task; on a given executor its envelopes run on one thread (a dask worker is a process
per core), on the default thread pool they share the pool's threads speed by speed, so that the
last decks to finish still use every thread. The numbers are the same on every executor (an
envelope's do not depend on its threads); a task lost with a dead dask worker is recomputed by
the scheduler.
"""
from __future__ import annotations

from concurrent.futures import Executor, ThreadPoolExecutor, as_completed

from .._parallel import check_executor, default_workers
from .._progress import Progress
from .check import GirderCheck, girder_check, ruled_out
from .decks import DECK_TYPES, Grid, damping_ratio, deck, frequency_band
from .study import (LIMIT_BALLASTED, MIN_SPEED, DeckResult, Study, assess, base_retrofit,
                    default_trains, design_retrofit, section_family)

__all__ = ["Grid", "Study", "DeckResult", "run", "assess", "frequency_band", "damping_ratio",
           "deck", "DECK_TYPES", "default_trains", "base_retrofit", "section_family",
           "design_retrofit", "open", "summary", "girder_check", "GirderCheck", "ruled_out",
           "MIN_SPEED", "LIMIT_BALLASTED"]


def run(grid: Grid, study: Study, store=None, executor: Executor | None = None,
        progress: bool = False, workers: int | None = None):
    """The catalogue of ``grid`` × ``study`` as an `xarray.Dataset`.

    Parameters
    ----------
    grid : Grid
    study : Study
    store : str or Path, optional
        A Zarr store: created if absent; if present it must hold the same grid and study (else
        ValueError, the store is never overwritten) and only its missing decks are computed.
        Each deck is written as soon as it is done. Default: nothing written.
    executor : concurrent.futures.Executor, optional
        Where the decks run (one task a deck); default a pool of ``workers`` threads.
    progress : bool
        A progress bar (a widget in a notebook, text on stderr).
    workers : int, optional
        Threads of the default pool (>= 1); only without ``executor``. With fewer than two decks
        a thread to compute, each deck's envelopes are split over the threads as well.

    Returns
    -------
    xarray.Dataset
        Dimensions deck, train, temperature, speed; see `vedlib.catalogue.store`. Loaded in memory.
    """
    from . import store as st

    if not isinstance(grid, Grid):
        raise ValueError(f"grid must be a vedlib.catalogue.Grid, got {type(grid).__name__}")
    if not isinstance(study, Study):
        raise ValueError(f"study must be a vedlib.catalogue.Study, got {type(study).__name__}")
    workers = check_executor(executor, workers)
    template = st.empty_dataset(grid, study)
    if store is not None:
        ds = st.open_store(store, grid, study).load()
    else:
        ds = template.copy(deep=True)
    todo = [i for i in range(ds.sizes["deck"]) if not bool(ds["computed"][i])]
    if todo:
        decks = grid.decks()
        own = executor is None
        n = workers or default_workers()
        ex = ThreadPoolExecutor(max_workers=n, thread_name_prefix="vedlib-catalogue") if own else executor
        # the speeds of a deck on the pool's threads too, when there are too few decks to keep
        # every thread busy; else one thread a deck (2 x 2 threads on 2 cores ran a refined
        # screen of 24 decks 12 % slower than 2 x 1: the same numbers)
        inner = n if own and len(todo) < 2 * n else 1
        bar = Progress(len(todo), "catalogue") if progress else None
        try:
            futs = {ex.submit(assess, decks[i], study, inner): i for i in todo}
            for f in as_completed(futs):
                i = futs[f]
                r = f.result()
                st.fill(ds, i, r)
                if store is not None:
                    st.write_deck(store, template, i, r)
                if bar is not None:
                    bar.update()
        finally:
            if bar is not None:
                bar.close()
            if own:
                ex.shutdown(cancel_futures=True)
    return ds


def open(store):  # noqa: A001 - the name of the operation
    """The catalogue stored at ``store`` (a Zarr path) as an `xarray.Dataset`, loaded."""
    import xarray as xr
    from pathlib import Path

    if not Path(store).exists():
        raise ValueError(f"store must be an existing catalogue, got {str(store)!r} (no such path)")
    return xr.open_zarr(store, consolidated=False, chunks=None).load()


def summary(ds) -> str:
    """A few lines on a catalogue Dataset: decks, how many exceed, are saved, are not, and the
    rules of the checks when they are not the paper's (a store of the paper's rules, or one made
    before rules were a choice, prints as it always did)."""
    import numpy as np

    status = ds["status"].values.astype(str)
    n = status.size
    count = {s: int(np.sum(status == s)) for s in ("within limit", "screened", "retrofit",
                                                   "no retrofit", "not computed")}
    cleared = int(np.sum(np.char.startswith(ds["reason"].values.astype(str), "cleared by")))
    lines = [f"{n} decks: {n - count['not computed']} computed; limit {ds.attrs['limit']:g} m/s^2",
             f"  within the limit (bare): {count['within limit']}"
             + (f" (cleared by the {ds.attrs['screen'].upper()} screen, margin "
                f"{ds.attrs['screen_margin']:g}: {cleared})" if cleared else ""),
             f"  over the limit: {n - count['within limit'] - count['not computed']}"
             + (f" (screening only: {count['screened']})" if count["screened"] else "")]
    if count["retrofit"] or count["no retrofit"]:
        lines.append(f"  saved by a retrofit: {count['retrofit']}; no retrofit found: "
                     f"{count['no retrofit']}")
        ok = status == "retrofit"
        if ok.any():
            h, S = ds["height"].values[ok], ds["shear_area"].values[ok]
            worst = ds["retrofit_peak"].values[ok].max()
            lines.append(f"  designs: h {h.min():.3f}-{h.max():.3f} m, damper area "
                         f"{S.min():.4f}-{S.max():.4f} m^2, worst retrofitted peak {worst:.3f} m/s^2")
    worst_bare = np.nanmax(ds["bare_peak"].values) if count["not computed"] < n else float("nan")
    lines.append(f"  worst bare peak: {worst_bare:.3f} m/s^2")
    if str(ds.attrs.get("peaks_basis", "")).startswith("maximum"):
        lo, hi = (3.6 * float(v) for v in (ds["speed"].values.min(), ds["speed"].values.max()))
        lines.insert(1, f"  peaks: the maximum over {lo:g}-{hi:g} km/h of each train "
                        "(refined from the grid, vedlib.maxima)")
    if ds.attrs.get("rules", "paper") != "paper":
        lines.insert(0, ds.attrs["rules_description"])
    return "\n".join(lines)
