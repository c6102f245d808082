"""The command line (`vedlib.cli`): output format, values equal to the library's, files, errors."""
import csv
import subprocess
import sys
import tomllib

import numpy as np
import pytest

from vedlib import beams, design, dynamics, retrofit, sections, trains, twodof
from vedlib.cli import main

from cli_helpers import error as _error, table as _table

SPEEDS = "200:230:3.6"                       # 9 speeds [km/h]
SPEEDS_KMH = 200 + 3.6 * np.arange(9)

USER_BRIDGE = """\
# Bridge deck as a simply supported Bernoulli-Euler beam (schema of data/bridges/).
# Source: test deck, 12 m span.
name = "test-deck"
length = 12.0
mass_per_length = 12000.0
youngs_modulus = 3.5e10
second_moment = 0.25
damping_ratio = 0.02
"""

USER_TRAIN = """\
# train: TEST-4
# n_axles: 4
# source: a test train of two bogies
axle_position_m,axle_load_N
0.0,150000
2.5,150000
18.0,150000
20.5,150000
"""

RETROFIT_OFF_SPAN = """\
# Retrofit with its damper beyond the span (schema of data/retrofits/).
name = "off-span"
material = "tsai-lee"
[auxiliary_beam]
section_family = "aashto_pci"
height = 1.07
length = 9.70
[[dampers]]
position = 12.0
shear_area = 0.12
thickness = 0.0118
"""


@pytest.fixture
def user_files(tmp_path):
    bridge = tmp_path / "deck.toml"
    bridge.write_text(USER_BRIDGE)
    train = tmp_path / "train.csv"
    train.write_text(USER_TRAIN)
    return bridge, train


# ---------------------------------------------------------------- envelope

def test_envelope_table_format_and_values(capsys):
    rc = main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--train", "ICE2",
               "--speeds", SPEEDS])
    out = capsys.readouterr().out
    assert rc == 0
    lines = out.splitlines()
    header = next(line for line in lines if line.lstrip().startswith("speed"))
    assert "[km/h]" in header and "HSLM-A2" in header and "ICE2" in header
    assert "[m/s^2]" in out
    tab = _table(out)
    assert tab.shape == (9, 3)                               # one row per speed, speed + 2 trains
    np.testing.assert_allclose(tab[:, 0], SPEEDS_KMH, atol=0.05)
    deck = beams.load("vinival")
    for col, name in ((1, "HSLM-A2"), (2, "ICE2")):
        env = dynamics.envelope(deck, trains.load(name), SPEEDS_KMH / 3.6)
        np.testing.assert_allclose(tab[:, col], env, atol=5e-5)
        i = int(np.argmax(env))
        maxline = next(line for line in lines if line.startswith(f"max {name}:"))
        assert f"{env.max():.4f} m/s^2" in maxline
        assert f"at {SPEEDS_KMH[i]:.1f} km/h" in maxline


