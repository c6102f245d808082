"""Order of the test run: the book build first, so that it runs beside the rest.

``python -m pytest`` runs on two pytest-xdist workers, a file at a time (``-n 2 --dist
loadfile`` in pyproject.toml): nbval executes each chapter of ``book/`` in a kernel of its own
(``--nbval-lax``), and ``tests/test_book.py`` builds the whole book with the README's command,
which executes every chapter once more (myst-nb evaluates the prose's {eval} roles in a live
kernel while the page is written, so the build cannot render from nbval's execution). The build
is the longest file of the run: it is collected first, so that one worker starts it while the
other takes the remaining files.
"""
from pathlib import Path


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=lambda item: Path(str(item.fspath)).name != "test_book.py")
