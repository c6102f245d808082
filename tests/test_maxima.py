"""`vedlib.maxima`: the maximum over a speed interval against brute-force fine grids.

The oracle is the envelope itself on a grid 0.01 km/h fine (or 0.05 km/h over a whole
interval, then 0.01 km/h around its top): the refined maximum must be within 0.1 % of it and its
speed within 0.1 km/h, bare and retrofitted, every damper model and rule preset.
"""
import numpy as np
import pytest

from vedlib import beams, catalogue, design, dynamics, maxima, retrofit, trains
from vedlib.catalogue import store
from vedlib.cli import main

from cli_helpers import error as _error

KMH = 1 / 3.6
VINIVAL = beams.load("vinival")
A2 = trains.hslm_a(2)


def brute_force(deck, train, lo_kmh, hi_kmh, step_kmh, **kw):
    """(max, speed [km/h]) of the envelope on a fine grid of [lo, hi] km/h."""
    v = np.arange(lo_kmh, hi_kmh + 1e-9, step_kmh)
    env = dynamics.envelope(deck, train, v * KMH, **kw)
    i = int(np.argmax(env))
    return float(env[i]), float(v[i])


def fine_maximum(deck, train, lo_kmh, hi_kmh, **kw):
    """The brute-force maximum over [lo, hi]: a 0.05 km/h grid, then 0.01 km/h around its top."""
    _, v = brute_force(deck, train, lo_kmh, hi_kmh, 0.05, **kw)
    return brute_force(deck, train, max(lo_kmh, v - 0.1), min(hi_kmh, v + 0.1), 0.01, **kw)


def test_vinival_hslm_a2_bare_against_a_fine_grid():
    # the case: 6.112 m/s^2 on the 3.6 km/h grid, 6.158 at 219.05 km/h on 0.01 km/h
    m = maxima.maximum(VINIVAL, A2, np.arange(144, 306 + 1e-9, 9) * KMH)
    top, v = brute_force(VINIVAL, A2, 215, 223, 0.01)
    assert abs(m.acceleration / top - 1) < 1e-3
    assert abs(m.speed_kmh - v) < 0.1
    assert 219.0 <= m.speed_kmh <= 219.1
    assert m.grid_acceleration < m.acceleration                   # the grid missed the top
    assert m.interval == (40.0, 85.0) and m.temperature is None and not m.at_end
    assert m.tolerance == pytest.approx(0.01 * KMH)


@pytest.mark.parametrize("deck, train, step", [
    (catalogue.deck(12.0, 14.77, 12000.0), trains.hslm_a(1), 9.0),
    (VINIVAL, trains.load("ICE2"), 3.6),
    (VINIVAL, trains.hslm_a(7), 9.0),
])
def test_other_decks_and_trains_against_the_whole_interval(deck, train, step):
    m = maxima.maximum(deck, train, np.arange(144, 306 + 1e-9, step) * KMH)
    top, v = fine_maximum(deck, train, 144, 306)
    assert abs(m.acceleration / top - 1) < 1e-3
    assert abs(m.speed_kmh - v) < 0.1


@pytest.mark.parametrize("T", [0.0, 40.0])
def test_retrofitted_at_0_and_40_degC_against_a_fine_grid(T):
    rf = retrofit.load("vinival-h107")
    kw = dict(retrofit=rf, temperature=T)
    m = maxima.maximum(VINIVAL, A2, np.arange(200, 260 + 1e-9, 3.6) * KMH, **kw)
    top, v = fine_maximum(VINIVAL, A2, 200, 260, **kw)
    assert abs(m.acceleration / top - 1) < 1e-3
    assert abs(m.speed_kmh - v) < 0.1
    assert m.temperature == T


def test_kelvin_dampers_and_en1990_rules_against_a_fine_grid():
    kw = dict(retrofit=retrofit.load("vinival-h107"), damper_model="kelvin",
              kelvin=(4.45e6, 1.19), rules="en1990")
    m = maxima.maximum(VINIVAL, A2, np.arange(210, 232 + 1e-9, 3.6) * KMH, **kw)
    top, v = fine_maximum(VINIVAL, A2, 210, 231.6, **kw)
    assert abs(m.acceleration / top - 1) < 1e-3
    assert abs(m.speed_kmh - v) < 0.1


def test_displacement_maximum_against_a_fine_grid():
    m = maxima.maximum(VINIVAL, A2, np.arange(144, 306 + 1e-9, 9) * KMH)
    v = np.arange(144, 306 + 1e-9, 0.05)
    d = dynamics.peaks(VINIVAL, A2, v * KMH).displacement
    k = int(np.argmax(d))
    v2 = np.arange(max(144, v[k] - 0.1), min(306, v[k] + 0.1) + 1e-9, 0.01)
    d2 = dynamics.peaks(VINIVAL, A2, v2 * KMH).displacement
    assert abs(m.displacement / d2.max() - 1) < 1e-3
    assert abs(3.6 * m.displacement_speed - v2[int(np.argmax(d2))]) < 0.1


