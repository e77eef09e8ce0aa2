"""A long session in the browser: a bubbling run with every plot shown (one step per frame, the
most traffic), the tab hidden and shown again, then twice a switch to another preset and the
bubbling run again: three bubbling runs, each sampled for STOKESBED_SOAK_SECONDS / 3 once its kept
frames are full (90 s of samples, about three minutes in all, in the test command;
`STOKESBED_SOAK_SECONDS=1800` for the documented 30-minute soak, docs/RELIABILITY.md).

Checked: the worker's and the page's wasm memory stay flat in each run once the kept frames (a
fixed number) are full, and the third run's peak is within a small margin of the second's
(linear memory only grows, so a leak shows as growth beyond an earlier run's peak; the first
switch may raise it once, since the old run is kept until the new one is built); the JS heap
after a forced collection stays within a margin of the first run's; the third run's work per step
(the worker's ms/step, the page's ms/frame) is that of the first (steps/s is noted, not asserted:
headless Chromium paces one-step frames unevenly, 178 steps/s in one run and 534 in another); nothing reaches the console; a hidden tab goes on running and stops drawing (as
documented), and the page draws the latest frame as soon as it is shown again.

The figures go to target/e2e/soak.json and the test's notes."""
import json
import os
import re
import statistics
import time

import helpers
from helpers import share_fragment

SECONDS = float(os.environ.get("STOKESBED_SOAK_SECONDS", "90"))
# The kept frames fill in about 25 s here (one step per frame, ~120 steps/s); a slow machine gets
# this long.
FILL_TIMEOUT = 300
SAMPLE_EVERY = 5.0 if SECONDS <= 600 else 30.0
# Linear memory grows in 64 KiB pages and the allocator keeps freed blocks; the second run may
# reach a little past the first's peak without a leak, but not by more than this.
MEMORY_MARGIN_MB = 2.0
# The JS heap after a full collection: the DOM text and chart canvases churn a little.
HEAP_MARGIN_MB = 5.0
# The worker's ms/step and the page's ms/frame of the same run on this shared 2-core machine vary
# by tens of percent; a leak that slows either (work growing with the frames seen) would double
# them and more.
COST_RATIO_MAX = 2.0
# The page's ms/frame is a fraction of a millisecond; below this its ratio is timer noise.
COST_FLOOR_MS = 0.5


def scene(name):
    with open(os.path.join(helpers.ROOT, "assets", "scenes", f"{name}.json")) as f:
        return json.load(f)


def link(name):
    """One step per frame: the most frames per second, so the page's and the worker's kept frames
    (3000, `REPLAY_FRAMES`) fill within the first half of each run."""
    return share_fragment({"version": 2, "scene": scene(name), "paused": False, "steps_per_frame": 1})


def sample(d):
    perf = d.text("perf")
    m = re.search(r"memory: worker ([0-9.]+) MB, page ([0-9.]+) MB", perf)
    rate = re.search(r"([0-9]+) steps/s", perf)
    step = re.search(r"([0-9.]+) ms/step \(worker\)", perf)
    frame = re.search(r"page stats ([0-9.]+) ms/frame", perf)
    heap = d.js("if (window.gc) window.gc(); return performance.memory ? performance.memory.usedJSHeapSize : null;")
    return {
        "t": d.t(),
        "steps_per_s": float(rate.group(1)) if rate else None,
        "worker_ms_per_step": float(step.group(1)) if step else None,
        "page_ms_per_frame": float(frame.group(1)) if frame else None,
        "worker_mb": float(m.group(1)) if m else None,
        "page_mb": float(m.group(2)) if m else None,
        "heap_mb": heap / 1e6 if heap else None,
    }


def kept(d):
    m = re.search(r"([0-9]+) frames kept", d.text("replay-at"))
    return int(m.group(1)) if m else 0


def soak(d, seconds):
    """Runs until the kept frames are full (a fixed number, so the page's and the worker's memory
    has nothing left to fill), then samples every SAMPLE_EVERY seconds for `seconds`: the memory
    must stay flat."""
    d.wait_for(lambda: kept(d) == 3000, FILL_TIMEOUT, lambda: f"the kept frames full ({d.text('replay-at')!r})")
    rows, start = [sample(d)], time.time()
    while time.time() < start + seconds:
        time.sleep(min(SAMPLE_EVERY, max(0.0, start + seconds - time.time())))
        rows.append(sample(d))
    for k in ["worker_mb", "page_mb"]:
        assert rows[-1][k] <= rows[0][k] + MEMORY_MARGIN_MB, (k, "flat once the kept frames are full", rows)
    return rows


