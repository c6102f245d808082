"""Physics over random admissible inputs (hypothesis, derandomized, bounded in time).

Random decks span 5–40 m with f1 anywhere in the EN 1991-2 band and ζ of 0.5–5 %; random trains
have 2–80 axles of 50–250 kN, 1–30 m apart; speeds are 20–420 km/h; random retrofits have an
auxiliary beam of 5–100 % of the deck's mass and 0.5–2 times its frequency, 1–4 dampers at
symmetric or arbitrary sections, total areas 1e-6–100 m² and layer thicknesses 1–100 mm, at
0–40 °C. For each:

* every output of a passage is finite;
* the energy balance of a retrofitted passage closes to `ENERGY_RTOL` of the loads' work;
* the bare deck's exact recurrence and Newmark step agree to second order in dt;
* a very slow passage (0.5-2 km/h) follows the static deflection of the moving loads;
* envelopes do not depend on the threads or the executor, bit for bit;
* symmetric dampers leave the auxiliary beam's antisymmetric modes at rest.

A train is cut to the axles that keep a run under a budget of steps (`_fit_train`): the cost of
an example stays bounded whatever is drawn (at fast speeds or on long spans whole trains run).
"""
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vedlib import beams, dynamics, sweep, trains, ved
from vedlib.retrofit import Damper, Retrofit
from oracles import static_midspan_deflection

