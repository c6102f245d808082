"""Test machinery that a built page shows its reader.

The reader's page shows physics, not the tests behind it: no nbval marker (the checked cells carry
nbval's cell tags instead of its comments), no guard of a sentence (``raise RuntimeError(...)``
in a cell whose input the page hides), no remark about earlier editions of the book. Everything
of the page's article counts, code inputs included (they are shown, or one click away behind
``hide-input``); only what myst-nb leaves out of the page (``remove-input``) is not in it. Used
by tests/test_book.py on the pages of the build.
"""
from __future__ import annotations

import re

from bs4 import BeautifulSoup

#: What a reader must not find on a page: nbval's markers, a prose guard, a history remark.
SCAFFOLDING = re.compile(r"NBVAL_[A-Z_]+|RuntimeError\(|earlier editions?\b|an earlier version "
                         r"of (?:this|the) book", re.IGNORECASE)


def scaffolding(html: str) -> list[str]:
    """Each piece of test machinery of the built page ``html``, with its line."""
    soup = BeautifulSoup(html, "html.parser")
    main = soup.find("main") or soup
    out = []
    for line in main.get_text("\n").splitlines():
        m = SCAFFOLDING.search(line)
        if m:
            out.append(f"{m.group(0)!r} in {line.strip()[:120]!r}")
    return out
