#!/usr/bin/env python3
"""Build the book: Sphinx reads two chapters at a time, each executed in its own kernel.

Usage:
    python tools/build_book.py                     # the whole book, into _build/html
    python tools/build_book.py book/05_sensitivity.ipynb [...]
                                                   # those chapters only, into
                                                   # _build/partial/05_sensitivity/_build/html
    python tools/build_book.py --jobs 1            # one chapter at a time

The Sphinx configuration is the one jupyter-book makes of _config.yml and _toc.yml
(``jupyter-book config sphinx``, written to _build/sphinx/conf.py); ``sphinx-build -j 2`` then
builds from it, with every page read again (``-E``, ``-a``), warnings as errors (``-W -n
--keep-going``): ``jupyter-book build`` has no option for parallel reading. myst-nb executes
every chapter in its own kernel while Sphinx reads it (``execute_notebooks: inline``), so the
``{eval}`` roles of the prose are evaluated against the state of the kernel at that point of
the chapter; nothing of an earlier build is reused. The documents of ``read_alone`` in
_config.yml (Appendix A.4, which times code) are read first, alone, before the others are read
in parallel, in an order that lets the two readers end together (tools/sphinx_parallel_read.py). The kernels read tools/ipython (``IPYTHONDIR``): their
start-up log stays out of the build's output. A partial build (for authoring one chapter) lists
the intro and the chapters given in a table of contents of its own; references to chapters left
out are then reported.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent

#: Appended to the generated conf.py. Sphinx reads html_static_path relative to the folder of
#: conf.py (here _build/sphinx/), _config.yml gives it relative to the repository; and
#: jupyter-book puts the folders of ``local_extensions`` on sys.path itself, sphinx-build does not.
CONF_PATHS = """
# Added by tools/build_book.py: the repository's relative paths made absolute (Sphinx reads
# html_static_path relative to this file's folder), and the folders of _config.yml's
# local_extensions on sys.path (jupyter-book does that itself, sphinx-build does not).
import os as _os
import sys as _sys
_root = {root!r}
html_static_path = [_os.path.join(_root, p) for p in html_static_path]
_sys.path[:0] = [_os.path.join(_root, p) for p in {extension_paths!r}]
"""


def _executable(name: str) -> str:
    """The console script ``name`` of this Python's environment."""
    exe = Path(sys.executable).with_name(name)
    if not exe.is_file():
        raise SystemExit(f"{name} is not installed beside {sys.executable}: "
                         "pip install -r requirements.txt")
    return str(exe)


def sphinx_conf(out: Path, toc: Path) -> Path:
    """Write ``out``/sphinx/conf.py, the Sphinx configuration of _config.yml and ``toc`` as
    ``jupyter-book config sphinx`` makes it; return its folder."""
    conf_dir = out / "sphinx"
    conf_dir.mkdir(parents=True, exist_ok=True)
    # The command writes conf.py beside the configuration file it reads: a copy keeps the
    # repository root free of a conf.py that a later `jupyter-book build` would also read.
    config = conf_dir / "_config.yml"
    shutil.copyfile(ROOT / "_config.yml", config)
    r = subprocess.run([_executable("jupyter-book"), "config", "sphinx", str(ROOT),
                        "--config", str(config), "--toc", str(toc)],
                       cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"jupyter-book config sphinx failed (status {r.returncode}):\n"
                         f"{r.stdout}{r.stderr}")
    sphinx_yaml = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8")).get("sphinx")
    extension_paths = sorted(set(((sphinx_yaml or {}).get("local_extensions") or {}).values()))
    conf = conf_dir / "conf.py"
    conf.write_text(conf.read_text(encoding="utf-8")
                    + CONF_PATHS.format(root=str(ROOT), extension_paths=extension_paths),
                    encoding="utf-8")
    return conf_dir


def command(chapters=(), jobs: int = 2) -> tuple[list[str], dict]:
    """The sphinx-build command line and its environment (writes the configuration it reads)."""
    toc, out = ROOT / "_toc.yml", ROOT / "_build"
    if chapters:
        out = ROOT / "_build" / "partial" / Path(chapters[0]).stem / "_build"
        out.mkdir(parents=True, exist_ok=True)
        toc = out.parent / "_toc.yml"
        files = "".join(f"  - file: {Path(c).with_suffix('').as_posix()}\n" for c in chapters)
        toc.write_text(f"format: jb-book\nroot: book/intro\nchapters:\n{files}", encoding="utf-8")
    conf_dir = sphinx_conf(out, toc)
    cmd = [_executable("sphinx-build"), "-b", "html", "-c", str(conf_dir),
           "-d", str(out / ".doctrees"), "-E", "-a", "-W", "-n", "--keep-going",
           "-j", str(jobs), str(ROOT), str(out / "html")]
    env = dict(os.environ, IPYTHONDIR=str(ROOT / "tools" / "ipython"))
    return cmd, env


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("chapters", nargs="*", help="build only these chapters (paths in book/)")
    ap.add_argument("-j", "--jobs", type=int, default=2,
                    help="chapters read (and executed) at a time (default 2)")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error(f"--jobs must be at least 1, not {args.jobs}")
    paths = [(ROOT / c).resolve() for c in args.chapters]     # relative to the repository
    missing = [c for c, p in zip(args.chapters, paths) if not p.is_file()]
    if missing:
        ap.error(f"chapters must be files of the repository, not found: {', '.join(missing)}")
    t0 = time.perf_counter()
    cmd, env = command([p.relative_to(ROOT) for p in paths], args.jobs)
    r = subprocess.run(cmd, cwd=ROOT, env=env)
    print(f"book built in {time.perf_counter() - t0:.1f} s" if r.returncode == 0
          else f"book build failed (status {r.returncode})", flush=True)
    return r.returncode


if __name__ == "__main__":
    raise SystemExit(main())
