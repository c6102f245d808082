"""Tests of the fractional VED model (vedlib.ved): paper Eqs (1)-(8) and Fig. 9."""
import dataclasses
import math

import numpy as np
import pytest

from vedlib import ved
from naive import (l1_weight0_naive, l1_weight_naive, l1_weight_sum_naive, modulus_naive,
                   stress_naive)

T20 = 20.0  # [degC]


@pytest.fixture(scope="module")
def mat():
    """The paper's Fig. 9 material (energy- and temperature-dependent modulus)."""
    return ved.load("tsai-lee")


@pytest.fixture(scope="module")
def linear(mat):
    """Same material with beta = 0: constant G = A0 (1 + mu), a linear fractional Kelvin solid."""
    return dataclasses.replace(mat, beta=0.0)


def rough_history(seed, n, step=1e-3, amplitude=0.02, period=200):
    """Seeded random walk plus a sinusoid, starting unstrained: shape (n + 1,)."""
    rng = np.random.default_rng(seed)
    walk = np.concatenate([[0.0], np.cumsum(rng.normal(0.0, step, n))])
    return walk + amplitude * np.sin(2 * np.pi * np.arange(n + 1) / period)


def rel_max(a, b):
    """max |a - b| / max |b|: the error relative to the size of the signal."""
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


# ------------------------------------------------------------------------------------------
# Material record and data file
# ------------------------------------------------------------------------------------------
def test_load_fig9_values(mat):
    assert (mat.A0, mat.amplitude, mat.alpha) == (7.0741e4, 3.0, 0.6)
    assert (mat.beta, mat.theta, mat.T0) == (1.4504e-7, 7.3774e5, 28.0)


def test_load_user_file_and_errors(tmp_path, mat):
    p = tmp_path / "mine.toml"
    p.write_text("A0 = 1e5\namplitude = 2\nalpha = 0.5\nbeta = 0\ntheta = 0\nT0 = 20\n")
    m = ved.load(p)
    assert (m.A0, m.amplitude, m.alpha, m.name) == (1e5, 2.0, 0.5, "mine")
    with pytest.raises(ValueError, match="not found"):
        ved.load("no-such-material")
    p.write_text("A0 = 1e5\namplitude = 2\nalpha = 0.5\n")
    with pytest.raises(ValueError, match="missing keys"):
        ved.load(p)
    p.write_text("A0 = 1e5\namplitude = 2\nalpha = 0.5\nbeta = 0\ntheta = 0\nT0 = 20\nG = 1\n")
    with pytest.raises(ValueError, match="unknown keys"):
        ved.load(p)
    p.write_text("A0 = 1e5\nmu = 2\nalpha = 0.5\nbeta = 0\ntheta = 0\nT0 = 20\n")
    with pytest.raises(ValueError, match="is the key 'amplitude'.*got 'mu = 2'"):
        ved.load(p)


def test_modulus_eq3(mat):
    for T, W in [(20.0, 0.0), (0.0, 1e5), (40.0, 3e6)]:
        assert ved.modulus(mat, T, W) == pytest.approx(modulus_naive(mat, T, W), rel=1e-15)
    # Softening: G decreases with energy and with temperature.
    G = ved.modulus(mat, np.array([0.0, 20.0, 40.0]), 0.0)
    assert np.all(np.diff(G) < 0)
    assert ved.modulus(mat, 20.0, 1e6) < ved.modulus(mat, 20.0, 0.0)


def test_beta_zero_gives_constant_modulus(linear):
    # G = A0 (1 + mu exp(0)) = A0 (1 + mu) whatever T and W.
    G = ved.modulus(linear, np.array([-20.0, 0.0, 28.0, 60.0]), np.array([0.0, 1e3, 1e6, 1e9]))
    np.testing.assert_array_equal(G, linear.A0 * (1 + linear.amplitude))
    g = rough_history(3, 500)
    np.testing.assert_array_equal(ved.stress(linear, g, 1e-3, 0.0),
                                  ved.stress(linear, g, 1e-3, 40.0))


