"""``vedlib catalogue``: a tiny screening run, resume, bad input, and a quick --help."""
import subprocess
import sys

import pytest

from vedlib.cli import main

pytest.importorskip("xarray")
pytest.importorskip("zarr")

TINY = ["catalogue", "--spans", "12", "--frequencies", "2", "--masses", "9754",
        "--line-speed", "250", "--speed-step", "10.8", "--screen-only"]


def test_catalogue_help_imports_no_heavy_module():
    code = ("import sys; from vedlib.cli import main; main(['catalogue', '--help']); "
            "print(sorted(m for m in ('numpy', 'scipy', 'numba', 'matplotlib', 'xarray', 'zarr', "
            "'distributed') if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip().splitlines()[-1] == "[]"
    assert "--line-speed" in res.stdout and "Fig. 6.10" in res.stdout


def test_tiny_screening_and_resume(tmp_path, capsys):
    out = tmp_path / "c.zarr"
    assert main(TINY + ["--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "catalogue of 2 decks" in text and "2 decks: 2 computed" in text and out.is_dir()
    from vedlib import catalogue
    ds = catalogue.open(out)
    assert ds.sizes == {"deck": 2, "train": 12, "temperature": 3, "speed": ds.sizes["speed"]}
    assert ds["speed"].values[-1] * 3.6 <= 1.2 * 250 + 1e-9
    assert main(TINY + ["--out", str(out)]) == 0               # resumed: nothing left to do
    assert catalogue.open(out)["bare_peak"].equals(ds["bare_peak"])


@pytest.mark.parametrize("change, message", [
    (["--line-speed", "0"], "--line-speed must be > 0 [km/h], got 0.0"),
    (["--spans", "3:5:1"], "spans must be within the spans of EN 1991-2 Fig. 6.10"),
    (["--masses", "9.7"], "mass_per_length must be within"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "not both"),
])
def test_bad_input(tmp_path, capsys, change, message):
    argv = TINY + ["--out", str(tmp_path / "c.zarr")]
    for k in range(0, len(change), 2):
        if change[k] in argv:
            argv[argv.index(change[k]) + 1] = change[k + 1]
        else:
            argv += change[k:k + 2]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("vedlib: error:") and message in err
    assert not (tmp_path / "c.zarr").exists()


def test_store_of_another_catalogue_is_refused(tmp_path, capsys):
    out = tmp_path / "c.zarr"
    assert main(TINY + ["--out", str(out)]) == 0
    argv = TINY + ["--out", str(out)]
    argv[argv.index("--spans") + 1] = "13"
    assert main(argv) == 2
    assert "belongs to a different grid" in capsys.readouterr().err


def test_check_ruled_out_prints_the_girder_check_of_each_ruled_out_deck(tmp_path, capsys):
    """15 m decks across the band: the decks the 2-DOF estimate rules out get a row each, with
    the numbers of catalogue.girder_check; --screen-only refuses the flag."""
    argv = ["catalogue", "--spans", "15", "--frequencies", "4", "--masses", "9754",
            "--line-speed", "250", "--speed-step", "10.8", "--out", str(tmp_path / "c.zarr"),
            "--check-ruled-out"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    from vedlib import catalogue
    ds = catalogue.open(tmp_path / "c.zarr")
    idx = catalogue.ruled_out(ds)
    assert idx, "the 15 m family has decks the 2-DOF estimate rules out"
    rows = [line for line in text.splitlines() if line.startswith("L=15 m")]
    assert len(rows) == len(idx)
    grid = catalogue.Grid(spans=(15.0,), frequencies=4, masses=(9754.0,))
    study = catalogue.Study(line_speed=250 / 3.6, speed_step=10.8 / 3.6)
    c = catalogue.girder_check(grid.decks()[idx[0]], study, area_factors=(1.0, 2.0, 4.0))
    cols = rows[0].split()[6:]                 # after the deck name (6 words)
    assert cols[:2] == [f"{c.zeta_D:.4f}", f"{c.shear_area:.4f}"]
    assert [float(x) for x in cols[2::2]] == [round(p, 2) for p in c.peak]
    # on an executor (as with --scheduler): one task a deck, the same table
    from concurrent.futures import ThreadPoolExecutor
    from vedlib.cli.catalogue import _check_ruled_out
    with ThreadPoolExecutor(2) as ex:
        _check_ruled_out(catalogue, grid, study, ds, ex, 1)
    again = [line for line in capsys.readouterr().out.splitlines() if line.startswith("L=15 m")]
    assert again == rows
    assert main(TINY + ["--out", str(tmp_path / "d.zarr"), "--check-ruled-out"]) == 2
    assert "not with --screen-only" in capsys.readouterr().err
