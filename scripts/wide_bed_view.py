#!/usr/bin/env python3
"""A wide bed in the page: opens a trunk build in headless Chromium (tests/e2e/helpers.py),
switches to PRESET (default bubbling-wide), lets it run, and reports the worker's steps per second
and the solver line (the performance line: which solver, its iterations) every SECONDS seconds;
saves screenshots of the cell as target/e2e/PRESET-t<T>.png and the last one as docs/PRESET.png.

Usage: python3 scripts/wide_bed_view.py [--preset bubbling-wide] [--until 250] [--every 50]
       (build first: trunk build --release)
"""
import argparse
import os
import re
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import helpers  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--preset", default="bubbling-wide")
    ap.add_argument("--until", type=float, default=250)
    ap.add_argument("--every", type=float, default=50)
    args = ap.parse_args()
    out = os.path.join(ROOT, "target", "e2e")
    os.makedirs(out, exist_ok=True)
    with helpers.release_page(1280, 1100) as p:
        p.fresh()
        p.wait_running(60)
        p.set_value("preset", args.preset, ["change"])
        p.confirm_restart()
        p.wait_for(lambda: p.params().startswith(args.preset + " ") and (p.t() or 0) > 0, 120, args.preset)
        p.set_value("in-speed", "20", ["change"])
        shot, last = args.every, None
        w0, t0 = time.time(), p.t() or 0.0
        while (p.t() or 0) < args.until:
            time.sleep(5)
            t = p.t() or 0.0
            rate = (t - t0) / 0.1 / (time.time() - w0)
            perf = p.text("perf")
            m = re.search(r"iterative solve \((\d+) iterations", perf)
            print(f"t = {t:.1f}: {rate:.1f} steps/s (page clock), worker: {perf.split(' · ')[0]}, "
                  f"iterations {m.group(1) if m else '-'}; {p.text('regime')}",
                  flush=True)
            if t >= shot:
                last = os.path.join(out, f"{args.preset}-t{int(shot)}.png")
                p.driver.find_element("css selector", "#cell").screenshot(last)
                print("saved", last, flush=True)
                shot += args.every
        if last:
            final = os.path.join(ROOT, "docs", f"{args.preset}.png")
            p.driver.find_element("css selector", "#cell").screenshot(final)
            print("saved", final)
        print("console:", p.console())


if __name__ == "__main__":
    main()