# ------------------------------------------------------------------------------------------
# Weights of Eq. (5) and the sum-of-exponentials kernel
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("alpha", [1e-6, 0.3, 0.6, 0.999])
def test_weights_accurate(alpha):
    # 50-digit direct formula against the cancellation-free series, up to lag 1e6.
    ks = [1, 2, 3, 7, 8, 9, 50, 1000, 123_457, 1_000_000]
    w = ved.l1_weights(alpha, 1_000_000)
    for k in ks:
        assert w[k] == pytest.approx(l1_weight_naive(k, alpha), rel=1e-14)
        assert ved.weights._l1_weight0(k, 1 - alpha, alpha) == pytest.approx(
            l1_weight0_naive(k, alpha), rel=1e-14)
    assert ved.weights._l1_weight0(1, 1 - alpha, alpha) == -alpha  # NOTES: w0(1) = -alpha
    assert np.all(w[1:] < 0)
    # The weights telescope: sum_{k=1}^{K} w_k = b_K - b_0 with b_k = (k+1)^nu - k^nu.
    assert w[1:].sum() == pytest.approx(l1_weight_sum_naive(1_000_000, alpha), rel=1e-12)


def test_direct_weights_lose_precision_at_large_lag():
    # Why the series is needed: the double-precision direct formula is off at lag 1e5.
    k, nu = 100_000, 0.4
    direct = (k + 1.0) ** nu - 2 * k**nu + (k - 1.0) ** nu
    exact = l1_weight_naive(k, 0.6)
    assert abs(direct / exact - 1) > 1e-9
    assert ved.l1_weights(0.6, k)[k] == pytest.approx(exact, rel=1e-14)


@pytest.mark.parametrize("alpha, tol, k0", [(0.6, 1e-10, 8), (0.6, 1e-13, 16), (0.05, 1e-8, 8),
                                            (0.95, 1e-12, 4)])
def test_soe_kernel_meets_tolerance_on_every_lag(alpha, tol, k0):
    n_max = 50_000
    s, c = ved.soe_kernel(alpha, tol, n_max, k0)
    k = np.arange(k0, n_max + 1, dtype=float)
    w = ved.l1_weights(alpha, n_max)[k0:]
    approx = np.concatenate([ved.soe_weights(s, c, kk) for kk in np.array_split(k, 20)])
    assert np.max(np.abs(approx / w - 1)) <= tol
    assert np.all(c < 0) and np.all(np.diff(s) > 0)
    assert s.size < 150


def _soe_kernel_reference(a, tol, n_max, k0):
    """The fit of `soe_kernel` with its check on the (m, J) matrix of `soe_weights` (the library's
    implementation before the check became a loop that stops at the first failing lag)."""
    from vedlib.ved.weights import _l1_weight, _weights_at
    nu = 1.0 - a
    pref = -nu / math.gamma(a)
    s_min = (0.25 * tol * math.gamma(2.0 + a)) ** (1.0 / (1.0 + a)) / n_max
    ref = abs(_l1_weight(k0, nu, a)) / (nu / math.gamma(a))
    target = math.log(0.25 * tol * ref * (k0 - 1))
    lo, hi = 1e-6, 1e6
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        ex = (a - 2.0) * math.log(mid) - mid * (k0 - 1) - target
        lo, hi = (mid, hi) if ex > 0 else (lo, mid)
    ks = np.unique(np.concatenate([
        np.arange(k0, min(n_max, 1024) + 1),
        np.rint(np.geomspace(min(n_max, 1024), n_max, 800)).astype(np.int64)]))
    w_ref = np.empty(ks.size)
    _weights_at(ks, nu, a, w_ref)
    h = 2.0 * math.pi * 1.2 / math.log(2.0 / tol)
    x_min, x_max = math.log(s_min), math.log(hi)
    for _ in range(40):
        n = int(math.ceil((x_max - x_min) / h)) + 1
        s = np.exp(x_min + h * np.arange(n))
        c = pref * h * (2.0 * np.sinh(0.5 * s)) ** 2 * s ** (a - 1.0)
        if np.max(np.abs(ved.soe_weights(s, c, ks) / w_ref - 1.0)) <= tol:
            return s, c
        h *= 0.9
        x_min -= 0.5
        x_max += 0.1
    raise AssertionError("the reference fit did not converge")


@pytest.mark.parametrize("alpha, tol, k0", [(0.6, 1e-10, 8), (0.3, 1e-10, 8), (0.6, 1e-12, 16),
                                            (0.6, 1e-4, 8), (0.95, 1e-4, 4)])
