"""The reader's page checks of tools/check_pages.py fail when they should.

The judgements (doubled section numbers, exercises without solutions, equations wider than
their column, unrendered MyST source, and the verdict on all a page reported) are plain
functions tested on small inputs; the whole check is also run in headless Chromium on a small
site with a deliberately broken page (every fault the checks know at once), its repaired
twin and a redirect to nowhere, and must fail the broken page for each reason, pass its
repair and fail the redirect.
"""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tools import check_pages as cp

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("text", ["5. 5 Sensitivity analysis", "5.1. 5.1 An equivalent system",
                                  "6.8. 6.3 Temperature range", "1. 1 Introduction",
                                  "A.1. A.1 Verification"])
def test_doubled_numbers_found(text):
    assert cp.doubled_numbers([text]) == [text]


@pytest.mark.parametrize("text", ["5 Sensitivity analysis", "6.3 Temperature range",
                                  "5.1 An equivalent system", "3 2-DOF model", "Exercises",
                                  "The paper's design, h = 1.07 m (Fig. 12)", "Fig. 7 2 trains"])
def test_single_numbers_pass(text):
    assert cp.doubled_numbers([text]) == []


def test_unsolved_exercises():
    sols = [{"target": "#ex-a", "content": 40}, {"target": "#ex-b", "content": 0},
            {"target": None, "content": 10}]
    assert cp.unsolved_exercises(["ex-a", "ex-b", "ex-c"], sols) == ["ex-b", "ex-c"]
    assert cp.unsolved_exercises([], sols) == []


def test_wide_equations():
    fits = {"tex": "a", "width": 600, "column": 688, "over": 0, "how": "spills"}
    scrolls = {"tex": "b", "width": 900, "column": 688, "over": 212, "how": "scrolls"}
    clipped = {"tex": "c", "width": 900, "column": 688, "over": 212, "how": "clipped"}
    assert cp.wide_equations([fits, scrolls, clipped], narrow=False) == [scrolls, clipped]
    assert cp.wide_equations([fits, scrolls, clipped], narrow=True) == [clipped]


def test_myst_source():
    text = ("The ratio is {eval}`ratio` here; {glue:text}`mass` kg; {glue}`f`; :label: eq-x. "
            "```{math} a``` and {x} in 1:2 ratio, label: y")
    found = cp.myst_source(text)
    for piece in ("{eval}", "{glue:text}", "{glue}", ":label:", "```{math}"):
        assert any(piece in f for f in found), (piece, found)
    assert cp.myst_source("A set {x}, a ratio 1:2, a label: y, a ``` fence, glue and eval.") == []


def page_info(**faults):
    """What the page functions and the browser's events report of a sound page, with faults."""
    info = {"images": 1, "broken_images": [], "math": 1, "math_typeset": 1,
            "mathjax_loaded": True, "mathjax_error": None, "math_error_text": [],
            "widget_views": 1, "widgets_rendered": 1, "widget_state": 1, "widget_as_text": 0,
            "text": {"headings": ["5 Sensitivity"], "nav": [], "exercises": ["ex-1"],
                     "solutions": [{"target": "#ex-1", "content": 5}], "stderr": [],
                     "body": "5 Sensitivity"},
            "math_1280": [], "math_narrow": [], "sliders": [], "requests": 10,
            "external": [], "load_errors": [], "exceptions": [], "console_errors": []}
    for key, value in faults.items():
        (info["text"] if key in info["text"] else info)[key] = value
    return info


def test_judge_page_passes_a_sound_page():
    assert cp.judge_page(page_info()) == []


def test_judge_page_names_every_problem():
    info = page_info(
        broken_images=["a.png"], math_typeset=0, math_error_text=["Missing argument"],
        widget_state=0, widgets_rendered=0, widget_as_text=1,
        headings=["5. 5 Sensitivity"], solutions=[], stderr=["UserWarning: x"],
        body="the ratio {eval}`r`",
        math_1280=[{"tex": "E=", "width": 900, "column": 688, "over": 212, "how": "scrolls"}],
        math_narrow=[{"tex": "E=", "width": 900, "column": 688, "over": 212, "how": "clipped"}],
        sliders=[{"index": 0, "how": "ArrowRight on slider handle", "frames_before": 1,
                  "frames_after": 1, "switched": False}],
        external=["https://example.org/a.js"], load_errors=["404 http://127.0.0.1/b.png"],
        exceptions=["Error: boom"], console_errors=["bad"])
    text = " | ".join(cp.judge_page(info))
    for what in ("broken images: a.png", "math typeset 0/1", "mjx-merror: Missing argument",
                 "widget views without widget state", "widgets rendered 0/1",
                 "shown as text repr", "two numbers", "wider than its column at 1280",
                 "wider than its column at 800", "do not switch", "without a solution",
                 "stderr", "unrendered MyST source", "non-localhost requests",
                 "local load errors", "JS exceptions: Error: boom", "console errors: bad"):
        assert what in text, what


