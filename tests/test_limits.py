"""Physical limits of the retrofitted deck with the fractional dampers (Eqs 3-9), with tolerances.

* Damper area -> 0: the deck tends to the bare deck, the deviation falling in proportion to the
  area (a first-order perturbation); the auxiliary beam, loaded only through the dampers, moves
  in proportion to the area too.
* Area -> infinity, or thickness -> 0: the two beams lock together; the response tends to that of
  the locked pair (`vedlib.paper.reconstruct.locked_pair`), its free vibration to the pair's frequency
  and its peak to the pair's resonance speed f_L D / k of an HSLM train (`reconstruct.limits`).
* A very slow passage: the retrofitted deck deflects between the locked pair and the bare deck.

The Kelvin counterparts (rigid and absent Kelvin dampers) are in test_reconstruct.py. The
coupled system is integrated by Newmark's average acceleration; where a limit is a Newmark run
of the same dt, the tolerance is round-off or the perturbation itself; where it is the exact
recurrence (`reconstruct.limits`), Newmark's O(dt²) error at 100 steps per period is added:
period elongation (ω dt)²/12, 4e-4 here, and a peak error of about 2e-3.
"""
import math

import numpy as np
import pytest

from vedlib import beams, dynamics, retrofit, trains
from vedlib.paper import reconstruct as rc
from oracles import static_midspan_deflection

DECK = beams.load("vinival")
A2 = trains.hslm_a(2)
RF = retrofit.load("vinival-h107")
LOCKED = rc.locked_pair(DECK, RF.auxiliary_beam)
#: Characteristic (coach) length D [m] of HSLM-A2 and HSLM-A5 (EN 1991-2, Table E.1).
COACH = {2: 19.0, 5: 22.0}


def _rel(a, b):
    """max |a - b| / max |b|."""
    return np.abs(a - b).max() / np.abs(b).max()


def _free_frequency(p, after):
    """Frequency [Hz] of the midspan free vibration of passage ``p`` from ``after`` [s] on:
    half the number of zero crossings per unit time (crossings interpolated linearly)."""
    keep = p.time > after
    t, d = p.time[keep], p.midspan_displacement[keep]
    i = np.flatnonzero(np.sign(d[1:]) != np.sign(d[:-1]))
    tz = t[i] - d[i] * (t[i + 1] - t[i]) / (d[i + 1] - d[i])
    return (tz.size - 1) / (2.0 * (tz[-1] - tz[0]))


# ---------------------------------------------------------------- area -> 0

@pytest.mark.parametrize("T", [0.0, 20.0, 40.0])
def test_vanishing_damper_area_tends_to_the_bare_deck(T):
    """S -> 0 at the bare deck's 4th resonance (61 m/s): against the bare deck's Newmark run of
    the same dt the deviation is c S, c constant to 5 % from 1e-5 to 1e-9 m²; at 1e-9 m² the peak
    is the bare deck's exact-recurrence peak within Newmark's error (0.2 %)."""
    v = 61.0
    bare = dynamics.passage(DECK, A2, v, n_modes=4, method="newmark")
    exact = dynamics.passage(DECK, A2, v)
    dev, aux = {}, {}
    for S in (1e-5, 1e-7, 1e-9):
        r = dynamics.passage(DECK, A2, v, retrofit=RF.with_shear_area(S), temperature=T, record=True)
        assert r.dt == bare.dt and r.time.size == bare.time.size
        dev[S] = _rel(r.midspan_acceleration, bare.midspan_acceleration)
        aux[S] = np.abs(r.modal_displacement[:, 4:]).max() / np.abs(r.modal_displacement[:, :4]).max()
    for small, large in ((1e-7, 1e-5), (1e-9, 1e-7)):
        assert dev[large] / dev[small] == pytest.approx(large / small, rel=0.05)
        assert aux[large] / aux[small] == pytest.approx(large / small, rel=0.05)
    assert dev[1e-9] < 1e-6 and aux[1e-9] < 1e-7
    assert r.peak_acceleration == pytest.approx(exact.peak_acceleration, rel=2e-3)


# ---------------------------------------------------------------- area -> infinity

SPEEDS = np.arange(236.0, 262.01, 1.0) / 3.6          # [m/s], around the pair's 4th resonance


@pytest.fixture(scope="module")
def locked_newmark():
    """The locked pair's first-mode envelope by Newmark at the coupled runs' dt and tail."""
    setup = dynamics.modal_setup(DECK, 1)
    return np.array([dynamics.passage(LOCKED, A2, v, n_modes=1, dt=setup.dt, tail=setup.tail,
                                      method="newmark").peak_acceleration for v in SPEEDS])


def test_stiffening_dampers_tend_to_the_locked_pair(locked_newmark):
    """S -> infinity at 0 °C, one mode per beam (the locked pair is then exact): the envelope
    deviates from the pair's by less at each tenfold area, below 3e-4 at 1000 m², peaks at the
    pair's speed, and matches the exact-recurrence bound of `reconstruct.limits` within
    Newmark's error. Thinner layers (S/h up) approach the same limit."""
    lim = rc.limits(DECK, RF, A2, SPEEDS, characteristic_length=COACH[2])
    opts = dict(temperature=0.0, n_modes=1, n_aux_modes=1)
    dev = []
    for S in (1.0, 10.0, 100.0, 1000.0):
        e = dynamics.envelope(DECK, A2, SPEEDS, retrofit=RF.with_shear_area(S), **opts)
        dev.append(np.abs(e / locked_newmark - 1.0).max())
    assert np.all(np.diff(dev) < 0), dev
    assert dev[-1] < 3e-4
    assert SPEEDS[e.argmax()] == SPEEDS[locked_newmark.argmax()] == lim.locked_speed
    assert e.max() == pytest.approx(lim.locked_peak, rel=2e-3)
    dev_h = [np.abs(dynamics.envelope(DECK, A2, SPEEDS, retrofit=RF.with_thickness(h), **opts)
                    / locked_newmark - 1.0).max() for h in (1e-3, 1e-4, 1e-5)]
    assert np.all(np.diff(dev_h) < 0) and dev_h[-1] < 2e-3, dev_h


