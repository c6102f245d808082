"""The book builds from scratch with the README's command, warnings as errors, and prints
nothing but its own progress; its pages work in a browser.

The build (``tools/build_book.py``) executes every chapter in its own kernel while the pages are
written (myst-nb inline mode), so a chapter that raises, an {eval} name that is not bound, or
any Sphinx warning fails it. The page checks (tools/check_pages.py: images, widgets, math, no
network request, headings, equation widths, frame sliders, exercises, stderr, unrendered roles;
tests/test_check_pages.py) run when a Chromium is installed (.ci/run installs it).
"""
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from fitted_claims import published_patterns, unqualified_claims
from notation import h_both_ways
from scaffolding import scaffolding
from verdicts import bare_verdicts
from test_figures import MIN_DPI, MIN_WIDTH, blurred_figures
from test_notebook_outputs import dirty_outputs

ROOT = Path(__file__).resolve().parent.parent
#: The chapters as the build executed them (myst-nb writes them beside the pages).
EXECUTED = ROOT / "_build" / "jupyter_execute" / "book"
#: A line of the build's output that reports a problem: Sphinx's and the kernels' warnings.
PROBLEM = re.compile(r"warning|error|traceback|exited", re.IGNORECASE)
#: jupyter-book prints its parser configurations, whose field names contain those words.
CONFIG_LINE = re.compile(r"^\S*myst(-nb)? v[\d.]+:\S* \w+Config\(")


def problem_lines(output: str) -> list[str]:
    return [ln for ln in output.splitlines() if PROBLEM.search(ln) and not CONFIG_LINE.match(ln)]


@pytest.fixture(scope="module")
def built():
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "build_book.py")], cwd=ROOT,
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, f"book build failed:\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}"
    return r.stdout + r.stderr


def test_book_builds_and_prints_no_warning(built):
    assert not problem_lines(built)
    pages = sorted(p.name for p in (ROOT / "_build" / "html" / "book").glob("*.html"))
    assert "05_sensitivity.html" in pages and "06_3_temperature_range.html" in pages


def test_the_warning_filter_sees_a_kernel_warning():
    out = ("\x1b[01mmyst-nb v1.4.0:\x1b[39;49;00m NbParserConfig(execution_allow_errors=False)\n"
           "[IPKernelApp] WARNING | Kernel is running over TCP without encryption.\n"
           "reading sources... [ 50%] book/05_sensitivity\n")
    assert problem_lines(out) == ["[IPKernelApp] WARNING | Kernel is running over TCP without "
                                  "encryption."]


def missing_figures(text: str, n_figures: int = 13) -> list[int]:
    """The paper's figures (1..n) that ``text`` never names as "Fig. n" (not "Fig. 10" for 1)."""
    return [n for n in range(1, n_figures + 1) if not re.search(rf"Fig\. {n}(?!\d)", text)]


def test_the_figure_scan_does_not_take_fig_10_for_fig_1():
    assert missing_figures("Fig. 10, Fig. 11 and Fig. 12", 12) == list(range(1, 10))
    assert missing_figures("Fig. 1a and Fig. 2.", 2) == []


def test_every_figure_of_the_paper_is_in_the_html(built):
    text = "".join(p.read_text(errors="ignore")
                   for p in (ROOT / "_build" / "html" / "book").glob("*.html"))
    missing = missing_figures(text)
    assert not missing, f"figures not found in the built pages: {missing}"


def test_figures_of_the_build_are_sharp(built):
    notebooks = sorted(EXECUTED.glob("*.ipynb"))
    assert len(notebooks) >= 15
    bad = [f"{p.name}, {b}" for p in notebooks
           for b in blurred_figures(json.loads(p.read_text(encoding="utf-8")))]
    assert not bad, f"figures under {MIN_WIDTH} px or {MIN_DPI} dpi:\n" + "\n".join(bad)


def test_outputs_of_the_build_are_clean(built):
    bad = [f"{p.name}, {b}" for p in sorted(EXECUTED.glob("*.ipynb"))
           for b in dirty_outputs(json.loads(p.read_text(encoding="utf-8"))["cells"])]
    assert not bad, "\n".join(bad)


