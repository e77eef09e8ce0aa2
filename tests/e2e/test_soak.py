"""A long session in the browser: a bubbling run with every plot shown, a switch to another
preset, and the bubbling run again, each for STOKESBED_SOAK_SECONDS / 2 (120 s in the test
command; `STOKESBED_SOAK_SECONDS=1800` for the documented 30-minute soak, docs/RELIABILITY.md).
Between the runs the tab is hidden for a while and shown again.

Checked: the worker's and the page's wasm memory and the JS heap (after a forced collection) of
the second bubbling run stay within a small margin of the first's (linear memory only grows, so
a leak shows as growth beyond the first run's peak); the second run's steps/s are those of the
first; nothing reaches the console; a hidden tab goes on running and stops drawing (as
documented), and the page draws the latest frame as soon as it is shown again.

The figures go to target/e2e/soak.json and the test's notes."""
import json
import os
import re
import statistics
import time

import helpers
from helpers import share_fragment

SECONDS = float(os.environ.get("STOKESBED_SOAK_SECONDS", "120"))
SAMPLE_EVERY = 5.0 if SECONDS <= 600 else 30.0
# Linear memory grows in 64 KiB pages and the allocator keeps freed blocks; the second run may
# reach a little past the first's peak without a leak, but not by more than this.
MEMORY_MARGIN_MB = 2.0
# The JS heap after a full collection: the DOM text and chart canvases churn a little.
HEAP_MARGIN_MB = 5.0
# Steps/s of the same run on this shared 2-core machine vary by tens of percent.
RATE_RATIO_MIN = 0.6


def scene(name):
    with open(os.path.join(helpers.ROOT, "assets", "scenes", f"{name}.json")) as f:
        return json.load(f)


def link(name):
    return share_fragment({"version": 2, "scene": scene(name), "paused": False, "steps_per_frame": 10})


def sample(d):
    perf = d.text("perf")
    m = re.search(r"memory: worker ([0-9.]+) MB, page ([0-9.]+) MB", perf)
    rate = re.search(r"([0-9]+) steps/s", perf)
    heap = d.js("if (window.gc) window.gc(); return performance.memory ? performance.memory.usedJSHeapSize : null;")
    return {
        "t": d.t(),
        "steps_per_s": float(rate.group(1)) if rate else None,
        "worker_mb": float(m.group(1)) if m else None,
        "page_mb": float(m.group(2)) if m else None,
        "heap_mb": heap / 1e6 if heap else None,
    }


def soak(d, seconds):
    """Samples the running page every SAMPLE_EVERY seconds for `seconds`."""
    rows, end = [], time.time() + seconds
    while time.time() < end:
        time.sleep(min(SAMPLE_EVERY, max(0.0, end - time.time())))
        rows.append(sample(d))
    return rows


def test_a_long_session_stays_flat(fresh_page):
    d = fresh_page(link("bubbling"))
    d.wait_running(30)
    for box in ["show-hist", "show-probe"]:
        if not d.js(f"return document.getElementById('{box}').checked;"):
            d.click(box)
    first = soak(d, SECONDS / 2)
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

    # Another preset, then the bubbling run again from its start, in the same page and workers.
    for name, seconds in [("sedimentation", 10), ("bubbling", 0)]:
        d.set_value("preset", name, ["change"])
        d.confirm_restart()
        d.wait_for(lambda: d.params().startswith(name + " ") and (d.t() or 0) > 0, 30, f"the {name} run")
        time.sleep(seconds)
    second = soak(d, SECONDS / 2)

    figures = {"seconds": SECONDS, "first": first, "second": second, "hidden": seen}
    os.makedirs(helpers.OUT, exist_ok=True)
    with open(os.path.join(helpers.OUT, "soak.json"), "w") as f:
        json.dump(figures, f, indent=1)
    peak = lambda rows, k: max(r[k] for r in rows if r[k] is not None)
    last = lambda rows, k: [r[k] for r in rows if r[k] is not None][-1]
    rate = lambda rows: statistics.median(r["steps_per_s"] for r in rows[1:] if r["steps_per_s"])
    d.note(f"soak {SECONDS:.0f} s: worker {peak(first, 'worker_mb')} → {peak(second, 'worker_mb')} MB, "
           f"page {peak(first, 'page_mb')} → {peak(second, 'page_mb')} MB, "
           f"heap {last(first, 'heap_mb'):.1f} → {last(second, 'heap_mb'):.1f} MB, "
           f"{rate(first):.0f} → {rate(second):.0f} steps/s, t {first[-1]['t']} and {second[-1]['t']}")
    for k in ["worker_mb", "page_mb"]:
        assert peak(second, k) <= peak(first, k) + MEMORY_MARGIN_MB, (k, figures)
    assert last(second, "heap_mb") <= last(first, "heap_mb") + HEAP_MARGIN_MB, figures
    assert rate(second) >= RATE_RATIO_MIN * rate(first), figures
    severe = [e for e in d.console() if e.get("level") == "SEVERE" and "favicon" not in e.get("message", "")]
    assert not severe, severe