@pytest.mark.parametrize("T", [0.0, 40.0])
def test_rigid_dampers_vibrate_at_the_locked_pairs_frequency(T):
    """S = 1e4 m², one mode per beam: the beams move together (relative motion < 1e-3 of the
    deck's) and the free vibration after the train has Newmark's frequency of the locked pair,
    2 arctan(ω_L dt/2)/(2π dt) √(1 - ζ_L²), within 2e-5 (the closed form f_L within 1e-3)."""
    r = dynamics.passage(
        DECK,
        A2,
        69.0,
        retrofit=RF.with_shear_area(1e4),
        temperature=T,
        n_modes=1,
        n_aux_modes=1,
        tail=2.0,
        record=True,
    )
    u = r.modal_displacement
    assert np.abs(u[:, 0] - u[:, 1]).max() < 1e-3 * np.abs(u[:, 0]).max()
    f = _free_frequency(r, (A2.axle_positions[-1] + DECK.length) / r.speed + 0.2)
    w = LOCKED.omega(1)
    f_newmark = (2.0 * math.atan(0.5 * w * r.dt) / r.dt / (2.0 * math.pi)
                 * math.sqrt(1.0 - LOCKED.damping_ratio ** 2))
    assert f == pytest.approx(f_newmark, rel=2e-5)
    assert f == pytest.approx(LOCKED.frequency(1), rel=1e-3)


@pytest.mark.parametrize("k", [2, 5])
def test_rigid_dampers_peak_at_the_locked_pairs_resonance_speed(k):
    """HSLM-A2 and A5, S = 1000 m² at 0 °C: the retrofitted envelope peaks where the locked
    pair's does, at one of its resonance speeds f_L D / j (within one grid step, 3 km/h)."""
    train = trains.hslm_a(k)
    speeds = np.arange(150.0, 420.01, 3.0) / 3.6
    lim = rc.limits(DECK, RF, train, speeds, characteristic_length=COACH[k])
    e = dynamics.envelope(
        DECK, train, speeds, retrofit=RF.with_shear_area(1000.0), temperature=0.0, n_modes=1, n_aux_modes=1
    )
    v = speeds[e.argmax()]
    assert v == lim.locked_speed
    j = round(LOCKED.frequency(1) * COACH[k] / v)
    assert abs(v - LOCKED.frequency(1) * COACH[k] / j) < 3.0 / 3.6


def test_large_area_with_the_papers_modes_peaks_at_the_pairs_fourth_resonance():
    """The paper's 4 + 2 modes, 100 m² at 0 °C (the beams nearly locked): the peak sits at the
    locked pair's 4th resonance of HSLM-A2, f_L D / 4 = 248.6 km/h (1 km/h grid)."""
    lim = rc.limits(DECK, RF, A2, SPEEDS, characteristic_length=COACH[2])
    e = dynamics.envelope(DECK, A2, SPEEDS, retrofit=RF.with_shear_area(100.0), temperature=0.0)
    assert abs(SPEEDS[e.argmax()] - lim.locked_resonance_speeds[3]) < 1.0 / 3.6
    # more modes than the pair's one: near the pair's peak, not on it
    assert e.max() == pytest.approx(lim.locked_peak, rel=0.05)


# ---------------------------------------------------------------- quasi-static passage

@pytest.mark.parametrize("T", [0.0, 20.0, 40.0])
def test_slow_passage_deflects_between_the_locked_pair_and_the_bare_deck(T):
    """Two axles at 2 km/h, one mode per beam: the dampers are springs of some stiffness between
    0 and infinity, so the deck's peak deflection lies between the locked pair's static one and
    the bare deck's (their first-mode static deflections, Σ 2 P sin(π a/L) / (m L ω²)); dynamic
    amplification at this speed is of order v / (2 f1 L) = 1e-3."""
    train = trains.Train("two axles", [0.0, 3.0], [1e5, 1e5])
    v = 2.0 / 3.6
    r = dynamics.passage(DECK, train, v, retrofit=RF, temperature=T, n_modes=1, n_aux_modes=1)
    s = v * r.time
    one_mode = lambda b: max(np.sum([2.0 * P * np.sin(np.pi * np.clip(s - p, 0.0, b.length) / b.length)
                                     for p, P in zip(train.axle_positions, train.axle_loads)], axis=0)
                             / (b.mass_per_length * b.length * b.omega(1) ** 2))
    assert one_mode(LOCKED) * (1 - 2e-3) < r.peak_displacement < one_mode(DECK) * (1 + 2e-3)
    # the first mode is nearly all of the beam's static deflection under these loads
    bare = static_midspan_deflection(DECK, train.axle_positions, train.axle_loads, s).max()
    assert one_mode(DECK) == pytest.approx(bare, rel=2e-2)
