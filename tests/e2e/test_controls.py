"""The controls: sliders applied mid-run and range-checked, the units panel, the fidelity panel
(measured settings, automatic choice, the wasm cost table, cohesion's y-images) and the benchmark."""
import re
import time


def test_sliders_apply(page):
    d = page
    d.set_value("in-st", "2.5", ["change"])
    d.wait_for(lambda: " St 2.5 " in d.params(), 10, "the worker to echo St 2.5")
    # The u* slider (range input) applies mid-run: position 500 of 1000 is u* 1.5.
    d.set_value("range-u", "500")
    d.wait_for(lambda: "u* 1.5" in d.params(), 10, "the worker to echo u* 1.5")
    d.set_value("in-width", "3.5", ["change"])
    d.wait_for(lambda: "spout 3.5" in d.params(), 10, "the worker to echo the spout width")
    d.set_value("in-fmax", "20", ["change"])
    d.wait_for(lambda: "F_max 20" in d.params(), 10, "the worker to echo F_max")
    d.set_value("in-dt", "0.05", ["change"])
    d.wait_for(lambda: " dt 0.05 " in d.params(), 10, "the worker to echo dt")
    d.set_value("tier", "far-field", ["change"])
    d.set_value("stepper", "backward-euler", ["change"])
    d.wait_for(lambda: "far-field · backward-euler" in d.params(), 10, "the tier and stepper echo")
    d.set_value("in-speed", "20", ["change"])
    d.wait_for(lambda: "20 steps/frame" in d.params(), 10, "the speed echo")
    # Out of range: a message beside the control and in #status; the run keeps St 2.5.
    d.set_value("in-st", "50000", ["change"])
    d.wait_for(lambda: "between" in d.text("msg-st"), 5, "the range message beside St")
    # The core's message, as the CLI and a scene file get it.
    assert "st: must be between 0.001 and 10000; got 50000" in d.status(), d.status()
    time.sleep(0.3)
    assert " St 2.5 " in d.params(), d.params()
    # The worker refuses a bad value sent past the page's checks and keeps the last good one.
    d.js("window.stokesbedSend(JSON.stringify({type: 'Set', key: 'st', value: '-3'}));")
    d.wait_for(lambda: "kept the last good value" in d.status(), 10, "the worker's refusal")
    assert " St 2.5 " in d.params(), d.params()
    # A configuration change asks first, then restarts.
    d.set_value("in-seed", "7", ["change"])
    d.wait_for(lambda: d.visible("confirm"), 5, "the confirm prompt")
    assert "restart" in d.text("confirm-text").lower(), d.text("confirm-text")
    d.click("confirm-yes")
    d.wait_for(lambda: "seed 7" in d.params() and (d.t() or 0) > 0, 15, "the restart with seed 7")
    assert " St 2.5 " in d.params(), "a restart keeps the mid-run settings: " + d.params()


def test_units_panel(page):
    d = page
    d.set_value("unit-a", "5", ["input"])
    assert d.text("unit-st") == "0.507", d.text("unit-st")
    assert d.text("unit-ut").startswith("4.98"), d.text("unit-ut")
    d.set_value("unit-a", "30", ["input"])
    assert d.text("unit-st").startswith("109"), d.text("unit-st")
    d.set_value("unit-a", "200", ["input"])
    assert "outside the Stokes regime" in d.text("units-flag"), d.text("units-flag")
    d.set_value("unit-a", "10", ["input"])
    d.click("apply-st")
    # 10 µm: St 4.058 (docs/MODEL.md §Dimensional numbers: ≈ 4.06), applied to 3 significant digits.
    d.wait_for(lambda: " St 4.06 " in d.params(), 10, "the computed St applied")


