"""Tests of vedlib.trains: HSLM-A geometry (EN 1991-2 Annex E), real trains, errors."""
from __future__ import annotations

import re

import numpy as np
import pytest

from vedlib import trains
from vedlib._data import DATA_DIR
from vedlib.trains import MISSING, Train, available, hslm_a, load, real_trains

# Table E.1 of EN 1991-2:2003: k -> (N, D [m], d [m], P [kN]); typed here independently of
# data/trains/hslm_a.csv so that a wrong table file fails the tests.
TABLE_E1 = {
    1: (18, 18.0, 2.0, 170), 2: (17, 19.0, 3.5, 200), 3: (16, 20.0, 2.0, 180),
    4: (15, 21.0, 3.0, 190), 5: (14, 22.0, 2.0, 170), 6: (13, 23.0, 2.0, 180),
    7: (13, 24.0, 2.0, 190), 8: (12, 25.0, 2.5, 190), 9: (11, 26.0, 2.0, 210),
    10: (11, 27.0, 2.0, 210),
}
KS = sorted(TABLE_E1)

# Explicit axle positions [m] of HSLM-A1 and HSLM-A2 in the public encoding
# antonioaro/SincBridgeDynamics.jl, src/TRAIN_MODELS.jl (an encoding independent of ours).
A1_REF = [0.0, 3.0, 14.0, 17.0, 20.525, 22.525, 35.7625, 37.7625, 53.7625, 55.7625, 71.7625,
          73.7625, 89.7625, 91.7625, 107.7625, 109.7625, 125.7625, 127.7625, 143.7625,
          145.7625, 161.7625, 163.7625, 179.7625, 181.7625, 197.7625, 199.7625, 215.7625,
          217.7625, 233.7625, 235.7625, 251.7625, 253.7625, 269.7625, 271.7625, 287.7625,
          289.7625, 305.7625, 307.7625, 323.7625, 325.7625, 341.7625, 343.7625, 359.7625,
          361.7625, 375.0, 377.0, 380.525, 383.525, 394.525, 397.525]
A2_REF = [0.0, 3.0, 14.0, 17.0, 20.525, 24.025, 36.0125, 39.5125, 55.0125, 58.5125, 74.0125,
          77.5125, 93.0125, 96.5125, 112.0125, 115.5125, 131.0125, 134.5125, 150.0125,
          153.5125, 169.0125, 172.5125, 188.0125, 191.5125, 207.0125, 210.5125, 226.0125,
          229.5125, 245.0125, 248.5125, 264.0125, 267.5125, 283.0125, 286.5125, 302.0125,
          305.5125, 321.0125, 324.5125, 340.0125, 343.5125, 359.0125, 362.5125, 374.5, 378.0,
          381.525, 384.525, 395.525, 398.525]
# Train lengths (first to last axle) [m] in the same encoding.
LENGTH_REF = {1: 397.525, 2: 398.525, 3: 397.525, 4: 394.525, 5: 389.525, 6: 382.525,
              7: 397.525, 8: 387.525, 9: 375.525, 10: 388.525}

PAPER_TRAINS = ("THALYS", "TGV", "ETR-Y", "ICE2", "EUROSTAR", "VIRGIN", "TALGO AV")
REAL_FILES = sorted(f for f in (DATA_DIR / "trains").glob("*.csv") if f.name != "hslm_a.csv")


# --------------------------------------------------------------------------- Train


def test_train_minimal_and_properties():
    t = Train(name="one", axle_positions=[0.0], axle_loads=[1e5])
    assert t.n_axles == 1 and t.length == 0.0 and t.total_load == 1e5
    assert t.source == ""
    t2 = Train(name="two", axle_positions=[0.0, 2.5], axle_loads=[1e5, 2e5], source="x")
    assert t2.n_axles == 2 and t2.length == 2.5 and t2.total_load == 3e5


def test_train_arrays_are_readonly_float64_copies():
    x = [0.0, 3.0]
    a = np.array([1e5, 1e5])
    t = Train(name="t", axle_positions=x, axle_loads=a)
    for arr in (t.axle_positions, t.axle_loads):
        assert isinstance(arr, np.ndarray) and arr.dtype == np.float64
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0] = 7.0
    a[0] = -1.0                       # the caller's array is not shared
    assert t.axle_loads[0] == 1e5
    with pytest.raises(AttributeError):
        t.name = "other"


