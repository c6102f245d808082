#!/usr/bin/env python3
"""Compare the numbers of two builds of the book: every checked output and every {eval} value.

Usage:
    python tools/compare_numbers.py BEFORE/_build/html AFTER/_build/html [--text]

For each chapter page (``book/*.html``) of both trees it extracts

- the output of every code cell that nbval checks (tagged ``nbval-check-output``, or, in a tree
  built before the tag replaced it, whose source carries the ``NBVAL_CHECK_OUTPUT`` comment): as the page
  shows it (its output blocks), and as the executed notebook that myst-nb writes beside the
  pages (``_build/jupyter_execute/book/<page>.ipynb``) holds it, which has also the checked
  cells that the page leaves out (``remove-input``, ``remove-output``), and
- the value of every ``{eval}`` role of the prose (myst-nb writes each as ``<span class="output
  text_plain">``; its name is read, in the same order, from the executed notebook),

and reports every one whose text, or whose list of numbers, differs between the two trees, and
every page, cell or name found in one tree only. Appendix A.4's timings differ from run to run
by design: its {eval} values are left out except those that are no timing (``A4_NOT_TIMINGS``);
its checked outputs are compared. ``--text`` compares, besides, the numbers of each page's whole
text (A.4 left out), to show what else moved. Exit status 0 when nothing differs, 1 otherwise.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from bs4 import BeautifulSoup

NUMBER = re.compile(r"[-+−]?\d+(?:[.,]\d+)*(?:[eE][-+−]?\d+)?")
EVAL = re.compile(r"\{eval\}`([a-zA-Z][a-zA-Z0-9_]*)`")
A4 = "a4_performance"
#: nbval's cell tag for a checked cell; myst-nb gives the page's cell the class ``tag_<tag>``.
CHECK_TAG = "nbval-check-output"
#: The {eval} values of A.4 that do not depend on how fast the machine ran.
A4_NOT_TIMINGS = {"passage_speed_kmh", "flops_per_step", "kernel_peak_gap"}


def eval_names(notebook: Path) -> list[str]:
    nb = json.loads(notebook.read_text(encoding="utf-8"))
    return [n for c in nb["cells"] if c["cell_type"] == "markdown"
            for n in EVAL.findall("".join(c["source"]))]


def is_checked(cell: dict) -> bool:
    """Whether nbval compares the outputs of the notebook cell ``cell``: its tag, or the comment
    marker that the tag replaced."""
    return cell["cell_type"] == "code" and (
        CHECK_TAG in cell.get("metadata", {}).get("tags", [])
        or "NBVAL_CHECK_OUTPUT" in "".join(cell["source"]))


def notebook_checks(nb: dict) -> list[str]:
    """The text outputs (streams, text/plain) of every checked cell of an
    executed notebook: also those that the page does not show (``remove-input``/``-output``)."""
    out = []
    for c in nb["cells"]:
        if is_checked(c):
            parts = []
            for o in c.get("outputs", []):
                if o["output_type"] == "stream":
                    parts.append("".join(o["text"]))
                elif "data" in o and "text/plain" in o["data"]:
                    parts.append("".join(o["data"]["text/plain"]))
            out.append("".join(parts))
    return out


def page_values(html: Path) -> dict[str, object]:
    """``checks``: the checked cells' outputs in page order; ``evals``: (name, value) pairs;
    ``text``: the page's text; ``problems``: what could not be matched."""
    soup = BeautifulSoup(html.read_text(encoding="utf-8"), "html.parser")
    main = soup.find("main") or soup
    problems = []
    checks = []
    for cell in main.select("div.cell"):
        src = cell.select_one("div.cell_input")
        tagged = f"tag_{CHECK_TAG}" in cell.get("class", [])
        if tagged or (src is not None and "NBVAL_CHECK_OUTPUT" in src.get_text()):
            out = cell.select("div.cell_output")
            # its lines without the blank ones: a cell's printed lines may arrive in one stream
            # block or several (when the kernel flushed), which the page shows as blocks apart
            checks.append("\n".join(line for o in out for line in o.get_text().splitlines()
                                    if line.strip()))
    spans = [s for s in main.select("span.output") if s.find_parent("div", class_="cell") is None]
    values = [s.get_text() for s in spans]
    notebook = html.parent.parent.parent / "jupyter_execute" / "book" / (html.stem + ".ipynb")
    nb = json.loads(notebook.read_text(encoding="utf-8")) if notebook.is_file() else None
    names = eval_names(notebook) if nb else []
    if nb is None and (values or checks):
        problems.append(f"no executed notebook {notebook}")
    if len(names) != len(values):
        problems.append(f"{len(names)} {{eval}} roles in the notebook, {len(values)} values "
                        "in the page")
        names = names + [f"#{i}" for i in range(len(names), len(values))]
    return {"checks": checks, "nb_checks": notebook_checks(nb) if nb else [],
            "evals": list(zip(names, values)), "problems": problems,
            "text": main.get_text(" ")}


