"""Share links (the address bar reproduces a run; damaged or foreign links open the defaults) and
the exports and import."""
import os
import time

from helpers import ROOT, share_fragment

CELL = "return document.getElementById('cell').toDataURL();"


def test_share_link_reproduces(page):
    d = page
    d.set_value("in-st", "3.3", ["change"])
    d.set_value("in-u", "0.8", ["change"])
    d.set_value("in-width", "5", ["change"])
    d.wait_for(lambda: " St 3.3 " in d.params() and "spout 5" in d.params(), 10, "St 3.3 and a spout")
    d.click("play")
    d.wait_for(lambda: "paused" in d.status(), 10, "paused")
    want = d.params()
    d.click("share")
    link = d.wait_for(lambda: d.js("return document.getElementById('share-url').value;"), 10, "the share link")
    assert "#z=" in link, link
    d.go("about:blank")
    d.go(link)
    d.wait_for(lambda: d.params() == want, 15, lambda: f"the shared parameters {want!r} (got {d.params()!r})")
    assert "paused" in d.status() and "shared" in d.status(), d.status()

    # Same seed, same trajectory: step the shared run twice over; the cells drawn match.
    def stepped():
        for _ in range(3):
            a = d.t() or 0
            d.click("step")
            d.wait_for(lambda: (d.t() or 0) > a, 10, "a step")
        time.sleep(0.3)
        return d.t(), d.js(CELL)
    first = stepped()
    d.go("about:blank")
    d.go(link)
    d.wait_for(lambda: d.params() == want, 15, "the shared parameters again")
    assert stepped() == first, "the shared link did not reproduce the trajectory"


def test_shared_link_resumes_at_the_shared_time(page, fresh_page):
    d = page
    if "paused" in d.status():
        d.click("play")
    # The worker's own word: a frame that says running, then one that says paused.
    d.wait_for(lambda: " running" in d.status(), 10, lambda: f"running (status {d.status()!r})")
    t0 = d.t()
    d.wait_for(lambda: (d.t() or 0) > t0 + 3, 30, "the run to go on for 3 time units")
    d.click("play")
    d.wait_for(lambda: " paused" in d.status(), 10, "paused")
    t = d.t()
    want = d.params()
    # The box may still hold an earlier test's link: wait for the new one.
    d.js("document.getElementById('share-url').value = '';")
    d.click("share")
    link = d.wait_for(lambda: d.js("return document.getElementById('share-url').value;"), 10, "the share link")
    other = fresh_page(link[link.index("#"):])
    other.wait_for(lambda: other.params(), 20, lambda: f"the shared run (status {other.status()!r})")
    assert other.t() == t, f"opened at t = {other.t()}, shared at t = {t}"
    assert other.params() == want and "run shared at time" in other.status(), other.status()
    other.click("step")
    other.wait_for(lambda: (other.t() or 0) > t, 10, "a step past the shared time")


def test_bad_share_links_open_defaults(tab):
    d = tab
    for fragment, words in [("#s=@@not-base64@@", "damaged"),
                            (share_fragment({"version": 1, "scene": {}, "paused": False}), "format 1"),
                            ("#whatever", "not one of ours")]:
        d.fresh(fragment)
        d.wait_for(lambda: words in d.status() and (d.t() or 0) > 0, 15,
                   lambda: f"the message {words!r} and the defaults running (status {d.status()!r})")
        assert d.params().startswith("sedimentation ") and " St 10 " in d.params(), d.params()


def test_exports_and_import(page):
    d = page
    last = "return window.stokesbedLastExport || null;"
    d.wait_for(lambda: len(d.status()) > 0, 5, "status")
    time.sleep(0.5)
    d.click("export-csv")
    e = d.js(last)
    assert e and e["name"].endswith(".csv") and e["head"].startswith("t,kinetic_energy"), e
    d.click("export-scene")
    d.wait_for(lambda: (d.js(last) or {}).get("name", "").endswith(".json"), 10, "the scene JSON")
    e = d.js(last)
    assert '"positions"' in e["head"] or e["size"] > 1000, e
    for kind in ["cell", "plots"]:
        d.click(f"export-{kind}")
        e = d.js(last)
        assert e and e["head"].startswith("data:image/png") and e["size"] > 2000, (kind, e)
    d.js("window.stokesbedImport('{not a scene');")
    d.wait_for(lambda: "import failed" in d.status(), 5, "the import error")
    assert "import failed" in d.text("msg-import")
    with open(os.path.join(ROOT, "assets", "scenes", "bubbling.json")) as f:
        scene = f.read()
    d.js("window.stokesbedImport(arguments[0]);", scene)
    d.wait_for(lambda: d.params().startswith("bubbling ") and "imported" in d.status(), 10, "the imported scene")
