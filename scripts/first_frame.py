#!/usr/bin/env python3
"""Time to the first drawn frame on a cold load of the release page (docs/BENCHMARKS.md).

Serves a trunk build (dist/) on a free loopback port and loads it N times (default 5) in headless
Chromium through chromedriver, each load in a new browser with a fresh --user-data-dir (an empty
cache: HTML, JS and both wasm binaries are fetched and compiled every time). The page sets
`window.stokesbedFirstFrameMs` to performance.now() when it first draws the cell, i.e. milliseconds
after navigation start; this prints each load's value and their median. Stdlib only.

Usage: python3 scripts/first_frame.py [loads] [--dist DIR]   (build first: trunk build --release)
"""
import functools
import http.server
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHROMEDRIVER = os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver")
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--window-size=1280,900"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript"}

    def log_message(self, *args):
        pass


def call(base, method, path, body=None):
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(base + path, data=data, method=method, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.loads(r.read() or b"{}").get("value")
    except urllib.error.HTTPError as e:
        raise RuntimeError(f"webdriver {method} {path}: {e.read()[:500]!r}") from None


def wait_for(f, timeout, what):
    end = time.time() + timeout
    while time.time() < end:
        try:
            v = f()
            if v:
                return v
        except (OSError, RuntimeError):
            pass
        time.sleep(0.05)
    raise TimeoutError(f"timed out after {timeout} s waiting for {what}")


def cold_load(driver, url):
    """One load in a new browser with an empty profile; returns stokesbedFirstFrameMs."""
    profile = tempfile.mkdtemp(prefix="stokesbed-first-frame-")
    caps = {"capabilities": {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {
        "binary": CHROMIUM, "args": FLAGS + [f"--user-data-dir={profile}"]}}}}
    sid = call(driver, "POST", "/session", caps)["sessionId"]
    try:
        call(driver, "POST", f"/session/{sid}/url", {"url": url})
        js = {"script": "return window.stokesbedFirstFrameMs || null;", "args": []}
        return wait_for(lambda: call(driver, "POST", f"/session/{sid}/execute/sync", js), 60, "the first frame")
    finally:
        try:
            call(driver, "DELETE", f"/session/{sid}")
        finally:
            shutil.rmtree(profile, ignore_errors=True)


def main():
    args = sys.argv[1:]
    dist = os.path.join(ROOT, "dist")
    if "--dist" in args:
        i = args.index("--dist")
        dist = args[i + 1]
        del args[i:i + 2]
    loads = int(args[0]) if args else 5
    if not os.path.exists(os.path.join(dist, "index.html")):
        sys.exit(f"no {dist}/index.html: run trunk build --release first")
    web_port, drv_port = free_port(), free_port()
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", web_port), functools.partial(Handler, directory=dist))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    log = open(os.path.join(tempfile.gettempdir(), "stokesbed-first-frame-chromedriver.log"), "w")
    drv = subprocess.Popen([CHROMEDRIVER, f"--port={drv_port}"], stdout=log, stderr=log)
    driver = f"http://127.0.0.1:{drv_port}"
    try:
        wait_for(lambda: call(driver, "GET", "/status").get("ready"), 20, "chromedriver")
        times = []
        for k in range(loads):
            ms = cold_load(driver, f"http://127.0.0.1:{web_port}/")
            times.append(ms)
            print(f"load {k + 1}: first frame drawn {ms:.0f} ms after navigation start", flush=True)
        sizes = {f: os.path.getsize(os.path.join(dist, f)) for f in sorted(os.listdir(dist)) if f.endswith(".wasm")}
        for f, n in sizes.items():
            print(f"{f}: {n} bytes")
        print(f"median of {loads} cold loads: {statistics.median(times):.0f} ms "
              f"(min {min(times):.0f}, max {max(times):.0f})")
    finally:
        drv.kill()
        drv.wait()
        httpd.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
