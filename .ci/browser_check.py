#!/usr/bin/env python3
"""Open every page of the built book in headless Chromium and check what a reader sees.

The book in ``_build/html`` is served on localhost and every HTML page is
opened at 1280 x 900 px in Debian's Chromium (``/usr/bin/chromium``) driven
by Playwright.  Every request that does not go to the local server is
blocked, so the check sees the book as a reader without network does.
A page passes when

* the browser console shows no error and no script raises;
* every request to the local server succeeds and nothing else is requested
  (MathJax included: the book serves its own copy from ``_static/mathjax``);
* every image has loaded (``naturalWidth > 0``);
* every equation is typeset by the book's MathJax (version
  :data:`MATHJAX_VERSION`, loaded from ``_static/mathjax/``): each ``.math``
  element holds an ``mjx-container``, there is no MathJax error, and no raw
  ``$$``, ``\\begin{``, ``\\(`` or ``\\[`` is left in the text outside code;
* no raw Markdown table is left in the text outside code: no line of the
  form ``| ... |`` and no separator such as ``|---|`` or ``|—|`` (its em
  dash form, after typographic replacement);
* the page does not scroll sideways (``scrollWidth > clientWidth`` of the
  document), and no element of the article is wider than the text column
  unless it sits in a box that scrolls (``overflow-x: auto``) or in a cell
  or figure marked ``full-width``;
* every figure's text is at least :data:`MIN_FONT_PX` px as displayed: the
  smallest font a figure was made with (``nvhlib:min-font-pt`` in its PNG,
  written by ``nvhlib.viz.figures``; :data:`ASSUMED_FONT_PT` for a PNG
  without it) times its resolution (``nvhlib:dpi``, else the PNG's pHYs)
  times the ratio of its displayed to its natural width;
* every internal link points to an existing file, and its ``#fragment`` to an
  existing id;
* a notebook page has a download link to its ``.ipynb``;
* the front page shows the reproduction scoreboard table, and its per-paper
  summary (``table.nvh-summary``) ends above the fold.

Screenshots go to ``_build/screenshots/``: the front page, the page with the
most figures, and for every page its first tables and figures
(``<page>--table-<k>.png``, ``<page>--figure-<k>.png``), with
``report.json`` (per-page results and timings).

``--self-test`` runs the same checks on small pages made to fail each check
once (and one page made to pass them all) and exits 1 unless every check
fails where it must and only there; ``make browser-check`` runs it first.

Exit status 0 when every page passes, 1 otherwise, 2 when the check cannot
run (no build, no browser).

Usage: ``python .ci/browser_check.py [--html DIR] [--out DIR] [--chromium PATH] [--self-test]``
"""

import argparse
import functools
import http.server
import json
import re
import struct
import sys
import tempfile
import threading
import time
import urllib.parse
import zlib
from html.parser import HTMLParser
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 1280, "height": 900}
#: The MathJax release the book serves from ``_static/mathjax`` (book/_ext/local_mathjax.py).
MATHJAX_VERSION = "3.2.2"
MATHJAX_PATH = "_static/mathjax/"
SKIP_DIRS = {"_static", "_sources", "_images", "_sphinx_design_static", "_panels_static"}
RAW_TEX = ["$$", "\\begin{", "\\(", "\\["]
#: Per page; the largest reference page typesets ~450 equations, slow on a loaded machine.
TIMEOUT_MS = 120_000
#: Smallest text a figure may show [px]; nvhlib.viz.figures.MIN_FONT_PX.
MIN_FONT_PX = 8.0
#: Font size assumed for a PNG that does not record its own [pt]: matplotlib's
#: "small" (8.33 pt at its default 10 pt), the smallest size figures commonly use.
ASSUMED_FONT_PT = 8.0
#: PNG text keys written by nvhlib.viz.figures.
FONT_KEY, DPI_KEY = "nvhlib:min-font-pt", "nvhlib:dpi"
#: Tables and figures screenshotted per page.
SHOTS_PER_PAGE = 2
#: A raw Markdown table line, and a separator row (also in its em/en dash forms).
MD_ROW = re.compile(r"^\s*\|.*\|\s*$")
MD_SEPARATOR = re.compile(r"\|\s*:?(-{3,}|—|–)+:?\s*\|")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--html", type=Path, default=ROOT / "_build" / "html")
    parser.add_argument("--out", type=Path, default=ROOT / "_build" / "screenshots")
    parser.add_argument("--chromium", default=CHROMIUM)
    parser.add_argument("--self-test", action="store_true", help="check the checks, then exit")
    args = parser.parse_args(argv)
    if not Path(args.chromium).is_file():
        return _fatal(
            f"{args.chromium} not found: install Debian's chromium (apt-get install chromium)"
        )
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return _fatal("the Python package playwright is not installed in this environment")
    if args.self_test:
        return self_test(args.chromium)
    html = args.html.resolve()
    if not (html / "index.html").is_file():
        return _fatal(f"{html}/index.html not found: run `make book` first")
    return check_book(html, args.out, args.chromium)


