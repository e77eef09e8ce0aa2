#!/usr/bin/env python3
"""Writes the FT reference cases (tests/core/data/rotation/*.case.json, `stokesbed solve` input)
from a bubbling run's state: `stokesbed run bubbling --until 60 --seed 1 --out DIR`, then
`scripts/rotation_cases.py DIR/final.json`. The reference velocities beside them come from an
independent code (scripts/reference/README.md)."""
import json
import math
import sys

OUT = "tests/core/data/rotation"


def case(cell, particles, fixed, gas, xi_min=1e-8):
    return {
        "cell": cell,
        "particles": particles,
        "fixed": fixed,
        "hydrodynamics": "full",
        "gas": gas,
        "table": False,
        "tolerance": 1e-10,
        "cutoff": 4.0,
        "xi_min": xi_min,
        "rotation": True,
    }


def dist(a, b, cell):
    dx = (a[0] - b[0] + cell[0] / 2) % cell[0] - cell[0] / 2
    dz = (a[1] - b[1] + cell[2] / 2) % cell[2] - cell[2] / 2
    return math.hypot(dx, dz), dx, dz


def close_gaps(pos, cell, gap, pairs):
    """Moves sphere j of the `pairs` closest pairs along their line of centres to the given gap,
    keeping every other pair apart."""
    cand = sorted(
        (dist(pos[i], pos[j], cell)[0], i, j) for i in range(len(pos)) for j in range(i + 1, len(pos))
    )
    moved, done = set(), 0
    for s, i, j in cand:
        if done == pairs or s > 3.0:
            break
        if i in moved or j in moved:
            continue
        _, dx, dz = dist(pos[j], pos[i], cell)
        p = [pos[i][0] + dx * (2 + gap) / s, pos[i][1] + dz * (2 + gap) / s]
        p = [p[0] % cell[0], p[1] % cell[2]]
        if all(k in (i, j) or dist(p, pos[k], cell)[0] > 2.0 + 1e-3 for k in range(len(pos))):
            pos[j] = p
            moved |= {i, j}
            done += 1
    return pos


def main():
    state = json.load(open(sys.argv[1]))
    cell, fixed = state["cell"], state["fixed"]
    mobile = state["mobile"]["positions"]["positions"]
    low = sorted(mobile, key=lambda p: p[1])[:30]
    cases = {
        "distributor-30": case(cell, low, fixed, {"kind": "none"}),
        "distributor-30-gas": case(cell, low, fixed, {"kind": "uniform", "u": 0.2}),
        "distributor-30-spout": case(cell, low, fixed, {"kind": "spout", "u": 1.0, "width": 3.5}),
        "bed-105-gaps": case(cell, close_gaps([list(p) for p in mobile], cell, 1e-7, 4), fixed,
                             {"kind": "uniform", "u": 0.2}),
    }
    c12 = [20.0, 2.0, 40.0]
    twelve = [[2.0 + 4.0 * (k % 4) + 0.7 * (k // 4), 3.2 + 2.3 * (k // 4) + 0.4 * (k % 2)] for k in range(12)]
    cases["cell-12-gas"] = case(c12, twelve, [[2.5, 1.0], [7.5, 1.0], [12.5, 1.0], [17.5, 1.0]],
                                {"kind": "uniform", "u": 0.3})
    for name, c in cases.items():
        with open(f"{OUT}/{name}.case.json", "w") as f:
            json.dump(c, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
