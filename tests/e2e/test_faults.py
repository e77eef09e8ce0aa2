"""Faults survived in the browser: the worker killed mid-run (window.stokesbedKillWorker, which
terminates it as a crash would, without telling the page) is noticed through its lifeline, a
new worker resumes the run from the last good state and the page says so; a step that fails (RK4
refusing an unstable step) pauses the run on the last good frame with the reason, and the run
goes on once the cause is gone."""
import base64
import json
import os
import zlib

import helpers
from helpers import share_fragment


def link_time(url):
    """The clock of the run in a `#z=` share link (raw deflate of JSON, base64url)."""
    data = url.split("#z=", 1)[1]
    packed = base64.urlsafe_b64decode(data + "=" * (-len(data) % 4))
    return json.loads(zlib.decompress(packed, -15))["scene"]["time"]


def test_a_killed_worker_is_replaced_and_the_run_resumes(tab):
    d = tab
    d.fresh()
    # Past the first refresh of the address bar's resumable state (every 5 s while running).
    d.wait_for(lambda: "#z=" in d.driver.current_url and link_time(d.driver.current_url) > 0, 20,
               "a resumable state in the address bar")
    good = link_time(d.driver.current_url)
    d.js("window.stokesbedKillWorker();")
    status = d.wait_for(lambda: "worker stopped unexpectedly" in d.status() and d.status(), 10,
                        lambda: f"the page noticing (status {d.status()!r})")
    assert "resumed the run from its last good state" in status, status
    resumed = float(status.split("t = ")[-1].split()[0])
    assert good <= resumed, (good, resumed)
    d.wait_for(lambda: (d.t() or 0) > resumed + 1, 20, lambda: f"the new worker running on (t = {d.t()})")
    d.screenshot("worker-recovered.png")


def test_a_failed_step_keeps_the_last_good_frame(tab):
    d = tab
    with open(os.path.join(helpers.ROOT, "assets", "scenes", "sedimentation.json")) as f:
        scene = json.load(f)
    scene["fidelity"].update({"hydrodynamics": "free-draining", "stepper": "rk4"})
    d.fresh(share_fragment({"version": 2, "scene": scene, "paused": False, "steps_per_frame": 5}))
    d.wait_for(lambda: (d.t() or 0) > 2, 20, "the RK4 run")
    d.set_value("in-st", "0.01", ["change"])
    d.wait_for(lambda: "RK4 is unstable" in d.status(), 10, lambda: f"the refusal (status {d.status()!r})")
    assert "paused" in d.status() or "blow-up" in d.status(), d.status()
    kept = d.t()
    assert kept and kept > 2, d.status()
    d.screenshot("failed-step.png")
    d.set_value("in-st", "10", ["change"])
    d.click("play")
    d.wait_for(lambda: (d.t() or 0) > kept + 1, 20, lambda: f"the run going on from t = {kept} (t = {d.t()})")
