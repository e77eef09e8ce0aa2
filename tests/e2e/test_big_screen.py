"""The bed on the big screen: the cell canvas fills the window (a 1920 × 1080 projector with the
lesson panel shown, the narrow 17.5 × 50 cell and the 70 × 100 wide bed; a 412 px phone), the
projector profile from its toggle and from `projector=1`, and the release build served from a
sub-path (`/course/stokesbed/`) by a plain static server, with and without its WebAssembly; on
the phone the bubbling bed's view ends a little above the bed (`cell_fit::BedView`).
Screenshots under target/e2e/ (big-screen-*.png)."""
import os
import shutil
import tempfile

import helpers
from helpers import DIST, Page

CELL_RECT = """const r = document.getElementById('cell').getBoundingClientRect();
return [r.width, r.height, innerWidth, innerHeight];"""


def cell_share(d):
    """The cell canvas's width and height as fractions of the viewport's."""
    w, h, vw, vh = d.js(CELL_RECT)
    return w / vw, h / vh


def drawn(d, timeout=60):
    """Waits for the first frame of the run just opened (its time in the status)."""
    d.wait_for(lambda: d.t() is not None, timeout, lambda: f"a frame (status {d.status()!r})")


def test_the_cell_fills_a_projector_and_a_phone(tab):
    d = tab
    d.size(1920, 1080)
    d.fresh("#lesson=sedimentation&step=1")
    drawn(d)
    assert d.visible("lesson-panel")
    d.wait_for(lambda: cell_share(d)[1] >= 0.8, 5, lambda: f"the narrow cell at 80 % of the height: {cell_share(d)}")
    d.screenshot("big-screen-narrow.png")
    # The 800-sphere wide bed of "From bubbling to slugging".
    d.fresh("#lesson=bubbling-slugging&step=4")
    drawn(d, 120)
    d.wait_for(lambda: (lambda s: s[0] >= 0.5 or s[1] >= 0.8)(cell_share(d)), 5,
               lambda: f"the wide bed at half the width or 80 % of the height: {cell_share(d)}")
    d.screenshot("big-screen-wide.png")
    # The projector profile: the same room for the cell.
    d.click("projector")
    d.wait_for(lambda: d.js("return document.documentElement.dataset.profile;") == "projector", 5, "the profile")
    assert not d.js("return document.body.classList.contains('large');"), "the profile is not Large mode"
    assert "projector=1" in d.js("return location.hash;")
    d.wait_for(lambda: (lambda s: s[0] >= 0.5 or s[1] >= 0.8)(cell_share(d)), 5, lambda: f"{cell_share(d)}")
    d.screenshot("big-screen-projector.png")
    # The phone: the cell fills the width.
    d.size(412, 915)
    d.fresh("#lesson=sedimentation&step=1")
    drawn(d)
    d.wait_for(lambda: cell_share(d)[0] >= 0.9, 5, lambda: f"the cell across the phone: {cell_share(d)}")
    d.screenshot("big-screen-phone.png")
    # The bubbling bed in its 80-tall cell: the view ends a little above the bed, so the bed fills
    # the phone's first screen (the canvas is less tall for its width than the cell).
    d.fresh("#lesson=bubbling-slugging&step=1")
    drawn(d)
    aspect = lambda: (lambda r: r[1] / r[0])(d.js(CELL_RECT))
    d.wait_for(lambda: aspect() < 0.8 * 80 / 17.5, 5, lambda: f"the view fitted to the bed: h/w {aspect():.2f}")
    d.screenshot("big-screen-phone-bed.png")
    d.size(1280, 900)


def test_the_projector_profile_opens_from_its_link(tab):
    d = tab
    d.size(1920, 1080)
    d.fresh("#lesson=sedimentation&step=2&projector=1")
    drawn(d)
    assert d.js("return document.documentElement.dataset.profile;") == "projector"
    assert d.js("return document.getElementById('projector').getAttribute('aria-pressed');") == "true"
    assert d.js("return location.hash;").endswith("step=2&projector=1")
    assert cell_share(d)[1] >= 0.8, cell_share(d)
    d.click("projector")
    d.wait_for(lambda: not d.js("return document.documentElement.dataset.profile;"), 5, "the profile off")
    assert "projector" not in d.js("return location.hash;")
    d.size(1280, 900)


def course_site(root, drop=None):
    """A static site whose /course/stokesbed/ holds the release build (without `drop`, a file
    name's suffix); returns the folder."""
    folder = os.path.join(root, "course", "stokesbed")
    shutil.copytree(DIST, folder, ignore=lambda _, names: [n for n in names if drop and n.endswith(drop)])
    return folder


def test_the_release_build_runs_from_a_sub_path_and_says_when_it_cannot(tmp_path, request):
    for missing in [None, "_bg.wasm"]:
        root = tempfile.mkdtemp(dir=tmp_path)
        folder = course_site(root, drop=missing and [n for n in os.listdir(DIST) if n.startswith("app-") and n.endswith(missing)][0])
        httpd = helpers.serve(root)
        driver = helpers.chromium()
        try:
            d = Page(driver, f"http://127.0.0.1:{httpd.server_address[1]}/course/stokesbed/")
            d.test = request.node.name
            d.fresh("#lesson=sedimentation&step=1")
            if missing is None:
                d.wait_running(60)
                assert "step 1 of" in d.text("lesson-step")
            else:
                assert not any(n.startswith("app-") and n.endswith(missing) for n in os.listdir(folder))
                d.wait_for(lambda: "could not" in d.status(), 30, lambda: f"the failure named ({d.status()!r})")
                assert "_bg.wasm" in d.status() or "WebAssembly" in d.status(), d.status()
                d.note(f"without its wasm: {d.status()}")
        finally:
            helpers.quit_chromium(driver)
            httpd.shutdown()
            httpd.server_close()
