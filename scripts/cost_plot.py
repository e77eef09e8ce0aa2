#!/usr/bin/env python3
"""Cost per step against N, log-log, for docs/BENCHMARKS.md (its large-beds section): runs
`stokesbed bench --large` once per size and method (one process each, so the peak memory is that size's), writes
the rows to target/cost.jsonl and the plot to docs/cost-vs-n.png. Needs matplotlib (pip).

Usage: python3 scripts/cost_plot.py [--bin target/release/stokesbed] [--steps 3]
       [--sizes 100,400,1000,4000,10000] [--dense-max 1000]
"""
import argparse
import json
import os
import subprocess

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
# (label, solver, far field, largest N it runs at); the direct path holds 2N x 2N matrices.
METHODS = [("direct, pair table", "direct", "table 0.25", "dense"),
           ("iterative, pair table", "iterative", "table 0.25", "dense"),
           ("iterative, spectral 1e-6", "iterative", "spectral 1e-6", None)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "stokesbed"))
    ap.add_argument("--steps", default="3")
    ap.add_argument("--sizes", default="100,400,1000,4000,10000")
    ap.add_argument("--dense-max", type=int, default=1000)
    args = ap.parse_args()
    rows = []
    for bed in ["random", "packed"]:
        for label, solver, far, limit in METHODS:
            for n in map(int, args.sizes.split(",")):
                if limit == "dense" and n > args.dense_max:
                    continue
                out = subprocess.run([args.bin, "bench", "--large", str(n), "--solver", solver, "--far-field", far,
                                      "--bed", bed, "--steps", args.steps, "--json"],
                                     check=True, capture_output=True, text=True).stdout
                row = json.loads(out.strip().splitlines()[-1])
                row["label"] = label
                rows.append(row)
                print(f"{bed:7} {label:26} N = {n:6}: {row['ms_per_step']:9.2f} ms/step, "
                      f"{row['iterations_mean']:5.1f} iterations, {row['peak_rss_mb']:.0f} MB", flush=True)
    os.makedirs(os.path.join(ROOT, "target"), exist_ok=True)
    with open(os.path.join(ROOT, "target", "cost.jsonl"), "w") as f:
        f.writelines(json.dumps(r) + "\n" for r in rows)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, bed in zip(axes, ["random", "packed"]):
        for (label, _, _, _), style in zip(METHODS, ["o-", "s--", "^-"]):
            pts = sorted((r["mobile"], r["ms_per_step"]) for r in rows if r["bed"] == bed and r["label"] == label)
            if pts:
                ax.loglog(*zip(*pts), style, label=label)
        n = [100, 10000]
        ax.loglog(n, [1e3 / 20 * (x / 1000) ** 1 for x in n], ":", color="grey", label="slope 1")
        ax.loglog([100, 1000], [1.0, 1000.0], "-.", color="lightgrey", label="slope 3")
        ax.axhline(50, color="green", lw=0.8)
        ax.text(110, 55, "20 steps/s", color="green", fontsize=8)
        ax.set_title(f"{bed} bed (native, one thread)")
        ax.set_xlabel("mobile spheres N")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("ms per whole step")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(ROOT, "docs", "cost-vs-n.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main()