def check_book(html, out, chromium):
    """Check every page of the book in ``html``; write screenshots and a report to ``out``."""
    from playwright.sync_api import sync_playwright

    start = time.monotonic()
    pages = sorted(
        p for p in html.rglob("*.html") if not SKIP_DIRS & set(p.relative_to(html).parts[:-1])
    )
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("*.png"):
        old.unlink()
    server = _serve(html)
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    ids = _IdCache(html)
    results = []
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(
                executable_path=chromium, headless=True, args=CHROMIUM_ARGS
            )
            context = browser.new_context(viewport=VIEWPORT, device_scale_factor=1)
            page = context.new_page()
            state = _Listeners(page, base)
            for path in pages:
                results.append(_check_page(page, state, html, base, path, ids, shots=out))
            results.append(_front_page(page, state, base, html, out))
            heavy = max(
                (r for r in results if r.get("images")), key=lambda r: r["images"], default=None
            )
            if heavy is not None:
                _figure_screenshot(page, state, base + heavy["page"], out)
            browser.close()
    finally:
        server.shutdown()

    problems = [f"{r['page']}: {p}" for r in results for p in r["problems"]]
    elapsed = time.monotonic() - start
    report = {
        "pages": len(pages),
        "seconds": round(elapsed, 1),
        "mathjax": MATHJAX_VERSION,
        "viewport": VIEWPORT,
        "min_font_px": MIN_FONT_PX,
        "screenshots": sorted(p.name for p in out.glob("*.png")),
        "results": results,
        "problems": problems,
    }
    (out / "report.json").write_text(json.dumps(report, indent=1) + "\n")
    for r in results:
        status = "ok  " if not r["problems"] else "FAIL"
        extra = f"{r.get('images', 0)} images, {r.get('equations', 0)} equations"
        extra += f", {r.get('tables', 0)} tables, {r.get('links', 0)} internal links"
        print(f"{status} {r['page']} ({extra})")
    print(f"\nbrowser check: {len(pages)} pages in {elapsed:.1f} s; screenshots in {out}")
    if problems:
        print(f"{len(problems)} problem(s):")
        for p in problems:
            print(f"  - {p}")
        return 1
    print("every page passed")
    return 0


# -- per-page checks ---------------------------------------------------------------


class _Listeners:
    """Console, page errors and requests of the current page, reset per page."""

    def __init__(self, page, base):
        self.base = base
        self.reset()
        page.on("console", self._console)
        page.on("pageerror", lambda exc: self.errors.append(f"uncaught exception: {exc}"))
        page.on("request", self._started)
        page.on("requestfinished", self._done)
        page.on("requestfailed", self._failed)
        page.on("response", self._response)
        page.route("**/*", self._route)

    def reset(self):
        self.errors = []
        self.blocked = set()
        self.pending = set()  # a request the last page left open is not this page's
        self.last_activity = time.monotonic()

    def wait_idle(self, page, timeout_ms, idle_s=0.5):
        """Wait until no request of the page is open for ``idle_s``.

        Playwright's own "networkidle" state is known to be missed now and then
        with request routing on (it timed out on a page whose requests had all
        finished), so the open requests are counted here from the page's events.
        """
        end = time.monotonic() + timeout_ms / 1000
        while self.pending or time.monotonic() - self.last_activity < idle_s:
            if time.monotonic() > end:
                raise TimeoutError(f"Timeout {timeout_ms} ms: {len(self.pending)} requests open")
            page.wait_for_timeout(50)  # lets the page's events arrive

    def _started(self, request):
        self.pending.add(request)
        self.last_activity = time.monotonic()

    def _done(self, request):
        self.pending.discard(request)
        self.last_activity = time.monotonic()

    def _console(self, msg):
        if msg.type == "error" and not any(url in msg.text for url in self.blocked):
            self.errors.append(f"console error: {msg.text}")

    def _failed(self, request):
        self._done(request)
        if request.url not in self.blocked:
            self.errors.append(f"request failed: {request.url} ({request.failure})")

    def _response(self, response):
        if response.url.startswith(self.base) and response.status >= 400:
            self.errors.append(f"HTTP {response.status}: {response.url}")

    def _route(self, route):
        url = route.request.url
        if url.startswith(self.base) or url.startswith("data:"):
            return route.continue_()
        # nothing leaves this machine: the book must read without network
        self.blocked.add(url)
        self.errors.append(f"external request blocked (the page needs the network): {url}")
        return route.abort()


