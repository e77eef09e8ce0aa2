#!/usr/bin/env python3
"""Cost per step against N, log-log, for docs/BENCHMARKS.md (its large-beds section): runs
`stokesbed bench --large` once per point of `stokesbed bench --curve-plan` (one process each, so
the peak memory is that size's), writes the rows to target/cost.jsonl and the plot to
docs/cost-vs-n.png. With --wasm FILE it adds the same points timed in the browser: FILE is what
`python3 scripts/page_bench.py --curves` printed (docs/cost-vs-n-wasm.txt). Needs matplotlib (pip).

Usage: python3 scripts/cost_plot.py [--bin target/release/stokesbed] [--steps 3]
       [--extra-sizes 10000] [--wasm docs/cost-vs-n-wasm.txt]
"""
import argparse
import json
import os
import subprocess

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
STYLES = {"direct, table 0.25": ("o", "C0"), "iterative, table 0.25": ("s", "C1"),
          "iterative, spectral 1e-6": ("^", "C2")}


def label(solver, far_field):
    return f"{solver}, {far_field}"


def native_rows(args):
    plan = [json.loads(line) for line in subprocess.run(
        [args.bin, "bench", "--curve-plan"], check=True, capture_output=True, text=True).stdout.splitlines()]
    # The matrix-free method also at the extra sizes (beyond the page's).
    extra = [dict(p, n=n) for p in plan if p["far_field"].startswith("spectral") and p["n"] == max(q["n"] for q in plan)
             for n in map(int, filter(None, args.extra_sizes.split(",")))]
    rows = []
    for p in plan + extra:
        out = subprocess.run([args.bin, "bench", "--large", str(p["n"]), "--solver", p["solver"], "--far-field",
                              p["far_field"], "--bed", p["bed"], "--steps", args.steps, "--json"],
                             check=True, capture_output=True, text=True).stdout
        row = json.loads(out.strip().splitlines()[-1])
        row["label"] = label(p["solver"], p["far_field"])
        rows.append(row)
        print(f"{p['bed']:7} {row['label']:26} N = {p['n']:6}: {row['ms_per_step']:9.2f} ms/step, "
              f"{row['iterations_mean']:5.1f} iterations, {row['peak_rss_mb']:.0f} MB", flush=True)
    return rows


def wasm_rows(path):
    """Rows of the page's large-bed table: `N+Nf bed tier solver far field(2 words) setup ms/step ...`."""
    rows = []
    for line in open(path):
        f = line.split()
        if len(f) >= 9 and "+" in f[0] and f[0].split("+")[0].isdigit():
            rows.append({"mobile": int(f[0].split("+")[0]), "bed": f[1], "label": label(f[3], f"{f[4]} {f[5]}"),
                         "ms_per_step": float(f[7])})
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "stokesbed"))
    ap.add_argument("--steps", default="3")
    ap.add_argument("--extra-sizes", default="10000")
    ap.add_argument("--wasm", help="page_bench.py --curves output")
    args = ap.parse_args()
    rows = native_rows(args)
    os.makedirs(os.path.join(ROOT, "target"), exist_ok=True)
    with open(os.path.join(ROOT, "target", "cost.jsonl"), "w") as f:
        f.writelines(json.dumps(r) + "\n" for r in rows)
    wasm = wasm_rows(args.wasm) if args.wasm else []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), sharey=True)
    for ax, bed in zip(axes, ["random", "packed"]):
        for name, (marker, colour) in STYLES.items():
            for source, line, fill in [(rows, "-", colour), (wasm, ":", "none")]:
                pts = sorted((r["mobile"], r["ms_per_step"]) for r in source if r["bed"] == bed and r["label"] == name)
                if pts:
                    where = "native" if source is rows else "wasm, Chromium"
                    ax.loglog(*zip(*pts), marker + line, color=colour, markerfacecolor=fill,
                              label=f"{name} ({where})")
        n = [100, 10000]
        ax.loglog(n, [1e3 / 20 * (x / 1000) ** 1 for x in n], ":", color="grey", label="slope 1")
        ax.loglog([100, 1000], [1.0, 1000.0], "-.", color="lightgrey", label="slope 3")
        ax.axhline(50, color="green", lw=0.8)
        ax.text(110, 55, "20 steps/s", color="green", fontsize=8)
        ax.set_title(f"{bed} bed (one thread)")
        ax.set_xlabel("mobile spheres N")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("ms per whole step")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(ROOT, "docs", "cost-vs-n.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main()
