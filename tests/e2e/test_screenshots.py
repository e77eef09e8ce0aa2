"""Screenshots of the page (desktop, colour by speed with ghosts, large mode, phone width) under
target/e2e/; the phone layout must not scroll sideways."""
import time


def test_screenshots(tab):
    d = tab
    d.fresh()
    d.wait_for(lambda: (d.t() or 0) > 0, 15, "t > 0")
    for box in ["show-hist", "show-probe", "trails", "arrows"]:
        d.js("const e = document.getElementById(arguments[0]); if (!e.checked) e.click();", box)
    time.sleep(2.5)
    d.note(f"desktop: {d.screenshot('page.png')}")
    d.set_value("colour", "speed", ["change"])
    d.click("ghosts")
    time.sleep(0.5)
    d.note(f"by speed, ghosts: {d.screenshot('page-speed.png')}")
    d.click("large")
    time.sleep(0.6)
    d.note(f"large mode: {d.screenshot('page-large.png')}")
    d.click("large")
    path, wide = d.phone_screenshot("page-phone.png")
    d.note(f"phone: {path}")
    assert wide <= 390, f"the phone layout scrolls sideways ({wide}px wide at a 390 px window)"