def test_external_references():
    css = '/* url(https://old.example/x.png) */ a { background: url("d.png") }' \
          '@import "https://fonts.example/f.css"; b { src: url(//cdn.example/g.woff) }'
    assert cp.css_urls(css) == ["d.png", "//cdn.example/g.woff", "https://fonts.example/f.css"]
    assert [u for u in cp.css_urls(css) if cp.is_external(u)] == [
        "//cdn.example/g.woff", "https://fonts.example/f.css"]
    for url in ("../_static/a.js", "http://127.0.0.1:8000/a.js", "data:image/png;base64,AA",
                "#ex-1", "mailto:a@b.c"):
        assert not cp.is_external(url), url


# A page with every fault the reader's checks look for, and its repaired twin. The slider is
# a bare range input beside an image; in the good page a script switches the image on input.
PAGE = """<!DOCTYPE html><html><head><meta charset="utf-8">
<script>window.MathJax = {{tex: {{inlineMath: [['\\\\(', '\\\\)']]}}}};</script>
<script defer src="../_static/vendored/mathjax/tex-chtml.js"></script></head>
<body><main style="width: 600px"><h1>{heading}</h1>
<div class="math notranslate nohighlight">\\[{equation}\\]</div>
<div class="widget-vbox"><div class="widget-slider"><input type="range" min="0" max="3" value="1">
</div><img class="widget-image" src="{img0}"></div>
<div class="exercise admonition" id="ex-1"><p class="admonition-title">Exercise 1</p><p>Do it.</p>
</div>{solution}{stderr}{faults}
</main>{script}</body></html>
"""
PNG = ("data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8Dw"
       "HwAFBQIAX8jx0gAAAABJRU5ErkJggg==")
SWITCH = """<script>document.querySelector('input').addEventListener('input', () => {
  const img = document.querySelector('img.widget-image');
  img.src = img.src + '#frame2'; });</script>"""
LONG = " + ".join(f"a_{{{i}}} x^{{{i}}}" for i in range(60))
# The faults of the bad page beyond those of the template, and the words that report them.
FAULTS = r"""<p>The ratio is {eval}`ratio`, the mass {glue:text}`mass` kg.</p>
<div class="math notranslate nohighlight">\[\frac{a}\]</div>
<img src="missing.png"><img src="https://example.org/x.png">
<link rel="preconnect" href="https://fonts.example.org">
<div class="output"><pre>IntSlider(value=1)</pre></div>
<script>console.error("something bad"); throw new Error("boom");</script>"""
REASONS = ("headings with two numbers", "display math wider than its column at 1280 px",
           "display math wider than its column at 800 px", "frame slider(s) do not switch",
           "exercises without a solution: ex-1", "stderr output block",
           "unrendered MyST source: ", "{eval}`ratio`", "{glue:text}`mass`",
           "mjx-merror", "broken images: ", "missing.png", "widget(s) shown as text repr",
           "external references: img https://example.org/x.png; "
           "link preconnect https://fonts.example.org",
           "non-localhost requests (blocked): https://example.org/x.png",
           "local load errors: 404 ", "JS exceptions: Error: boom",
           "console errors: something bad")


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium not installed")
def test_check_pages_fails_a_broken_page_and_passes_its_repair(tmp_path):
    site = tmp_path / "html"
    (site / "book").mkdir(parents=True)
    vendored = ROOT / "book" / "_static" / "vendored" / "mathjax"
    shutil.copytree(vendored, site / "_static" / "vendored" / "mathjax")
    (site / "book" / "bad.html").write_text(PAGE.format(
        heading="5. 5 Sensitivity analysis", equation=LONG, img0=PNG, solution="",
        stderr='<div class="output stderr"><pre>UserWarning: something</pre></div>',
        faults=FAULTS, script=""))
    (site / "book" / "good.html").write_text(PAGE.format(
        heading="5 Sensitivity analysis", equation="E = mc^2", img0=PNG,
        solution='<div class="solution dropdown admonition"><p class="admonition-title">'
                 'Solution to<a class="reference internal" href="#ex-1"> Exercise 1</a></p>'
                 '<p>Done.</p></div>', stderr="", faults="", script=SWITCH))
    (site / "index.html").write_text('<meta http-equiv="refresh" content="0; url=book/good.html">')
    (site / "moved.html").write_text('<meta http-equiv="Refresh" content="0; url=book/gone.html">')
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "check_pages.py"), str(site)],
                       capture_output=True, text=True, timeout=300)
    out = r.stdout
    assert r.returncode == 1, out + r.stderr
    bad = next(line for line in out.splitlines() if "book/bad.html" in line)
    good = next(line for line in out.splitlines() if "book/good.html" in line)
    assert bad.startswith("FAIL"), bad
    for what in REASONS:
        assert what in bad, f"{what!r} not reported:\n{bad}"
    assert good.startswith("ok"), good
    assert "ok    index.html  redirect -> book/good.html" in out, out
    assert "FAIL  moved.html  redirect -> book/gone.html  -- redirect to missing" in out, out
    shots = sorted(p.name for p in (tmp_path / "screenshots" / "book").glob("*.png"))
    assert shots == ["bad.png", "good.png"]
