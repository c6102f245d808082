import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from vedlib import beams, coupled, dynamics, retrofit, trains, twodof, ved
from vedlib.retrofit import Damper
from oracles import energy_terms

DECK = beams.load("vinival")
A2 = trains.hslm_a(2)
RF = retrofit.load("vinival-h107")


def test_paper_designs_load():
    for name, h in (("vinival-h107", 1.07), ("vinival-h120", 1.2)):
        rf = retrofit.load(name)
        assert rf.section_height == h
        assert rf.auxiliary_beam.length == DECK.length
        assert rf.auxiliary_beam.damping_ratio == 0.01
        assert rf.material.alpha == 0.6
        assert rf.dampers[0].position == pytest.approx(DECK.length / 2)
        assert rf.total_shear_area == pytest.approx(0.12)


def test_damper_thickness_reproduces_the_papers_design_point():
    """The recorded thickness gives ζ_D = 8.8 % with the paper's Kelvin values (Eqs 11, 16)."""
    d = RF.dampers[0]
    C, K = twodof.kelvin_constants(4.448e6, 1.19, d.shear_area, d.thickness, [d.position],
                                   DECK.length, DECK.omega(1))
    zD, _ = twodof.supplemental_ratios(C, K, DECK)
    assert zD == pytest.approx(0.088, abs=0.0005)


def test_zero_damper_area_is_the_bare_deck():
    rf0 = RF.with_shear_area(0.0)
    for v in (50.0, 61.0):
        r = dynamics.passage(DECK, A2, v, retrofit=rf0, n_modes=1)
        b = dynamics.passage(DECK, A2, v, method="newmark")
        # same Newmark step, LU solve against a precomputed inverse: round-off only (a = 4Δu/dt²)
        np.testing.assert_allclose(r.midspan_acceleration, b.midspan_acceleration, rtol=0, atol=1e-10)
        np.testing.assert_allclose(r.midspan_displacement, b.midspan_displacement, rtol=0, atol=1e-14)


def test_kelvin_one_plus_one_modes_settle_to_eq19():
    """Time-integrate the assembled 1 + 1 mode Kelvin system under a harmonic force (Eq. 18)."""
    G_E, eta = 4.448e6, 1.19
    sys = coupled.assemble(DECK, RF, 1, 1)
    C, K = coupled.kelvin_matrices(sys, RF, DECK, (G_E, eta))
    M = sys.M
    wB = DECK.omega(1)
    mu = RF.auxiliary_beam.mass_per_length / DECK.mass_per_length
    phi = RF.auxiliary_beam.omega(1) / wB
    d = RF.dampers[0]
    CD, KD = twodof.kelvin_constants(G_E, eta, d.shear_area, d.thickness, [d.position], DECK.length, wB)
    zD, _ = twodof.supplemental_ratios(CD, KD, DECK)
    P0 = 1e5
    static = P0 / sys.K[0, 0]          # static deflection of the bare deck mode
    for Omega in (0.9, 1.05, 1.2):
        wf = Omega * wB
        Minv = np.linalg.inv(M)

        def rhs(t, y):
            x, xd = y[:2], y[2:]
            f = np.array([P0 * np.cos(wf * t), 0.0])
            return np.concatenate([xd, Minv @ (f - C @ xd - K @ x)])

        T = 2 * np.pi / wf
        sol = solve_ivp(rhs, (0, 120 * T), np.zeros(4), rtol=1e-10, atol=1e-14, dense_output=True)
        tt = np.linspace(110 * T, 120 * T, 4001)
        amp = np.abs(sol.sol(tt)[0]).max() / static
        ref = twodof.amplification(Omega, phi, mu, zD, DECK.damping_ratio, RF.auxiliary_beam.damping_ratio, eta)
        assert amp == pytest.approx(float(ref), rel=2e-3)


