#!/usr/bin/env python3
"""What rotation changes in the terminal velocities U0 (docs/ACCURACY.md §Rotation): over random
placements of a preset (seeds 1…K, the accuracy study's configurations), the relative 2-norm change
|U0_FT − U0_F| / |U0_F| and the largest |ω|, with the preset's own fidelity (pair table at 0.25,
cutoff 4, ξ_min 1e-4), by `stokesbed solve` with "rotation" false and true.

    python3 scripts/rotation_effect.py [--bin target/release/stokesbed] [--seeds 40] sedimentation bubbling
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import tempfile


def placement(binary, preset, seed, tmp):
    out = os.path.join(tmp, f"{preset}-{seed}")
    subprocess.run([binary, "run", preset, "--until", "0", "--seed", str(seed), "--out", out],
                   check=True, capture_output=True)
    with open(os.path.join(out, "final.json")) as f:
        return json.load(f)


def solve(binary, scene, rotation, tmp):
    fid = scene["fidelity"]
    case = {"cell": scene["cell"], "particles": scene["mobile"]["positions"]["positions"], "fixed": scene["fixed"],
            "hydrodynamics": fid["hydrodynamics"], "gas": scene["gas"], "spacing": fid["far_field"]["spacing"],
            "cutoff": fid["lubrication_cutoff"], "xi_min": fid["xi_min"], "rotation": rotation}
    path = os.path.join(tmp, "case.json")
    with open(path, "w") as f:
        json.dump(case, f)
    return json.loads(subprocess.run([binary, "solve", path], check=True, capture_output=True, text=True).stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="target/release/stokesbed")
    ap.add_argument("--seeds", type=int, default=40)
    ap.add_argument("presets", nargs="+")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for preset in a.presets:
            change, spin = [], []
            for seed in range(1, a.seeds + 1):
                scene = placement(a.bin, preset, seed, tmp)
                f, ft = solve(a.bin, scene, False, tmp), solve(a.bin, scene, True, tmp)
                num = math.sqrt(sum((p - q) ** 2 for u, v in zip(ft["velocities"], f["velocities"]) for p, q in zip(u, v)))
                den = math.sqrt(sum(p * p for u in f["velocities"] for p in u))
                change.append(num / den)
                spin.append(max(abs(w) for w in ft["omega"]))
            print(f"{preset}: |U0_FT - U0_F|/|U0_F| median {statistics.median(change):.3f}, worst {max(change):.3f};"
                  f" max |omega| median {statistics.median(spin):.3f} ({a.seeds} placements)")


if __name__ == "__main__":
    main()