def test_train_eq_and_hash():
    a = Train(name="t", axle_positions=[0, 3], axle_loads=[1e5, 2e5])
    b = Train(name="t", axle_positions=np.array([0.0, 3.0]), axle_loads=(1e5, 2e5))
    c = Train(name="t", axle_positions=[0, 3.5], axle_loads=[1e5, 2e5])
    assert a == b and hash(a) == hash(b)
    assert a != c
    assert len({a, b, c}) == 2
    assert hslm_a(2) == load("hslm-a2")


@pytest.mark.parametrize("kwargs, match", [
    (dict(axle_positions=[0.0, 1.0], axle_loads=[1e5]), "same length"),
    (dict(axle_positions=[], axle_loads=[]), "at least 1 axle"),
    (dict(axle_positions=[1.0, 2.0], axle_loads=[1e5, 1e5]), "start at 0"),
    (dict(axle_positions=[0.0, 3.0, 2.0], axle_loads=[1e5] * 3), "non-decreasing.*index 2"),
    (dict(axle_positions=[0.0, 3.0], axle_loads=[1e5, 0.0]), r"axle_loads must be > 0 \[N\]"),
    (dict(axle_positions=[0.0, 3.0], axle_loads=[1e5, -2.0]), r"> 0 \[N\], got -2.0"),
    (dict(axle_positions=[0.0, np.nan], axle_loads=[1e5, 1e5]), "axle_positions.*finite"),
    (dict(axle_positions=[0.0, 1.0], axle_loads=[1e5, np.inf]), "axle_loads.*finite"),
    (dict(axle_positions=[[0.0]], axle_loads=[[1e5]]), "1-dimensional"),
    (dict(axle_positions=["a"], axle_loads=[1e5]), "real numbers"),
])
def test_train_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Train(name="bad", **kwargs)


def test_train_rejects_bad_name():
    with pytest.raises(ValueError, match="name must be a non-empty string"):
        Train(name="", axle_positions=[0.0], axle_loads=[1e5])


# --------------------------------------------------------------------------- HSLM-A


def _hslm_split(k):
    """The axle positions of HSLM-Ak cut into the parts of Figure E.1."""
    n, _, _, _ = TABLE_E1[k]
    x = hslm_a(k).axle_positions
    return dict(front_power=x[:4], front_end=x[4:6], articulated=x[6:6 + 2 * (n + 1)],
                rear_end=x[6 + 2 * (n + 1):8 + 2 * (n + 1)], rear_power=x[-4:], all=x)


def test_table_file_matches_table_e1():
    assert trains._hslm_table() == {k: (n, D, d, P * 1e3) for k, (n, D, d, P) in TABLE_E1.items()}
    head = "\n".join((DATA_DIR / "trains" / "hslm_a.csv").read_text().splitlines()[:6])
    # the table cited as the public encodings give it, and said to be unread
    assert "EN 1991-2:2003, Table E.1" in head and "not read" in head
    for encoding in ("HSLMA.m", "HSLMABuilder.ts", "TRAIN_MODELS.jl"):
        assert encoding in head


@pytest.mark.parametrize("k", KS)
def test_hslm_axle_count(k):
    n = TABLE_E1[k][0]
    t = hslm_a(k)
    assert t.n_axles == 2 * n + 14
    assert t.name == f"HSLM-A{k}"


@pytest.mark.parametrize("k", KS)
def test_hslm_loads_equal_p(k):
    t = hslm_a(k)
    P = TABLE_E1[k][3] * 1e3
    np.testing.assert_array_equal(t.axle_loads, np.full(t.n_axles, P))
    assert t.total_load == pytest.approx((2 * TABLE_E1[k][0] + 14) * P)


@pytest.mark.parametrize("k", KS)
def test_hslm_power_cars(k):
    s = _hslm_split(k)
    np.testing.assert_allclose(np.diff(s["front_power"]), [3.0, 11.0, 3.0], atol=1e-9)
    np.testing.assert_allclose(np.diff(s["rear_power"]), [3.0, 11.0, 3.0], atol=1e-9)
    assert s["front_power"][0] == 0.0
    # 3.525 m from the last power-car axle to the first end-coach axle, at both ends
    assert s["front_end"][0] - s["front_power"][-1] == pytest.approx(3.525, abs=1e-9)
    assert s["rear_power"][0] - s["rear_end"][-1] == pytest.approx(3.525, abs=1e-9)