@pytest.mark.parametrize("T, W0", [(0.0, 0.0), (40.0, 0.0), (0.0, 3e6), (20.0, 8e6)])
def test_energy_balance_over_a_passage(T, W0):
    """Work of the axle loads = kinetic + strain + structural damping + VED work, to 1e-8.

    Newmark's average acceleration and the trapezoid energy of the damper satisfy this balance
    exactly (up to the corrector tolerance), step by step; with an initial energy W0 the VED work
    is the growth of W from W0. `dynamics.energy_balance` agrees at the end with the oracle's
    independent sums (v̄ᵀ C v̄ Δt for the dashpots).
    """
    r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, temperature=T, record=True, initial_energy=W0)
    sys = coupled.assemble(DECK, RF)
    assert np.all(r.damper_energy[0] == W0)
    np.testing.assert_array_equal(r.final_damper_energy, r.damper_energy[-1])
    b = dynamics.energy_balance(r, DECK, retrofit=RF)
    assert all(x.shape == r.time.shape and x[0] == 0.0 for x in b)
    assert b.dampers[-1] > 0.05 * b.work[-1]             # the dampers take a real share
    assert np.max(np.abs(b.residual)) <= 1e-8 * b.work.max()
    final = (b.work[-1], b.kinetic[-1], b.strain[-1], b.structural[-1], b.dampers[-1])
    np.testing.assert_allclose(final, energy_terms(r, sys, RF), rtol=1e-10)
    work, kin, strain, damp, ved_work = energy_terms(r, sys, RF)
    assert kin + strain + damp + ved_work == pytest.approx(work, rel=1e-8)


def test_energy_balance_terms_are_physical_and_bad_input_is_refused():
    r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, record=True)
    b = dynamics.energy_balance(r, DECK, retrofit=RF)
    assert np.all(b.kinetic >= 0) and np.all(b.strain >= 0) and np.all(np.diff(b.structural) >= 0)
    with pytest.raises(ValueError, match="passage must be a CoupledPassage recorded with "
                                         "record=True, got CoupledPassage without records"):
        dynamics.energy_balance(dynamics.passage(DECK, A2, 61.0, retrofit=RF), DECK, retrofit=RF)
    with pytest.raises(ValueError, match="got Passage$"):
        dynamics.energy_balance(dynamics.passage(DECK, A2, 61.0), DECK, retrofit=RF)
    two = dataclasses.replace(RF, dampers=RF.dampers * 2)
    with pytest.raises(ValueError, match="retrofit must have the passage's 1 dampers, got 2"):
        dynamics.energy_balance(r, DECK, retrofit=two)


def test_zero_initial_energy_is_the_default_bit_for_bit():
    ref = dynamics.passage(DECK, A2, 61.0, retrofit=RF, temperature=0.0, record=True)
    for W0 in (0.0, 0, [0.0], np.zeros(1)):
        r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, temperature=0.0, record=True, initial_energy=W0)
        for name in ("midspan_acceleration", "midspan_displacement", "modal_displacement",
                     "damper_energy", "damper_force", "final_damper_energy"):
            np.testing.assert_array_equal(getattr(r, name), getattr(ref, name), err_msg=name)
    sp = np.array([55.0, 61.0])
    np.testing.assert_array_equal(
        dynamics.envelope(DECK, A2, sp, retrofit=RF, temperature=0.0, initial_energy=0.0),
        dynamics.envelope(DECK, A2, sp, retrofit=RF, temperature=0.0))
    np.testing.assert_array_equal(
        dynamics.passage(DECK, A2, 61.0, retrofit=RF, initial_energy=0.0).midspan_acceleration,
        dynamics.passage(DECK, A2, 61.0, retrofit=RF).midspan_acceleration)


