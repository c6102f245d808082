"""The jitted kernels against their naive twins of tests/naive.py, on small cases."""
import numpy as np

from naive import bare_passage_naive, coupled_passage_naive
from vedlib import beams, coupled, dynamics, retrofit, trains


def test_bare_exact_kernel_matches_its_naive_twin():
    deck = beams.load("vinival")
    train = trains.Train("three axles", [0.0, 2.5, 11.0], [1.7e5, 1.2e5, 1.9e5])
    p = dynamics.passage(deck, train, 70.0, n_modes=3, tail=0.1)
    d, a = bare_passage_naive(deck, train, 70.0, p.dt, p.time.size, 3, p.counted_modes)
    scale_d, scale_a = np.max(np.abs(d)), np.max(np.abs(a))
    assert np.max(np.abs(p.midspan_displacement - d)) < 1e-9 * scale_d
    assert np.max(np.abs(p.midspan_acceleration - a)) < 1e-9 * scale_a


def test_coupled_fractional_kernel_matches_its_naive_twin():
    deck, rf = beams.load("vinival"), retrofit.load("vinival-h107")
    train = trains.Train("two axles", [0.0, 3.0], [1.7e5, 1.7e5])
    p = dynamics.passage(deck, train, 80.0, retrofit=rf, temperature=10.0, n_modes=2, n_aux_modes=1,
                        tail=0.05, history="full", tol=1e-13)
    system = coupled.assemble(deck, rf, 2, 1)
    d, a = coupled_passage_naive(system, train, deck.length, 80.0, p.dt, p.time.size,
                                 rf.material, 10.0, [x.shear_area for x in rf.dampers],
                                 [x.thickness for x in rf.dampers])
    assert np.max(np.abs(p.midspan_displacement - d)) < 1e-8 * np.max(np.abs(d))
    assert np.max(np.abs(p.midspan_acceleration - a)) < 1e-8 * np.max(np.abs(a))