def test_envelope_csv_and_png(capsys, tmp_path):
    csv_path, png_path = tmp_path / "env.csv", tmp_path / "env.png"
    rc = main(["envelope", "--bridge", "vinival", "--train", "HSLM-A4", "--speeds", SPEEDS,
               "--csv", str(csv_path), "--plot", str(png_path)])
    capsys.readouterr()
    assert rc == 0
    with open(csv_path, newline="") as fh:
        lines = fh.read().splitlines()
    head = [ln for ln in lines if ln.startswith("#")]         # bridge, rules, what they give
    assert lines[:len(head)] == head and "rules paper" in head[1]
    rows = list(csv.reader(lines[len(head):]))
    assert rows[0][0] == "speed [km/h]" and rows[0][1] == "speed [m/s]"
    assert "[m/s^2]" in rows[0][2] and "HSLM-A4" in rows[0][2]
    assert rows[0][3] == "HSLM-A4 peak displacement [m]"
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (9, 4)
    np.testing.assert_allclose(data[:, 1], data[:, 0] / 3.6, rtol=1e-6)
    env = dynamics.envelope(beams.load("vinival"), trains.hslm_a(4), SPEEDS_KMH / 3.6)
    np.testing.assert_allclose(data[:, 2], env, rtol=1e-12)
    assert png_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_envelope_user_bridge_and_train(capsys, user_files):
    bridge, train = user_files
    rc = main(["envelope", "--bridge", str(bridge), "--train", str(train), "--speeds", "150,250",
               "--modes", "2"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "test-deck" in out and "TEST-4" in out
    tab = _table(out)
    env = dynamics.envelope(beams.load(bridge), trains.load(train), np.array([150, 250]) / 3.6,
                            n_modes=2)
    assert tab.shape == (2, 2)
    np.testing.assert_allclose(tab[:, 1], env, atol=5e-5)


def test_envelope_retrofit_temperatures(capsys):
    argv = ["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", "214.4,218",
            "--retrofit", "vinival-h107"]
    rc = main(argv + ["--temperatures", "0,40"])
    out = capsys.readouterr().out
    assert rc == 0
    # the repeated form is an alias of the list: same table
    assert main(argv + ["--temperature", "0", "--temperature", "40"]) == 0
    assert capsys.readouterr().out == out
    assert "T=0C" in out and "T=40C" in out
    tab = _table(out)
    assert tab.shape == (2, 3)
    deck, rf = beams.load("vinival"), retrofit.load("vinival-h107")
    for col, T in ((1, 0.0), (2, 40.0)):
        env = dynamics.envelope(deck, trains.hslm_a(2), np.array([214.4, 218.0]) / 3.6,
                                retrofit=rf, temperature=T)
        np.testing.assert_allclose(tab[:, col], env, atol=5e-5)


def test_envelope_progress_and_workers_same_table(capsys):
    args = ["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--train", "ICE2",
            "--speeds", SPEEDS, "--modes", "2"]
    assert main(args) == 0
    plain = capsys.readouterr()
    assert main(args + ["--workers", "1", "--progress"]) == 0
    bar = capsys.readouterr()
    assert bar.out == plain.out and plain.err == ""
    assert bar.err.rstrip().endswith("s") and "] 2/2 " in bar.err.split("\r")[-1]
    env = dynamics.envelope(beams.load("vinival"), trains.load("ICE2"), SPEEDS_KMH / 3.6, n_modes=2)
    np.testing.assert_allclose(_table(plain.out)[:, 2], env, atol=5e-5)


def _exceeded_runs(speeds_kmh, env, limit):
    """The speeds [km/h] above ``limit`` as the report writes them: runs of consecutive speeds."""
    runs, run = [], []
    for v, a in zip(speeds_kmh, env):
        if a > limit:
            run.append(v)
        elif run:
            runs.append(run)
            run = []
    if run:
        runs.append(run)
    return ", ".join(f"{r[0]:.1f} km/h" if len(r) == 1 else f"{r[0]:.1f}-{r[-1]:.1f} km/h"
                     for r in runs)


def test_envelope_limit_report(capsys):
    env = dynamics.envelope(beams.load("vinival"), trains.hslm_a(2), SPEEDS_KMH / 3.6)
    limit = float(np.round(np.median(env), 1))           # some speeds above, some below
    assert 0 < np.sum(env > limit) < env.size
    rc = main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--train", "ICE2",
               "--speeds", SPEEDS, "--limit", str(limit)])
    out = capsys.readouterr().out
    assert rc == 0                                       # a report, not a failure
    lines = out.splitlines()
    head = lines.index(f"limit {limit:g} m/s^2:")
    a2 = next(ln for ln in lines[head:] if ln.strip().startswith("HSLM-A2:"))
    assert f"EXCEEDED at {_exceeded_runs(SPEEDS_KMH, env, limit)} " in a2
    over = (env.max() - limit) / limit
    assert (f"({int(np.sum(env > limit))} of {env.size} speeds, max {env.max():.4f} m/s^2 "
            f"on the grid's speeds, {over:.1%} over the limit)") in a2
    ice2 = dynamics.envelope(beams.load("vinival"), trains.load("ICE2"), SPEEDS_KMH / 3.6)
    assert ice2.max() < limit
    under = (limit - ice2.max()) / limit
    assert (f"  ICE2: within the limit at every speed of the grid (max {ice2.max():.4f} m/s^2 "
            f"on the grid's speeds, {under:.1%} under the limit)") in lines