@pytest.mark.parametrize("T", [0.0, 20.0, 40.0])
def test_initial_energy_softens_the_dampers_from_the_first_step(T):
    """G at step 1 is Eq. (3) at W0, and a larger W0 gives a softer damper over the passage.

    At step 1 the strain history is empty (γ_0 = 0, H_1 = 0), so τ_1 = G_1 (1 + c) γ_1 (Eq. 4):
    G_1 = F_1 h / (S (1 + c) D_1) from the recorded force and elongation (Eqs 6–8). The energy
    absorbed in that step is tiny, so G_1 equals G(T, W0) to ~1e-10.
    """
    sys = coupled.assemble(DECK, RF)
    d = RF.dampers[0]
    G1, stroke, force = [], [], []
    for W0 in (0.0, 1e6, 5e6):
        r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, temperature=T, record=True, initial_energy=W0)
        D = r.modal_displacement @ sys.R.T
        c = ved.l1_coefficient(RF.material.alpha, r.dt)
        g = r.damper_force[1, 0] * d.thickness / (d.shear_area * (1 + c) * D[1, 0])
        assert g == pytest.approx(ved.modulus(RF.material, T, W0), rel=1e-9)
        assert g == pytest.approx(ved.modulus(RF.material, T, r.damper_energy[1, 0]), rel=1e-12)
        G1.append(g)
        stroke.append(np.abs(D).max())
        force.append(np.abs(r.damper_force).max())
    assert G1[0] > G1[1] > G1[2]
    assert stroke[0] < stroke[1] < stroke[2]          # softer coupling: the beams move apart more
    assert force[0] > force[1] > force[2]             # and the damper carries less


def test_repeated_passages_chain_the_final_energy():
    rp = dynamics.repeated_passages(DECK, A2, 61.0, 3, retrofit=RF, temperature=20.0, initial_energy=1e5)
    W = 1e5
    for k in range(3):
        r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, temperature=20.0, initial_energy=W)
        assert rp.initial_energy[k, 0] == W
        assert rp.initial_modulus[k, 0] == ved.modulus(RF.material, 20.0, W)
        assert rp.peak_acceleration[k] == r.peak_acceleration
        assert rp.peak_displacement[k] == r.peak_displacement
        W = r.final_damper_energy
    np.testing.assert_array_equal(rp.final_energy, W)
    assert rp.n_passages == 3
    assert np.all(np.diff(rp.initial_energy[:, 0]) > 0)      # W only grows: no recovery
    assert np.all(np.diff(rp.initial_modulus[:, 0]) < 0)


def test_bad_initial_energy():
    for bad, match in ((-1.0, r"initial_energy must be >= 0 \[J/m\^3\], got -1.0"),
                       (np.nan, r"initial_energy must be finite \[J/m\^3\], got nan"),
                       (np.inf, r"initial_energy must be finite \[J/m\^3\], got inf"),
                       ([1.0, 2.0], r"one value per damper \(1\) \[J/m\^3\], got shape \(2,\)"),
                       ([-5.0], r"initial_energy must be >= 0 \[J/m\^3\], got -5.0"),
                       ("1e6", r"initial_energy must be a real number")):
        with pytest.raises(ValueError, match=match):
            dynamics.passage(DECK, A2, 61.0, retrofit=RF, initial_energy=bad)
        with pytest.raises(ValueError, match=match):
            dynamics.envelope(DECK, A2, [61.0], retrofit=RF, initial_energy=bad)
    with pytest.raises(ValueError, match="initial_energy applies only with a retrofit"):
        dynamics.passage(DECK, A2, 61.0, initial_energy=0.0)
    with pytest.raises(ValueError, match="initial_energy applies only with a retrofit"):
        dynamics.envelope(DECK, A2, [61.0], initial_energy=1e6)
    with pytest.raises(ValueError, match="initial_energy applies to damper_model='fractional' only"):
        dynamics.passage(DECK, A2, 61.0, retrofit=RF, damper_model="kelvin", kelvin=(4.448e6, 1.19),
                        initial_energy=1e6)
    with pytest.raises(ValueError, match="n_passages must be an integer >= 1, got 0"):
        dynamics.repeated_passages(DECK, A2, 61.0, 0, retrofit=RF)


