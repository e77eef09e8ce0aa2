#!/usr/bin/env python3
"""Runs the page's bench mode (the "Run benchmark" button: stokesbed::bench in the web worker,
wasm in headless Chromium) on the release page in dist/ and prints the table it writes; with
--cost, the fidelity panel's "Measure cost here" (stokesbed::study::cost, as `stokesbed study
--cost` natively) instead; with --curves, the box's "cost against N" (stokesbed::bench::large::
curve_table, the wasm curves of scripts/cost_plot.py: save the output and pass it as --wasm).
--stages times the stages only (N = 25 … 400, no large beds).
Usage: python3 scripts/page_bench.py [repeats] [--stages] | --cost | --curves   (build first: trunk build --release)"""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import helpers  # noqa: E402  (the end-to-end tests' server, Chromium driver and page wrapper)


def main():
    cost = "--cost" in sys.argv[1:]
    curves = "--curves" in sys.argv[1:]
    numbers = [a for a in sys.argv[1:] if not a.startswith("--")]
    repeats = int(numbers[0]) if numbers else 20
    httpd = helpers.serve(helpers.DIST)
    try:
        driver = helpers.chromium()
        d = helpers.Page(driver, f"http://127.0.0.1:{httpd.server_address[1]}/")
        try:
            d.go(d.url)
            helpers.wait_for(lambda: d.text("bench-run") != "", 20, "the page")
            time.sleep(1.0)
            if d.text("play").strip().lower().startswith("pause"):
                d.click("play")  # pause the simulation so the worker only benchmarks
            print(d.js("return navigator.userAgent;"))
            if cost:
                d.click("cost-run")
                helpers.wait_for(lambda: "wasm in this browser" in d.text("cost-out"), 900, "the cost table")
                print(d.text("cost-out"))
                return 0
            if curves:
                d.set_value("bench-scope", "curves")
            elif "--stages" in sys.argv[1:]:
                d.set_value("bench-scope", "stages")
            d.set_value("bench-repeats", str(repeats))
            d.click("bench-run")
            done = "steps/s" if curves else "total_ms"
            helpers.wait_for(lambda: done in d.text("bench-out"), 1800, "the bench table")
            print(d.text("bench-out"))
        finally:
            helpers.quit_chromium(driver)
    finally:
        httpd.shutdown()


if __name__ == "__main__":
    sys.exit(main())
