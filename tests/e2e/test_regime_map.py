"""The map panel: the shipped map with the run's ring, the ring following u*, a click loading a
point, "Explore around here" on two background workers with Cancel, the fluidization curve."""
from helpers import CHART_INK

# A click on the map canvas at cell (i, j) (j from the bottom), in canvas pixels scaled to the
# drawn size, inside the plot area the page draws (its data-plot: x, y, width, height).
CLICK_CELL = """
const [i, j, nx, ny] = arguments;
const c = document.getElementById('regime-map');
const [x0, y0, pw, ph] = c.dataset.plot.split(',').map(Number);
const x = x0 + (i + 0.5) * pw / nx, y = y0 + ph - (j + 0.5) * ph / ny;
const r = c.getBoundingClientRect(), s = r.width / c.width;
for (const type of ['mousemove', 'click'])
  c.dispatchEvent(new MouseEvent(type, {bubbles: true, clientX: r.left + x * s, clientY: r.top + y * s}));
"""


def panel_shot(d, name):
    """A screenshot of the map panel alone, under target/e2e/."""
    import os
    from helpers import OUT
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, name)
    d.js("document.querySelector('.map-panel').scrollIntoView();")
    d.driver.find_element("css selector", ".map-panel").screenshot(path)
    return path


def open_running(d, **explore):
    """A fresh desktop page, running, with the explore inputs set (`explore_workers="2"`, …)."""
    d.size(1280, 900)
    d.fresh()
    d.wait_running()
    for key, v in explore.items():
        d.set_value(key.replace("_", "-"), v, ["change"])


def ring(d):
    return [float(v) for v in (d.js("return document.getElementById('regime-map').dataset.point;") or "nan,nan").split(",")]


def test_map_ring_follows_u_and_a_click_loads_the_point(tab):
    d = tab
    open_running(d)
    assert d.js(CHART_INK, "regime-map") > 5000, "the shipped map is drawn"
    assert "shipped bubbling" in d.text("map-info"), d.text("map-info")
    x0, y0 = ring(d)
    assert abs(x0 - 0.5) < 1e-6, f"sedimentation has no gas: the ring sits at u* 0 ({x0})"
    d.set_value("in-u", "0.3", ["change"])
    d.wait_for(lambda: abs(ring(d)[0] - 5.5) < 1e-3, 5, lambda: f"the ring at u* 0.3 (cell 5.5), it is at {ring(d)}")
    assert ring(d)[1] == y0, "St did not move"
    # Click the cell u* 0.2 (column 4), St 5.179 (row 3): it asks, then restarts there.
    d.js(CLICK_CELL, 4, 3, 8, 8)
    assert "u* 0.2, St 5.179" in d.text("map-info"), d.text("map-info")
    d.wait_for(lambda: d.visible("confirm"), 5, "the restart prompt")
    assert "Load the map point u* 0.2, St 5.179" in d.text("confirm-text"), d.text("confirm-text")
    d.click("confirm-yes")
    d.wait_for(lambda: d.params().startswith("bubbling ") and "St 5.179" in d.params(), 20,
               lambda: f"the bubbling point running (params {d.params()!r})")
    d.wait_for(lambda: abs(ring(d)[0] - 4.5) < 1e-3 and abs(ring(d)[1] - 3.5) < 1e-3, 5,
               lambda: f"the ring on the loaded cell, it is at {ring(d)}")
    d.note(f"map panel: {panel_shot(d, 'map-panel.png')}")


def test_explore_fills_points_on_two_workers_and_cancels(tab):
    d = tab
    open_running(d, explore_workers="2", explore_size="4", explore_until="100", explore_tier="free-draining")
    t0 = d.t()
    d.click("explore")
    d.wait_for(lambda: "on 2 workers" in d.text("sweep-status"), 10, lambda: d.text("sweep-status"))

    def done():
        text = d.text("sweep-status")
        return int(text.split(" of ")[0]) if text[:1].isdigit() else 0

    d.wait_for(lambda: done() >= 4, 120, lambda: f"4 points ({d.text('sweep-status')!r})")
    assert d.text("map-info").startswith("local sweep"), d.text("map-info")
    d.click("explore-cancel")
    d.wait_for(lambda: "cancelled" in d.text("sweep-status"), 5, lambda: d.text("sweep-status"))
    n = done()
    assert 4 <= n < 16, d.text("sweep-status")
    assert (d.t() or 0) > t0, "the main run kept stepping during the sweep"
    d.note(f"explore: {d.text('sweep-status')!r}; {panel_shot(d, 'map-explore.png')}")


def test_fluidization_curve_from_a_u_sweep(tab):
    d = tab
    open_running(d, explore_workers="2", explore_until="20", explore_tier="free-draining")
    d.click("fluidize")
    d.wait_for(lambda: d.text("sweep-status").endswith("done"), 120, lambda: d.text("sweep-status"))
    assert d.text("sweep-status").startswith("8 of 8 points"), d.text("sweep-status")
    assert d.js(CHART_INK, "fluidization") > 3000
    d.note(f"fluidization: {panel_shot(d, 'map-fluidization.png')}")


def test_a_map_json_imports_through_the_file_chooser(tab):
    import os
    import tempfile
    from helpers import ROOT
    d = tab
    open_running(d)
    # A map as `stokesbed map` writes it: the shipped spout map, imported onto the running scene.
    path = os.path.join(ROOT, "assets", "maps", "spout-thesis", "map.json")
    d.driver.find_element("id", "map-import").send_keys(path)
    d.wait_for(lambda: "imported map map.json: 64 points" in d.status(), 10, lambda: d.status())
    assert d.text("map-info").startswith("imported map.json"), d.text("map-info")
    # A file that is not a map is refused beside the chooser, and the map shown stays.
    bad = os.path.join(tempfile.mkdtemp(), "not-a-map.json")
    with open(bad, "w") as f:
        f.write('{"axes": []}')
    d.driver.find_element("id", "map-import").send_keys(bad)
    d.wait_for(lambda: "map import failed" in d.text("msg-map-import"), 10, lambda: d.text("msg-map-import"))
    assert d.text("map-info").startswith("imported map.json"), d.text("map-info")
