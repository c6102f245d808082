"""The chapters are stored as JupyterLab writes them, with only the outputs nbval compares.

``tools/store_chapters.py`` is the rule: the JupyterLab kernel spec, no widget state, no per-cell
execution timing, nbformat's own serialisation (what jupyter-server writes on save), and stored
outputs only in the cells tagged ``nbval-check-output`` (the pages are built from a fresh execution).
A chapter saved from JupyterLab after a run has outputs everywhere: ``python
tools/store_chapters.py book/NN_name.ipynb`` stores it again.
"""
import json
from pathlib import Path

import nbformat
import pytest

from tools import store_chapters

BOOK = Path(__file__).resolve().parent.parent / "book"
CHAPTERS = sorted(BOOK.glob("*.ipynb"))


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_chapter_is_stored_as_jupyterlab_writes_it(path):
    assert store_chapters.main(["--check", str(path)]) == 0


def test_every_check_cell_keeps_its_outputs():
    for path in CHAPTERS:
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if store_chapters.is_check(cell):
                assert cell.outputs and cell.execution_count, f"{path.name}: {cell.source[:60]}"


#: The cells nbval checks (tag ``nbval-check-output``) when the tags replaced the comment markers
#: (79): moving the markers off the pages must not drop a check. Raise it when a chapter gains
#: checked cells; lowering it needs the reason in the commit.
CHECKED_CELLS = 79


def test_the_number_of_checked_cells_does_not_fall():
    n = sum(store_chapters.is_check(c) for p in CHAPTERS for c in nbformat.read(p, 4).cells)
    assert n >= CHECKED_CELLS, f"{n} checked cells, fewer than {CHECKED_CELLS}"


def test_the_check_finds_what_jupyterlab_or_a_run_would_change(tmp_path):
    good = nbformat.v4.new_notebook(metadata={"kernelspec": store_chapters.KERNELSPEC})
    good.cells = [nbformat.v4.new_markdown_cell("# T"),
                  nbformat.v4.new_code_cell("print(1)", execution_count=1,
                                            metadata={"tags": [store_chapters.CHECK]},
                                            outputs=[nbformat.v4.new_output("stream", text="1\n")]),
                  nbformat.v4.new_code_cell("x = 1")]
    path = tmp_path / "good.ipynb"
    nbformat.write(good, path)
    assert store_chapters.main(["--check", str(path)]) == 0
    spoilt = [lambda nb: nb.metadata.__setitem__("kernelspec", dict(
                  store_chapters.KERNELSPEC, display_name="Python 3")),
              lambda nb: nb.cells[2].metadata.__setitem__("execution", {"iopub.status.idle": "t"}),
              lambda nb: nb.cells[2].outputs.append(nbformat.v4.new_output("stream", text="x")),
              lambda nb: nb.metadata.__setitem__("widgets", {"state": {}})]
    for k, spoil in enumerate(spoilt):
        nb = nbformat.read(path, as_version=4)
        spoil(nb)
        bad = tmp_path / f"bad{k}.ipynb"
        nbformat.write(nb, bad)
        assert store_chapters.main(["--check", str(bad)]) == 1, k
        store_chapters.main([str(bad)])
        assert json.loads(bad.read_text()) == json.loads(path.read_text()), k
    indented = tmp_path / "indented.ipynb"          # another serialisation of the same notebook
    indented.write_text(json.dumps(json.loads(path.read_text()), indent=2))
    assert store_chapters.main(["--check", str(indented)]) == 1