def test_fidelity_panel(tab):
    d = tab
    d.fresh()
    d.wait_for(lambda: (d.t() or 0) > 0, 15, "t > 0")
    m = d.text("fidelity-measured")
    assert m.startswith("Measured setting “default”") and "U0 error" in m and "ms/step" in m, m
    d.set_value("far-field", "direct 1e-8", ["change"])
    d.wait_for(lambda: "direct 1e-8" in d.params(), 20, "the worker to echo the direct far field")
    assert "“direct 1e-8”" in d.text("fidelity-measured"), d.text("fidelity-measured")
    d.set_value("cutoff", "6", ["change"])
    d.wait_for(lambda: "cutoff 6" in d.params(), 20, "the worker to echo cutoff 6")
    # Two knobs away from the default: the study did not measure it, and says so.
    assert d.text("fidelity-measured").startswith("Not measured"), d.text("fidelity-measured")
    d.set_value("stepper", "rk4", ["change"])
    d.wait_for(lambda: "· rk4 ·" in d.params(), 10, "the worker to echo rk4")
    assert d.visible("fidelity-warning"), "no RK4 warning"
    assert "RK4 is explicit" in d.text("fidelity-warning"), d.text("fidelity-warning")
    # Automatic choice: the cheapest studied setting within 0.05 radii of trajectory error.
    d.set_value("auto-measure", "trajectory", ["change"])
    d.set_value("auto-target", "0.05", ["input"])
    d.click("auto-choose")
    d.wait_for(lambda: "chose “" in d.status(), 5, "the automatic choice in #status")
    label = re.search(r"chose “([^”]+)”", d.status()).group(1)
    d.note(f"chose {label!r}: {d.status()!r}")
    assert f"“{label}”" in d.text("fidelity-measured"), d.text("fidelity-measured")
    d.wait_for(lambda: "table 0.25 · cutoff 4" in d.params() and "· rk4 ·" not in d.params(), 10,
               "the worker to echo the chosen setting")
    assert not d.visible("fidelity-warning"), "stale RK4 warning"
    d.set_value("auto-target", "1e-9", ["input"])
    d.click("auto-choose")
    d.wait_for(lambda: "no studied setting" in d.text("msg-auto"), 5, "the message for an unreachable target")
    # This browser's cost of every studied setting (wasm in the worker).
    d.click("cost-run")
    d.wait_for(lambda: "wasm in this browser" in d.text("cost-out"), 300, "the wasm cost table")
    table = d.text("cost-out").splitlines()
    d.note("wasm cost table:\n    " + "\n    ".join(table))
    # Header, one line per studied setting (18: the default and 17 one-knob changes), footer.
    assert len(table) == 20 and table[0].startswith("setting"), table
    default = next(line for line in table if line.startswith("default "))
    assert float(default.split()[1]) > 0, default
    assert "this browser (wasm)" in d.text("fidelity-measured"), d.text("fidelity-measured")
    # Cohesion's y-images: refused while cohesion is off, applied mid-run when it is on.
    assert d.js("return document.getElementById('y-images').disabled;"), "y-images enabled without cohesion"
    d.set_value("preset", "mixed-cohesive", ["change"])
    d.confirm_restart()
    d.wait_for(lambda: d.params().startswith("mixed-cohesive "), 20, "mixed-cohesive to run")
    d.click("y-images")
    d.wait_for(lambda: "F_max 20 with y-images" in d.params(), 10, "the worker to echo cohesion with y-images")
    d.click("y-images")
    d.wait_for(lambda: "F_max 20 ·" in d.params(), 10, "the worker to echo in-plane cohesion")


def test_bench_in_worker(page):
    d = page
    d.set_value("bench-repeats", "1", ["input"])
    d.click("bench-run")
    d.wait_for(lambda: "total_ms" in d.text("bench-out"), 180, "the benchmark tables")
    stages, large = d.text("bench-out").split("steps/s", 1)
    rows = [line.split() for line in stages.splitlines()[1:] if "+" in line and line.split()[0][0].isdigit()]
    assert [r[0] for r in rows] == ["25+5", "50+5", "100+5", "200+5", "400+5"], rows
    assert all(float(r[6]) > 0 for r in rows), rows
    d.note(f"N = 100 + 5 total (1 repeat): {rows[2][6]} ms")
    # The large beds: whole steps by the iterative solve with the spectral far field.
    beds = [line.split() for line in large.splitlines() if "+" in line]
    assert [(b[0].split("+")[0], b[1]) for b in beds] == [("1000", "random"), ("1000", "packed"), ("4000", "random")], large
    assert all(b[3] == "iterative" and float(b[7]) > 0 for b in beds), large
    d.note("large beds (wasm, steps/s): " + ", ".join(f"N = {b[0]}: {b[8]}" for b in beds))
    settled = [line for line in large.splitlines() if "settled" in line]
    assert len(settled) == len(beds) and all("ms/step" in s for s in settled), large
    d.note("settled: " + " | ".join(s.strip() for s in settled))
