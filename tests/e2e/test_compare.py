"""Compare in the browser: run B in its own worker beside run A, both advancing in step, their
cells side by side and their curves on one chart; the screenshot under target/e2e/."""
import re
import time


def times(d):
    m = re.findall(r"\(t = ([0-9.]+)\)", d.text("compare-caption"))
    return [float(x) for x in m] if len(m) == 2 else None


def test_compare_runs_two_workers_in_step(tab):
    d = tab
    d.fresh()
    d.wait_running()
    d.set_value("compare-key", "st", ["change"])
    d.set_value("compare-value", "100", ["input", "change"])
    d.click("compare-start")
    d.wait_for(lambda: d.visible("cell-b") and times(d) is not None, 15, "run B's cell and caption")
    d.wait_for(lambda: min(times(d)) > 3, 30, lambda: f"both runs past t = 3 ({d.text('compare-caption')})")
    for _ in range(5):
        ta, tb = times(d)
        assert abs(ta - tb) <= 1.5, f"in step: A at {ta}, B at {tb}"
        time.sleep(0.3)
    assert "A: St = 10" in d.text("compare-caption") and "B: St = 100" in d.text("compare-caption")
    assert "compare" in d.js("return location.hash;") or d.js("return location.hash;").startswith("#z=")
    time.sleep(1.0)
    wide = d.js("return document.documentElement.scrollWidth;")
    assert wide <= 1280, f"the desktop layout scrolls sideways while comparing ({wide}px wide)"
    d.note(f"compare: {d.screenshot('compare.png')}")
    path, wide = d.phone_screenshot("compare-phone.png")
    d.note(f"compare, phone: {path}")
    assert wide <= 390, f"the phone layout scrolls sideways ({wide}px wide at a 390 px window)"
    d.click("compare-stop")
    d.wait_for(lambda: not d.visible("cell-b"), 5, "run B gone")
    t0 = d.t()
    d.wait_for(lambda: (d.t() or 0) > t0, 10, "run A going on alone")
