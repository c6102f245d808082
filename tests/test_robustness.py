"""Where the damper material is valid, and what a run may cost.

* The material record states the temperature range its constants are meant for, with its
  source; outside it vedlib computes, warns (`ved.ExtrapolationWarning`, a UserWarning naming
  the range) and flags every result record that used it (``extrapolated=True``). Inside it, and
  in the pure formulas (`ved.modulus`, `ved.complex_modulus`), nothing is said.
* An envelope keeps only peaks: its memory does not grow with the number of steps (1 km/h, a
  1,000-axle train). A run over `dynamics.MAX_STEPS` steps is refused before it starts, with
  the estimate.
"""
import dataclasses
import tracemalloc
import warnings

import numpy as np
import pytest

from vedlib import beams, design, dynamics, modal, retrofit, sections, sweep, trains, ved

DECK = beams.load("vinival")
A2 = trains.hslm_a(2)
RF = retrofit.load("vinival-h107")
MAT = RF.material
SHORT = trains.Train("two axles", [0.0, 3.0], [1e5, 1e5])


@pytest.fixture
def no_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


# ---------------------------------------------------------------- the record

def test_tsai_lee_record_states_its_range_and_source():
    mat = ved.load("tsai-lee")
    assert mat.temperature_range == (0.0, 40.0)
    src = mat.temperature_range_source
    assert "range of use" in src and "6.1" in src and "6.3" in src
    assert "not a fitting range" in src                   # said plainly: none was found
    assert RF.material == mat                             # the retrofits use this record
    assert issubclass(ved.ExtrapolationWarning, UserWarning)


def test_extrapolated_is_outside_the_closed_range():
    for T, out in ((0.0, False), (40.0, False), (20.0, False), (-1e-9, True), (40.000001, True),
                   (-40.0, True), (90.0, True)):
        assert MAT.extrapolated(T) is out, T
    no_range = dataclasses.replace(MAT, temperature_range=None, temperature_range_source="")
    assert not no_range.extrapolated(-273.0)
    with pytest.raises(ValueError, match=r"temperature must be finite \[degC\], got nan"):
        MAT.extrapolated(float("nan"))


@pytest.mark.parametrize("value, match", [
    ((40.0, 0.0), r"temperature_range must have T_min <= T_max \[degC\], got \(40.0, 0.0\)"),
    ((0.0,), r"temperature_range must be None or a pair \(T_min, T_max\) \[degC\], got \(0.0,\)"),
    ("0-40", r"temperature_range must be None or a pair"),
    ((0.0, float("nan")), r"temperature_range\[1\] must be finite \[degC\], got nan"),
    ((None, 40.0), r"temperature_range\[0\] must be a real number \[degC\], got None"),
])
def test_bad_temperature_range(value, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(MAT, temperature_range=value)


def test_user_file_range_keys(tmp_path):
    base = "A0 = 1e5\namplitude = 2\nalpha = 0.5\nbeta = 0\ntheta = 0\nT0 = 20\n"
    p = tmp_path / "mine.toml"
    p.write_text(base)
    m = ved.load(p)
    assert m.temperature_range is None and m.temperature_range_source == ""
    p.write_text(base + 'temperature_range = [-10, 50]\ntemperature_range_source = "my tests"\n')
    m = ved.load(p)
    assert m.temperature_range == (-10.0, 50.0) and m.temperature_range_source == "my tests"
    p.write_text(base + "temperature_range = [50, -10]\n")
    with pytest.raises(ValueError, match=r"mine\.toml: temperature_range must have T_min <= T_max"):
        ved.load(p)
    p.write_text(base + 'temperature_range_source = "orphan"\n')
    with pytest.raises(ValueError, match="temperature_range_source is given without temperature_range"):
        ved.load(p)


# ---------------------------------------------------------------- warnings and flags

@pytest.mark.parametrize("T", [-40.0, 90.0])
def test_passage_outside_the_range_warns_and_is_flagged(T):
    with pytest.warns(ved.ExtrapolationWarning, match=rf"a passage at {T:g} degC uses the "
                      r"material .* outside its temperature range 0 to 40 degC \(the paper's "
                      r"range of use") as rec:
        r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, temperature=T)
    assert len(rec) == 1 and rec[0].filename == __file__      # points at the caller's line
    assert r.extrapolated is True
    assert np.all(np.isfinite(r.midspan_acceleration))
    with pytest.warns(ved.ExtrapolationWarning) as rec:      # through dynamics.passage too
        r2 = dynamics.passage(DECK, A2, 61.0, retrofit=RF, temperature=T)
    assert rec[0].filename == __file__ and r2.extrapolated is True
    np.testing.assert_array_equal(r2.midspan_acceleration, r.midspan_acceleration)