_PAGE_PROBE = """
async ([mdRow, mdSep]) => {
  // lazy images: load them all before looking
  const imgs = Array.from(document.images);
  imgs.forEach(i => { i.loading = 'eager'; });
  await Promise.all(imgs.map(i => i.complete ? null : new Promise(r => {
    i.addEventListener('load', r); i.addEventListener('error', r); setTimeout(r, 10000);
  })));
  let mathjax = 'absent';
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
    if (MathJax.typesetPromise) { await MathJax.typesetPromise(); }
    mathjax = 'typeset';
    await document.fonts.ready;  // MathJax fonts, before the page is left
  } else if (window.MathJax) {
    mathjax = 'loaded, not started';
  }
  const mathjaxVersion = (window.MathJax && MathJax.version) || null;
  const mathjaxScripts = Array.from(document.scripts).map(s => s.src)
                              .filter(s => /mathjax/i.test(s) && /\\.js/.test(s));
  const math = Array.from(document.querySelectorAll('.math, .MathJax_Preview, .output_latex'));
  const untypeset = math.filter(e => !e.querySelector('mjx-container') &&
                                     e.tagName !== 'MJX-CONTAINER')
                        .map(e => e.textContent.trim().slice(0, 60));
  const errors = Array.from(document.querySelectorAll('mjx-merror, [data-mjx-error]'))
                      .map(e => (e.getAttribute('data-mjx-error') || e.textContent).slice(0, 80));
  const article = document.querySelector('article.bd-article') ||
                  document.querySelector('main') || document.body;
  // visible text outside code, scripts, typeset math and real tables
  const clone = article.cloneNode(true);
  clone.querySelectorAll('pre, code, script, style, mjx-container, textarea, .highlight, table')
       .forEach(e => e.remove());
  const text = clone.textContent;
  const row = new RegExp(mdRow), sep = new RegExp(mdSep);
  const rawTables = text.split('\\n').map(l => l.trim())
                        .filter(l => row.test(l) || sep.test(l)).slice(0, 5);
  // sideways scrolling of the page, and elements wider than the text column
  const se = document.scrollingElement;
  const limit = article.getBoundingClientRect().right + 1;
  const allowed = '.tag_full-width, .tag_full_width, .full-width, .full_width';
  const wide = [];
  for (const el of article.querySelectorAll('*')) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.right <= limit) { continue; }
    // MathJax's assistive MathML is clipped to nothing: screen readers only
    if (el.closest('mjx-assistive-mml')) { continue; }
    let contained = el.matches(allowed);
    for (let a = el.parentElement; a && a !== article && !contained; a = a.parentElement) {
      const ox = getComputedStyle(a).overflowX;
      if ((ox === 'auto' || ox === 'scroll') && a.getBoundingClientRect().right <= limit) {
        contained = true;
      }
      if (a.matches(allowed)) { contained = true; }
    }
    if (!contained) { wide.push(el); }
  }
  const outer = wide.filter(e => !wide.some(o => o !== e && o.contains(e))).slice(0, 6)
    .map(e => ({
      what: e.tagName.toLowerCase() + (e.className && typeof e.className === 'string'
              ? '.' + e.className.trim().split(/\\s+/).slice(0, 3).join('.') : ''),
      width: Math.round(e.getBoundingClientRect().width),
      right: Math.round(e.getBoundingClientRect().right),
      text: (e.textContent || '').trim().replace(/\\s+/g, ' ').slice(0, 60),
    }));
  const links = Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'));
  return {
    mathjax, mathjaxVersion, mathjaxScripts,
    equations: document.querySelectorAll('mjx-container').length,
    math: math.length,
    untypeset,
    errors,
    text: clone.textContent,
    rawTables,
    scrollWidth: se.scrollWidth,
    clientWidth: se.clientWidth,
    column: Math.round(article.getBoundingClientRect().width),
    columnRight: Math.round(limit - 1),
    wide: outer,
    tables: article.querySelectorAll('table').length,
    images: imgs.map(i => ({
      src: i.currentSrc || i.src,
      ok: i.complete && i.naturalWidth > 0,
      natural: i.naturalWidth,
      shown: i.getBoundingClientRect().width,
      inArticle: article.contains(i),
    })),
    links,
    title: document.title,
  };
}
"""


