"""The page loads, runs, pauses, survives bad messages and a worker panic, answers the keyboard,
and runs every preset."""
import os
import time

from helpers import CHART_INK, ROOT


def test_first_frame(tab):
    d = tab
    t0 = time.time()
    d.fresh()
    d.wait_for(lambda: (d.t() or 0) > 0, 20, "#status to show t > 0")
    d.note(f"first t > 0 after {time.time() - t0:.2f}s: {d.status()!r}")
    first = d.js("return window.stokesbedFirstFrameMs || null;")
    assert first is not None, "window.stokesbedFirstFrameMs is not set"
    d.note(f"first frame drawn {first:.0f} ms after navigation start")
    assert first < 2000, f"first frame after {first:.0f} ms (want < 2000)"
    assert "steps/s" in d.status(), d.status()
    time.sleep(0.3)
    d.note(f"screenshot while settling: {d.screenshot('page-settling.png')}")


def test_time_advances(page):
    d = page
    a = d.t()
    d.wait_for(lambda: d.t() > a + 1.0, 20, "t to advance")
    ink = d.js(CHART_INK, "chart-com")
    assert ink > 500, f"the chart is nearly blank ({ink} pixels)"
    ink = d.js(CHART_INK, "cell")
    assert ink > 2000, f"the cell is nearly blank ({ink} pixels)"
    time.sleep(1.0)
    d.note(f"screenshot: {d.screenshot('page-start.png')}")


def test_pause_stops_time(page):
    d = page
    d.click("play")
    d.wait_for(lambda: "paused" in d.status(), 10, "paused")
    a = d.t()
    time.sleep(1.0)
    assert d.t() == a, "time moved while paused"
    d.click("play")
    d.wait_for(lambda: d.t() > a, 10, "time to move again")


def test_malformed_message_reported(page):
    d = page
    d.js("window.stokesbedSend('{this is not json');")
    d.wait_for(lambda: "malformed message" in d.status(), 10, "the malformed-message error in #status")
    a = d.t()
    d.wait_for(lambda: d.t() > a, 10, "the run to go on after a bad message")


def test_panic_reported_and_survived(page):
    d = page
    d.js("window.stokesbedSend(JSON.stringify({type: 'InjectPanic'}));")
    d.wait_for(lambda: "panic" in d.status(), 10, "the panic in #status")
    d.note(f"after the panic: {d.status()!r}")
    a = d.t()
    d.click("play")  # pause
    d.click("play")  # run again: the worker recovers
    d.wait_for(lambda: (d.t() or 0) > a + 0.5, 15, "the worker to run again after the panic")


def test_keyboard_shortcuts(page):
    d = page
    d.wait_for(lambda: "running" in d.status(), 10, "running")
    d.key(" ")
    d.wait_for(lambda: "paused" in d.status(), 10, "space to pause")
    a = d.t()
    d.key("s")
    d.wait_for(lambda: d.t() > a, 10, "s to step")
    d.key("r")
    d.wait_for(lambda: d.t() == 0, 10, "r to reset")
    d.key(" ")
    d.wait_for(lambda: (d.t() or 0) > 0 and "running" in d.status(), 10, "space to run")


def test_every_preset_runs(page):
    d = page
    names = d.js("return [...document.getElementById('preset').options].map(o => o.value);")
    assert names, "no presets in the selector"
    for name in names:
        d.set_value("preset", name, ["change"])
        d.confirm_restart()
        d.wait_for(lambda: d.params().startswith(name + " ") and (d.t() or 0) > 0, 20, f"{name} to run")
        a = d.t()
        d.wait_for(lambda: d.t() > a, 20, f"{name}: t to advance")
        assert "error" not in d.status(), f"{name}: {d.status()}"
    d.note(f"{len(names)} presets ran: {', '.join(names)}")
    files = len([f for f in os.listdir(os.path.join(ROOT, "assets", "scenes")) if f.endswith(".json")])
    if len(names) < files:
        d.note(f"NOTE: the core's scene::PRESETS lists {len(names)} of the {files} scenes in assets/scenes/")