def test_soe_kernel_is_the_reference_fit_bit_for_bit(alpha, tol, k0):
    """The check that accepts a step h decides as the matrix check did: the exponents and
    coefficients are the same bits for run lengths from 20 to 2e5 steps (a run's n_max). At
    tol = 1e-4 the first step h fails the check and is reduced (a check that always passed
    would differ there); at the library's 1e-10 the first step passes."""
    for n_max in np.unique(np.rint(np.geomspace(20, 200_000, 40)).astype(int)):
        s, c = ved.soe_kernel(alpha, tol, int(n_max), k0)
        s_ref, c_ref = _soe_kernel_reference(alpha, tol, int(n_max), k0)
        assert np.array_equal(s, s_ref) and np.array_equal(c, c_ref), int(n_max)


# ------------------------------------------------------------------------------------------
# Closed forms of the Riemann-Liouville derivative (beta = 0: constant G)
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("history, rtol", [("full", 1e-11), ("fast", 1e-10)])
def test_ramp_is_exact(linear, history, rtol):
    # gamma = t: the L1 scheme is exact, D^alpha t = t^(1-alpha) / Gamma(2-alpha), so
    # tau = G (t + t^(1-alpha) / Gamma(2-alpha)) to round-off (fast: to its weight tolerance,
    # which for a ramp averages out to about 1e-12).
    dt, a = 1e-3, linear.alpha
    t = np.arange(3001) * dt
    exact = ved.power_law_stress(linear.reference_modulus, a, t)
    tau = ved.stress(linear, t, dt, T20, history=history)
    assert rel_max(tau, exact) < rtol
    np.testing.assert_allclose(tau[1:], exact[1:], rtol=10 * rtol)


def test_power_law_stress_closed_forms():
    """D^α t^p = Γ(p+1)/Γ(p+1-α) t^(p-α): p = 0 the constant, 1 the ramp, 2 (Γ(3) = 2); the
    stress is G a (t^p + D^α t^p) (Eq. 1 at constant G)."""
    G, a, amp = 2.5e6, 0.6, 0.05
    t = np.linspace(0.0, 2.0, 9)[1:]
    np.testing.assert_allclose(ved.power_law_stress(G, a, t, amp, 0.0),
                               G * amp * (1 + t ** -a / math.gamma(1 - a)), rtol=1e-14)
    np.testing.assert_allclose(ved.power_law_stress(G, a, t, amp),
                               G * amp * (t + t ** (1 - a) / ((1 - a) * math.gamma(1 - a))),
                               rtol=1e-14)
    np.testing.assert_allclose(ved.power_law_stress(G, a, t, amp, 2),
                               G * amp * (t * t + 2 * t ** (2 - a) / ((2 - a) * (1 - a)
                                                                   * math.gamma(1 - a))),
                               rtol=1e-14)
    assert ved.power_law_stress(G, a, 0.0, amp) == 0.0


@pytest.mark.parametrize("kw, msg", [
    (dict(modulus=0.0), r"modulus must be > 0"), (dict(alpha=1.0), r"alpha must be in \(0, 1\)"),
    (dict(t=[0.0, -1.0]), r"t must be >= 0 \[s\], got -1.0"), (dict(power=-1.0), "power must be"),
    (dict(amplitude=np.inf), "amplitude must be finite"),
])
def test_power_law_stress_refuses_bad_input(kw, msg):
    args = dict(modulus=1e6, alpha=0.6, t=[0.0, 1.0], amplitude=1.0, power=1.0) | kw
    with pytest.raises(ValueError, match=msg):
        ved.power_law_stress(**args)


def test_soe_weights_is_the_sum_of_exponentials():
    s, c = np.array([0.5, 2.0]), np.array([-1.0, -3.0])
    k = np.array([8, 9, 100])
    np.testing.assert_allclose(ved.soe_weights(s, c, k),
                               [-np.exp(-0.5 * kk) - 3 * np.exp(-2.0 * kk) for kk in k], rtol=1e-15)


def test_quadratic_converges_with_order_2_minus_alpha(linear):
    # gamma = t^2: D^alpha t^2 = 2 t^(2-alpha) / Gamma(3-alpha); the L1 scheme has order 2-alpha.
    a = linear.alpha
    exact = ved.power_law_stress(linear.reference_modulus, a, 1.0, power=2)  # at t = 1
    dts, errs = [], []
    for m in range(5):
        n = 25 * 2**m
        t = np.arange(n + 1) / n
        tau = ved.stress(linear, t**2, 1.0 / n, T20, history="full")
        dts.append(1.0 / n)
        errs.append(abs(tau[-1] - exact) / exact)
    order = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert order == pytest.approx(2 - a, abs=0.05)
    assert errs[-1] < 1e-4


