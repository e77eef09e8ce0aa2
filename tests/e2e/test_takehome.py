"""Take-home in the browser: a WebM clip of the cell recorded with MediaRecorder (start, stop,
saved with its bytes), and the printable summary page with the cell and plots as images."""
import time

LAST = "return window.stokesbedLastExport || null;"


def test_a_clip_of_the_cell_and_the_printable_summary(tab):
    d = tab
    d.fresh()
    d.wait_running()
    d.click("export-clip")
    d.wait_for(lambda: d.text("export-clip") == "Stop and save clip", 5, "the recorder running")
    time.sleep(1.5)
    d.click("export-clip")
    d.wait_for(lambda: (d.js(LAST) or {}).get("name", "").endswith(".webm"), 10,
               lambda: f"the clip saved (status {d.status()!r})")
    clip = d.js(LAST)
    assert clip["size"] > 1000, clip
    d.note(f"1.5 s clip of the cell: {clip['size']} bytes")
    assert d.text("export-clip") == "Record clip"
    d.click("export-summary")
    d.wait_for(lambda: (d.js(LAST) or {}).get("name", "").endswith("-summary.html"), 10, "the summary")
    summary = d.js(LAST)
    assert summary["head"].startswith("<!doctype html>") and summary["size"] > 20000, summary["size"]
    html = d.js("return document.getElementById('params').textContent;")
    assert html, "the page has parameters to summarise"
