"""Verdict sentences of the built pages that carry no computed number.

A verdict (a deck passes, fails, exceeds the limit, stays within or under it, a train governs, a
retrofit saves a deck, works, pays, reaches a target, a bound is met) is about numbers: the
sentence that states one shows the number it rests on (a peak with its margin, a count, a ratio),
or names where it is computed (a table or figure of the page, an equation, another chapter). A
sentence that pronounces one with no digit and no such reference is flagged. Used by
tests/test_book.py on the pages of the build.

The heuristic reads sentences, not grammar. It skips what is no verdict on this book's numbers:
questions (the exercises ask them), conditionals and general statements ("a verdict that a deck
exceeds the limit on a grid stands", "if", "would", "may", "can", "need"), and text that quotes
the paper ("..." marks) or the standard; headings and outputs are no prose (`fitted_claims`).
"""
from __future__ import annotations

import re

from fitted_claims import sentences

#: The verdict words of the book, as a review reads them.
VERDICT = re.compile(
    r"\b(pass(?:es|ed)?|fail(?:s|ed)?|exceed(?:s|ed)?|govern(?:s|ed|ing)?|safer|sav(?:es|ed)"
    r"|works|pays|reach(?:es|ed)?|(?:with)?in the limit|(?:over|under|below|above) the limit"
    r"|meets? the (?:limit|bound|target))\b", re.IGNORECASE)
#: A computed number: a digit (the book prints its numbers with {eval}).
NUMBER = re.compile(r"\d")
#: A reference to where the numbers are: a table, figure, equation, chapter or section.
REFERENCE = re.compile(r"\b(table|fig\.|figure|eq\.|chapter|section|appendix|exercise|below|"
                       r"above|the cells?)\b", re.IGNORECASE)
#: A general or conditional statement, a question, a quotation: no verdict on a number.
GENERAL = re.compile(r"\b(if|whether|would|may|might|can(?:not)?|could|must|needs?|should|"
                     r"unless|a verdict|any|every(?:one)? that|each that|when)\b|\?|\"|“|”",
                     re.IGNORECASE)


def bare_verdicts(html: str) -> list[str]:
    """The sentences of a built page that pronounce a verdict with no number or reference."""
    html = re.sub(r"<h[1-6][^>]*>.*?</h[1-6]>", "", html, flags=re.S)   # headings: no verdicts
    out = []
    for s in sentences(html):
        if not VERDICT.search(s) or NUMBER.search(s) or REFERENCE.search(s):
            continue
        if GENERAL.search(s):
            continue
        out.append(s)
    return out