def test_sinusoid_settles_to_complex_modulus(linear):
    # After the start-up transient a harmonic strain gives tau = Im(G* e^(i omega t)) with
    # G* = G (1 + (i omega)^alpha); the error must fall as dt does.
    G_star = ved.complex_modulus(linear, T20, 1.0)
    errs = []
    for P in (50, 100, 200, 400):
        n_cyc = 20
        ph = 2 * np.pi * np.arange(n_cyc * P + 1) / P
        tau = ved.stress(linear, np.sin(ph), 1.0 / P, T20)
        last = slice((n_cyc - 1) * P + 1, n_cyc * P + 1)
        A = np.column_stack([np.sin(ph[last]), np.cos(ph[last])])
        (g1, g2), *_ = np.linalg.lstsq(A, tau[last], rcond=None)
        fitted = g1 + 1j * g2
        errs.append(abs(fitted - G_star) / abs(G_star))
        assert abs(np.angle(fitted) - np.angle(G_star)) < 0.02  # phase [rad]
    assert np.all(np.diff(errs) < 0)
    assert errs[-1] < 2e-3


def test_complex_modulus_loss_factor(mat):
    # eta = omega^alpha sin(alpha pi/2) / (1 + omega^alpha cos(alpha pi/2)), independent of G.
    w = 2 * np.pi * 12.8
    a = mat.alpha
    eta = w**a * math.sin(a * math.pi / 2) / (1 + w**a * math.cos(a * math.pi / 2))
    for W in (0.0, 1e6):
        Gs = ved.complex_modulus(mat, T20, 12.8, W)
        assert Gs.imag / Gs.real == pytest.approx(eta, rel=1e-14)
    assert eta == pytest.approx(1.226, abs=5e-4)  # NOTES
    assert ved.complex_modulus(mat, T20, 12.8, 1e6).real < ved.complex_modulus(mat, T20, 12.8).real


# ------------------------------------------------------------------------------------------
# Energy
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(4))
def test_energy_is_nonnegative_on_random_histories(mat, linear, seed):
    # Passivity: the absorbed energy W_N = sum of (tau_{n-1} + tau_n) dgamma / 2 stays >= 0.
    rng = np.random.default_rng(100 + seed)
    for g in (rough_history(seed, 4000), np.concatenate([[0.0], rng.normal(0, 0.05, 3000)])):
        for m in (mat, linear, dataclasses.replace(mat, alpha=0.1),
                  dataclasses.replace(mat, alpha=0.95)):
            _, W = ved.stress(m, g, 1e-3, T20, return_energy=True)
            assert W[0] == 0.0 and np.all(W[1:] > 0.0)


def test_energy_grows_over_each_closed_cycle(mat):
    P, n_cyc = 100, 15
    hy = ved.hysteresis(mat, T20, 12.8, 0.05, n_cyc, P)
    _, W = ved.stress(mat, hy.strain, hy.time[1], T20, return_energy=True)
    W_cycle = W[::P]
    assert np.all(np.diff(W_cycle) > 0)
    # W is the trapezoid sum of tau dgamma: check it independently.
    trap = np.concatenate([[0.0], np.cumsum(0.5 * (hy.stress[1:] + hy.stress[:-1])
                                            * np.diff(hy.strain))])
    np.testing.assert_allclose(W, trap, rtol=1e-12, atol=1e-9)


def test_implicit_energy_is_consistent(mat):
    # tau_N = G(T, W_N) [(1 + c) gamma_N + c H_N] with the W_N of the same step.
    g = rough_history(7, 300, step=5e-3, amplitude=0.3, period=40)
    strong = dataclasses.replace(mat, beta=3e-6)  # 20 x Fig. 9's softening rate
    T = strong.T0  # at T0 the temperature term vanishes, whatever beta
    tau, W = ved.stress(strong, g, 1e-3, T, history="full", return_energy=True)
    G = ved.modulus(strong, T, W)
    assert G[-1] < 0.8 * G[0]
    c = ved.l1_coefficient(strong.alpha, 1e-3)
    w = ved.l1_weights(strong.alpha, g.size)
    H = np.array([np.dot(w[N - np.arange(1, N)], g[1:N]) for N in range(g.size)])
    np.testing.assert_allclose(tau[1:], (G * ((1 + c) * g + c * H))[1:], rtol=1e-12)