def test_convergence_in_dt_and_corrector_tolerance():
    v = 61.0
    peaks = [dynamics.passage(DECK, A2, v, retrofit=RF, dt=dt).peak_acceleration
             for dt in (1 / (12.79 * 50), 1 / (12.79 * 100), 1 / (12.79 * 200))]
    d1, d2 = abs(peaks[0] - peaks[1]), abs(peaks[1] - peaks[2])
    assert d2 < d1                                # converging
    assert d2 < 0.01 * peaks[2]                   # default dt within 1 % of the finer one
    loose = dynamics.passage(DECK, A2, v, retrofit=RF, tol=1e-4).peak_acceleration
    tight = dynamics.passage(DECK, A2, v, retrofit=RF, tol=1e-12).peak_acceleration
    assert loose == pytest.approx(tight, rel=1e-3)


def test_midspan_damper_leaves_antisymmetric_auxiliary_modes_at_rest():
    r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, record=True)
    n_deck = 4
    assert np.abs(r.modal_displacement[:, n_deck + 1]).max() < 1e-18     # aux mode 2
    assert np.abs(r.modal_displacement[:, n_deck]).max() > 1e-5          # aux mode 1 moves


def test_symmetric_dampers_do_not_couple_symmetric_and_antisymmetric_modes():
    L = DECK.length
    rf = dataclasses.replace(RF, dampers=(Damper(L / 4, 0.06, 0.0118), Damper(3 * L / 4, 0.06, 0.0118)))
    sys = coupled.assemble(DECK, rf, 4, 2)
    C, K = coupled.kelvin_matrices(sys, rf, DECK, (4.448e6, 1.19))
    sym = np.array([0, 2, 4])           # deck 1, 3 and aux 1
    anti = np.array([1, 3, 5])          # deck 2, 4 and aux 2
    scale = np.abs(K - sys.K).max()
    assert np.abs((K - sys.K)[np.ix_(sym, anti)]).max() < 1e-12 * scale
    assert np.abs((K - sys.K)[np.ix_(sym, sym)]).max() > 0.1 * scale


def test_modes_converge():
    v = 61.0
    p = {nm: dynamics.passage(DECK, A2, v, retrofit=RF, n_modes=nm[0], n_aux_modes=nm[1]).peak_acceleration
         for nm in ((1, 1), (2, 2), (4, 2), (6, 4))}
    assert p[(4, 2)] == pytest.approx(p[(6, 4)], rel=5e-3)


def test_envelope_matches_passages_and_workers():
    sp = np.array([55.0, 61.0])
    e1 = dynamics.envelope(DECK, A2, sp, retrofit=RF, workers=1)
    e2 = dynamics.envelope(DECK, A2, sp, retrofit=RF, workers=2)
    np.testing.assert_array_equal(e1, e2)
    assert e1[1] == pytest.approx(dynamics.passage(DECK, A2, 61.0, retrofit=RF).peak_acceleration, rel=1e-14)


def test_bad_input():
    L = DECK.length
    with pytest.raises(ValueError, match=r"dampers\[0\].position must be inside the span \(0, 9.7\) m, got 12.0"):
        dataclasses.replace(RF, dampers=(Damper(12.0, 0.1, 0.01),))
    longer = dataclasses.replace(RF, auxiliary_beam=dataclasses.replace(RF.auxiliary_beam, length=11.0))
    with pytest.raises(ValueError, match=r"auxiliary_beam.length must equal the deck's span 9.7 m"):
        dynamics.passage(DECK, A2, 60.0, retrofit=longer)
    with pytest.raises(ValueError, match="thickness must be > 0"):
        Damper(L / 2, 0.1, 0.0)
    with pytest.raises(ValueError, match="shear_area must be >= 0"):
        Damper(L / 2, -0.1, 0.01)
    with pytest.raises(RuntimeError, match=r"corrector did not converge at step \d+ .*max_iter"):
        dynamics.passage(DECK, A2, 61.0, retrofit=RF, max_iter=1, tol=1e-14)
    with pytest.raises(ValueError, match="damper_model must be 'fractional' or 'kelvin'"):
        dynamics.passage(DECK, A2, 61.0, retrofit=RF, damper_model="maxwell")
    with pytest.raises(ValueError, match="retrofit must be a vedlib.retrofit.Retrofit"):
        dynamics.passage(DECK, A2, 61.0, retrofit="vinival-h107")