def test_envelope_default_limit_is_ballasted_track(capsys):
    assert main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", "300"]) == 0
    assert "limit 3.5 m/s^2:" in capsys.readouterr().out.splitlines()
    assert main(["envelope", "--help"]) == 0
    assert "EN 1990" in capsys.readouterr().out


@pytest.mark.parametrize("speeds, note", [
    ("200:210:5", "(at the end of the range: widen --speeds)"),      # rising to the 220 km/h peak
    ("225:240:5", "(at the start of the range: widen --speeds)"),    # falling after it
    ("200:240:5", None),                                             # the peak inside
])
def test_envelope_maximum_at_an_end_of_the_range(capsys, speeds, note):
    v = np.arange(float(speeds.split(":")[0]), float(speeds.split(":")[1]) + 1e-9, 5.0)
    env = dynamics.envelope(beams.load("vinival"), trains.hslm_a(2), v / 3.6)
    i = int(np.argmax(env))
    assert (note is None) == (0 < i < v.size - 1)        # the premise of each case
    assert main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", speeds]) == 0
    maxline = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("max "))
    assert maxline.startswith(f"max HSLM-A2: {env[i]:.4f} m/s^2 at {v[i]:.1f} km/h")
    if note is None:
        assert "widen" not in maxline
    else:
        assert maxline.endswith(note)


def test_envelope_plot_draws_limit_points_and_zero(capsys, tmp_path, monkeypatch):
    import matplotlib.figure
    figures = []
    save = matplotlib.figure.Figure.savefig
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig",
                        lambda self, *a, **k: (figures.append(self), save(self, *a, **k))[1])
    png = tmp_path / "env.png"
    rc = main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", SPEEDS,
               "--limit", "4.5", "--plot", str(png)])
    capsys.readouterr()
    assert rc == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (ax,) = figures[0].axes
    assert ax.get_ylim()[0] == 0.0
    curve, limit_line = ax.get_lines()
    np.testing.assert_allclose(curve.get_xdata(), SPEEDS_KMH)
    assert curve.get_marker() not in (None, "None", "", " ")          # the computed points
    np.testing.assert_array_equal(limit_line.get_ydata(), [4.5, 4.5])
    assert "limit 4.5" in limit_line.get_label()
    env = dynamics.envelope(beams.load("vinival"), trains.hslm_a(2), SPEEDS_KMH / 3.6)
    assert ax.get_ylim()[1] >= max(4.5, env.max())


def test_envelope_bad_workers(capsys):
    line = _error(capsys, ["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--workers", "0"])
    assert "--workers" in line and "0" in line


# ---------------------------------------------------------------- twodof