# ------------------------------------------------------------------------------------------
# Three history evaluations, the naive twin, the step interface
# ------------------------------------------------------------------------------------------
def test_fast_matches_full_and_window_does_not(mat):
    g = rough_history(11, 20_000)
    dt = 1e-3
    full = ved.stress(mat, g, dt, T20, history="full")
    fast = ved.stress(mat, g, dt, T20, history="fast")
    window = ved.stress(mat, g, dt, T20, history="window", memory=1.0)
    e_fast, e_window = rel_max(fast, full), rel_max(window, full)
    assert e_fast <= 1e-8
    assert e_window > 1e-4 and e_window > 1e3 * e_fast


@pytest.mark.parametrize("history", ["full", "fast", "window"])
def test_kernels_match_naive_twin(mat, history):
    # Strong softening (beta x 20, at T = T0 so that the temperature term stays 0) and a nonzero
    # initial strain exercise the implicit energy update and the gamma(0) term of Eq. (5).
    m = dataclasses.replace(mat, beta=3e-6)
    g = rough_history(5, 400, step=5e-3, amplitude=0.2, period=60)
    g[0] = 0.01
    dt, memory = 2e-3, 0.1  # window of 50 steps, shorter than the history
    tau, W = ved.stress(m, g, dt, m.T0, history=history, memory=memory, return_energy=True)
    tau_n, W_n = stress_naive(m, g, dt, m.T0, window=50 if history == "window" else None)
    assert ved.modulus(m, m.T0, W_n[-1]) < 0.7 * ved.modulus(m, m.T0, 0.0)
    np.testing.assert_allclose(tau, tau_n, rtol=1e-10, atol=1e-10 * np.max(np.abs(tau_n)))
    np.testing.assert_allclose(W, W_n, rtol=1e-10, atol=1e-10 * np.max(np.abs(W_n)))


def test_step_interface_matches_stress(mat):
    # Three dampers driven step by step through history -> trial(s) -> commit.
    n, dt = 600, 1e-3
    strains = np.stack([rough_history(s, n) for s in range(3)])
    for history in ("fast", "full"):
        st = ved.HistoryState.new(mat, dt, 3, n, history)
        tau = np.zeros((3, n + 1))
        for N in range(1, n + 1):
            H = st.history()
            st.trial(T20, strains[:, N] + 0.01, H)  # a wrong trial first: must leave no trace
            t, W, G = st.trial(T20, strains[:, N], H)
            np.testing.assert_array_equal(st.history(), H)
            st.commit(strains[:, N], t, W)
            tau[:, N] = t
        for d in range(3):
            np.testing.assert_allclose(tau[d], ved.stress(mat, strains[d], dt, T20, history),
                                       rtol=1e-13, atol=1e-9)
        assert st.step[0] == n
        with pytest.raises(IndexError, match="full"):
            st.commit(strains[:, -1], t, W)


def test_damper_force_eqs_6_to_8(mat):
    from vedlib.ved.history import eq7_coefficients
    # F_D = K_D D + F_V with gamma = D / h equals the shear force S tau of Eq. (4).
    S, h, dt = 0.12, 0.02, 1e-3  # [m^2], [m], [s]
    D = h * rough_history(2, 200)  # elongation [m]
    st = ved.HistoryState.new(mat, dt, 1, 200)
    tau = ved.stress(mat, ved.shear_strain(D, h), dt, T20)
    for N in range(1, 201):
        H = st.history()
        t, W, G = st.trial(T20, D[N] / h, H)
        F = ved.damper_force(D[N], G, H, mat.alpha, dt, S, h)
        K, FV = ved.damper_coefficients(G, H, mat.alpha, dt, S, h)
        Kk, FVk = eq7_coefficients(G[0], st.c, H[0], S, h)          # the kernels' Eq. 7
        assert F[0] == pytest.approx(S * tau[N], rel=1e-12)
        assert (K[0], FV[0]) == (Kk, FVk)                           # one source
        # Eq. (7a)-(7b) written out: K_D = (S/h) G (1 + c), F_V = G c H S
        assert (Kk, FVk) == pytest.approx((S / h * G[0] * (1 + st.c), G[0] * st.c * H[0] * S),
                                          rel=1e-15)
        st.commit(D[N] / h, t, W)


