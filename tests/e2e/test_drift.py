"""Native against wasm: one scene and seed (the bubbling preset, 100 spheres) run by `stokesbed run`
(x86-64) and in the page's worker (wasm32). Both do IEEE double arithmetic, but not always in the
same order or rounding: faer picks its SIMD kernels at run time (AVX2 with fused multiply-adds
natively, simd128 without them in the page) and the exponentials and powers come from the
platform's libm natively and from Rust's own in wasm. So the series part in the last bit at the
first step (E at t = 0.1); the bed's instabilities then grow that by about ten orders of magnitude
per 100 time units (~1e-14 at t = 10, ~1e-12 at 50, ~1e-8 at 100, ~0.2 a at 200) until the two runs
are different realisations of the same flow. The test prints the drift (time, max |Δx| and |Δu|
over the spheres, |ΔE|/E, |Δh|/h), asserts the agreement up to t = 50 and that late time averages
agree within their standard errors. About 50 s (the CLI and the browser side by side).

The native side is the debug/test-profile binary `cargo test` builds (target/debug/stokesbed,
or $STOKESBED_BIN), resumed from its own final.json at every checkpoint (a resumed run continues
bit for bit: tests/core/reproducibility.rs). The page's state at a checkpoint is read from its
share link (exact f64 positions and velocities); its series from the exported CSV."""
import base64
import json
import math
import os
import subprocess
import tempfile
import threading
import time
import zlib

import pytest

from helpers import ROOT, share_fragment

SCENE = "bubbling"
# Checkpoints (a/u_t). The bed settles from its random start until t ≈ 150 and bubbles from then
# on (h ≈ 19 a, fluctuating over tens of time units); the statistics are over (LATE, END].
CHECKPOINTS = [0.1, 0.5, 1, 2, 5, 10, 20, 50, 100, 150, 200, 300, 400]
LATE, END = 200.0, CHECKPOINTS[-1]
# Agreement asserted up to SHORT: max |Δx| and |Δu| at most SHORT_TOLERANCE (radii, u_t); measured
# 2e-12 at t = 50 and 6e-9 at 100. A one-ulp change of one coordinate at t = 0, natively, grows
# alike: 2e-12 by t = 50, 3e-9 by 100, O(L) by 200.
SHORT, SHORT_TOLERANCE = 50.0, 1e-9
# By t = 200 the runs have parted (|Δx| 0.2 a there, ~L/2 from 300): the late means and within-block standard
# deviations of h and E agree within this many standard errors of their difference, each error
# from the spread over 8 blocks of BLOCK (h wanders over tens of time units, so these errors are
# rough; 4 of them keeps a false alarm below ~1% with 7 degrees of freedom).
STANDARD_ERRORS = 4.0
BLOCK = 25.0

BIN = os.environ.get("STOKESBED_BIN", os.path.join(ROOT, "target", "debug", "stokesbed"))

# Keeps the Blob of the next download, so the test reads the exported CSV whole.
KEEP_BLOBS = """
if (!window.stokesbedBlobs) {
  window.stokesbedBlobs = [];
  const create = URL.createObjectURL;
  URL.createObjectURL = function (b) { window.stokesbedBlobs.push(b); return create.call(URL, b); };
}"""
LAST_BLOB_TEXT = "const done = arguments[arguments.length - 1]; window.stokesbedBlobs.at(-1).text().then(done);"


def native(scene_json, out):
    """The CLI's states at the checkpoints and its series (rows of floats; the header's names)."""
    if not os.path.exists(BIN):
        pytest.fail(f"{BIN} missing: build it first (cargo build --bin stokesbed, or cargo test)", pytrace=False)
    states, rows, header = {}, [], None
    scene = os.path.join(out, "scene.json")
    with open(scene, "w") as f:
        f.write(scene_json)
    for t in CHECKPOINTS:
        d = os.path.join(out, f"t{t}")
        subprocess.run([BIN, "run", scene, "--until", str(t), "--out", d], check=True, capture_output=True)
        scene = os.path.join(d, "final.json")
        with open(scene) as f:
            states[t] = json.load(f)
        with open(os.path.join(d, "series.csv")) as f:
            lines = f.read().splitlines()
        header = lines[0].split(",")
        # A resumed run's first row is the state it resumed: the previous run's last row.
        rows += [[float(x) for x in line.split(",")[:6]] for line in lines[1 if not rows else 2:]]
    return states, rows, header[:6]


def decode(link):
    """The ShareState in a #z= link: base64url of raw-deflate JSON (web/src/page/share/mod.rs)."""
    data = link[link.index("#z=") + 3:]
    packed = base64.urlsafe_b64decode(data + "=" * (-len(data) % 4))
    return json.loads(zlib.decompress(packed, -15))


def share_link(d):
    d.js("document.getElementById('share-url').value = '';")
    d.click("share")
    return d.wait_for(lambda: d.js("return document.getElementById('share-url').value;"), 120, "the share link")


