#!/usr/bin/env python3
"""Does every preset carry the regime it is named for, and how steadily? (docs/REGIMES.md)

Runs each preset with its defaults over seeds 1–5 to t = 1000 (the wide presets seed 1 to
t = 400) through GNU parallel, then prints one markdown row per preset: the regime it is named
for, each seed's label and agreement (the share of its second-half windows carrying its majority
label: how steadily the label holds), the mean agreement, and how many seeds carry the named
label. Exits 1 when seed 1 or 2 of a preset (seed 1 of a wide one) misses its named label.

    python3 scripts/label_stability.py [--seeds 5] [--until 1000] [--jobs 2] [--out runs/labels]
"""
import argparse
import json
import os
import shlex
import subprocess
import sys

# preset → the regime it is named for (docs/REGIMES.md labels).
NAMED = {
    "sedimentation": "packed",
    "cohesive-sedimentation": "packed",
    "bubbling": "bubbling",
    "slugging": "slugging",
    "channeling": "channeling",
    "spouted-bed": "spouting",
    "mixed-cohesive": "agglomerated",
    "fcc-riser": "transport",
    "fcc-distributor-021": "bubbling",
    "fcc-distributor-031": "bubbling",
    "bubbling-wide": "bubbling",
    "spouted-wide": "spouting",
}
WIDE = {"bubbling-wide", "spouted-wide"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="target/release/stokesbed")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--from-seed", type=int, default=1, help="first seed (run seeds FROM … SEEDS)")
    ap.add_argument("--until", type=float, default=1000)
    ap.add_argument("--wide-until", type=float, default=400)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="runs/labels")
    ap.add_argument("--only", nargs="*", default=None, help="presets to run (default all)")
    ap.add_argument("--set", action="append", default=[], help="extra --set for every run")
    a = ap.parse_args()
    presets = a.only or list(NAMED)
    plan = {p: ([1], a.wide_until) if p in WIDE else (list(range(a.from_seed, a.seeds + 1)), a.until) for p in presets}
    lines = []
    for p, (seeds, until) in plan.items():
        for s in seeds:
            d = os.path.join(a.out, f"{p}-s{s}")
            if os.path.exists(os.path.join(d, "summary.json")):
                continue
            args = [a.bin, "run", p, "--until", str(until), "--seed", str(s), "--out", d]
            for x in a.set:
                args += ["--set", x]
            lines.append(" ".join(shlex.quote(x) for x in args) + " > /dev/null")
    if lines:
        subprocess.run(["parallel", "--will-cite", "-j", str(a.jobs), "--bar"], input="\n".join(lines) + "\n",
                       text=True, check=True)
    print("| preset | named | labels by seed (agreement) | mean agreement | seeds with the named label |")
    print("|---|---|---|---|---|")
    missed = []
    for p, (seeds, until) in plan.items():
        got = []
        for s in seeds:
            with open(os.path.join(a.out, f"{p}-s{s}", "summary.json")) as f:
                r = json.load(f)["regime"] or {"label": "unclassified", "agreement": 0.0}
            got.append((s, r["label"], r["agreement"]))
        cells = ", ".join(f"{lab} {agr:.1f}" for _, lab, agr in got)
        mean = sum(g[2] for g in got) / len(got)
        hits = sum(g[1] == NAMED[p] for g in got)
        extra = f" (t ≤ {until:g})" if p in WIDE else ""
        print(f"| {p}{extra} | {NAMED[p]} | {cells} | {mean:.2f} | {hits} of {len(got)} |")
        missed += [f"{p} seed {s}: {lab}" for s, lab, _ in got if s <= 2 and lab != NAMED[p]]
    if missed:
        print("\nmissed: " + "; ".join(missed))
    sys.exit(1 if missed else 0)


if __name__ == "__main__":
    main()