def test_every_computation_outside_the_range_warns():
    T = -40.0
    sp = np.array([61.0])
    calls = {
        "an envelope": lambda: dynamics.envelope(DECK, SHORT, sp, retrofit=RF, temperature=T),
        "an envelope (dynamics)": lambda: dynamics.envelope(DECK, SHORT, sp, retrofit=RF,
                                                            temperature=T),
        "repeated passages": lambda: dynamics.repeated_passages(
            DECK, SHORT, 61.0, 2, retrofit=RF, temperature=T
        ),
        "ved.stress": lambda: ved.stress(MAT, np.linspace(0.0, 0.01, 50), 1e-3, T),
        "ved.hysteresis": lambda: ved.hysteresis(MAT, T, 12.8, 0.05, 2, 40),
        "ved.kelvin_equivalent": lambda: ved.kelvin_equivalent(MAT, T, 12.8, 0.05, 2, 2, 40),
        "ved.kelvin_procedure": lambda: ved.kelvin_procedure(MAT, T, 12.8, 0.05, [40, 50], [2]),
        "sweep": lambda: sweep.run([sweep.Case(DECK, SHORT, (61.0,), RF, T)], workers=1),
    }
    for what, call in calls.items():
        with pytest.warns(ved.ExtrapolationWarning, match=r"-40 degC .* 0 to 40 degC") as rec:
            out = call()
        assert len(rec) == 1, (what, [str(w.message) for w in rec])
        if what == "repeated passages":
            assert out.extrapolated is True
    opt = None
    with pytest.warns(ved.ExtrapolationWarning):
        opt = design.optimum_area(DECK, SHORT, sp, RF, T, bounds=(0.05, 0.2), xtol=0.05)
    assert opt.extrapolated is True


def test_design_records_are_flagged():
    kelvin = (4.448e6, 1.19)                               # given: no Kelvin fit runs
    with pytest.warns(ved.ExtrapolationWarning):
        assert design.chain_check(DECK, SHORT, [61.0], RF, -40.0, kelvin=kelvin).extrapolated
    fam = sections.load("aashto_pci")
    opts = dict(limit=100.0, kelvin=kelvin)                   # accepted at once
    with pytest.warns(ved.ExtrapolationWarning, match="50 degC"):
        d = design.dimension(DECK, [SHORT], [61.0], fam, RF, temperatures=(0.0, 50.0), **opts)
    assert d.extrapolated is True and d.retrofit is not None
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not design.chain_check(DECK, SHORT, [61.0], RF, 40.0, kelvin=kelvin).extrapolated
        assert not design.dimension(DECK, [SHORT], [61.0], fam, RF, temperatures=(0.0, 40.0),
                                    **opts).extrapolated


