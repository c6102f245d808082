"""One symbol, one quantity: the built pages' math and outputs do not print h for the damper layer.

The book keeps the paper's Section 6 symbol h for the auxiliary beam's height; the damper's layer
thickness is h_VED (the paper's Eq. 11 symbol; Eqs. 1-8 of the paper write h). A page uses h both
ways when its math divides by a bare h (S/h, D/h, \\frac{S}{h}: a thickness; no height of the
book is a divisor), when a sentence gives "thickness h", or when an output prints "h = ... mm"
(a thickness in millimetres; heights are printed in metres). Used by tests/test_book.py on the
pages of the build.
"""
from __future__ import annotations

import re

from bs4 import BeautifulSoup

#: A division by a bare h in TeX: ``S/h``, ``D / h``, ``\frac{S}{h}`` (h_VED, h_{VED} pass).
DIVIDED_BY_H = re.compile(r"(?:/\s*h|\\frac\s*\{[^{}]*\}\s*\{\s*h\s*\})(?![_\w{^])")
#: "thickness h" in prose or math: ``thickness h``, ``thickness of h``, ``thickness \(h\)``.
THICKNESS_H = re.compile(r"thickness(?:es)?\s+(?:of\s+|is\s+)?(?:\\\(\s*|\$\s*)?h(?![_\w{])")
#: A thickness divisor in plain text (an output, a code comment): ``G S/h``, ``D/h``.
TEXT_DIVIDED_BY_H = re.compile(r"\b[SD]\s*/\s*h(?![_\w{^])")
#: An output printing a thickness as h: ``h = 12.0 mm``.
H_IN_MM = re.compile(r"(?<![\w_])h\s*=\s*[-+]?\d+(?:\.\d*)?\s*mm\b")


def h_both_ways(html: str) -> list[str]:
    """Each place of the built page ``html`` where h stands for the damper layer's thickness."""
    soup = BeautifulSoup(html, "html.parser")
    main = soup.find("main") or soup
    out = []
    for m in main.select(".math"):
        tex = m.get_text()
        if DIVIDED_BY_H.search(tex):
            out.append(f"math divides by h: {tex.strip()[:100]!r}")
    seen = set()
    for block in main.find_all(["p", "li", "td", "th", "figcaption", "pre", "dt", "dd"]):
        text = " ".join(block.get_text(" ").split())
        for rx, what in ((THICKNESS_H, "thickness h"), (H_IN_MM, "h in mm"),
                         (TEXT_DIVIDED_BY_H, "text divides by h")):
            m = rx.search(text)
            if m and (what, text) not in seen:
                seen.add((what, text))
                out.append(f"{what}: {text[max(0, m.start() - 50):m.end() + 30]!r}")
    return out
