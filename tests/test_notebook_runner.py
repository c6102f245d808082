"""The one execution of the chapters (tools/notebooks.py) that nbval checks and the book renders."""
import nbformat
import pytest

from tools import notebooks


def _notebook(path, *sources):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(s) for s in sources])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    for c in nb.cells:
        c.metadata["tags"] = ["keep"]
    nbformat.write(nb, path)
    return path


def test_execute_runs_each_notebook_and_keeps_its_metadata(tmp_path):
    good = _notebook(tmp_path / "good.ipynb", "x = 6 * 7", "print(x)")
    bad = _notebook(tmp_path / "bad.ipynb", "y = 1", "raise ValueError('boom')", "print(y)")
    done = notebooks.execute([good, bad], workers=2)
    nb = done[good.resolve()]
    assert nb.cells[1].outputs[0]["text"] == "42\n"
    assert [c.metadata for c in nb.cells] == [{"tags": ["keep"]}] * 2   # as the cache matches
    fail = done[bad.resolve()]
    assert isinstance(fail, notebooks.ExecutionFailure)
    assert fail.cell == 1 and "boom" in fail.traceback
    assert fail.notebook.cells[0].execution_count == 1                # the cells before it ran


def test_the_cache_serves_the_executed_notebook_to_the_unchanged_source(tmp_path, monkeypatch):
    from jupyter_cache import get_cache
    monkeypatch.setattr(notebooks, "CACHE", tmp_path / "cache")
    src = _notebook(tmp_path / "nb.ipynb", "print(1 + 1)")
    notebooks.fill_cache(notebooks.execute([src]))
    cache = get_cache(str(tmp_path / "cache"))
    assert cache.match_cache_notebook(nbformat.read(src, as_version=4)) is not None
    changed = nbformat.read(src, as_version=4)
    changed.cells[0].source = "print(2 + 2)"
    with pytest.raises(KeyError):                 # new code: not served (myst-nb executes it)
        cache.match_cache_notebook(changed)


def test_chapters_are_the_notebooks_of_the_toc():
    names = [p.name for p in notebooks.chapters()]
    assert names[0] == "01_introduction.ipynb" and "a5_reconstruction.ipynb" in names
    assert len(names) == len(set(names)) == 16


def test_a_notebook_marked_execute_alone_runs_with_nothing_beside_it(tmp_path):
    """Timing pages (A.4) run after the others, one at a time: the windows of their kernels'
    execution do not overlap any other notebook's."""
    stamp = "import time; t0 = time.time(); time.sleep({}); print(t0, time.time())"
    paths = [_notebook(tmp_path / f"nb{k}.ipynb", stamp.format(2.0)) for k in range(3)]
    nb = nbformat.read(paths[0], as_version=4)
    nb.metadata["vedlib"] = {"execute_alone": True}
    nbformat.write(nb, paths[0])
    assert notebooks.runs_alone(paths[0]) and not notebooks.runs_alone(paths[1])
    done = notebooks.execute(paths, workers=2)
    span = {p.name: tuple(map(float, done[p.resolve()].cells[0].outputs[0]["text"].split()))
            for p in paths}
    t0, t1 = span["nb0.ipynb"]
    for other in ("nb1.ipynb", "nb2.ipynb"):
        assert span[other][1] <= t0 or span[other][0] >= t1         # no overlap with nb0
    assert span["nb1.ipynb"][0] < span["nb2.ipynb"][1]              # the others side by side
    assert span["nb2.ipynb"][0] < span["nb1.ipynb"][1]
