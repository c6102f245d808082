"""The command line of the signature: ``vedlib signature`` and ``vedlib envelope --method``,
their values equal to `vedlib.signature`'s, their files and errors."""
import csv
import subprocess
import sys

import numpy as np
import pytest

from vedlib import beams, rules, signature, trains
from vedlib.cli import main

from cli_helpers import error as _error, table as _table

SPEEDS = "200:230:3.6"                       # 9 speeds [km/h]
SPEEDS_KMH = 200 + 3.6 * np.arange(9)


@pytest.mark.parametrize("method", ["der", "lir"])
def test_envelope_method_gives_the_estimate_in_the_same_table_and_csv(capsys, tmp_path, method):
    path = tmp_path / "e.csv"
    rc = main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--train", "ICE2",
               "--speeds", SPEEDS, "--method", method, "--csv", str(path)])
    out = capsys.readouterr().out
    assert rc == 0
    deck = beams.load("vinival")
    want = [signature.estimate(deck, trains.load(n), SPEEDS_KMH / 3.6, method=method)
            for n in ("HSLM-A2", "ICE2")]
    table = _table(out)
    np.testing.assert_allclose(table[:, 0], SPEEDS_KMH)
    np.testing.assert_allclose(table[:, 1:], np.column_stack([w.acceleration for w in want]),
                               atol=5e-5)
    assert f"method: {method.upper()} estimate of mode 1" in out
    lines = path.read_text().splitlines()
    head = [ln for ln in lines if ln.startswith("#")]
    assert any(f"method: {method.upper()} estimate" in ln for ln in head)
    rows = list(csv.reader(lines[len(head):]))
    assert rows[0][2] == "HSLM-A2 peak acceleration [m/s^2]"
    assert rows[0][5] == "ICE2 peak displacement [m]"
    data = np.array(rows[1:], dtype=float)
    np.testing.assert_allclose(data[:, 2], want[0].acceleration, rtol=1e-12)
    np.testing.assert_allclose(data[:, 5], want[1].displacement, rtol=1e-12)


def test_envelope_method_under_the_en1990_rules_counts_their_damping(capsys):
    main(["envelope", "--bridge", "vinival", "--train", "HSLM-A2", "--speeds", SPEEDS,
          "--method", "lir", "--rules", "en1990"])
    out = capsys.readouterr().out
    deck = rules.EN1990.deck(beams.load("vinival"))
    want = signature.estimate(deck, trains.hslm_a(2), SPEEDS_KMH / 3.6, method="lir")
    np.testing.assert_allclose(_table(out)[:, 1], want.acceleration, atol=5e-5)
    plain = signature.estimate(beams.load("vinival"), trains.hslm_a(2), SPEEDS_KMH / 3.6,
                               method="lir")
    assert want.acceleration.max() < plain.acceleration.max()


@pytest.mark.parametrize("extra, option", [
    (["--retrofit", "vinival-h107"], "--retrofit"),
    (["--modes", "2"], "--modes"),
    (["--counted-modes", "en1990"], "--counted-modes"),
])
def test_envelope_method_refuses_what_applies_to_the_integration_only(capsys, extra, option):
    line = _error(capsys, ["envelope", "--bridge", "vinival", "--train", "HSLM-A2",
                           "--method", "der"] + extra)
    assert f"{option} applies to --method integration only" in line


def test_signature_lists_the_peaks_and_writes_the_curve(capsys, tmp_path):
    path, png = tmp_path / "g.csv", tmp_path / "g.png"
    rc = main(["signature", "--train", "HSLM-A2", "--train", "TALGO AV", "--csv", str(path),
               "--plot", str(png)])
    out = capsys.readouterr().out
    assert rc == 0
    assert "undamped" in out and "caldintav" in out
    lam = 3 + 0.01 * np.arange(3201)
    g = signature.signature(trains.hslm_a(2), lam)
    first = out.splitlines()[1]
    assert first == (f"HSLM-A2: max {g.max() / 1e3:.1f} kN at lambda = "
                     f"{lam[np.argmax(g)]:.3f} m; largest peaks:")
    peaks = [float(ln.split()[2]) for ln in out.splitlines()[2:7]]
    assert peaks[0] == pytest.approx(lam[np.argmax(g)])
    assert any(abs(x - 19.0) < 0.1 for x in peaks)            # D = 19 m of HSLM-A2
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# vedlib signature:")
    rows = list(csv.reader(lines[1:]))
    assert rows[0] == ["wavelength [m]", "HSLM-A2 G [N]", "TALGO AV G [N]"]
    data = np.array(rows[1:], dtype=float)
    np.testing.assert_allclose(data[:, 0], lam, rtol=1e-12)
    np.testing.assert_allclose(data[:, 1], g, rtol=1e-12)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_signature_damped_form(capsys):
    main(["signature", "--train", "HSLM-A4", "--zeta", "0.02", "--method", "lir",
          "--wavelengths", "10,21,30"])
    out = capsys.readouterr().out
    g = signature.signature(trains.hslm_a(4), [10.0, 21.0, 30.0], 0.02, method="lir")
    assert "damped (LIR's form), zeta = 0.02" in out
    assert f"max {g.max() / 1e3:.1f} kN at lambda = 21.000 m" in out


@pytest.mark.parametrize("argv, words", [
    (["--zeta", "1.5"], "--zeta must be in [0, 1), got 1.5"),
    (["--zeta", "x"], "--zeta: expected a number, got 'x'"),
    (["--wavelengths", "0:3:1"], "--wavelengths: START must be > 0 [m], got 0.0"),
    (["--wavelengths", "5,-1"], "every wavelength must be > 0 [m], got -1.0"),
    (["--method", "fft"], "invalid choice: 'fft'"),
])
def test_signature_errors(capsys, argv, words):
    assert words in _error(capsys, ["signature", "--train", "HSLM-A1"] + argv)


def test_signature_unknown_train(capsys):
    assert "NOPE" in _error(capsys, ["signature", "--train", "NOPE"])


def test_signature_help_imports_no_heavy_module():
    code = ("import sys\nfrom vedlib.cli import main\nrc = main(['signature', '--help'])\n"
            "print(sorted(m for m in ('numpy', 'numba', 'scipy') if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip().splitlines()[-1] == "[]"


def test_catalogue_screen_clears_decks_and_says_so(capsys, tmp_path):
    from vedlib import catalogue
    out = tmp_path / "c.zarr"
    rc = main(["catalogue", "--spans", "20:24:2", "--frequencies", "2", "--masses", "16000",
               "--line-speed", "250", "--out", str(out), "--screen", "lir", "--screen-only"])
    text = capsys.readouterr().out
    assert rc == 0
    assert "screen: LIR estimates x 1.4 (data/catalogue/screen.toml)" in text
    ds = catalogue.open(out)
    cleared = np.char.startswith(ds["reason"].values.astype(str), "cleared by the LIR screen")
    assert ds.attrs["screen"] == "lir" and cleared.sum() >= 1
    assert f"cleared by the LIR screen, margin 1.4: {cleared.sum()}" in text


@pytest.mark.parametrize("argv, words", [
    (["--screen-margin", "1.3"], "--screen-margin needs --screen"),
    (["--screen", "lir", "--screen-margin", "0.5"], "--screen-margin must be >= 1, got 0.5"),
    (["--screen", "lir", "--rules", "en1990"], "--screen is fitted under the paper's rules only"),
])
def test_catalogue_screen_errors(capsys, tmp_path, argv, words):
    line = _error(capsys, ["catalogue", "--spans", "20", "--line-speed", "250", "--out",
                           str(tmp_path / "c.zarr")] + argv)
    assert words in line
