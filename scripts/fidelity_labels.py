#!/usr/bin/env python3
"""Which fidelity settings keep the regime labels? The tiers, or the steppers.

Runs a sample of map points (presets and --set values below) under each setting of one knob,
through GNU parallel, then prints one markdown row per point: the label and agreement of each
setting's run per seed. `--knob tier` (seeds 1 and 2): full, far-field, free-draining; the shipped
maps (assets/maps/README.md) use the cheapest tier this shows to keep the labels. `--knob stepper`
(seeds 1–3): the thesis stepper, backward Euler and the exact exponential on the full R at dt 0.1,
and backward Euler at dt 0.05 and 0.025 (its convergence in dt); docs/REPRODUCTION.md §Steppers.
`--knob rotation` (seeds 1–3): backward Euler at dt 0.1 with and without rotating spheres;
docs/REPRODUCTION.md §Rotation.
`--details FILE` also writes every run's late pressure drop and last-window evidence as JSON;
`--report` runs nothing and tables the runs already there ("—" for the others).

    python3 scripts/fidelity_labels.py [--knob tier|stepper|rotation] [--until 500] [--jobs 2] [--out DIR]
"""
import argparse
import json
import os
import shlex
import subprocess
import sys

# knob → [(column name, [--set KEY=VALUE, …])], the first the reference the others are counted
# against, but for the steppers the last (backward Euler at the finest dt, nearest to eq 57).
KNOBS = {
    "tier": [
        ("full", ["fidelity.hydrodynamics=full"]),
        ("far-field", ["fidelity.hydrodynamics=far-field"]),
        ("free-draining", ["fidelity.hydrodynamics=free-draining"]),
    ],
    "stepper": [
        # dt 0.1 named: the spouted presets ship dt 0.025, which is the last column's
        ("backward-euler dt 0.1", ["fidelity.hydrodynamics=full", "fidelity.stepper=backward-euler", "dt=0.1"]),
        ("thesis dt 0.1", ["fidelity.hydrodynamics=full", "fidelity.stepper=thesis-exponential", "dt=0.1"]),
        ("exponential dt 0.1", ["fidelity.hydrodynamics=full", "fidelity.stepper=exponential", "dt=0.1"]),
        ("backward-euler dt 0.05", ["fidelity.hydrodynamics=full", "fidelity.stepper=backward-euler", "dt=0.05"]),
        ("backward-euler dt 0.025", ["fidelity.hydrodynamics=full", "fidelity.stepper=backward-euler", "dt=0.025"]),
    ],
    # backward Euler at dt 0.1 everywhere (the dense FT solve is ~40x the F level's cost)
    "rotation": [
        ("backward-euler", ["fidelity.hydrodynamics=full", "fidelity.stepper=backward-euler", "dt=0.1"]),
        ("backward-euler + rotation",
         ["fidelity.hydrodynamics=full", "fidelity.stepper=backward-euler", "dt=0.1", "fidelity.rotation=true"]),
    ],
}
SEEDS = {"tier": [1, 2], "stepper": [1, 2, 3], "rotation": [1, 2, 3]}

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
    # the thesis's own spout (§3.4 at St 10); the spout map's points above run the preset's St 30
    ("spouted-bed", ["st=10", "gas.u=1", "gas.width=3.5"]),
]


def point_dir(out, i, setting, seed):
    return os.path.join(out, f"p{i:02}-{setting.replace(' ', '-')}-s{seed}")


EVIDENCE = ["kinetic_energy", "expansion", "voids", "void_diameter_max", "spanning", "wide_void", "bed_fraction",
            "channel", "jet_uz", "annulus_uz", "mean_uz", "cluster_size", "com_height"]


def details(d):
    """The run's label, agreement, pressure drop, and its second-half windows' mean evidence
    (regime.json), from which docs/REPRODUCTION.md §Steppers reads why settings disagree."""
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    r = s["regime"]
    with open(os.path.join(d, "regime.json")) as f:
        windows = json.load(f)["windows"]
    late = [w["evidence"] for w in windows if w["t_start"] >= r["evidence"]["t_from"] - 1e-9]
    mean = {}
    for k in EVIDENCE:
        v = [e[k] for e in late if e.get(k) is not None]
        mean[k] = sum(v) / len(v) if v else None
    return {"label": r["label"], "agreement": r["agreement"], "pressure_drop": s.get("pressure_drop"),
            "counts": r["evidence"]["counts"], "late": mean}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="target/release/stokesbed")
    ap.add_argument("--knob", choices=sorted(KNOBS), default="tier")
    ap.add_argument("--until", type=float, default=500)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None, help="default runs/fidelity-labels (tier), runs/stepper-labels")
    ap.add_argument("--details", default=None, help="write every run's details here (JSON)")
    ap.add_argument("--only", nargs="*", default=None, help="run only these settings from point --only-from on")
    ap.add_argument("--only-from", type=int, default=0)
    ap.add_argument("--report", action="store_true", help="run nothing: the table of the runs already in --out")
    a = ap.parse_args()
    settings, seeds = KNOBS[a.knob], SEEDS[a.knob]
    out = a.out or {"tier": "runs/fidelity-labels", "stepper": "runs/stepper-labels"}.get(a.knob, f"runs/{a.knob}-labels")
    lines = []
    for i, (preset, sets) in enumerate(SAMPLE):
        for name, knob_sets in settings:
            if a.only and name not in a.only and i >= a.only_from:
                continue
            for seed in seeds:
                d = point_dir(out, i, name, seed)
                if os.path.exists(os.path.join(d, "summary.json")):
                    continue
                args = [a.bin, "run", preset, "--until", str(a.until), "--seed", str(seed), "--out", d]
                for s in sets + knob_sets:
                    args += ["--set", s]
                lines.append(" ".join(shlex.quote(x) for x in args) + " > /dev/null")
    if lines and not a.report:
        subprocess.run(["parallel", "--will-cite", "-j", str(a.jobs), "--bar"], input="\n".join(lines) + "\n",
                       text=True, check=True)
    print("| preset | point | " + " | ".join(n for n, _ in settings) + " |")
    print("|---|---|" + "---|" * len(settings))
    same = {n: 0 for n, _ in settings}
    reference = settings[-1 if a.knob == "stepper" else 0][0]
    record = []
    for i, (preset, sets) in enumerate(SAMPLE):
        cells, labels = [], {}
        for name, _ in settings:
            got = []
            for seed in seeds:
                d = point_dir(out, i, name, seed)
                if not os.path.exists(os.path.join(d, "summary.json")):
                    got.append("—")  # not run (--only)
                    continue
                r = details(d)
                record.append({"preset": preset, "point": sets, "setting": name, "seed": seed, **r})
                got.append(f"{r['label']} {r['agreement']:.1f}")
                labels[(name, seed)] = r["label"]
            cells.append(", ".join(got))
        print(f"| {preset} | {' '.join(sets)} | " + " | ".join(cells) + " |")
        for (name, seed), lab in labels.items():
            same[name] += lab == labels.get((reference, seed))
    runs = len(SAMPLE) * len(seeds)
    print(f"\nruns with the {reference} label (same point, same seed; of those run): "
          + ", ".join(f"{n} {same[n]}" for n, _ in settings if n != reference) + f", of {runs} each")
    if a.details:
        with open(a.details, "w") as f:
            json.dump(record, f, indent=1)


if __name__ == "__main__":
    main()