def _check_page(page, state, html, base, path, ids, shots=None):
    rel = path.relative_to(html).as_posix()
    state.reset()
    problems = []
    redirect = _redirect_target(path)
    if redirect is not None:  # e.g. index.html -> the first page of the book
        target = _internal_target(base + rel, redirect, base)
        problem = ids.check(*target) if target else f"redirect to {redirect!r} leaves the book"
        return {"page": rel, "redirect": redirect, "problems": [problem] if problem else []}
    t0 = time.monotonic()
    for attempt in (1, 2):  # one retry: a time-out on a loaded machine is not a page fault
        try:
            page.goto(base + rel, wait_until="load", timeout=TIMEOUT_MS)
            probe = page.evaluate(_PAGE_PROBE, [MD_ROW.pattern, MD_SEPARATOR.pattern])
            state.wait_idle(page, TIMEOUT_MS)
            break
        except Exception as exc:  # a page that cannot be opened is a failure, not a crash
            if attempt == 2 or "Timeout" not in str(exc):
                return {"page": rel, "problems": [f"could not open: {exc}"], "seconds": 0}
            state.reset()
    final = page.url
    problems += state.errors
    broken = [i["src"] for i in probe["images"] if not i["ok"]]
    problems += [f"image not loaded: {src}" for src in broken]
    problems += _math_problems(probe, base)
    problems += [f"raw Markdown table text: {line[:70]!r}" for line in probe["rawTables"]]
    problems += _overflow_problems(probe)
    figures = _figure_fonts(probe["images"], html, base)
    problems += [f["problem"] for f in figures if f.get("problem")]
    internal = 0
    for href in probe["links"]:
        target = _internal_target(final, href, base)
        if target is None:
            continue
        internal += 1
        file_rel, fragment = target
        problem = ids.check(file_rel, fragment)
        if problem:
            problems.append(f"broken link {href!r}: {problem}")
    source = html / "_sources" / Path(rel).with_suffix(".ipynb")
    if source.is_file():
        downloads = [h for h in probe["links"] if h.split("#")[0].endswith(".ipynb")]
        if not downloads:
            problems.append("no download link to the notebook (.ipynb)")
    screenshots = _element_screenshots(page, rel, shots) if shots is not None else []
    return {
        "page": rel,
        "title": probe["title"],
        "images": len(probe["images"]),
        "figures": figures,
        "tables": probe["tables"],
        "equations": probe["equations"],
        "column_px": probe["column"],
        "links": internal,
        "screenshots": screenshots,
        "seconds": round(time.monotonic() - t0, 2),
        "problems": _dedupe(problems),
    }


def _math_problems(probe, base):
    problems = []
    if probe["math"] and probe["mathjax"] != "typeset":
        problems.append(f"{probe['math']} math elements but MathJax is {probe['mathjax']}")
    if probe["math"] or probe["mathjaxScripts"]:
        local = [s for s in probe["mathjaxScripts"] if s.startswith(base + MATHJAX_PATH)]
        if not local:
            problems.append(
                f"MathJax not loaded from the book's {MATHJAX_PATH}: {probe['mathjaxScripts']}"
            )
        if probe["mathjaxVersion"] not in (None, MATHJAX_VERSION):
            problems.append(f"MathJax {probe['mathjaxVersion']}, not {MATHJAX_VERSION}")
    problems += [f"equation not typeset: {t!r}" for t in probe["untypeset"]]
    problems += [f"MathJax error: {e!r}" for e in probe["errors"]]
    for token in RAW_TEX:
        at = probe["text"].find(token)
        if at >= 0:
            snippet = " ".join(probe["text"][max(0, at - 30) : at + 40].split())
            problems.append(f"raw TeX {token!r} left in the text: ...{snippet}...")
    return problems


