"""Shared fixtures and the ``slow`` marker.

Tests marked ``slow`` are exhaustive versions of checks that also run in a reduced,
unmarked form; they are skipped unless ``ROTBEAM_FULL=1``, which CI sets (the slow
set adds about 4 minutes on two cores).
"""

from __future__ import annotations

import os
import shutil

import pytest

import rotbeam

FULL = os.environ.get("ROTBEAM_FULL") == "1"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if FULL:
        return
    skip = pytest.mark.skip(reason="exhaustive check: set ROTBEAM_FULL=1 to run")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def table2() -> rotbeam.Blade:
    return rotbeam.TABLE2


@pytest.fixture(scope="module")
def browser():
    """Headless Chromium through selenium, for tests of the HTML that users open.

    Skipped with the reason when the Debian packages ``chromium``, ``chromium-driver`` or
    the Python package ``selenium`` are missing (CI installs them).
    """
    if CHROMIUM is None:
        pytest.skip("chromium not installed (apt-get install chromium chromium-driver)")
    if CHROMEDRIVER is None:
        pytest.skip("chromedriver not installed (apt-get install chromium-driver)")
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
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()
