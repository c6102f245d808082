"""The tuned mass's record and Den Hartog's tuning against independent computations: the
primary's amplification by a complex solve of the two-degree system, the fixed points that no
damping moves, their equal heights at the tuning, and the flat top the tuned damping gives."""
import math

import numpy as np
import pytest

from vedlib import beams, tuned_mass as tm


def _complex_solve(mu, f, zeta, g):
    """|x_1|/x_st of the primary (M = 1, k_1 = 1) with the tuned mass (mu, f, own zeta) under
    a unit harmonic force at g: (K - g^2 M + i g C) x = (1, 0)."""
    k2, c2 = mu * f * f, 2.0 * zeta * mu * f
    out = []
    for w in np.atleast_1d(g):
        A = np.array([[1.0 + k2 - w * w + 1j * w * c2, -k2 - 1j * w * c2],
                      [-k2 - 1j * w * c2, k2 - mu * w * w + 1j * w * c2]])
        out.append(abs(np.linalg.solve(A, [1.0, 0.0])[0]))
    return np.array(out)


@pytest.mark.parametrize("mu, f, zeta", [(0.02, 0.98, 0.05), (0.1, 0.9, 0.2), (0.01, 1.1, 0.0)])
def test_amplification_is_the_two_degree_solve(mu, f, zeta):
    g = np.linspace(0.5, 1.5, 201)
    np.testing.assert_allclose(tm.amplification(mu, f, zeta, g), _complex_solve(mu, f, zeta, g),
                               rtol=1e-9, atol=1e-12)   # 0 at the undamped antiresonance


@pytest.mark.parametrize("mu", [0.005, 0.02, 0.1])
def test_fixed_points_are_equal_and_move_with_no_damping(mu):
    opt = tm.den_hartog(mu)
    for g in opt.fixed_point_ratios:
        a = [tm.amplification(mu, opt.frequency_ratio, z, g)[0] for z in (0.001, 0.05, 0.5, 5.0)]
        np.testing.assert_allclose(a, opt.fixed_point_amplification, rtol=1e-9)
    # detuned, the two fixed points part: the tuning is what makes them equal
    f = 1.05 * opt.frequency_ratio
    lo, hi = (tm.amplification(mu, f, 0.1, g)[0] for g in opt.fixed_point_ratios)
    assert abs(lo / hi - 1) > 0.05


@pytest.mark.parametrize("mu", [0.005, 0.02, 0.1])
def test_the_tuned_damping_gives_a_flat_top_at_the_fixed_points(mu):
    """Den Hartog's damping is an average of the two that make each fixed point a maximum: the
    curve's top is within 0.5 % of the fixed points' height; half or twice it is higher."""
    opt = tm.den_hartog(mu)
    g = np.linspace(0.6, 1.4, 80001)
    top = lambda z: tm.amplification(mu, opt.frequency_ratio, z, g).max()
    assert top(opt.damping_ratio) == pytest.approx(opt.fixed_point_amplification, rel=5e-3)
    assert top(opt.damping_ratio) >= opt.fixed_point_amplification * (1 - 1e-9)
    assert min(top(0.5 * opt.damping_ratio), top(2.0 * opt.damping_ratio)) > \
        1.03 * top(opt.damping_ratio)
    assert opt.damping_ratio == pytest.approx(opt.primary_damping_ratio * (1 + mu), rel=1e-14)


def test_tune_takes_the_first_modal_mass_at_the_section():
    deck = beams.load("vinival")
    t = tm.tune(deck, 0.02)
    assert t.position == deck.length / 2
    assert t.mass == pytest.approx(0.02 * deck.mass_per_length * deck.length / 2, rel=1e-12)
    assert t.frequency == pytest.approx(deck.frequency(1) / 1.02, rel=1e-12)
    assert t.damping_ratio == pytest.approx(math.sqrt(3 * 0.02 / (8 * 1.02)), rel=1e-12)
    q = tm.tune(deck, 0.02, position=deck.length / 4)       # sin^2(pi/4) = 1/2: twice the mass
    assert q.mass == pytest.approx(2 * t.mass, rel=1e-12) and q.frequency == t.frequency
    assert t.stiffness == pytest.approx(t.mass * (2 * math.pi * t.frequency) ** 2)
    assert t.damping == pytest.approx(2 * t.damping_ratio * t.mass * 2 * math.pi * t.frequency)


def test_bad_tuned_masses_are_refused_by_name():
    deck = beams.load("vinival")
    with pytest.raises(ValueError, match="mass must be > 0"):
        tm.TunedMass(5.0, 0.0, 3.0, 0.05)
    with pytest.raises(ValueError, match="frequency must be > 0"):
        tm.TunedMass(5.0, 1e3, -1.0, 0.05)
    with pytest.raises(ValueError, match="damping_ratio must be < 1"):
        tm.TunedMass(5.0, 1e3, 3.0, 1.0)
    with pytest.raises(ValueError, match="damping_ratio must be >= 0"):
        tm.TunedMass(5.0, 1e3, 3.0, -0.1)
    with pytest.raises(ValueError, match="position must be inside the span"):
        tm.TunedMass(-1.0, 1e3, 3.0, 0.05).check_deck(deck)
    with pytest.raises(ValueError, match="position must be inside the span"):
        tm.tune(deck, 0.02, position=deck.length)
    with pytest.raises(ValueError, match="mass_ratio must be > 0"):
        tm.den_hartog(0.0)
    with pytest.raises(ValueError, match="forcing_ratio must be >= 0"):
        tm.amplification(0.02, 0.98, 0.1, [-1.0])