def _overflow_problems(probe):
    problems = []
    if probe["scrollWidth"] > probe["clientWidth"]:
        problems.append(
            f"the page scrolls sideways at {VIEWPORT['width']} px "
            f"(scrollWidth {probe['scrollWidth']} > clientWidth {probe['clientWidth']})"
        )
    for w in probe["wide"]:
        problems.append(
            f"wider than the {probe['column']} px column: <{w['what']}> {w['width']} px "
            f"reaching {w['right']} px > {probe['columnRight']} px ({w['text']!r})"
        )
    return problems


def _figure_fonts(images, html, base):
    """Displayed size of the smallest text of every raster figure in the article."""
    out = []
    for img in images:
        if not (img["ok"] and img["inArticle"] and img["natural"]):
            continue
        path = _local_file(img["src"], html, base)
        if path is None or path.suffix.lower() != ".png":
            continue
        meta = png_metadata(path.read_bytes())
        verdict = displayed_font(meta, img["natural"], img["shown"])
        entry = {"src": path.relative_to(html).as_posix(), **verdict}
        if verdict["font_px"] < MIN_FONT_PX - 0.05:
            how = "recorded" if verdict["recorded"] else "assumed, not recorded in the PNG"
            entry["problem"] = (
                f"figure text {verdict['font_px']:.1f} px < {MIN_FONT_PX:g} px: {entry['src']} "
                f"({verdict['font_pt']:g} pt {how}, {verdict['dpi']:g} dpi, "
                f"{img['natural']} px shown at {img['shown']:.0f} px)"
            )
        out.append(entry)
    return out


def displayed_font(meta, natural, shown):
    """Size [px] at which a figure's smallest text is displayed.

    ``meta`` is :func:`png_metadata` of the PNG, ``natural`` its width in
    pixels, ``shown`` its displayed width in CSS pixels.
    """
    recorded = FONT_KEY in meta
    pt = float(meta[FONT_KEY]) if recorded else ASSUMED_FONT_PT
    dpi = float(meta.get(DPI_KEY) or meta.get("pHYs_dpi") or 72.0)
    scale = shown / natural if natural else 1.0
    return {
        "font_pt": pt,
        "dpi": round(dpi, 2),
        "scale": round(scale, 4),
        "font_px": round(pt * dpi / 72.0 * scale, 2),
        "recorded": recorded,
    }


