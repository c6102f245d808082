"""Reconstruction of the paper's unknowns: bounds against closed forms, the fit against itself."""
import dataclasses
import math

import numpy as np
import pytest

from vedlib import beams, dynamics, retrofit, sections, trains
from vedlib.paper import reconstruct as rc
from vedlib.paper.reconstruct.unknowns import growth_exponents


@pytest.fixture(scope="module")
def deck():
    return beams.load("vinival")


@pytest.fixture(scope="module")
def family():
    return sections.load("aashto_pci")


def test_scaled_family_identity_and_scaling(family):
    same = rc.ScaledFamily.of(family, rc.Unknowns())
    h = np.array([0.72, 0.95, 1.07, 1.2, 1.35])
    np.testing.assert_array_equal(same.area(h), family.area(h))
    np.testing.assert_array_equal(same.second_moment(h), family.second_moment(h))
    u = rc.Unknowns(area_scale=0.9, inertia_scale=1.2, area_exponent_shift=-1.0,
                    inertia_exponent_shift=-2.0)
    f = rc.ScaledFamily.of(family, u)
    # at h_ref the scale factors act alone; away from it the growth is bent by (h/h_ref)^shift
    assert f.area(1.07) == pytest.approx(0.9 * family.area(1.07), rel=1e-14)
    assert f.second_moment(1.2) == pytest.approx(
        1.2 * family.second_moment(1.2) * (1.2 / 1.07) ** -2.0, rel=1e-14)
    pA, pI = f.exponents(1.07, 1.2)
    pA0, pI0 = same.exponents(1.07, 1.2)
    assert pA == pytest.approx(pA0 - 1.0, rel=1e-12) and pI == pytest.approx(pI0 - 2.0, rel=1e-12)


def test_tabulated_family_is_exact(family):
    u = rc.Unknowns(area_scale=0.8, inertia_scale=1.1, area_exponent_shift=-0.7,
                    inertia_exponent_shift=-1.3)
    f = rc.ScaledFamily.of(family, u)
    tab = f.tabulated(extra_heights=(1.07, 1.2))
    h = np.linspace(0.72, 1.36, 37)
    np.testing.assert_allclose(tab.area(h), f.area(h), rtol=1e-12)
    np.testing.assert_allclose(tab.second_moment(h), f.second_moment(h), rtol=1e-12)


def test_locked_pair_closed_form(deck, family):
    aux = family.beam(1.07, deck.length)
    lp = rc.locked_pair(deck, aux)
    m = deck.mass_per_length + aux.mass_per_length
    EI = deck.flexural_rigidity + aux.flexural_rigidity
    assert lp.frequency(1) == pytest.approx(math.pi / (2 * deck.length ** 2) * math.sqrt(EI / m),
                                            rel=1e-13)
    # a massless, flexible partner changes nothing; damping of the sum of the two dashpots
    ghost = dataclasses.replace(aux, mass_per_length=1e-9, flexural_rigidity=1e-3)
    assert rc.locked_pair(deck, ghost).frequency(1) == pytest.approx(deck.frequency(1), rel=1e-9)
    assert rc.locked_pair(deck, ghost).damping_ratio == pytest.approx(deck.damping_ratio, rel=1e-9)
    with pytest.raises(ValueError, match="length"):
        rc.locked_pair(deck, dataclasses.replace(aux, length=10.0))


def test_rigid_dampers_reach_the_locked_pair(deck):
    """K_D -> infinity in the coupled (Kelvin) model: the locked pair's resonance and peak."""
    train = trains.hslm_a(2)
    speeds = np.arange(236.0, 262.01, 1.0) / 3.6
    rf = retrofit.load("vinival-h107")
    lim = rc.limits(deck, rf, train, speeds, characteristic_length=19.0)
    e = dynamics.envelope(deck, train, speeds, retrofit=rf, n_modes=1, n_aux_modes=1,
                         damper_model="kelvin", kelvin=(1e11, 1e-6))
    assert speeds[e.argmax()] == lim.locked_speed
    assert e.max() == pytest.approx(lim.locked_peak, rel=5e-3)
    # the 4th resonance of the pair, v_4 = f_L D / 4, lies within one grid step of the peak speed
    assert abs(lim.locked_resonance_speeds[3] - lim.locked_speed) < 1.0 / 3.6


