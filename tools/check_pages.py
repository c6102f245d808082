#!/usr/bin/env python3
"""Check the built HTML book in a headless Chromium.

Usage:
    python tools/check_pages.py [_build/html] [--chromium PATH] [--screenshots DIR]
                                [--no-screenshots]

Serves the build directory on 127.0.0.1 (``http.server`` in a thread) and opens every page
in the Debian Chromium through Playwright, which runs the functions of
``tools/page_checks.js`` in it. A page fails for

* a broken image (``naturalWidth == 0`` once loading has finished),
* a widget view not rendered by the widget manager, widget views without the widget state,
  a widget shown as its text repr,
* a ``.math`` element left without ``mjx-container`` by MathJax, or an ``mjx-merror``,
* any request to a host other than localhost (blocked, never sent), a local request
  answered with an HTTP error or failing, a JavaScript exception, a console error,
* a reference in its HTML (``<script src>``, ``<link href>``, ``<img src>``, styles)
  outside the site (and the CSS files under ``_static`` may not ``@import`` or ``url()``
  one either),
* a heading, sidebar or table-of-contents entry with two numbers ("5. 5 Sensitivity"),
* a display equation wider than its text column at 1280 px, or at 800 px unless it
  scrolls within its own box,
* a frame slider (``vedlib.interactive.frame_slider``) whose image does not change when
  an arrow key is pressed on it,
* an exercise (sphinx-exercise) without a solution on the page pointing to it,
* a stderr output block (``.output.stderr``),
* unrendered MyST source in its text: ``{eval}``, ``{glue``, ``:label:``, ```` ```{ ````.

A screenshot of each page at 1280 px is kept under ``_build/screenshots/`` (beside the build
directory; ``--screenshots DIR`` elsewhere, ``--no-screenshots`` for none). Prints one line
per page and exits non-zero if anything failed.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import os
import re
import shutil
import sys
import threading
from pathlib import Path
from urllib.parse import urljoin, urlsplit

from playwright.sync_api import Error as PlaywrightError, sync_playwright

PAGE_CHECKS_JS = Path(__file__).with_name("page_checks.js")
LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1"}
NETWORK_SCHEMES = {"http", "https", "ws", "wss", "ftp"}
SKIP_DIRS = {"_static", "_sources", "_images"}
CHECK_TIMEOUT_MS = 30000     # for images, MathJax and widgets of one page
NARROW_WIDTH = 800           # [px] the narrow screen of the math check (the desktop one: 1280)
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync",
                  # No name outside the loopback resolves, should a request escape page.route.
                  "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1"]

# --------------------------------------------------------------------------- judgements

_NUMBER = r"(?:[A-Z]\.)?\d+(?:\.\d+)*"    # 5, 6.3, A.1
_DOUBLE_NUMBER = re.compile(rf"^\s*{_NUMBER}\.?\s+{_NUMBER}\.?(?=\s|$)")
_MYST_SOURCE = re.compile(r"\{eval\}|\{glue|:label:|```\{")


def doubled_numbers(texts: list[str]) -> list[str]:
    """The texts (headings, TOC entries) that start with two section numbers: "5. 5 Sensitivity"
    and "6.8. 6.3 Temperature range" are doubled; "6.3 Temperature range", "3 2-DOF model" not."""
    return sorted({t for t in texts if _DOUBLE_NUMBER.match(t)})


def unsolved_exercises(exercises: list[str], solutions: list[dict]) -> list[str]:
    """Exercise ids without a solution on the page that points to them (``href="#id"``)
    and holds some content."""
    solved = {(s.get("target") or "").split("#")[-1] for s in solutions if s.get("content", 0) > 0}
    return [e for e in exercises if e not in solved]


def wide_equations(maths: list[dict], narrow: bool) -> list[dict]:
    """Display equations wider than their column (tolerance 1 px): all of them at the
    desktop width; at a narrow width only those that do not scroll in their own box."""
    return [m for m in maths if m["over"] > 1 and (not narrow or m["how"] != "scrolls")]


def myst_source(text: str) -> list[str]:
    """Unrendered MyST roles and directives in a page's text, each with some context."""
    return sorted({text[max(m.start() - 20, 0):m.end() + 20] for m in _MYST_SOURCE.finditer(text)})