def wasm(d, scene):
    """The page's states at the checkpoints and its series, stepping its worker exactly."""
    d.fresh(share_fragment({"version": 4, "scene": scene, "paused": True, "steps_per_frame": 10}))
    d.wait_for(lambda: "paused" in d.status() and d.t() == 0, 30, lambda: f"the paused scene ({d.status()!r})")
    states, step = {}, 0
    for t in CHECKPOINTS:
        target = round(t / scene["dt"])
        while step < target:
            n = min(1000, target - step)
            d.js("window.stokesbedSend(arguments[0]);", json.dumps({"type": "Step", "n": n}))
            step += n
        # The worker answers in order: the snapshot is of the state after these steps.
        state = decode(share_link(d))["scene"]
        states[t] = state
    d.js(KEEP_BLOBS)
    d.click("export-csv")
    csv = d.driver.execute_async_script(LAST_BLOB_TEXT)
    lines = csv.splitlines()
    rows = [[float(x) for x in line.split(",")[:6]] for line in lines[1:]]
    # A frame without steps (the one after SetBudget) repeats the current sample: once per time.
    rows = [r for k, r in enumerate(rows) if k == 0 or r[0] != rows[k - 1][0]]
    return states, rows, lines[0].split(",")[:6]


def max_gap(a, b, cell):
    """Max over the spheres of |Δx|, |Δz| (minimum image) and of |Δu| between two states."""
    pa, pb = a["mobile"]["positions"]["positions"], b["mobile"]["positions"]["positions"]
    va, vb = a["mobile"]["positions"]["velocities"], b["mobile"]["positions"]["velocities"]
    image = lambda d, l: abs(d - l * round(d / l))
    dx = max(max(image(p[0] - q[0], cell[0]), image(p[1] - q[1], cell[2])) for p, q in zip(pa, pb))
    du = max(max(abs(u[0] - w[0]), abs(u[1] - w[1])) for u, w in zip(va, vb))
    return dx, du


def window_stats(rows, col):
    """Over the late window, in blocks of BLOCK time units: the mean of column `col` and the mean
    of its standard deviation within a block (the fluctuations faster than a block), each with its
    standard error from the spread of the blocks' values."""
    blocks = {}
    for r in rows:
        if LATE < r[0] <= END + 1e-9:
            blocks.setdefault(int((r[0] - LATE - 1e-9) // BLOCK), []).append(r[col])

    def mean_std(xs):
        m = sum(xs) / len(xs)
        return m, math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))

    means, stds = mean_std([mean_std(b)[0] for b in blocks.values()]), mean_std([mean_std(b)[1] for b in blocks.values()])
    n = math.sqrt(len(blocks))
    return means[0], means[1] / n, stds[0], stds[1] / n


def test_native_and_wasm_agree_at_short_times_and_in_their_statistics(tab):
    d = tab
    with open(os.path.join(ROOT, "assets", "scenes", f"{SCENE}.json")) as f:
        scene_json = f.read()
    scene = json.loads(scene_json)
    # The CLI runs beside the browser (one core each).
    started, result = time.time(), {}

    def run_native():
        with tempfile.TemporaryDirectory(prefix="stokesbed-drift-") as out:
            result["native"] = native(scene_json, out)
        result["native_s"] = time.time() - started

    cli = threading.Thread(target=run_native)
    cli.start()
    theirs, wasm_rows, wasm_header = wasm(d, scene)
    wasm_s = time.time() - started
    cli.join()
    assert "native" in result, "the CLI runs failed (see the thread's traceback above)"
    ours, native_rows, native_header = result["native"]
    d.note(f"{SCENE}, {len(scene['fixed'])} fixed + {scene['mobile']['random']['count']} mobile, "
           f"to t = {END:g}: native {result['native_s']:.1f} s (test profile), wasm {wasm_s:.1f} s, side by side")

    assert native_header == wasm_header == ["t", "kinetic_energy", "com_height", "std_ux", "std_uz", "std_speed"]
    assert len(native_rows) == len(wasm_rows) == round(END / scene["dt"]) + 1, (len(native_rows), len(wasm_rows))
    # The clocks are the same f64s (t = k·dt on both), so are the times of the states.
    assert [r[0] for r in native_rows] == [r[0] for r in wasm_rows]
    first = next((r[0] for r, s in zip(native_rows, wasm_rows) if r != s), None)
    d.note(f"the series are bit-identical before t = {first}, the first row that differs")
    d.note("drift:   t      max|Δx|     max|Δu|    |ΔE|/E      |Δh|/h")
    by_t = {round(r[0], 9): (r, s) for r, s in zip(native_rows, wasm_rows)}
    for t in CHECKPOINTS:
        a, b = ours[t], theirs[t]
        assert a["time"] == b["time"], (t, a["time"], b["time"])
        dx, du = max_gap(a, b, scene["cell"])
        r, s = by_t[round(a["time"], 9)]
        de, dh = abs(r[1] - s[1]) / r[1], abs(r[2] - s[2]) / r[2]
        d.note(f"drift: {t:6g}  {dx:10.3e}  {du:10.3e}  {de:10.3e}  {dh:10.3e}")
        if t <= SHORT:
            assert dx <= SHORT_TOLERANCE and du <= SHORT_TOLERANCE, (t, dx, du)

    for col, name in [(2, "h"), (1, "E")]:
        a, b = window_stats(native_rows, col), window_stats(wasm_rows, col)
        for k, what in [(0, "mean"), (2, "std within a block of")]:
            gap, bound = abs(a[k] - b[k]), STANDARD_ERRORS * math.hypot(a[k + 1], b[k + 1])
            d.note(f"{what} {name} over ({LATE:g}, {END:g}]: native {a[k]:.5g} ± {a[k + 1]:.2g}, "
                   f"wasm {b[k]:.5g} ± {b[k + 1]:.2g}; |Δ| {gap:.3g} ≤ {bound:.3g}")
            assert gap <= bound, (what, name, a, b)