def test_twodof_resonance_and_table(capsys, tmp_path):
    csv_path = tmp_path / "twodof.csv"
    rc = main(["twodof", "--phi", "1.2", "--mu", "0.3", "--zeta-D", "0.08", "--eta", "1.19",
               "--omega", "0.8:1.2:5", "--csv", str(csv_path)])
    out = capsys.readouterr().out
    assert rc == 0
    acc = twodof.resonance(1.2, 0.3, 0.08, eta=1.19)
    amp = twodof.resonance(1.2, 0.3, 0.08, eta=1.19, quantity="amplification")
    assert f"Omega_R = {acc.Omega:.6f} [-], peak a_B = {acc.value:.6f}" in out
    assert f"peak A_B = {amp.value:.6f}" in out
    assert f"zeta_1-DOF (Eq. 23) = {float(twodof.effective_damping(amp.value)):.6f}" in out
    header = next(line for line in out.splitlines() if line.lstrip().startswith("Omega [-]"))
    assert "a_B [-]" in header and "A_B [-]" in header
    tab = _table(out)
    assert tab.shape == (5, 3)
    Om = np.linspace(0.8, 1.2, 5)
    np.testing.assert_allclose(tab[:, 1], twodof.acceleration(Om, 1.2, 0.3, 0.08, eta=1.19),
                               atol=5e-7)
    with open(csv_path, newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["Omega [-]", "a_B [-]", "A_B [-]"]
    data = np.array(rows[1:], dtype=float)
    np.testing.assert_allclose(data[:, 2], twodof.amplification(Om, 1.2, 0.3, 0.08, eta=1.19),
                               rtol=1e-12)


def test_twodof_optimum(capsys):
    rc = main(["twodof", "--phi", "1.2", "--mu", "0.3", "--eta", "1.19", "--optimum"])
    out = capsys.readouterr().out
    assert rc == 0
    z, res = twodof.optimum_zeta_D(1.2, 0.3, 1.19)
    assert f"optimum zeta_D = {z:.6f}" in out
    assert f"peak a_B = {res.value:.6f}" in out


def test_twodof_optimum_at_the_bound_of_its_search(capsys):
    z, _ = twodof.optimum_zeta_D(1.0, 0.3, 1.19, bounds=(0.0, 1.0))
    assert z == pytest.approx(1.0, abs=1e-6)            # the plateau of phi = 1 ends on the bound
    assert main(["twodof", "--phi", "1", "--mu", "0.3", "--eta", "1.19", "--optimum"]) == 0
    note = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("note:")]
    assert len(note) == 1
    assert "upper bound of its search, zeta_D = 1" in note[0] and "phi = 1" in note[0]
    assert main(["twodof", "--phi", "1.2", "--mu", "0.3", "--eta", "1.19", "--optimum"]) == 0
    assert "note:" not in capsys.readouterr().out       # an inner optimum: no note


def test_twodof_needs_zeta_D_or_optimum(capsys):
    line = _error(capsys, ["twodof", "--phi", "1.2", "--mu", "0.3", "--eta", "1.19"])
    assert "--zeta-D" in line


# ---------------------------------------------------------------- design

DESIGN = ["design", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", "214.4:218:3.6",
          "--temperatures", "0,20"]


def _library_design(limit=3.5):
    deck, base = beams.load("vinival"), retrofit.load("vinival-h107")
    return design.dimension(deck, [trains.hslm_a(2)], np.array([214.4, 218.0]) / 3.6,
                            sections.load("aashto_pci"), base, temperatures=(0.0, 20.0), limit=limit)


def test_design_table_out_and_envelope_reproduce_the_worst_peak(capsys, tmp_path):
    out_toml = tmp_path / "chosen.toml"
    rc = main(DESIGN + ["--out", str(out_toml)])
    out = capsys.readouterr().out
    d = _library_design()
    assert d.retrofit is not None and rc == 0
    lines = out.splitlines()
    assert "limit 3.5 m/s^2" in out and "temperatures 0, 20 degC" in out
    # the iteration table: one column per temperature, labelled with it
    header = next(i for i, ln in enumerate(lines) if ln.lstrip().startswith("h [m]"))
    assert lines[header].split()[4:6] == ["T=0C", "T=20C"]
    rows = [ln.split() for ln in lines[header + 1:header + 1 + len(d.iterations)]]
    for row, it in zip(rows, d.iterations):
        assert row == [f"{it.height:.3f}", f"{it.shear_area:.4f}", *(f"{p:.4f}" for p in it.peaks),
                       "yes" if it.accepted else "no"]
    assert f"chosen: h = {d.height:.3f} m, S = {d.shear_area:.4f} m^2" in out
    assert d.report(rules=False) in out         # one report: the library's, printed as it is
    # the record: schema of data/retrofits/, the chosen retrofit field for field
    raw = tomllib.loads(out_toml.read_text())
    assert raw["name"] == "chosen" and raw["material"] == "tsai-lee"
    assert raw["auxiliary_beam"] == {"section_family": "aashto_pci", "height": d.height,
                                     "length": 9.70}
    assert raw["dampers"] == [{"position": x.position, "shear_area": x.shear_area,
                               "thickness": x.thickness} for x in d.retrofit.dampers]
    assert out_toml.read_text().startswith("# ")           # opens with its schema and source
    rf = retrofit.load(out_toml)
    assert rf.auxiliary_beam.flexural_rigidity == d.retrofit.auxiliary_beam.flexural_rigidity
    assert rf.dampers == d.retrofit.dampers
    # envelope --retrofit of that file gives the table's worst peaks again
    assert main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds",
                 "214.4:218:3.6", "--retrofit", str(out_toml), "--temperatures", "0,20"]) == 0
    env_out = capsys.readouterr().out
    for T, worst in zip((0, 20), d.iterations[-1].peaks):
        maxline = next(ln for ln in env_out.splitlines() if ln.startswith(f"max HSLM-A2 T={T}C:"))
        assert f": {worst:.4f} m/s^2" in maxline