def png_metadata(data):
    """Text entries (tEXt, zTXt, iTXt) of a PNG, and its pHYs resolution as ``pHYs_dpi``."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return {}
    out, at = {}, 8
    while at + 8 <= len(data):
        (length,) = struct.unpack(">I", data[at : at + 4])
        kind, body = data[at + 4 : at + 8], data[at + 8 : at + 8 + length]
        at += 12 + length
        if kind == b"tEXt":
            key, _, value = body.partition(b"\0")
            out[key.decode("latin-1")] = value.decode("latin-1")
        elif kind == b"zTXt":
            key, _, rest = body.partition(b"\0")
            out[key.decode("latin-1")] = zlib.decompress(rest[1:]).decode("latin-1")
        elif kind == b"iTXt":
            key, _, rest = body.partition(b"\0")
            compressed, rest = rest[0], rest[2:]
            _lang, _, rest = rest.partition(b"\0")
            _tkey, _, text = rest.partition(b"\0")
            out[key.decode("latin-1")] = (zlib.decompress(text) if compressed else text).decode()
        elif kind == b"pHYs" and len(body) == 9:
            x, _y, unit = struct.unpack(">IIB", body)
            if unit == 1:  # pixels per metre
                out["pHYs_dpi"] = x * 0.0254
        elif kind == b"IEND":
            break
    return out


def raw_markdown_lines(text):
    """Lines of visible text that are raw Markdown table rows or separators."""
    return [
        line.strip() for line in text.split("\n") if MD_ROW.match(line) or MD_SEPARATOR.search(line)
    ]


def _local_file(src, html, base):
    if not src.startswith(base):
        return None
    rel = urllib.parse.unquote(urllib.parse.urlparse(src).path)[1:]
    path = (html / rel).resolve()
    return path if path.is_file() and html in path.parents else None


def _element_screenshots(page, rel, out):
    """Screenshots of the page's first tables and figures, as a reader sees them."""
    slug = rel.removesuffix(".html").replace("/", "__")
    taken = []
    # the sticky header would cover the top of an element taller than the window
    page.add_style_tag(
        content=".skip-link, .bd-header, .bd-header-article, header "
        "{ visibility: hidden !important; }"
    )
    for kind, selector in (
        ("table", "article.bd-article table"),
        ("figure", "article.bd-article img"),
    ):
        items = page.locator(selector)
        for k in range(min(items.count(), SHOTS_PER_PAGE)):
            item = items.nth(k)
            try:
                if not item.is_visible():
                    continue
                item.scroll_into_view_if_needed(timeout=5000)
                name = f"{slug}--{kind}-{k + 1}.png"
                # the scroll box around a wide table, so the shot shows what is visible
                box = item.locator(
                    "xpath=ancestor::div[contains(@class,'nvh-table-box') or "
                    "contains(@class,'pst-scrollable-table-container')][1]"
                )
                target = box if kind == "table" and box.count() else item
                target.screenshot(path=str(out / name), timeout=10000)
                taken.append(name)
            except Exception:  # noqa: BLE001 - a screenshot is evidence, not a check
                continue
    return taken


def _front_page(page, state, base, html, out):
    """Open the root URL (redirects to the first page), check the scoreboard, screenshot."""
    state.reset()
    rel = _redirect_target(html / "index.html") or "index.html"
    page.goto(base + rel, wait_until="load", timeout=TIMEOUT_MS)
    page.evaluate(_PAGE_PROBE, [MD_ROW.pattern, MD_SEPARATOR.pattern])
    problems = list(state.errors)
    table = page.evaluate(
        """() => {
      const section = document.querySelector('section#reproduction-scoreboard');
      if (!section) { return null; }
      // the per-paper summary comes first; the table of every row has paper/ours/status
      const tables = Array.from(section.querySelectorAll('table')).map(t => ({
        rows: t.querySelectorAll('tbody tr').length,
        header: Array.from(t.querySelectorAll('thead th')).map(th => th.textContent.trim()),
      }));
      if (!tables.length) { return {rows: 0, header: []}; }
      const full = tables.find(t => ['paper', 'ours', 'status'].every(
        h => t.header.map(x => x.toLowerCase()).includes(h)));
      return full || tables[0];
    }"""
    )
    # the per-paper counts must be visible without scrolling (issue: "at a glance")
    summary = page.evaluate(
        """() => {
      const t = document.querySelector('section#reproduction-scoreboard table.nvh-summary');
      if (!t) { return null; }
      return {rows: t.querySelectorAll('tbody tr').length,
              bottom: t.getBoundingClientRect().bottom + window.scrollY,
              height: window.innerHeight};
    }"""
    )
    if summary is None:
        problems.append("front page: no per-paper scoreboard summary (table.nvh-summary)")
    elif summary["rows"] < 4 or summary["bottom"] > summary["height"]:
        problems.append(
            f"front page: the summary ({summary['rows']} papers) ends at "
            f"{summary['bottom']:.0f} px, below the fold ({summary['height']} px)"
        )
    if table is None:
        problems.append("front page has no 'Reproduction scoreboard' section")
    elif table["rows"] == 0:
        problems.append("front page: the scoreboard section has no table rows")
    elif not {"paper", "ours", "status"} <= {h.lower() for h in table["header"]}:
        problems.append(f"front page: scoreboard table header is {table['header']}")
    page.screenshot(path=str(out / "front_page.png"), full_page=True)
    return {
        "page": f"(front page) {rel}",
        "scoreboard_rows": 0 if not table else table["rows"],
        "problems": problems,
    }