def test_no_page_calls_a_fitted_number_reproduced(built):
    """A published number the calibration was fitted to agrees by construction: no sentence shows
    it beside "reproduce", "recover", "agree" or "match" without saying "fitted"/"calibrated"."""
    patterns = published_patterns()
    bad = [f"{p.stem}: {c}" for p in sorted((ROOT / "_build" / "html" / "book").glob("*.html"))
           for c in unqualified_claims(p.read_text(encoding="utf-8"), patterns)]
    assert not bad, "\n".join(bad)


def test_the_fitted_claims_scan_flags_a_bare_claim_only():
    patterns = published_patterns()
    page = ('<article class="bd-article"><p>The 20 °C peak, 2.84 m/s², is\nreproduced.</p>'
            "<p>The fitted 0 °C peak agrees with the paper's 4.06.</p>"
            "<p>Peaks agree within 3.6 km/h steps.</p>"
            '<div class="cell_output"><p>2.84 reproduced</p></div></article>')
    claims = unqualified_claims(page, patterns)
    assert claims == ["['h107_peak_20C']: The 20 °C peak, 2.84 m/s², is reproduced."], claims



def _page_findings(scan) -> list[str]:
    """What ``scan`` (a function of a page's HTML returning its findings) finds on every built
    page of the book, each prefixed with the page's name."""
    return [f"{p.stem}: {v}" for p in sorted((ROOT / "_build" / "html" / "book").glob("*.html"))
            for v in scan(p.read_text(encoding="utf-8"))]

def test_every_verdict_of_the_pages_carries_its_number(built):
    """A sentence that pronounces a verdict (passes, fails, exceeds, within the limit, saves,
    governs, reaches, ...) shows the number it rests on or says where it is computed
    (tests/verdicts.py)."""
    bad = _page_findings(bare_verdicts)
    assert not bad, "\n".join(bad)


def test_the_verdict_scan_flags_a_bare_verdict_only():
    page = ('<article class="bd-article"><h2>Where it fails</h2>'
            "<p>The retrofit works. The deck passes at 20 °C (3.2 m/s², 8 % under the limit).</p>"
            "<p>A verdict that a deck exceeds the limit on a grid stands. Which trains stay "
            "under the limit?</p><p>The design stays within the limit at every temperature "
            "(Table 6.3 gives the margins).</p><p>The design stays within the limit at every "
            'temperature.</p><div class="cell_output"><p>fails</p></div></article>')
    assert bare_verdicts(page) == ["The retrofit works.",
                                   "The design stays within the limit at every temperature."]


def test_no_page_shows_test_machinery(built):
    """No nbval marker, prose guard or remark about an earlier edition on a page
    (tests/scaffolding.py); the checks themselves stay (tests/test_notebook_format.py counts the
    checked cells)."""
    bad = _page_findings(scaffolding)
    assert not bad, "\n".join(bad)


def test_the_scaffolding_scan_flags_test_machinery_only():
    page = ('<main><div class="cell_input"><pre># NBVAL_CHECK_OUTPUT\nprint(1)</pre></div>'
            "<p>The peak, 3.1 m/s², was 3.2 m/s² in an earlier edition.</p>"
            "<pre>raise RuntimeError(&quot;reword&quot;)</pre><p>A runtime error of numba is "
            "no guard; the checked cells stay.</p></main>")
    assert [v.split(" in ")[0] for v in scaffolding(page)] == [
        "'NBVAL_CHECK_OUTPUT'", "'earlier edition'", "'RuntimeError('"]


def test_no_page_uses_h_for_two_quantities(built):
    """h is the auxiliary beam's height; the damper layer's thickness is h_VED (tests/notation.py)."""
    bad = _page_findings(h_both_ways)
    assert not bad, "\n".join(bad)