# ------------------------------------------------------------------------------------------
# Physical limits
# ------------------------------------------------------------------------------------------
def test_alpha_to_zero_is_a_spring_of_twice_G(linear):
    # alpha -> 0: c -> 1 / Gamma(2) = 1 and D^0 gamma = gamma, so tau = G (gamma + gamma)
    # = 2 G gamma.
    m = dataclasses.replace(linear, alpha=1e-6)
    g = rough_history(4, 2000)
    tau = ved.stress(m, g, 1e-3, T20)
    np.testing.assert_allclose(tau, 2 * m.reference_modulus * g, rtol=1e-4, atol=1e-4 * np.max(tau))
    tau_06 = ved.stress(linear, g, 1e-3, T20)
    assert rel_max(tau_06, 2 * linear.reference_modulus * g) > 0.1


# ------------------------------------------------------------------------------------------
# Kelvin equivalent (Fig. 9)
# ------------------------------------------------------------------------------------------
def test_kelvin_equivalent_of_linear_material_is_complex_modulus(linear):
    Gs = ved.complex_modulus(linear, T20, 12.8)
    k = ved.kelvin_equivalent(linear, T20, 12.8, 0.05, n_cycles=10, cycle=10,
                              steps_per_cycle=400)
    assert k.storage_modulus == pytest.approx(Gs.real, rel=2e-3)
    assert k.loss_factor == pytest.approx(Gs.imag / Gs.real, rel=2e-3)


def test_kelvin_equivalent_softens_with_cycles(mat):
    ks = [ved.kelvin_equivalent(mat, T20, 12.8, 0.05, n_cycles=10, cycle=c) for c in (2, 5, 10)]
    G_E = [k.storage_modulus for k in ks]
    eta = [k.loss_factor for k in ks]
    assert G_E[0] > G_E[1] > G_E[2]
    assert max(eta) - min(eta) < 5e-3  # eta does not depend on G
    # One fit over whole cycles 1..3 averages the per-cycle G' and G'' (orthogonal regressors).
    per = [ved.kelvin_equivalent(mat, T20, 12.8, 0.05, n_cycles=3, cycle=c) for c in (1, 2, 3)]
    G1 = np.mean([k.storage_modulus for k in per])
    G2 = np.mean([k.storage_modulus * k.loss_factor for k in per])
    k_all = ved.kelvin_equivalent(mat, T20, 12.8, 0.05, n_cycles=3, cycle="all")
    assert k_all.storage_modulus == pytest.approx(G1, rel=1e-12)
    assert k_all.loss_factor == pytest.approx(G2 / G1, rel=1e-12)
    # The first cycle carries the start-up transient: its G_E is several % below the second's.
    assert per[0].storage_modulus < 0.97 * per[1].storage_modulus


# ------------------------------------------------------------------------------------------
# Kelvin constants over fitting procedures (steps per cycle, cycle fitted)
# ------------------------------------------------------------------------------------------
def frozen_loss_factor(alpha, frequency):
    """eta = w^a sin(a pi/2) / (1 + w^a cos(a pi/2)) of G (1 + (i w)^a), written out here."""
    wa = (2 * math.pi * frequency) ** alpha
    return wa * math.sin(alpha * math.pi / 2) / (1 + wa * math.cos(alpha * math.pi / 2))


def test_kelvin_procedure_cells_are_kelvin_equivalent(mat):
    tab = ved.kelvin_procedure(mat, T20, 12.8, 0.05, [60, 24, 41], [7, 1, 3])
    np.testing.assert_array_equal(tab.steps_per_cycle, [24, 41, 60])
    np.testing.assert_array_equal(tab.cycles, [1, 3, 7])
    assert tab.storage_modulus.shape == tab.loss_factor.shape == (3, 3)
    for i, P in enumerate(tab.steps_per_cycle):
        for j, k in enumerate(tab.cycles):
            ke = ved.kelvin_equivalent(mat, T20, 12.8, 0.05, n_cycles=int(k), cycle=int(k),
                                       steps_per_cycle=int(P))
            # a longer run builds its history kernel for more steps: equal to 1e-10 or better
            assert tab.storage_modulus[i, j] == pytest.approx(ke.storage_modulus, rel=1e-10)
            assert tab.loss_factor[i, j] == pytest.approx(ke.loss_factor, rel=1e-10)


