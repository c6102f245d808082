#!/usr/bin/env python3
"""Build the book: ``jupyter-book build . --all -W -n --keep-going``, with quiet kernels.

Usage:
    python tools/build_book.py                     # the whole book, into _build/html
    python tools/build_book.py book/05_sensitivity.ipynb [...]
                                                   # those chapters only, into
                                                   # _build/partial/05_sensitivity/_build/html

myst-nb executes every chapter in its own kernel while Sphinx reads it (``execute_notebooks:
inline`` in _config.yml), so the ``{eval}`` roles of the prose are evaluated against the state
of the kernel at that point of the chapter; nothing of an earlier build is reused. Warnings are
errors. The kernels read tools/ipython (``IPYTHONDIR``): their start-up log stays out of the
build's output. A partial build (for authoring one chapter) lists the intro and the chapters
given in a table of contents of its own; references to chapters left out are then reported.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def command(chapters=()) -> tuple[list[str], dict]:
    """The jupyter-book command line and its environment."""
    jb = str(Path(sys.executable).with_name("jupyter-book"))
    cmd = [jb, "build", str(ROOT), "--all", "-W", "-n", "--keep-going"]
    if chapters:
        out = ROOT / "_build" / "partial" / Path(chapters[0]).stem
        out.mkdir(parents=True, exist_ok=True)
        toc = out / "_toc.yml"
        files = "".join(f"  - file: {Path(c).with_suffix('').as_posix()}\n" for c in chapters)
        toc.write_text(f"format: jb-book\nroot: book/intro\nchapters:\n{files}", encoding="utf-8")
        cmd += ["--toc", str(toc), "--path-output", str(out)]
    env = dict(os.environ, IPYTHONDIR=str(ROOT / "tools" / "ipython"))
    return cmd, env


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("chapters", nargs="*", help="build only these chapters (paths in book/)")
    args = ap.parse_args(argv)
    paths = [(ROOT / c).resolve() for c in args.chapters]     # relative to the repository
    missing = [c for c, p in zip(args.chapters, paths) if not p.is_file()]
    if missing:
        ap.error(f"chapters must be files of the repository, not found: {', '.join(missing)}")
    cmd, env = command([p.relative_to(ROOT) for p in paths])
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, env=env)
    print(f"book built in {time.perf_counter() - t0:.1f} s" if r.returncode == 0
          else f"book build failed (status {r.returncode})", flush=True)
    return r.returncode


if __name__ == "__main__":
    raise SystemExit(main())
