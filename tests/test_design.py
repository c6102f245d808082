"""design.optimum_area: the 1-D search on synthetic functions with known minima, then on the
retrofitted deck against a grid of areas."""
import numpy as np
import pytest

from vedlib import beams, design, dynamics, retrofit, sections, trains

DECK = beams.load("vinival")
A2 = trains.hslm_a(2)
RF = retrofit.load("vinival-h107")
# a few speeds around the bare deck's 4th resonance (61 m/s) and the shifted ones of the retrofit
SPEEDS = np.array([47.0, 50.0, 55.0, 61.0, 66.0, 69.0])


@pytest.mark.parametrize("f, x_opt", [
    (lambda x: (x - 0.3) ** 2, 0.3),                      # smooth
    (lambda x: abs(x - 0.37) + 0.1, 0.37),                # a kink, as where the governing speed changes
    (lambda x: max(0.5 - x, 2.0 * (x - 0.5)), 0.5),       # a kinked max of two lines (envelope-like)
    (lambda x: (x - 0.1015) ** 2, 0.1015),                # interior, within 2 xtol of the lower end
])
def test_bounded_minimum_finds_known_minima(f, x_opt):
    x, y, at_lo, at_hi, xs, fs = design._bounded_minimum(f, 0.1, 1.0, 1e-3)
    assert abs(x - x_opt) <= 1e-3
    assert y == f(x) and y == fs.min()
    assert not at_lo and not at_hi
    assert xs.size < 40


def test_bounded_minimum_flags_an_end():
    x, y, at_lo, at_hi, xs, _ = design._bounded_minimum(lambda x: x, 0.1, 1.0, 1e-3)
    assert (x, at_lo, at_hi) == (0.1, True, False) and xs[-1] == 0.1
    x, y, at_lo, at_hi, *_ = design._bounded_minimum(lambda x: -x, 0.1, 1.0, 1e-3)
    assert (x, at_lo, at_hi) == (1.0, False, True)


@pytest.mark.parametrize("model", [dict(), dict(damper_model="kelvin", kelvin=(4.448e6, 1.19))])
def test_optimum_area_beats_the_grid_and_sits_between_its_neighbours(model):
    """At 20 °C the worst peak over the speeds has an interior minimum in the area (Fig. 13d)."""
    opt = design.optimum_area(DECK, A2, SPEEDS, RF, 20.0, bounds=(0.01, 0.6), xtol=2e-3, **model)
    assert not opt.at_lower_bound and not opt.at_upper_bound
    grid = np.linspace(0.05, 0.55, 11)
    peaks = np.array([design.worst_peak(DECK, [A2], SPEEDS, RF.with_shear_area(S), [20.0],
                                        **model)[0] for S in grid])
    k = int(np.argmin(peaks))
    assert 0 < k < grid.size - 1                          # the grid itself brackets a minimum
    assert grid[k - 1] < opt.shear_area < grid[k + 1]
    assert opt.peak <= peaks.min()
    for S in (opt.shear_area - 0.02, opt.shear_area + 0.02):
        assert design.worst_peak(DECK, [A2], SPEEDS, RF.with_shear_area(S), [20.0],
                                 **model)[0] >= opt.peak
    # the record is consistent: the peak is the worst peak at the area found
    assert opt.peak == design.worst_peak(DECK, [A2], SPEEDS, RF.with_shear_area(opt.shear_area),
                                         [20.0], **model)[0]
    assert opt.evaluations == opt.areas.size == opt.peaks.size and opt.peak == opt.peaks.min()
    env = dynamics.envelope(DECK, A2, SPEEDS, retrofit=RF.with_shear_area(opt.shear_area),
                            temperature=20.0, **model)
    np.testing.assert_array_equal(opt.envelopes[A2.name], env)


def test_optimum_area_on_a_bound_is_flagged():
    """At 40 °C the soft material wants more area than 0.10 m²: the search ends on the upper bound."""
    opt = design.optimum_area(DECK, [A2], SPEEDS, RF, 40.0, bounds=(0.02, 0.10), xtol=2e-3)
    assert opt.at_upper_bound and not opt.at_lower_bound
    assert opt.shear_area == 0.10


def test_optimum_area_bad_input():
    for bounds, match in (((0.2, 0.1), r"bounds must have lo < hi \[m\^2\], got \(0.2, 0.1\)"),
                          ((-0.1, 0.1), r"bounds\[0\] must be >= 0 \[m\^2\], got -0.1"),
                          ((0.0, np.inf), r"bounds\[1\] must be finite \[m\^2\], got inf"),
                          (0.1, r"bounds must be a pair \(lo, hi\) \[m\^2\], got 0.1")):
        with pytest.raises(ValueError, match=match):
            design.optimum_area(DECK, A2, SPEEDS, RF, 20.0, bounds=bounds)
    with pytest.raises(ValueError, match=r"xtol must be > 0 \[m\^2\], got 0.0"):
        design.optimum_area(DECK, A2, SPEEDS, RF, 20.0, xtol=0.0)
    with pytest.raises(ValueError, match=r"xtol must be < hi - lo"):
        design.optimum_area(DECK, A2, SPEEDS, RF, 20.0, bounds=(0.1, 0.2), xtol=0.2)
    with pytest.raises(ValueError, match="trains must hold at least one train, got none"):
        design.optimum_area(DECK, [], SPEEDS, RF, 20.0)
    with pytest.raises(ValueError, match="trains must have distinct names"):
        design.optimum_area(DECK, [A2, A2], SPEEDS, RF, 20.0)
    with pytest.raises(ValueError, match="retrofit must be a vedlib.retrofit.Retrofit"):
        design.optimum_area(DECK, A2, SPEEDS, "vinival-h107", 20.0)
    with pytest.raises(ValueError, match="temperature must be finite"):
        design.optimum_area(DECK, A2, SPEEDS, RF, float("nan"))