@pytest.mark.parametrize("P, k", [(43, 27), (31, 9), (57, 2)])
def test_match_procedure_recovers_a_synthesised_procedure(mat, P, k):
    ke = ved.kelvin_equivalent(mat, T20, 12.8, 0.05, n_cycles=k, cycle=k, steps_per_cycle=P)
    tab = ved.kelvin_procedure(mat, T20, 12.8, 0.05, np.arange(25, 66), np.arange(1, 36))
    m = ved.match_procedure(tab, ke.storage_modulus, ke.loss_factor)
    assert (m.steps_per_cycle, m.cycle) == (P, k)
    assert max(abs(r) for r in m.residuals) < 1e-8
    assert m.cost.shape == (41, 35) and m.consistent is None
    # still found with the target rounded to 4 significant digits (cells differ by >= 0.1 %)
    m4 = ved.match_procedure(tab, float(f"{ke.storage_modulus:.4g}"), float(f"{ke.loss_factor:.4g}"))
    assert (m4.steps_per_cycle, m4.cycle) == (P, k)
    # the tolerance mask holds the exact procedure and excludes far ones
    mt = ved.match_procedure(tab, ke.storage_modulus, ke.loss_factor,
                             tolerance=(1e-3 * ke.storage_modulus, 1e-3))
    i, j = list(tab.steps_per_cycle).index(P), list(tab.cycles).index(k)
    assert mt.consistent[i, j] and 0 < mt.consistent.sum() < 0.05 * mt.consistent.size


def test_match_procedure_weighs_relative_errors(mat):
    """G_E of one procedure, eta of another: in relative terms eta (1 % apart) counts as much as
    G_E, so the match takes the step of the eta and a nearby cycle for G_E; a misfit in [Pa] and
    [-] would follow G_E alone and return the procedure of the G_E."""
    tab = ved.kelvin_procedure(mat, T20, 12.8, 0.05, np.arange(25, 66), np.arange(1, 36))
    i43, i31 = list(tab.steps_per_cycle).index(43), list(tab.steps_per_cycle).index(31)
    G, eta = tab.storage_modulus[i43, 26], tab.loss_factor[i31, 26]   # cycle 27 of P = 43, 31
    assert eta < 0.99 * tab.loss_factor[i43, 26]
    m = ved.match_procedure(tab, G, eta)
    assert m.steps_per_cycle == 31 and abs(m.cycle - 27) <= 4
    assert max(abs(r) for r in m.residuals) < 1e-3
    np.testing.assert_allclose(m.cost, (tab.storage_modulus / G - 1) ** 2 + (tab.loss_factor / eta - 1) ** 2)


def test_kelvin_procedure_trends_and_fine_step_limit(mat, linear):
    """G_E falls cycle by cycle (softening); eta rises towards the frozen-G closed form as the step
    gets finer, with the order 2 - alpha of the L1 scheme; the closed form does not depend on G."""
    Ps = [25, 50, 100, 200, 400, 800, 1600]
    eta0 = frozen_loss_factor(mat.alpha, 12.8)
    Gs = ved.complex_modulus(linear, T20, 12.8)
    assert Gs.imag / Gs.real == pytest.approx(eta0, rel=1e-13)
    lin = ved.kelvin_procedure(linear, T20, 12.8, 0.05, Ps, [20])
    err = np.abs(lin.loss_factor[:, 0] / eta0 - 1)
    assert np.all(np.diff(lin.loss_factor[:, 0]) > 0)
    order = np.log2(err[:-1] / err[1:])
    assert np.all((order > 1.25) & (order < 1.55)), order  # 2 - alpha = 1.4
    assert err[-1] < 3e-4
    soft = ved.kelvin_procedure(mat, T20, 12.8, 0.05, Ps, [2, 5, 10, 20])
    assert np.all(np.diff(soft.storage_modulus, axis=1) < 0)     # softening, cycle by cycle
    assert np.all(np.diff(soft.loss_factor[:, 1:], axis=0) > 0)  # finer step, larger eta
    np.testing.assert_allclose(soft.loss_factor[-1, 1:], eta0, rtol=1e-3)
    # coarse steps lose eta: about 6 % at 25 steps per cycle
    assert soft.loss_factor[0, -1] < 0.95 * eta0