def test_the_notation_scan_flags_h_as_a_thickness_only():
    page = ('<main><p>Two VE layers of thickness h between plates.</p>'
            '<div class="math">\\[K_D = \\frac{S}{h}\\,G\\]</div>'
            '<span class="math">\\(\\gamma = D/h_{VED}\\)</span>'
            '<span class="math">\\(I(h) \\propto h^{p}\\)</span>'
            "<p>layer thickness \\(h_{VED}\\) = 12.0 mm, height h = 1.07 m, G S/h_VED</p>"
            '<p>layer thickness <span class="math">\\(h\\)</span> of Eq. 8</p>'
            '<div class="cell_output"><pre>VED 1: h = 12.0 mm</pre></div></main>')
    assert [v.split(":")[0] for v in h_both_ways(page)] == [
        "math divides by h", "thickness h", "thickness h", "h in mm"]


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium not installed")
def test_pages_in_headless_chromium(built):
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "check_pages.py"),
                        str(ROOT / "_build" / "html")],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout[-6000:] + r.stderr[-2000:]


def _in_browser(page_name: str, search: str, ready: str, read):
    """The built page ``page_name`` opened from file:// at ``?search`` in headless Chromium:
    once ``ready`` (a selector) is on it, ``read(page)``; returns (what it read, page errors)."""
    from playwright.sync_api import sync_playwright
    from tools.check_pages import CHROMIUM_FLAGS
    page_file = ROOT / "_build" / "html" / "book" / page_name
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=shutil.which("chromium"), args=CHROMIUM_FLAGS)
        page = browser.new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(page_file.as_uri() + "?" + search)
        page.wait_for_selector(ready)
        out = read(page)
        browser.close()
    return out, errors


#: A saved live slider (its plot could not follow it in a static page).
LIVE_SLIDERS = ".widget-slider, .jupyter-widgets .slider-container"


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium not installed")
def test_chapter_5_page_from_file_takes_its_settings_from_the_address(built):
    """The built chapter 5, opened from file:// with settings off the old frames' grid: the
    client-side 2-DOF widget shows them on its sliders and the library's peak a_B; no saved live
    slider (whose plot could not follow) is left on the page."""
    from vedlib import twodof
    p = dict(phi=1.234, mu=0.137, zeta_D=0.091, eta=0.97, zeta_B=0.02, zeta_b=0.005)
    (values, peak, live), errors = _in_browser(
        "05_sensitivity.html", "phi=1.234&mu=0.137&zeta_D=0.091&eta=0.97",
        "div.vedlib-twodof[data-peak]",
        lambda page: (page.evaluate("""() => Object.fromEntries([...document.querySelectorAll(
            'div.vedlib-twodof input[type=range]')].map(i => [i.dataset.parameter, Number(i.value)]))"""),
                      float(page.get_attribute("div.vedlib-twodof", "data-peak")),
                      page.locator(LIVE_SLIDERS).count()))
    assert values == p
    assert peak == pytest.approx(twodof.resonance(**p).value, rel=1e-9)
    assert live == 0 and not errors, errors


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium not installed")
def test_chapter_6_2_page_draws_any_height_in_the_browser(built):
    """The built chapter 6.2 from file:// at ?h=0.93: the height widget shows that h and the
    library's optimum zeta_D and resonant peak there (the family's ratios, the chapter's eta);
    no frame slider nor saved live slider is left on the page."""
    from vedlib import beams, sections, twodof, ved
    (h, peak, live), errors = _in_browser(
        "06_2_auxiliary_beam_and_damper.html", "h=0.93", "div.vedlib-twodof-h[data-peak]",
        lambda page: (float(page.input_value("div.vedlib-twodof-h input[type=range]")),
                      float(page.get_attribute("div.vedlib-twodof-h", "data-peak")),
                      page.locator(LIVE_SLIDERS).count()))
    deck, fam = beams.load("vinival"), sections.load("aashto_pci")
    eta = ved.kelvin_equivalent(ved.load("tsai-lee"), 20.0, deck.frequency(1), 0.05,
                                cycle=2).loss_factor              # the chapter's eta (cycle 2)
    r = fam.ratios(0.93, deck)
    _, want = twodof.optimum_zeta_D(float(r.phi), float(r.mu), eta, deck.damping_ratio,
                                    fam.damping_ratio)
    assert h == 0.93 and live == 0 and not errors, errors
    assert peak == pytest.approx(want.value, rel=1e-9)
