"""Sentences of the built pages that call a fitted number reproduced.

A number the calibration was fitted to (``fitted_to`` of ``data/calibrations/vinival.toml``)
agrees with the paper by construction: a sentence that shows its published value beside a word
of agreement must say that it was fitted (or calibrated). Used by tests/test_book.py on the
pages of the build.
"""
from __future__ import annotations

import re
import tomllib
from html.parser import HTMLParser
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: Words that claim agreement with a published number.
CLAIM = re.compile(r"\b(reproduc\w*|recover\w*|agree\w*|match\w*|tells? the paper)", re.IGNORECASE)
#: Words that say the agreement was made, not found.
FITTED = re.compile(r"fitted|calibrat", re.IGNORECASE)
#: Elements whose text is no prose (code, outputs, navigation).
_SKIP_TAGS = {"script", "style", "pre", "nav", "header", "footer"}
_SKIP_CLASSES = ("cell_output", "cell_input")
_VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
         "track", "wbr"}
_BLOCKS = {"p", "li", "td", "th", "div", "h1", "h2", "h3", "h4", "dt", "dd", "figcaption",
           "caption", "section"}


class _Prose(HTMLParser):
    """The prose of a page's article, blocks separated by NUL."""

    def __init__(self):
        super().__init__()
        self.stack, self.skipping, self.parts = [], 0, []

    def handle_starttag(self, tag, attrs):
        if tag in _VOID:
            return
        cls = dict(attrs).get("class") or ""
        skip = tag in _SKIP_TAGS or any(c in cls.split() for c in _SKIP_CLASSES)
        self.stack.append(skip)
        self.skipping += skip
        if tag in _BLOCKS:
            self.parts.append("\0")

    def handle_endtag(self, tag):
        if tag in _VOID or not self.stack:
            return
        self.skipping -= self.stack.pop()
        if tag in _BLOCKS:
            self.parts.append("\0")

    def handle_data(self, data):
        if not self.skipping:
            self.parts.append(data)


def sentences(html: str):
    """The sentences of the article of a built page (code and outputs left out)."""
    m = re.search(r"<article[^>]*bd-article.*?</article>", html, re.S)
    p = _Prose()
    p.feed(m.group(0) if m else html)
    for block in "".join(p.parts).split("\0"):
        block = " ".join(block.replace("\xa0", " ").split())
        for s in re.split(r"(?<=[.!?;])\s+(?=[A-Z(])", block):
            if s:
                yield s


#: Units the book prints after a number; a value followed by another unit than its own is
#: another quantity (the 3.6 km/h speed step is no 3.6 m/s² peak).
UNITS = {"m/s^2": r"m/s", "m": r"m(?![/m²\w])", "-": r"%", "Hz": r"Hz", "km/h": r"km/h",
         "mm": r"mm", "s": r"s\b", "MPa": r"MPa", "degC": r"°C", "m^2": r"m²"}


def published_patterns(calibration: str = "vinival") -> dict:
    """A regular expression of each fitted number's published value, as the book prints it
    (``3.6`` or ``3.60``; a ratio also as a percentage, ``8.8 %``), not followed by the unit of
    another quantity."""
    cal = tomllib.loads((ROOT / "data" / "calibrations" / f"{calibration}.toml").read_text())
    numbers = tomllib.loads((ROOT / "data" / "paper_numbers.toml").read_text())
    out = {}
    for key in cal["fitted_to"]:
        v = float(numbers[key]["value"])
        forms = {f"{v:g}", f"{v:.2f}"}
        if v < 0.5:
            forms |= {f"{100 * v:g} %", f"{100 * v:g}%"}
        unit = numbers[key]["unit"]
        others = "|".join(u for k, u in UNITS.items() if k != unit)
        other_unit = rf"(?!\s*(?:{others}))"
        out[key] = re.compile("|".join(r"(?<![\d.])" + re.escape(f) + r"(?![\d.]\d)" +
                                       (other_unit if not f.endswith("%") else "") for f in forms))
    return out


def unqualified_claims(html: str, patterns: dict) -> list[str]:
    """Sentences with a fitted number's published value and a claim of agreement but no word
    saying it was fitted."""
    return [f"{[k for k, p in patterns.items() if p.search(s)]}: {s}" for s in sentences(html)
            if CLAIM.search(s) and not FITTED.search(s)
            and any(p.search(s) for p in patterns.values())]