def test_search_candidates_are_checked():
    assert design.Search().area_factors == (0.5, 0.75, 1.0, 1.25, 1.5)
    with pytest.raises(ValueError, match="area_factors must hold finite values > 0"):
        design.Search(area_factors=(1.0, -0.5))
    with pytest.raises(ValueError, match="height_step must be > 0"):
        design.Search(height_step=0.0)
    with pytest.raises(ValueError, match=r"kelvin must be a pair \(G_E \[Pa\], eta \[-\]\)"):
        design.dimension(beams.load("vinival"), [trains.hslm_a(2)], [60.0], sections.load(),
                         retrofit.load("vinival-h107"), kelvin=(4.4e6,))
    with pytest.raises(ValueError, match="search must be a vedlib.design.Search, got dict"):
        design.dimension(beams.load("vinival"), [trains.hslm_a(2)], [60.0], sections.load(),
                         retrofit.load("vinival-h107"), search={"height_step": 0.1})


def test_optimum_curve_names_a_girder_that_locks_the_deck():
    """A deep girder under a short stiff deck: the 2-DOF resonant amplification at the optimum
    falls below 1, where Eq. (23) has no effective damping; the error names the height and A_R
    (it printed an array of both heights' A_R)."""
    from vedlib import catalogue
    deck = catalogue.deck(6.0, 16.399, 9754.0)
    fam = catalogue.section_family(deck)
    eta = design.kelvin_fit(deck, catalogue.base_retrofit(deck).material)[1]
    lo, hi = fam.height_range
    ok = design.optimum_curve(deck, fam, [lo], eta)
    assert ok.amplification[0] > 1.0
    with pytest.raises(ValueError, match=r"the girder of h = 1\.372 m locks the deck: its resonant "
                                         r"amplification A_R = 0\.85\d* < 1 at the optimum"):
        design.optimum_curve(deck, fam, [lo, hi], eta)


def test_height_for_damping_out_of_reach_states_the_reach():
    """A damping the family cannot supply: the error gives zeta_1-DOF at both ends of the
    height range, the values of the optimum curve there."""
    from vedlib import beams, sections
    deck, fam = beams.load("vinival"), sections.load()
    lo, hi = fam.height_range
    z = design.optimum_curve(deck, fam, [lo, hi], 1.19).zeta_eff
    with pytest.raises(ValueError, match=rf"zeta_1-DOF {z[0]:.4g} at h = {lo:g} m to "
                                         rf"{z[1]:.4g} at h = {hi:g} m"):
        design.height_for_damping(deck, fam, 0.9, 1.19)


@pytest.mark.parametrize("refine", [False, True])
def test_a_check_that_stops_at_its_first_excess_chooses_the_same_design(refine):
    """stop_at_excess shortens only the rejected candidates' checks: the same candidates are
    tried and the same one is chosen, each value it did compute is the full check's, and what
    it skipped is NaN (some candidate skipped something, or the option did nothing)."""
    speeds = np.array([214.4, 218.0]) / 3.6
    args = (DECK, [A2, trains.load("ICE2")], speeds, sections.load("aashto_pci"), RF)
    kw = dict(temperatures=(0.0, 20.0, 40.0), limit=3.5, refine=refine,
              search=design.Search(area_factors=(0.25, 0.5, 1.0), height_step=0.1))
    full = design.dimension(*args, **kw)
    short = design.dimension(*args, stop_at_excess=True, **kw)
    assert full.retrofit is not None and len(full.iterations) > 1
    assert (short.height, short.shear_area) == (full.height, full.shear_area)
    assert [i.accepted for i in short.iterations] == [i.accepted for i in full.iterations]
    assert short.iterations[-1] == full.iterations[-1]              # the chosen: every value
    skipped = 0
    for s, f in zip(short.iterations, full.iterations):
        p, q = np.array(s.peaks), np.array(f.peaks)
        done = np.isfinite(p)
        skipped += int((~done).sum())
        assert (p[done] <= q[done]).all()          # a lower bound where it stopped in a train
        if not s.accepted:
            assert np.nanmax(p) > 3.5                # and over the limit, as the full check
    assert skipped > 0
    with pytest.raises(ValueError, match="stop_at_excess must be True or False"):
        design.Procedure(stop_at_excess=1)