def _figure_screenshot(page, state, url, out):
    state.reset()
    page.goto(url, wait_until="load", timeout=TIMEOUT_MS)
    page.evaluate(_PAGE_PROBE, [MD_ROW.pattern, MD_SEPARATOR.pattern])
    page.screenshot(path=str(out / "figures_page.png"), full_page=True)
    # the first figure with its surroundings, as a reader scrolling to it sees it
    first = page.locator("main img").first
    if first.count():
        first.scroll_into_view_if_needed()
        page.screenshot(path=str(out / "figures_first_figure.png"))


# -- self-test: every check fails on a page made to fail it ---------------------------


def self_test(chromium):
    """Run the page checks on pages made to fail each of them; 0 when every check bites."""
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        html = Path(tmp).resolve()
        expected = _write_fixtures(html)
        server = _serve(html)
        base = f"http://127.0.0.1:{server.server_address[1]}/"
        failures = []
        try:
            with sync_playwright() as pw:
                browser = pw.chromium.launch(
                    executable_path=chromium, headless=True, args=CHROMIUM_ARGS
                )
                page = browser.new_context(viewport=VIEWPORT, device_scale_factor=1).new_page()
                state = _Listeners(page, base)
                ids = _IdCache(html)
                for name, fragment in expected.items():
                    result = _check_page(page, state, html, base, html / name, ids)
                    got = result["problems"]
                    if fragment is None:
                        # the passing page must also have had its equation typeset
                        ok = not got and result["equations"] >= (
                            1 if (html / "_static").exists() else 0
                        )
                    else:
                        ok = any(fragment in p for p in got)
                    status = "ok  " if ok else "FAIL"
                    want = "passes" if fragment is None else f"fails with {fragment!r}"
                    print(f"{status} self-test {name}: {want}; problems: {got}")
                    if not ok:
                        failures.append(name)
                browser.close()
        finally:
            server.shutdown()
    if failures:
        print(f"browser check self-test: {len(failures)} check(s) did not behave: {failures}")
        return 1
    print(f"browser check self-test: all {len(expected)} cases behave")
    return 0


def _page(body, head=""):
    # the book's structure: an article as wide as the text column (688 px)
    return f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>t</title>
