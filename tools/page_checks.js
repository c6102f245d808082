// The in-page half of tools/check_pages.py. Every page gets this file as an init script, and
// the Python side calls the functions of window.pageChecks with page.evaluate. They only
// collect; the judgement is in Python (judge_page), where it is unit-tested without a browser.
// (One global name and nothing else, so that no script of the page can clash with ours.)

window.pageChecks = (() => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const squash = s => (s || '').replace(/\s+/g, ' ').trim();

  // The resources an HTML file of the site refers to, as the browser parses it (inert: nothing
  // runs, nothing loads): [what, url] pairs, the CSS of its <style> elements and style
  // attributes as [what, css] pairs, and the target of its <meta http-equiv="refresh">.
  function htmlRefs(html) {
    const doc = new DOMParser().parseFromString(html, 'text/html');
    const attr = (e, name) => e.getAttribute(name) || '';
    const resource = new Set(['stylesheet', 'preload', 'modulepreload', 'prefetch', 'preconnect',
                              'dns-prefetch', 'icon', 'shortcut', 'manifest', 'apple-touch-icon',
                              'mask-icon']);
    const refs = [], styles = [];
    const tags = 'link, object, script, img, iframe, source, video, audio, embed, track, input';
    for (const e of doc.querySelectorAll(tags)) {           // in document order
      if (e.localName === 'link') {
        const rels = attr(e, 'rel').toLowerCase().split(/\s+/).filter(Boolean).sort();
        if (rels.some(r => resource.has(r))) refs.push(['link ' + rels.join(' '), attr(e, 'href')]);
      } else if (e.localName === 'object') {
        refs.push(['object', attr(e, 'data')]);
      } else {
        refs.push([e.localName, attr(e, 'src')]);
        for (const part of attr(e, 'srcset').split(','))
          if (part.trim()) refs.push([e.localName + ' srcset', part.trim().split(/\s+/)[0]]);
      }
    }
    for (const e of doc.querySelectorAll('style, [style]')) {
      if (e.localName === 'style') styles.push(['style', e.textContent]);
      if (e.hasAttribute('style')) styles.push(['style attribute', attr(e, 'style')]);
    }
    const meta = Array.from(doc.querySelectorAll('meta[http-equiv]'))
                      .find(m => attr(m, 'http-equiv').toLowerCase() === 'refresh');
    const target = meta && /url\s*=\s*['"]?([^'";]+)/i.exec(attr(meta, 'content'));
    return {refs, styles, refresh: target ? target[1].trim() : null};
  }

  // Images, math and widgets, once the page has loaded: waits (up to timeoutMs) for images to
  // settle, MathJax to typeset and the widget manager to render every widget view.
  async function checkLoaded(timeoutMs) {
    const deadline = Date.now() + timeoutMs;
    const out = {};

    const imgs = Array.from(document.images);
    for (const img of imgs) { if (img.loading === 'lazy') img.loading = 'eager'; }
    await Promise.all(imgs.map(img => img.complete ? null : new Promise(r => {
      img.addEventListener('load', r, {once: true});
      img.addEventListener('error', r, {once: true});
      setTimeout(r, 15000);
    })));
    out.images = imgs.length;
    out.broken_images = imgs.filter(img => !img.complete || img.naturalWidth === 0)
                            .map(img => img.getAttribute('src'));

    const maths = Array.from(document.querySelectorAll('.math'));
    const mathJaxReady = () => window.MathJax && MathJax.startup && MathJax.startup.promise;
    out.math = maths.length;
    out.mathjax_loaded = false;
    out.mathjax_error = null;
    if (maths.length) {
      while (!mathJaxReady() && Date.now() < deadline) await sleep(100);
      if (mathJaxReady()) {
        out.mathjax_loaded = true;
        try { await MathJax.startup.promise; } catch (e) { out.mathjax_error = String(e); }
      }
    }
    out.math_typeset = maths.filter(m => m.querySelector('mjx-container')).length;
    out.math_error_text = Array.from(document.querySelectorAll('mjx-merror'))
      .map(e => (e.getAttribute('data-mjx-error') || e.textContent).slice(0, 120));

    // Each widget view script gets a rendered sibling from the widget manager.
    const views = Array.from(document.querySelectorAll(
      'script[type="application/vnd.jupyter.widget-view+json"]'));
    const isRendered = v => {
      const prev = v.previousElementSibling;
      if (prev && prev.querySelector('.jupyter-widgets')) return true;
      return !!(v.parentElement && v.parentElement.querySelector('.jupyter-widgets'));
    };
    while (views.some(v => !isRendered(v)) && Date.now() < deadline) await sleep(100);
    out.widget_views = views.length;
    out.widgets_rendered = views.filter(isRendered).length;
    out.widget_state = document.querySelectorAll(
      'script[type="application/vnd.jupyter.widget-state+json"]').length;
    const reprRe = /\b(?:Int|Float)\w*Slider\(|\b(?:HBox|VBox|Box|interactive)\(children=/;
    out.widget_as_text = Array.from(document.querySelectorAll('.cell_output pre, .output pre'))
                              .filter(p => reprRe.test(p.textContent)).length;
    return out;
  }

  // Headings, sidebar and TOC entries, exercises and their solutions, stderr blocks, and the
  // text of the page (scripts and styles left out; collapsed dropdowns kept).
  function pageText() {
    // Copies go to a document without a window, where a copied <img> loads nothing.
    const inert = document.implementation.createHTMLDocument('');
    const clean = (el, drop) => {
      const c = inert.importNode(el, true);
      c.querySelectorAll(drop).forEach(x => x.remove());
      return squash(c.textContent);
    };
    const solution = s => {
      const a = s.querySelector('.admonition-title a[href]');
      return {target: a ? a.getAttribute('href') : null,
              content: clean(s, '.admonition-title').length};
    };
    const all = selector => Array.from(document.querySelectorAll(selector));
    return {
      headings: all('main h1, main h2, main h3, main h4, main h5, main h6')
                  .map(h => clean(h, '.headerlink')),
      nav: all('nav a, .bd-toc a, .prev-next-area a').map(a => clean(a, '.headerlink')),
      exercises: all('div.exercise').map(e => e.id),
      solutions: all('div.solution').map(solution),
      stderr: all('.output.stderr, .stderr').map(e => e.textContent.trim().slice(0, 160)),
      body: document.body ? clean(document.body, 'script, style, template, noscript') : '',
    };
  }

  // Each display equation against its text column (the parent of the math block): by how
  // many pixels it overflows, and whether it then scrolls, is clipped or spills out.
  function mathWidths() {
    const out = [];
    for (const c of document.querySelectorAll('mjx-container[display="true"]')) {
      const block = c.closest('div.math') || c.parentElement;
      const col = block.parentElement;
      const cs = getComputedStyle(col), cr = col.getBoundingClientRect();
      const left = cr.left + parseFloat(cs.paddingLeft);
      const right = cr.right - parseFloat(cs.paddingRight);
      const r = (c.querySelector('mjx-math') || c).getBoundingClientRect();
      const over = Math.max(r.right - right, left - r.left, c.scrollWidth - c.clientWidth,
                            block.scrollWidth - block.clientWidth);
      let how = 'spills';
      for (let e = c; e && e !== col.parentElement; e = e.parentElement) {
        const ox = getComputedStyle(e).overflowX;
        if (ox === 'auto' || ox === 'scroll') { how = 'scrolls'; break; }
        if (ox === 'hidden' || ox === 'clip') { how = 'clipped'; break; }
      }
      out.push({tex: squash(block.textContent).slice(0, 60), width: Math.round(r.width),
                column: Math.round(right - left), over: Math.round(over), how});
    }
    return out;
  }

  // The frame sliders (vedlib.interactive.frame_slider: a slider beside a stack of image
  // frames). Marks slider k with data-check-slider="k" and the element a key press must go to
  // with data-check-press="k", and says which key (away from the end the slider is at) and
  // which frames are shown now.
  function frameSliders() {
    const out = [];
    const sliders = Array.from(document.querySelectorAll('.widget-slider, input[type="range"]'))
                         .filter(s => !s.parentElement.closest('.widget-slider'));
    for (const [k, s] of sliders.entries()) {
      const box = s.closest('.widget-vbox');
      // A live interact slider shows its output in an Output widget and needs a kernel.
      if (!box || box.querySelector('.widget-output')) continue;
      s.dataset.checkSlider = k;
      const shown = shownFrames(k);
      if (!shown.length) continue;                       // no frames: not a frame slider
      const range = s.matches('input') ? s : s.querySelector('input[type="range"]');
      const handle = s.querySelector('.noUi-handle');
      let key = null, target = 'nothing to press';
      if (range) {
        target = 'range input';
        key = Number(range.value) < Number(range.max || 100) ? 'ArrowRight' : 'ArrowLeft';
        range.dataset.checkPress = k;
      } else if (handle) {
        target = 'slider handle';
        const atMax = handle.getAttribute('aria-valuenow') === handle.getAttribute('aria-valuemax');
        key = atMax ? 'ArrowLeft' : 'ArrowRight';
        handle.dataset.checkPress = k;
      }
      out.push({index: k, key, target, shown});
    }
    return out;
  }

  // The sources of the frames shown (laid out) in the box of slider k.
  function shownFrames(k) {
    const slider = document.querySelector(`[data-check-slider="${k}"]`);
    const box = slider && slider.closest('.widget-vbox');
    return Array.from(box ? box.querySelectorAll('img.widget-image') : [])
                .filter(i => i.getClientRects().length > 0).map(i => i.src);
  }

  // The frames shown in the box of slider k once they differ from before (at most 3 s on).
  async function framesAfter(k, before) {
    let after = shownFrames(k);
    for (let t = 0; t < 30 && after.join() === before.join(); t++) {
      await sleep(100);
      after = shownFrames(k);
    }
    return after;
  }

  return {htmlRefs, checkLoaded, pageText, mathWidths, frameSliders, framesAfter};
})();
