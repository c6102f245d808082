"""The screen of the catalogue (`catalogue.Study(screen=...)`): it clears decks without time
integration only where its margin, fitted in ``data/catalogue/screen.toml``, keeps it safe; the
record's measurements are recomputed."""
import functools

import numpy as np
import pytest

from vedlib import catalogue, dynamics, maxima, rules, signature
from vedlib.catalogue.decks import constants
from vedlib.catalogue.store import describe

KMH = 1 / 3.6
CHAPTER_8 = catalogue.Grid(spans=(6.0, 9.0, 12.0, 15.0, 20.0, 25.0), frequencies=4,
                           masses=(9754.0,))


@functools.lru_cache(maxsize=None)
def _worst_ratios(grid, line_kmh):
    """The smallest (largest estimate / maximum over the interval of the integrated peak) over
    the decks of ``grid``, per method: the estimates on the study's speeds (as the screen takes
    them), the integrated peaks refined between them (`vedlib.maxima`)."""
    study = catalogue.Study(line_speed=line_kmh * KMH)
    decks, trains, v = grid.decks(), list(study.trains), study.speeds
    top = np.array([max(m.acceleration for m in maxima.maxima(d, trains, v).values())
                    for d in decks])
    return {method: float((signature.estimates(decks, trains, v, method=method)
                           .max(axis=(1, 2)) / top).min())
            for method in signature.METHODS}


@pytest.mark.parametrize("method, k", [("lir", 2), ("lir", 3), ("der", 2), ("der", 3)])
def test_the_records_measurements_on_chapter_8s_grid_are_vedlibs(method, k):
    """The record's chapter 8 values (its entries 3 and 4: 250 and 350 km/h) are what vedlib
    computes, and the record's margin covers them."""
    rec = constants()["screen"]
    line = (250, 350)[k - 2]
    worst = _worst_ratios(CHAPTER_8, line)[method]
    assert worst == pytest.approx(rec["measured"][method][k], abs=5e-4)
    assert rec["margins"][method] * min(rec["measured"][method]) >= 1.0


@pytest.mark.parametrize("method", signature.METHODS)
def test_the_screen_clears_no_deck_the_integration_puts_over_the_limit(method):
    """On the 16000 kg/m decks of the default grid (3 frequencies a span) at 250 km/h: every
    deck the screen clears is within the limit by time integration; it clears some; the decks it
    does not clear are studied as without it."""
    grid = catalogue.Grid(masses=(16000.0,), frequencies=3)
    plain = catalogue.run(grid, catalogue.Study(line_speed=250 * KMH, screen_only=True))
    ds = catalogue.run(grid, catalogue.Study(line_speed=250 * KMH, screen_only=True,
                                             screen=method))
    reason = ds["reason"].values.astype(str)
    cleared = np.char.startswith(reason, f"cleared by the {method.upper()} screen")
    assert cleared.sum() >= 5, cleared.sum()
    assert np.all(plain["bare_peak"].values[cleared].max(axis=1) <= ds.attrs["limit"])
    assert np.all(ds["status"].values[cleared].astype(str) == "within limit")
    assert np.all(np.isnan(ds["bare_peak"].values[cleared]))
    rest = ~cleared
    np.testing.assert_array_equal(ds["bare_peak"].values[rest], plain["bare_peak"].values[rest])
    np.testing.assert_array_equal(ds["status"].values[rest], plain["status"].values[rest])
    summary = catalogue.summary(ds)
    assert f"cleared by the {method.upper()} screen, margin" in summary
    assert ds.attrs["screen"] == method and ds.attrs["screen_margin"] >= 1


def test_a_store_without_a_screen_keeps_its_identity_and_one_with_it_is_another():
    study = catalogue.Study(line_speed=250 * KMH)
    assert "screen" not in describe(CHAPTER_8, study)
    screened = catalogue.Study(line_speed=250 * KMH, screen="lir")
    assert describe(CHAPTER_8, screened)["screen"] == ["lir", 1.4]
    assert describe(CHAPTER_8, catalogue.Study(line_speed=250 * KMH, screen="lir",
                                                screen_margin=1.4))["screen"] == ["lir", 1.4]


@pytest.mark.parametrize("kwargs, match", [
    (dict(screen="fft"), r"screen must be None or one of \['der', 'lir'\], got 'fft'"),
    (dict(screen="lir", screen_margin=0.9), r"screen_margin must be >= 1 .*got 0.9"),
    (dict(screen="lir", screen_margin=float("nan")), "screen_margin must be finite"),
    (dict(screen_margin=1.3), "screen_margin applies only with a screen"),
    (dict(screen="lir", rules=rules.EN1990), "screen is fitted under the paper's rules only"),
])
def test_bad_screens_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        catalogue.Study(line_speed=250 * KMH, **kwargs)
