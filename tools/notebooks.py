"""The chapters of the book executed once, two at a time, and rendered from that one execution.

Used by ``tools/build_book.py`` (the README's book command) and by the test run (``conftest.py``:
nbval compares the outputs of this execution with the stored ones, and the book test renders the
same executed notebooks). Nothing is cached between runs: every call executes against the
installed vedlib, so no page can show outputs of an older library.

* `chapters()`: the notebooks of ``_toc.yml``, in its order.
* `execute(paths, workers)`: each notebook executed by nbclient in its own kernel (a Python
  kernel of this interpreter, the working directory ``book/``), ``workers`` at a time (a
  notebook that times code, marked ``execute_alone``, afterwards on its own); returns the
  executed notebooks or, for a notebook that raised, an `ExecutionFailure`.
* `build(executed)`: ``jupyter-book build . --all -W -n --keep-going`` with the configuration of
  ``_config.yml`` except that myst-nb reads the outputs from a fresh execution cache holding
  ``executed`` (``execute_notebooks: cache``) instead of executing the notebooks again.
"""
from __future__ import annotations

import copy
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parent.parent
BUILD = ROOT / "_build"
CACHE = BUILD / ".jupyter_cache"
#: The configuration of the build from the cache (generated from _config.yml at each build).
CONFIG = BUILD / "_config.executed.yml"
#: Cell timeout [s], as `execute.timeout` of _config.yml.
TIMEOUT = 600


@dataclass(frozen=True)
class ExecutionFailure:
    """A notebook whose execution stopped: the code cell (index among code cells) that raised,
    its traceback as text, and the notebook as far as it ran."""

    path: Path
    cell: int
    traceback: str
    notebook: object = None

    def __str__(self):
        return f"{self.path.name}, code cell {self.cell}: {self.traceback}"


def chapters() -> list[Path]:
    """The notebooks listed in ``_toc.yml``, in its order."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text(encoding="utf-8"))
    files = []

    def walk(entries):
        for e in entries:
            if "file" in e:
                files.append(e["file"])
            walk(e.get("sections", []))
            walk(e.get("chapters", []))

    walk(toc.get("parts", []))
    return [ROOT / f"{f}.ipynb" for f in files if (ROOT / f"{f}.ipynb").exists()]


def _current_env_kernel():
    """A kernel manager for a Python kernel of this interpreter (as nbval's
    ``--nbval-current-env``), whatever ``python3`` kernelspec another environment installed."""
    import ipykernel.kernelspec
    from jupyter_client import KernelManager
    from jupyter_client.kernelspec import KernelSpecManager

    class CurrentEnv(KernelSpecManager):
        def get_kernel_spec(self, kernel_name):
            return self.kernel_spec_class(resource_dir=ipykernel.kernelspec.RESOURCES,
                                          **ipykernel.kernelspec.get_kernel_dict())

    return KernelManager(kernel_name="python3", kernel_spec_manager=CurrentEnv())


def _execute_one(path: Path):
    """(executed notebook or ExecutionFailure, wall time [s])."""
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    source = nbformat.read(path, as_version=4)
    nb = copy.deepcopy(source)
    client = NotebookClient(nb, km=_current_env_kernel(), timeout=TIMEOUT, allow_errors=False,
                            store_widget_state=True, record_timing=False,
                            resources={"metadata": {"path": str(path.parent)}})
    t0 = time.perf_counter()
    try:
        client.execute()
    except CellExecutionError as exc:
        code = [c for c in nb.cells if c.cell_type == "code"]
        failed = next((i for i, c in enumerate(code)
                       if any(o.get("output_type") == "error" for o in c.get("outputs", []))),
                      len(code) - 1)
        return ExecutionFailure(path, failed, str(exc), nb), time.perf_counter() - t0
    # the cache matches a notebook by its code and metadata: keep the source's, outputs aside
    for cell, original in zip(nb.cells, source.cells):
        cell.metadata = copy.deepcopy(original.metadata)
    if "kernelspec" in source.metadata:
        nb.metadata["kernelspec"] = copy.deepcopy(source.metadata["kernelspec"])
    return nb, time.perf_counter() - t0


def runs_alone(path: Path) -> bool:
    """The notebook asks to be executed with no other notebook running (notebook metadata
    ``vedlib: {execute_alone: true}``): a page that times code, whose timings another kernel
    running beside it would distort."""
    meta = nbformat.read(path, as_version=4).metadata
    return bool(meta.get("vedlib", {}).get("execute_alone", False))


def execute(paths, workers: int = 2, log=None) -> dict:
    """Execute ``paths`` (notebooks), ``workers`` at a time, started in the order given; those
    that `runs_alone` afterwards, one by one, with nothing else running.

    Returns {path: executed NotebookNode or ExecutionFailure}; ``log(text)`` is called once per
    notebook with its wall time.
    """
    paths = [Path(p).resolve() for p in paths]
    alone = [p for p in paths if runs_alone(p)]
    done = {}

    def one(p):
        done[p], seconds = _execute_one(p)
        if log is not None:
            state = "FAILED" if isinstance(done[p], ExecutionFailure) else "executed"
            log(f"{state} {p.relative_to(ROOT)} in {seconds:.1f} s")

    with ThreadPoolExecutor(max_workers=max(1, int(workers))) as pool:
        list(pool.map(one, [p for p in paths if p not in alone]))
    for p in alone:
        one(p)
    return {p: done[p] for p in paths}


def fill_cache(executed: dict) -> Path:
    """A fresh jupyter-cache at `CACHE` holding the executed notebooks (failures left out)."""
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    shutil.rmtree(CACHE, ignore_errors=True)
    cache = get_cache(str(CACHE))
    for path, nb in executed.items():
        if isinstance(nb, ExecutionFailure):
            continue
        cache.cache_notebook_bundle(CacheBundleIn(nb, str(path)), check_validity=False,
                                    overwrite=True)
    return CACHE


def build_config() -> Path:
    """`CONFIG`: _config.yml with myst-nb reading outputs from `CACHE`."""
    config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    config.setdefault("execute", {})
    config["execute"]["execute_notebooks"] = "cache"
    config["execute"]["cache"] = str(CACHE)
    BUILD.mkdir(exist_ok=True)
    CONFIG.write_text("# generated by tools/notebooks.py from _config.yml: do not edit\n"
                      + yaml.safe_dump(config, sort_keys=False, allow_unicode=True),
                      encoding="utf-8")
    return CONFIG


def build(executed: dict, capture: bool = False) -> subprocess.CompletedProcess:
    """Render the book from ``executed`` (every chapter must be there and have run)."""
    failed = [str(nb) for nb in executed.values() if isinstance(nb, ExecutionFailure)]
    missing = [p for p in chapters() if p not in executed]
    if failed or missing:
        raise RuntimeError("the book needs every chapter executed without error; "
                           + "; ".join(failed + [f"{p.name} not executed" for p in missing]))
    fill_cache(executed)
    jb = str(Path(sys.executable).with_name("jupyter-book"))
    cmd = [jb, "build", str(ROOT), "--config", str(build_config()), "--all", "-W", "-n",
           "--keep-going"]
    return subprocess.run(cmd, cwd=ROOT, capture_output=capture, text=True, timeout=1200)
