"""The rules of a check (`vedlib.rules`): the cited formulas against hand values, the paper's preset
as today's defaults bit for bit, the modes and damping a run gets, and the outputs that name them."""
import csv
import dataclasses
import tomllib

import numpy as np
import pytest

from vedlib import beams, catalogue, constants, design, dynamics, modal, retrofit, rules
from vedlib import sections, sweep, trains, twodof
from vedlib.cli import main

DECK = beams.load("vinival")
A2 = trains.hslm_a(2)
FIG7 = np.arange(144.0, 306.0 + 1e-9, 3.6) / 3.6          # the speeds of Fig. 7 [m/s]
RF = retrofit.load("vinival-h107")


def _dzeta_percent(L):
    """EN 1991-2 6.4.6.3.1, Figure 6.15, as the cited implementation writes it (data/rules):
    (0.0187 L - 0.00064 L^2) / (1 - 0.0441 L - 0.0044 L^2 + 0.000255 L^3) [%], L < 30 m."""
    return (0.0187 * L - 0.00064 * L ** 2) / (1 - 0.0441 * L - 0.0044 * L ** 2 + 0.000255 * L ** 3)


# ---------------------------------------------------------------- the formulas

def test_additional_damping_of_vinival_by_hand():
    # L = 9.70 m: numerator 0.0187*9.7 - 0.00064*94.09 = 0.1211724; denominator
    # 1 - 0.42777 - 0.413996 + 0.000255*912.673 = 0.39096 -> 0.30993 %
    assert rules.additional_damping(9.70) == pytest.approx(0.0030993109, rel=1e-8)
    assert rules.EN1990.damping(DECK) == pytest.approx(0.02 + 0.0030993109, rel=1e-8)


@pytest.mark.parametrize("L", [1.0, 4.0, 7.5, 12.0, 15.0, 20.0, 25.0, 29.0])
def test_additional_damping_is_the_cited_formula(L):
    assert rules.additional_damping(L) == pytest.approx(_dzeta_percent(L) / 100, rel=1e-14)


@pytest.mark.parametrize("L", [29.3, 29.9, 30.0, 31.0, 60.0])
def test_no_additional_damping_from_the_numerators_zero_on(L):
    # the formula is negative between 29.22 m (0.0187/0.00064) and 30 m: taken as 0, and 0 from 30 m
    assert rules.additional_damping(L) == 0.0
    if L < 30.0:
        assert _dzeta_percent(L) < 0.0


def test_additional_damping_refuses_a_bad_span():
    with pytest.raises(ValueError, match="length must be > 0"):
        rules.additional_damping(-1.0)


@pytest.mark.parametrize("f1", [0.9, 1.5, 2.0, 3.0, 3.4, 4.0, 12.8, 25.0])
def test_en1990_counts_every_mode_up_to_the_greatest_of_the_three(f1):
    deck = dataclasses.replace(DECK, flexural_rigidity=DECK.flexural_rigidity
                               * (f1 / DECK.frequency(1)) ** 2)
    f = deck.frequency(np.arange(1, 60))
    f_max = max(30.0, 1.5 * f[0], f[2])
    assert rules.en1990_frequency(deck) == f_max
    assert rules.EN1990.counted_modes(deck) == int(np.sum(f <= f_max))   # brute force
    assert rules.EN1990.counted_modes(deck) >= 3


def test_vinival_counts_three_modes_and_steps_for_the_third():
    assert rules.PAPER.counted_modes(DECK) == 1
    assert rules.EN1990.counted_modes(DECK) == 3                # f3 = 9 f1 = 115 Hz > 30 Hz
    _, opts, _ = rules.apply(DECK, "en1990", {})
    setup = modal.modal_setup(DECK, **opts)
    assert (setup.n_modes, setup.counted_modes) == (3, 3)
    assert setup.dt == pytest.approx(1.0 / (modal.STEPS_PER_PERIOD * DECK.frequency(3)), rel=1e-12)
    _, opts, _ = rules.apply(DECK, "en1990", {}, retrofitted=True)
    assert "n_modes" not in opts                               # the retrofit's 4 deck modes