@pytest.mark.parametrize("k", KS)
def test_hslm_bogies_and_coaches(k):
    n, D, d, _ = TABLE_E1[k]
    s = _hslm_split(k)
    # end-coach bogies: axle spacing d
    assert np.diff(s["front_end"])[0] == pytest.approx(d, abs=1e-9)
    assert np.diff(s["rear_end"])[0] == pytest.approx(d, abs=1e-9)
    # N + 1 articulated bogies: axle spacing d, bogie pitch D (N intermediate coaches)
    art = s["articulated"].reshape(n + 1, 2)
    np.testing.assert_allclose(art[:, 1] - art[:, 0], d, atol=1e-9)
    centres = art.mean(axis=1)
    np.testing.assert_allclose(np.diff(centres), D, atol=1e-9)
    assert len(centres) - 1 == n
    # gap from the end-coach bogie to the first articulated bogie (Figure E.1)
    gap = art[0, 0] - s["front_end"][1]
    assert gap == pytest.approx(D - 1.5 * d - 3.525 / 2, abs=1e-9)


@pytest.mark.parametrize("k", KS)
def test_hslm_symmetric(k):
    x = hslm_a(k).axle_positions
    np.testing.assert_allclose(x[-1] - x[::-1], x, atol=1e-9)
    assert np.all(np.diff(x) > 0)


@pytest.mark.parametrize("k", KS)
def test_hslm_length_matches_public_encoding(k):
    assert hslm_a(k).length == pytest.approx(LENGTH_REF[k], abs=1e-9)


@pytest.mark.parametrize("k, ref", [(1, A1_REF), (2, A2_REF)])
def test_hslm_positions_match_public_encoding(k, ref):
    np.testing.assert_allclose(hslm_a(k).axle_positions, ref, atol=1e-9)


@pytest.mark.parametrize("k", [0, 11, -1, 2.0, "2", True, None, 1.5])
def test_hslm_bad_k(k):
    with pytest.raises(ValueError, match=r"k must be an integer in 1\.\.10"):
        hslm_a(k)


def test_hslm_accepts_numpy_integer():
    assert hslm_a(np.int64(3)) == hslm_a(3)


# --------------------------------------------------------------------------- real trains


def _header(path):
    """The ``# key: value`` lines of a train file, read independently of the module."""
    meta = {}
    for line in path.read_text().splitlines():
        m = re.match(r"#\s*(\w+)\s*:\s*(.*)", line)
        if m:
            meta.setdefault(m.group(1).lower(), m.group(2).strip())
    return meta


def test_real_train_files_exist():
    stems = {f.stem for f in REAL_FILES}
    assert {"ICE2", "TALGO_AV"} <= stems


@pytest.mark.parametrize("path", REAL_FILES, ids=lambda p: p.stem)
def test_real_train_csv_loads_sorted_with_stated_count(path):
    meta = _header(path)
    assert {"train", "n_axles", "source"} <= set(meta)
    assert meta["source"]                       # every file cites a public source
    t = load(path)
    assert t.name == meta["train"]
    assert t.n_axles == int(meta["n_axles"])
    assert t.axle_positions[0] == 0.0
    assert np.all(np.diff(t.axle_positions) >= 0)
    assert np.all(t.axle_loads > 0)
    assert load(meta["train"]) == t             # by name as well as by path


def test_ice2_and_talgo_av_values():
    ice = load("ICE2")
    assert ice.n_axles == 56 and ice.length == pytest.approx(350.52)
    assert set(ice.axle_loads) == {195e3, 112e3}
    assert np.count_nonzero(ice.axle_loads == 195e3) == 8
    assert ice.total_load == pytest.approx(8 * 195e3 + 48 * 112e3)
    talgo = load("TALGO AV")
    assert talgo.n_axles == 40 and talgo.length == pytest.approx(356.05)
    np.testing.assert_array_equal(talgo.axle_loads, 170e3)
    np.testing.assert_allclose(talgo.axle_positions[:6], [0.0, 2.65, 11.0, 13.65, 19.13, 28.10])
    assert "xcfem/xc" in ice.source and "xcfem/xc" in talgo.source


@pytest.mark.parametrize("name", ["ICE2", "ice2", "TALGO AV", "TALGO_AV", "talgo-av",
                                  "HSLM-A2", "hslm-a2", "HSLM_A10", "hslm a1"])
def test_load_names(name):
    t = load(name)
    assert isinstance(t, Train)