def compare(before: Path, after: Path, text: bool = False) -> list[str]:
    out: list[str] = []
    pages_b = {p.name for p in (before / "book").glob("*.html")}
    pages_a = {p.name for p in (after / "book").glob("*.html")}
    for name in sorted(pages_b ^ pages_a):
        out.append(f"{name}: only in {'before' if name in pages_b else 'after'}")
    n_checks = n_nb_checks = n_evals = 0
    for name in sorted(pages_b & pages_a):
        b, a = page_values(before / "book" / name), page_values(after / "book" / name)
        for side, v in (("before", b), ("after", a)):
            out += [f"{name} ({side}): {p}" for p in v["problems"]]
        if len(b["checks"]) != len(a["checks"]):
            out.append(f"{name}: {len(b['checks'])} checked cells before, {len(a['checks'])} after")
        for i, (x, y) in enumerate(zip(b["checks"], a["checks"])):
            n_checks += 1
            if x != y:
                diff = [f"    - {lx}\n    + {ly}" for lx, ly in zip(x.splitlines(), y.splitlines())
                        if lx != ly]
                out.append(f"{name}: checked cell {i + 1} differs"
                           + (" (numbers too)" if NUMBER.findall(x) != NUMBER.findall(y) else "")
                           + ":\n" + "\n".join(diff[:10]))
        if len(b["nb_checks"]) != len(a["nb_checks"]):
            out.append(f"{name}: {len(b['nb_checks'])} checked cells in the executed notebook "
                       f"before, {len(a['nb_checks'])} after")
        for i, (x, y) in enumerate(zip(b["nb_checks"], a["nb_checks"])):
            n_nb_checks += 1
            if x != y:
                out.append(f"{name}: checked cell {i + 1} of the executed notebook differs")
        skip = (lambda n: n not in A4_NOT_TIMINGS) if name.startswith(A4) else (lambda n: False)
        eb = [(n, v) for n, v in b["evals"] if not skip(n)]
        ea = [(n, v) for n, v in a["evals"] if not skip(n)]
        if [n for n, _ in eb] != [n for n, _ in ea]:
            out.append(f"{name}: the {{eval}} names differ: "
                       f"{sorted(set(n for n, _ in eb) ^ set(n for n, _ in ea))}")
        for (nb_, vb), (na, va) in zip(eb, ea):
            n_evals += 1
            if nb_ == na and vb != va:
                out.append(f"{name}: {{eval}}`{nb_}` {vb!r} before, {va!r} after")
        if text and not name.startswith(A4):
            xb, xa = NUMBER.findall(b["text"]), NUMBER.findall(a["text"])
            if xb != xa:
                k = next((i for i, (p, q) in enumerate(zip(xb, xa)) if p != q), min(len(xb), len(xa)))
                out.append(f"{name}: the page's text has other numbers from number {k + 1} on "
                           f"({len(xb)} before, {len(xa)} after): {xb[k:k + 5]} / {xa[k:k + 5]}")
    out.append(f"compared {n_checks} checked cells of the pages, {n_nb_checks} of the executed "
               f"notebooks beside them and {n_evals} {{eval}} values on "
               f"{len(pages_b & pages_a)} pages")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("before", type=Path, help="a built _build/html folder")
    ap.add_argument("after", type=Path, help="another built _build/html folder")
    ap.add_argument("--text", action="store_true",
                    help="compare the numbers of each page's whole text as well")
    args = ap.parse_args(argv)
    lines = compare(args.before, args.after, args.text)
    print("\n".join(lines))
    differ = len(lines) > 1
    print("differences found" if differ else "no difference")
    return 1 if differ else 0


if __name__ == "__main__":
    raise SystemExit(main())