SETTINGS = dict(deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

#: Energy balance: Newmark's average acceleration and the trapezoid energy of the dampers
#: conserve it exactly step by step, so what remains is the corrector tolerance (1e-10 on G)
#: and round-off: at most ENERGY_RTOL of the loads' work, plus the rounding of the damper
#: energies W themselves, which start at W0 (up to 5e6 J/m³ here) and gain a small increment
#: per step: one unit in the last place of W per step at most, times the dampers' volume
#: (`_energy_tolerance`). Seen on these inputs: below 3e-11 of the work with W0 = 0.
ENERGY_RTOL = 1e-9

MATERIAL = ved.load("tsai-lee")


# ---------------------------------------------------------------- the admissible inputs

def en1991_f1_band(length: float) -> tuple:
    """Limits (lower, upper) [Hz] of the first natural frequency n0 of a simply supported
    railway bridge of span ``length`` L [m], 4 m <= L <= 100 m.

    EN 1991-2:2003, 6.4.4 and Fig. 6.10 (the band of n0 within which the simplified dynamic
    checks apply): upper limit n0 = 94.76 L^-0.748; lower limit n0 = 80 / L for
    4 m <= L <= 20 m and n0 = 23.58 L^-0.592 for 20 m < L <= 100 m.
    """
    upper = 94.76 * length ** -0.748
    lower = 80.0 / length if length <= 20.0 else 23.58 * length ** -0.592
    return lower, upper


@st.composite
def decks(draw):
    """A simply supported deck: span 5–40 m, f1 in the EN 1991-2 band, ζ 0.5–5 %."""
    L = draw(st.floats(5.0, 40.0))                          # [m]
    f1 = draw(st.floats(*en1991_f1_band(L)))                # [Hz]
    m = draw(st.floats(5e3, 3e4))                           # [kg/m]
    zeta = draw(st.floats(0.005, 0.05))                     # [-]
    EI = m * (2.0 * f1 * L * L / math.pi) ** 2              # f1 = π/(2L²) √(EI/m)  [N m²]
    return beams.Beam(L, m, EI, zeta, name="random deck")


@st.composite
def axle_lists(draw, max_axles=80):
    """(positions [m], loads [N]): 2–80 axles of 50–250 kN, 1–30 m apart."""
    n = draw(st.integers(2, max_axles))
    gaps = draw(st.lists(st.floats(1.0, 30.0), min_size=n - 1, max_size=n - 1))
    loads = draw(st.lists(st.floats(5e4, 2.5e5), min_size=n, max_size=n))
    return np.concatenate(([0.0], np.cumsum(gaps))), np.array(loads)


speeds_kmh = st.floats(20.0, 420.0)                         # [km/h]
temperatures = st.floats(0.0, 40.0)                         # [°C]


@st.composite
def retrofits(draw, deck, layout=None):
    """Auxiliary beam and 1–4 dampers on ``deck``; ``layout`` "symmetric" or "arbitrary"."""
    L, f1 = deck.length, float(deck.frequency(1))
    mu = draw(st.floats(0.05, 1.0))                         # mass ratio m_b / m_B [-]
    phi = draw(st.floats(0.5, 2.0))                         # frequency ratio f_b / f_B [-]
    m_b = mu * deck.mass_per_length
    aux = beams.Beam(L, m_b, m_b * (2.0 * phi * f1 * L * L / math.pi) ** 2,
                     draw(st.floats(0.005, 0.05)), name="random auxiliary beam")
    n = draw(st.integers(1, 4))
    layout = layout or draw(st.sampled_from(["symmetric", "arbitrary"]))
    area = 10.0 ** draw(st.floats(-6.0, 2.0))               # total shear area [m²]
    thick = 10.0 ** draw(st.floats(-3.0, -1.0))             # layer thickness [m]
    if layout == "symmetric":                               # mirrored pairs, one at midspan if odd
        xs = draw(st.lists(st.floats(0.05, 0.45), min_size=n // 2, max_size=n // 2))
        shares = draw(st.lists(st.floats(0.2, 1.0), min_size=n // 2 + n % 2,
                               max_size=n // 2 + n % 2))
        w = np.array(shares) / (2.0 * sum(shares[: n // 2]) + sum(shares[n // 2:]))
        dampers = [Damper(x * L, area * s, thick) for x, s in zip(xs, w)]
        dampers += [Damper(L - x * L, area * s, thick) for x, s in zip(xs, w)]
        if n % 2:
            dampers.append(Damper(0.5 * L, area * w[-1], thick))
    else:
        xs = draw(st.lists(st.floats(0.02, 0.98), min_size=n, max_size=n))
        shares = np.array(draw(st.lists(st.floats(0.1, 1.0), min_size=n, max_size=n)))
        dampers = [Damper(x * L, area * s / shares.sum(), thick) for x, s in zip(xs, shares)]
    return Retrofit(aux, MATERIAL, tuple(dampers), name=f"random {layout}")


def _fit_train(positions, loads, deck, speed, dt, tail, max_steps):
    """The axles (at least two) whose passage at ``speed`` [m/s] takes at most ``max_steps``
    steps of ``dt`` [s] with ``tail`` [s] of free vibration, as a Train."""
    longest = speed * (max_steps * dt - tail) - deck.length          # [m] first to last axle
    keep = positions <= max(longest, positions[1])
    return trains.Train("random train", positions[keep], loads[keep])


def _energy_tolerance(passage, retrofit, work):
    """|work - (kinetic + strain + damping + absorbed)| allowed [J] (see `ENERGY_RTOL`)."""
    W = np.abs(passage.damper_energy).max(axis=0)                      # [J/m³] per damper
    volume = np.array([d.shear_area * d.thickness for d in retrofit.dampers])   # [m³]
    rounding = passage.time.size * np.finfo(float).eps * float(np.sum(volume * W))
    return ENERGY_RTOL * work + rounding


def _finite(record, names):
    return [name for name in names if not np.all(np.isfinite(getattr(record, name)))]


# ---------------------------------------------------------------- finite outputs, energy balance

@settings(max_examples=120, **SETTINGS)
@given(data=st.data(), deck=decks(), axles=axle_lists(), v_kmh=speeds_kmh, T=temperatures,
       n_modes=st.integers(1, 3), n_aux=st.integers(1, 3),
       W0=st.one_of(st.just(0.0), st.floats(0.0, 5e6)))
def test_retrofitted_passage_is_finite_and_balances_energy(data, deck, axles, v_kmh, T, n_modes,
                                                           n_aux, W0):
    rf = data.draw(retrofits(deck))
    v = v_kmh / 3.6
    setup = dynamics.modal_setup(deck, n_modes)
    train = _fit_train(*axles, deck, v, setup.dt, setup.tail, 60_000)
    r = dynamics.passage(deck, train, v, retrofit=rf, temperature=T, n_modes=n_modes, n_aux_modes=n_aux,
                        record=True, initial_energy=W0)
    assert not _finite(r, ("midspan_displacement", "midspan_acceleration", "modal_displacement",
                           "modal_velocity", "modal_force", "damper_energy", "damper_force",
                           "final_damper_energy"))
    assert r.extrapolated is False                  # 0-40 °C: inside the material's range
    b = dynamics.energy_balance(r, deck, retrofit=rf)
    work = b.work[-1]
    assert work > 0.0 and b.kinetic[-1] >= 0.0 and b.strain[-1] >= 0.0 and b.structural[-1] >= 0.0
    assert abs(b.residual[-1]) <= _energy_tolerance(r, rf, work)


# ---------------------------------------------------------------- bare deck: two integrators

@settings(max_examples=60, **SETTINGS)
@given(deck=decks(), axles=axle_lists(), v_kmh=speeds_kmh, n_modes=st.integers(1, 3))
def test_exact_recurrence_and_newmark_agree_to_second_order(deck, axles, v_kmh, n_modes):
    """Both integrators converge at second order (exact recurrence: load linear within a step;
    Newmark: period elongation), so their difference falls 4× per halving of dt.

    The passage is kept under 300 periods of the highest counted mode: Newmark's phase error,
    2e-3 rad per period at 100 steps per period, stays small enough for its asymptotic order.
    """
    v = v_kmh / 3.6
    setup = dynamics.modal_setup(deck, n_modes)
    f_top = float(deck.frequency(setup.counted_modes))
    dt = 1.0 / (100.0 * f_top)
    train = _fit_train(*axles, deck, v, dt, setup.tail, 300 * 100)
    diff = []
    for k in (1, 2):
        e = dynamics.passage(deck, train, v, n_modes=n_modes, dt=dt / k, method="exact")
        n = dynamics.passage(deck, train, v, n_modes=n_modes, dt=dt / k, method="newmark")
        assert not _finite(e, ("midspan_displacement", "midspan_acceleration"))
        assert not _finite(n, ("midspan_displacement", "midspan_acceleration"))
        diff.append(np.abs(n.midspan_acceleration - e.midspan_acceleration).max()
                    / np.abs(e.midspan_acceleration).max())
    order = math.log2(diff[0] / diff[1])
    assert 1.9 < order < 2.1, (order, diff)
    assert diff[0] < 0.05                           # and close at 100 steps per period


@settings(max_examples=12, **SETTINGS)
@given(deck=decks(), axles=axle_lists(max_axles=4), v_kmh=st.floats(0.5, 2.0))
def test_slow_passage_follows_the_static_deflection(deck, axles, v_kmh):
    """The midspan deflection of a slow passage, at every instant, is the static deflection of
    the axles where they stand (`oracles.static_midspan_deflection`, the exact beam).

    Five modes, all counted: the modal series misses at most 6.6e-4 of a midspan load's
    deflection (Σ_{j>=7 odd} j^-4 / Σ_{j odd} j^-4). What is dynamic is of the order of the
    speed parameter α = v / (2 f1 L), the ratio of the loading and natural frequencies
    (1e-4-4e-3 here); the tolerance is 1e-3 + 3 α of the largest static deflection. The exact
    recurrence is exact for a load linear within a step, so dt may be coarse: 1/12 of the fifth
    mode's period.
    """
    positions, loads = axles
    v = v_kmh / 3.6
    train = trains.Train("slow train", positions, loads)
    r = dynamics.passage(deck, train, v, n_modes=5, dt=1.0 / (12.0 * deck.frequency(5)),
                         cutoff_frequency=None)
    static = static_midspan_deflection(deck, positions, loads, v * r.time)
    alpha = v / (2.0 * float(deck.frequency(1)) * deck.length)
    assert np.abs(r.midspan_displacement - static).max() <= (1e-3 + 3.0 * alpha) * static.max()


# ---------------------------------------------------------------- threads and executors

@settings(max_examples=15, **SETTINGS)
@given(data=st.data(), deck=decks(), axles=axle_lists(), T=temperatures,
       v_kmh=st.lists(speeds_kmh, min_size=2, max_size=4))
def test_envelopes_do_not_depend_on_threads_or_executor(data, deck, axles, T, v_kmh):
    """Each speed is an independent run on one thread, with its own state: the peaks are the
    same bits on 1, 2 or 3 threads, one passage at a time, or in a sweep on a caller's pool."""
    rf = data.draw(retrofits(deck))
    v = np.array(v_kmh) / 3.6
    setup = dynamics.modal_setup(deck, 2)
    train = _fit_train(*axles, deck, v.min(), setup.dt, setup.tail, 20_000)
    opts = dict(n_modes=2, n_aux_modes=2)
    bare = [dynamics.envelope(deck, train, v, n_modes=2, workers=w) for w in (1, 2, 3)]
    frac = [dynamics.envelope(
        deck, train, v, retrofit=rf, temperature=T, workers=w, **opts
    ) for w in (1, 2, 3)]
    for runs in (bare, frac):
        for other in runs[1:]:
            np.testing.assert_array_equal(other, runs[0])
    # one passage per speed, on this thread: the same peaks
    np.testing.assert_array_equal(
        frac[0], [dynamics.passage(
            deck, train, s, retrofit=rf, temperature=T, **opts
        ).peak_acceleration for s in v])
    np.testing.assert_array_equal(
        bare[0], [dynamics.passage(deck, train, s, n_modes=2).peak_acceleration for s in v])
    # a sweep on a caller's thread pool, speeds split into pieces, equals both
    cases = [sweep.Case(deck, train, tuple(v), None, T, "bare", 2),
             sweep.Case(deck, train, tuple(v), rf, T, "retrofitted", 2)]
    with ThreadPoolExecutor(max_workers=3) as pool:
        swept = sweep.run(cases, executor=pool)
    for got in (swept, sweep.run(cases, workers=2, pieces=2)):
        np.testing.assert_array_equal(got[0], bare[0])
        np.testing.assert_array_equal(got[1], frac[0])


# ---------------------------------------------------------------- symmetry

@settings(max_examples=40, **SETTINGS)
@given(data=st.data(), deck=decks(), axles=axle_lists(), v_kmh=speeds_kmh, T=temperatures,
       n_aux=st.integers(2, 4))
def test_symmetric_dampers_leave_antisymmetric_auxiliary_modes_at_rest(data, deck, axles, v_kmh,
                                                                        T, n_aux):
    """With the deck in its (symmetric) first mode only, dampers at mirrored sections x, L - x
    of equal area and thickness stretch equally and load the auxiliary beam's antisymmetric
    modes (2, 4) with equal and opposite forces: those modes stay at rest, to round-off."""
    rf = data.draw(retrofits(deck, layout="symmetric"))
    v = v_kmh / 3.6
    setup = dynamics.modal_setup(deck, 1)
    train = _fit_train(*axles, deck, v, setup.dt, setup.tail, 30_000)
    r = dynamics.passage(
        deck, train, v, retrofit=rf, temperature=T, n_modes=1, n_aux_modes=n_aux, record=True
    )
    aux = np.abs(r.modal_displacement[:, 1:]).max(axis=0)          # aux modes 1 .. n_aux
    assert aux[0] > 0.0
    assert np.all(aux[1::2] <= 1e-9 * aux[0]), aux


# ---------------------------------------------------------------- the bare kernel, bit for bit

@settings(max_examples=60, **SETTINGS)
@given(deck=decks(), axles=axle_lists(max_axles=30), v_kmh=st.lists(speeds_kmh, min_size=1,
       max_size=3), n_modes=st.integers(1, 4), doubled=st.integers(0, 3))
def test_bare_kernel_equals_the_one_speed_baseline_on_random_trains(deck, axles, v_kmh, n_modes,
                                                                 doubled):
    """`integrate.envelope_exact` moves the axle window only when an axle enters or leaves; on
    any train (``doubled`` axles repeated at the same position, so that two enter at one step)
    and speed its peaks are those of `baseline.envelope_exact_v1`, which moves it every step."""
    from vedlib import modal
    from vedlib_benchmarks import baseline
    from vedlib.bare import ModalArrays
    from vedlib.integrate import envelope_exact
    from vedlib.moving_loads import load_table
    pos, loads = axles
    if doubled:
        k = np.arange(doubled) % pos.size
        pos, loads = np.sort(np.concatenate([pos, pos[k]])), np.concatenate([loads, loads[k]])
    setup = modal.modal_setup(deck, n_modes, None, None)
    train = _fit_train(pos, loads, deck, min(v_kmh) / 3.6, setup.dt, setup.tail, 60_000)
    arrays = ModalArrays.of(deck, setup)        # cutoff None: every mode counted at midspan
    tab = load_table(train, deck.length, setup.n_modes)
    speeds = np.array(v_kmh) / 3.6
    got, ref = np.empty((2, speeds.size)), np.empty(speeds.size)
    args = (*arrays, tab, speeds, setup.dt, setup.tail)
    envelope_exact(arrays, tab, speeds, setup.dt, setup.tail, got)
    baseline.envelope_exact_v1(*args, ref)
    np.testing.assert_array_equal(got[0], ref)
