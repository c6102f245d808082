import numpy as np
import pytest

from vedlib import beams, dynamics, trains
from vedlib.moving_loads import modal_force
from oracles import fryba_single_force

VINIVAL = beams.load("vinival")
ONE = trains.Train(name="one", axle_positions=[0.0], axle_loads=[1e5])


@pytest.mark.parametrize("n_modes", [1, 3])
@pytest.mark.parametrize("resonant", [False, True])
def test_single_force_against_fryba(n_modes, resonant):
    b = VINIVAL
    # resonant: the load frequency πv/L equals ω_1; otherwise a typical 50 m/s
    v = b.omega(1) * b.length / np.pi if resonant else 50.0
    r = dynamics.passage(b, ONE, v, n_modes=n_modes, cutoff_frequency=None)
    d, a = fryba_single_force(b, 1e5, v, r.time, n_modes=n_modes)
    scale_d, scale_a = np.abs(d).max(), np.abs(a).max()
    # linear interpolation of the load: relative error ≈ (ω dt)²/12 ≈ 3e-4 at 100 steps per period
    assert np.abs(r.midspan_displacement - d).max() < 1e-3 * scale_d
    assert np.abs(r.midspan_acceleration - a).max() < 2e-3 * scale_a
    # the free vibration after the force has left is part of the record
    assert r.time[-1] > b.length / v + 2.9 / b.frequency(1)


def test_exact_recurrence_converges_to_fryba_at_second_order():
    b, v = VINIVAL, 60.0
    errs = []
    for dt in (2e-4, 1e-4, 5e-5):
        r = dynamics.passage(b, ONE, v, dt=dt)
        d, _ = fryba_single_force(b, 1e5, v, r.time)
        errs.append(np.abs(r.midspan_displacement - d).max())
    order = np.log2(errs[0] / errs[1]), np.log2(errs[1] / errs[2])
    assert 1.8 < order[0] < 2.2 and 1.8 < order[1] < 2.2


def test_newmark_is_second_order_and_agrees_with_exact():
    b, t, v = VINIVAL, trains.hslm_a(2), 61.0
    ref = dynamics.passage(b, t, v, dt=2e-5)
    errs = []
    for dt in (4e-4, 2e-4, 1e-4):
        r = dynamics.passage(b, t, v, dt=dt, method="newmark")
        n = int(round(dt / 2e-5))
        errs.append(np.abs(r.midspan_acceleration - ref.midspan_acceleration[::n][: r.time.size]).max())
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((order > 1.8) & (order < 2.3)), order
    # at the default step the two integrators give the same peak to 1 %
    e = dynamics.passage(b, t, v)
    nm = dynamics.passage(b, t, v, method="newmark")
    assert nm.peak_acceleration == pytest.approx(e.peak_acceleration, rel=1e-2)


def test_static_limit():
    b = VINIVAL
    r = dynamics.passage(b, ONE, 0.2)        # 0.2 m/s: quasi-static
    i = np.argmin(np.abs(r.time * 0.2 - b.length / 2))  # force at midspan
    static = b.static_midspan_deflection(1e5)
    # one mode carries 48/π⁴ = 98.6 % of the static midspan deflection; 5 modes 99.96 %
    one = 2 * 1e5 / (b.mass_per_length * b.length * b.omega(1) ** 2)
    assert r.midspan_displacement[i] == pytest.approx(one, rel=2e-3)
    r5 = dynamics.passage(b, ONE, 0.2, n_modes=5, cutoff_frequency=None, dt=2e-4)
    i5 = np.argmin(np.abs(r5.time * 0.2 - b.length / 2))
    assert r5.midspan_displacement[i5] == pytest.approx(static, rel=1e-3)
    assert r5.midspan_displacement[i5] > 0       # downward, the direction of the load


def test_modal_force_eq10h():
    t = np.linspace(0, 1.0, 101)
    tr = trains.Train(name="two", axle_positions=[0.0, 4.0], axle_loads=[1e5, 2e5])
    Q = modal_force(tr, 9.7, 20.0, t, n_modes=2)
    for j in (1, 2):
        ref = np.zeros_like(t)
        for p, P in ((0.0, 1e5), (4.0, 2e5)):
            x = 20.0 * t - p
            on = (x >= 0) & (x <= 9.7)
            ref[on] += P * np.sin(j * np.pi * x[on] / 9.7)
        np.testing.assert_allclose(Q[:, j - 1], ref, atol=1e-6)


