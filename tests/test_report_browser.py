"""report.html in a real browser: headless Chromium loads every image, logs no error.

Needs the Debian packages ``chromium`` and ``chromium-driver`` and the Python package
``selenium`` (CI installs them); the ``browser`` fixture (conftest.py) skips with the reason
when any is missing.
"""

from __future__ import annotations

from pathlib import Path


def test_report_images_load_without_console_errors(browser):
    from test_paper import quick_paper_output

    run = quick_paper_output()
    report = Path(run.out / "report.html").resolve()
    browser.get(report.as_uri())
    browser.implicitly_wait(2)
    images = browser.execute_script(
        "return Array.from(document.images).map(i => [i.complete, i.naturalWidth, i.alt]);"
    )
    n_figures = sum(len(s.figures) for s in run.stages)
    assert len(images) == n_figures > 0
    broken = [alt for complete, width, alt in images if not (complete and width > 0)]
    assert not broken, f"images that did not load: {broken}"
    errors = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert not errors, errors
    assert "rotbeam" in browser.title
    # every relative link (SVG, PNG, data) points at a file beside the report
    hrefs = browser.execute_script(
        "return Array.from(document.links).map(a => a.getAttribute('href'));"
    )
    local = [h for h in hrefs if not h.startswith("#")]
    assert local
    for h in local:
        assert (report.parent / h).is_file(), h


def test_wide_tables_scroll_inside_the_page(browser):
    """No table makes the page wider than the window: wide ones scroll in their box."""
    from test_paper import quick_paper_output

    run = quick_paper_output()
    browser.get(Path(run.out / "report.html").resolve().as_uri())
    page, window = browser.execute_script(
        "return [document.documentElement.scrollWidth, window.innerWidth];"
    )
    assert page <= window
    boxes = browser.execute_script(
        "return Array.from(document.querySelectorAll('table')).map(t => "
        "[t.id, t.parentElement.className, t.parentElement.clientWidth, t.scrollWidth]);"
    )
    assert boxes and all(cls == "scroll" for _, cls, _, _ in boxes)
    # the adjudication table is wider than its box, so the box scrolls
    wide = [b for b in boxes if b[3] > b[2]]
    assert any(b[0] == "adjudication" for b in wide), boxes
