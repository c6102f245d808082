"""Sphinx extension of the book's build: the chapters are read two at a time, A.4 alone.

With ``sphinx-build -j N`` Sphinx reads the documents in N processes at once, and myst-nb
executes each chapter while its page is read (``execute_notebooks: inline``), so N chapters'
kernels run side by side. This extension does three things for that:

1. **Declares sphinx-multitoc-numbering safe for parallel reading.** sphinx-external-toc 1.1
   loads it unconditionally in its own ``setup()`` (whatever ``use_multitoc_numbering`` says),
   and it declares nothing, so Sphinx would read the pages one by one (and, with ``-W``, fail
   on its warning "does not declare if it is safe for parallel reading"). Version 0.1.3, the one
   reviewed, does nothing while documents are read: it logs a line at ``builder-inited`` and
   replaces ``TocTreeCollector.assign_section_numbers``, which Sphinx calls in the main process
   after the readers' environments are merged (and which numbers nothing here: the table of
   contents is not numbered). The declaration is set on that version only; any other version
   is an error, to be reviewed again.
2. **Reads the documents of ``read_alone`` first, alone** (Appendix A.4, which times code):
   Sphinx's ``env-before-read-docs`` event is emitted in the main process before the parallel
   readers are forked; the handler reads those documents there and then (purged, cleared, then
   ``Builder.read_doc``, as a serial build reads one) and drops them from the list, so their
   kernel runs with no other chapter's kernel beside it, and the readers start after it ended.
3. **Orders the other documents so that the readers finish together.** Sphinx cuts the list
   into consecutive chunks (``sphinx.util.parallel.make_chunks``: 19 documents on 2 processes
   are 9 + 9 + 1) and reads each chunk in one process, a chunk at a time per process. The
   handler fills the first ``N`` chunks by the costs of ``read_cost`` (seconds of execution,
   the heaviest first into the least loaded chunk) and gives the later chunks, which start
   only when one of the first ends, the cheapest documents. The costs only order the reading;
   a stale figure makes the build slower, never different.

A ``read_alone`` name that is no document of the source folder is an error (a typo would
silently put the chapter back into the parallel read); a document that the table of contents of
this build leaves out (a partial build of one chapter) is skipped.
"""
from __future__ import annotations

import gc
import time
from pathlib import Path

from sphinx.errors import ConfigError, ExtensionError
from sphinx.util import logging
from sphinx.util.parallel import make_chunks

logger = logging.getLogger(__name__)

#: The versions of sphinx-multitoc-numbering whose code was read and found to do nothing
#: while documents are read (see the module's docstring).
MULTITOC_REVIEWED = {"0.1.3"}


def declare_multitoc_read_safe(app) -> None:
    ext = app.extensions.get("sphinx_multitoc_numbering")
    if ext is None or ext.parallel_read_safe is not None:
        return
    version = getattr(ext.module, "__version__", None)
    if version not in MULTITOC_REVIEWED:
        raise ExtensionError(
            f"sphinx-multitoc-numbering {version} is loaded (by sphinx-external-toc); only "
            f"{', '.join(sorted(MULTITOC_REVIEWED))} was reviewed for parallel reading: review "
            "it and add its version to tools/sphinx_parallel_read.py, or build with --jobs 1")
    ext.parallel_read_safe = True


def balanced_order(docnames: list[str], cost: dict[str, float], nproc: int) -> list[str]:
    """``docnames`` reordered so that Sphinx's first ``nproc`` chunks carry equal costs."""
    if nproc < 2 or len(docnames) < 2:
        return list(docnames)
    sizes = [len(c) for c in make_chunks(docnames, nproc)]
    by_cost = sorted(docnames, key=lambda d: (-cost.get(d, 0.0), d))
    first = sizes[:nproc]
    n_first = sum(first)
    # the cheapest documents go to the chunks read last, in their sorted order
    heavy, light = by_cost[:n_first], sorted(by_cost[n_first:])
    chunks: list[list[str]] = [[] for _ in first]
    load = [0.0] * len(first)
    for d in heavy:
        i = min((i for i in range(len(first)) if len(chunks[i]) < first[i]),
                key=lambda i: (load[i], i))
        chunks[i].append(d)
        load[i] += cost.get(d, 0.0)
    return [d for c in chunks for d in sorted(c)] + light


def before_read(app, env, docnames: list[str]) -> None:
    """Read the ``read_alone`` documents among ``docnames`` now, drop them from the list, and
    order the rest for the parallel readers."""
    wanted = list(app.config.read_alone)
    not_files = [d for d in wanted if d not in env.found_docs
                 and not any(Path(app.srcdir, d + s).is_file() for s in app.config.source_suffix)]
    if not_files:
        raise ConfigError(f"read_alone names {', '.join(not_files)}: no such document in "
                          f"{app.srcdir} (a docname: the path from the source folder without "
                          "its suffix, e.g. book/a4_performance)")
    for docname in [d for d in wanted if d in docnames]:
        docnames.remove(docname)
        logger.info(f"reading {docname} alone, before the other documents")
        t0 = time.perf_counter()
        app.events.emit("env-purge-doc", env, docname)
        env.clear_doc(docname)
        app.builder.read_doc(docname)
        logger.info(f"read {docname} alone in {time.perf_counter() - t0:.1f} s")
    # The readers are forked from this process: collect what the finished kernel client left
    # (its ZMQ sockets) before the fork, so that no child inherits and later closes them. A
    # precaution: one build printed "ZMQError: Socket operation on non-socket" (2026-12-25),
    # whose source was not found; a socket inherited across the fork is a guess.
    gc.collect()
    if app.parallel > 1:
        docnames[:] = balanced_order(docnames, dict(app.config.read_cost), app.parallel)


def setup(app):
    app.add_config_value("read_alone", [], "env", [list])
    app.add_config_value("read_cost", {}, "", [dict])
    app.connect("env-before-read-docs", before_read)
    # sphinx-external-toc loads sphinx-multitoc-numbering in its own setup(), which may run
    # before or after this one; at builder-inited every extension of conf.py is loaded
    app.connect("builder-inited", declare_multitoc_read_safe)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
