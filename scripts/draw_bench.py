#!/usr/bin/env python3
"""The cell view's draw time for a large bed (the target: 10 000 spheres drawn at 60 fps). Opens the
release page in headless Chromium (tests/e2e/helpers.py), sets the sphere count to COUNT (the
cell grows below jamming, the solver turns iterative), pauses, then redraws the cell DRAWS times,
one asked per animation frame (the ghost copies toggled on and off, so
the cell is drawn as it was), and reads the page's draw hooks:
window.stokesbedCellDraws and window.stokesbedCellDrawMs (draws and their time on the main
thread). Prints the mean draw time and the redraws per second reached. Headless Chromium draws
its canvas in software (--disable-gpu), so the time bounds a GPU canvas's from above.

Usage: python3 scripts/draw_bench.py [--count 10000] [--draws 60]   (build first: trunk build --release)
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import helpers  # noqa: E402

REDRAW = """
const [draws, done] = [arguments[0], arguments[arguments.length - 1]];
const frame = () => new Promise(r => requestAnimationFrame(() => r()));
(async () => {
  const read = () => [window.stokesbedCellDraws || 0, window.stokesbedCellDrawMs || 0, performance.now()];
  await frame(); await frame();
  const [n0, ms0, t0] = read();
  for (let k = 0; k < draws; k++) { const g = document.getElementById('ghosts'); g.click(); g.click(); await frame(); }
  const [n1, ms1, t1] = read();
  done([n1 - n0, ms1 - ms0, t1 - t0]);
})();
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=10000)
    ap.add_argument("--draws", type=int, default=60)
    args = ap.parse_args()
    with helpers.release_page(1280, 1100) as p:
        p.fresh()
        p.wait_running(60)
        p.set_value("in-count", str(args.count), ["change"])
        p.confirm_restart()
        # The worker's header names the far field: spectral once the bed is past the dense limit.
        p.wait_for(lambda: (args.count < 2000 or "spectral" in p.params()) and (p.t() or 0) > 0, 300,
                   lambda: f"the bed's first step (params {p.params()!r})")
        if p.text("play").strip().lower().startswith("pause"):
            p.click("play")
        print(p.params())
        p.driver.set_script_timeout(600)
        draws, ms, wall = p.driver.execute_async_script(REDRAW, args.draws)
        print(f"{args.count} spheres: {draws} draws, {ms / max(draws, 1):.2f} ms a draw on the main thread, "
              f"{1000 * draws / wall:.1f} redraws a second (one asked per animation frame)")
        print("console:", p.console())


if __name__ == "__main__":
    main()
