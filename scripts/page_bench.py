#!/usr/bin/env python3
"""Runs the page's bench mode (the "Run benchmark" button: stokesbed::bench in the web worker,
wasm in headless Chromium) on the release page in dist/ and prints the table it writes; with
--cost, the fidelity panel's "Measure cost here" (stokesbed::study::cost, as `stokesbed study
--cost` natively) instead.
Usage: python3 scripts/page_bench.py [repeats] | --cost   (build first: trunk build --release)"""
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import e2e  # noqa: E402


def main():
    cost = "--cost" in sys.argv[1:]
    numbers = [a for a in sys.argv[1:] if a != "--cost"]
    repeats = int(numbers[0]) if numbers else 20
    web_port, drv_port = e2e.free_port(), e2e.free_port()
    e2e.serve(web_port)
    log = open(os.path.join(tempfile.gettempdir(), "stokesbed-chromedriver.log"), "w")
    drv = subprocess.Popen([e2e.CHROMEDRIVER, f"--port={drv_port}"], stdout=log, stderr=log)
    try:
        e2e.wait_for(lambda: e2e._up(drv_port), 20, "chromedriver")
        d = e2e.Driver(drv_port)
        try:
            d.go(f"http://127.0.0.1:{web_port}/")
            e2e.wait_for(lambda: e2e.text(d, "bench-run") != "", 20, "the page")
            time.sleep(1.0)
            if e2e.text(d, "play").strip().lower().startswith("pause"):
                e2e.click(d, "play")  # pause the simulation so the worker only benchmarks
            print(d.js("return navigator.userAgent;"))
            if cost:
                e2e.click(d, "cost-run")
                e2e.wait_for(lambda: "wasm in this browser" in e2e.text(d, "cost-out"), 900, "the cost table")
                print(e2e.text(d, "cost-out"))
                return 0
            e2e.set_value(d, "bench-repeats", str(repeats))
            e2e.click(d, "bench-run")
            e2e.wait_for(lambda: "total_ms" in e2e.text(d, "bench-out"), 900, "the bench table")
            print(e2e.text(d, "bench-out"))
        finally:
            d.quit()
    finally:
        drv.kill()


if __name__ == "__main__":
    sys.exit(main())