def test_run_options_record_and_keywords_are_the_same_run():
    deck, rf = beams.load("vinival"), retrofit.load("vinival-h107")
    train = trains.Train("two axles", [0.0, 3.0], [1.7e5, 1.7e5])
    opts = coupled.RunOptions(n_modes=2, n_aux_modes=1, tail=0.05, history="full")
    a = coupled.RetrofittedModel.assemble(deck, train, rf, options=opts).passage(80.0)
    b = dynamics.passage(deck, train, 80.0, retrofit=rf, n_modes=2, n_aux_modes=1, tail=0.05, history="full")
    c = coupled.RetrofittedModel.assemble(
        deck, train, rf, options=coupled.RunOptions.of(opts, history="fast")).passage(80.0)
    assert np.array_equal(a.midspan_acceleration, b.midspan_acceleration)
    assert a.n_modes == 2 and not np.array_equal(a.midspan_acceleration, c.midspan_acceleration)


def test_run_options_refuse_what_they_do_not_know():
    deck, rf = beams.load("vinival"), retrofit.load("vinival-h107")
    train = trains.hslm_a(2)
    with pytest.raises(TypeError, match=r"unknown option\(s\) \['n_mode'\]"):
        dynamics.passage(deck, train, 60.0, retrofit=rf, n_mode=4)
    with pytest.raises(ValueError, match="options must be a vedlib.coupled.RunOptions, got dict"):
        coupled.RetrofittedModel.assemble(deck, train, rf, options={"dt": 1e-4})
    with pytest.raises(TypeError, match=r"unknown option\(s\) \['options'\]"):
        dynamics.envelope(deck, train, [60.0], retrofit=rf, options=coupled.RunOptions())
    with pytest.raises(TypeError, match=r"unknown option\(s\) \['n_mode'\]: the options of a run"):
        dynamics.passage(deck, train, 60.0, n_mode=4)
    with pytest.raises(ValueError, match=r"options \['history'\] apply only with a retrofit"):
        dynamics.envelope(deck, train, [60.0], history="full")
    with pytest.raises(ValueError, match="tol must be > 0"):
        coupled.RunOptions(tol=0.0)
    with pytest.raises(ValueError, match=r"history must be one of \['fast', 'full', 'window'\], "
                                         r"got 'fats'"):
        coupled.RunOptions(history="fats")
    with pytest.raises(ValueError, match=r"memory must be > 0 \[s\], got -1.0"):
        coupled.RunOptions(history="window", memory=-1.0)        # when given, not at a run
    with pytest.raises(ValueError, match="repeated passages need damper_model='fractional'"):
        dynamics.repeated_passages(deck, train, 60.0, 2, retrofit=rf, damper_model="kelvin",
                                  kelvin=(4.4e6, 1.19))


def test_an_assembled_model_runs_the_front_doors_numbers_at_any_speed():
    """One `RetrofittedModel` (and one `BareModel`), assembled once, gives at every speed the
    numbers of the front door that assembles a model per call, bit for bit; the damper law picks
    the model's class."""
    from vedlib.bare import BareModel
    speeds = np.array([55.0, 61.0])
    model = coupled.RetrofittedModel.assemble(DECK, A2, RF, 10.0)
    assert isinstance(model, coupled.FractionalModel)
    np.testing.assert_array_equal(model.envelope(speeds),
                                  dynamics.envelope(DECK, A2, speeds, retrofit=RF, temperature=10.0))
    p, q = model.passage(61.0, record=True), dynamics.passage(
        DECK, A2, 61.0, retrofit=RF, temperature=10.0, record=True
    )
    np.testing.assert_array_equal(p.midspan_acceleration, q.midspan_acceleration)
    np.testing.assert_array_equal(p.damper_force, q.damper_force)
    rep = model.repeated(61.0, 2)
    assert rep.peak_acceleration[0] == model.run(61.0, np.zeros(1), False, False).peak_acceleration
    kelvin = coupled.RetrofittedModel.assemble(DECK, A2, RF, options=coupled.RunOptions(
        damper_model="kelvin", kelvin=(4.448e6, 1.19)))
    assert isinstance(kelvin, coupled.KelvinModel)
    with pytest.raises(ValueError, match="initial_energy applies to damper_model='fractional'"):
        kelvin.envelope(speeds, initial_energy=1.0)
    bare = BareModel.assemble(DECK, A2)
    np.testing.assert_array_equal(bare.envelope(speeds), dynamics.envelope(DECK, A2, speeds))
    assert bare.passage(61.0).peak_acceleration == dynamics.passage(DECK, A2, 61.0).peak_acceleration
    a5 = trains.hslm_a(5)                   # another train on the same deck assembly
    np.testing.assert_array_equal(bare.with_train(a5).envelope(speeds),
                                  BareModel.assemble(DECK, a5).envelope(speeds))
    with pytest.raises(ValueError, match="train must be a vedlib.trains.Train, got str"):
        bare.with_train("HSLM-A5")