def test_absent_dampers_give_the_bare_deck(deck):
    train = trains.hslm_a(2)
    speeds = np.arange(200.0, 240.01, 4.0) / 3.6
    rf = retrofit.load("vinival-h120").with_shear_area(0.0)
    lim = rc.limits(deck, rf, train, speeds)
    e = dynamics.envelope(deck, train, speeds, retrofit=rf, n_modes=1, n_aux_modes=1,
                         damper_model="kelvin", kelvin=(4.448e6, 1.19))
    # the deck decouples: the coupled Newmark run is the bare deck's Newmark run...
    newmark = [dynamics.passage(deck, train, v, n_modes=1, method="newmark").peak_acceleration
               for v in speeds]
    np.testing.assert_allclose(e, newmark, rtol=1e-9)
    # ...and the free limit (exact recurrence) is the same peak to Newmark's O(dt^2) error
    assert e.max() == pytest.approx(lim.free_peak, rel=5e-3)
    assert lim.free_frequency == pytest.approx(deck.frequency(1))


def _small_setting():
    s = rc.paper_setting(speeds=np.arange(205.0, 265.01, 6.0) / 3.6)
    return s


PEAKS = tuple(t for t in rc.PAPER_TARGETS if t.kind == "peak")


def test_fit_recovers_known_unknowns():
    """Numbers synthesised by vedlib at known unknowns are fitted back to those unknowns."""
    setting = _small_setting()
    truth = rc.Unknowns(inertia_scale=0.92, thickness=0.016)
    published = rc.predict(truth, setting, PEAKS)
    f = rc.fit(setting, start=rc.Unknowns(inertia_scale=1.0, thickness=0.012),
               free=("inertia_scale", "thickness"), targets=PEAKS, published=published,
               rules=rc.Rules(shape=None))
    assert f.unknowns.inertia_scale == pytest.approx(0.92, rel=2e-3)
    assert f.unknowns.thickness == pytest.approx(0.016, rel=5e-3)
    assert max(abs(r) for r in f.residuals.values()) < 1e-4


def test_sensitivities_have_the_physical_signs():
    setting = _small_setting()
    el = rc.elasticities(rc.Unknowns(), setting, names=("thickness",), targets=PEAKS)
    # thicker layers, softer dampers: the hot (soft-side) peak rises, the cold (stiff-side) falls
    assert el["h107_peak_40C", "thickness"] > 0
    assert el["h107_peak_0C", "thickness"] < 0


def test_bad_input():
    with pytest.raises(ValueError, match="thickness must be > 0"):
        rc.Unknowns(thickness=-0.01)
    with pytest.raises(ValueError, match="positions"):
        rc.Unknowns(positions=())
    with pytest.raises(ValueError, match="kind must be"):
        rc.Target("height", "tallness")
    with pytest.raises(ValueError, match="free must name"):
        rc.fit(_small_setting(), free=("colour",), targets=PEAKS)
    with pytest.raises(ValueError, match="no value for target"):
        rc.residuals({"h107_peak_0C": 4.0}, PEAKS[:1], published={})


def test_calibrated_records_are_the_stored_calibration(deck):
    """The records vinival-*-calibrated are the calibration's unknowns, exactly, and admissible."""
    cal = rc.load("vinival")
    fam = cal.family()
    for tag, h in (("h107", 1.07), ("h120", 1.2)):
        rf = retrofit.load(f"vinival-{tag}-calibrated")
        ref = rc.build_retrofit(cal.unknowns, fam, h, rf.material, deck)
        assert rf.section_height == h
        assert rf.auxiliary_beam.mass_per_length == pytest.approx(
            ref.auxiliary_beam.mass_per_length, rel=1e-13)
        assert rf.auxiliary_beam.flexural_rigidity == pytest.approx(
            ref.auxiliary_beam.flexural_rigidity, rel=1e-13)
        assert [(d.position, d.shear_area, d.thickness) for d in rf.dampers] == \
            [(d.position, d.shear_area, d.thickness) for d in ref.dampers]
    ranges = rc.admissible_ranges(sections.load(cal.base_family))
    for name in cal.free:
        lo, hi = ranges[name]
        assert lo <= getattr(cal.unknowns, name) <= hi, name