def test_a_maximum_at_the_end_of_the_interval():
    # the envelope rises up to 210 km/h (the 219 km/h resonance is outside): the end is the top
    m = maxima.maximum(VINIVAL, A2, np.arange(200, 210 + 1e-9, 5) * KMH)
    assert m.at_end and m.speed_kmh == pytest.approx(210.0)
    assert m.acceleration == pytest.approx(dynamics.envelope(VINIVAL, A2, [210 * KMH])[0])


def test_grid_order_duplicates_and_a_given_grid_change_nothing():
    s = np.arange(144, 306 + 1e-9, 9) * KMH
    m = maxima.maximum(VINIVAL, A2, s)
    shuffled = np.r_[s[::-1], s[3]]
    assert maxima.maximum(VINIVAL, A2, shuffled) == m
    assert maxima.maximum(VINIVAL, A2, s, grid=dynamics.peaks(VINIVAL, A2, s)) == m


def test_single_speed_is_its_own_maximum():
    m = maxima.maximum(VINIVAL, A2, [60.0])
    assert m.speed == 60.0 and m.evaluations == 0
    assert m.acceleration == pytest.approx(dynamics.envelope(VINIVAL, A2, [60.0])[0])


def test_margin_and_verdict_phrase():
    m = maxima.maximum(VINIVAL, A2, np.arange(144, 306 + 1e-9, 9) * KMH)
    assert m.margin(3.5) == pytest.approx((3.5 - m.acceleration) / 3.5)
    assert m.margin(3.5) < 0 < m.margin(7.0)
    phrase = m.verdict(3.5)
    assert phrase.startswith(f"{m.acceleration:.3f} m/s² at {m.speed_kmh:.2f} km/h, ")
    assert f"{-100 * m.margin(3.5):.1f} % over the limit 3.5 m/s²" in phrase
    assert phrase.endswith("(maximum over 144–306 km/h)")
    assert "under the limit 7" in m.verdict(7.0)


def test_local_maxima_include_the_ends():
    assert maxima.local_maxima([3, 1, 2, 1, 4]).tolist() == [0, 2, 4]
    assert maxima.local_maxima([1, 2, 3]).tolist() == [2]
    assert maxima.local_maxima([5.0]).tolist() == [0]


@pytest.mark.parametrize("kwargs, match", [
    (dict(tolerance=0.0), r"tolerance must be > 0 \[m/s\], got 0.0"),
    (dict(tolerance=-1e-3), r"tolerance must be > 0"),
    (dict(grid=np.ones(3)), r"grid must be a vedlib.modal.Peaks, got ndarray"),
    (dict(grid=dynamics.peaks(VINIVAL, A2, [50.0, 60.0])), r"grid must hold one peak per speed \(3\)"),
])
def test_bad_arguments_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        maxima.maximum(VINIVAL, A2, [50.0, 55.0, 60.0], **kwargs)


def test_bad_speeds_and_trains_are_named():
    with pytest.raises(ValueError, match=r"speeds must be > 0"):
        maxima.maximum(VINIVAL, A2, [-1.0, 50.0])
    with pytest.raises(ValueError, match=r"train must be a vedlib.trains.Train"):
        maxima.maximum(VINIVAL, "HSLM-A2", [50.0])
    with pytest.raises(ValueError, match=r"grid is one train's envelope"):
        maxima.maxima(VINIVAL, [A2], [50.0], grid=None)
    with pytest.raises(ValueError, match=r"trains must hold at least one train"):
        maxima.maxima(VINIVAL, [], [50.0])


def test_maxima_of_several_trains():
    s = np.arange(200, 230 + 1e-9, 5) * KMH
    out = maxima.maxima(VINIVAL, [A2, trains.hslm_a(3)], s)
    assert list(out) == ["HSLM-A2", "HSLM-A3"]
    assert out["HSLM-A2"] == maxima.maximum(VINIVAL, A2, s)


def test_design_worst_peak_refined_is_the_maximum_of_the_refined_trains():
    rf = retrofit.load("vinival-h107")
    s = np.arange(210, 232 + 1e-9, 3.6) * KMH
    grid = design.worst_peak(VINIVAL, [A2], s, rf, [40.0])
    refined = design.worst_peak(VINIVAL, [A2], s, rf, [40.0], refine=True)
    m = maxima.maximum(VINIVAL, A2, s, retrofit=rf, temperature=40.0)
    assert refined[0] == m.acceleration and grid[0] == m.grid_acceleration
    assert refined[0] > grid[0]