def switch(d, name, seconds):
    """Another preset from the page's select, run for `seconds`."""
    d.set_value("preset", name, ["change"])
    d.confirm_restart()
    d.wait_for(lambda: d.params().startswith(name + " ") and (d.t() or 0) > 0, 30, f"the {name} run")
    time.sleep(seconds)


def test_a_long_session_stays_flat(fresh_page):
    d = fresh_page(link("bubbling"))
    d.wait_running(30)
    for box in ["show-hist", "show-probe"]:
        if not d.js(f"return document.getElementById('{box}').checked;"):
            d.click(box)
    run = SECONDS / 3
    first = soak(d, run)
    assert all(r["worker_mb"] for r in first), f"the performance line names the memory: {d.text('perf')!r}"

    # Hidden and shown again: the run goes on, drawing stops and starts.
    d.js("""window.soakSeen = [];
            document.addEventListener('visibilitychange', () => window.soakSeen.push(
                [document.visibilityState, window.stokesbedCellDraws || 0, performance.now()]));""")
    main, t_hidden = d.driver.current_window_handle, d.t()
    d.driver.switch_to.new_window("tab")
    time.sleep(8)
    d.driver.close()
    d.driver.switch_to.window(main)
    shown_at = d.t()
    seen = d.wait_for(lambda: len(d.js("return window.soakSeen;")) >= 2 and d.js("return window.soakSeen;"),
                      5, "hidden, then visible")
    assert [s[0] for s in seen[:2]] == ["hidden", "visible"], seen
    assert seen[1][1] - seen[0][1] <= 2, f"no drawing while hidden: {seen}"
    assert shown_at > t_hidden, f"the run went on while hidden: t {t_hidden} → {shown_at}"
    draws = d.js("return window.stokesbedCellDraws;")
    d.wait_for(lambda: d.js("return window.stokesbedCellDraws;") > draws, 2, "a draw once shown")

    # Another preset and the bubbling run again from its start, twice, in the same page and
    # workers: the first switch may raise the high-water mark once (the old run is kept until
    # the new one is built), the second must not.
    switch(d, "sedimentation", 5)
    switch(d, "bubbling", 0)
    second = soak(d, run)
    switch(d, "sedimentation", 5)
    switch(d, "bubbling", 0)
    third = soak(d, run)

    figures = {"seconds": SECONDS, "first": first, "second": second, "third": third, "hidden": seen}
    os.makedirs(helpers.OUT, exist_ok=True)
    with open(os.path.join(helpers.OUT, "soak.json"), "w") as f:
        json.dump(figures, f, indent=1)
    peak = lambda rows, k: max(r[k] for r in rows if r[k] is not None)
    last = lambda rows, k: [r[k] for r in rows if r[k] is not None][-1]
    median = lambda rows, k: statistics.median(r[k] for r in rows[1:] if r[k] is not None)
    rate = lambda rows: median(rows, "steps_per_s")
    runs = [first, second, third]
    row = lambda f: " → ".join(f"{f(r):.1f}" for r in runs)
    d.note(f"soak {SECONDS:.0f} s, three bubbling runs: worker {row(lambda r: peak(r, 'worker_mb'))} MB, "
           f"page {row(lambda r: peak(r, 'page_mb'))} MB, heap {row(lambda r: last(r, 'heap_mb'))} MB, "
           f"{row(rate)} steps/s, worker {row(lambda r: median(r, 'worker_ms_per_step'))} ms/step, "
           f"page {row(lambda r: median(r, 'page_ms_per_frame'))} ms/frame, t at the end {row(lambda r: r[-1]['t'])}")
    for k in ["worker_mb", "page_mb"]:
        assert peak(third, k) <= peak(second, k) + MEMORY_MARGIN_MB, (k, figures)
    assert last(third, "heap_mb") <= last(first, "heap_mb") + HEAP_MARGIN_MB, figures
    for k, floor in [("worker_ms_per_step", 0.0), ("page_ms_per_frame", COST_FLOOR_MS)]:
        assert median(third, k) <= COST_RATIO_MAX * max(median(first, k), floor), (k, figures)
    severe = [e for e in d.console() if e.get("level") == "SEVERE" and "favicon" not in e.get("message", "")]
    assert not severe, severe
