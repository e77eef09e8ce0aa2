#!/usr/bin/env python3
"""Browser end-to-end test: serves the release page (dist/) on a free loopback port, drives
Debian's Chromium through chromedriver (plain WebDriver over HTTP, stdlib only) and checks what a
user sees. Screenshots go to target/e2e/. Ends with 'e2e: N passed, M failed'."""
import base64
import functools
import http.server
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DIST = os.path.join(ROOT, "dist")
OUT = os.path.join(ROOT, "target", "e2e")
CHROMEDRIVER = os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver")
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript"}

    def log_message(self, *args):
        pass


def serve(port):
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", port), functools.partial(Handler, directory=DIST))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd


class Driver:
    def __init__(self, port):
        self.base = f"http://127.0.0.1:{port}"
        self.profile = tempfile.mkdtemp(prefix="stokesbed-chrome-")
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM, "args": [
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-dev-shm-usage", "--window-size=1280,900", f"--user-data-dir={self.profile}"]},
            "goog:loggingPrefs": {"browser": "ALL"}}}}
        self.sid = self.call("POST", "/session", caps)["sessionId"]

    def call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=60) as r:
                return json.loads(r.read() or b"{}").get("value")
        except urllib.error.HTTPError as e:
            raise RuntimeError(f"webdriver {method} {path}: {e.read()[:500]!r}") from None

    def s(self, method, path, body=None):
        return self.call(method, f"/session/{self.sid}{path}", body)

    def go(self, url):
        self.s("POST", "/url", {"url": url})

    def js(self, script, *args):
        return self.s("POST", "/execute/sync", {"script": script, "args": list(args)})

    def screenshot(self, name):
        os.makedirs(OUT, exist_ok=True)
        path = os.path.join(OUT, name)
        with open(path, "wb") as f:
            f.write(base64.b64decode(self.s("GET", "/screenshot")))
        return path

    def console(self):
        try:
            return self.s("POST", "/se/log", {"type": "browser"}) or []
        except RuntimeError:
            return []

    def quit(self):
        try:
            self.s("DELETE", "")
        finally:
            shutil.rmtree(self.profile, ignore_errors=True)


def status(d):
    return d.js("const e = document.getElementById('status'); return e ? e.textContent : '';") or ""


def sim_time(text):
    """The number after 't = ' in #status, or None."""
    if "t = " not in text:
        return None
    try:
        return float(text.split("t = ", 1)[1].split()[0])
    except ValueError:
        return None


def wait_for(pred, timeout, what):
    end = time.time() + timeout
    last = None
    while time.time() < end:
        last = pred()
        if last:
            return last
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout}s waiting for {what}")


CHART_INK = """
const c = document.getElementById(arguments[0]);
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let n = 0;
for (let i = 0; i < d.length; i += 4) if (d[i] < 200 || d[i+1] < 200 || d[i+2] < 200) n++;
return n;"""


def main():
    if not os.path.exists(os.path.join(DIST, "index.html")):
        print("dist/index.html missing: build the release page first (trunk build --release)")
        return 1
    web_port, drv_port = free_port(), free_port()
    httpd = serve(web_port)
    log = open(os.path.join(tempfile.gettempdir(), "stokesbed-chromedriver.log"), "w")
    drv = subprocess.Popen([CHROMEDRIVER, f"--port={drv_port}"], stdout=log, stderr=log)
    results = []
    try:
        wait_for(lambda: _up(drv_port), 20, "chromedriver")
        d = Driver(drv_port)
        url = f"http://127.0.0.1:{web_port}/"

        def check(name, fn):
            t0 = time.time()
            try:
                fn()
                results.append((name, True, ""))
                print(f"e2e {name} ... ok ({time.time() - t0:.1f}s)")
            except Exception as e:  # report and go on with the next check
                results.append((name, False, str(e)))
                print(f"e2e {name} ... FAILED: {e}")
                d.screenshot(f"failed-{name}.png")

        def first_frame():
            t0 = time.time()
            d.go(url)
            wait_for(lambda: (sim_time(status(d)) or 0) > 0, 20, "#status to show t > 0")
            print(f"    first t > 0 after {time.time() - t0:.2f}s: {status(d)!r}")
            assert "steps/s" in status(d), status(d)
            time.sleep(0.3)
            print("    screenshot while settling:", d.screenshot("page-settling.png"))

        def time_advances():
            a = sim_time(status(d))
            wait_for(lambda: sim_time(status(d)) > a + 1.0, 20, "t to advance")
            ink = d.js(CHART_INK, "chart-com")
            assert ink > 500, f"the chart is nearly blank ({ink} pixels)"
            ink = d.js(CHART_INK, "cell")
            assert ink > 2000, f"the cell is nearly blank ({ink} pixels)"
            time.sleep(1.0)
            print("    screenshot:", d.screenshot("page.png"))

        def pause_stops_time():
            d.js("document.getElementById('play').click();")
            wait_for(lambda: "paused" in status(d), 10, "paused")
            a = sim_time(status(d))
            time.sleep(1.0)
            assert sim_time(status(d)) == a, "time moved while paused"
            d.js("document.getElementById('play').click();")
            wait_for(lambda: sim_time(status(d)) > a, 10, "time to move again")

        def malformed_message_reported():
            d.js("window.stokesbedSend('{this is not json');")
            wait_for(lambda: "malformed message" in status(d), 10, "the malformed-message error in #status")
            a = sim_time(status(d))
            wait_for(lambda: sim_time(status(d)) > a, 10, "the run to go on after a bad message")

        def panic_reported_and_survived():
            d.js("window.stokesbedSend(JSON.stringify({type: 'InjectPanic'}));")
            wait_for(lambda: "panic" in status(d), 10, "the panic in #status")
            print(f"    after the panic: {status(d)!r}")
            a = sim_time(status(d))
            d.js("document.getElementById('play').click();")  # pause
            d.js("document.getElementById('play').click();")  # run again: the worker recovers
            wait_for(lambda: (sim_time(status(d)) or 0) > a + 0.5, 15, "the worker to run again after the panic")

        check("first_frame", first_frame)
        check("time_advances", time_advances)
        check("pause_stops_time", pause_stops_time)
        check("malformed_message_reported", malformed_message_reported)
        check("panic_reported_and_survived", panic_reported_and_survived)
        severe = [e for e in d.console() if e.get("level") == "SEVERE" and "favicon" not in e.get("message", "")
                  and "injected panic" not in e.get("message", "") and "unreachable" not in e.get("message", "")]
        if severe:
            print("    browser console errors:", *[e["message"][:300] for e in severe], sep="\n      ")
        d.quit()
    finally:
        drv.terminate()
        httpd.shutdown()
    passed = sum(1 for r in results if r[1])
    failed = len(results) - passed
    print(f"e2e: {passed} passed, {failed} failed")
    return 0 if failed == 0 and results else 1


def _up(port):
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/status", timeout=2) as r:
            return json.loads(r.read())["value"]["ready"]
    except Exception:
        return False


if __name__ == "__main__":
    sys.exit(main())
