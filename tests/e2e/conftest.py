"""Fixtures for the browser end-to-end tests.

- `server` (session): dist/ (or $STOKESBED_DIST) served on a free 127.0.0.1 port; its base URL.
- `browser` (session): one headless Chromium session shared by the tests.
- `tab` (function): a `helpers.Page` on the shared browser, as the previous test left it; for
  tests that load the page themselves (`tab.fresh()`, `tab.fresh("#s=...")`).
- `page` (function): the same, but loaded and running (t > 0) first if it is not; reloaded after
  a failed test, so one failure does not cascade into the next tests.
- `fresh_page` (function): a factory `fresh_page(fragment="")` opening the page (URL + fragment)
  in a new Chromium session with a fresh profile; those sessions end with the test.

A failing test leaves target/e2e/failed-<name>.png (cleared when a run starts). Severe browser console messages of the shared
session (the expected ones filtered out) are listed in the summary, as are the tests' notes."""
import os

import pytest

import helpers
from helpers import DIST, Page

RELOAD = pytest.StashKey[bool]()
CONSOLE = pytest.StashKey[list]()
EXPECTED_CONSOLE = ("favicon", "injected panic", "unreachable")


def pytest_sessionstart(session):
    """Failure screenshots are of the latest run only."""
    for name in os.listdir(helpers.OUT) if os.path.isdir(helpers.OUT) else []:
        if name.startswith("failed-") and name.endswith(".png"):
            os.remove(os.path.join(helpers.OUT, name))


@pytest.fixture(scope="session")
def server():
    if not os.path.exists(os.path.join(DIST, "index.html")):
        pytest.fail(f"{DIST}/index.html missing: build the release page first (trunk build --release)",
                    pytrace=False)
    httpd = helpers.serve(DIST)
    yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture(scope="session")
def browser(request, server):
    driver = helpers.chromium()
    yield driver
    try:
        request.config.stash[CONSOLE] = [
            e for e in Page(driver, server).console()
            if e.get("level") == "SEVERE" and not any(s in e.get("message", "") for s in EXPECTED_CONSOLE)]
    finally:
        helpers.quit_chromium(driver)


@pytest.fixture
def tab(request, browser, server):
    p = Page(browser, server)
    p.test = request.node.name
    return p


@pytest.fixture
def page(request, tab):
    stash = request.config.stash
    if stash.get(RELOAD, False) or not tab.driver.current_url.startswith(tab.url):
        stash[RELOAD] = False
        tab.size(1280, 900)
        tab.fresh()
        tab.wait_running()
    return tab


@pytest.fixture
def fresh_page(request, server):
    drivers = []

    def open_page(fragment=""):
        driver = helpers.chromium()
        drivers.append(driver)
        p = Page(driver, server)
        p.test = request.node.name
        p.go(server + fragment)
        return p

    yield open_page
    for driver in drivers:
        helpers.quit_chromium(driver)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    rep = yield
    if rep.failed and rep.when in ("setup", "call"):
        item.config.stash[RELOAD] = True
        tab = item.funcargs.get("tab") if hasattr(item, "funcargs") else None
        if tab is not None:
            try:
                path = tab.screenshot(f"failed-{item.name.removeprefix('test_')}.png")
                rep.sections.append(("failure screenshot", path))
            except Exception:
                pass
    return rep


def pytest_terminal_summary(terminalreporter, config):
    if helpers.NOTES:
        terminalreporter.section("e2e notes")
        for n in helpers.NOTES:
            terminalreporter.line(n)
    severe = config.stash.get(CONSOLE, [])
    if severe:
        terminalreporter.section("browser console errors")
        for e in severe:
            terminalreporter.line(e["message"][:300])
