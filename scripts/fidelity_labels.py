#!/usr/bin/env python3
"""Do the cheaper hydrodynamic tiers give the default tier's regime labels? (issue 11, maps)

Runs a sample of map points (presets and --set values below) at each tier in `TIERS`, seeds 1
and 2, through GNU parallel, then prints one markdown row per point: the label and agreement of
each tier's run. The shipped maps (assets/maps/README.md) use the cheapest tier this shows to
keep the labels.

    python3 scripts/fidelity_labels.py [--until 500] [--jobs 2] [--out runs/fidelity-labels]
"""
import argparse
import json
import os
import shlex
import subprocess
import sys

TIERS = ["full", "far-field", "free-draining"]

# (preset, [--set KEY=VALUE, …]): two or three points per map family, across its regimes.
SAMPLE = [
    ("bubbling", ["st=10", "gas.u=0.2"]),
    ("bubbling", ["st=1", "gas.u=0.08"]),
    ("bubbling", ["st=100", "gas.u=0.45"]),
    ("bubbling", ["st=0.1", "gas.u=0.04"]),
    ("slugging", ["st=15", "gas.u=0.3"]),
    ("slugging", ["st=1", "gas.u=0.6"]),
    ("slugging", ["st=100", "gas.u=0.12"]),
    ("spouted-bed", ["gas.u=1", "gas.width=3.5"]),
    ("spouted-bed", ["gas.u=0.5", "gas.width=8"]),
    ("spouted-bed", ["gas.u=0.2", "gas.width=3.5"]),
    ("spouted-bed", ["gas.u=1.3", "gas.width=12"]),
    ("mixed-cohesive", ["cohesion.cohesive.fraction=1", "cohesion.f_max=20", "gas.u=0.3"]),
    ("mixed-cohesive", ["cohesion.cohesive.fraction=1", "cohesion.f_max=2", "gas.u=0.2"]),
    ("mixed-cohesive", ["cohesion.cohesive.fraction=1", "cohesion.f_max=100", "gas.u=0.6"]),
]
SEEDS = [1, 2]


def point_dir(out, i, tier, seed):
    return os.path.join(out, f"p{i:02}-{tier}-s{seed}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="target/release/stokesbed")
    ap.add_argument("--until", type=float, default=500)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="runs/fidelity-labels")
    a = ap.parse_args()
    lines = []
    for i, (preset, sets) in enumerate(SAMPLE):
        for tier in TIERS:
            for seed in SEEDS:
                d = point_dir(a.out, i, tier, seed)
                if os.path.exists(os.path.join(d, "summary.json")):
                    continue
                args = [a.bin, "run", preset, "--until", str(a.until), "--seed", str(seed), "--out", d]
                for s in sets + [f"fidelity.hydrodynamics={tier}"]:
                    args += ["--set", s]
                lines.append(" ".join(shlex.quote(x) for x in args) + " > /dev/null")
    if lines:
        subprocess.run(["parallel", "-j", str(a.jobs), "--bar"], input="\n".join(lines) + "\n", text=True, check=True)
    print("| preset | point | " + " | ".join(TIERS) + " |")
    print("|---|---|" + "---|" * len(TIERS))
    same = {t: 0 for t in TIERS}
    for i, (preset, sets) in enumerate(SAMPLE):
        cells, labels = [], []
        for tier in TIERS:
            got = []
            for seed in SEEDS:
                with open(os.path.join(point_dir(a.out, i, tier, seed), "summary.json")) as f:
                    r = json.load(f)["regime"]
                got.append(f"{r['label']} {r['agreement']:.1f}")
                labels.append((tier, r["label"]))
            cells.append(", ".join(got))
        print(f"| {preset} | {' '.join(sets)} | " + " | ".join(cells) + " |")
        for j, (tier, lab) in enumerate(labels):
            same[tier] += lab == labels[j % len(SEEDS)][1]
    runs = len(SAMPLE) * len(SEEDS)
    print("\nruns with the full tier's label (same point, same seed): "
          + ", ".join(f"{t} {same[t]} of {runs}" for t in TIERS[1:]))


if __name__ == "__main__":
    main()