def test_kelvin_procedure_bad_input(mat):
    tab = ved.kelvin_procedure(mat, T20, 12.8, 0.05, [40], [2])
    with pytest.raises(ValueError, match="steps_per_cycle must be an integer >= 4, got 3"):
        ved.kelvin_procedure(mat, T20, 12.8, 0.05, [3, 40], [2])
    with pytest.raises(ValueError, match="steps_per_cycle must be an integer >= 4, got 40.5"):
        ved.kelvin_procedure(mat, T20, 12.8, 0.05, [40.5], [2])
    with pytest.raises(ValueError, match="cycles must be an integer >= 1, got 0"):
        ved.kelvin_procedure(mat, T20, 12.8, 0.05, [40], [0, 2])
    with pytest.raises(ValueError, match="cycles must hold distinct integers"):
        ved.kelvin_procedure(mat, T20, 12.8, 0.05, [40], [2, 2])
    with pytest.raises(ValueError, match="cycles must be a non-empty 1-D sequence"):
        ved.kelvin_procedure(mat, T20, 12.8, 0.05, [40], [])
    with pytest.raises(ValueError, match=r"strain_amplitude must be > 0 \[-\]"):
        ved.kelvin_procedure(mat, T20, 12.8, -0.05, [40], [2])
    with pytest.raises(ValueError, match="procedures must be a KelvinProcedure"):
        ved.match_procedure((tab.storage_modulus, tab.loss_factor), 4.4e6, 1.19)
    with pytest.raises(ValueError, match=r"storage_modulus must be > 0 \[Pa\]"):
        ved.match_procedure(tab, 0.0, 1.19)
    with pytest.raises(ValueError, match=r"loss_factor must be > 0 \[-\]"):
        ved.match_procedure(tab, 4.4e6, -1.0)
    with pytest.raises(ValueError, match="tolerance must be a pair"):
        ved.match_procedure(tab, 4.4e6, 1.19, tolerance=0.01)
    with pytest.raises(ValueError, match=r"tolerance\[1\] must be >= 0"):
        ved.match_procedure(tab, 4.4e6, 1.19, tolerance=(1e3, -0.01))


# ------------------------------------------------------------------------------------------
# Bad input
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("field, value, match", [
    ("alpha", 0.0, r"alpha must be in \(0, 1\)"),
    ("alpha", 1.0, r"alpha must be in \(0, 1\)"),
    ("alpha", -0.2, r"alpha must be in \(0, 1\)"),
    ("A0", -1.0, r"A0 must be > 0 \[Pa\]"),
    ("amplitude", -0.5, "amplitude must be >= 0"),
    ("beta", -1e-7, "beta must be >= 0"),
    ("theta", math.nan, "theta must be finite"),
])
def test_bad_material(mat, field, value, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(mat, **{field: value})


def test_bad_inputs(mat):
    g = np.linspace(0, 0.01, 11)
    with pytest.raises(ValueError, match=r"dt must be > 0 \[s\]"):
        ved.stress(mat, g, 0.0, T20)
    with pytest.raises(ValueError, match=r"dt must be > 0 \[s\]"):
        ved.stress(mat, g, -1e-3, T20)
    with pytest.raises(ValueError, match="strain must hold finite numbers only"):
        ved.stress(mat, np.array([0.0, np.nan, 0.1]), 1e-3, T20)
    with pytest.raises(ValueError, match="strain must be 1-dimensional"):
        ved.stress(mat, np.zeros((3, 3)), 1e-3, T20)
    with pytest.raises(ValueError, match="temperature must be finite"):
        ved.stress(mat, g, 1e-3, math.inf)
    with pytest.raises(ValueError, match="history must be one of"):
        ved.stress(mat, g, 1e-3, T20, history="short")
    with pytest.raises(ValueError, match=r"memory must be > 0 \[s\]"):
        ved.stress(mat, g, 1e-3, T20, history="window", memory=0.0)
    with pytest.raises(ValueError, match=r"shear_area must be > 0 \[m\^2\]"):
        ved.damper_coefficients(1e6, 0.0, 0.6, 1e-3, -0.1, 0.02)
    with pytest.raises(ValueError, match=r"thickness must be > 0 \[m\]"):
        ved.damper_force(1e-3, 1e6, 0.0, 0.6, 1e-3, 0.1, 0.0)
    with pytest.raises(ValueError, match=r"thickness must be > 0 \[m\]"):
        ved.shear_strain(1e-3, -0.02)
    with pytest.raises(ValueError, match="cycle must be an integer"):
        ved.kelvin_equivalent(mat, T20, 12.8, 0.05, n_cycles=3, cycle=4)
    with pytest.raises(ValueError, match="k0 must be a power of two"):
        ved.HistoryState.new(mat, 1e-3, 1, 100, ved.HistoryMethod(k0=10))
    with pytest.raises(ValueError, match=r"history must be one of \['fast', 'full', 'window'\]"):
        ved.HistoryState.new(mat, 1e-3, 1, 100, "fats")
    with pytest.raises(ValueError, match="temperature must be given"):
        ved.HistoryState.new(mat, 1e-3, 1, 100, initial_strain=0.01)