def test_track_limits():
    assert rules.PAPER.limit == constants.LIMIT_BALLASTED == 3.5
    assert rules.Rules.of("paper", track="direct-fastened").limit == 5.0


# ---------------------------------------------------------------- the paper's preset

def test_the_paper_preset_is_the_defaults_bit_for_bit():
    s = FIG7[::5]
    base = dynamics.envelope(DECK, A2, s)
    for r in (None, "paper", rules.PAPER, rules.Rules.of("paper", track="direct-fastened")):
        assert np.array_equal(dynamics.envelope(DECK, A2, s, rules=r), base)
    deck, opts, r = rules.apply(DECK, None, {"n_modes": 2})
    assert deck is DECK and opts == {"n_modes": 2} and r is rules.PAPER
    assert np.array_equal(dynamics.envelope(DECK, A2, s[:2], retrofit=RF, rules="paper"),
                          dynamics.envelope(DECK, A2, s[:2], retrofit=RF))
    assert tuple(rules.PRESETS) == constants.RULES_PRESETS
    assert rules.PAPER == rules.Rules()                        # the record's defaults


# ---------------------------------------------------------------- what a run gets

def test_vinival_hslm_a2_with_the_third_mode_counted():
    # the measurement: 6.431 m/s^2 with f3 counted (6.112 with modes under 30 Hz)
    three = dynamics.envelope(DECK, A2, FIG7, rules=rules.Rules.of("paper", modes="en1990"))
    assert three.max() == pytest.approx(6.431, rel=5e-3)
    assert dynamics.envelope(DECK, A2, FIG7).max() == pytest.approx(6.112, rel=5e-3)
    assert np.array_equal(three, dynamics.envelope(DECK, A2, FIG7, n_modes=3,
                                                   cutoff_frequency=None))


def test_interaction_damping_is_the_decks_damping_plus_dzeta():
    s = FIG7[::7]
    damped = dataclasses.replace(DECK, damping_ratio=0.02 + rules.additional_damping(9.70))
    with_rule = rules.Rules.of("paper", interaction_damping=True)
    assert np.array_equal(dynamics.envelope(DECK, A2, s, rules=with_rule),
                          dynamics.envelope(damped, A2, s))
    assert np.array_equal(dynamics.envelope(DECK, A2, s[:2], retrofit=RF, rules=with_rule),
                          dynamics.envelope(damped, A2, s[:2], retrofit=RF))
    # applied once through the front door of the bare deck to the coupled solver
    assert np.array_equal(dynamics.envelope(DECK, A2, s[:2], retrofit=RF, rules=with_rule),
                          dynamics.envelope(damped, A2, s[:2], retrofit=RF))
    # more damping, lower peaks, everywhere
    assert np.all(dynamics.envelope(damped, A2, s) < dynamics.envelope(DECK, A2, s))


def test_rules_that_count_modes_refuse_a_second_rule_for_the_same_choice():
    with pytest.raises(ValueError, match="cutoff_frequency and rules 'en1990'"):
        dynamics.envelope(DECK, A2, FIG7[:2], rules="en1990", cutoff_frequency=60.0)
    with pytest.raises(ValueError, match="n_modes must be >= the 3 modes"):
        dynamics.envelope(DECK, A2, FIG7[:2], rules="en1990", n_modes=2)


@pytest.mark.parametrize("kwargs, words", [
    ({"modes": "31 Hz"}, "modes must be one of ['30 Hz', 'en1990'] or a number of modes"),
    ({"modes": 0}, "modes must be an integer >= 1"),
    ({"modes": True}, "modes must be one of"),
    ({"interaction_damping": "yes"}, "interaction_damping must be True or False"),
    ({"track": "slab"}, "track must be one of ['ballasted', 'direct-fastened'], got 'slab'"),
    ({"name": ""}, "name must be a non-empty str"),
])
def test_bad_rules_are_refused_by_name(kwargs, words):
    with pytest.raises(ValueError) as exc:
        rules.Rules(**kwargs)
    assert words in str(exc.value)