def test_the_calibrated_section_is_a_real_familys_shape_at_every_tabulated_height():
    """I/(A h²) of the stored calibration within the four real families' span at each height of
    the calibrated section family's table, and its growth within theirs on every interval."""
    cal = rc.load("vinival")
    stored = sections.load("vinival-calibrated")
    hs = np.array(stored.heights)
    assert set(rc.checked_heights(sections.load(cal.base_family))) == set(stored.heights)
    band = rc.shape_range(hs)
    rho = rc.shape_efficiency(stored, hs)
    assert np.all(rho >= band[:, 0] * (1 - 1e-9)) and np.all(rho <= band[:, 1] * (1 + 1e-9)), \
        (rho, band)
    fams = [sections.load(f) for f in rc.REAL_FAMILIES]
    for h0, h1 in zip(hs[:-1], hs[1:]):
        cover = [f for f in fams if f.height_range[0] <= h0 and h1 <= f.height_range[1]]
        for i in (0, 1):                                   # d ln A / d ln h, d ln I / d ln h
            mine = growth_exponents(stored, h0, h1)[i]
            theirs = [growth_exponents(f, h0, h1)[i] for f in cover]
            assert min(theirs) - 1e-9 <= mine <= max(theirs) + 1e-9, (h0, h1, i, mine, theirs)


def test_each_real_family_is_admissible_and_a_rectangle_is_not():
    """Every real family, taken as the base, sits inside the admissible set (zero shifts, its own
    shape): the rules are the span of those families. A solid rectangle is outside."""
    for name in rc.REAL_FAMILIES:
        f = sections.load(name)
        hs = [h for h in rc.checked_heights(f) if f.height_range[0] <= h <= f.height_range[1]]
        ranges = rc.admissible_ranges(f, heights=hs)
        for shift in ("area_exponent_shift", "inertia_exponent_shift"):
            lo, hi = ranges[shift]
            assert lo - 1e-12 <= 0.0 <= hi + 1e-12, (name, shift, ranges[shift])
        assert rc.shape_penalties(f, hs, "families", margin=0.0) == [0.0] * len(hs), name
    rect = sections.SectionFamily("rect", (0.7, 1.4), (0.28, 0.56), (0.28 * 0.49 / 12,
                                  0.56 * 1.96 / 12), 2500.0, 3.6e10, 0.01)
    assert min(rc.shape_penalties(rect, (0.9144, 1.07, 1.2), "families")) > 0.2
    hs = (0.9144, 1.07, 1.2)                # the band fit passes in is the one read here
    assert rc.shape_penalties(rect, hs, "families", band=rc.shape_range(hs)) == \
        rc.shape_penalties(rect, hs, "families")
    assert rc.shape_penalties(rect, (1.07,), 1 / 12)[0] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="shape rule must be"):
        rc.shape_penalties(rect, (1.07,), "rectangle")


def test_the_growth_rule_of_the_earlier_calibrations_is_kept():
    """heights=(1.07, 1.2): the growth span between the designs only, as the stored calibrations
    fitted before the every-height rule were bounded (their lower shifts are the real families'
    least growth between the designs)."""
    base = sections.load("aashto_pci")
    old = rc.admissible_ranges(base, heights=(1.07, 1.2))
    new = rc.admissible_ranges(base)
    for shift in ("area_exponent_shift", "inertia_exponent_shift"):
        assert old[shift][0] < new[shift][0] <= new[shift][1] <= old[shift][1]
    nu = rc.load("vinival-no-shape-bound").unknowns
    assert old["inertia_exponent_shift"][0] <= nu.inertia_exponent_shift


