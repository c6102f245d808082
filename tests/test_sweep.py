"""Sweeps: the same numbers on every executor, a progress bar, clear errors; a local dask cluster."""
import io
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from vedlib import beams, dynamics, retrofit, sweep, trains
from vedlib._progress import Progress

KMH = 1 / 3.6


@pytest.fixture(scope="module")
def deck():
    return beams.load("vinival")


@pytest.fixture(scope="module")
def cases(deck):
    speeds = np.array([150.0, 200.0, 220.0, 260.0, 300.0]) * KMH
    rf = retrofit.load("vinival-h107")
    return sweep.grid(deck, [trains.hslm_a(2), trains.load("ICE2")], speeds, retrofits=(None, rf),
                      temperatures=(0.0, 40.0))


@pytest.fixture(scope="module")
def reference(cases):
    """One envelope per case, serially, straight from vedlib.dynamics."""
    out = []
    for c in cases:
        kw = {} if c.retrofit is None else dict(retrofit=c.retrofit, temperature=c.temperature)
        out.append(dynamics.envelope(c.deck, c.train, np.array(c.speeds), workers=1, **kw))
    return out


def test_grid_combinations(cases):
    # bare: one case per train; retrofitted: trains x temperatures
    assert len(cases) == 2 + 2 * 2
    assert [c.retrofit is None for c in cases] == [True, True, False, False, False, False]
    assert sorted({c.temperature for c in cases if c.retrofit is not None}) == [0.0, 40.0]
    assert len({c.label for c in cases}) == len(cases)


@pytest.mark.parametrize("pieces", [None, 1, 2, 5, 9])
def test_threads_any_split_same_numbers(cases, reference, pieces):
    got = sweep.run(cases, workers=2, pieces=pieces)
    for g, r in zip(got, reference):
        np.testing.assert_array_equal(g, r)


def test_retrofit_changes_the_numbers(cases, reference):
    # the oracle is not trivially shared: the bare, 0 degC and 40 degC envelopes all differ
    bare, r0, r40 = reference[0], reference[2], reference[4]
    assert cases[2].train.name == cases[0].train.name == cases[4].train.name
    assert np.max(r0) < np.max(bare) and not np.allclose(r0, r40)


def test_process_pool_same_numbers(cases, reference):
    with ProcessPoolExecutor(2) as ex:
        got = sweep.run(cases, executor=ex, pieces=2)
    for g, r in zip(got, reference):
        np.testing.assert_array_equal(g, r)


def test_local_dask_cluster_same_numbers(cases, reference):
    """The issue's promise: a dask.distributed client's executor runs the sweep unchanged."""
    distributed = pytest.importorskip("distributed", reason="dask.distributed is in requirements.txt")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        got = sweep.run(cases, executor=client.get_executor())
    for g, r in zip(got, reference):
        np.testing.assert_array_equal(g, r)


def test_progress_bar_on_stderr(cases, capsys):
    sweep.run(cases[:2], workers=2, pieces=2, progress=True)
    err = capsys.readouterr().err
    assert "4/4" in err and err.endswith("\n") and "#" * Progress.WIDTH in err


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_text_counts_on_a_terminal():
    buf = _Terminal()
    with Progress(4, "x", stream=buf, widget=False) as p:
        p.update()
        assert buf.getvalue().split("\r")[-1].startswith("x [" + "#" * (Progress.WIDTH // 4) + " ")
        p.update(10)                       # clipped at the total
        assert p.n == 4
    assert buf.getvalue().count("\n") == 1 and "4/4" in buf.getvalue()


def test_progress_in_a_log_one_line_per_tenth():
    buf = io.StringIO()                    # not a terminal: no carriage returns
    with Progress(100, stream=buf, widget=False) as p:
        for _ in range(100):
            p.update()
    lines = buf.getvalue().splitlines()
    assert "\r" not in buf.getvalue()
    assert len(lines) == 11 and lines[0].startswith("[ ") and "100/100" in lines[-1]


def test_progress_widget_tracks_value():
    pytest.importorskip("ipywidgets")
    p = Progress(3, "w", widget=True)
    p.update()
    p.update()
    assert p._bar.value == 2 and p._bar.max == 3 and p._text.value.startswith("2/3")
    p.close()
    assert p._bar.bar_style == "warning"          # closed before the end
    p = Progress(1, widget=True)
    p.update()
    p.close()
    assert p._bar.bar_style == "success"


def test_empty_sweep():
    assert sweep.run([]) == []


@pytest.mark.parametrize("kw, msg", [
    (dict(workers=0), "workers must be an integer >= 1, got 0"),
    (dict(workers=1.5), "workers must be an integer >= 1, got 1.5"),
    (dict(pieces=0), "pieces must be an integer >= 1, got 0"),
    (dict(executor=object()), "executor must be a concurrent.futures.Executor"),
    (dict(executor=ThreadPoolExecutor(1), workers=2), "give workers or executor, not both"),
])
def test_bad_arguments(cases, kw, msg):
    with pytest.raises(ValueError, match=msg.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        sweep.run(cases, **kw)


def test_bad_case():
    with pytest.raises(ValueError, match="cases must hold vedlib.sweep.Case records, got dict"):
        sweep.run([{}])


def test_progress_bad_total():
    with pytest.raises(ValueError, match="total must be an integer >= 1, got 0"):
        Progress(0)


def test_own_lines_pads_the_arrays_threads_write():
    """The per-run arrays a kernel writes at every step sit alone in their cache lines."""
    from vedlib import ved
    from vedlib._parallel import LINE_PAD, own_lines

    def padding(b):                     # bytes of the owning buffer before and after b
        owner = b
        while owner.base is not None:
            owner = owner.base
        start = b.__array_interface__["data"][0] - owner.__array_interface__["data"][0]
        return start, owner.nbytes - b.nbytes - start

    for a in (np.arange(5.0), np.arange(6, dtype=np.int64).reshape(2, 3)):
        b = own_lines(a)
        np.testing.assert_array_equal(b, a)
        assert b.dtype == a.dtype and b.shape == a.shape and b.flags.c_contiguous
        assert padding(b) == (LINE_PAD, LINE_PAD)
    st = ved.HistoryState.new(ved.load("tsai-lee"), 1e-3, 2, 100)
    for name in ("strain", "soe", "last_strain", "last_stress", "energy", "step"):
        assert padding(getattr(st, name)) == (LINE_PAD, LINE_PAD), name