def test_presets_and_their_changes_by_name():
    with pytest.raises(ValueError, match=r"rules must be one of \['en1990', 'paper'\], got 'eu'"):
        dynamics.envelope(DECK, A2, FIG7[:2], rules="eu")
    with pytest.raises(TypeError, match="unknown rule"):
        rules.Rules.of("paper", speed=3)
    r = rules.Rules.of("en1990", track="direct-fastened", interaction_damping=False)
    assert r.name == "en1990, track direct-fastened, interaction damping off"
    assert rules.Rules.of("en1990", track="ballasted") is rules.EN1990     # nothing changed


def test_unconfirmed_choices_are_named_in_the_description():
    assert "not confirmed" not in rules.PAPER.describe()
    text = rules.EN1990.describe()
    assert "not confirmed in a citable text: modes up to max(30 Hz, 1.5 f1, f3)" in text
    assert "direct-fastened limit 5 m/s^2" in rules.Rules.of("paper",
                                                              track="direct-fastened").describe()


# ---------------------------------------------------------------- displacement beside acceleration

def test_peaks_carry_the_displacement_of_the_passages():
    s = FIG7[::11]
    for kw in ({}, {"rules": "en1990"}, {"retrofit": RF, "temperature": 20.0}):
        p = dynamics.peaks(DECK, A2, s, **kw)
        assert np.array_equal(p.acceleration, dynamics.envelope(DECK, A2, s, **kw))
        one = [dynamics.passage(DECK, A2, v, **kw) for v in s]
        assert np.array_equal(p.displacement, [x.peak_displacement for x in one])
        assert np.array_equal(p.acceleration, [x.peak_acceleration for x in one])
        assert np.all(p.displacement > 0)


def test_sweep_peaks_are_the_front_doors():
    cases = sweep.grid(DECK, [A2], FIG7[::15], retrofits=(None, RF), rules="en1990")
    got = sweep.run_peaks(cases, workers=2, pieces=2)
    assert np.array_equal(got[0].displacement,
                          dynamics.peaks(DECK, A2, FIG7[::15], rules="en1990").displacement)
    assert [g.acceleration.tolist() for g in got] == [a.tolist() for a in sweep.run(cases)]


# ---------------------------------------------------------------- design and catalogue

def test_procedure_takes_its_limit_from_the_rules():
    assert design.Procedure().limit == 3.5
    assert design.Procedure(rules=rules.Rules.of("paper", track="direct-fastened")).limit == 5.0
    assert design.Procedure(rules="en1990", limit=4.0).limit == 4.0
    assert catalogue.Study(line_speed=70.0, rules="en1990").rules is rules.EN1990


def test_damping_requirement_is_the_decks_whole_damping_under_the_rules():
    s = FIG7[18:24]
    z = design.damping_requirement(DECK, A2, s, 3.5, bracket=(0.02, 0.3), rules="en1990")
    deck = dataclasses.replace(DECK, damping_ratio=z)
    peak = dynamics.envelope(deck, A2, s, rules=rules.Rules.of("en1990",
                                                               interaction_damping=False)).max()
    assert peak == pytest.approx(3.5, abs=2e-4)


def test_catalogue_store_names_its_rules(tmp_path):
    grid = catalogue.Grid(spans=(9.7,), frequencies=1, masses=(9754.0,))
    study = catalogue.Study(line_speed=200 / 3.6, speed_step=10.0, screen_only=True,
                            trains=(A2,), rules="en1990")
    ds = catalogue.run(grid, study, store=tmp_path / "c.zarr", workers=1)
    assert ds.attrs["rules"] == "en1990" and ds.attrs["rules_interaction_damping"] is True
    assert ds.attrs["rules_description"] == rules.EN1990.describe()
    assert catalogue.summary(ds).splitlines()[0] == rules.EN1990.describe()
    with pytest.raises(ValueError):                          # another study: not the same store
        catalogue.run(grid, dataclasses.replace(study, rules=rules.PAPER),
                      store=tmp_path / "c.zarr", workers=1)