def test_load_hslm_is_hslm_a():
    assert load("HSLM-A2") == hslm_a(2)
    assert load("HSLM-A10") == hslm_a(10)


def test_available_and_real_trains():
    names = available()
    assert names[:10] == [f"HSLM-A{k}" for k in KS]
    assert names[10:] == [t.name for t in real_trains()]
    assert "ICE2" in names and "TALGO AV" in names
    for n in names:
        assert load(n).name == n


def test_missing_lists_the_paper_trains_without_data():
    names = {trains._key(n) for n in available()}
    for train in PAPER_TRAINS:
        assert (trains._key(train) in names) != (train in MISSING), train
    assert set(MISSING) == {"THALYS", "TGV", "ETR-Y", "EUROSTAR", "VIRGIN"}
    doc = available.__doc__
    for train in MISSING:
        assert train in doc
    for train in MISSING:
        with pytest.raises(ValueError, match="has no data"):
            load(train)


# --------------------------------------------------------------------------- errors


@pytest.mark.parametrize("name", ["NOPE", "HSLM-A11", "HSLM-A0", "", "hslm_a"])
def test_unknown_name_lists_known(name):
    with pytest.raises(ValueError, match=r"not found: expected one of \[.*'HSLM-A1'.*'ICE2'"):
        load(name)


def test_load_rejects_non_name():
    with pytest.raises(ValueError, match="not found"):
        load(3)


def test_missing_csv_file(tmp_path):
    with pytest.raises(ValueError, match="not found"):
        load(tmp_path / "none.csv")


def _write(tmp_path, text):
    p = tmp_path / "user_train.csv"
    p.write_text(text)
    return p


def test_user_csv_ok(tmp_path):
    p = _write(tmp_path, "# train: My train\n# n_axles: 3\n# source: test\n"
                         "axle_position_m,axle_load_N\n0,1e5\n2.5,1e5\n\n10.0,2e5\n")
    t = load(p)
    assert t.name == "My train" and t.source == "test"
    np.testing.assert_array_equal(t.axle_positions, [0.0, 2.5, 10.0])
    assert load(str(p)) == t


def test_user_csv_without_metadata_takes_file_name(tmp_path):
    p = _write(tmp_path, "axle_load_N,axle_position_m\n1e5,0\n1e5,3\n")
    t = load(p)
    assert t.name == "user_train"
    np.testing.assert_array_equal(t.axle_positions, [0.0, 3.0])


@pytest.mark.parametrize("text, line, rule", [
    ("axle_position_m,axle_load_N\n0,1e5\n3,1e5\n2,1e5\n", 4, "non-decreasing"),
    ("# c\naxle_position_m,load\n0,1e5\n", 2, r"missing column\(s\) \['axle_load_N'\]"),
    ("axle_position_m,axle_load_N\n0,1e5\n3,abc\n", 3, "axle_load_N must be a number"),
    ("axle_position_m,axle_load_N\n0,1e5\n3,0\n", 3, r"axle_load_N must be > 0 \[N\]"),
    ("axle_position_m,axle_load_N\n0,1e5\n3,-5\n", 3, r"> 0 \[N\], got -5.0"),
    ("axle_position_m,axle_load_N\n1,1e5\n3,1e5\n", 2, "first axle must be 0"),
    ("axle_position_m,axle_load_N\n0,1e5\n3\n", 3, "2 comma-separated values"),
    ("axle_position_m,axle_load_N\n0,1e5\nnan,1e5\n", 3, "must be finite"),
])
def test_user_csv_errors_name_file_line_rule(tmp_path, text, line, rule):
    p = _write(tmp_path, text)
    with pytest.raises(ValueError, match=rf"user_train\.csv, line {line}: .*{rule}"):
        load(p)


def test_user_csv_wrong_stated_count(tmp_path):
    p = _write(tmp_path, "# n_axles: 3\naxle_position_m,axle_load_N\n0,1e5\n3,1e5\n")
    with pytest.raises(ValueError, match=r"user_train\.csv: the header states n_axles: 3.*2 axle"):
        load(p)


def test_user_csv_empty(tmp_path):
    p = _write(tmp_path, "# only comments\n")
    with pytest.raises(ValueError, match=r"user_train\.csv: no header line"):
        load(p)
    p = _write(tmp_path, "axle_position_m,axle_load_N\n")
    with pytest.raises(ValueError, match=r"user_train\.csv: must hold at least 1 data row"):
        load(p)
