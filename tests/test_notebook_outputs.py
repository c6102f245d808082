"""The outputs of the chapters are clean: no stderr block, no path of the machine that ran them.

A warning printed while a chapter ran (e.g. a RuntimeWarning of numpy) would show on the page; fix its cause
in vedlib. Absolute paths would tie the book to one machine. Checked here on the stored outputs (those of
the cells tagged ``nbval-check-output``), and by tests/test_book.py on every output of the book build
(`dirty_outputs`).
"""
import json
import re
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parent.parent / "book"
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))
PATH = re.compile(r"(/work/|/root/|/home/|/tmp/|/Users/|[A-Z]:\\\\)")


def dirty_outputs(cells) -> list[str]:
    """stderr blocks, errors and machine paths among the outputs of ``cells``."""
    bad = []
    for i, c in enumerate(cells):
        for o in c.get("outputs", []):
            if o.get("output_type") == "stream" and o.get("name") == "stderr":
                bad.append(f"cell {i}: stderr {''.join(o['text'])[:120]!r}")
            if o.get("output_type") == "error":
                bad.append(f"cell {i}: error {o.get('ename')}")
            data = o.get("data", {})
            texts = [o.get("text", "")] + [data.get(k, "") for k in ("text/plain", "text/markdown",
                                                                    "text/html")]
            m = PATH.search(json.dumps(texts))        # images are left out: base64 holds slashes
            if m:
                bad.append(f"cell {i}: path {m.group(0)!r}")
    return bad


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=lambda p: p.name)
def test_no_stderr_and_no_machine_paths(nb):
    assert not dirty_outputs(json.loads(nb.read_text(encoding="utf-8"))["cells"])


def test_the_output_check_finds_stderr_and_a_path():
    cells = [{"outputs": [{"output_type": "stream", "name": "stderr", "text": "RuntimeWarning"}]},
             {"outputs": [{"output_type": "stream", "name": "stdout", "text": "/work/x.toml"}]},
             {"outputs": [{"output_type": "stream", "name": "stdout", "text": "3.50 m/s^2"}]}]
    assert len(dirty_outputs(cells)) == 2


def test_the_notebooks_are_the_chapters_of_the_table_of_contents():
    """Every chapter of _toc.yml is a notebook these tests see, and every notebook is a chapter
    (so that no chapter escapes the checks of tests/ by its name or place)."""
    import yaml
    toc = yaml.safe_load((BOOK.parent / "_toc.yml").read_text(encoding="utf-8"))

    def files(node):
        if isinstance(node, dict):
            if "file" in node:
                yield node["file"]
            for v in node.values():
                yield from files(v)
        elif isinstance(node, list):
            for v in node:
                yield from files(v)

    chapters = set(files(toc))          # the root (book/intro) is Markdown, not a chapter
    assert chapters == {f"book/{p.stem}" for p in NOTEBOOKS}
    assert len(chapters) >= 15


#: A replacement field left in computed prose: a plain string where an f-string was meant
#: ("{saved_list or 'none'}"); LaTeX groups ("m_{b}", "\text{(3)}") do not match.
FIELD = re.compile(r"\{[A-Za-z_][A-Za-z0-9_]*(\(|\[|\.|:| or | if |!)")
#: Math in a Markdown cell, where braces are TeX groups ("\frac{G(E_D)}{...}").
MATH = re.compile(r"\$\$.*?\$\$|\$[^$]*\$|```\{math\}.*?```", re.DOTALL)


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=lambda p: p.name)
def test_prose_has_no_unformatted_field(nb):
    """Neither a Markdown cell nor a Markdown output holds an f-string's field: prose shows a
    computed value with {eval}`name`, never with "{name:.2f}"."""
    cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
    texts = [(i, MATH.sub("", "".join(c["source"]))) for i, c in enumerate(cells)
             if c["cell_type"] == "markdown"]
    texts += [(i, "".join(o.get("data", {}).get("text/markdown", "")))
              for i, c in enumerate(cells) for o in c.get("outputs", [])]
    bad = [f"cell {i}: {m.group(0)!r}" for i, t in texts for m in [FIELD.search(t)] if m]
    assert not bad, "\n".join(bad)


def test_the_field_check_finds_a_plain_string():
    assert FIELD.search("decks saved ({saved_list or 'none'}) needed")
    assert FIELD.search("peak {p.peak:.2f}") and not FIELD.search(r"$m_{b}$, \text{(15)}")
    assert not FIELD.search("the peak {eval}`peak_txt` m/s², ```{solution-start} ex-5-a")
    assert not FIELD.search(MATH.sub("", r"$\frac{G(E_D)}{2}$ and $$\frac{G(x)}{y}$$"))