# ---------------------------------------------------------------- the command line

USER_BRIDGE = """\
# Bridge deck as a simply supported Bernoulli-Euler beam (schema of data/bridges/).
# Source: test deck, 12 m span.
name = "my-bridge"
length = 12.0
mass_per_length = 12000.0
youngs_modulus = 3.5e10
second_moment = 0.25
damping_ratio = 0.02
"""


def test_envelope_names_its_rules_on_screen_and_in_the_csv(capsys, tmp_path):
    bridge, out = tmp_path / "my-bridge.toml", tmp_path / "e.csv"
    bridge.write_text(USER_BRIDGE)
    rc = main(["envelope", "--bridge", str(bridge), "--train", "HSLM-A1", "--speeds",
               "180:300:10", "--rules", "en1990", "--csv", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    deck = beams.load(bridge)
    assert rules.EN1990.describe() in text
    assert "3 modes counted" in text and f"{100 * rules.EN1990.damping(deck):.3f} %" in text
    lines = out.read_text().splitlines()
    assert lines[1] == f"# {rules.EN1990.describe()}"
    rows = list(csv.reader([ln for ln in lines if not ln.startswith("#")]))
    assert rows[0][2:] == ["HSLM-A1 peak acceleration [m/s^2]", "HSLM-A1 peak displacement [m]"]
    data = np.array(rows[1:], float)
    np.testing.assert_allclose(data[:, 0], np.arange(180.0, 301.0, 10.0), atol=1e-6)
    p = dynamics.peaks(deck, trains.hslm_a(1), np.arange(180.0, 301.0, 10.0) / 3.6,
                       rules="en1990")
    np.testing.assert_allclose(data[:, 2], p.acceleration, rtol=1e-12)
    np.testing.assert_allclose(data[:, 3], p.displacement, rtol=1e-12)
    assert "limit 3.5 m/s^2:" in text
    k = int(p.displacement.argmax())
    assert (f"  peak midspan displacement: {1e3 * p.displacement[k]:.3f} mm at "
            f"{180 + 10 * k:.1f} km/h") in text.splitlines()


def test_envelope_limit_follows_the_track_unless_given(capsys):
    args = ["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", "219.6"]
    assert main(args + ["--track", "direct-fastened"]) == 0
    assert "limit 5 m/s^2:" in capsys.readouterr().out
    assert main(args + ["--track", "direct-fastened", "--limit", "4"]) == 0
    out = capsys.readouterr().out
    assert "limit 4 m/s^2 given by --limit (the rules': 5)" in out and "limit 4 m/s^2:" in out


def test_design_record_carries_its_rules(capsys, tmp_path):
    out_toml = tmp_path / "chosen.toml"
    rc = main(["design", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", "218",
               "--temperatures", "20", "--rules", "en1990", "--counted-modes", "30Hz",
               "--out", str(out_toml)])
    text = capsys.readouterr().out
    r = rules.Rules.of("en1990", modes="30 Hz")
    assert r.describe() in text
    record = out_toml.read_text() if rc == 0 else ""
    assert rc == 0 and r.describe() in record
    assert tomllib.loads(record)["name"] == "chosen"


@pytest.mark.parametrize("argv, words", [
    (["--rules", "eurocode"], "argument --rules: invalid choice: 'eurocode' (choose from "
                              "'paper', 'en1990')"),
    (["--track", "slab"], "argument --track: invalid choice: 'slab'"),
    (["--counted-modes", "40Hz"], "expected 30Hz, en1990 or a number of modes >= 1, got '40Hz'"),
    (["--interaction-damping", "yes"], "invalid choice: 'yes' (choose from 'on', 'off')"),
])
@pytest.mark.parametrize("command", ["envelope", "design", "catalogue"])
def test_bad_rules_on_the_command_line_exit_2(capsys, command, argv, words):
    base = {"envelope": ["--bridge", "vinival", "--train", "HSLM-A2"],
            "design": ["--bridge", "vinival", "--train", "HSLM-A2"],
            "catalogue": ["--line-speed", "200", "--out", "x.zarr"]}[command]
    rc = main([command, *base, *argv])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("vedlib: error: ")
    assert words in err[0]


def test_the_catalogues_retrofit_study_runs_under_its_rules():
    """assess applies the study's rules in every step: its design's retrofitted peaks are the
    front door's under the same rules (and not the paper's)."""
    study = catalogue.Study(line_speed=52.0, speed_step=4.0, trains=(A2,), temperatures=(20.0,),
                            rules="en1990", search=design.Search(area_factors=(1.0, 2.0),
                                                                 height_step=0.2))
    r = catalogue.assess(DECK, study, workers=2)
    assert r.status in ("retrofit", "no retrofit")
    bare = dynamics.envelope(DECK, A2, study.speeds, rules="en1990")
    assert r.bare_peak[0] == bare.max()
    if r.status == "retrofit":
        rf = catalogue.design_retrofit(DECK, r.height, r.shear_area)
        peak = dynamics.envelope(DECK, A2, study.speeds, retrofit=rf, temperature=20.0,
                                 rules="en1990").max()
        assert r.retrofit_peak[0, 0] == peak
        assert peak != dynamics.envelope(DECK, A2, study.speeds, retrofit=rf,
                                         temperature=20.0).max()


def test_the_chain_check_follows_the_rules_in_every_step():
    """Under rules.EN1990 every envelope of the chain is the front door's under the same rules
    (the deck's damping raised by Δζ once, the modes the rules count), and the 2-DOF and 1-DOF
    steps see the raised damping; under the paper's rules the chain is as it was."""
    s = FIG7[18:20]
    kelvin = (4.4e6, 1.19)
    paper = design.chain_check(DECK, A2, s, RF, kelvin=kelvin)
    assert paper.rules == "paper"
    assert design.chain_check(DECK, A2, s, RF, kelvin=kelvin, rules="paper").fractional.tolist() \
        == paper.fractional.tolist()
    c = design.chain_check(DECK, A2, s, RF, kelvin=kelvin, rules="en1990")
    assert c.rules == "en1990"
    np.testing.assert_array_equal(c.bare, dynamics.envelope(DECK, A2, s, rules="en1990"))
    np.testing.assert_array_equal(
        c.fractional, dynamics.envelope(DECK, A2, s, retrofit=RF, temperature=20.0,
                                        rules="en1990"))
    np.testing.assert_array_equal(
        c.kelvin, dynamics.envelope(DECK, A2, s, retrofit=RF, temperature=20.0,
                                    rules="en1990", damper_model="kelvin", kelvin=kelvin))
    ruled = rules.EN1990.deck(DECK)
    assert c.two_dof_damping == pytest.approx(
        float(twodof.effective_damping(
            twodof.TwoDof.of(ruled, RF, kelvin).resonance("amplification").value)), rel=1e-12)
    assert c.two_dof_damping > paper.two_dof_damping      # the deck's Δζ is in it
    modes_only = rules.Rules.of("en1990", interaction_damping=False)
    np.testing.assert_array_equal(
        c.one_dof, dynamics.envelope(dataclasses.replace(ruled, damping_ratio=c.effective_damping),
                                     A2, s, rules=modes_only))
    assert c.coupled_damping > paper.coupled_damping




def test_a_design_report_names_rules_other_than_the_papers():
    """`Design.report` opens with the rules' description under rules other than the paper's
    (not under the paper's, whose report is as it was; not with ``rules=False``)."""
    for r in (rules.PAPER, rules.EN1990):
        d = design.Design(None, None, None, temperatures=(20.0,), limit=3.5, rules=r)
        lines = d.report().splitlines()
        assert (lines[0] == rules.EN1990.describe()) == (r is rules.EN1990)
        assert d.report(rules=False).splitlines() == (lines[1:] if r is rules.EN1990 else lines)
        assert lines[-1] == "no candidate met the limit"