def test_inside_the_range_nothing_is_said_or_flagged(no_warnings):
    for T in (0.0, 5.0, 20.0, 40.0):                      # the book's temperatures
        assert dynamics.passage(DECK, SHORT, 61.0, retrofit=RF, temperature=T).extrapolated is False
        dynamics.envelope(DECK, SHORT, [61.0], retrofit=RF, temperature=T)
        assert dynamics.repeated_passages(
            DECK, SHORT, 61.0, 1, retrofit=RF, temperature=T
        ).extrapolated is False
        ved.kelvin_equivalent(MAT, T, 12.8, 0.05, 2, 2, 40)
    assert design.optimum_area(DECK, SHORT, [61.0], RF, 20.0, bounds=(0.05, 0.2),
                               xtol=0.05).extrapolated is False
    assert dynamics.passage(DECK, SHORT, 61.0).extrapolated is False      # no dampers


def test_formulas_and_kelvin_dampers_do_not_warn(no_warnings):
    # Eq. (3) and the steady-state modulus are formulas: plotting them over any range is fine
    T = np.linspace(-40.0, 90.0, 14)
    assert np.all(np.isfinite(ved.modulus(MAT, T)))
    assert np.all(np.isfinite(ved.complex_modulus(MAT, T, 12.8)))
    # Kelvin dampers have given constants: the temperature is not used
    r = dynamics.passage(DECK, SHORT, 61.0, retrofit=RF, temperature=-40.0, damper_model="kelvin",
                        kelvin=(4.448e6, 1.19))
    assert r.extrapolated is False
    # a material without a recorded range extrapolates nothing
    free = dataclasses.replace(RF, material=dataclasses.replace(MAT, temperature_range=None,
                                                                temperature_range_source=""))
    assert dynamics.passage(DECK, SHORT, 61.0, retrofit=free, temperature=-40.0).extrapolated is False


def test_extrapolation_changes_no_number():
    """The flag and the warning only describe: the numbers are those of Eq. (3) as before."""
    no_range = dataclasses.replace(RF, material=dataclasses.replace(
        MAT, temperature_range=None, temperature_range_source=""))
    with pytest.warns(ved.ExtrapolationWarning):
        flagged = dynamics.passage(DECK, SHORT, 61.0, retrofit=RF, temperature=-40.0)
    plain = dynamics.passage(DECK, SHORT, 61.0, retrofit=no_range, temperature=-40.0)
    np.testing.assert_array_equal(flagged.midspan_acceleration, plain.midspan_acceleration)


# ---------------------------------------------------------------- bounded cost

def _peak_memory(call):
    """Peak of the memory traced by Python while ``call()`` runs [bytes] (numpy arrays
    included), after a first call that compiles and caches what it needs."""
    call()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        call()
        return tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()


def test_envelope_memory_does_not_grow_with_the_steps():
    """Ten times the steps (1 km/h against 10 km/h): a stored passage needs 24 bytes more per
    step (time, displacement, acceleration), an envelope nothing more: only peaks are kept, and
    the fractional history is a ring buffer and a sum of exponentials."""
    slow, fast = 1.0 / 3.6, 10.0 / 3.6
    n_slow = dynamics.passage(DECK, SHORT, slow, retrofit=RF).time.size
    n_fast = dynamics.passage(DECK, SHORT, fast, retrofit=RF).time.size
    assert n_slow > 9 * n_fast
    grown = 24 * (n_slow - n_fast)                           # [bytes], about 1.3 MB
    stored = [_peak_memory(lambda v=v: dynamics.passage(DECK, SHORT, v, retrofit=RF)) for v in (slow, fast)]
    assert stored[0] - stored[1] > 0.9 * grown               # the measure sees a record grow
    for history in ("fast", "window"):
        env = [_peak_memory(lambda v=v: dynamics.envelope(DECK, SHORT, [v], retrofit=RF, history=history,
                                                         memory=0.2, workers=1))
               for v in (slow, fast)]
        assert env[0] - env[1] < 0.05 * grown, (history, env)
    bare = [_peak_memory(lambda v=v: dynamics.envelope(DECK, SHORT, [v], workers=1))
            for v in (slow, fast)]
    assert bare[0] - bare[1] < 0.05 * grown