def judge_page(info: dict) -> list[str]:
    """The problems in what the page functions and the browser's events told of one page."""
    problems, text = [], info["text"]
    if info["broken_images"]:
        problems.append("broken images: " + ", ".join(map(str, info["broken_images"])))
    errors = info["math_error_text"]
    if info["math"] and (info["math_typeset"] < info["math"] or errors):
        why = ("MathJax not loaded" if not info["mathjax_loaded"] else info["mathjax_error"]
               or f"{len(errors)} mjx-merror: " + "; ".join(errors))
        problems.append(f"math typeset {info['math_typeset']}/{info['math']} ({why})")
    if info["widget_views"] and not info["widget_state"]:
        problems.append("widget views without widget state")
    if info["widgets_rendered"] < info["widget_views"]:
        problems.append(f"widgets rendered {info['widgets_rendered']}/{info['widget_views']}")
    if info["widget_as_text"]:
        problems.append(f"{info['widget_as_text']} widget(s) shown as text repr")
    if doubled := doubled_numbers(text["headings"] + text["nav"]):
        problems.append("headings with two numbers: " + "; ".join(map(repr, doubled)))
    for key, width, narrow in (("math_1280", 1280, False), ("math_narrow", NARROW_WIDTH, True)):
        if wide := wide_equations(info[key], narrow):
            problems.append(f"display math wider than its column at {width} px: " + "; ".join(
                f"{m['tex']!r} {m['width']} px in {m['column']} px ({m['how']})" for m in wide))
    if dead := [x for x in info["sliders"] if not x["switched"]]:
        problems.append(f"{len(dead)} frame slider(s) do not switch their image: " + "; ".join(
            f"slider {x['index']} ({x['how']}, {x['frames_before']} -> {x['frames_after']} "
            f"images shown)" for x in dead))
    if unsolved := unsolved_exercises(text["exercises"], text["solutions"]):
        problems.append("exercises without a solution: " + ", ".join(unsolved))
    if text["stderr"]:
        problems.append(f"{len(text['stderr'])} stderr output block(s): "
                        + "; ".join(map(repr, text["stderr"])))
    if myst := myst_source(text["body"]):
        problems.append("unrendered MyST source: " + "; ".join(map(repr, myst)))
    for key, what in (("external", "non-localhost requests (blocked)"),
                      ("load_errors", "local load errors"), ("exceptions", "JS exceptions"),
                      ("console_errors", "console errors")):
        if info[key]:
            problems.append(f"{what}: " + "; ".join(dict.fromkeys(info[key])))   # each once
    return problems


# --------------------------------------------------------------------------- static scan

