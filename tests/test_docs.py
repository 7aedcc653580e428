"""The documentation builds (MkDocs, strict: any warning fails) and its maths is rendered.

Needs the ``docs`` extra (``mkdocs``, ``mkdocstrings[python]``, ``latex2mathml``); skipped
with the reason when it is not installed. The browser check also needs Chromium (see the
``browser`` fixture in conftest.py).
"""

from __future__ import annotations

import re
import subprocess
import sys
import unicodedata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# What raw TeX looks like in a page's text: the arithmatex delimiters, $$ blocks, or a
# control word such as \frac or \beta.
RAW_TEX = re.compile(r"\\[()\[\]]|\$\$|\\[A-Za-z]+")

# The page's visible text without code (a code block may hold a legitimate backslash).
_TEXT_WITHOUT_CODE = """
const body = document.body.cloneNode(true);
body.querySelectorAll('pre, code, script, style').forEach(e => e.remove());
return body.innerText;
"""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The site, built once with ``mkdocs build --strict``."""
    reason = "docs extra not installed (pip install '.[docs]')"
    for module in ("mkdocs", "mkdocstrings", "latex2mathml"):
        pytest.importorskip(module, reason=reason)
    site = tmp_path_factory.mktemp("docs") / "site"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "mkdocs",
            "build",
            "--strict",
            "-q",
            "-f",
            str(ROOT / "mkdocs.yml"),
            "-d",
            str(site),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return site


def test_docs_build_strict(site):
    for page in (
        "index.html",
        "theory.html",
        "errata.html",
        "api.html",
        "examples.html",
        "blade-engineer.html",
    ):
        assert (site / page).is_file(), page
    api = (site / "api.html").read_text(encoding="utf-8")
    for name in ("hub_beam_model", "run_paper", "period_integral_frequency", "frequency_response"):
        assert name in api, f"{name} missing from the API reference"
    examples = (site / "examples.html").read_text(encoding="utf-8")
    assert "PM_LINEAR_RATIO" in examples  # the example sources are included, not copied
    for page in site.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        assert "cdnjs" not in text and "mathjax" not in text.lower(), page
        # every arithmatex fragment was converted to MathML (docs/hooks/mathml.py)
        assert not re.search(r'class="arithmatex">\s*\\[(\[]', text), page
    theory = (site / "theory.html").read_text(encoding="utf-8")
    assert theory.count("<math ") > 50
    assert theory.count('display="block"') >= 8  # the display equations stay displayed


def test_headings_make_valid_anchors():
    """A heading that starts with a digit gives an id that the theme's scrollspy
    rejects as a CSS selector (a JavaScript error on that page)."""
    bad = [
        f"{md.name}:{n}: {line.strip()}"
        for md in sorted((ROOT / "docs").glob("*.md"))
        for n, line in enumerate(md.read_text(encoding="utf-8").splitlines(), 1)
        if re.match(r"#+\s+\d", line)
    ]
    assert not bad, "start these headings with a word:\n" + "\n".join(bad)


def _pages(site):
    """The built pages (not the search plugin's or the theme's own HTML)."""
    return sorted(
        p for p in site.rglob("*.html") if p.name != "404.html" and "search" not in p.parts
    )


def test_no_raw_tex_visible_in_chromium(site, browser):
    pages = _pages(site)
    assert len(pages) >= 8
    for page in pages:
        browser.get(page.as_uri())
        text = browser.execute_script(_TEXT_WITHOUT_CODE)
        raw = sorted(set(RAW_TEX.findall(text)))
        assert not raw, f"{page.relative_to(site)} shows raw TeX: {raw}"
        errors = [e["message"] for e in browser.get_log("browser") if e["level"] == "SEVERE"]
        assert not errors, f"{page.relative_to(site)}: {errors}"
    browser.get((site / "theory.html").as_uri())
    text = browser.execute_script("return document.body.innerText;")
    assert not RAW_TEX.search(text)
    # the maths is there as rendered symbols (Chromium reports identifiers in their
    # mathematical italic code points, U+1D6FD for beta: NFKC maps them back)
    plain = unicodedata.normalize("NFKC", text)
    for symbol in ("β", "θ", "ζ", "ε", "∫", "Ω"):
        assert symbol in plain, symbol
    # Chromium lays the MathML out (an unsupported <math> would have no box)
    sizes = browser.execute_script(
        "return Array.from(document.querySelectorAll('math'))"
        ".map(m => [m.getBoundingClientRect().width, m.getBoundingClientRect().height]);"
    )
    assert len(sizes) > 50
    assert all(w > 0 and h > 0 for w, h in sizes)
    # a display equation with a fraction is taller than a line of text
    tallest = max(h for _, h in sizes)
    line = browser.execute_script(
        "return parseFloat(getComputedStyle(document.querySelector('p')).lineHeight) || 20;"
    )
    assert tallest > 1.5 * line


def test_the_site_is_navigated_from_the_file_system(site, browser):
    """Opened as files (no server), every link of every page leads to a page, never a
    folder (a folder shows its listing under file://); the blade engineer reaches the
    start page and the Campbell section from the home page through the navigation."""
    from selenium.webdriver.common.by import By

    pages = _pages(site)
    for page in pages:
        for href in BeautifulLinks(page).links:
            target = (page.parent / href.split("#")[0]).resolve()
            assert target.is_file(), f"{page.relative_to(site)} -> {href}"
    browser.get((site / "index.html").as_uri())
    nav = [
        a.get_attribute("textContent").strip()
        for a in browser.find_elements(By.CSS_SELECTOR, ".navbar-nav > li > a")
    ]
    assert nav[:4] == ["Home", "Blade engineers", "The paper's beam", "Tools"], nav
    link = browser.find_element(By.LINK_TEXT, "start here")
    link.click()
    assert browser.current_url.endswith("/blade-engineer.html")
    assert browser.find_element(By.TAG_NAME, "h1").text.startswith("For blade engineers")
    images = browser.execute_script(
        "return Array.from(document.images).map(i => [i.complete, i.naturalWidth]);"
    )
    assert images and all(c and w > 0 for c, w in images)
    # through the navigation bar's menu (the theme's own script, no network)
    browser.find_element(By.LINK_TEXT, "Blade engineers").click()
    browser.find_element(By.LINK_TEXT, "Your blade (modes, Campbell)").click()
    assert browser.current_url.endswith("/blade.html")
    assert "Index of" not in browser.title
    assert browser.find_element(By.ID, "campbell-diagrams")


class BeautifulLinks:
    """The relative ``href``s of one built page (the HTML parser of the standard library)."""

    def __init__(self, page):
        from html.parser import HTMLParser

        links: list[str] = []

        class _Parser(HTMLParser):
            def handle_starttag(self, tag, attrs):
                href = dict(attrs).get("href")
                if tag == "a" and href and not href.startswith(("#", "http:", "https:", "mailto:")):
                    links.append(href)

        _Parser().feed(page.read_text(encoding="utf-8"))
        self.links = [h for h in links if h.split("#")[0]]