def test_checked_peak_refines_only_a_grid_within_the_limit():
    rf = retrofit.load("vinival-h107")
    s = np.arange(210, 232 + 1e-9, 3.6) * KMH
    m = maxima.maximum(VINIVAL, A2, s, retrofit=rf, temperature=40.0)
    assert m.acceleration > m.grid_acceleration       # the grid misses the top
    # a limit under the grid's peak: the grid decides, not refined
    p, refined = maxima.checked_peak(VINIVAL, A2, s, 0.99 * m.grid_acceleration, retrofit=rf,
                                     temperature=40.0)
    assert (p, refined) == (m.grid_acceleration, False)
    # a limit over it: refined, against the brute force (the acceleration's brackets only)
    p, refined = maxima.checked_peak(VINIVAL, A2, s, 5.0, retrofit=rf, temperature=40.0)
    top, _ = fine_maximum(VINIVAL, A2, 210, 231.6, retrofit=rf, temperature=40.0)
    assert refined and abs(p / top - 1) < 1e-3 and p <= m.acceleration + 1e-12
    # design.worst_peaks with a limit: a temperature over it on the grid is not refined
    g0, g40 = (dynamics.envelope(VINIVAL, A2, s, retrofit=rf, temperature=T).max()
               for T in (0.0, 40.0))
    hot, cold = (0.0, 40.0) if g0 > g40 else (40.0, 0.0)    # the grid's higher one fails
    limit = 0.5 * (g0 + g40)
    peaks, flags = design.worst_peaks(VINIVAL, [A2], s, rf, [hot, cold], True, limit)
    assert flags == (False, True) and peaks[0] == max(g0, g40) > limit
    assert peaks[1] == maxima.checked_peak(VINIVAL, A2, s, limit, retrofit=rf,
                                           temperature=cold)[0]
    with pytest.raises(ValueError, match=r"limit must be > 0"):
        maxima.checked_peak(VINIVAL, A2, s, -1.0)


@pytest.mark.parametrize("make", [lambda: design.Procedure(refine=1),
                                  lambda: catalogue.Study(line_speed=70.0, refine="yes")])
def test_refine_must_be_a_bool(make):
    with pytest.raises(ValueError, match=r"refine must be True or False, got"):
        make()


def test_catalogue_refined_bare_peaks_and_store_identity():
    deck = catalogue.deck(12.0, 14.77, 12000.0)
    kw = dict(line_speed=300 * KMH, speed_step=9 * KMH, trains=(A2, trains.hslm_a(1)),
              screen_only=True)
    plain = catalogue.assess(deck, catalogue.Study(**kw))
    fine = catalogue.assess(deck, catalogue.Study(**kw, refine=True))
    s = catalogue.Study(**kw).speeds
    for i, t in enumerate(kw["trains"]):
        m = maxima.maximum(deck, t, s)
        assert fine.bare_peak[i] == m.acceleration and fine.bare_speed[i] == m.speed
        assert plain.bare_peak[i] == m.grid_acceleration
    grid = catalogue.Grid(spans=(12.0,), frequencies=1, masses=(12000.0,))
    a = store.describe(grid, catalogue.Study(**kw))
    b = store.describe(grid, catalogue.Study(**kw, refine=True))
    assert "refine" not in a and b["refine"] is True


def test_cli_envelope_refine_prints_the_refined_maximum(capsys):
    argv = ["envelope", "--bridge", "data/bridges/vinival.toml", "--train", "HSLM-A2",
            "--speeds", "144:306:9", "--refine"]
    assert main(argv) == 0
    out = capsys.readouterr().out.splitlines()
    m = maxima.maximum(VINIVAL, A2, np.arange(144, 306 + 1e-9, 9) * KMH)
    line = next(ln for ln in out if ln.startswith("max HSLM-A2:"))
    assert line.startswith(f"max HSLM-A2: {m.acceleration:.4f} m/s^2 at {m.speed_kmh:.2f} km/h, "
                           f"maximum over 144-306 km/h")
    assert line.startswith("max HSLM-A2: 6.158")
    disp = out[out.index(line) + 1]
    assert f"{1e3 * m.displacement:.3f} mm at {3.6 * m.displacement_speed:.2f} km/h" in disp
    verdict = next(ln for ln in out if ln.startswith("  HSLM-A2: EXCEEDED"))
    assert f"max {m.acceleration:.4f} m/s^2 at {m.speed_kmh:.2f} km/h" in verdict
    assert f"{-m.margin(3.5):.1%} over the limit" in verdict


def test_cli_envelope_refine_finds_an_excess_between_the_grid_speeds(capsys):
    # the 9 km/h grid's top is 5.50 m/s^2, the resonance's 6.16: a limit of 6 is exceeded between
    assert main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds",
                 "144:306:9", "--limit", "6", "--refine"]) == 0
    out = capsys.readouterr().out
    assert "HSLM-A2: EXCEEDED between the grid's speeds, every one of which is within it (max 6.158" in out
    assert main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds",
                 "144:306:9", "--limit", "6"]) == 0
    out = capsys.readouterr().out
    assert "within the limit at every speed of the grid (max 5.5007 m/s^2 on the grid's speeds" in out


def test_cli_refine_with_a_signature_method_is_refused(capsys):
    msg = _error(capsys, ["envelope", "--bridge", "vinival", "--train", "HSLM-A2",
                          "--method", "lir", "--refine"])
    assert "--refine refines the time integration's maxima" in msg