def test_the_corrector_status_is_read_by_name_from_the_kernels_slots():
    """`CorrectorStatus` reads the slots the kernel writes: a converged run reports its
    iterations (the most of a step, and the mean that `passage` returns); a failed one names its
    outcome, step and residual in the error."""
    from vedlib.corrector import CorrectorStatus, Outcome
    model = coupled.RetrofittedModel.assemble(DECK, A2, RF)
    p = model.passage(61.0)
    assert 2 <= p.corrector_iterations <= 50 and 1.0 < p.mean_corrector_iterations
    assert p.mean_corrector_iterations <= p.corrector_iterations
    st = CorrectorStatus.read(np.array([1.0, 7.0, 3.0, 2.5e-9, 40.0]))
    assert (st.outcome, st.step, st.iterations, st.residual) == (Outcome.NOT_CONVERGED, 7, 3, 2.5e-9)
    with pytest.raises(RuntimeError, match=r"did not converge at step 7 \(t = 0.0700 s.*"
                                           r"after 3 iterations, max \|dG\|/G = 2.500e-09"):
        st.raise_if_failed(0.01, 60.0, 20.0, 1e-10)
    failed = CorrectorStatus.read(np.array([2.0, 4.0, 1.0, np.nan, 3.0]))
    with pytest.raises(RuntimeError, match="implicit energy update of a damper failed at step 4"):
        failed.raise_if_failed(0.01, 60.0, 20.0, 1e-10)
    CorrectorStatus.read(CorrectorStatus.new_status()).raise_if_failed(0.01, 60.0, 20.0, 1e-10)