def test_a_redesign_changes_only_the_second_designs_dampers(deck, family):
    u = rc.Unknowns(thickness=0.012, redesign_thickness=0.02, redesign_shear_area=0.2)
    first = rc.build_retrofit(u, family, 1.07, None, deck)
    second = rc.build_retrofit(u, family, 1.2, None, deck)
    assert (first.dampers[0].shear_area, first.dampers[0].thickness) == (0.12, 0.012)
    assert (second.dampers[0].shear_area, second.dampers[0].thickness) == (0.2, 0.02)
    same = rc.Unknowns(thickness=0.012)
    assert same.dampers_at(1.2) == same.dampers_at(1.07) == (0.12, 0.012)
    assert list(same.vector(("redesign_thickness", "redesign_shear_area"))) == [0.012, 0.12]
    with pytest.raises(ValueError, match="redesign_thickness must be > 0"):
        rc.Unknowns(redesign_thickness=0.0)


def test_the_documented_assumptions_are_the_documented_records(deck):
    """Unknowns() on the AASHTO family rebuilds vinival-h107 / -h120 (the fit starts there)."""
    fam = rc.ScaledFamily.of(sections.load("aashto_pci"), rc.Unknowns())
    for tag, h in (("h107", 1.07), ("h120", 1.2)):
        rf = retrofit.load(f"vinival-{tag}")
        ref = rc.build_retrofit(rc.Unknowns(), fam, h, rf.material, deck)
        assert rf.auxiliary_beam.flexural_rigidity == pytest.approx(
            ref.auxiliary_beam.flexural_rigidity, rel=1e-13)
        assert rf.auxiliary_beam.mass_per_length == pytest.approx(
            ref.auxiliary_beam.mass_per_length, rel=1e-13)
        assert rf.dampers[0].thickness == rc.Unknowns().thickness


def test_shape_efficiency_closed_forms():
    rect = sections.SectionFamily("rect", (1.0, 2.0), (0.4, 0.8), (0.4 / 12, 0.8 * 4 / 12), 2500.0,
                                  3.6e10, 0.01)
    np.testing.assert_allclose(rc.shape_efficiency(rect, (1.0, 1.5, 2.0)), 1 / 12, rtol=1e-12)


def test_equivalent_unknowns_match_the_section_at_both_heights(family):
    nu = sections.load("ndor_nu")
    u = rc.Unknowns(area_scale=0.8, inertia_scale=0.55, thickness=0.013)
    v = rc.equivalent_unknowns(u, nu, family)
    a, b = rc.ScaledFamily.of(nu, u), rc.ScaledFamily.of(family, v)
    for h in (1.07, 1.2):
        assert float(b.area(h)) == pytest.approx(float(a.area(h)), rel=1e-12)
        assert float(b.second_moment(h)) == pytest.approx(float(a.second_moment(h)), rel=1e-12)
    assert v.thickness == u.thickness