def css_urls(text: str) -> list[str]:
    """URLs referenced by @import and url() in CSS text (comments stripped)."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    urls = re.findall(r"url\(\s*['\"]?([^'\")]+)['\"]?\s*\)", text)
    urls += re.findall(r"@import\s+['\"]([^'\"]+)['\"]", text)
    return [u.strip() for u in urls]


def is_external(url: str) -> bool:
    """Whether a reference or request (absolute or relative) would leave the site."""
    url = url.strip()
    parts = urlsplit(url)
    return url.startswith("//") or (parts.scheme.lower() in NETWORK_SCHEMES
                                    and (parts.hostname or "") not in LOCAL_HOSTS)


def scan_css(build: Path) -> list[str]:
    """The external references of the CSS files under _static."""
    problems = []
    for css in sorted((build / "_static").rglob("*.css")):
        urls = css_urls(css.read_text(encoding="utf-8", errors="replace"))
        problems += [f"{css.relative_to(build)}: {url}" for url in urls if is_external(url)]
    return problems


# --------------------------------------------------------------------------- in the browser

def check_page(page, url: str, screenshot: Path | None) -> dict:
    """Load a page, record its requests, errors and console, and run the page checks on it."""
    info = {"requests": 0, "external": [], "load_errors": [], "exceptions": [],
            "console_errors": []}

    def route(r):
        info["requests"] += 1
        if is_external(r.request.url):
            info["external"].append(r.request.url)
            r.abort("blockedbyclient")
        else:
            r.continue_()

    def on_websocket(ws):   # not routed: only recorded (and its host does not resolve)
        if is_external(ws.url):
            info["external"].append(ws.url)

    def on_response(resp):
        if resp.status >= 400 and not urlsplit(resp.url).path.endswith("/favicon.ico"):
            info["load_errors"].append(f"{resp.status} {resp.url}")

    def on_failed(req):     # net::ERR_ABORTED: cancelled by the page, not an error
        if not is_external(req.url) and "ERR_ABORTED" not in (req.failure or ""):
            info["load_errors"].append(f"{req.failure} {req.url}")

    def on_error(err):
        at = re.search(r"https?://[^/\s]+(/[^\s:)]*):(\d+)", err.stack or "")
        info["exceptions"].append(f"{err.name}: {err.message}".splitlines()[0]
                                  + (f" (at {at[1]}:{at[2]})" if at else ""))

    def on_console(msg):    # failed loads are reported as requests, not as console errors
        if msg.type == "error" and not msg.text.startswith("Failed to load resource"):
            info["console_errors"].append(msg.text[:200])

    page.route("**/*", route)
    page.on("websocket", on_websocket)
    page.on("response", on_response)
    page.on("requestfailed", on_failed)
    page.on("pageerror", on_error)
    page.on("console", on_console)
    page.goto(url, wait_until="load", timeout=60000)
    info.update(page.evaluate("t => pageChecks.checkLoaded(t)", CHECK_TIMEOUT_MS))
    page.wait_for_timeout(500)     # late requests: fonts, lazily loaded MathJax parts
    info["text"] = page.evaluate("pageChecks.pageText()")
    info["math_1280"] = page.evaluate("pageChecks.mathWidths()")
    if screenshot is not None:
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=screenshot, full_page=True)
    info["sliders"] = [move_slider(page, s) for s in page.evaluate("pageChecks.frameSliders()")]
    page.set_viewport_size({"width": NARROW_WIDTH, "height": 1000})
    page.wait_for_timeout(500)
    info["math_narrow"] = page.evaluate("pageChecks.mathWidths()")
    return info


def check_file(page, html: str, url: str, build: Path, screenshot: Path | None):
    """The problems of one HTML file of the site, and the summary of its checks. A redirect
    (meta refresh) is not loaded: its target must exist."""
    static = page.evaluate("html => pageChecks.htmlRefs(html)", html)
    refs = static["refs"] + [(what, u) for what, css in static["styles"] for u in css_urls(css)]
    problems = []
    if external := [f"{what} {u}" for what, u in refs if is_external(u)]:
        problems.append("external references: " + "; ".join(external))
    if (refresh := static["refresh"]) is not None:
        target = build / urlsplit(urljoin(url, refresh)).path.lstrip("/")
        if is_external(refresh) or not target.is_file():
            problems.append(f"redirect to missing {refresh}")
        return problems, f"redirect -> {refresh}"
    try:
        info = check_page(page, url, screenshot)
    except PlaywrightError as exc:      # no load event, a page function failed...
        return problems + [str(exc).splitlines()[0]], "not checked"
    return problems + judge_page(info), summary(info)


def move_slider(page, slider: dict) -> dict:
    """Press an arrow key on a frame slider: the frame shown must change (within 3 s)."""
    k, before = slider["index"], slider["shown"]
    if slider["key"]:
        page.locator(f'[data-check-press="{k}"]').press(slider["key"])
    after = page.evaluate("([k, before]) => pageChecks.framesAfter(k, before)", [k, before])
    how = f"{slider['key']} on {slider['target']}" if slider["key"] else slider["target"]
    return {"index": k, "how": how,
            "frames_before": len(before), "frames_after": len(after),
            "switched": len(before) == len(after) == 1 and after != before}


def summary(info: dict) -> str:
    return (f"img {info['images'] - len(info['broken_images'])}/{info['images']}"
            f"  math {info['math_typeset']}/{info['math']}"
            f"  widgets {info['widgets_rendered']}/{info['widget_views']}"
            f"  sliders {sum(x['switched'] for x in info['sliders'])}/{len(info['sliders'])}"
            f"  exercises {len(info['text']['exercises'])}"
            f"  requests {info['requests']} local, {len(info['external'])} external")


# --------------------------------------------------------------------------- main

class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build", nargs="?", default="_build/html", help="built HTML directory")
    ap.add_argument("--chromium", help="Chromium binary (default: chromium on PATH)")
    ap.add_argument("--screenshots", type=Path, help="save a PNG of each page in this directory "
                    "(default: screenshots/ beside the build directory, i.e. _build/screenshots)")
    ap.add_argument("--no-screenshots", action="store_true", help="save no screenshot")
    args = ap.parse_args(argv)

    build = Path(args.build).resolve()
    shots = None if args.no_screenshots else args.screenshots or build.parent / "screenshots"
    pages = sorted(p for p in build.rglob("*.html")
                   if not set(p.relative_to(build).parts[:-1]) & SKIP_DIRS)
    if not pages:
        print(f"check_pages: no HTML pages in {build}", file=sys.stderr)
        return 2
    chromium = shutil.which(args.chromium or os.environ.get("CHROMIUM") or "chromium")
    if chromium is None:
        sys.exit("check_pages: Chromium not found (apt-get install -y chromium)")

    if css_problems := scan_css(build):
        print(f"FAIL  _static/**/*.css: external references: {'; '.join(css_problems)}")
    else:
        n_css = len(list((build / "_static").rglob("*.css")))
        print(f"ok    _static/**/*.css: {n_css} files, no external @import or url()")

    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(_QuietHandler, directory=str(build)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    passed = failed = 0
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_FLAGS)
        context = browser.new_context(viewport={"width": 1280, "height": 1000})
        context.add_init_script(path=PAGE_CHECKS_JS)
        for path in pages:
            rel = path.relative_to(build).as_posix()
            shot = (shots / rel).with_suffix(".png") if shots else None
            html = path.read_text(encoding="utf-8", errors="replace")
            page = context.new_page()     # on about:blank, with the page checks
            try:
                problems, line = check_file(page, html, base + rel, build, shot)
            finally:
                page.close()
            if problems:
                failed += 1
                print(f"FAIL  {rel}  {line}  -- " + " | ".join(problems), flush=True)
            else:
                passed += 1
                print(f"ok    {rel}  {line}", flush=True)
        browser.close()
    server.shutdown()
    server.server_close()
    print(f"pages: {passed} passed, {failed} failed")
    return 1 if failed or css_problems else 0


if __name__ == "__main__":
    sys.exit(main())
