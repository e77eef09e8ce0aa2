#!/usr/bin/env python3
"""Time to the phenomenon, per lesson step: the first frame and the first regime window.
Results: docs/BENCHMARKS.md §Lessons: time to the first frame and to the first regime window

Serves the release build (dist/) on a free loopback port and opens every step of every lesson by
its link (`#lesson=NAME&step=K`), each in a new headless Chromium with an empty profile (a cold
load, as a student's first click), and reports:
- first frame: `window.stokesbedFirstFrameMs`, ms after navigation start, when the cell is first
  drawn;
- first window: ms after navigation start when the regime badge first carries a label (the first
  50-time-unit window closed), that label and the regimes the step's `expect` names (the script
  exits 1 when one differs).

Usage: python3 scripts/lesson_times.py [--only NAME] [--json PATH]   (build first: trunk build --release)
"""
import glob
import json
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import helpers  # noqa: E402  (the end-to-end tests' server and Chromium driver)

# The badge before the first window reads "regime: the first label after …": only a label counts.
LABEL = re.compile(r"^(packed|settling|homogeneous|bubbling|slugging|channeling|spouting|transport|agglomerated): ")
BADGE = "const e = document.getElementById('regime'); return [e ? e.textContent : '', performance.now()];"


def step_times(url, timeout=240):
    driver = helpers.chromium()
    try:
        driver.set_window_rect(width=1920, height=1080)
        driver.get(url)
        first = helpers.wait_for(lambda: driver.execute_script("return window.stokesbedFirstFrameMs || null;"),
                                 60, "the first frame")

        def window():
            text, now = driver.execute_script(BADGE)
            m = LABEL.match(text.strip())
            return (m.group(1), now) if m else None

        label, at = helpers.wait_for(window, timeout, "the first regime window")
        return first, at, label
    finally:
        helpers.quit_chromium(driver)


def main():
    args = sys.argv[1:]
    only = args[args.index("--only") + 1] if "--only" in args else None
    out = args[args.index("--json") + 1] if "--json" in args else None
    if not os.path.exists(os.path.join(helpers.DIST, "index.html")):
        sys.exit(f"no {helpers.DIST}/index.html: run trunk build --release first")
    httpd = helpers.serve(helpers.DIST)
    rows = []
    try:
        base = f"http://127.0.0.1:{httpd.server_address[1]}/"
        lessons = sorted(glob.glob(os.path.join(helpers.ROOT, "assets", "lessons", "*.json")))
        print("| lesson | step | first frame (s) | first window (s) | its label | the step names |")
        print("|---|---|---|---|---|---|")
        for path in lessons:
            name = os.path.splitext(os.path.basename(path))[0]
            if only and name != only:
                continue
            with open(path) as f:
                steps = json.load(f)["steps"]
            for k in range(1, len(steps) + 1):
                first, at, label = step_times(f"{base}#lesson={name}&step={k}")
                named = steps[k - 1]["expect"]["regime"]
                rows.append({"lesson": name, "step": k, "first_frame_ms": first, "first_window_ms": at,
                             "label": label, "named": named})
                names = " or ".join(f"`{n}`" for n in named)
                print(f"| {name} | {k} | {first / 1000:.1f} | {at / 1000:.1f} | `{label}` | {names} |", flush=True)
    finally:
        httpd.shutdown()
    if out:
        with open(out, "w") as f:
            json.dump(rows, f, indent=1)
    worst = max(r["first_frame_ms"] for r in rows)
    print(f"\nslowest first frame: {worst / 1000:.1f} s over {len(rows)} steps")
    wrong = [r for r in rows if r["label"] not in r["named"]]
    for r in wrong:
        print(f"{r['lesson']} step {r['step']}: the first window reads {r['label']}, the step names {r['named']}")
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
