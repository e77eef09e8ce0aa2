#!/usr/bin/env python3
"""The main run's speed with and without a background sweep, and the map panel's screenshots
(the regime explorer's section of docs/BENCHMARKS.md; README.md §The page).

Serves a trunk build (dist/) and opens it in headless Chromium (tests/e2e/helpers.py). For each
main run (the bubbling preset at the full tier, and free-draining, whose frames come faster than
the display so the page's drawing rate shows), it measures for SECONDS seconds without a sweep,
then while a sweep of the bubbling map's u* values (the fluidization curve: full tier, t <= UNTIL,
WORKERS workers, default the page's own: cores - 1) runs: steps per second of the main run (from
the simulated time, dt 0.1) and cells drawn per second (window.stokesbedCellDraws). Prints one
table row per case. With --shots, lets the full-tier sweep finish and saves the map panel (the
sweep's curve) as docs/fluidization.png, then the shipped map with the ring as docs/map-panel.png.

Usage: python3 scripts/map_bench.py [--seconds 20] [--until 300] [--workers N] [--shots]
       (build first: trunk build --release)
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import helpers  # noqa: E402  (the end-to-end tests' server and Chromium driver)

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def measure(p, seconds):
    """(steps/s of the main run, cells drawn per second) over `seconds`."""
    t0, d0, w0 = p.t() or 0.0, p.js("return window.stokesbedCellDraws || 0;"), time.time()
    time.sleep(seconds)
    t1, d1, w1 = p.t() or 0.0, p.js("return window.stokesbedCellDraws || 0;"), time.time()
    return (t1 - t0) / 0.1 / (w1 - w0), (d1 - d0) / (w1 - w0)


def panel_shot(p, path):
    p.js("document.querySelector('.map-panel').scrollIntoView();")
    time.sleep(0.5)
    p.driver.find_element("css selector", ".map-panel").screenshot(path)
    return path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=20)
    ap.add_argument("--until", default="300")
    ap.add_argument("--workers", default=None)
    ap.add_argument("--shots", action="store_true")
    args = ap.parse_args()
    with helpers.release_page(1280, 1000) as p:
        print("| main run | sweep | main steps/s | cells drawn/s |")
        print("|---|---|---|---|")
        for tier in ["full", "free-draining"]:
            p.fresh()
            p.wait_running(60)
            p.set_value("preset", "bubbling", ["change"])
            p.confirm_restart()
            p.wait_for(lambda: p.params().startswith("bubbling ") and (p.t() or 0) > 0, 60, "bubbling")
            if tier != "full":
                p.set_value("tier", tier, ["change"])
                p.wait_for(lambda: tier in p.params(), 20, tier)
            time.sleep(3)
            alone = measure(p, args.seconds)
            p.set_value("explore-until", args.until, ["change"])
            p.set_value("explore-tier", "full", ["change"])
            if args.workers:
                p.set_value("explore-workers", args.workers, ["change"])
            workers = p.js("return document.getElementById('explore-workers').value;")
            p.click("fluidize")
            p.wait_for(lambda: "worker" in p.text("sweep-status"), 20, "the sweep to start")
            time.sleep(3)
            during = measure(p, args.seconds)
            print(f"| bubbling, {tier} | none | {alone[0]:.0f} | {alone[1]:.1f} |")
            print(f"| bubbling, {tier} | {workers} worker(s), full tier | {during[0]:.0f} | {during[1]:.1f} |")
            print(f"|  | ratio with/without | {during[0] / max(alone[0], 1e-9):.2f} | "
                  f"{during[1] / max(alone[1], 1e-9):.2f} |", flush=True)
            if args.shots and tier == "full":
                p.wait_for(lambda: p.text("sweep-status").endswith("done"), 3600, lambda: p.text("sweep-status"))
                print(f"sweep: {p.text('sweep-status')}; {p.text('status')}")
                print(panel_shot(p, os.path.join(ROOT, "docs", "fluidization.png")))
                p.click("map-shipped")
                p.js("""const c = document.getElementById('regime-map'); const r = c.getBoundingClientRect();
                        const [x0, y0, pw, ph] = c.dataset.plot.split(',').map(Number); const s = r.width / c.width;
                        c.dispatchEvent(new MouseEvent('mousemove', {bubbles: true,
                          clientX: r.left + (x0 + 4.5 * pw / 8) * s, clientY: r.top + (y0 + ph - 3.5 * ph / 8) * s}));""")
                print(panel_shot(p, os.path.join(ROOT, "docs", "map-panel.png")))
            p.click("explore-cancel")


if __name__ == "__main__":
    main()
