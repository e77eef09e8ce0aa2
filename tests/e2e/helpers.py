"""Helpers for the browser end-to-end tests: the HTTP server for dist/, the Chromium driver and a
small wrapper (`Page`) over a selenium session with what the tests need (js, status, params,
set_value, click, key, wait_for, screenshot)."""
import base64
import contextlib
import functools
import http.server
import json
import os
import shutil
import socket
import sys
import tempfile
import threading
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DIST = os.environ.get("STOKESBED_DIST", os.path.join(ROOT, "dist"))
OUT = os.path.join(ROOT, "target", "e2e")
CHROMEDRIVER = os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver")
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
DRIVER_LOG = os.path.join(tempfile.gettempdir(), "stokesbed-chromedriver.log")

# What the tests report beside pass/fail (timings, the cost table, ...), printed in the summary.
NOTES = []


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript"}

    def log_message(self, *args):
        pass


def serve(directory):
    """Serves `directory` on a free 127.0.0.1 port in a daemon thread; returns the server."""
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", free_port()),
                                            functools.partial(Handler, directory=directory))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd


def chromium():
    """A new headless Chromium session with a fresh profile, through Debian's chromedriver.
    Selenium Manager is never asked for anything (explicit driver and browser paths, offline)."""
    os.environ.setdefault("SE_OFFLINE", "1")
    profile = tempfile.mkdtemp(prefix="stokesbed-chrome-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-dev-shm-usage", "--window-size=1280,900", f"--user-data-dir={profile}",
                # The soak test's memory figures: window.gc() and unrounded performance.memory.
                "--js-flags=--expose-gc", "--enable-precise-memory-info"]:
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(executable_path=CHROMEDRIVER, log_output=DRIVER_LOG)
    try:
        driver = webdriver.Chrome(service=service, options=options)
    except Exception:
        shutil.rmtree(profile, ignore_errors=True)
        raise
    driver.set_script_timeout(60)
    driver.set_page_load_timeout(60)
    driver.stokesbed_profile = profile
    return driver


def quit_chromium(driver):
    try:
        driver.quit()
    finally:
        shutil.rmtree(driver.stokesbed_profile, ignore_errors=True)


@contextlib.contextmanager
def release_page(width, height):
    """For scripts/: the release build in DIST served and open in a new headless Chromium at
    width × height (a `Page`, not yet loaded); exits naming the build step if DIST has no page."""
    if not os.path.exists(os.path.join(DIST, "index.html")):
        sys.exit(f"no {DIST}/index.html: run trunk build --release first")
    server = serve(DIST)
    driver = chromium()
    try:
        page = Page(driver, f"http://127.0.0.1:{server.server_address[1]}/")
        page.size(width, height)
        yield page
    finally:
        quit_chromium(driver)
        server.shutdown()


def share_fragment(obj):
    data = base64.urlsafe_b64encode(json.dumps(obj).encode()).decode().rstrip("=")
    return "#s=" + data


def sim_time(text):
    """The number after 't = ' in #status, or None."""
    if "t = " not in text:
        return None
    try:
        return float(text.split("t = ", 1)[1].split()[0])
    except ValueError:
        return None


def wait_for(pred, timeout, what):
    """Polls `pred` every 0.1 s until it returns something truthy (returned) or `timeout` seconds
    pass (AssertionError naming `what`; a callable `what` is evaluated then, with the page's state
    at the timeout)."""
    end = time.time() + timeout
    while time.time() < end:
        last = pred()
        if last:
            return last
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout}s waiting for {what() if callable(what) else what}")


CHART_INK = """
const c = document.getElementById(arguments[0]);
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let n = 0;
for (let i = 0; i < d.length; i += 4) if (d[i] < 200 || d[i+1] < 200 || d[i+2] < 200) n++;
return n;"""

SET = """
const e = document.getElementById(arguments[0]);
e.value = arguments[1];
for (const t of arguments[2]) e.dispatchEvent(new Event(t, {bubbles: true}));"""


class Page:
    """The stokesbed page in one browser session, served at `url`."""

    def __init__(self, driver, url):
        self.driver = driver
        self.url = url
        self.test = ""

    def note(self, msg):
        print(f"    {msg}")
        NOTES.append(f"{self.test}: {msg}")

    def go(self, url):
        self.driver.get(url)

    def fresh(self, fragment=""):
        """Loads the page anew (through about:blank, so a fragment-only change reloads too)."""
        self.go("about:blank")
        self.go(self.url + fragment)

    def size(self, w, h):
        self.driver.set_window_rect(width=w, height=h)

    def js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def text(self, id):
        return self.js("const e = document.getElementById(arguments[0]); return e ? e.textContent : '';", id) or ""

    def status(self):
        return self.text("status")

    def params(self):
        """What the worker says it runs with (#params, echoed in every frame header)."""
        return self.text("params")

    def t(self):
        """The simulated time in #status, or None."""
        return sim_time(self.status())

    def set_value(self, id, value, events=("input", "change")):
        self.js(SET, id, str(value), list(events))

    def click(self, id):
        self.js("document.getElementById(arguments[0]).click();", id)

    def key(self, k):
        self.js("document.body.dispatchEvent(new KeyboardEvent('keydown', {key: arguments[0], bubbles: true}));", k)

    def visible(self, id):
        return self.js("return !document.getElementById(arguments[0]).hidden;", id)

    def confirm_restart(self):
        """Waits for the restart prompt and says yes."""
        wait_for(lambda: self.visible("confirm"), 5, "the confirm prompt")
        self.click("confirm-yes")

    def wait_for(self, pred, timeout, what):
        return wait_for(pred, timeout, what)

    def wait_running(self, timeout=15):
        wait_for(lambda: (self.t() or 0) > 0, timeout, lambda: f"t > 0 (status {self.status()!r})")

    def screenshot(self, name):
        os.makedirs(OUT, exist_ok=True)
        path = os.path.join(OUT, name)
        self.driver.save_screenshot(path)
        return path

    def phone_screenshot(self, name):
        """A screenshot at phone width (390 × 844), then back to the desktop size; returns the
        path and the page's width at phone size (wider than the screen: it scrolls sideways)."""
        self.size(390, 844)
        time.sleep(0.8)
        path = self.screenshot(name)
        wide = self.js("return document.documentElement.scrollWidth;")
        self.size(1280, 900)
        return path, wide

    def console(self):
        try:
            return self.driver.get_log("browser") or []
        except Exception:
            return []
