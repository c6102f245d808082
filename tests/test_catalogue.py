"""vedlib.catalogue: the deck families of EN 1991-2, the stored peaks against the envelopes they
come from, resume, a dask worker killed mid-run, and bad input."""
import json
import os
import signal
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from vedlib import catalogue, design, dynamics, trains

xr = pytest.importorskip("xarray")
pytest.importorskip("zarr")

KMH = 1.0 / 3.6
# 3 decks of 12 m across the band, the Vinival mass: one within the limit, one saved by a
# retrofit, one whose damping requirement is out of reach (checked below)
GRID = catalogue.Grid(spans=(12.0,), frequencies=3, masses=(9754.0,))
STUDY = catalogue.Study(line_speed=250 * KMH, speed_step=3.0,
                        trains=(trains.hslm_a(2), trains.hslm_a(5)),
                        search=design.Search(area_factors=(1.0, 1.5), height_step=0.15),
                        design_trains=1)
VARIABLES = ("bare_peak", "bare_speed", "status", "reason", "required_damping", "height",
             "shear_area", "damper_volume", "members", "iterations", "retrofit_peak", "computed")


def _same(a, b):
    return all(a[v].equals(b[v]) for v in VARIABLES)


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The catalogue on one thread, stored."""
    path = tmp_path_factory.mktemp("cat") / "serial.zarr"
    ds = catalogue.run(GRID, STUDY, store=path, workers=1)
    return ds, path


# --- the deck families --------------------------------------------------------------------

def test_frequency_band_of_fig_6_10():
    lo, hi = catalogue.frequency_band(9.70)
    assert lo == pytest.approx(80.0 / 9.70) and hi == pytest.approx(94.76 * 9.70 ** -0.748)
    lo, hi = catalogue.frequency_band(25.0)
    assert lo == pytest.approx(23.58 * 25.0 ** -0.592) and hi == pytest.approx(94.76 * 25 ** -0.748)
    # the two branches of the lower limit nearly meet at 20 m (80/20 = 4.0, 23.58 20^-0.592 = 4.0)
    assert 23.58 * 20 ** -0.592 == pytest.approx(80 / 20, rel=2e-3)
    lo, hi = catalogue.frequency_band(9.70)
    assert lo < 12.8 < hi                # the Vinival deck (Table 1) lies inside the band


def test_damping_of_table_6_6():
    assert catalogue.damping_ratio(9.70, "prestressed_concrete") == pytest.approx(0.01721)
    assert catalogue.damping_ratio(9.70, "reinforced_concrete") == pytest.approx(0.02221)
    assert catalogue.damping_ratio(25.0, "steel_composite") == pytest.approx(0.005)


def test_deck_is_a_beam_with_the_asked_frequency():
    d = catalogue.deck(9.70, 12.8, 9754.0)
    assert d.frequency(1) == pytest.approx(12.8, rel=1e-12)
    assert d.mass_per_length == 9754.0 and d.length == 9.70
    assert len(GRID) == 3 and [b.length for b in GRID.decks()] == [12.0] * 3


# --- the stored numbers are the envelopes ------------------------------------------------

def test_stored_peaks_equal_the_envelopes(serial):
    ds, _ = serial
    assert list(ds["status"].values) == ["no retrofit", "retrofit", "within limit"]
    assert ds["bare_peak"].attrs["units"] == "m/s^2" and ds["height"].attrs["units"] == "m"
    speeds = ds["speed"].values
    assert np.array_equal(speeds, STUDY.speeds)
    i = 1
    deck = GRID.decks()[i]
    for j, t in enumerate(STUDY.trains):
        assert ds["bare_peak"].values[i, j] == dynamics.envelope(deck, t, speeds).max()
    rf = catalogue.design_retrofit(deck, float(ds["height"][i]), float(ds["shear_area"][i]))
    for j, t in enumerate(STUDY.trains):
        for k, T in enumerate(STUDY.temperatures):
            assert ds["retrofit_peak"].values[i, j, k] == dynamics.envelope(
                deck, t, speeds, retrofit=rf, temperature=T).max()
    assert ds["retrofit_peak"].values[i].max() <= STUDY.limit
    assert ds["damper_volume"].values[i] == pytest.approx(
        float(ds["shear_area"][i]) * rf.dampers[0].thickness)
    assert "damping requirement" in str(ds["reason"].values[0])
    # deck 0 fails the 1-DOF requirement (Section 6.1), before any 2-DOF estimate: not one of
    # the decks ruled out by the 2-DOF estimate, which girder_check is for
    assert "stays over" in str(ds["reason"].values[0])
    assert catalogue.ruled_out(ds) == []


# --- resume --------------------------------------------------------------------------------

class _Counting(ThreadPoolExecutor):
    def __init__(self):
        super().__init__(max_workers=1)
        self.spans = []

    def submit(self, fn, deck, *args, **kw):
        self.spans.append(deck.frequency(1))
        return super().submit(fn, deck, *args, **kw)


def test_resume_computes_nothing_on_a_complete_store(serial):
    ds, path = serial
    ex = _Counting()                    # counts every deck handed to the executor
    again = catalogue.run(GRID, STUDY, store=path, executor=ex)
    ex.shutdown()
    assert ex.spans == [] and _same(again, ds)


def test_half_a_store_computes_the_other_half(serial, tmp_path):
    ds, _ = serial
    import shutil
    path = tmp_path / "half.zarr"
    shutil.copytree(serial[1], path)
    half = ds.isel(deck=slice(0, 2)).copy(deep=True)[["computed", "status"]]
    half["computed"][:] = False
    half["status"][:] = "not computed"
    half.drop_vars(list(half.coords)).to_zarr(path, region={"deck": slice(0, 2)},
                                              consolidated=False)
    ex = _Counting()
    out = catalogue.run(GRID, STUDY, store=path, executor=ex)
    ex.shutdown()
    assert sorted(ex.spans) == pytest.approx(sorted(ds["frequency"].values[:2]), rel=1e-12)
    assert _same(out, ds) and _same(catalogue.open(path), ds)


def test_the_pool_lends_its_threads_to_the_speeds_and_changes_no_number(serial):
    """On its own pool the catalogue runs each deck's envelopes on the pool's threads too (the
    last deck still uses both); the numbers are those of one thread."""
    ds = catalogue.run(GRID, STUDY, workers=2)
    assert _same(ds, serial[0])
    with pytest.raises(ValueError, match="workers must be"):
        catalogue.assess(GRID.decks()[0], STUDY, workers=0)


# --- a dask cluster that loses a worker ------------------------------------------------------

def test_killed_worker_changes_no_number(serial, tmp_path):
    distributed = pytest.importorskip("distributed")
    ds = serial[0]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        pids = client.run(os.getpid)           # worker address -> its process
        out, errors = {}, []

        def work():
            try:
                out["ds"] = catalogue.run(GRID, STUDY, store=tmp_path / "dask.zarr",
                                          executor=client.get_executor(pure=False))
            except Exception as exc:           # pragma: no cover - reported below
                errors.append(exc)

        th = threading.Thread(target=work)
        th.start()
        killed, t0 = None, time.monotonic()
        while killed is None and th.is_alive() and time.monotonic() - t0 < 40:
            busy = [w for w, keys in client.processing().items()
                    if any("assess" in str(k) for k in keys)]
            if busy:
                killed = busy[0]
                os.kill(pids[killed], signal.SIGKILL)     # the nanny starts a new worker
            time.sleep(0.05)
        th.join(60)
        assert not errors, errors
        assert killed is not None
    assert _same(out["ds"], ds)


# --- bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize("kw, match", [
    (dict(spans=(3.0,)), r"spans must be within .* \[4, 100\] m, got 3\.0"),
    (dict(spans=(120.0,)), r"spans must be within .* got 120\.0"),
    (dict(spans=(10.0,), frequencies=(30.0,)), r"frequencies must be within the band .* got 30\.0"),
    (dict(frequencies=0), r"frequencies must be .*>= 1"),
    (dict(masses=(9.754,)), r"mass_per_length must be within .* got 9\.754"),
    (dict(deck_type="timber"), r"deck_type must be one of"),
])
def test_bad_grid(kw, match):
    with pytest.raises(ValueError, match=match):
        catalogue.Grid(**kw)


@pytest.mark.parametrize("v, match", [(0.0, r"line_speed must be > 0 \[m/s\], got 0\.0"),
                                      (-5.0, r"line_speed must be > 0"),
                                      (10.0, r"line_speed must be >= .* got 10\.0")])
def test_bad_line_speed(v, match):
    with pytest.raises(ValueError, match=match):
        catalogue.Study(line_speed=v)


def test_frequency_outside_band_of_a_deck():
    with pytest.raises(ValueError, match=r"frequency must be within the band .* got 25\.0"):
        catalogue.deck(12.0, 25.0, 9754.0)


def test_store_of_another_grid_is_refused_and_kept(serial):
    _, path = serial
    before = json.loads(catalogue.open(path).attrs["grid"])
    other = catalogue.Grid(spans=(13.0,), frequencies=3, masses=(9754.0,))
    with pytest.raises(ValueError, match=r"belongs to a different grid .*span"):
        catalogue.run(other, STUDY, store=path)
    screen = catalogue.Study(line_speed=250 * KMH, speed_step=3.0, trains=STUDY.trains,
                             screen_only=True)
    with pytest.raises(ValueError, match=r"different grid .*screen_only"):
        catalogue.run(GRID, screen, store=path)
    assert json.loads(catalogue.open(path).attrs["grid"]) == before


def test_a_path_that_is_not_a_store_is_not_overwritten(tmp_path):
    p = tmp_path / "notes.zarr"
    p.mkdir()
    (p / "mine.txt").write_text("keep me")
    with pytest.raises(ValueError, match=r"not a vedlib catalogue.*not overwritten"):
        catalogue.run(GRID, catalogue.Study(line_speed=250 * KMH, speed_step=10.0,
                                            trains=(trains.hslm_a(1),), screen_only=True), store=p)
    assert (p / "mine.txt").read_text() == "keep me"


def test_import_vedlib_catalogue_loads_no_xarray():
    import subprocess
    import sys
    code = ("import sys, vedlib.catalogue; "
            "print(sorted(m for m in ('xarray', 'zarr', 'pandas') if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "[]"


# --- the fractional check of a deck the 2-DOF estimate rules out ----------------------------

def test_girder_check_runs_the_fractional_check_assess_skips():
    """The top-of-band 15 m deck: the 2-DOF area at the deepest girder gives the optimum zeta_D
    back through Eqs (11) and (16); a factor stops at the first train over the limit (largest
    bare peak first) and a saving factor is checked with every train, with the numbers of
    design.worst_peak."""
    from vedlib import twodof
    deck = catalogue.Grid(spans=(15.0,), frequencies=4, masses=(9754.0,)).decks()[-1]
    ts = (trains.hslm_a(2), trains.load("TALGO AV"), trains.hslm_a(6))
    # the limit between the peaks of factors 1 and 4 (the interval ends at 300 km/h, where
    # this deck's peak still rises: 3.93 and 3.60 m/s^2)
    study = catalogue.Study(line_speed=250 * KMH, speed_step=5.0, trains=ts, limit=3.7,
                            temperatures=(0.0, 40.0))
    c = catalogue.girder_check(deck, study, area_factors=(1.0, 4.0))
    fam, base = catalogue.section_family(deck), catalogue.base_retrofit(deck)
    assert c.height == fam.height_range[1]
    G_E, eta = design.kelvin_fit(deck, base.material)
    dampers = base.dampers
    C1, _ = twodof.kelvin_constants(G_E, eta, c.shear_area / len(dampers), dampers[0].thickness,
                                    [d.position for d in dampers], deck.length, deck.omega(1))
    C_D = c.zeta_D * deck.omega(1) * deck.mass_per_length * deck.length            # Eq. (16)
    assert C1 * len(dampers) == pytest.approx(C_D, rel=1e-12)
    # factor 1 fails (the stop rule), factor 4 saves the deck with every train checked
    assert list(c.saved) == [False, True] and c.smallest_saving_factor == 4.0
    assert c.peak[0] > study.limit and 1 <= c.trains_checked[0] <= len(ts)
    assert c.trains_checked[1] == len(ts) and c.peak[1] <= study.limit
    rf = catalogue.design_retrofit(deck, c.height, 4.0 * c.shear_area)
    assert c.peak[1] == design.worst_peak(deck, ts, study.speeds, rf, study.temperatures).max()
    bare = dynamics.envelopes(deck, ts, study.speeds)
    assert c.governing == max(ts, key=lambda t: bare[t.name].max()).name


@pytest.mark.parametrize("kw, match", [
    (dict(height=0.1), r"height must be within the section family's range"),
    (dict(area_factors=()), r"area_factors must hold at least one factor"),
    (dict(area_factors=(1.0, -2.0)), r"area_factors must be > 0"),
    (dict(workers=0), r"workers must be"),
])
def test_girder_check_bad_input(kw, match):
    deck = catalogue.Grid(spans=(15.0,), frequencies=4, masses=(9754.0,)).decks()[-1]
    with pytest.raises(ValueError, match=match):
        catalogue.girder_check(deck, STUDY, **kw)
    with pytest.raises(ValueError, match="study must be a vedlib.catalogue.Study"):
        catalogue.girder_check(deck, "fast")


def test_the_locked_deck_reason_fits_the_store():
    """The reason of a girder that locks the deck (6 m at 16.4 Hz, chapter 8) is stored whole."""
    from vedlib.catalogue.store import _REASON_WIDTH
    deck = catalogue.deck(6.0, 16.399, 9754.0)
    fam = catalogue.section_family(deck)
    eta = design.kelvin_fit(deck, catalogue.base_retrofit(deck).material)[1]
    with pytest.raises(ValueError) as exc:
        design.optimum_curve(deck, fam, list(fam.height_range), eta)
    assert len("2-DOF estimate: " + str(exc.value)) <= _REASON_WIDTH


def test_a_reason_never_prints_two_equal_numbers():
    from vedlib.catalogue.study import _distinct
    assert _distinct(0.05153, 0.03381) == ("0.0515", "0.0338")
    assert _distinct(0.051531, 0.051529) == ("0.051531", "0.051529")
    assert _distinct(0.1, 0.1) == ("0.100000000000", "0.100000000000")


@pytest.mark.parametrize("line_kmh, step_kmh", [(250.0, 9.0), (250.0, 12.0), (300.0, 9.0)])
def test_the_speeds_end_at_1_2_times_the_line_speed(line_kmh, step_kmh):
    """The interval of the check is [144 km/h, 1.2 x line speed] (EN 1991-2 6.4.6.2 as vedlib
    reads it): its last speed is the top itself, whatever the step, and no step is longer than
    the one asked."""
    v = catalogue.Study(line_speed=line_kmh * KMH, speed_step=step_kmh * KMH).speeds
    assert v[0] == catalogue.MIN_SPEED
    assert abs(v[-1] - 1.2 * line_kmh * KMH) < 1e-12
    steps = np.diff(v)
    assert steps.min() > 0 and steps.max() < step_kmh * KMH * (1 + 1e-9)
    assert np.allclose(steps[:-1], step_kmh * KMH)
