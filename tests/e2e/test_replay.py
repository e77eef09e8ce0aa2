"""Replay in the browser: the time slider scrubs back through the kept frames (the run pauses and
the cell shows the earlier frame), and "Resume from here" forks the run from it."""
import re


def replay_t(d):
    m = re.search(r"replay: t = ([0-9.]+)", d.text("replay-at"))
    return float(m.group(1)) if m else None


def test_scrub_back_and_resume_from_there(tab):
    d = tab
    d.fresh()
    d.wait_for(lambda: (d.t() or 0) > 20, 30, "t > 20")
    assert d.text("replay-at").startswith("live"), d.text("replay-at")
    assert d.js("return document.getElementById('resume-here').disabled;")
    d.set_value("replay", "100", ["input"])
    d.wait_for(lambda: replay_t(d) is not None and "paused" in d.status(), 10, "a kept frame shown, paused")
    shown, live = replay_t(d), d.t()
    assert shown < live, (shown, live)
    assert not d.js("return document.getElementById('resume-here').disabled;")
    d.click("resume-here")
    d.wait_for(lambda: "resumed from t =" in d.status() or "running" in d.status(), 10, "the fork")
    d.wait_for(lambda: d.t() is not None and shown < d.t() < live, 10,
               lambda: f"the run going on from t = {shown}, before the old t = {live} (t = {d.t()})")
    assert d.text("replay-at").startswith("live")
