"""report.html in a real browser: headless Chromium loads every image, logs no error.

Needs the Debian packages ``chromium`` and ``chromium-driver`` and the Python package
``selenium`` (CI installs them); skipped with the reason when any is missing.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")

pytestmark = [
    pytest.mark.skipif(
        CHROMIUM is None, reason="chromium not installed (apt-get install chromium chromium-driver)"
    ),
    pytest.mark.skipif(
        DRIVER is None, reason="chromedriver not installed (apt-get install chromium-driver)"
    ),
]


@pytest.fixture(scope="module")
def browser():
    webdriver = pytest.importorskip(
        "selenium.webdriver", reason="selenium not installed (pip install selenium)"
    )
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--allow-file-access-from-files",
        "--window-size=1280,1024",
    ):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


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
