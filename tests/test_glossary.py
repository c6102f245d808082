"""The glossary (Appendix A.6) lists each symbol once, and the rest of the book keeps to it.

A symbol is the left-hand side of each math segment of a row's first cell (``$K'_D = ...$``
lists $K'_D$). The check that the chapters do not use h for the damper layer's thickness reads
the built pages (tests/notation.py, tests/test_book.py); this one reads the glossary itself.
"""
import re
from pathlib import Path

import nbformat

PAGE = Path(__file__).resolve().parent.parent / "book" / "a6_notation.ipynb"


def glossary_symbols(markdown: str) -> list[str]:
    """The symbols of the first column of every table row of ``markdown``, in order."""
    out = []
    for line in markdown.splitlines():
        if not line.startswith("|") or set(line) <= set("|- "):
            continue
        first = line.split("|")[1]
        for seg in re.findall(r"\$([^$]+)\$", first):
            out += [s.split("=")[0].strip() for s in seg.split(";")]
    return [s for s in out if s and s != "Symbol"]


def test_each_symbol_is_listed_once():
    nb = nbformat.read(PAGE, as_version=4)
    symbols = glossary_symbols("\n".join(c.source for c in nb.cells if c.cell_type == "markdown"))
    assert len(symbols) > 30, symbols
    twice = sorted({s for s in symbols if symbols.count(s) > 1})
    assert not twice, f"listed more than once: {twice}"
    assert "h" in symbols and "h_{VED}" in symbols and "D_c" in symbols


def test_the_symbol_reader_sees_a_repeat():
    md = ("| Symbol | Quantity |\n|---|---|\n| $h$ | height |\n| $S$, $h$ | area, thickness |\n"
          "| $K'_D = G' S/h_{VED}$ | stiffness |")
    assert glossary_symbols(md) == ["h", "S", "h", "K'_D"]
