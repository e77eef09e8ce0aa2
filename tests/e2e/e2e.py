#!/usr/bin/env python3
"""Browser end-to-end test: serves the release page (dist/) on a free loopback port, drives
Debian's Chromium through chromedriver (plain WebDriver over HTTP, stdlib only) and checks what a
user sees. Screenshots go to target/e2e/. Ends with 'e2e: N passed, M failed'."""
import base64
import functools
import http.server
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DIST = os.environ.get("STOKESBED_DIST", os.path.join(ROOT, "dist"))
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

    def size(self, w, h):
        self.s("POST", "/window/rect", {"width": w, "height": h})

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


def text(d, id):
    return d.js("const e = document.getElementById(arguments[0]); return e ? e.textContent : '';", id) or ""


def status(d):
    return text(d, "status")


def params(d):
    """What the worker says it runs with (#params, echoed in every frame header)."""
    return text(d, "params")


SET = """
const e = document.getElementById(arguments[0]);
e.value = arguments[1];
for (const t of arguments[2]) e.dispatchEvent(new Event(t, {bubbles: true}));"""


def set_value(d, id, value, events=("input", "change")):
    d.js(SET, id, str(value), list(events))


def click(d, id):
    d.js("document.getElementById(arguments[0]).click();", id)


def key(d, k):
    d.js("document.body.dispatchEvent(new KeyboardEvent('keydown', {key: arguments[0], bubbles: true}));", k)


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
            first = d.js("return window.stokesbedFirstFrameMs || null;")
            print(f"    first frame drawn {first:.0f} ms after navigation start")
            assert first < 2000, f"first frame after {first:.0f} ms (want < 2000)"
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
            print("    screenshot:", d.screenshot("page-start.png"))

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

        def sliders_apply():
            set_value(d, "in-st", "2.5", ["change"])
            wait_for(lambda: " St 2.5 " in params(d), 10, "the worker to echo St 2.5")
            # The u* slider (range input) applies mid-run: position 500 of 1000 is u* 1.5.
            set_value(d, "range-u", "500")
            wait_for(lambda: "u* 1.5" in params(d), 10, "the worker to echo u* 1.5")
            set_value(d, "in-width", "3.5", ["change"])
            wait_for(lambda: "spout 3.5" in params(d), 10, "the worker to echo the spout width")
            set_value(d, "in-fmax", "20", ["change"])
            wait_for(lambda: "F_max 20" in params(d), 10, "the worker to echo F_max")
            set_value(d, "in-dt", "0.05", ["change"])
            wait_for(lambda: " dt 0.05 " in params(d), 10, "the worker to echo dt")
            set_value(d, "tier", "far-field", ["change"])
            set_value(d, "stepper", "backward-euler", ["change"])
            wait_for(lambda: "far-field · backward-euler" in params(d), 10, "the tier and stepper echo")
            set_value(d, "in-speed", "20", ["change"])
            wait_for(lambda: "20 steps/frame" in params(d), 10, "the speed echo")
            # Out of range: a message beside the control and in #status; the run keeps St 2.5.
            set_value(d, "in-st", "5000", ["change"])
            wait_for(lambda: "between" in text(d, "msg-st"), 5, "the range message beside St")
            assert "St must be between 0.01 and 1000" in status(d), status(d)
            time.sleep(0.3)
            assert " St 2.5 " in params(d), params(d)
            # The worker refuses a bad value sent past the page's checks and keeps the last good one.
            d.js("window.stokesbedSend(JSON.stringify({type: 'Set', key: 'st', value: '-3'}));")
            wait_for(lambda: "kept the last good value" in status(d), 10, "the worker's refusal")
            assert " St 2.5 " in params(d), params(d)
            # A configuration change asks first, then restarts.
            set_value(d, "in-seed", "7", ["change"])
            wait_for(lambda: d.js("return !document.getElementById('confirm').hidden;"), 5, "the confirm prompt")
            assert "restart" in text(d, "confirm-text").lower(), text(d, "confirm-text")
            click(d, "confirm-yes")
            wait_for(lambda: "seed 7" in params(d) and (sim_time(status(d)) or 0) > 0, 15, "the restart with seed 7")
            assert " St 2.5 " in params(d), "a restart keeps the mid-run settings: " + params(d)

        def keyboard_shortcuts():
            wait_for(lambda: "running" in status(d), 10, "running")
            key(d, " ")
            wait_for(lambda: "paused" in status(d), 10, "space to pause")
            a = sim_time(status(d))
            key(d, "s")
            wait_for(lambda: sim_time(status(d)) > a, 10, "s to step")
            key(d, "r")
            wait_for(lambda: sim_time(status(d)) == 0, 10, "r to reset")
            key(d, " ")
            wait_for(lambda: (sim_time(status(d)) or 0) > 0 and "running" in status(d), 10, "space to run")

        def every_preset_runs():
            names = d.js("return [...document.getElementById('preset').options].map(o => o.value);")
            assert names, "no presets in the selector"
            for name in names:
                set_value(d, "preset", name, ["change"])
                wait_for(lambda: d.js("return !document.getElementById('confirm').hidden;"), 5, "the confirm prompt")
                click(d, "confirm-yes")
                wait_for(lambda: params(d).startswith(name + " ") and (sim_time(status(d)) or 0) > 0, 20,
                         f"{name} to run")
                a = sim_time(status(d))
                wait_for(lambda: sim_time(status(d)) > a, 20, f"{name}: t to advance")
                assert "error" not in status(d), f"{name}: {status(d)}"
            print(f"    {len(names)} presets ran: {', '.join(names)}")
            files = len([f for f in os.listdir(os.path.join(ROOT, "assets", "scenes")) if f.endswith(".json")])
            if len(names) < files:
                print(f"    NOTE: the core's scene::PRESETS lists {len(names)} of the {files} scenes in assets/scenes/")

        def share_link_reproduces():
            set_value(d, "in-st", "3.3", ["change"])
            set_value(d, "in-u", "0.8", ["change"])
            set_value(d, "in-width", "5", ["change"])
            wait_for(lambda: " St 3.3 " in params(d) and "spout 5" in params(d), 10, "St 3.3 and a spout")
            click(d, "play")
            wait_for(lambda: "paused" in status(d), 10, "paused")
            want = params(d)
            click(d, "share")
            link = d.js("return document.getElementById('share-url').value;")
            assert "#s=" in link, link
            d.go("about:blank")
            d.go(link)
            wait_for(lambda: params(d) == want, 15, f"the shared parameters {want!r} (got {params(d)!r})")
            assert "paused" in status(d) and "shared" in status(d), status(d)
            # Same seed, same trajectory: step the shared run twice over; the cells drawn match.
            cell = "return document.getElementById('cell').toDataURL();"

            def stepped():
                for _ in range(3):
                    a = sim_time(status(d)) or 0
                    click(d, "step")
                    wait_for(lambda: (sim_time(status(d)) or 0) > a, 10, "a step")
                time.sleep(0.3)
                return sim_time(status(d)), d.js(cell)
            first = stepped()
            d.go("about:blank")
            d.go(link)
            wait_for(lambda: params(d) == want, 15, "the shared parameters again")
            assert stepped() == first, "the shared link did not reproduce the trajectory"

        def bad_share_links_open_defaults():
            for fragment, words in [("#s=@@not-base64@@", "damaged"),
                                    (share_fragment({"version": 1, "scene": {}, "paused": False}), "older version"),
                                    ("#whatever", "not one of ours")]:
                d.go("about:blank")
                d.go(url + fragment)
                wait_for(lambda: words in status(d) and (sim_time(status(d)) or 0) > 0, 15,
                         f"the message {words!r} and the defaults running (status {status(d)!r})")
                assert params(d).startswith("sedimentation ") and " St 10 " in params(d), params(d)

        def exports_and_import():
            last = "return window.stokesbedLastExport || null;"
            wait_for(lambda: len(d.js("return document.getElementById('status').textContent;")) > 0, 5, "status")
            time.sleep(0.5)
            click(d, "export-csv")
            e = d.js(last)
            assert e and e["name"].endswith(".csv") and e["head"].startswith("t,kinetic_energy"), e
            click(d, "export-scene")
            wait_for(lambda: (d.js(last) or {}).get("name", "").endswith(".json"), 10, "the scene JSON")
            e = d.js(last)
            assert '"positions"' in e["head"] or e["size"] > 1000, e
            for kind in ["cell", "plots"]:
                click(d, f"export-{kind}")
                e = d.js(last)
                assert e and e["head"].startswith("data:image/png") and e["size"] > 2000, (kind, e)
            d.js("window.stokesbedImport('{not a scene');")
            wait_for(lambda: "import failed" in status(d), 5, "the import error")
            assert "import failed" in text(d, "msg-import")
            scene = open(os.path.join(ROOT, "assets", "scenes", "bubbling.json")).read()
            d.js("window.stokesbedImport(arguments[0]);", scene)
            wait_for(lambda: params(d).startswith("bubbling ") and "imported" in status(d), 10, "the imported scene")

        def units_panel():
            set_value(d, "unit-a", "5", ["input"])
            assert text(d, "unit-st") == "0.507", text(d, "unit-st")
            assert text(d, "unit-ut").startswith("4.98"), text(d, "unit-ut")
            set_value(d, "unit-a", "30", ["input"])
            assert text(d, "unit-st").startswith("109"), text(d, "unit-st")
            set_value(d, "unit-a", "200", ["input"])
            assert "outside the Stokes regime" in text(d, "units-flag"), text(d, "units-flag")
            set_value(d, "unit-a", "10", ["input"])
            click(d, "apply-st")
            # 10 µm: St 4.058 (MODEL.md rounds it to 4.05), applied to 3 significant digits.
            wait_for(lambda: " St 4.06 " in params(d), 10, "the computed St applied")

        def fidelity_panel():
            d.go("about:blank")
            d.go(url)
            wait_for(lambda: (sim_time(status(d)) or 0) > 0, 15, "t > 0")
            m = text(d, "fidelity-measured")
            assert m.startswith("Measured setting “default”") and "U0 error" in m and "ms/step" in m, m
            set_value(d, "far-field", "direct 1e-8", ["change"])
            wait_for(lambda: "direct 1e-8" in params(d), 20, "the worker to echo the direct far field")
            assert "“direct 1e-8”" in text(d, "fidelity-measured"), text(d, "fidelity-measured")
            set_value(d, "cutoff", "6", ["change"])
            wait_for(lambda: "cutoff 6" in params(d), 20, "the worker to echo cutoff 6")
            # Two knobs away from the default: the study did not measure it, and says so.
            assert text(d, "fidelity-measured").startswith("Not measured"), text(d, "fidelity-measured")
            set_value(d, "stepper", "rk4", ["change"])
            wait_for(lambda: "· rk4 ·" in params(d), 10, "the worker to echo rk4")
            assert d.js("return !document.getElementById('fidelity-warning').hidden;"), "no RK4 warning"
            assert "RK4 is explicit" in text(d, "fidelity-warning"), text(d, "fidelity-warning")
            # Automatic choice: the cheapest studied setting within 0.05 radii of trajectory error.
            set_value(d, "auto-measure", "trajectory", ["change"])
            set_value(d, "auto-target", "0.05", ["input"])
            click(d, "auto-choose")
            wait_for(lambda: "chose “" in status(d), 5, "the automatic choice in #status")
            label = re.search(r"chose “([^”]+)”", status(d)).group(1)
            print(f"    chose {label!r}: {status(d)!r}")
            assert f"“{label}”" in text(d, "fidelity-measured"), text(d, "fidelity-measured")
            wait_for(lambda: "table 0.25 · cutoff 4" in params(d) and "· rk4 ·" not in params(d), 10,
                     "the worker to echo the chosen setting")
            assert d.js("return document.getElementById('fidelity-warning').hidden;"), "stale RK4 warning"
            set_value(d, "auto-target", "1e-9", ["input"])
            click(d, "auto-choose")
            wait_for(lambda: "no studied setting" in text(d, "msg-auto"), 5, "the message for an unreachable target")
            # This browser's cost of every studied setting (wasm in the worker).
            click(d, "cost-run")
            wait_for(lambda: "wasm in this browser" in text(d, "cost-out"), 300, "the wasm cost table")
            table = text(d, "cost-out").splitlines()
            print("    " + "\n    ".join(table))
            # Header, one line per studied setting (18: the default and 17 one-knob changes), footer.
            assert len(table) == 20 and table[0].startswith("setting"), table
            default = next(l for l in table if l.startswith("default "))
            assert float(default.split()[1]) > 0, default
            assert "this browser (wasm)" in text(d, "fidelity-measured"), text(d, "fidelity-measured")
            # Cohesion's y-images: refused while cohesion is off, applied mid-run when it is on.
            assert d.js("return document.getElementById('y-images').disabled;"), "y-images enabled without cohesion"
            set_value(d, "preset", "mixed-cohesive", ["change"])
            wait_for(lambda: d.js("return !document.getElementById('confirm').hidden;"), 5, "the confirm prompt")
            click(d, "confirm-yes")
            wait_for(lambda: params(d).startswith("mixed-cohesive "), 20, "mixed-cohesive to run")
            click(d, "y-images")
            wait_for(lambda: "F_max 20 with y-images" in params(d), 10, "the worker to echo cohesion with y-images")
            click(d, "y-images")
            wait_for(lambda: "F_max 20 ·" in params(d), 10, "the worker to echo in-plane cohesion")

        def bench_in_worker():
            set_value(d, "bench-repeats", "1", ["input"])
            click(d, "bench-run")
            wait_for(lambda: "total_ms" in text(d, "bench-out"), 120, "the benchmark table")
            rows = [l.split() for l in text(d, "bench-out").splitlines()[1:] if "+" in l]
            assert [r[0] for r in rows] == ["25+5", "50+5", "100+5", "200+5", "400+5"], rows
            assert all(float(r[6]) > 0 for r in rows), rows
            print("    N = 100 + 5 total (1 repeat):", rows[2][6], "ms")

        def screenshots():
            d.go("about:blank")
            d.go(url)
            wait_for(lambda: (sim_time(status(d)) or 0) > 0, 15, "t > 0")
            for box in ["show-hist", "show-probe", "trails", "arrows"]:
                d.js("const e = document.getElementById(arguments[0]); if (!e.checked) e.click();", box)
            time.sleep(2.5)
            print("    desktop:", d.screenshot("page.png"))
            set_value(d, "colour", "speed", ["change"])
            d.js("document.getElementById('ghosts').click();")
            time.sleep(0.5)
            print("    by speed, ghosts:", d.screenshot("page-speed.png"))
            click(d, "large")
            time.sleep(0.6)
            print("    large mode:", d.screenshot("page-large.png"))
            click(d, "large")
            d.size(390, 844)
            time.sleep(0.8)
            print("    phone:", d.screenshot("page-phone.png"))
            wide = d.js("return document.documentElement.scrollWidth;")
            d.size(1280, 900)
            assert wide <= 400, f"the phone layout scrolls sideways ({wide}px wide)"

        check("first_frame", first_frame)
        check("time_advances", time_advances)
        check("pause_stops_time", pause_stops_time)
        check("malformed_message_reported", malformed_message_reported)
        check("panic_reported_and_survived", panic_reported_and_survived)
        check("sliders_apply", sliders_apply)
        check("keyboard_shortcuts", keyboard_shortcuts)
        check("every_preset_runs", every_preset_runs)
        check("share_link_reproduces", share_link_reproduces)
        check("bad_share_links_open_defaults", bad_share_links_open_defaults)
        check("exports_and_import", exports_and_import)
        check("units_panel", units_panel)
        check("fidelity_panel", fidelity_panel)
        check("bench_in_worker", bench_in_worker)
        check("screenshots", screenshots)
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