<style>body {{ margin: 0; font: 16px sans-serif; }}
article.bd-article {{ width: 688px; margin-left: 300px; }}
.box {{ overflow-x: auto; max-width: 100%; }}</style>{head}</head>
<body><main><article class="bd-article">{body}</article></main></body></html>"""


def _png(path, width_px, font_pt, record=True):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(width_px / 100, 2.0), dpi=100)
    ax.plot([0, 1], [0, 1])
    ax.tick_params(labelsize=font_pt)
    ax.set_xlabel("time [s]", fontsize=font_pt)
    meta = {FONT_KEY: f"{font_pt:g}", DPI_KEY: "100"} if record else {}
    fig.savefig(path, dpi=100, metadata=meta)
    plt.close(fig)


def _write_fixtures(html):
    """Pages for the self-test; returns page -> expected problem fragment (None: passes)."""
    mathjax = _mathjax_copy(html)
    mj = '<script async src="_static/mathjax/tex-mml-chtml.js"></script>' if mathjax else ""
    (html / "index.html").write_text(_page("<p>index</p>"))
    _png(html / "small.png", 600, 8)  # 8 pt at 100 dpi, shown 1:1: 11 px
    _png(html / "wide.png", 2000, 8)  # shown at 688 px: 3.8 px
    _png(html / "wide_unrecorded.png", 1600, 10, record=False)  # assumed 8 pt: 4.8 px
    pages = {
        "good.html": (
            _page(
                '<div class="box"><table><thead><tr><th>a</th></tr></thead>'
                "<tbody><tr><td>|H|</td></tr></tbody></table></div>"
                '<div class="box"><pre>' + "x = 1  # " + "long " * 80 + "</pre></div>"
                '<div class="box" style="width:688px"><div style="width:2000px">wide</div></div>'
                '<img src="small.png">'
                + ('<div class="math notranslate nohighlight">\\[x^2 + 1\\]</div>' if mj else ""),
                mj,
            ),
            None,
        ),
        "raw_table.html": (
            _page("<p>| a | b |\n|\u2014|\u2014|\n| 1 | 2 |</p>"),
            "raw Markdown table text",
        ),
        "raw_separator.html": (_page("<p>text |---|---| text</p>"), "raw Markdown table text"),
        "page_overflow.html": (_page('<div style="width:2400px">wide</div>'), "scrolls sideways"),
        "column_overflow.html": (
            _page('<div style="width:900px">a table that runs into the margin</div>'),
            "wider than the 688 px column",
        ),
        "tiny_figure.html": (_page('<img src="wide.png" style="max-width:100%">'), "figure text"),
        "unrecorded_figure.html": (
            _page('<img src="wide_unrecorded.png" style="max-width:100%">'),
            "assumed, not recorded",
        ),
        "external.html": (
            _page('<img src="https://cdn.example.invalid/logo.png">'),
            "external request blocked",
        ),
        "raw_tex.html": (_page("<p>the mass \\(m\\) moves</p>"), "raw TeX"),
        "cdn_mathjax.html": (
            _page(
                '<div class="math notranslate nohighlight">\\[x^2\\]</div>',
                '<script async src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js">'
                "</script>",
            ),
            "MathJax not loaded from the book",
        ),
        "untypeset.html": (
            _page('<span class="math notranslate nohighlight">\\(m\\)</span>'),
            "MathJax is absent",
        ),
    }
    if not mathjax:
        print("self-test: the pinned MathJax is not installed; the typeset case is left out")
    for name, (text, _fragment) in pages.items():
        (html / name).write_text(text)
    return {name: fragment for name, (_text, fragment) in pages.items()}


def _mathjax_copy(html):
    """Link the pinned MathJax (book/_ext/local_mathjax.py) into the fixture folder."""
    sys.path.insert(0, str(ROOT / "book" / "_ext"))
    try:
        from local_mathjax import mathjax_folder

        folder = mathjax_folder()
    except Exception:  # noqa: BLE001 - the fixture then has no typeset case
        return False
    finally:
        sys.path.pop(0)
    (html / "_static").mkdir()
    (html / "_static" / "mathjax").symlink_to(folder, target_is_directory=True)
    return True


# -- links -------------------------------------------------------------------------


def _internal_target(page_url, href, base):
    """Return ``(file relative to the build, fragment)`` for a local link, else None."""
    if not href or href.startswith(("mailto:", "javascript:", "data:")):
        return None
    url = urllib.parse.urljoin(page_url, href)
    if not url.startswith(base):
        return None
    parsed = urllib.parse.urlparse(url)
    rel = urllib.parse.unquote(parsed.path)[1:]
    if rel == "" or rel.endswith("/"):
        rel += "index.html"
    return rel, urllib.parse.unquote(parsed.fragment)


class _IdParser(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids = set()

    def handle_starttag(self, tag, attrs):
        for key, value in attrs:
            if key in ("id", "name") and value:
                self.ids.add(value)


class _IdCache:
    """Existence of files and of element ids in the built HTML, read once each."""

    def __init__(self, html):
        self.html = html
        self.cache = {}

    def check(self, rel, fragment):
        path = self.html / rel
        if not path.is_file():
            return f"{rel} does not exist"
        if not fragment or path.suffix != ".html":
            return None
        if rel not in self.cache:
            parser = _IdParser()
            parser.feed(path.read_text(encoding="utf-8", errors="replace"))
            self.cache[rel] = parser.ids
        if fragment not in self.cache[rel]:
            return f"no id {fragment!r} in {rel}"
        return None


# -- setup -------------------------------------------------------------------------


_REFRESH = re.compile(r"<meta[^>]+http-equiv=[\"']refresh[\"'][^>]+url=([^\"'>\s]+)", re.IGNORECASE)


def _redirect_target(path):
    """The URL a redirect page (``<meta http-equiv="refresh">``) sends to, or None."""
    head = path.read_text(encoding="utf-8", errors="replace")[:2000]
    match = _REFRESH.search(head)
    return match.group(1) if match else None


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


class _Server(http.server.ThreadingHTTPServer):
    daemon_threads = True

    def handle_error(self, request, client_address):
        # the browser closing a connection early (navigation) is not an error
        if not isinstance(sys.exc_info()[1], ConnectionError):
            super().handle_error(request, client_address)


def _serve(directory):
    handler = functools.partial(_QuietHandler, directory=str(directory))
    server = _Server(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def _dedupe(items):
    return list(dict.fromkeys(items))


def _fatal(message):
    print(f"browser check: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
