"""The prose of the book is Markdown; its computed numbers come from its own chapter's code.

A Markdown cell shows a computed value with the role {eval}`name` (myst-nb evaluates it in the
chapter's kernel while the page is built; jupyterlab-myst when the cell is run in JupyterLab).
Checked here without running anything: no code cell assembles prose (``Markdown(``), and every
name a Markdown cell inserts is bound at the top level of a code cell above it.
"""
import ast
import json
import re
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parent.parent / "book"
CHAPTERS = sorted(BOOK.glob("*.ipynb"))
#: {eval}`name`, as myst-nb's default eval_name_regex admits (a plain name).
EVAL = re.compile(r"\{eval\}`([^`]*)`")
NAME = re.compile(r"^[a-zA-Z_][a-zA-Z0-9_]*$")
#: Tags of a code cell that myst-nb drops before executing (a cell that computes values for the
#: prose is tagged remove-input and remove-output instead: it runs, and the page shows nothing).
REMOVED = {"remove-cell", "remove_cell"}


def bound_names(source: str) -> set[str]:
    """Names a code cell binds at its top level (assignments, imports, defs, for, with)."""
    lines = [ln for ln in source.splitlines() if not ln.lstrip().startswith(("%", "!"))]
    tree = ast.parse("\n".join(lines))
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names |= {(a.asname or a.name).split(".")[0] for a in node.names}
        else:
            for sub in ast.walk(node):
                if isinstance(sub, ast.Name) and isinstance(sub.ctx, ast.Store):
                    names.add(sub.id)
    return names


def unbound_insertions(cells) -> list[str]:
    """The problems of a notebook's insertions: names that are not plain names, or that no code
    cell above binds."""
    bound, problems = set(), []
    for k, cell in enumerate(cells):
        source = "".join(cell["source"])
        if cell["cell_type"] == "code":
            # myst-nb leaves a cell tagged remove-cell out of the page's execution altogether
            if not REMOVED.intersection(cell.get("metadata", {}).get("tags", [])):
                bound |= bound_names(source)
            continue
        for name in EVAL.findall(source):
            if not NAME.match(name):
                problems.append(f"cell {k}: {{eval}}`{name}` is not a plain name")
            elif name not in bound:
                problems.append(f"cell {k}: {{eval}}`{name}` is bound by no code cell above it")
    return problems


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_every_inserted_name_is_computed_above_it(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    assert not unbound_insertions(cells)


def test_the_insertion_check_finds_an_unbound_and_an_expression():
    cells = [{"cell_type": "code", "source": ["import numpy as np\n", "a_txt = f'{1:.2f}'\n"]},
             {"cell_type": "code", "source": ["c_txt = '3'"], "metadata": {"tags": ["remove-cell"]}},
             {"cell_type": "markdown",
              "source": ["{eval}`a_txt`, {eval}`b_txt`, {eval}`np.pi`, {eval}`c_txt`"]},
             {"cell_type": "code", "source": ["b_txt = '2'"]}]
    problems = unbound_insertions(cells)
    assert len(problems) == 3
    assert "b_txt` is bound by no code cell above" in problems[0]
    assert "np.pi` is not a plain name" in problems[1]
    assert "c_txt` is bound by no code cell above" in problems[2]


#: A code cell that assembles prose: IPython's Markdown display object, built from a string.
PROSE_IN_CODE = re.compile(r"\bMarkdown\(")


def prose_building_cells(cells) -> list[int]:
    return [k for k, c in enumerate(cells)
            if c["cell_type"] == "code" and PROSE_IN_CODE.search("".join(c["source"]))]


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_no_code_cell_builds_prose(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    assert not prose_building_cells(cells), "prose belongs in Markdown cells, see AUTHORING.md"


def test_the_prose_check_finds_a_markdown_display():
    cells = [{"cell_type": "code", "source": ["x = 1\n", "display(Markdown(f'x = {x}'))"]},
             {"cell_type": "markdown", "source": ["IPython's `Markdown(...)` is not used"]},
             {"cell_type": "code", "source": ["Markdown_table = 2"]}]
    assert prose_building_cells(cells) == [0]


#: Tags that keep a code cell's source off the page (it still runs: nbval and the build see it).
HIDDEN = {"remove-input", "remove_input", "remove-cell", "remove_cell"}


def string_building_shown(cells) -> list[str]:
    """The strings for the prose that a page shows being built: a code cell without a hiding
    tag that binds a name an {eval} role inserts to an f-string, a string literal, a
    conditional of strings or a string method call. Such code is scaffolding of the page, not
    its physics: it belongs in a cell tagged remove-input and remove-output (AUTHORING.md)."""
    inserted = {n for c in cells if c["cell_type"] == "markdown"
                for n in EVAL.findall("".join(c["source"]))}

    def stringy(node) -> bool:
        if isinstance(node, ast.JoinedStr) or (isinstance(node, ast.Constant)
                                               and isinstance(node.value, str)):
            return True
        if isinstance(node, ast.IfExp):
            return stringy(node.body) or stringy(node.orelse)
        if isinstance(node, ast.BinOp):
            return stringy(node.left) or stringy(node.right)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            return node.func.attr in {"join", "format", "replace", "upper", "lower",
                                      "capitalize"} and stringy(node.func.value)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            return node.func.id in {"str", "listed", "words"}
        return False

    out = []
    for k, cell in enumerate(cells):
        tags = set(cell.get("metadata", {}).get("tags", []))
        if cell["cell_type"] != "code" or HIDDEN & tags:
            continue
        src = "\n".join(ln for ln in "".join(cell["source"]).splitlines()
                        if not ln.lstrip().startswith(("%", "!")))
        for node in ast.parse(src).body:
            if isinstance(node, ast.Assign) and stringy(node.value):
                for t in node.targets:
                    if isinstance(t, ast.Name) and t.id in inserted:
                        out.append(f"cell {k}: {t.id}")
    return out


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_no_page_shows_the_strings_of_its_prose_being_built(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    shown = string_building_shown(cells)
    assert not shown, f"{path.name}: strings for the prose built in a shown cell: {shown}"


def test_the_string_building_check_sees_only_shown_prose_strings():
    cells = [{"cell_type": "code", "source": ["peak = 3.1\n", "peak_txt = f'{peak:.2f}'\n",
                                              "word = 'over' if peak > 3.5 else 'under'\n",
                                              "label = f'{peak}'"]},
             {"cell_type": "code", "source": ["hidden_txt = f'{1}'"],
              "metadata": {"tags": ["remove-input", "remove-output"]}},
             {"cell_type": "markdown",
              "source": ["{eval}`peak`, {eval}`peak_txt`, {eval}`word`, {eval}`hidden_txt`"]}]
    assert string_building_shown(cells) == ["cell 0: peak_txt", "cell 0: word"]