def test_design_no_candidate_writes_nothing(capsys, tmp_path):
    out_toml = tmp_path / "none.toml"
    rc = main(DESIGN + ["--limit", "0.5", "--out", str(out_toml)])
    out = capsys.readouterr().out
    assert _library_design(limit=0.5).retrofit is None
    assert rc == 1
    assert "no candidate met the limit" in out and "not written" in out
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("target, words", [
    ("missing/chosen.toml", "does not exist"),
    ("chosen.txt", "must name a .toml file"),
    ("folder.toml", "must name a file, got the folder"),
])
def test_design_bad_out_path(capsys, tmp_path, target, words):
    (tmp_path / "folder.toml").mkdir()
    before = sorted(tmp_path.rglob("*"))
    line = _error(capsys, DESIGN + ["--out", str(tmp_path / target)])
    assert "--out" in line and words in line and target in line
    assert sorted(tmp_path.rglob("*")) == before                    # nothing written


def test_design_damper_off_user_deck(capsys, tmp_path):
    short = tmp_path / "short.toml"
    short.write_text(USER_BRIDGE.replace("length = 12.0", "length = 4.0"))
    line = _error(capsys, ["design", "--bridge", str(short), "--train", "HSLM-A2",
                           "--speeds", "200", "--temperatures", "20"])
    assert "vinival-h107" in line and "inside the deck's span" in line and "4.85" in line


# ---------------------------------------------------------------- trains

def test_trains_lists_available_and_missing(capsys):
    rc = main(["trains"])
    out = capsys.readouterr().out
    assert rc == 0
    lines = out.splitlines()
    assert "axles" in lines[0] and "length [m]" in lines[0] and "source" in lines[0]
    names = [f"HSLM-A{k}" for k in range(1, 11)] + ["ICE2", "TALGO AV"]
    for name in names:
        t = trains.load(name)
        line = next(line for line in lines if line.startswith(name + " "))
        assert f"{t.n_axles:6d}{t.length:12.2f}" in line
    for name, reason in trains.MISSING.items():
        assert any(line.startswith(name) and reason in line for line in lines), name


# ---------------------------------------------------------------- errors

def test_error_unknown_train(capsys):
    line = _error(capsys, ["envelope", "--bridge", "vinival", "--train", "HSLM-A11",
                           "--speeds", SPEEDS])
    assert "HSLM-A11" in line and "expected one of" in line


def test_error_missing_field_in_bridge(capsys, tmp_path):
    bad = tmp_path / "nomass.toml"
    bad.write_text(USER_BRIDGE.replace("mass_per_length = 12000.0\n", ""))
    line = _error(capsys, ["envelope", "--bridge", str(bad), "--train", "HSLM-A2",
                           "--speeds", SPEEDS])
    assert str(bad) in line and "missing field 'mass_per_length'" in line


