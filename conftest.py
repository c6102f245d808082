"""Order of the test run: the book build first, then the chapters, the longest first, then the
unit tests, so that the two workers end together.

``python -m pytest`` runs on two pytest-xdist workers, a file at a time (``-n 2 --dist
loadfile`` in pyproject.toml): nbval executes each chapter of ``book/`` in a kernel of its own
(``--nbval-lax``), and ``tests/test_book.py`` builds the whole book with the README's command,
which executes every chapter once more (myst-nb evaluates the prose's {eval} roles in a live
kernel while the page is written, so the build cannot render from nbval's execution) and reads
two chapters at a time. The build is the longest file of the run: it is collected first, so that
one worker starts it at once while the other takes the remaining files, and the build's two
readers and that worker share the two cores. The chapters follow, the longest first (their
``read_cost`` in _config.yml, the seconds the build's reading order uses), and then the unit
tests, many short files that fill the end of the run. xdist would otherwise send the files with
the most tests first (``--no-loadscope-reorder`` in pyproject.toml keeps this order), which left
the build, a file of 9 tests, to start last.
"""
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent


def _chapter_costs() -> dict[str, float]:
    config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    costs = ((config.get("sphinx") or {}).get("config") or {}).get("read_cost") or {}
    return {Path(doc).name: float(s) for doc, s in costs.items()}


def pytest_collection_modifyitems(session, config, items):
    costs = _chapter_costs()

    def key(item):
        path = Path(str(item.fspath))
        if path.name == "test_book.py":
            return (0, 0.0)
        if path.suffix == ".ipynb":
            return (1, -costs.get(path.stem, 0.0))
        return (2, 0.0)

    items.sort(key=key)     # stable: the tests of a file keep their order