def test_the_front_door_takes_the_rules_record_and_run_options_by_keyword():
    """`dynamics` is the one door of every run: ``rules=`` is a checked keyword (a `Rules`, a
    preset's name or None), the bare deck's and the dampers' own options are refused where they
    do not apply, and each argument that goes wrong is named."""
    import inspect
    from vedlib import rules
    for f in (dynamics.passage, dynamics.envelope, dynamics.peaks, dynamics.repeated_passages):
        p = inspect.signature(f).parameters
        assert list(p)[0] == "deck" and p["rules"].kind is inspect.Parameter.KEYWORD_ONLY
        assert p["retrofit"].kind is inspect.Parameter.KEYWORD_ONLY
    sp = np.array([61.0])
    np.testing.assert_array_equal(
        dynamics.envelope(DECK, A2, sp, retrofit=RF, rules=rules.EN1990),
        dynamics.envelope(DECK, A2, sp, retrofit=RF, rules="en1990"))
    for bad in (3, {"modes": "30 Hz"}):
        with pytest.raises(ValueError, match=r"rules must be a vedlib.rules.Rules or a preset "
                                             r"name \['en1990', 'paper'\], got"):
            dynamics.passage(DECK, A2, 61.0, retrofit=RF, rules=bad)
    with pytest.raises(ValueError, match="rules must be one of"):
        dynamics.repeated_passages(DECK, A2, 61.0, 2, retrofit=RF, rules="eurocode")
    with pytest.raises(ValueError, match="record=True applies only with a retrofit"):
        dynamics.passage(DECK, A2, 61.0, record=True)
    with pytest.raises(ValueError, match="record must be True or False, got 'yes'"):
        dynamics.passage(DECK, A2, 61.0, retrofit=RF, record="yes")
    with pytest.raises(ValueError, match="method applies only to the bare deck .*got "
                                         "method='newmark'"):
        dynamics.passage(DECK, A2, 61.0, retrofit=RF, method="newmark")
    with pytest.raises(ValueError, match="retrofit must be a vedlib.retrofit.Retrofit, got "
                                         "NoneType"):
        dynamics.repeated_passages(DECK, A2, 61.0, 2, retrofit=None)
    # the balance under the rules of the passage: EN 1991-2's interaction damping in the deck
    r = dynamics.passage(DECK, A2, 61.0, retrofit=RF, record=True, rules="en1990")
    ruled = dynamics.energy_balance(r, DECK, retrofit=RF, rules="en1990")
    unruled = dynamics.energy_balance(r, DECK, retrofit=RF)
    assert np.max(np.abs(ruled.residual)) <= 1e-8 * ruled.work.max()
    assert np.max(np.abs(unruled.residual)) > 1e-3 * unruled.work.max()
    with pytest.raises(TypeError, match="missing 1 required keyword-only argument: 'retrofit'"):
        dynamics.energy_balance(dynamics.passage(DECK, A2, 61.0, retrofit=RF, record=True),
                                DECK)


def test_a_new_kind_of_device_is_one_class():
    """A model class declared with a kind is a ``damper_model`` of the front door: here dampers
    that add nothing, stepped by Newmark, are the Kelvin model of zero damper area bit for bit
    (C + Rᵀ·0·R = C) and the bare deck's Newmark run to round-off (one deck mode, the auxiliary
    beam's mode uncoupled)."""
    from vedlib.coupled.model import RetrofittedModel
    from vedlib.coupled.records import Run
    from vedlib.integrate import LinearSystem, newmark_linear

    @dataclasses.dataclass(frozen=True)
    class Detached(RetrofittedModel, kind="detached"):
        def run(self, v, W0, store, record):
            n = self.steps(v, store, record)
            disp, acc = np.empty(n if store else 0), np.empty(n if store else 0)
            s = self.system
            pa, pd = newmark_linear(LinearSystem(s.M, s.C, s.K, s.w_out), self.tab, v,
                                    self.setup.dt, n, disp, acc)
            return Run(pa, pd, disp, acc, None, 1, 1.0, None)

    try:
        assert coupled.DAMPER_MODELS["detached"] is Detached
        with pytest.raises(ValueError, match="kind must be a new damper model name, got "
                                             "'detached'"):
            type("Again", (Detached,), {}, kind="detached")
        free = dynamics.passage(DECK, A2, 61.0, retrofit=RF, damper_model="detached", n_modes=1)
        zero = dynamics.passage(DECK, A2, 61.0, retrofit=RF.with_shear_area(0.0), n_modes=1,
                                damper_model="kelvin", kelvin=(4.448e6, 1.19))
        np.testing.assert_array_equal(free.midspan_acceleration, zero.midspan_acceleration)
        b = dynamics.passage(DECK, A2, 61.0, method="newmark")
        np.testing.assert_allclose(free.midspan_acceleration, b.midspan_acceleration, rtol=0,
                                   atol=1e-10)
        with pytest.raises(ValueError, match="damper_model must be 'fractional', 'kelvin' or "
                                             "'detached', got 'maxwell'"):
            coupled.RunOptions(damper_model="maxwell")
        with pytest.raises(ValueError, match="repeated passages need damper_model='fractional'"):
            dynamics.repeated_passages(DECK, A2, 61.0, 2, retrofit=RF, damper_model="detached")
    finally:
        del coupled.DAMPER_MODELS["detached"]
    assert list(coupled.DAMPER_MODELS) == ["fractional", "kelvin"]
