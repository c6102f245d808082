"""The code of the book's chapters fits the text column: no line over 88 characters.

Cells that nbval checks (tag ``nbval-check-output``) are left out: they hold the key numbers that
nbval compares with the stored outputs, and their source is kept exactly as published (a change
in them would change what the check compares).
"""
import json
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parent.parent / "book"
MAX_LINE = 88
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_code_lines_fit_the_column(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    long = []
    for k, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "code":
            continue
        src = "".join(cell["source"])
        if "nbval-check-output" in cell.get("metadata", {}).get("tags", []):
            continue
        long += [f"cell {k}, line {n + 1}: {len(line)} characters"
                 for n, line in enumerate(src.splitlines()) if len(line) > MAX_LINE]
    assert not long, f"{path.name}: code lines over {MAX_LINE} characters:\n" + "\n".join(long)