def test_the_package_keeps_its_public_names_and_its_command():
    import subprocess
    import sys
    for name in rc.__all__:
        assert getattr(rc, name) is not None, name
    assert rc.fit.__module__ == "vedlib.paper.reconstruct.fitting"
    res = subprocess.run([sys.executable, "-m", "vedlib.paper.reconstruct", "--help"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("usage: python -m vedlib.paper.reconstruct")


@pytest.mark.parametrize("name, unknown", [("vinival-redesign-thickness", "redesign_thickness"),
                                           ("vinival-redesign-shear-area", "redesign_shear_area")])
def test_the_redesign_hypotheses_are_stored_as_hypotheses(name, unknown):
    """The fits of A.5's hypothesis free exactly one redesign unknown beside the five, keep the
    real families' shape, and their files say that the paper's text does not support them."""
    cal = rc.load(name)
    assert cal.free == rc.PARAMETERS + (unknown,)
    assert getattr(cal.unknowns, unknown) is not None
    other = next(n for n in rc.REDESIGN_PARAMETERS if n != unknown)
    assert getattr(cal.unknowns, other) is None
    assert cal.unknowns.dampers_at(1.2) != cal.unknowns.dampers_at(1.07)
    fam = cal.family()
    hs = rc.checked_heights(sections.load(cal.base_family))
    assert max(rc.shape_penalties(fam, hs, "families", margin=0.0)) == 0.0
    from vedlib._data import resolve
    text = resolve("calibrations", name, ".toml").read_text(encoding="utf-8")
    assert "Hypothesis beyond the paper's text" in text and f"({unknown})" in text


def test_records_write_the_calibration_they_were_given(tmp_path):
    """`records` of a fit (here the stored calibration's unknowns) writes a calibration that
    loads as those unknowns and states the admissible rules it was given, and the section and
    retrofit records stored in data/, byte for byte."""
    from vedlib._data import DATA_DIR
    cal = rc.load("vinival")
    setting = rc.paper_setting(base_family=cal.base_family)
    targets = tuple(t for t in rc.PAPER_TARGETS if t.key in cal.fitted_to)
    result = rc.Fit(cal.unknowns, cal.free, targets, {t.key: 1.0 for t in targets},
                    {t.key: 0.0 for t in targets}, 0.0, 1, cal.unknowns)
    rules = rc.Rules(bounds={"thickness": (0.005, 0.03)}, shape=None,
                     growth_heights=rc.DESIGN_HEIGHTS)
    files = rc.records(result, setting, "vinival", rules=rules)
    path = tmp_path / "t.toml"
    path.write_text(files["calibrations/vinival.toml"], encoding="utf-8")
    back = rc.load(path)
    assert back.unknowns == cal.unknowns and back.free == cal.free
    text = files["calibrations/vinival.toml"]
    assert "shape: none" in text and "(0.005, 0.03)" in text
    assert "interval of heights " + ", ".join(f"{h:g}" for h in rc.DESIGN_HEIGHTS) in text
    others = [rel for rel in files if not rel.startswith("calibrations/")]
    assert len(others) == 3
    for rel in others:
        assert files[rel] == (DATA_DIR / rel).read_text(encoding="utf-8"), rel


def test_the_bound_test_sees_a_value_at_its_bound():
    """`at_bound` names the bound a value sits at, within `AT_BOUND` of the range's span: a value
    on its bound or a hair inside it is at it, one well inside is not. The stored calibration's
    exponent shifts sit at their upper bound (0, the AASHTO growth), 1e-3 and 2.4e-3 of their
    span inside it, which an absolute 1e-6 tolerance did not see."""
    lo, hi = -0.5, 0.0
    assert rc.at_bound(hi, (lo, hi)) == "upper" and rc.at_bound(lo, (lo, hi)) == "lower"
    assert rc.at_bound(-1e-3, (lo, hi)) == "upper"                      # 2e-3 of the span
    assert rc.at_bound(lo + 0.5 * rc.AT_BOUND * 0.5, (lo, hi)) == "lower"
    assert rc.at_bound(-2 * rc.AT_BOUND * 0.5, (lo, hi)) == ""
    assert rc.at_bound(-0.25, (lo, hi)) == ""
    assert rc.at_bound(0.1, (lo, hi)) == "upper" and rc.at_bound(-0.6, (lo, hi)) == "lower"
    with pytest.raises(ValueError, match="bounds must be"):
        rc.at_bound(0.0, (0.0, 0.0))
    cal = rc.load("vinival")
    ranges = rc.admissible_ranges(sections.load(cal.base_family))
    where = {n: rc.at_bound(getattr(cal.unknowns, n), ranges[n]) for n in rc.PARAMETERS}
    assert where == {"area_scale": "", "inertia_scale": "", "area_exponent_shift": "upper",
                     "inertia_exponent_shift": "upper", "thickness": ""}, where
    old = [n for n in rc.PARAMETERS
           if min(abs(getattr(cal.unknowns, n) - b) for b in ranges[n])
           <= 1e-6 * max(1.0, abs(getattr(cal.unknowns, n)))]
    assert old == []                        # the absolute test A.5 used saw no bound at all
    hs = rc.checked_heights(sections.load(cal.base_family))
    band, rho = rc.shape_range(hs), rc.shape_efficiency(cal.family(), hs)
    assert [rc.at_bound(r, b) for r, b in zip(rho, band)] == ["lower"] * len(hs)


def test_the_starts_of_a_stored_fit_are_read_from_its_file():
    assert rc.fit_starts("vinival") == {"vinival-nu": 0.0209, "documented": 0.01514}
    for name in ("vinival-redesign-thickness", "vinival-redesign-shear-area"):
        assert list(rc.fit_starts(name)) == ["vinival"]
    assert rc.UNMATCHED == 0.05
