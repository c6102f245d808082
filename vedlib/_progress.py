"""A progress bar for long sweeps: an ipywidgets bar in a notebook, a text bar on a terminal.

No dependency beyond what the book already needs (ipywidgets). The bar is driven from the thread
that collects results, never from the workers.
"""
from __future__ import annotations

import sys
import time

from . import _checks

__all__ = ["Progress", "in_notebook"]


def in_notebook() -> bool:
    """True in a Jupyter kernel (where a widget can be shown), False on a terminal or in a script."""
    shell = sys.modules.get("IPython")
    if shell is None:
        return False
    try:
        ip = shell.get_ipython()
    except AttributeError:          # pragma: no cover - a stub IPython module
        return False
    return ip is not None and type(ip).__name__ == "ZMQInteractiveShell"


class Progress:
    """``n`` of ``total`` done, with the elapsed time; ``update()`` after each finished task.

    Parameters
    ----------
    total : int
        Number of tasks, >= 1.
    label : str
        Shown before the bar.
    stream : file-like, optional
        Text output on a terminal (default ``sys.stderr``).
    widget : bool, optional
        Force the notebook widget (True) or the text bar (False); default: widget in a notebook.
    """

    WIDTH = 30

    def __init__(self, total: int, label: str = "", stream=None, widget: bool | None = None):
        self.total, self.n, self.label = _checks.count("total", total), 0, label
        self._t0 = time.perf_counter()
        self._stream = sys.stderr if stream is None else stream
        self._bar = None
        isatty = getattr(self._stream, "isatty", None)
        self._tty = bool(isatty()) if callable(isatty) else False
        self._shown = -1                     # last tenth written when not on a terminal
        if in_notebook() if widget is None else widget:
            import ipywidgets as w
            from IPython.display import display
            self._bar = w.IntProgress(value=0, min=0, max=total, description=label)
            self._text = w.Label(self._status())
            display(w.HBox([self._bar, self._text]))
        else:
            self._write()

    def _status(self) -> str:
        return f"{self.n}/{self.total}  {time.perf_counter() - self._t0:.1f} s"

    def _write(self, end: str = "") -> None:
        k = self.WIDTH * self.n // self.total
        head = f"{self.label} " if self.label else ""
        text = f"{head}[{'#' * k:<{self.WIDTH}}] {self._status()}"
        if self._tty:                        # redraw in place
            self._stream.write(f"\r{text}{end}")
        else:                                # a log: one line per tenth done
            tenth = 10 * self.n // self.total
            if tenth == self._shown:
                return
            self._stream.write(text + "\n")
            self._shown = tenth
        self._stream.flush()

    def update(self, k: int = 1) -> None:
        """Count ``k`` more tasks done."""
        self.n = min(self.total, self.n + k)
        if self._bar is not None:
            self._bar.value = self.n
            self._text.value = self._status()
        else:
            self._write()

    def close(self) -> None:
        """End the bar (a newline on a terminal)."""
        if self._bar is not None:
            self._bar.bar_style = "success" if self.n == self.total else "warning"
            self._text.value = self._status()
        else:
            self._write("\n")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