@pytest.mark.parametrize("k", range(1, 11))
def test_hslm_resonance_speeds(k):
    """HSLM-A trains peak at v = n0 D / i: the i-th resonance of the first mode.

    A resonance is cancelled where the span or the bogie filters the wavelength λ = D/i:
    cos(πL/λ) = 0 or cos(πd/λ) = 0 (Frýba; EN 1991-2 Annex E); those are skipped, the others
    must show a clear peak at the resonance speed.
    """
    b = VINIVAL
    t = trains.hslm_a(k)
    D, d = {1: (18, 2.0), 2: (19, 3.5), 3: (20, 2.0), 4: (21, 3.0), 5: (22, 2.0), 6: (23, 2.0),
            7: (24, 2.0), 8: (25, 2.5), 9: (26, 2.0), 10: (27, 2.0)}[k]
    f0 = b.frequency(1)
    checked = 0
    for i in (2, 3, 4, 5):
        lam = D / i
        if abs(np.cos(np.pi * b.length / lam)) < 0.5 or abs(np.cos(np.pi * d / lam)) < 0.5:
            continue
        v_res = f0 * D / i
        v = np.linspace(0.93 * v_res, 1.07 * v_res, 71)
        peaks = dynamics.envelope(b, t, v)
        v_peak = v[np.argmax(peaks)]
        # the peak sits at the resonance speed within 1 % (damping shifts it slightly)
        assert v_peak == pytest.approx(v_res, rel=0.01), (i, v_peak, v_res)
        assert peaks.max() > 1.25 * peaks[[0, -1]].max()     # a peak, not a slope
        checked += 1
    assert checked >= 1


def test_envelope_matches_passages():
    b, t = VINIVAL, trains.hslm_a(2)
    sp = np.array([55.0, 61.0, 70.0])
    env = dynamics.envelope(b, t, sp)
    ps = [dynamics.passage(b, t, v).peak_acceleration for v in sp]
    np.testing.assert_allclose(env, ps, rtol=1e-13)


def test_bad_input():
    with pytest.raises(ValueError, match=r"speed must be > 0 \[m/s\], got 0.0"):
        dynamics.passage(VINIVAL, ONE, 0.0)
    with pytest.raises(ValueError, match=r"speed must be > 0 \[m/s\], got -5"):
        dynamics.passage(VINIVAL, ONE, -5)
    with pytest.raises(ValueError, match=r"speeds must be > 0 \[m/s\]"):
        dynamics.envelope(VINIVAL, ONE, [10.0, -1.0])
    with pytest.raises(ValueError, match=r"dt must be <= 7.8\d*e-03 s .* got 0.01"):
        dynamics.passage(VINIVAL, ONE, 50.0, dt=0.01)
    with pytest.raises(ValueError, match=r"dt must be > 0 \[s\], got -0.1"):
        dynamics.passage(VINIVAL, ONE, 50.0, dt=-0.1)
    with pytest.raises(ValueError, match="n_modes must be an integer >= 1, got 0"):
        dynamics.passage(VINIVAL, ONE, 50.0, n_modes=0)
    with pytest.raises(ValueError, match="method must be 'exact' or 'newmark'"):
        dynamics.passage(VINIVAL, ONE, 50.0, method="rk4")
    with pytest.raises(ValueError, match="train must be a vedlib.trains.Train"):
        dynamics.passage(VINIVAL, [0.0, 3.0], 50.0)
    with pytest.raises(ValueError):
        trains.Train(name="empty", axle_positions=[], axle_loads=[])


# --- envelopes over many trains (one dispatch to the threads) -----------------------------------

def test_envelopes_equal_envelope_per_train_any_workers():
    from vedlib import beams, dynamics, trains
    deck = beams.load("vinival")
    ts = [trains.hslm_a(k) for k in (1, 4, 10)] + trains.real_trains()
    speeds = np.linspace(150.0, 300.0, 7) / 3.6
    ref = {t.name: dynamics.envelope(deck, t, speeds, workers=1) for t in ts}
    for w in (1, 2, 3, 8):                      # 8 workers > 7 speeds
        got = dynamics.envelopes(deck, ts, speeds, workers=w)
        assert list(got) == [t.name for t in ts]
        for name in ref:
            np.testing.assert_array_equal(got[name], ref[name])
    # one passage per speed, independently: the oracle is not the same code path
    t = ts[1]
    np.testing.assert_allclose(ref[t.name][3], dynamics.passage(deck, t, speeds[3]).peak_acceleration,
                               rtol=1e-12)


def test_envelopes_options_and_errors():
    from vedlib import beams, dynamics, trains
    deck = beams.load("vinival")
    a2 = trains.hslm_a(2)
    s = np.array([200.0, 220.0]) / 3.6
    got = dynamics.envelopes(deck, [a2], s, n_modes=3, cutoff_frequency=None)
    np.testing.assert_array_equal(got[a2.name], dynamics.envelope(deck, a2, s, n_modes=3,
                                                                   cutoff_frequency=None))
    with pytest.raises(ValueError, match="distinct names"):
        dynamics.envelopes(deck, [a2, trains.hslm_a(2)], s)
    with pytest.raises(ValueError, match="at least one train"):
        dynamics.envelopes(deck, [], s)
    with pytest.raises(ValueError, match="workers must be >= 1, got 0"):
        dynamics.envelopes(deck, [a2], s, workers=0)
    with pytest.raises(ValueError, match="apply only with a retrofit"):
        dynamics.envelopes(deck, [a2], s, kelvin=True)