def test_error_negative_length(capsys, tmp_path):
    bad = tmp_path / "neg.toml"
    bad.write_text(USER_BRIDGE.replace("length = 12.0", "length = -12.0"))
    line = _error(capsys, ["envelope", "--bridge", str(bad), "--train", "HSLM-A2",
                           "--speeds", SPEEDS])
    assert str(bad) in line and "length must be > 0" in line and "-12.0" in line


def test_error_damper_off_span(capsys, tmp_path):
    bad = tmp_path / "off.toml"
    bad.write_text(RETROFIT_OFF_SPAN)
    line = _error(capsys, ["envelope", "--bridge", "vinival", "--train", "HSLM-A2",
                           "--speeds", "200", "--retrofit", str(bad)])
    assert str(bad) in line and "dampers[0].position" in line and "12.0" in line


def test_error_bad_train_file(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text(USER_TRAIN.replace("2.5,150000", "2.5,-150000"))
    line = _error(capsys, ["envelope", "--bridge", "vinival", "--train", str(bad),
                           "--speeds", SPEEDS])
    assert str(bad) in line


@pytest.mark.parametrize("speeds, words", [
    ("200:230", "START:STOP:STEP"),
    ("-3:4:1", "START must be > 0"),
    ("200:230:0", "STEP must be > 0"),
    ("230:200:3.6", "STOP must be >= START"),
    ("200:abc:3.6", "expected a number"),
    ("200,-5", "> 0"),
])
def test_error_bad_speeds(capsys, speeds, words):
    line = _error(capsys, ["envelope", "--bridge", "vinival", "--train", "HSLM-A2",
                           "--speeds", speeds])
    assert "--speeds" in line and words in line


@pytest.mark.parametrize("option", ["--temperatures", "--temperature"])
def test_error_temperature_without_retrofit(capsys, option):
    line = _error(capsys, ["envelope", "--bridge", "vinival", "--train", "HSLM-A2",
                           "--speeds", "200", option, "20"])
    assert "--retrofit" in line


@pytest.mark.parametrize("argv, words", [
    (["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--retrofit", "vinival-h107",
      "--temperatures", "0,x"], "--temperatures: expected a number, got 'x'"),
    (["design", "--bridge", "vinival", "--train", "HSLM-A2", "--temperatures", ","],
     "--temperatures must be a comma list"),
    (["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--limit", "0"],
     "--limit must be > 0 [m/s^2], got 0.0"),
    (["design", "--bridge", "vinival", "--train", "HSLM-A2", "--limit", "-3.5"],
     "--limit must be > 0 [m/s^2], got -3.5"),
    (["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--plot", "/no/such/dir/e.png"],
     "--plot: the folder '/no/such/dir'"),
])
def test_error_temperatures_and_limit(capsys, argv, words):
    assert words in _error(capsys, argv)


@pytest.mark.parametrize("argv, words", [
    ([], "COMMAND"),
    (["bogus"], "invalid choice"),
    (["envelope", "--bridge", "vinival"], "--train"),
    (["twodof", "--phi", "x", "--mu", "0.3", "--eta", "1", "--zeta-D", "0.1"], "--phi"),
    (["twodof", "--phi", "-1", "--mu", "0.3", "--eta", "1", "--zeta-D", "0.1"], "phi must be > 0"),
    (["twodof", "--phi", "1", "--mu", "0.3", "--eta", "1", "--zeta-D", "0.1",
      "--omega", "1:0.5:3"], "--omega"),
])
def test_error_usage(capsys, argv, words):
    assert words in _error(capsys, argv)


def test_help_exit_zero(capsys):
    for cmd in ("envelope", "twodof", "design", "trains"):
        assert main([cmd, "--help"]) == 0
        out = capsys.readouterr().out
        assert out.startswith(f"usage: vedlib {cmd}")
    assert "[km/h]" in (main(["envelope", "--help"]), capsys.readouterr().out)[1]


HEAVY = ("numpy", "scipy", "numba", "matplotlib")


@pytest.mark.parametrize("argv", [["--help"], ["envelope", "--help"], ["--version"]])
def test_help_imports_no_heavy_module(argv):
    """`vedlib --help` is quick because it imports neither numpy nor scipy, numba, matplotlib."""
    code = ("import sys\nfrom vedlib.cli import main\nrc = main(%r)\n"
            "print(sorted(m for m in %r if m in sys.modules))" % (argv, HEAVY))
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip().splitlines()[-1] == "[]"


def test_python_m_vedlib_help():
    res = subprocess.run([sys.executable, "-m", "vedlib", "--help"], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    for cmd in ("envelope", "twodof", "design", "trains"):
        assert cmd in res.stdout


def test_help_of_modes_quotes_the_library_defaults(capsys):
    """--modes: the modes under the cut-off for the bare deck, N_DECK_MODES + N_AUX_MODES with a
    retrofit; the numbers are the library's, from vedlib.constants (no numpy, no numba)."""
    import subprocess
    import sys
    from vedlib import constants, coupled, design, modal, paper
    from vedlib.cli.parsing import DEFAULT_SPEEDS, LIMIT_BALLASTED, parse_speeds
    assert (coupled.N_DECK_MODES, coupled.N_AUX_MODES) == (constants.N_DECK_MODES,
                                                            constants.N_AUX_MODES)
    assert modal.CUTOFF_FREQUENCY == constants.CUTOFF_FREQUENCY
    assert LIMIT_BALLASTED == design.LIMIT_BALLASTED == constants.LIMIT_BALLASTED
    assert DEFAULT_SPEEDS == "144:306:3.6"
    # the same 46 speeds (the command line builds its grid its own way: equal to 1e-12)
    np.testing.assert_allclose(parse_speeds(DEFAULT_SPEEDS), paper.SPEEDS_KMH, rtol=1e-12)
    code = ("import sys, vedlib.constants, vedlib.cli.parsing; "
            "print(sorted(m for m in ('numpy', 'numba', 'scipy') if m in sys.modules))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.stdout.strip() == "[]", r.stdout + r.stderr
    main(["envelope", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert (f"the modes under {modal.CUTOFF_FREQUENCY:g} Hz for the bare deck; "
            f"{coupled.N_DECK_MODES} with --retrofit, beside {coupled.N_AUX_MODES} modes of the "
            f"auxiliary beam") in text
    main(["design", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert (f"beside {coupled.N_AUX_MODES} modes of the auxiliary beam (default: "
            f"{coupled.N_DECK_MODES}, as in the paper)") in text


def test_python_m_vedlib_cli_help():
    res = subprocess.run([sys.executable, "-m", "vedlib.cli", "--help"], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("usage: vedlib")


def test_the_retrofit_record_is_written_and_read_by_one_module(tmp_path):
    """`retrofit.record` writes the schema `retrofit.from_dict` reads (its `SCHEMA` in the file's
    comments), the written file loads as the same retrofit, and a retrofit without a section
    family height cannot be written as one."""
    import dataclasses
    deck = beams.load("vinival")
    rf = design.candidate(deck, sections.load("aashto_pci"), retrofit.load("vinival-h107"), 1.15,
                          0.1)
    text = retrofit.record(rf, deck, name="x", material="tsai-lee", section_family="aashto_pci",
                           notes="a test")
    assert all(f"# {ln}" in text for ln in retrofit.SCHEMA.splitlines()[1:])
    path = tmp_path / "x.toml"
    path.write_text(text)
    back = retrofit.load(path)
    assert back.dampers == rf.dampers and back.section_height == 1.15 and back.notes == "a test"
    assert back.auxiliary_beam.flexural_rigidity == rf.auxiliary_beam.flexural_rigidity
    with pytest.raises(RuntimeError, match="does not read back"):
        retrofit.record(rf, deck, name="x", material="tsai-lee", section_family="fdot_fib")
    with pytest.raises(ValueError, match="retrofit must have a section_height"):
        retrofit.record(dataclasses.replace(rf, section_height=None), deck, name="x",
                        material="tsai-lee", section_family="aashto_pci")
