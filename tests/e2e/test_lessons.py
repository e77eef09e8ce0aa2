"""Lessons and the Basics view in the browser: a lesson opened from its link walked through all
its steps (the sliders each step names visible, the others hidden, the answer behind a click,
the run going on), Back, the view switch, and the screenshots of a lesson step (desktop and phone
width) under target/e2e/."""
import time

SLIDERS = ["st", "u", "width", "m", "n", "sf0", "fmax", "fraction", "dt", "count", "l1", "l3", "seed", "speed"]


def shown(d, id):
    """Rendered: not hidden itself nor inside a hidden element."""
    return d.js("const e = document.getElementById(arguments[0]); return !!e && e.getClientRects().length > 0;", id)


def shown_sliders(d):
    return [s for s in SLIDERS if shown(d, f"ctl-{s}")]


def test_a_lesson_from_its_link_walks_all_its_steps(tab):
    d = tab
    d.fresh("#lesson=fluidization-onset&step=1")
    d.wait_for(lambda: "step 1 of" in d.text("lesson-step"), 15, "the lesson panel")
    d.wait_running()
    steps = int(d.text("lesson-step").split(" of ")[1].split(":")[0])
    assert steps >= 3, d.text("lesson-step")
    expected = [["u"], ["u"], ["u"], ["st", "u"]]
    for k in range(1, steps + 1):
        d.wait_for(lambda: d.text("lesson-step").startswith(f"step {k} of {steps}"), 10, f"step {k}")
        assert d.text("lesson").strip(), f"step {k} has no text"
        assert shown_sliders(d) == expected[k - 1], (k, shown_sliders(d))
        assert shown(d, "cell") and shown(d, "play") and shown(d, "preset")
        basics = k < steps
        assert shown(d, "fidelity") != basics and shown(d, "map-panel") != basics, f"step {k}: panels"
        if shown(d, "lesson-question"):
            assert not shown(d, "lesson-answer")
            d.click("lesson-show-answer")
            d.wait_for(lambda: shown(d, "lesson-answer") and d.text("lesson-answer").strip(), 5, "the answer")
        t0 = d.t() or 0
        d.wait_for(lambda: (d.t() or 0) > t0, 15, f"the run advancing at step {k}")
        assert f"step={k}" in d.js("return location.hash;")
        if k < steps:
            d.click("lesson-next")
    assert d.js("return document.getElementById('lesson-next').disabled;")
    d.click("lesson-back")
    d.wait_for(lambda: d.text("lesson-step").startswith(f"step {steps - 1} of"), 10, "back one step")
    assert shown_sliders(d) == expected[steps - 2]
    d.wait_running()
    d.click("lesson-exit")
    d.wait_for(lambda: not shown(d, "lesson-panel"), 5, "the lesson panel closing")
    assert d.js("return location.hash;").startswith("#z="), "the share link is back in the address bar"


def test_the_menu_opens_a_lesson_and_the_view_switch_hides_the_panels(tab):
    d = tab
    d.fresh()
    d.wait_running()
    assert shown(d, "fidelity") and len(shown_sliders(d)) == len(SLIDERS)
    d.set_value("view-mode", "basics", ["change"])
    d.wait_for(lambda: not shown(d, "fidelity"), 5, "Basics hiding the fidelity panel")
    assert shown_sliders(d) == ["st", "u"] and not shown(d, "bench-panel") and not shown(d, "map-panel")
    assert shown(d, "fig-chart-com") and shown(d, "fig-chart-ke") and not shown(d, "fig-chart-profile")
    d.set_value("view-mode", "full", ["change"])
    d.wait_for(lambda: shown(d, "fidelity"), 5, "Full showing the fidelity panel")
    assert shown(d, "fig-chart-profile"), "Full brings back its plots"
    d.set_value("lesson-menu", "cohesion", ["change"])
    d.wait_for(lambda: "step 1 of" in d.text("lesson-step"), 10, "the cohesion lesson")
    assert "Cohesion" in d.text("lesson-title")
    d.set_value("lesson-menu", "", ["change"])
    d.wait_for(lambda: not shown(d, "lesson-panel"), 5, "no lesson")


def test_lesson_screenshots(tab):
    d = tab
    d.fresh("#lesson=spouted-bed&step=1")
    d.wait_running()
    time.sleep(3.0)
    d.note(f"lesson step, Basics: {d.screenshot('lesson-basics.png')}")
    path, wide = d.phone_screenshot("lesson-phone.png")
    d.note(f"lesson step, phone: {path}")
    assert wide <= 390, f"the phone layout scrolls sideways ({wide}px wide at a 390 px window)"


def first_label(d, timeout):
    """The regime badge's first label after the page opened (the first 50-time-unit window)."""
    import re
    label = re.compile(r"^(packed|settling|homogeneous|bubbling|slugging|channeling|spouting|transport|agglomerated): ")
    return d.wait_for(lambda: (m := label.match(d.text("regime").strip())) and m.group(1), timeout, "a regime label")


def test_a_lesson_step_opens_on_the_regime_its_text_names(tab):
    """The issue's two links: a resting bed under slow gas, and the 800-sphere wide bed started
    from its prepared state; the label each step's `expect` names (web/tests/lesson_claims.rs
    runs every step natively, both ways)."""
    import json
    import os
    d = tab
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "assets", "lessons")
    for name, k, timeout in [("fluidization-onset", 2, 60), ("bubbling-slugging", 4, 240)]:
        expect = json.load(open(os.path.join(root, f"{name}.json")))["steps"][k - 1]["expect"]["regime"]
        d.fresh(f"#lesson={name}&step={k}")
        d.wait_for(lambda: f"step {k} of" in d.text("lesson-step"), 15, "the lesson panel")
        label = first_label(d, timeout)
        assert label in expect, f"{name} step {k}: the first window reads {label}, the step names {expect}"
