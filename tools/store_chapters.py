#!/usr/bin/env python3
"""Store chapters as JupyterLab writes them, with only the outputs that nbval compares.

Usage:
    python tools/store_chapters.py [book/05_sensitivity.ipynb ...]   # default: every chapter
    python tools/store_chapters.py --check                            # exit 1 if one would change

The pages are built from a fresh execution (myst-nb, inline), so a stored output serves only
nbval: the cells tagged ``nbval-check-output`` (nbval's cell tag for the comment marker, so that
the reader's page shows no test marker) keep theirs and their execution count, every
other cell is stored unrun. The notebook carries the kernel spec JupyterLab writes
("Python 3 (ipykernel)"), no widget state and no per-cell execution timing, and is written by
nbformat as jupyter-server saves it, so that opening a chapter in JupyterLab and saving it
changes nothing (tests/test_notebook_format.py, tests/test_jupyterlab.py).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import nbformat

BOOK = Path(__file__).resolve().parent.parent / "book"
KERNELSPEC = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
#: nbval's cell tag: the cell's outputs are compared with the stored ones (``--nbval-lax``).
CHECK = "nbval-check-output"


def is_check(cell) -> bool:
    """Whether nbval compares the outputs of ``cell`` (a code cell tagged :data:`CHECK`)."""
    return cell.get("cell_type") == "code" and CHECK in cell.get("metadata", {}).get("tags", [])
#: Cell metadata JupyterLab drops on save (execution timing) or that a stored chapter must not
#: carry (collapsed/scrolled output views).
DROPPED_CELL_KEYS = ("execution", "ExecuteTime", "collapsed", "scrolled")


def stored(nb):
    """``nb`` as it is stored (modified in place and returned)."""
    nb.metadata["kernelspec"] = dict(KERNELSPEC)
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        for key in DROPPED_CELL_KEYS:
            cell.metadata.pop(key, None)
        if cell.cell_type == "code" and not is_check(cell):
            cell.outputs, cell.execution_count = [], None
    return nb


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("chapters", nargs="*", type=Path, help="notebooks (default: book/*.ipynb)")
    ap.add_argument("--check", action="store_true", help="change nothing; exit 1 if a chapter "
                                                         "is not stored as it should be")
    args = ap.parse_args(argv)
    changed = []
    for path in args.chapters or sorted(BOOK.glob("*.ipynb")):
        text = path.read_text(encoding="utf-8")
        new = nbformat.writes(stored(nbformat.reads(text, as_version=4))) + "\n"
        if new != text:
            changed.append(path)
            if not args.check:
                path.write_text(new, encoding="utf-8")
    verb = "not stored as JupyterLab writes them" if args.check else "stored again"
    for path in changed:
        print(f"{path}: {verb}")
    return 1 if args.check and changed else 0


if __name__ == "__main__":
    raise SystemExit(main())
