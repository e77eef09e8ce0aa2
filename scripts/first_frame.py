#!/usr/bin/env python3
"""Time to the first drawn frame on a cold load of the release page (docs/BENCHMARKS.md).

Serves a trunk build (dist/) on a free loopback port and loads it N times (default 5) in headless
Chromium through chromedriver, each load in a new browser with a fresh --user-data-dir (tests/e2e/helpers.py) (an empty
cache: HTML, JS and both wasm binaries are fetched and compiled every time). The page sets
`window.stokesbedFirstFrameMs` to performance.now() when it first draws the cell, i.e. milliseconds
after navigation start; this prints each load's value and their median.

Usage: python3 scripts/first_frame.py [loads] [--dist DIR]   (build first: trunk build --release)
"""
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import helpers  # noqa: E402  (the end-to-end tests' server and Chromium driver)


def cold_load(url):
    """One load in a new browser with an empty profile; returns stokesbedFirstFrameMs."""
    driver = helpers.chromium()
    try:
        driver.get(url)
        return helpers.wait_for(lambda: driver.execute_script("return window.stokesbedFirstFrameMs || null;"),
                                60, "the first frame")
    finally:
        helpers.quit_chromium(driver)


def main():
    args = sys.argv[1:]
    dist = helpers.DIST
    if "--dist" in args:
        i = args.index("--dist")
        dist = args[i + 1]
        del args[i:i + 2]
    loads = int(args[0]) if args else 5
    if not os.path.exists(os.path.join(dist, "index.html")):
        sys.exit(f"no {dist}/index.html: run trunk build --release first")
    httpd = helpers.serve(dist)
    try:
        times = []
        for k in range(loads):
            ms = cold_load(f"http://127.0.0.1:{httpd.server_address[1]}/")
            times.append(ms)
            print(f"load {k + 1}: first frame drawn {ms:.0f} ms after navigation start", flush=True)
        sizes = {f: os.path.getsize(os.path.join(dist, f)) for f in sorted(os.listdir(dist)) if f.endswith(".wasm")}
        for f, n in sizes.items():
            print(f"{f}: {n} bytes")
        print(f"median of {loads} cold loads: {statistics.median(times):.0f} ms "
              f"(min {min(times):.0f}, max {max(times):.0f})")
    finally:
        httpd.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