def test_thousand_axle_train_envelope_memory_does_not_grow_with_the_steps():
    rng = np.random.default_rng(18)
    gaps = rng.uniform(1.0, 30.0, 999)                       # [m]
    train = trains.Train("1000 axles", np.concatenate(([0.0], np.cumsum(gaps))),
                         rng.uniform(5e4, 2.5e5, 1000))
    opts = dict(n_modes=1, n_aux_modes=1, workers=1)
    speeds = (420.0 / 3.6, 210.0 / 3.6)                      # [m/s]
    setup = dynamics.modal_setup(DECK, 1)
    n = [modal.n_steps(train, DECK.length, v, setup.dt, setup.tail) for v in speeds]
    assert n[1] > 1.9 * n[0]                                 # twice the steps (3.4e5)...
    peaks = [_peak_memory(lambda v=v: dynamics.envelope(DECK, train, [v], retrofit=RF, **opts))
             for v in speeds]
    assert abs(peaks[1] - peaks[0]) < 0.05 * 24 * (n[1] - n[0])   # ...and no more memory
    assert peaks[1] < 2e6                                    # load table, state: under 2 MB
    e = dynamics.envelope(DECK, train, speeds)
    assert np.all(np.isfinite(e)) and np.all(e > 0)


def test_too_many_steps_are_refused_before_the_run_with_the_estimate():
    v = 1e-3                                                 # [m/s]: 5.2e8 steps
    expected = r"speed 0.001 m/s needs 522,\d{3},\d{3} time steps .* more than MAX_STEPS = 20,000,000"
    calls = (lambda: dynamics.passage(DECK, A2, v),
             lambda: dynamics.envelope(DECK, A2, [61.0, v]),
             lambda: dynamics.envelopes(DECK, [SHORT, A2], [61.0, v]),
             lambda: dynamics.passage(DECK, A2, v, retrofit=RF),
             lambda: dynamics.envelope(DECK, A2, [61.0, v], retrofit=RF),
             lambda: dynamics.repeated_passages(DECK, A2, v, 3, retrofit=RF))
    for call in calls:        # the estimate in the message exists only before a run
        with pytest.raises(ValueError, match=expected):
            call()
    with pytest.raises(ValueError, match=r"GB of stored histories"):
        dynamics.passage(DECK, A2, v, retrofit=RF, record=True)
    with pytest.raises(ValueError, match=r"needs 5.22e\+305 time steps"):    # no overflow
        dynamics.passage(DECK, A2, 1e-300)


def test_max_steps_is_the_limit_and_can_be_raised(monkeypatch):
    n = dynamics.passage(DECK, SHORT, 61.0).time.size
    monkeypatch.setattr(dynamics, "MAX_STEPS", n)
    assert dynamics.passage(DECK, SHORT, 61.0).time.size == n          # exactly at the limit
    assert dynamics.passage(DECK, SHORT, 61.0, retrofit=RF).time.size == n
    monkeypatch.setattr(dynamics, "MAX_STEPS", n - 1)
    with pytest.raises(ValueError, match=rf"needs {n:,} time steps .* MAX_STEPS = {n - 1:,}"):
        dynamics.passage(DECK, SHORT, 61.0)
    with pytest.raises(ValueError, match="MAX_STEPS"):
        dynamics.envelope(DECK, SHORT, [61.0], retrofit=RF)


def test_book_speeds_are_far_from_the_limit():
    """The slowest passage of the book and of the paper's grids: 0.5 m/s of one axle at
    dt = 1e-4 s (Appendix A.1), 144 km/h of HSLM-A2 (the Fig. 7 grid)."""
    one = trains.Train("one axle", [0.0], [1.7e5])
    assert modal.n_steps(one, DECK.length, 0.5, 1e-4, 3 / DECK.frequency(1)) < 0.02 * dynamics.MAX_STEPS
    setup = dynamics.modal_setup(DECK, 4)
    assert modal.n_steps(A2, DECK.length, 144 / 3.6, setup.dt, setup.tail) < 0.001 * dynamics.MAX_STEPS