# --- the matrix exponential behind the exact recurrence -----------------------------------------

def test_expm_closed_forms_and_scipy():
    from scipy.linalg import expm
    from vedlib.integrate import _expm
    for th in (1e-3, 0.4, 3.0, 40.0):                    # rotation generator: cos / sin exactly
        E = _expm(np.array([[0.0, th], [-th, 0.0]]))
        np.testing.assert_allclose(E, [[np.cos(th), np.sin(th)], [-np.sin(th), np.cos(th)]],
                                   rtol=0, atol=1e-13 * max(1.0, th))
    N = np.diag([1.0, 2.0, 3.0], 1)                      # nilpotent: the series ends
    np.testing.assert_allclose(_expm(N), np.eye(4) + N + N @ N / 2 + N @ N @ N / 6, rtol=1e-15)
    np.testing.assert_allclose(_expm(np.diag([-30.0, 0.0, 2.5])), np.diag(np.exp([-30.0, 0.0, 2.5])),
                               rtol=1e-13)
    rng = np.random.default_rng(3)
    for _ in range(20):
        F = rng.standard_normal((4, 4)) * rng.uniform(0.01, 5.0)
        np.testing.assert_allclose(_expm(F), expm(F), rtol=1e-12, atol=1e-14 * np.abs(expm(F)).max())


def test_exact_coefficients_free_vibration_closed_form():
    """A is the free response of the damped oscillator over one step (q0 = 1 or q̇0 = 1)."""
    from vedlib.integrate import exact_coefficients
    w, z, h = 2 * np.pi * 3.2, 0.02, 7.8e-4 * 7
    wd = w * np.sqrt(1 - z * z)
    A, B = exact_coefficients([w], z, h)
    e = np.exp(-z * w * h)
    c, s = np.cos(wd * h), np.sin(wd * h)
    ref = e * np.array([[c + z * w / wd * s, s / wd], [-w * w / wd * s, c - z * w / wd * s]])
    np.testing.assert_allclose(A[0], ref, rtol=1e-13)
    # a constant load p settles to p/w²: B (p, p) is the step response to constant p
    step = B[0] @ np.array([1.0, 1.0])
    np.testing.assert_allclose(step[0], (1 - ref[0, 0]) / w ** 2, rtol=1e-12)


# --- the bare kernel against the one-speed kernel (vedlib_benchmarks.baseline), bit for bit -------

@pytest.mark.parametrize("n_modes, cutoff", [(1, 30.0), (4, None)])
def test_bare_kernel_is_the_one_speed_baseline_bit_for_bit(n_modes, cutoff):
    """`integrate.bare_exact` (blocks, modes in turn, the axle window moved only when an axle
    enters or leaves, no displacement sum for an envelope) must give the numbers of
    `baseline.bare_exact_v1` exactly: same operations in the same order."""
    from vedlib import modal
    from vedlib_benchmarks import baseline
    from vedlib.bare import ModalArrays
    from vedlib.integrate import bare_exact, envelope_exact
    from vedlib.moving_loads import load_table
    deck = VINIVAL
    setup = modal.modal_setup(deck, n_modes, None, cutoff)
    arrays = ModalArrays.of(deck, setup)    # unpacked, the leading arguments of the baselines
    speeds = np.array([120.0, 162.0, 221.0, 300.0, 420.0]) / 3.6
    for t in (trains.hslm_a(2), trains.hslm_a(9), trains.load("ICE2"), ONE):
        tab = load_table(t, deck.length, setup.n_modes)
        got, both, ref = np.empty((1, speeds.size)), np.empty((2, speeds.size)), np.empty(speeds.size)
        args = (*arrays, tab)
        envelope_exact(arrays, tab, speeds, setup.dt, setup.tail, got)
        envelope_exact(arrays, tab, speeds, setup.dt, setup.tail, both)   # with displacements
        baseline.envelope_exact_v1(*args, speeds, setup.dt, setup.tail, ref)
        np.testing.assert_array_equal(got[0], ref, err_msg=t.name)
        np.testing.assert_array_equal(both[0], ref, err_msg=t.name)
        n = modal.step_count(tab.positions[-1], deck.length, speeds[1], setup.dt, setup.tail)
        d, a, d1, a1 = (np.empty(n) for _ in range(4))
        peaks = bare_exact(arrays, tab, speeds[1], setup.dt, n, d, a)
        assert peaks == baseline.bare_exact_v1(*args, speeds[1], setup.dt, n, d1, a1)
        np.testing.assert_array_equal(d, d1)
        np.testing.assert_array_equal(a, a1)
        assert peaks[1] > 0.0
        assert both[1, 1] == peaks[1]          # the envelope's displacement: the stored one's
