"""The regime explorer: the live regime badge and its strip under h(t)."""
from helpers import CHART_INK

LABELS = ("packed", "settling", "homogeneous", "bubbling", "slugging", "channeling", "spouting",
          "transport", "agglomerated")


def test_regime_badge_labels_the_bubbling_preset(page):
    d = page
    if "paused" in d.status():  # an earlier test may have left the shared page paused
        d.click("play")
        d.wait_for(lambda: "running" in d.status(), 10, "running")
    d.set_value("preset", "bubbling", ["change"])
    d.confirm_restart()
    d.wait_for(lambda: d.params().startswith("bubbling ") and (d.t() or 0) > 0, 20, "bubbling to run")
    assert d.text("regime").startswith("regime: the first label after 50"), d.text("regime")
    seen = {}

    def labelled():
        text, t = d.text("regime"), d.t() or 0
        if text.split(":")[0] in LABELS:
            seen.update(text=text, t=t)
            return True
        return False

    # 500 steps of the full tier: seconds here, a minute or two on a loaded machine.
    d.wait_for(labelled, 180, lambda: f"a label in #regime (it says {d.text('regime')!r} at t = {d.t()})")
    d.note(f"badge at t = {seen['t']:.1f}: {seen['text']!r}")
    assert seen["t"] <= 100, f"the first label came at t = {seen['t']}"
    words = seen["text"].split(": ", 1)[1]
    assert any(c.isdigit() for c in words), f"no evidence in {seen['text']!r}"
    # The badge's edge has the label's colour, and the strip is drawn at the bottom of h(t).
    edge = d.js("return getComputedStyle(document.getElementById('regime')).borderLeftColor;")
    assert edge != "rgb(204, 204, 204)", f"the badge has no label colour: {edge}"
    assert d.js(CHART_INK, "chart-com") > 500
    d.note(f"screenshot: {d.screenshot('page-regime.png')}")
